//! Faults in the loop, end to end on the twin: each fault is injected (the rig's counts in
//! metrics.json) and the supervisor reacts (its counts, its safe stops with their reasons),
//! with the safety invariants held throughout. The coil faults are found from the measured
//! currents only: the scenario's `[faults]` reaches the twin, never the supervisor.

use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_supervisor::coil_monitor::PERSIST_WINDOW;
use helinav_supervisor::metrics::Metrics;
use helinav_supervisor::reactions::CAMERA_STOP_GRACE_S;
use helinav_twin::FaultSpec;
use helinav_twin::faults::{AtSpec, CoilFailSpec, CoilStuckSpec, ObstacleOnRobotSpec};
use std::path::PathBuf;

fn scenario(name: &str) -> Scenario {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "..", "scenarios", name]
        .iter()
        .collect();
    Scenario::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn run_with(name: &str, faults: FaultSpec) -> Metrics {
    let mut sc = scenario(name);
    sc.faults = faults;
    let m = run_scenario(&sc, &RunOptions::default())
        .unwrap()
        .outcome
        .metrics;
    let s = m.safety.expect("safety reported");
    assert!(s.passed, "{name}: safety {s:?}");
    m
}

fn brief(m: &Metrics) -> String {
    format!(
        "reached {} collisions {} mean {:.2} failure {:?} faults {:?} reactions {:?}",
        m.reached_goal, m.collisions, m.mean_error_um, m.failure, m.faults, m.reactions
    )
}

#[test]
fn a_stuck_coil_is_found_within_the_window_and_the_curve_still_reached() {
    let m = run_with(
        "curve.toml",
        FaultSpec {
            coil_stuck: Some(CoilStuckSpec {
                coil: 3,
                at_s: 20.0,
                current_a: 1.0,
            }),
            ..Default::default()
        },
    );
    assert_eq!(m.faults.unwrap().coil_sticks_injected, 1, "{}", brief(&m));
    let r = m.reactions.as_ref().unwrap();
    assert_eq!(r.coil_faults_detected, 1, "{}", brief(&m));
    assert_eq!(r.reallocations, 1);
    let (t, what) = &r.coil_faults[0];
    assert!(what.starts_with("coil 3 stuck at"), "{what}");
    // Read from the measured means: within 3 monitor σ (+ the lag's settling) of 1 A.
    let i: f64 = what["coil 3 stuck at ".len()..what.len() - 2]
        .parse()
        .unwrap();
    assert!((i - 1.0).abs() < 0.02, "{i}");
    // Detected within the persistence window (+ the lag's settling frames).
    let frames = (t - 20.0) * 30.0;
    assert!(frames <= (PERSIST_WINDOW + 3) as f64, "{frames} frames");
    assert!(m.reached_goal && m.collisions == 0, "{}", brief(&m));
    assert!(m.mean_error_um < 3.0, "{}", brief(&m));
}

#[test]
fn an_open_coil_is_found_and_excluded() {
    let m = run_with(
        "curve.toml",
        FaultSpec {
            coil_fail: Some(CoilFailSpec {
                coil: 1,
                at_s: 20.0,
            }),
            ..Default::default()
        },
    );
    let r = m.reactions.as_ref().unwrap();
    assert_eq!(r.coil_faults_detected, 1, "{}", brief(&m));
    assert_eq!(r.coil_faults[0].1, "coil 1 failed open");
    assert!(r.coil_faults[0].0 - 20.0 <= (PERSIST_WINDOW + 3) as f64 / 30.0);
    assert!(m.reached_goal, "{}", brief(&m));
}

#[test]
fn thirty_percent_dropped_frames_still_reach_the_end_of_the_curve() {
    let m = run_with(
        "curve.toml",
        FaultSpec {
            drop_rate: 0.3,
            ..Default::default()
        },
    );
    let f = m.faults.unwrap();
    // ~0.3 of ~3000 frames.
    assert!(
        f.dropped_frames as f64 > 0.25 * m.frames as f64,
        "{}",
        brief(&m)
    );
    let r = m.reactions.as_ref().unwrap();
    assert!(r.coasted_frames >= f.dropped_frames);
    assert!(m.reached_goal && m.collisions == 0, "{}", brief(&m));
}

