//! The tracker on sequences of rendered frames with known truth: acquisition, region of
//! interest, velocity, heading disambiguation from motion, lost / corrupt frames, outliers,
//! re-acquisition, pose-only frames and the ambiguous touching case.

mod common;

use common::*;
use helinav_core::{Frame, FrameContent, ImageFrame, PoseMeasurement};
use helinav_vision::{TrackStatus, Tracker, VisionParams};

const W: u32 = 420;
const H: u32 = 320;
const FPS: f64 = 30.0;

fn params() -> VisionParams {
    VisionParams {
        blur_sigma_px: BLUR,
        ..VisionParams::default()
    }
}

/// True robot centre (image px) at frame k, moving at `speed` µm/s along world heading `th`.
fn truth(k: u64, start: (f64, f64), th: f64, speed: f64) -> (f64, f64) {
    let d_px = speed * k as f64 / FPS / 0.86;
    (start.0 + d_px * th.cos(), start.1 - d_px * th.sin())
}

fn frame(k: u64, shapes: Vec<Shape>) -> Frame {
    Frame {
        index: k,
        t_s: k as f64 / FPS,
        content: FrameContent::Image(ImageFrame::full(
            Scene::new(W, H, shapes, 1000 + k).render(),
        )),
    }
}

#[test]
fn tracks_with_roi_velocity_and_resolved_heading() {
    let th = 2.5; // world heading: up-left; its axis is 2.5 − π
    let speed = 20.0;
    let start = (260.0, 190.0);
    let mut tr = Tracker::new(params()).unwrap();
    let mut rois = 0;
    for k in 0..25u64 {
        let (cu, cv) = truth(k, start, th, speed);
        let res = tr.update(&frame(k, vec![robot(cu, cv, th), disc(80.0, 80.0, 30.0)]));
        let r = res
            .robot
            .unwrap_or_else(|| panic!("frame {k}: {:?}", res.status));
        if k == 0 {
            assert_eq!(res.status, TrackStatus::Acquired);
            assert!(res.full_frame);
            assert!(!r.heading_resolved, "no motion seen yet");
        } else {
            assert_eq!(res.status, TrackStatus::Tracked, "frame {k}");
        }
        assert!(
            (r.u - cu).hypot(r.v - cv) < 0.1,
            "frame {k}: ({}, {}) vs ({cu}, {cv})",
            r.u,
            r.v
        );
        if !res.full_frame {
            rois += 1;
            assert!(res.region.unwrap().area() < (W as u64 * H as u64) / 3);
        } else {
            // The full frame is processed every `full_frame_every` frames: obstacle refresh.
            assert_eq!(res.obstacles.len(), 1, "frame {k}");
        }
        if k >= 5 {
            assert!(r.heading_resolved);
            assert!(
                heading_error(r.heading_rad, th) < 0.01,
                "frame {k}: {}",
                r.heading_rad
            );
            assert!(r.velocity_valid);
            let (vx, vy) = (speed * th.cos(), speed * th.sin());
            let ev = (r.velocity_um_s[0] - vx).hypot(r.velocity_um_s[1] - vy);
            assert!(ev < 1.0, "frame {k}: velocity {:?}", r.velocity_um_s);
        }
    }
    assert!(rois >= 20, "only {rois} region-of-interest frames");
    let s = tr.stats();
    assert_eq!(s.accepted, 25);
    assert!(s.full_frames <= 4);
}

