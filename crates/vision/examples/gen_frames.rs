//! Writes rendered test frames (the reference renderer of `tests/common`) as PNG.
//!
//! `cargo run --release -p helinav-vision --example gen_frames -- fixtures DIR`: the small
//! frames of the OpenCV cross-check (committed under `tests/fixtures`).
//! `cargo run --release -p helinav-vision --example gen_frames -- bench DIR`: three
//! 2048×1536 frames for `tools/bench_vision.sh`, plus `DIR/truth.json` (robot centres).

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 || !(args[1] == "fixtures" || args[1] == "bench") {
        eprintln!("usage: gen_frames fixtures|bench DIR");
        std::process::exit(2);
    }
    let dir = Path::new(&args[2]);
    std::fs::create_dir_all(dir).expect("create output dir");
    let scenes: Vec<(String, Scene)> = if args[1] == "fixtures" {
        vec![
            (
                "robot_alone.png".into(),
                Scene::new(220, 170, vec![robot(108.37, 83.61, 0.61)], 501),
            ),
            (
                "robot_and_obstacles.png".into(),
                Scene::new(
                    320,
                    240,
                    vec![
                        robot(110.2, 150.9, -1.31),
                        disc(240.6, 80.3, 45.2),
                        disc(250.1, 195.7, 18.4),
                    ],
                    502,
                ),
            ),
            (
                "robot_vertical_near_obstacle.png".into(),
                Scene::new(
                    240,
                    200,
                    vec![robot(70.5, 100.25, 1.5608), disc(160.3, 110.8, 40.0)],
                    503,
                ),
            ),
        ]
    } else {
        (0..3u64)
            .map(|k| {
                let mut shapes = vec![robot(
                    700.0 + 311.7 * k as f64,
                    500.0 + 201.3 * k as f64,
                    0.4 + k as f64,
                )];
                for j in 0..8u64 {
                    let u = 150.0 + ((j * 523 + k * 97) % 1750) as f64;
                    let v = 150.0 + ((j * 311 + k * 53) % 1230) as f64;
                    let r = 25.0 + ((j * 37 + k * 11) % 70) as f64;
                    let far =
                        (u - (700.0 + 311.7 * k as f64)).hypot(v - (500.0 + 201.3 * k as f64));
                    if far > r + 80.0 {
                        shapes.push(disc(u, v, r));
                    }
                }
                (
                    format!("frame{k}.png"),
                    Scene::new(2048, 1536, shapes, 900 + k),
                )
            })
            .collect()
    };
    let mut truth = Vec::new();
    for (name, scene) in &scenes {
        let img = scene.render();
        img.save(dir.join(name)).expect("write PNG");
        if let Some(Shape::Ellipse {
            cu, cv, heading, ..
        }) = scene.shapes.first()
        {
            truth.push(format!(
                "{{\"file\": \"{name}\", \"u\": {cu}, \"v\": {cv}, \"heading_rad\": {heading}}}"
            ));
        }
        eprintln!("wrote {}", dir.join(name).display());
    }
    std::fs::write(
        dir.join("truth.json"),
        format!("[{}]\n", truth.join(",\n ")),
    )
    .expect("write truth.json");
}
