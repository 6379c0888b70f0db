//! The tracker commands the camera (closed loop over a scripted scene rendered by the twin's
//! renderer, honouring each request with one frame of latency as the twin does): its windows
//! follow its own prediction, scans find pop-up obstacles within the bound the scan policy
//! implies, obstacle velocities are estimated, and the robot is never an obstacle track.

use helinav_core::{CaptureRequest, Frame, FrameContent, Shape};
use helinav_twin::{CameraParams, Region, RobotPose, Scene, render, render_binned};
use helinav_vision::{TrackStatus, Tracker, VisionParams};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

const FPS: f64 = 30.0;

fn cam() -> CameraParams {
    CameraParams {
        width_px: 1024,
        height_px: 768,
        ..CameraParams::default()
    }
}

fn params() -> VisionParams {
    VisionParams {
        sensor_height_px: 768,
        ..VisionParams::default()
    }
}

/// A scripted world: the robot and the obstacles as functions of time.
struct World {
    robot: Box<dyn Fn(f64) -> Option<RobotPose>>,
    obstacles: Box<dyn Fn(f64) -> Vec<Shape>>,
}

/// A camera that captures at every period with the request in force and delivers the capture
/// one period old (as the twin with `latency_frames = 1`).
struct Camera {
    cam: CameraParams,
    request: CaptureRequest,
    pending: Option<(u64, f64, CaptureRequest)>,
    k: u64,
    rng: Pcg64,
}

impl Camera {
    fn new(seed: u64) -> Camera {
        Camera {
            cam: cam(),
            request: CaptureRequest::Full,
            pending: Some((0, 0.0, CaptureRequest::Full)),
            k: 0,
            rng: Pcg64::seed_from_u64(seed),
        }
    }

    /// Advances one period and returns the previous capture, rendered as requested then.
    fn next(&mut self, w: &World) -> (Frame, CaptureRequest) {
        self.k += 1;
        let now = (self.k, self.k as f64 / FPS, self.request);
        let (index, t, req) = self.pending.replace(now).unwrap();
        let obstacles = (w.obstacles)(t);
        let scene = Scene {
            robot: (w.robot)(t),
            obstacles: &obstacles,
            map: None,
        };
        let cal = self.cam.calibration();
        let img = match req {
            CaptureRequest::Full => render(&self.cam, &cal, &scene, Region::Full, &mut self.rng),
            CaptureRequest::Binned { factor } => {
                render_binned(&self.cam, &cal, &scene, factor, &mut self.rng)
            }
            CaptureRequest::Window { origin_px, size_px } => render(
                &self.cam,
                &cal,
                &scene,
                Region::Window {
                    u0: origin_px.0,
                    v0: origin_px.1,
                    width: size_px.0,
                    height: size_px.1,
                },
                &mut self.rng,
            ),
        };
        let frame = Frame {
            index,
            t_s: t,
            content: FrameContent::Image(img),
        };
        (frame, req)
    }

    /// Time of the coming capture.
    fn next_capture_s(&self) -> f64 {
        (self.k + 1) as f64 / FPS
    }
}

fn robot_at(p: [f64; 2], th: f64) -> RobotPose {
    RobotPose {
        center_um: p,
        heading_rad: th,
        length_um: 75.0,
        width_um: 31.0,
    }
}

fn moving_robot(t: f64) -> [f64; 2] {
    let (th, v) = (0.5f64, 20.0);
    [300.0 + v * t * th.cos(), 250.0 + v * t * th.sin()]
}

/// World box of a window request, µm.
fn window_box_um(req: &CaptureRequest) -> Option<[f64; 4]> {
    let cal = cam().calibration();
    match *req {
        CaptureRequest::Window { origin_px, size_px } => {
            let a = cal.image_to_world(
                origin_px.0 as f64 - 0.5,
                (origin_px.1 + size_px.1) as f64 - 0.5,
            );
            let b = cal.image_to_world(
                (origin_px.0 + size_px.0) as f64 - 0.5,
                origin_px.1 as f64 - 0.5,
            );
            Some([a[0], a[1], b[0], b[1]])
        }
        _ => None,
    }
}

