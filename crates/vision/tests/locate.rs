//! `locate` on frames of known truth (the reference renderer of `common`): sub-pixel
//! centroid, heading, axis lengths, obstacles, no robot, touching blobs, corrupt frames.

mod common;

use common::*;
use helinav_core::ImageFrame;
use helinav_vision::{VisionError, VisionParams, locate};

fn params() -> VisionParams {
    VisionParams {
        blur_sigma_px: BLUR,
        ..VisionParams::default()
    }
}

#[test]
fn exact_coverage_ellipse_is_measured_exactly() {
    // No blur, no noise: the weighted moments are those of the continuous ellipse.
    for (k, &(cu, cv, h)) in [(60.3, 55.7, 0.3), (71.81, 64.02, -1.2), (64.5, 60.5, 1.5)]
        .iter()
        .enumerate()
    {
        let img = Scene::new(140, 120, vec![robot(cu, cv, h)], k as u64)
            .clean()
            .render();
        let p = VisionParams::default();
        let l = locate(&ImageFrame::full(img), &p).unwrap();
        let r = l.robot.expect("robot found");
        assert!(
            (r.u - cu).abs() < 0.01 && (r.v - cv).abs() < 0.01,
            "{r:?} vs ({cu}, {cv})"
        );
        assert!(
            axis_error(r.axis_rad, h) < 1e-3,
            "axis {} vs {h}",
            r.axis_rad
        );
        // Quantisation to 8 bits and the pixel grid: lengths within 1 %.
        assert!(
            (r.length_px / ROBOT_L - 1.0).abs() < 0.01,
            "length {}",
            r.length_px
        );
        assert!(
            (r.width_px / ROBOT_W - 1.0).abs() < 0.01,
            "width {}",
            r.width_px
        );
        assert!((r.area_px / (std::f64::consts::FRAC_PI_4 * ROBOT_L * ROBOT_W) - 1.0).abs() < 0.01);
        assert!(l.obstacles.is_empty());
        assert!(
            r.axis_rad > -std::f64::consts::FRAC_PI_2 && r.axis_rad <= std::f64::consts::FRAC_PI_2
        );
    }
}

#[test]
fn centroid_and_heading_at_the_default_noise() {
    // Blur σ = 1 px and pixel noise 0.02 of full scale: ≤ 0.1 px and ≤ 0.01 rad.
    let p = params();
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..12u64 {
        let h = -3.0 + 0.53 * k as f64;
        let cu = 100.0 + 0.137 * k as f64;
        let cv = 90.0 + 0.291 * k as f64;
        let img = Scene::new(200, 180, vec![robot(cu, cv, h)], 100 + k).render();
        let l = locate(&ImageFrame::full(img), &p).unwrap();
        let r = l.robot.expect("robot found");
        let e = (r.u - cu).hypot(r.v - cv);
        worst.0 = worst.0.max(e);
        worst.1 = worst.1.max(axis_error(r.axis_rad, h));
        let cal = p.calibration(180);
        let w = cal.image_to_world(cu, cv);
        assert!((r.x_um - w[0]).hypot(r.y_um - w[1]) < 0.1 * p.pixel_um);
        assert!(
            (r.length_px / ROBOT_L - 1.0).abs() < 0.03,
            "length {}",
            r.length_px
        );
        assert!(
            (r.width_px / ROBOT_W - 1.0).abs() < 0.05,
            "width {}",
            r.width_px
        );
    }
    assert!(worst.0 <= 0.1, "worst centroid error {} px", worst.0);
    assert!(worst.1 <= 0.01, "worst heading error {} rad", worst.1);
}

