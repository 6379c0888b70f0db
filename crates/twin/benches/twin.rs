//! Simulated seconds per wall-clock second of a 120-s twin run (targets: ≥ 50× with the
//! full camera renderer, ≥ 2000× with the ideal sensor). Prints one line per sensor.
//!
//! The run: docs/physics.md defaults (all disturbances on), the robot driven by a rotating field at
//! 8 Hz, 10 mT whose heading turns at 0.1 rad/s (a 200-µm circle), one field-program command per
//! camera frame (as the supervisor does), three obstacles in view.
//! Run: `cargo bench -p helinav-twin --bench twin`.

use helinav_actuation::{rotating_field_program, world_um_to_m};
use helinav_core::{FrameContent, Plant, Shape};
use helinav_twin::{CameraParams, SensorKind, Twin, TwinConfig, World};
use std::f64::consts::TAU;
use std::time::Instant;

/// CPU time of the calling thread, s (Linux `/proc/thread-self/schedstat`, ns on CPU); `None`
/// elsewhere. The machine is shared, so CPU time is the fairer measure of the twin's cost.
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Runs `seconds` of simulated time; returns (speed-up over the whole loop, speed-up of the
/// twin's own calls (`command_program` + `next_frame`) only, speed-up per CPU second of the
/// whole loop, mean window pixels).
fn run(sensor: SensorKind, seconds: f64) -> (f64, f64, f64, usize) {
    let cfg = TwinConfig {
        camera: CameraParams {
            sensor,
            ..CameraParams::default()
        },
        world: World {
            obstacles: vec![
                Shape::Circle {
                    center: [500.0, 500.0],
                    radius: 60.0,
                },
                Shape::Rect {
                    min: [1200.0, 300.0],
                    max: [1300.0, 900.0],
                },
                Shape::Polygon {
                    vertices: vec![[300.0, 1000.0], [450.0, 1050.0], [350.0, 1200.0]],
                },
            ],
            ..World::default()
        },
        start: [880.0, 460.0],
        seed: 3,
        ..TwinConfig::default()
    };
    let mut twin = Twin::new(cfg).unwrap();
    let centre = twin.config().world.center_um();
    let tau = twin.config().actuation.coil_tau_ms * 1e-3;
    let frames = (seconds * twin.config().camera.fps).round() as usize;
    let (mut phase, f_hz) = (0.0f64, 8.0);
    let per = twin.frame_period_s();
    let mut pixels = 0usize;
    let t0 = Instant::now();
    let cpu0 = thread_cpu_s();
    let mut in_twin = 0.0;
    for k in 0..frames {
        let t = k as f64 * per;
        let heading = 0.1 * t;
        // The supervisor would use its estimate; the bench uses the truth for simplicity.
        let p = world_um_to_m(twin.truth().body_center_um, centre, 0.0);
        let t_cmd = twin.time_s();
        let cmd = rotating_field_program(
            twin.coil_system(),
            &p,
            heading,
            0.0,
            10.0,
            f_hz,
            t_cmd,
            phase,
            tau,
        )
        .unwrap();
        let t1 = Instant::now();
        twin.command_program(&cmd.program).unwrap();
        let f = twin.next_frame().unwrap();
        in_twin += t1.elapsed().as_secs_f64();
        phase = (phase + TAU * f_hz * per).rem_euclid(TAU);
        if let FrameContent::Image(im) = &f.content {
            pixels += (im.window.width() * im.window.height()) as usize;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = match (cpu0, thread_cpu_s()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => f64::NAN,
    };
    (
        seconds / wall,
        seconds / in_twin,
        seconds / cpu,
        pixels / frames.max(1),
    )
}

fn main() {
    let secs = 120.0;
    // `HELINAV_TWIN_BENCH=ideal|vision` runs one sensor only (for profiling).
    let only = std::env::var("HELINAV_TWIN_BENCH").unwrap_or_default();
    // Warm-up (page faults, caches).
    run(SensorKind::Ideal, 5.0);
    if only != "vision" {
        let (all, twin, cpu, _) = run(SensorKind::Ideal, secs);
        println!(
            "twin 120 s run, ideal sensor : {twin:8.0}x real time in the twin, {all:8.0}x with the \
             per-frame field allocation, {cpu:8.0}x per CPU second (target >= 2000x)"
        );
    }
    if only != "ideal" {
        let (all, twin, cpu, px) = run(SensorKind::Vision, secs);
        println!(
            "twin 120 s run, vision camera: {twin:8.1}x real time in the twin, {all:8.1}x with the \
             per-frame field allocation, {cpu:8.1}x per CPU second (target >= 50x), mean window \
             {px} px"
        );
    }
}
