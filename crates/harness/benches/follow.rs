//! Closed-loop speed: the curve scenario (docs/physics.md defaults) with the ideal sensor and with
//! rendered frames + the vision tracker. Prints simulated seconds per wall second and the
//! per-frame compute time (tracking, control, field, allocation: p50 / p99).
//!
//! `cargo bench -p helinav-supervisor --bench follow`

use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_twin::SensorKind;
use std::path::Path;
use std::time::Instant;

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/curve.toml");
    let sc = Scenario::load(&path).expect("curve scenario");
    println!("| sensor | simulated s | wall s | × real time | frame p50 ms | frame p99 ms |");
    println!("|---|---|---|---|---|---|");
    for sensor in [SensorKind::Ideal, SensorKind::Vision] {
        let opts = RunOptions {
            sensor: Some(sensor),
            ..Default::default()
        };
        let t0 = Instant::now();
        let r = run_scenario(&sc, &opts).expect("run");
        let wall = t0.elapsed().as_secs_f64();
        let m = &r.outcome.metrics;
        println!(
            "| {} | {:.1} | {:.2} | {:.0} | {:.3} | {:.3} |",
            m.sensor,
            m.time_s,
            wall,
            m.time_s / wall,
            m.frame_compute_p50_ms,
            m.frame_compute_p99_ms
        );
    }
}