#[test]
fn lost_corrupt_and_outlier_frames_never_invent_a_pose() {
    let th = 0.3;
    let start = (150.0, 160.0);
    let mut tr = Tracker::new(params()).unwrap();
    for k in 0..12u64 {
        let (cu, cv) = truth(k, start, th, 20.0);
        let f = match k {
            4 => Frame {
                index: k,
                t_s: k as f64 / FPS,
                content: FrameContent::Lost,
            },
            6 => Frame {
                index: k,
                t_s: k as f64 / FPS,
                content: FrameContent::Image(ImageFrame::full(image::GrayImage::new(W, H))),
            },
            // The robot is hidden and a robot-like speck appears 80 px away: an outlier.
            8 => frame(k, vec![robot(cu + 80.0, cv + 40.0, th)]),
            _ => frame(k, vec![robot(cu, cv, th)]),
        };
        let res = tr.update(&f);
        match k {
            4 => {
                assert_eq!(res.status, TrackStatus::FrameLost);
                assert!(res.robot.is_none() && res.predicted_um.is_some());
                assert_eq!(res.missed, 1);
            }
            6 => {
                assert!(
                    matches!(res.status, TrackStatus::Corrupt(_)),
                    "{:?}",
                    res.status
                );
                assert!(res.robot.is_none());
            }
            8 => {
                match res.status {
                    TrackStatus::Outlier { jump_um, gate_um } => {
                        assert!(jump_um > 60.0 && gate_um < 10.0, "{jump_um} {gate_um}")
                    }
                    ref s => panic!("expected an outlier, got {s:?}"),
                }
                assert!(res.robot.is_none());
            }
            _ => {
                let r = res
                    .robot
                    .unwrap_or_else(|| panic!("frame {k}: {:?}", res.status));
                assert!((r.u - cu).hypot(r.v - cv) < 0.1, "frame {k}");
            }
        }
    }
    let s = tr.stats();
    assert_eq!((s.lost, s.corrupt, s.outliers, s.accepted), (1, 1, 1, 9));
}

#[test]
fn a_real_jump_is_reacquired_after_max_missed() {
    let p = params();
    let max_missed = p.max_missed as u64;
    let mut tr = Tracker::new(p).unwrap();
    for k in 0..3u64 {
        assert!(
            tr.update(&frame(k, vec![robot(120.0, 120.0, 0.0)]))
                .robot
                .is_some()
        );
    }
    // The dish was moved: the robot is now 150 px away, for good.
    let mut k = 3;
    loop {
        let res = tr.update(&frame(k, vec![robot(270.0, 200.0, 0.0)]));
        if k < 3 + max_missed + 1 {
            assert!(
                matches!(res.status, TrackStatus::Outlier { .. }),
                "frame {k}: {:?}",
                res.status
            );
        } else {
            assert_eq!(res.status, TrackStatus::Acquired, "frame {k}");
            let r = res.robot.unwrap();
            assert!((r.u - 270.0).hypot(r.v - 200.0) < 0.1);
            break;
        }
        k += 1;
    }
    assert_eq!(tr.stats().tracks_dropped, 1);
}

#[test]
fn robot_leaving_the_roi_falls_back_to_the_full_frame() {
    // A stationary track, then the robot is found 40 px away (within the gate of a long gap).
    let mut tr = Tracker::new(params()).unwrap();
    assert!(
        tr.update(&frame(0, vec![robot(150.0, 150.0, 0.0)]))
            .robot
            .is_some()
    );
    assert!(
        tr.update(&frame(1, vec![robot(150.0, 150.0, 0.0)]))
            .robot
            .is_some()
    );
    // One second later (frames lost meanwhile): it moved 70 µm ≈ 81 px.
    let f = Frame {
        index: 31,
        t_s: 31.0 / FPS,
        content: FrameContent::Image(ImageFrame::full(
            Scene::new(W, H, vec![robot(231.0, 150.0, 0.0)], 9).render(),
        )),
    };
    let res = tr.update(&f);
    let r = res.robot.unwrap_or_else(|| panic!("{:?}", res.status));
    assert!((r.u - 231.0).abs() < 0.1);
}

#[test]
fn pose_frames_are_gated_and_tracked() {
    let mut tr = Tracker::new(params()).unwrap();
    let pose = |k: u64, x: f64, h: f64| Frame {
        index: k,
        t_s: k as f64 / FPS,
        content: FrameContent::Pose(PoseMeasurement {
            x_um: x,
            y_um: 500.0,
            heading_rad: h,
        }),
    };
    for k in 0..5u64 {
        let res = tr.update(&pose(k, 100.0 + k as f64, 3.0));
        let r = res.robot.unwrap();
        assert!(r.heading_resolved && (r.heading_rad - 3.0).abs() < 1e-12);
        assert!((r.position_um[0] - (100.0 + k as f64)).abs() < 1e-12);
    }
    let res = tr.update(&pose(5, 400.0, 3.0));
    assert!(matches!(res.status, TrackStatus::Outlier { .. }));
    let nan = Frame {
        index: 6,
        t_s: 6.0 / FPS,
        content: FrameContent::Pose(PoseMeasurement {
            x_um: f64::NAN,
            y_um: 0.0,
            heading_rad: 0.0,
        }),
    };
    assert!(matches!(tr.update(&nan).status, TrackStatus::Corrupt(_)));
}

