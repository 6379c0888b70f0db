//! Known truth from the digital twin's camera renderer (`helinav_twin::render`, the frames the
//! supervisor's vision loop sees), at the twin's default camera: 0.86 µm/px, blur σ 1.2 px,
//! pixel noise 0.02 of full scale, 16 sub-scanlines of anti-aliasing. Requirements:
//! centroid ≤ 0.1 px, heading ≤ 0.01 rad, obstacle centres ≤ 1 px, `robot: None` without a
//! robot, touching blobs separated or flagged, tracking through the twin's windows.

use helinav_core::{Calibration, Frame, FrameContent, ImageFrame, Shape};
use helinav_twin::{CameraParams, Region, RobotPose, Scene, render, render_binned};
use helinav_vision::hull::polygon_area;
use helinav_vision::outline::is_simple;
use helinav_vision::{TrackStatus, Tracker, VisionParams, locate};
use rand::SeedableRng;
use rand_pcg::Pcg64;

fn cam() -> CameraParams {
    CameraParams::default()
}

fn calib(c: &CameraParams) -> Calibration {
    Calibration::new(c.pixel_um, c.height_px)
}

fn pose(x: f64, y: f64, h: f64) -> RobotPose {
    RobotPose {
        center_um: [x, y],
        heading_rad: h,
        length_um: 75.0,
        width_um: 31.0,
    }
}

/// A window of `half_um` around (x, y) (the twin renders windows around the robot too).
fn window(c: &CameraParams, cal: &Calibration, x: f64, y: f64, half_um: f64) -> Region {
    Region::around_world_box(c, cal, [x - half_um, y - half_um, x + half_um, y + half_um])
}

fn shoot(robot: Option<RobotPose>, obstacles: &[Shape], region: Region, seed: u64) -> ImageFrame {
    let c = cam();
    let scene = Scene {
        robot,
        obstacles,
        map: None,
    };
    render(
        &c,
        &calib(&c),
        &scene,
        region,
        &mut Pcg64::seed_from_u64(seed),
    )
}

fn axis_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

fn heading_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

#[test]
fn centroid_and_heading_on_twin_frames_at_default_noise() {
    let c = cam();
    let cal = calib(&c);
    let p = VisionParams::default();
    let (mut worst_px, mut worst_rad) = (0.0f64, 0.0f64);
    for k in 0..24u64 {
        let x = 200.0 + 57.31 * k as f64;
        let y = 150.0 + 41.7 * k as f64;
        let h = -3.1 + 0.27 * k as f64;
        let f = shoot(
            Some(pose(x, y, h)),
            &[],
            window(&c, &cal, x, y, 90.0),
            40 + k,
        );
        let l = locate(&f, &p).unwrap();
        let r = l
            .robot
            .unwrap_or_else(|| panic!("pose {k}: robot not found"));
        let (tu, tv) = cal.world_to_image([x, y]);
        let e = (r.u - tu).hypot(r.v - tv);
        worst_px = worst_px.max(e);
        worst_rad = worst_rad.max(axis_error(r.axis_rad, h));
        assert!((r.x_um - x).hypot(r.y_um - y) <= 0.1 * c.pixel_um + 1e-9);
        assert!(
            (r.length_px * c.pixel_um / 75.0 - 1.0).abs() < 0.03,
            "length {}",
            r.length_px
        );
        assert!(
            (r.width_px * c.pixel_um / 31.0 - 1.0).abs() < 0.05,
            "width {}",
            r.width_px
        );
        assert!(l.obstacles.is_empty(), "pose {k}: {:?}", l.obstacles);
    }
    eprintln!(
        "twin frames: worst centroid error {worst_px:.4} px, worst axis error {worst_rad:.5} rad"
    );
    assert!(worst_px <= 0.1, "worst centroid error {worst_px} px");
    assert!(worst_rad <= 0.01, "worst heading error {worst_rad} rad");
}

