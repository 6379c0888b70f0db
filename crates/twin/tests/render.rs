//! The camera renderer against closed-form truth: the intensity-weighted centroid of the
//! rendered ellipse equals the true position within 0.05 px (noise off), its second moments
//! give the body's heading and the ellipse's axes, a window equals the same pixels of a full
//! frame, obstacles are drawn where they are, and pixel noise has the configured σ.

use helinav_core::{Calibration, ImageFrame, Shape};
use helinav_planning::OccupancyGrid;
use helinav_twin::{CameraParams, Region, RobotPose, Scene, WorldMap, render};
use rand::SeedableRng;
use rand_pcg::Pcg64;

fn quiet_cam() -> CameraParams {
    CameraParams {
        pixel_noise: 0.0,
        ..CameraParams::default()
    }
}

/// Darkness-weighted moments over the window: (m00, ū, v̄, μ20, μ11, μ02).
fn moments(f: &ImageFrame) -> (f64, f64, f64, f64, f64, f64) {
    let bg = f.fill as f64;
    let (ox, oy) = f.origin_px;
    let (mut m0, mut mu, mut mv) = (0.0, 0.0, 0.0);
    let mut pts = Vec::new();
    for (x, y, p) in f.window.enumerate_pixels() {
        let w = (bg - p.0[0] as f64).max(0.0);
        if w > 0.0 {
            let (u, v) = ((x + ox) as f64, (y + oy) as f64);
            m0 += w;
            mu += w * u;
            mv += w * v;
            pts.push((u, v, w));
        }
    }
    let (cu, cv) = (mu / m0, mv / m0);
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for (u, v, w) in pts {
        a += w * (u - cu) * (u - cu);
        b += w * (u - cu) * (v - cv);
        c += w * (v - cv) * (v - cv);
    }
    (m0, cu, cv, a / m0, b / m0, c / m0)
}

fn window_around(cam: &CameraParams, calib: &Calibration, c: [f64; 2]) -> Region {
    Region::around_world_box(
        cam,
        calib,
        [c[0] - 80.0, c[1] - 80.0, c[0] + 80.0, c[1] + 80.0],
    )
}

#[test]
fn ellipse_centroid_within_0_05_px_and_axes_from_moments() {
    let cam = quiet_cam();
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(1);
    let mut worst: f64 = 0.0;
    for i in 0..40 {
        // Sub-pixel positions and headings all around.
        let x = 300.0 + 13.37 * i as f64 + 0.123 * (i * i) as f64;
        let y = 200.0 + 17.91 * i as f64;
        let h = -3.1 + 0.157 * i as f64;
        let pose = RobotPose {
            center_um: [x, y],
            heading_rad: h,
            length_um: 75.0,
            width_um: 31.0,
        };
        let scene = Scene {
            robot: Some(pose),
            obstacles: &[],
            map: None,
        };
        let f = render(
            &cam,
            &calib,
            &scene,
            window_around(&cam, &calib, [x, y]),
            &mut rng,
        );
        let (m0, cu, cv, mu20, mu11, mu02) = moments(&f);
        let (tu, tv) = calib.world_to_image([x, y]);
        let err = (cu - tu).hypot(cv - tv);
        worst = worst.max(err);
        assert!(err < 0.05, "pose {i}: centroid error {err} px");
        // Area: darkness sum = contrast·255·area (blur preserves the integral).
        let contrast = (cam.background_level - cam.robot_level) * 255.0;
        let area_px = std::f64::consts::PI * 37.5 * 15.5 / (0.86 * 0.86);
        assert!(
            (m0 / contrast - area_px).abs() < 0.005 * area_px,
            "area {}",
            m0 / contrast
        );
        // Orientation from second moments (image v is down: heading = −½·atan2(2μ11, μ20−μ02)).
        let theta = -0.5 * (2.0 * mu11).atan2(mu20 - mu02);
        let mut d = (theta - h).rem_euclid(std::f64::consts::PI);
        if d > std::f64::consts::PI / 2.0 {
            d -= std::f64::consts::PI;
        }
        assert!(d.abs() < 2e-3, "pose {i}: axis {theta} vs {h}");
        // Major-axis variance: a²/4 + σ_blur² for a uniform ellipse.
        let l1 = 0.5 * (mu20 + mu02) + (0.25 * (mu20 - mu02).powi(2) + mu11 * mu11).sqrt();
        let a_px = 37.5 / 0.86;
        let expect = a_px * a_px / 4.0 + cam.blur_sigma_px.powi(2);
        assert!((l1 - expect).abs() < 0.01 * expect, "λ1 {l1} vs {expect}");
    }
    assert!(worst > 0.0);
    eprintln!("worst rendered-centroid error over 40 poses: {worst:.5} px");
}