#[test]
fn robot_pushed_into_an_obstacle_is_reported_ambiguous() {
    let mut tr = Tracker::new(params()).unwrap();
    let obstacle = disc(250.0, 160.0, 45.0);
    for k in 0..3u64 {
        let res = tr.update(&frame(k, vec![robot(150.0, 160.0, 0.0), obstacle]));
        assert!(res.robot.is_some());
    }
    // Next frame the robot is shown (by a glitch of the scene) half inside the obstacle.
    let res = tr.update(&frame(
        3,
        vec![robot(151.0, 160.0, 0.0), disc(190.0, 160.0, 45.0)],
    ));
    assert!(res.robot.is_none(), "{:?}", res.robot);
    assert_eq!(res.status, TrackStatus::Ambiguous);
}

#[test]
fn time_going_backwards_is_corrupt() {
    let mut tr = Tracker::new(params()).unwrap();
    assert!(
        tr.update(&frame(5, vec![robot(150.0, 150.0, 0.0)]))
            .robot
            .is_some()
    );
    let res = tr.update(&frame(4, vec![robot(150.0, 150.0, 0.0)]));
    assert!(matches!(res.status, TrackStatus::Corrupt(_)));
}

#[test]
fn robot_merged_flat_against_a_wall_is_ambiguous_in_the_tracker() {
    // A wide rectangle-like obstacle: a row of overlapping discs forming a thick wall.
    let wall: Vec<Shape> = (0..8)
        .map(|i| disc(60.0 + 40.0 * i as f64, 250.0, 40.0))
        .collect();
    let mut tr = Tracker::new(params()).unwrap();
    for k in 0..3u64 {
        let mut s = wall.clone();
        s.push(robot(200.0, 150.0, 0.0));
        assert!(tr.update(&frame(k, s)).robot.is_some(), "frame {k}");
    }
    // The robot lies along the wall, its lower half sunk in it: one blob, no neck.
    let mut s = wall.clone();
    s.push(robot(200.5, 205.0, 0.0));
    let res = tr.update(&frame(3, s));
    assert!(res.robot.is_none(), "{:?}", res.robot);
    assert_eq!(res.status, TrackStatus::Ambiguous);
}

#[test]
fn the_start_hint_keeps_a_robot_like_obstacle_from_being_acquired() {
    // Two identical robot-like blobs: without a hint either may be taken; with the task's start
    // as a hint the one there is, and after the acquisition the track follows it.
    let (a, b) = ((110.0, 100.0), (300.0, 220.0));
    for (hint_px, want) in [(a, a), (b, b)] {
        let mut tr = Tracker::new(params()).unwrap();
        let cal = tr.params().calibration(H);
        let hint = cal.image_to_world(hint_px.0 + 20.0, hint_px.1 - 10.0);
        tr.set_start_hint(hint, 150.0);
        for k in 0..4u64 {
            let res = tr.update(&frame(k, vec![robot(a.0, a.1, 0.3), robot(b.0, b.1, 0.3)]));
            let r = res
                .robot
                .unwrap_or_else(|| panic!("frame {k}: {:?}", res.status));
            assert!(
                (r.u - want.0).hypot(r.v - want.1) < 0.5,
                "frame {k}: ({}, {}) vs {want:?}",
                r.u,
                r.v
            );
        }
    }
    // A hint where no robot is: nothing is acquired (rather than the wrong blob).
    let mut tr = Tracker::new(params()).unwrap();
    let far = tr.params().calibration(H).image_to_world(400.0, 20.0);
    tr.set_start_hint(far, 50.0);
    let res = tr.update(&frame(0, vec![robot(a.0, a.1, 0.3)]));
    assert!(res.robot.is_none(), "{:?}", res.status);
}