#[test]
fn full_twin_frame_with_obstacles() {
    let obstacles = vec![
        Shape::Circle {
            center: [600.0, 700.0],
            radius: 80.0,
        },
        Shape::Circle {
            center: [1300.0, 1000.0],
            radius: 50.0,
        },
        Shape::Rect {
            min: [1000.0, 200.0],
            max: [1100.0, 500.0],
        },
    ];
    let f = shoot(Some(pose(300.0, 300.0, 0.8)), &obstacles, Region::Full, 3);
    assert!(f.is_full());
    let c = cam();
    let cal = calib(&c);
    let l = locate(&f, &VisionParams::default()).unwrap();
    // Two worker threads give the very same answer.
    let l2 = locate(
        &f,
        &VisionParams {
            threads: 2,
            ..VisionParams::default()
        },
    )
    .unwrap();
    assert_eq!(l, l2);
    let r = l.robot.expect("robot");
    let (tu, tv) = cal.world_to_image([300.0, 300.0]);
    assert!((r.u - tu).hypot(r.v - tv) < 0.1);
    assert_eq!(l.obstacles.len(), 3, "{:?}", l.obstacles);
    for (center, radius_um) in [
        ([600.0, 700.0], Some(80.0)),
        ([1300.0, 1000.0], Some(50.0)),
        ([1050.0, 350.0], None),
    ] {
        let (u, v) = cal.world_to_image(center);
        let o = l
            .obstacles
            .iter()
            .find(|o| (o.u - u).hypot(o.v - v) <= 1.0)
            .unwrap_or_else(|| panic!("no obstacle within 1 px of {center:?}: {:?}", l.obstacles));
        if let Some(rad) = radius_um {
            assert!(
                (o.radius_px * c.pixel_um - rad).abs() < 1.0,
                "radius {}",
                o.radius_px
            );
            match o.to_shape(&cal) {
                Shape::Circle { center: cw, radius } => {
                    assert!((cw[0] - center[0]).hypot(cw[1] - center[1]) < c.pixel_um);
                    assert!((radius - rad).abs() < 1.0);
                }
                s => panic!("a disc should map to a circle, got {s:?}"),
            }
        } else {
            // The rectangle becomes its outline, which reaches the true corners to within
            // 2.5 px: the dark pixels are those at least half covered, and the blur (σ 1.2 px)
            // rounds a right-angle corner's half-level contour by ≈ 1.3 px.
            let shape = o.to_shape(&cal);
            for corner in [
                [1000.0, 200.0],
                [1100.0, 500.0],
                [1000.0, 500.0],
                [1100.0, 200.0],
            ] {
                let d = shape.signed_distance(corner);
                assert!(d < 2.5 * c.pixel_um, "{corner:?}: {d} µm");
            }
            // And the edges' midpoints to within one pixel.
            for mid in [
                [1050.0, 200.0],
                [1050.0, 500.0],
                [1000.0, 350.0],
                [1100.0, 350.0],
            ] {
                let d = shape.signed_distance(mid).abs();
                assert!(d < c.pixel_um, "{mid:?}: {d} µm");
            }
        }
    }
}

/// The dock of `u-dock`: three touching 40 µm bars, open towards +y, 320 µm wide inside.
fn u_bars() -> Vec<Shape> {
    let rect = |min, max| Shape::Rect { min, max };
    vec![
        rect([900.0, 300.0], [940.0, 900.0]),
        rect([900.0, 300.0], [1300.0, 340.0]),
        rect([1260.0, 300.0], [1300.0, 900.0]),
    ]
}

#[test]
fn a_u_of_touching_rectangles_is_one_concave_outline() {
    // The true U as one polygon (its signed distance is the reference) and its area.
    let truth = Shape::Polygon {
        vertices: vec![
            [900.0, 300.0],
            [1300.0, 300.0],
            [1300.0, 900.0],
            [1260.0, 900.0],
            [1260.0, 340.0],
            [940.0, 340.0],
            [940.0, 900.0],
            [900.0, 900.0],
        ],
    };
    let true_area = 2.0 * 40.0 * 600.0 + 320.0 * 40.0;
    let dock = [1100.0, 600.0];
    let c = cam();
    let cal = calib(&c);
    let bars = u_bars();
    let scene = Scene {
        robot: Some(pose(300.0, 300.0, 0.8)),
        obstacles: &bars,
        map: None,
    };
    // A full frame and the ×4 binned scan the navigation loop sees every 6th frame.
    for k in [1u32, 4] {
        let f = render_binned(
            &c,
            &cal,
            &scene,
            k,
            &mut Pcg64::seed_from_u64(11 + k as u64),
        );
        let l = locate(&f, &VisionParams::default()).unwrap();
        assert!(l.robot.is_some());
        assert_eq!(l.obstacles.len(), 1, "×{k}: one blob, {:?}", l.obstacles);
        let o = &l.obstacles[0];
        let Shape::Polygon { vertices } = o.to_shape(&cal) else {
            panic!("×{k}: a U is not round: {:?}", o.to_shape(&cal));
        };
        let shape = Shape::Polygon {
            vertices: vertices.clone(),
        };
        assert!(is_simple(&vertices), "×{k}: {vertices:?}");
        // Concave: some vertex turns the other way.
        let n = vertices.len();
        let turns: Vec<f64> = (0..n)
            .map(|i| {
                let (a, b, d) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
                (b[0] - a[0]) * (d[1] - b[1]) - (b[1] - a[1]) * (d[0] - b[0])
            })
            .collect();
        assert!(turns.iter().any(|&t| t > 1e-6) && turns.iter().any(|&t| t < -1e-6));
        // Area within 4 % of the true U (measured: +1.6 % at ×1, +3.0 % at ×4): the
        // simplification may pass up to 1 px outside the traced pixels (over a noisy edge
        // pixel, a notch) but only ¼ px inside them, so it errs outwards.
        let a = polygon_area(&vertices);
        assert!(
            (a / true_area - 1.0).abs() < 0.04,
            "×{k}: area {a} µm² of {true_area}"
        );
        // The dock is open: its inside point lies 160 µm from the arms, within the blur's
        // corner rounding and the outline's tolerance (≤ 3 processed pixels) of that.
        let px = k as f64 * c.pixel_um;
        assert!(!shape.contains(dock));
        assert!(
            (shape.signed_distance(dock) - 160.0).abs() < 3.0 * px,
            "×{k}"
        );
        // Every vertex lies on the true outline to within 3 processed pixels, and every
        // true corner within 3 of the estimate's outline.
        for v in &vertices {
            assert!(
                truth.signed_distance(*v).abs() < 3.0 * px,
                "×{k}: vertex {v:?}"
            );
        }
        let Shape::Polygon { vertices: corners } = &truth else {
            unreachable!()
        };
        for q in corners {
            assert!(
                shape.signed_distance(*q).abs() < 3.0 * px,
                "×{k}: corner {q:?}"
            );
        }
        // The convex hull (the shape estimate before outlines) closes the dock.
        let hull: Vec<[f64; 2]> = o
            .hull_px
            .iter()
            .map(|p| cal.image_to_world(p[0], p[1]))
            .collect();
        assert!(Shape::Polygon { vertices: hull }.contains(dock));
        eprintln!("U at ×{k}: {n} vertices, area {a:.0} of {true_area} µm²");
    }
}