#[test]
fn corrupted_outlier_and_late_frames_are_injected_and_ridden_through() {
    let m = run_with(
        "curve.toml",
        FaultSpec {
            corrupt_rate: 0.1,
            outlier_rate: 0.1,
            latency_spike_rate: 0.02,
            latency_spike_frames: 3,
            latency_spike_length: 15,
            ..Default::default()
        },
    );
    let f = m.faults.unwrap();
    assert!(f.corrupted_frames > 0 && f.outliers_injected > 0 && f.latency_spikes > 0);
    // A 150-µm jump acted upon would throw the robot off the path: the largest true error
    // stays near the initial 30-µm offset (the jumps were rejected by the gate or fell outside the
    // tracking window: the controller coasted through them).
    assert!(m.max_error_um <= 40.0, "{}", brief(&m));
    let r = m.reactions.as_ref().unwrap();
    assert!(r.coasted_frames > 0, "{}", brief(&m));
    assert!(m.reached_goal && m.collisions == 0, "{}", brief(&m));
}

#[test]
fn a_camera_that_stops_ends_in_a_safe_stop_within_the_deadline() {
    let at = 30.0;
    let m = run_with(
        "curve.toml",
        FaultSpec {
            camera_stop: Some(AtSpec { at_s: at }),
            ..Default::default()
        },
    );
    assert!(!m.reached_goal);
    let f = m.failure.clone().unwrap();
    assert!(f.starts_with("safe stop: camera"), "{f}");
    let r = m.reactions.as_ref().unwrap();
    assert_eq!(r.safe_stops, 1);
    assert_eq!(r.watchdog_trips, 1, "{}", brief(&m));
    // The last pose was captured before `at`; the stop comes at the first frame captured
    // more than watchdog + grace later, delivered one frame (the latency) after its capture.
    let deadline = at + 0.5 + CAMERA_STOP_GRACE_S + 3.0 / 30.0;
    assert!(
        m.time_s <= deadline,
        "stopped at {} s > {deadline}",
        m.time_s
    );
    assert!(m.time_s >= at + 0.5 + CAMERA_STOP_GRACE_S);
    // The watchdog invariant (checked by the rig) held: safety passed in run_with.
}

#[test]
fn an_obstacle_on_the_robot_ends_in_a_safe_stop_with_the_reason() {
    let m = run_with(
        "popup.toml",
        FaultSpec {
            obstacle_on_robot: Some(ObstacleOnRobotSpec {
                at_s: 30.0,
                radius_um: 40.0,
            }),
            ..Default::default()
        },
    );
    assert_eq!(m.faults.unwrap().obstacles_on_robot, 1);
    assert!(!m.reached_goal);
    let f = m.failure.clone().unwrap();
    assert!(f.starts_with("safe-stop: "), "{f}");
    assert_eq!(m.reactions.as_ref().unwrap().safe_stops, 1, "{}", brief(&m));
    // Stopped soon after: the camera grace time bounds it if the robot is lost in the disc.
    assert!(
        m.time_s < 30.0 + 0.5 + CAMERA_STOP_GRACE_S + 1.0,
        "{}",
        m.time_s
    );
}

#[test]
fn a_walled_in_goal_ends_in_a_safe_stop_after_the_replan_fails() {
    let m = run_with(
        "popup.toml",
        FaultSpec {
            goal_unreachable: Some(AtSpec { at_s: 30.0 }),
            ..Default::default()
        },
    );
    assert_eq!(m.faults.unwrap().goals_enclosed, 1);
    assert!(!m.reached_goal && m.collisions == 0, "{}", brief(&m));
    let f = m.failure.clone().unwrap();
    assert!(f.starts_with("safe-stop: "), "{f}");
    // The planner says why: the goal's cell is blocked (no path), after its patience.
    assert!(
        f.contains("no path to the goal") || f.contains("replan failed"),
        "{f}"
    );
}

#[test]
fn a_scenario_without_faults_reports_none_and_detects_none() {
    let m = run_with("curve.toml", FaultSpec::default());
    assert!(m.faults.is_none());
    let r = m.reactions.as_ref().unwrap();
    assert_eq!((r.coil_faults_detected, r.safe_stops), (0, 0));
    assert!(m.reached_goal);
}