#[test]
fn a_window_is_the_same_pixels_as_the_full_frame() {
    let cam = quiet_cam();
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(2);
    let obstacles = vec![
        Shape::Circle {
            center: [620.0, 400.0],
            radius: 30.0,
        },
        Shape::Polygon {
            vertices: vec![[500.0, 300.0], [560.0, 320.0], [530.0, 370.0]],
        },
    ];
    let scene = Scene {
        robot: Some(RobotPose {
            center_um: [555.3, 402.7],
            heading_rad: 0.9,
            length_um: 75.0,
            width_um: 31.0,
        }),
        obstacles: &obstacles,
        map: None,
    };
    let full = render(&cam, &calib, &scene, Region::Full, &mut rng);
    assert!(full.is_full());
    let win = render(
        &cam,
        &calib,
        &scene,
        window_around(&cam, &calib, [555.0, 400.0]),
        &mut rng,
    );
    assert!(!win.is_full());
    let (ox, oy) = win.origin_px;
    for (x, y, p) in win.window.enumerate_pixels() {
        assert_eq!(
            p.0[0],
            full.get(x + ox, y + oy),
            "pixel ({}, {})",
            x + ox,
            y + oy
        );
    }
    // Outside the window the frame reads the background.
    assert_eq!(win.get(0, 0), full.get(0, 0));
}

#[test]
fn obstacles_are_drawn_where_they_are() {
    let cam = quiet_cam();
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(3);
    let disc = Shape::Circle {
        center: [900.0, 1000.0],
        radius: 50.0,
    };
    let obstacles = [disc];
    let scene = Scene {
        robot: None,
        obstacles: &obstacles,
        map: None,
    };
    let f = render(
        &cam,
        &calib,
        &scene,
        window_around(&cam, &calib, [900.0, 1000.0]),
        &mut rng,
    );
    let (m0, cu, cv, mu20, _, mu02) = moments(&f);
    let (tu, tv) = calib.world_to_image([900.0, 1000.0]);
    assert!((cu - tu).abs() < 0.02 && (cv - tv).abs() < 0.02);
    let r_px = 50.0 / 0.86;
    let contrast = (cam.background_level - cam.obstacle_level) * 255.0;
    let area = std::f64::consts::PI * r_px * r_px;
    assert!((m0 / contrast - area).abs() < 0.005 * area);
    // A uniform disc: variance r²/4 per axis (+ blur σ²).
    let expect = r_px * r_px / 4.0 + cam.blur_sigma_px.powi(2);
    assert!((mu20 - expect).abs() < 0.01 * expect && (mu02 - expect).abs() < 0.01 * expect);
    // The inside reads the obstacle level, the far outside the background.
    let (u, v) = (tu.round() as u32, tv.round() as u32);
    assert_eq!(f.get(u, v), (cam.obstacle_level * 255.0).round() as u8);
    assert_eq!(
        f.get(u + 80, v),
        (cam.background_level * 255.0).round() as u8
    );
}

#[test]
fn map_cells_render_as_their_squares() {
    // A 20-µm map with one blocked 2 × 3 block: same image as the equivalent rectangle.
    let cam = quiet_cam();
    let calib = cam.calibration();
    let mut grid = OccupancyGrid::new(40, 30, 20.0).unwrap();
    for r in 10..13 {
        for c in 20..22 {
            grid.set_blocked(c, r, true);
        }
    }
    let map = WorldMap::new(grid);
    // Rows 10–12 of 30 → y ∈ [340, 400]; columns 20–21 → x ∈ [400, 440].
    let rect = [Shape::Rect {
        min: [400.0, 340.0],
        max: [440.0, 400.0],
    }];
    let region = window_around(&cam, &calib, [420.0, 370.0]);
    let mut rng = Pcg64::seed_from_u64(4);
    let a = render(
        &cam,
        &calib,
        &Scene {
            robot: None,
            obstacles: &[],
            map: Some(&map),
        },
        region,
        &mut rng,
    );
    let b = render(
        &cam,
        &calib,
        &Scene {
            robot: None,
            obstacles: &rect,
            map: None,
        },
        region,
        &mut rng,
    );
    let diff = a
        .window
        .pixels()
        .zip(b.window.pixels())
        .map(|(p, q)| (p.0[0] as i32 - q.0[0] as i32).abs())
        .max()
        .unwrap();
    assert!(diff <= 1, "max pixel difference {diff}");
}