#[test]
fn twin_frame_without_robot_gives_none() {
    let obstacles = vec![Shape::Circle {
        center: [500.0, 500.0],
        radius: 60.0,
    }];
    let c = cam();
    let cal = calib(&c);
    let f = shoot(None, &obstacles, window(&c, &cal, 500.0, 500.0, 150.0), 9);
    let l = locate(&f, &VisionParams::default()).unwrap();
    assert!(l.robot.is_none());
    assert_eq!(l.obstacles.len(), 1);
}

#[test]
fn twin_robot_touching_an_obstacle_is_separated() {
    let c = cam();
    let cal = calib(&c);
    // Robot tip 4 µm inside a 60 µm disc.
    let (x, y, h) = (700.0, 600.0, 0.5f64);
    let d = 37.5 + 60.0 - 4.0;
    let obstacles = vec![Shape::Circle {
        center: [x + d * h.cos(), y + d * h.sin()],
        radius: 60.0,
    }];
    let f = shoot(
        Some(pose(x, y, h)),
        &obstacles,
        window(&c, &cal, x + 40.0, y + 30.0, 170.0),
        5,
    );
    let l = locate(&f, &VisionParams::default()).unwrap();
    let r = l.robot.expect("separated robot");
    assert!(r.separated);
    let (tu, tv) = cal.world_to_image([x, y]);
    assert!((r.u - tu).hypot(r.v - tv) < 2.0, "{r:?} vs ({tu}, {tv})");
    assert!(axis_error(r.axis_rad, h) < 0.05);
    assert_eq!(l.obstacles.len(), 1);
}

#[test]
fn tracker_on_twin_windows_resolves_heading_and_velocity() {
    // The robot swims at 20 µm/s along world heading 2.2 rad; the twin renders a window
    // around it each frame (as in its default vision mode).
    let c = cam();
    let cal = calib(&c);
    let (th, speed) = (2.2f64, 20.0);
    let mut tr = Tracker::new(VisionParams::default()).unwrap();
    for k in 0..30u64 {
        let t = k as f64 / c.fps;
        let (x, y) = (900.0 + speed * t * th.cos(), 500.0 + speed * t * th.sin());
        let region = if k == 0 {
            Region::Full
        } else {
            window(&c, &cal, x, y, 37.5 + 40.0)
        };
        let img = shoot(Some(pose(x, y, th)), &[], region, 700 + k);
        let res = tr.update(&Frame {
            index: k,
            t_s: t,
            content: FrameContent::Image(img),
        });
        let r = res
            .robot
            .unwrap_or_else(|| panic!("frame {k}: {:?}", res.status));
        assert!(matches!(
            res.status,
            TrackStatus::Acquired | TrackStatus::Tracked
        ));
        let (tu, tv) = cal.world_to_image([x, y]);
        assert!((r.u - tu).hypot(r.v - tv) < 0.1, "frame {k}");
        if k >= 5 {
            assert!(
                r.heading_resolved && heading_error(r.heading_rad, th) < 0.01,
                "frame {k}: {}",
                r.heading_rad
            );
            let ev = (r.velocity_um_s[0] - speed * th.cos())
                .hypot(r.velocity_um_s[1] - speed * th.sin());
            assert!(ev < 1.0, "frame {k}: velocity {:?}", r.velocity_um_s);
        }
    }
}