#[test]
fn obstacles_are_found_with_centre_and_radius() {
    let p = params();
    let discs = [
        (300.4, 200.2, 60.0),
        (120.7, 330.9, 35.5),
        (480.0, 90.3, 20.2),
    ];
    let mut shapes: Vec<Shape> = discs.iter().map(|&(u, v, r)| disc(u, v, r)).collect();
    shapes.push(robot(150.0, 120.0, 0.7));
    let img = Scene::new(600, 420, shapes, 7).render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    let r = l.robot.expect("robot");
    assert!((r.u - 150.0).hypot(r.v - 120.0) < 0.1);
    assert_eq!(l.obstacles.len(), 3);
    for &(u, v, rad) in &discs {
        let o = l
            .obstacles
            .iter()
            .find(|o| (o.u - u).hypot(o.v - v) < 1.0)
            .unwrap_or_else(|| panic!("no obstacle at ({u}, {v}): {:?}", l.obstacles));
        assert!(
            (o.radius_px - rad).abs() < 0.5,
            "radius {} vs {rad}",
            o.radius_px
        );
        assert!(o.is_round() && !o.ambiguous && !o.clipped);
    }
}

#[test]
fn no_robot_gives_none() {
    let p = params();
    let img = Scene::new(300, 200, vec![disc(100.0, 100.0, 40.0)], 3).render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    assert!(l.robot.is_none());
    assert_eq!(l.obstacles.len(), 1);
    // An empty frame: nothing at all.
    let img = Scene::new(300, 200, vec![], 4).render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    assert!(l.robot.is_none() && l.obstacles.is_empty());
}

#[test]
fn robot_touching_an_obstacle_is_separated() {
    // The robot's tip overlaps a disc by 6 px: one dark region with a neck.
    let p = params();
    let (cu, cv, h) = (150.0, 150.0, 0.0);
    let r_disc = 50.0;
    let du = 0.5 * ROBOT_L + r_disc - 6.0;
    let img = Scene::new(
        320,
        300,
        vec![robot(cu, cv, h), disc(cu + du, cv, r_disc)],
        11,
    )
    .render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    let r = l.robot.expect("robot separated from the obstacle");
    assert!(r.separated);
    assert!((r.u - cu).hypot(r.v - cv) < 3.0, "{r:?}");
    assert!(axis_error(r.axis_rad, h) < 0.05);
    assert_eq!(l.obstacles.len(), 1);
    let o = &l.obstacles[0];
    assert!((o.u - (cu + du)).hypot(o.v - cv) < 3.0, "{o:?}");
}

#[test]
fn robot_deep_in_an_obstacle_is_ambiguous_not_merged() {
    // Half the robot inside a disc: no neck to split at. The merged blob is not reported
    // as the robot, and it is flagged ambiguous.
    let p = params();
    let (cu, cv, h) = (150.0, 150.0, 0.9);
    let r_disc = 45.0;
    let d = r_disc + 0.05 * ROBOT_L;
    let img = Scene::new(
        320,
        300,
        vec![
            robot(cu, cv, h),
            disc(cu + d * h.cos(), cv - d * h.sin(), r_disc),
        ],
        12,
    )
    .render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    assert!(l.robot.is_none(), "{:?}", l.robot);
    assert!(l.ambiguous);
    assert!(l.obstacles.iter().any(|o| o.ambiguous));
}

#[test]
fn corrupt_frames_are_errors_not_panics() {
    let p = params();
    let black = image::GrayImage::new(64, 48);
    assert!(matches!(
        locate(&ImageFrame::full(black), &p),
        Err(VisionError::Corrupt(_))
    ));
    // Uniform random noise has no background.
    let noise = image::GrayImage::from_fn(64, 48, |x, y| {
        image::Luma([((x * 7919 + y * 104729) % 251) as u8])
    });
    assert!(matches!(
        locate(&ImageFrame::full(noise), &p),
        Err(VisionError::Corrupt(_))
    ));
    // A window outside its sensor.
    let mut f = ImageFrame::full(image::GrayImage::new(10, 10));
    f.origin_px = (5, 5);
    assert!(matches!(locate(&f, &p), Err(VisionError::Corrupt(_))));
}