#[test]
fn windows_follow_the_prediction_and_scans_are_periodic() {
    let th = 0.5;
    let hidden_from = 70u64; // the robot leaves the scene (taken out) at this capture
    let world = World {
        robot: Box::new(move |t| {
            (t * FPS < hidden_from as f64 - 0.5).then(|| robot_at(moving_robot(t), th))
        }),
        obstacles: Box::new(|_| vec![]),
    };
    let mut camera = Camera::new(1);
    let mut tr = Tracker::new(params()).unwrap();
    let policy = params().capture;
    let mut requests = Vec::new();
    let mut centres = Vec::new();
    for k in 0..90u64 {
        let (frame, held) = camera.next(&world);
        let res = tr.update(&frame);
        // The frame holds what was requested two calls ago (latency 1).
        if k >= 2 {
            assert_eq!(held, requests[k as usize - 2], "frame {k}");
        }
        if frame.index < hidden_from {
            match (held, &res.status) {
                (CaptureRequest::Binned { .. }, s) if k > 0 => {
                    assert_eq!(*s, TrackStatus::Scan, "frame {k}")
                }
                (_, TrackStatus::Acquired) => assert_eq!(k, 0),
                (_, s) => assert_eq!(*s, TrackStatus::Tracked, "frame {k}"),
            }
            if let Some(r) = res.robot {
                let truth = moving_robot(frame.t_s);
                let e = (r.position_um[0] - truth[0]).hypot(r.position_um[1] - truth[1]);
                assert!(e < 0.5, "frame {k}: error {e} µm");
            }
        }
        let t_next = camera.next_capture_s();
        let req = tr.capture_request(t_next);
        camera.request = req;
        requests.push(req);
        if let Some(b) = window_box_um(&req) {
            centres.push((t_next, [(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0]));
            // While tracked, the window holds the robot's whole footprint at capture time.
            if (t_next * FPS).round() < hidden_from as f64 {
                let p = moving_robot(t_next);
                let r = 37.5 + 10.0;
                assert!(
                    b[0] <= p[0] - r && b[2] >= p[0] + r && b[1] <= p[1] - r && b[3] >= p[1] + r,
                    "request {k}: window {b:?} misses the robot at {p:?}"
                );
            }
        }
    }
    // The first requests: a full frame until a background calibration exists, then windows;
    // every `scan_every_frames`-th request is a binned scan while tracking.
    let n = policy.scan_every_frames as usize;
    for (k, req) in requests.iter().enumerate().take(60) {
        let processed = k + 1;
        if processed % n == 0 {
            assert_eq!(
                *req,
                CaptureRequest::Binned {
                    factor: policy.scan_binning
                },
                "request {k}"
            );
        } else {
            assert!(
                matches!(req, CaptureRequest::Window { .. }),
                "request {k}: {req:?}"
            );
        }
    }
    // The windows' centres move with the robot: over the tracked part, the centre's
    // displacement equals the robot's (20 µm/s along 0.5 rad) to within 2.5 µm (each window
    // edge is rounded out to a whole pixel: ≤ 1 px per axis per window, 0.86 µm).
    let tracked: Vec<_> = centres
        .iter()
        .filter(|(t, _)| t * FPS < hidden_from as f64 - 3.0)
        .collect();
    let (t0, c0) = tracked[0];
    let (t1, c1) = tracked[tracked.len() - 1];
    let want = [20.0 * (t1 - t0) * th.cos(), 20.0 * (t1 - t0) * th.sin()];
    let got = [c1[0] - c0[0], c1[1] - c0[1]];
    assert!(
        (got[0] - want[0]).hypot(got[1] - want[1]) < 2.5,
        "window moved {got:?}, robot {want:?}"
    );
    // Once the robot has gone for more than `max_missed` frames, the request is a full frame.
    assert_eq!(*requests.last().unwrap(), CaptureRequest::Full);
    // The robot never became an obstacle track.
    assert!(
        tr.obstacle_tracker().tracks().is_empty(),
        "{:?}",
        tr.obstacle_tracker().tracks()
    );
}

/// A pop-up obstacle at a seeded random place in view appears at a random frame. Bound: a
/// scan is requested every N = 6 frames and delivered one frame later, so the first
/// detection comes within N + 1 = 7 frames of the appearance, the second (confirmation,
/// M = 2) one scan later: within 2N + 1 = 13 frames.
#[test]
fn a_pop_up_obstacle_is_confirmed_within_the_scan_bound() {
    let p = params();
    let n = p.capture.scan_every_frames as u64;
    let m = p.obstacle_tracks.confirm_detections as u64;
    let bound = m * n + 1;
    assert_eq!(bound, 13);
    for seed in 0..4u64 {
        let mut rng = Pcg64::seed_from_u64(100 + seed);
        // Anywhere in the 880 × 660 µm view, ≥ 150 µm from the robot's path and ≥ 60 µm
        // from the edges.
        let (c, r) = loop {
            let c = [rng.random_range(60.0..820.0), rng.random_range(60.0..600.0)];
            let r = rng.random_range(15.0..40.0);
            let near = (0..100).any(|k| {
                let q = moving_robot(k as f64 / FPS);
                (q[0] - c[0]).hypot(q[1] - c[1]) < 150.0
            });
            if !near {
                break (c, r);
            }
        };
        let appear_k: u64 = rng.random_range(15..40);
        let t_appear = appear_k as f64 / FPS;
        let world = World {
            robot: Box::new(|t| Some(robot_at(moving_robot(t), 0.5))),
            obstacles: Box::new(move |t| {
                if t >= t_appear - 1e-9 {
                    vec![Shape::Circle {
                        center: c,
                        radius: r,
                    }]
                } else {
                    vec![]
                }
            }),
        };
        let mut camera = Camera::new(seed);
        let mut tr = Tracker::new(params()).unwrap();
        let mut confirmed_at = None;
        for k in 0..(appear_k + 30) {
            let (frame, _) = camera.next(&world);
            let res = tr.update(&frame);
            if let Some(id) = res.obstacle_events.confirmed.first() {
                let track = tr
                    .obstacle_tracker()
                    .tracks()
                    .iter()
                    .find(|t| t.id == *id)
                    .unwrap();
                let e = track.predicted_center_um(frame.t_s);
                assert!(
                    (e[0] - c[0]).hypot(e[1] - c[1]) < 3.0,
                    "seed {seed}: track at {e:?}, obstacle at {c:?}"
                );
                assert!(confirmed_at.is_none(), "one confirmation only");
                confirmed_at = Some(k);
            }
            camera.request = tr.capture_request(camera.next_capture_s());
        }
        let k = confirmed_at.unwrap_or_else(|| panic!("seed {seed}: never confirmed"));
        // Delivered frame k is capture k − 1.
        let frames_after = k - appear_k;
        eprintln!(
            "seed {seed}: obstacle at {c:?} r {r:.1} µm confirmed {frames_after} frames after appearing"
        );
        assert!(
            frames_after <= bound,
            "seed {seed}: confirmed {frames_after} frames after appearing (bound {bound})"
        );
        assert_eq!(tr.obstacle_tracker().tracks().len(), 1, "seed {seed}");
    }
}

/// A disc moving at (15, −8) µm/s far from the robot (seen in scans only) and a static disc:
/// after 90 frames (15 scans), the moving one's velocity is within 1 µm/s of the truth and
/// it is `moving`; the static one's speed is below 0.5 µm/s and it is not `moving`.
#[test]
fn moving_and_static_obstacle_velocities() {
    let v = [15.0, -8.0];
    let world = World {
        robot: Box::new(|t| Some(robot_at(moving_robot(t), 0.5))),
        obstacles: Box::new(move |t| {
            vec![
                Shape::Circle {
                    center: [700.0 + v[0] * t, 500.0 + v[1] * t],
                    radius: 25.0,
                },
                Shape::Rect {
                    min: [150.0, 500.0],
                    max: [230.0, 560.0],
                },
            ]
        }),
    };
    let mut camera = Camera::new(9);
    let mut tr = Tracker::new(params()).unwrap();
    for _ in 0..90 {
        let (frame, _) = camera.next(&world);
        tr.update(&frame);
        camera.request = tr.capture_request(camera.next_capture_s());
    }
    let tracks = tr.obstacle_tracker().tracks();
    assert_eq!(tracks.len(), 2, "{tracks:?}");
    let mv = tracks.iter().find(|t| t.shape.bbox()[0] > 500.0).unwrap();
    let st = tracks.iter().find(|t| t.shape.bbox()[0] < 500.0).unwrap();
    let ev = (mv.velocity_um_s[0] - v[0]).hypot(mv.velocity_um_s[1] - v[1]);
    eprintln!(
        "moving: {:?} ± {:.3} µm/s (error {ev:.3}); static: {:?} ± {:.3}",
        mv.velocity_um_s, mv.velocity_sigma_um_s, st.velocity_um_s, st.velocity_sigma_um_s
    );
    assert!(ev < 1.0, "velocity {:?}", mv.velocity_um_s);
    assert!(mv.moving && mv.confirmed && mv.velocity_sigma_um_s < 1.0);
    assert!(st.velocity_um_s[0].hypot(st.velocity_um_s[1]) < 0.5);
    assert!(!st.moving && st.confirmed);
    // The static rectangle's shape: its hull polygon covers the true rectangle's centre.
    assert!(st.shape.contains([190.0, 530.0]));
}

/// A confirmed moving obstacle near the robot is taken into the robot's window (its
/// predicted box plus the margin); a static one is not.
#[test]
fn windows_stretch_over_nearby_moving_obstacles() {
    let v = [-10.0, 0.0];
    let world = World {
        robot: Box::new(|t| Some(robot_at(moving_robot(t), 0.5))),
        obstacles: Box::new(move |t| {
            vec![
                Shape::Circle {
                    center: [560.0 + v[0] * t, 300.0 + v[1] * t],
                    radius: 20.0,
                },
                Shape::Circle {
                    center: [300.0, 450.0],
                    radius: 20.0,
                },
            ]
        }),
    };
    let mut camera = Camera::new(3);
    let mut tr = Tracker::new(params()).unwrap();
    let mut stretched = 0;
    for k in 0..90 {
        let (frame, _) = camera.next(&world);
        tr.update(&frame);
        let t_next = camera.next_capture_s();
        let req = tr.capture_request(t_next);
        camera.request = req;
        let moving_known = tr
            .obstacle_tracker()
            .confirmed()
            .any(|o| o.moving && o.shape.bbox()[0] > 400.0);
        if let (true, Some(b)) = (moving_known, window_box_um(&req)) {
            // The moving disc's true box at the capture time is inside the window.
            let c = [560.0 + v[0] * t_next, 300.0];
            assert!(
                b[0] <= c[0] - 20.0 && b[2] >= c[0] + 20.0 && b[1] <= 280.0 && b[3] >= 320.0,
                "request {k}: window {b:?} misses the moving disc at {c:?}"
            );
            // The static disc (150 µm above the robot's window) is not taken in.
            assert!(
                b[3] < 430.0,
                "request {k}: window {b:?} reaches the static disc"
            );
            stretched += 1;
        }
    }
    assert!(stretched > 30, "only {stretched} stretched windows");
}

/// A binned scan gives no robot pose while the track is fresh, but does when the frame
/// before it gave none (nothing better): then its position is within 1 µm of the truth
/// (×4 binning: 3.44 µm pixels).
#[test]
fn a_scan_measures_the_robot_only_after_a_miss() {
    let world = World {
        robot: Box::new(|t| Some(robot_at(moving_robot(t), 0.5))),
        obstacles: Box::new(|_| vec![]),
    };
    let mut camera = Camera::new(4);
    let mut tr = Tracker::new(params()).unwrap();
    let (mut fresh_scans, mut after_miss) = (0, 0);
    let mut prev_lost = false;
    for k in 0..80u64 {
        let (mut frame, held) = camera.next(&world);
        let next_is_scan = matches!(camera.pending, Some((_, _, CaptureRequest::Binned { .. })));
        // Drop the frame before every second scan.
        let lose = k > 10 && next_is_scan && (k / 6) % 2 == 0;
        if lose {
            frame.content = FrameContent::Lost;
        }
        let res = tr.update(&frame);
        if let CaptureRequest::Binned { .. } = held {
            if prev_lost {
                assert_eq!(res.status, TrackStatus::Tracked, "frame {k}");
                let truth = moving_robot(frame.t_s);
                let r = res.robot.unwrap();
                let e = (r.position_um[0] - truth[0]).hypot(r.position_um[1] - truth[1]);
                assert!(e < 1.0, "frame {k}: binned pose error {e} µm");
                after_miss += 1;
            } else {
                assert_eq!(res.status, TrackStatus::Scan, "frame {k}");
                assert!(res.robot.is_none());
                fresh_scans += 1;
            }
        }
        prev_lost = lose;
        camera.request = tr.capture_request(camera.next_capture_s());
    }
    assert!(
        fresh_scans >= 3 && after_miss >= 3,
        "{fresh_scans} {after_miss}"
    );
}
