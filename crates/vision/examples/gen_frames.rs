//! Writes frames rendered by the digital twin's camera (`helinav_twin::render`, default
//! camera: 0.86 µm/px, blur σ 1.2 px, noise 0.02) as PNG, with the true robot centre.
//!
//! `cargo run --release -p helinav-vision --example gen_frames -- fixtures DIR`: the small
//! windows of the OpenCV cross-check (committed under `tests/fixtures`).
//! `cargo run --release -p helinav-vision --example gen_frames -- bench DIR`: three full
//! 2048×1536 frames for `tools/bench_vision.sh`.
//! `cargo run --release -p helinav-vision --example gen_frames -- shapes DIR`: three full
//! 2048×1536 frames of non-round obstacles (rectangles, a triangle, an L and a U of three
//! touching rectangles, beside two discs), for the cost of their outlines (`cpu_time DIR`).
//! Both write `DIR/truth.json` (robot centre u, v in the written image's pixels, heading).

use std::path::Path;

use helinav_core::{Calibration, Shape};
use helinav_twin::{CameraParams, Region, RobotPose, Scene, render};
use rand::SeedableRng;
use rand_pcg::Pcg64;

fn robot(x: f64, y: f64, h: f64) -> RobotPose {
    RobotPose {
        center_um: [x, y],
        heading_rad: h,
        length_um: 75.0,
        width_um: 31.0,
    }
}

fn disc(x: f64, y: f64, r: f64) -> Shape {
    Shape::Circle {
        center: [x, y],
        radius: r,
    }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
    Shape::Rect {
        min: [x0, y0],
        max: [x1, y1],
    }
}

/// Non-round obstacles shifted by `d` µm: a U of three touching rectangles (the dock of
/// `u-dock`), an L polygon, a triangle, two rectangles and two discs.
fn shapes_scene(d: [f64; 2]) -> Vec<Shape> {
    let mv = |s: Shape| s.translated(d);
    vec![
        mv(rect(900.0, 300.0, 940.0, 900.0)),
        mv(rect(900.0, 300.0, 1300.0, 340.0)),
        mv(rect(1260.0, 300.0, 1300.0, 900.0)),
        mv(Shape::Polygon {
            vertices: vec![
                [200.0, 900.0],
                [500.0, 900.0],
                [500.0, 950.0],
                [260.0, 950.0],
                [260.0, 1150.0],
                [200.0, 1150.0],
            ],
        }),
        mv(Shape::Polygon {
            vertices: vec![[150.0, 150.0], [380.0, 180.0], [230.0, 330.0]],
        }),
        mv(rect(1450.0, 700.0, 1520.0, 1100.0)),
        mv(rect(550.0, 200.0, 800.0, 240.0)),
        mv(disc(1500.0, 250.0, 60.0)),
        mv(disc(650.0, 1150.0, 35.0)),
    ]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 || !["fixtures", "bench", "shapes"].contains(&args[1].as_str()) {
        eprintln!("usage: gen_frames fixtures|bench|shapes DIR");
        std::process::exit(2);
    }
    let dir = Path::new(&args[2]);
    std::fs::create_dir_all(dir).expect("create output dir");
    let cam = CameraParams::default();
    let cal = Calibration::new(cam.pixel_um, cam.height_px);
    // (file, robot, obstacles, region)
    type Shot = (String, RobotPose, Vec<Shape>, Region);
    let win = |x: f64, y: f64, w: f64, h: f64| {
        Region::around_world_box(
            &cam,
            &cal,
            [x - w / 2.0, y - h / 2.0, x + w / 2.0, y + h / 2.0],
        )
    };
    let shots: Vec<Shot> = if args[1] == "fixtures" {
        vec![
            (
                "robot_alone.png".into(),
                robot(412.37, 603.61, 0.61),
                vec![],
                win(412.0, 603.0, 180.0, 140.0),
            ),
            (
                "robot_and_obstacles.png".into(),
                robot(800.2, 500.9, -1.31),
                vec![disc(905.0, 560.0, 40.0), disc(910.0, 440.0, 16.0)],
                win(860.0, 500.0, 260.0, 200.0),
            ),
            (
                "robot_vertical_near_obstacle.png".into(),
                robot(1200.5, 900.25, 1.5608),
                vec![disc(1275.0, 890.0, 34.0)],
                win(1240.0, 900.0, 200.0, 170.0),
            ),
        ]
    } else if args[1] == "shapes" {
        (0..3u64)
            .map(|k| {
                let d = [-40.0 * k as f64, 30.0 * k as f64];
                (
                    format!("shapes{k}.png"),
                    robot(650.0 + 20.0 * k as f64, 600.0, 0.3 + k as f64),
                    shapes_scene(d),
                    Region::Full,
                )
            })
            .collect()
    } else {
        (0..3u64)
            .map(|k| {
                let (rx, ry) = (600.0 + 270.0 * k as f64, 430.0 + 170.0 * k as f64);
                let mut obstacles = Vec::new();
                for j in 0..8u64 {
                    let x = 130.0 + ((j * 450 + k * 83) % 1500) as f64;
                    let y = 130.0 + ((j * 267 + k * 45) % 1060) as f64;
                    let r = 22.0 + ((j * 31 + k * 9) % 60) as f64;
                    if (x - rx).hypot(y - ry) > r + 70.0 {
                        obstacles.push(disc(x, y, r));
                    }
                }
                (
                    format!("frame{k}.png"),
                    robot(rx, ry, 0.4 + k as f64),
                    obstacles,
                    Region::Full,
                )
            })
            .collect()
    };
    let mut truth = Vec::new();
    for (k, (name, pose, obstacles, region)) in shots.iter().enumerate() {
        let scene = Scene {
            robot: Some(*pose),
            obstacles,
            map: None,
        };
        let f = render(
            &cam,
            &cal,
            &scene,
            *region,
            &mut Pcg64::seed_from_u64(500 + k as u64),
        );
        f.window.save(dir.join(name)).expect("write PNG");
        let (u, v) = cal.world_to_image(pose.center_um);
        // Truth in the saved window's own pixel coordinates.
        let (u, v) = (u - f.origin_px.0 as f64, v - f.origin_px.1 as f64);
        truth.push(format!(
            "{{\"file\": \"{name}\", \"u\": {u}, \"v\": {v}, \"heading_rad\": {}}}",
            pose.heading_rad
        ));
        eprintln!(
            "wrote {} ({}×{})",
            dir.join(name).display(),
            f.window.width(),
            f.window.height()
        );
    }
    std::fs::write(
        dir.join("truth.json"),
        format!("[{}]\n", truth.join(",\n ")),
    )
    .expect("write truth.json");
}