#[test]
fn otsu_and_fixed_thresholds_agree_with_the_background_mode() {
    let img = Scene::new(
        300,
        240,
        vec![robot(120.0, 100.0, 0.4), disc(230.0, 170.0, 40.0)],
        21,
    )
    .render();
    let f = ImageFrame::full(img);
    let base = locate(&f, &params()).unwrap().robot.unwrap();
    for t in [
        helinav_vision::ThresholdMode::Otsu,
        helinav_vision::ThresholdMode::Fixed(130),
    ] {
        let p = VisionParams {
            threshold: t,
            ..params()
        };
        let r = locate(&f, &p).unwrap().robot.unwrap();
        assert!((r.u - base.u).hypot(r.v - base.v) < 0.05, "{t:?}");
    }
}

#[test]
fn a_window_of_the_sensor_is_located_in_full_frame_coordinates() {
    let img = Scene::new(400, 300, vec![robot(250.3, 180.6, -0.4)], 5).render();
    let sub = image::imageops::crop_imm(&img, 150, 100, 200, 150).to_image();
    let f = ImageFrame {
        width_px: 400,
        height_px: 300,
        origin_px: (150, 100),
        window: sub,
        fill: 255,
        binning: 1,
    };
    let r = locate(&f, &params()).unwrap().robot.unwrap();
    assert!((r.u - 250.3).hypot(r.v - 180.6) < 0.1, "{r:?}");
}

#[test]
fn a_frame_of_thousands_of_specks_is_located_blob_by_blob() {
    // 2 992 small obstacles on a 16 px grid (each 7 px across, rings of neighbours within reach
    // of each other: the neighbour search of every blob finds its eight neighbours), the robot
    // in a clear patch. Comparing every blob with every other was quadratic in the count
    // (docs/vision.md); the spatial hash keeps this frame near-linear, and every blob is found.
    let p = params();
    let (w, h, pitch) = (1024u32, 768u32, 16.0);
    let (ru, rv) = (512.3, 384.6);
    let mut centres = Vec::new();
    for j in 0..(h as usize / 16) {
        for i in 0..(w as usize / 16) {
            let (u, v) = (8.0 + pitch * i as f64 + 0.25, 8.0 + pitch * j as f64 + 0.4);
            if (u - ru).hypot(v - rv) > 80.0 {
                centres.push((u, v));
            }
        }
    }
    let mut shapes: Vec<Shape> = centres.iter().map(|&(u, v)| disc(u, v, 3.5)).collect();
    shapes.push(robot(ru, rv, 0.4));
    let img = Scene::new(w, h, shapes, 11).render();
    let l = locate(&ImageFrame::full(img), &p).unwrap();
    let r = l.robot.expect("robot among the specks");
    assert!(
        (r.u - ru).hypot(r.v - rv) < 0.1,
        "robot at ({}, {})",
        r.u,
        r.v
    );
    assert_eq!(l.obstacles.len(), centres.len());
    // Each obstacle is one speck, each speck one obstacle: the grid cell of its centre.
    let mut seen = std::collections::HashSet::new();
    for o in &l.obstacles {
        let (i, j) = ((o.u / pitch).floor() as i64, (o.v / pitch).floor() as i64);
        let (u, v) = (8.0 + pitch * i as f64 + 0.25, 8.0 + pitch * j as f64 + 0.4);
        // Measured: centre error ≤ 0.25 px (mean 0.08); radius 3.8–4.2 px, the blur of a
        // 7 px speck read as a slightly larger disc (never a smaller one).
        assert!(
            (o.u - u).hypot(o.v - v) < 0.35,
            "obstacle at ({}, {})",
            o.u,
            o.v
        );
        assert!((3.5..4.4).contains(&o.radius_px), "radius {}", o.radius_px);
        assert!(seen.insert((i, j)), "speck ({i}, {j}) found twice");
    }
}