#[test]
fn pixel_noise_has_the_configured_sigma() {
    let cam = CameraParams {
        pixel_noise: 0.02,
        ..CameraParams::default()
    };
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(5);
    let scene = Scene {
        robot: None,
        obstacles: &[],
        map: None,
    };
    let f = render(
        &cam,
        &calib,
        &scene,
        Region::Window {
            u0: 100,
            v0: 100,
            width: 300,
            height: 300,
        },
        &mut rng,
    );
    let n = (300 * 300) as f64;
    let vals: Vec<f64> = f.window.pixels().map(|p| p.0[0] as f64).collect();
    let mean = vals.iter().sum::<f64>() / n;
    let var = vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    // σ = 5.1 grey levels, plus the rounding's 1/12.
    let expect = (0.02f64 * 255.0).powi(2) + 1.0 / 12.0;
    assert!(
        (var - expect).abs() < 0.03 * expect,
        "variance {var} vs {expect}"
    );
    assert!((mean - 0.85 * 255.0).abs() < 0.1);
}

/// A binned frame is rendered directly at the coarse resolution; it must equal the k × k
/// average of a full-resolution render of the same scene (both noise-free) to within 12 % of
/// the robot's contrast (20 gray levels) on edge pixels, where the blur is discretised on the
/// coarser grid, and to < 0.05 gray levels on average over the frame (flat background and
/// interiors agree to the rounding). Timing is printed, not asserted.
#[test]
fn a_binned_frame_is_the_block_average_of_a_full_render() {
    use helinav_twin::render_binned;
    let cam = quiet_cam();
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(5);
    let obstacles = vec![
        Shape::Circle {
            center: [620.0, 400.0],
            radius: 60.0,
        },
        Shape::Rect {
            min: [1200.0, 900.0],
            max: [1330.0, 1010.0],
        },
    ];
    let scene = Scene {
        robot: Some(RobotPose {
            center_um: [855.3, 702.7],
            heading_rad: 0.4,
            length_um: 75.0,
            width_um: 31.0,
        }),
        obstacles: &obstacles,
        map: None,
    };
    let full = render(&cam, &calib, &scene, Region::Full, &mut rng);
    for k in [2u32, 4, 5] {
        let t0 = std::time::Instant::now();
        let b = render_binned(&cam, &calib, &scene, k, &mut rng);
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        assert_eq!(b.binning, k);
        assert_eq!((b.width_px, b.height_px, b.origin_px), (2048, 1536, (0, 0)));
        assert_eq!((b.window.width(), b.window.height()), (2048 / k, 1536 / k));
        let (mut worst, mut sum_abs, mut dark_pixels) = (0.0f64, 0.0f64, 0usize);
        for (i, j, p) in b.window.enumerate_pixels() {
            let mut acc = 0.0;
            for dv in 0..k {
                for du in 0..k {
                    acc += full.get(i * k + du, j * k + dv) as f64;
                }
            }
            let mean = acc / (k * k) as f64;
            let d = (p.0[0] as f64 - mean).abs();
            worst = worst.max(d);
            sum_abs += d;
            if mean < 150.0 {
                dark_pixels += 1;
            }
        }
        let n = (b.window.width() * b.window.height()) as f64;
        eprintln!(
            "k = {k}: worst |binned − block mean| {worst:.2} gray levels, mean {:.4}, {ms:.1} ms",
            sum_abs / n
        );
        assert!(dark_pixels > 100, "the scene is in the binned frame");
        assert!(worst <= 20.0, "k = {k}: worst difference {worst}");
        assert!(
            sum_abs / n < 0.05,
            "k = {k}: mean difference {}",
            sum_abs / n
        );
        // Outside the last whole block nothing is read: `get` there reads the fill.
        if 2048 % k != 0 {
            assert_eq!(b.get(2047, 0), b.fill);
        }
    }
}

/// Noise of a binned pixel is that of a mean of k² pixels: σ/k.
#[test]
fn binned_noise_is_that_of_the_block_mean() {
    use helinav_twin::render_binned;
    let cam = CameraParams::default();
    let calib = cam.calibration();
    let mut rng = Pcg64::seed_from_u64(6);
    let scene = Scene {
        robot: None,
        obstacles: &[],
        map: None,
    };
    let b = render_binned(&cam, &calib, &scene, 4, &mut rng);
    let px: Vec<f64> = b.window.pixels().map(|p| p.0[0] as f64).collect();
    let n = px.len() as f64;
    let m = px.iter().sum::<f64>() / n;
    let sd = (px.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt();
    // σ = 0.02·255/4 = 1.275 gray levels, plus the rounding's uniform 1/12 variance.
    let want = (1.275f64.powi(2) + 1.0 / 12.0).sqrt();
    assert!((sd - want).abs() < 0.03, "σ {sd} vs {want}");
}
