//! The closed loop on the twin: a short straight-line run with the ideal sensor (kept short for
//! CI), determinism, and the watchdog.

use helinav_actuation::{ActuationParams, CoilSystem, max_rotating_field_mt};
use helinav_control::ControllerKind;
use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_twin::SensorKind;
use helinav_twin::faults::CoilFailSpec;
use nalgebra::Vector3;
use std::path::Path;

/// A 300 µm line, start 30 µm right of it (E_d = −30 µm), ideal sensor, default disturbances.
const SHORT_LINE: &str = r#"name = "short-line"
seed = 7
duration_s = 30.0

[task]
start = [200.0, 630.0]
reference = { polyline = [[200.0, 660.0], [700.0, 660.0]] }

[camera]
sensor = "ideal"
"#;

fn short_line() -> Scenario {
    Scenario::parse(SHORT_LINE, "short-line.toml", Path::new(".")).unwrap()
}

#[test]
fn short_line_run_converges_without_collision() {
    let r = run_scenario(
        &short_line(),
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    eprintln!("{}", serde_json_like(m));
    assert_eq!(m.collisions, 0);
    // The initial offset is 30 µm; the error never grows beyond it by more than the overshoot
    // a 75 µm robot at 20 µm/s could plausibly make, and it converges.
    assert!(m.max_error_um < 40.0, "max {}", m.max_error_um);
    assert!(m.steady_error_um < 5.0, "steady {}", m.steady_error_um);
    assert!(m.settling_time_s.is_some());
    // The robot actually travelled: 500 µm of path at ≈ 20 µm/s in ≤ 30 s, or it reached the end.
    assert!(m.path_length_um > 300.0, "travelled {}", m.path_length_um);
    assert_eq!(r.outcome.log.len() as u64, m.frames);
}

#[test]
fn same_seed_same_metrics() {
    let opts = RunOptions {
        duration_s: Some(8.0),
        controller: Some(ControllerKind::PlosPidEso),
        ..Default::default()
    };
    let a = run_scenario(&short_line(), &opts).unwrap().outcome.metrics;
    let b = run_scenario(&short_line(), &opts).unwrap().outcome.metrics;
    assert_eq!(a.without_timing(), b.without_timing());
    let c = run_scenario(
        &short_line(),
        &RunOptions {
            seed: Some(8),
            ..opts.clone()
        },
    )
    .unwrap()
    .outcome
    .metrics;
    assert_ne!(a.without_timing(), c.without_timing());
}

#[test]
fn watchdog_zeroes_the_currents_when_every_frame_is_lost() {
    let mut sc = short_line();
    sc.camera.frame_drop_prob = 1.0;
    sc.duration_s = 3.0;
    let r = run_scenario(
        &sc,
        &RunOptions {
            keep_log: true,
            sensor: Some(SensorKind::Ideal),
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    assert_eq!(m.tracking_frames, 0);
    assert_eq!(m.watchdog_trips, 1);
    assert!(m.watchdog_frames > 0);
    assert!(!m.reached_goal);
    for row in r
        .outcome
        .log
        .iter()
        .filter(|row| row.mode.as_str() == "watchdog")
    {
        assert!(row.currents_a.iter().all(|&i| i == 0.0));
    }
}

#[test]
fn lost_frames_are_counted_and_survived() {
    let mut sc = short_line();
    sc.camera.frame_drop_prob = 0.2;
    let r = run_scenario(&sc, &RunOptions::default()).unwrap();
    let m = &r.outcome.metrics;
    // 20 % of ≈ 780 frames lost: counted (binomial, ±5σ ≈ ±56).
    assert!(
        m.lost_frames > 100 && m.lost_frames < 220,
        "{}",
        m.lost_frames
    );
    assert!(m.no_pose_frames >= m.lost_frames);
    assert_eq!(m.collisions, 0);
    assert!(m.steady_error_um < 5.0, "steady {}", m.steady_error_um);
}

#[test]
fn short_vision_run_tracks_the_rendered_robot() {
    // The full loop with rendered frames and the vision tracker, 6 s. Without obstacle scans
    // (a binned scan frame gives no robot pose while the track is fresh: 1 frame in 6).
    let mut sc = short_line();
    sc.vision.capture.scan_every_frames = 0;
    let r = run_scenario(
        &sc,
        &RunOptions {
            sensor: Some(SensorKind::Vision),
            duration_s: Some(6.0),
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    assert_eq!(m.sensor, "vision");
    assert!(m.no_pose_frames <= 2, "{}", m.no_pose_frames);
    // The estimate agrees with the truth to well under a micrometre after the first frames
    // (one frame of latency at ≈ 20 µm/s is ≈ 0.7 µm; allow for it).
    let worst = r
        .outcome
        .log
        .iter()
        .skip(5)
        .filter_map(|row| {
            row.est_um
                .map(|e| (e[0] - row.true_um[0]).hypot(e[1] - row.true_um[1]))
        })
        .fold(0.0, f64::max);
    assert!(worst < 3.0, "estimate vs truth {worst} µm");
    // It converges from −30 µm.
    assert!(r.outcome.log.last().unwrap().e_d_um.abs() < 10.0);
}

#[test]
fn course_metric_cancels_the_wobble() {
    // Only the 0.5 µm centroid wobble at the rotation frequency: frame-to-frame displacements
    // swing by ≈ 1 µm against 0.67 µm of travel, but the course over one field rotation
    // (the metric's E_θ) cancels it, so the steady steering error is tiny.
    let mut sc = short_line();
    sc.disturbance.brownian = false;
    sc.disturbance.white_noise_um_s = 0.0;
    sc.disturbance.drift_sigma_um_s = 0.0;
    sc.disturbance.wall_drift_ratio = 0.0;
    sc.disturbance.gradient_drift = false;
    sc.disturbance.wobble_um = 0.5;
    sc.camera.centroid_noise_px = 0.0;
    let r = run_scenario(
        &sc,
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    assert!(
        m.steady_heading_error_rad < 0.01,
        "{}",
        m.steady_heading_error_rad
    );
    // The raw frame-to-frame course of the true centroid is far noisier.
    let log = &r.outcome.log;
    let n = log.len();
    let raw: Vec<f64> = log[n * 3 / 4..]
        .windows(2)
        .map(|w| {
            let (dx, dy) = (
                w[1].true_um[0] - w[0].true_um[0],
                w[1].true_um[1] - w[0].true_um[1],
            );
            dy.atan2(dx).abs()
        })
        .collect();
    let raw_mean = raw.iter().sum::<f64>() / raw.len() as f64;
    assert!(
        raw_mean > 5.0 * m.steady_heading_error_rad,
        "raw {raw_mean} vs {}",
        m.steady_heading_error_rad
    );
}

#[test]
fn a_field_beyond_the_coils_is_refused_naming_the_key() {
    // 40 mT needs ≈ 9 A per coil, beyond the 5 A limit: the scenario is refused, not run.
    let mut sc = short_line();
    sc.actuation.field_mt = 40.0;
    let e = sc.validate().unwrap_err();
    assert_eq!(e.key, "actuation.field_mt", "{e}");
    assert!(
        e.to_string().contains("actuation.max_current_a = 5 A"),
        "{e}"
    );
}

#[test]
fn saturation_is_counted_and_currents_stay_within_limits() {
    // A field the eight coils make, but not the seven left when one opens mid-run: after the
    // monitor re-allocates, every driven frame is scaled down to the limit.
    let mut sc = short_line();
    sc.duration_s = 4.0;
    let sys8 = CoilSystem::new(&sc.actuation).unwrap();
    let cap = |sys: &CoilSystem, sc: &Scenario| {
        let f = sc
            .controller
            .speed_map(&sc.robot, sc.actuation.field_mt)
            .unwrap()
            .max_frequency_hz();
        max_rotating_field_mt(
            sys,
            &Vector3::zeros(),
            0.0,
            f,
            sc.actuation.coil_tau_ms * 1e-3,
        )
        .unwrap()
    };
    // The weakest seven-coil set, and a field 3 % below what the eight coils make at the
    // frequency cap that field itself implies (the cap grows with the field).
    let (coil, _) = (1..=8)
        .map(|c| {
            let p = ActuationParams {
                failed_coils: vec![c],
                ..sc.actuation.clone()
            };
            (c, cap(&CoilSystem::new(&p).unwrap(), &sc))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let mut field = sc.actuation.field_mt;
    while {
        let mut t = sc.clone();
        t.actuation.field_mt = field * 1.01;
        t.validate().is_ok()
    } {
        field *= 1.01;
    }
    sc.actuation.field_mt = field * 0.97;
    sc.validate().unwrap();
    let seven = ActuationParams {
        failed_coils: vec![coil],
        ..sc.actuation.clone()
    };
    assert!(cap(&CoilSystem::new(&seven).unwrap(), &sc) < sc.actuation.field_mt);
    assert!(cap(&sys8, &sc) >= sc.actuation.field_mt);
    sc.faults.coil_fail = Some(CoilFailSpec { coil, at_s: 1.0 });
    let r = run_scenario(
        &sc,
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    let scaled = r.outcome.log.iter().filter(|row| row.field_scale < 1.0);
    assert_eq!(m.saturation_frames, scaled.clone().count() as u64);
    assert!(
        m.saturation_frames > 20,
        "{} saturated frames",
        m.saturation_frames
    );
    assert!(
        scaled.clone().all(|row| row.t_s > 1.0),
        "saturated before the coil opened"
    );
    for row in &r.outcome.log {
        assert!(row.field_scale <= 1.0);
        for &i in &row.currents_a {
            assert!(i.abs() <= sc.actuation.max_current_a + 1e-9, "{i}");
        }
    }
}

fn serde_json_like(m: &helinav_supervisor::metrics::Metrics) -> String {
    format!("{m:?}")
}

#[test]
fn one_rotation_window_is_the_main_window_when_n_is_one() {
    // `metrics.course_rotations = 1` makes the main course window the one-rotation window:
    // both heading metrics must then agree exactly; at the default N = 8 they differ (the
    // Brownian scatter of the longer window is lower).
    let opts = RunOptions {
        duration_s: Some(12.0),
        ..Default::default()
    };
    let mut sc = short_line();
    sc.metrics.course_rotations = 1;
    let one = run_scenario(&sc, &opts).unwrap().outcome.metrics;
    assert_eq!(
        one.steady_heading_error_rad,
        one.steady_heading_error_1rot_rad
    );
    let eight = run_scenario(&short_line(), &opts).unwrap().outcome.metrics;
    assert_eq!(
        eight.steady_heading_error_1rot_rad,
        one.steady_heading_error_1rot_rad
    );
    assert_ne!(eight.steady_heading_error_rad, one.steady_heading_error_rad);
    // Same E_d either way: the window changes the measurement, never the run.
    assert_eq!(eight.mean_error_um, one.mean_error_um);
    assert!(eight.tracking_error_um.is_some());
}
