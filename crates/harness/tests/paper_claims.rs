//! The paper's path-following claims at the docs/physics.md defaults (vision sensor,
//! `scenarios/curve.toml`, calibration error on), on seeds 1–3 (the README reports 1–10):
//! `plos-pid-eso` holds steady |E_d| ≤ 1.84 µm and steady |E_θ| ≤ 0.013 rad over the
//! eight-rotation window without collision, and its tracking error (|E_d| after the first
//! settle) is at most half of `plos-pid`'s on every seed.

use helinav_control::ControllerKind;
use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_supervisor::metrics::Metrics;
use std::path::Path;

fn curve() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/curve.toml");
    Scenario::load(&path).unwrap()
}

fn run(sc: &Scenario, kind: ControllerKind, seed: u64) -> Metrics {
    let opts = RunOptions {
        controller: Some(kind),
        seed: Some(seed),
        ..Default::default()
    };
    run_scenario(sc, &opts).unwrap().outcome.metrics
}

#[test]
fn curve_claims_hold_on_three_seeds() {
    let sc = curve();
    assert_eq!(
        sc.actuation.true_gain_error, 0.03,
        "the defaults, not a retuned rig"
    );
    let results: Vec<(u64, Metrics, Metrics)> = std::thread::scope(|s| {
        let handles: Vec<_> = (1..=3u64)
            .map(|seed| {
                let sc = &sc;
                s.spawn(move || {
                    (
                        seed,
                        run(sc, ControllerKind::PlosPidEso, seed),
                        run(sc, ControllerKind::PlosPid, seed),
                    )
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (seed, eso, pid) in &results {
        let te = eso.tracking_error_um.expect("plos-pid-eso settles");
        let tp = pid.tracking_error_um.expect("plos-pid settles");
        eprintln!(
            "seed {seed}: plos-pid-eso steady {:.3} µm, E_θ {:.4} rad (1 rot {:.4}), \
             tracking {te:.3} µm; plos-pid tracking {tp:.3} µm; ratio {:.2}",
            eso.steady_error_um,
            eso.steady_heading_error_rad,
            eso.steady_heading_error_1rot_rad,
            tp / te
        );
        assert!(eso.reached_goal && eso.collisions == 0, "seed {seed}");
        assert!(eso.steady_error_um <= 1.84, "seed {seed}");
        assert!(eso.steady_heading_error_rad <= 0.013, "seed {seed}");
        assert!(tp / te >= 2.0, "seed {seed}: ratio {}", tp / te);
    }
}
