//! The rig's faults (`[faults]`) as the Plant boundary shows them, and the safety monitor's
//! invariants on deliberately bad commands. Truth: the twin's own truth (the monitor's side),
//! closed-form rates (binomial bounds), and the commanded program.

use helinav_actuation::{COIL_COUNT, FieldProgram, rotating_field_program, world_um_to_m};
use helinav_core::{FrameContent, Plant};
use helinav_twin::faults::{
    AtSpec, CURRENT_MONITOR_NOISE_A, CoilFailSpec, CoilStuckSpec, GOAL_WALL_HALF_UM,
    ObstacleOnRobotSpec,
};
use helinav_twin::{CameraParams, DisturbanceParams, FaultSpec, SensorKind, Twin, TwinConfig};

fn config(sensor: SensorKind) -> TwinConfig {
    TwinConfig {
        disturbance: DisturbanceParams::none(),
        camera: CameraParams {
            sensor,
            centroid_noise_px: 0.0,
            heading_noise_rad: 0.0,
            ..CameraParams::default()
        },
        start: [880.0, 660.0],
        seed: 11,
        ..TwinConfig::default()
    }
}

fn twin(faults: FaultSpec, sensor: SensorKind) -> Twin {
    let mut t = Twin::new(config(sensor)).unwrap();
    t.set_faults(faults, Some([1500.0, 660.0])).unwrap();
    t
}

/// An 8 Hz, 10 mT field along +x allocated at the dish centre from t0.
fn program(t: &Twin, t0: f64) -> FieldProgram {
    let p = world_um_to_m([880.0, 660.0], t.config().world.center_um(), 0.0);
    rotating_field_program(t.coil_system(), &p, 0.0, 0.0, 10.0, 8.0, t0, 0.0, 0.01)
        .unwrap()
        .program
}

#[test]
fn dropped_frames_are_lost_at_the_rate_and_counted() {
    let mut t = twin(
        FaultSpec {
            drop_rate: 0.3,
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    let n = 1000;
    let lost = (0..n)
        .filter(|_| matches!(t.next_frame().unwrap().content, FrameContent::Lost))
        .count();
    assert_eq!(lost as u64, t.fault_counts().dropped_frames);
    // Binomial(1000, 0.3): σ = 14.5; ±5 σ.
    assert!((lost as f64 - 300.0).abs() < 73.0, "{lost} lost of {n}");
}

#[test]
fn the_camera_stops_at_its_time() {
    let mut t = twin(
        FaultSpec {
            camera_stop: Some(AtSpec { at_s: 2.01 }),
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    for _ in 0..150 {
        let f = t.next_frame().unwrap();
        let lost = matches!(f.content, FrameContent::Lost);
        assert_eq!(lost, f.t_s >= 2.01, "frame at {}", f.t_s);
    }
    // Frame k is captured at k/30 s: frames 61–149 are lost, 89 frames.
    assert_eq!(t.fault_counts().camera_stopped_frames, 89);
}

#[test]
fn outliers_show_the_robot_displaced_by_the_jump() {
    let mut t = twin(
        FaultSpec {
            outlier_rate: 0.2,
            outlier_jump_um: 120.0,
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    let mut prev = t.truth().position_um;
    let mut jumps = 0;
    for _ in 0..300 {
        let f = t.next_frame().unwrap();
        // Latency 1 frame: the frame shows the truth of the period before (no motion here).
        if let FrameContent::Pose(p) = f.content {
            let d = (p.x_um - prev[0]).hypot(p.y_um - prev[1]);
            assert!(d < 1e-6 || (d - 120.0).abs() < 1e-6, "{d}");
            jumps += usize::from(d > 1.0);
        }
        prev = t.truth().position_um;
    }
    assert_eq!(jumps as u64, t.fault_counts().outliers_injected);
    assert!(jumps > 30, "{jumps}");
}

#[test]
fn latency_spikes_deliver_late_frames_in_order() {
    let mut t = twin(
        FaultSpec {
            latency_spike_rate: 0.05,
            latency_spike_frames: 4,
            latency_spike_length: 12,
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    let period = t.frame_period_s();
    let mut last = f64::NEG_INFINITY;
    let mut lags = std::collections::BTreeSet::new();
    for _ in 0..600 {
        let f = t.next_frame().unwrap();
        if !matches!(f.content, FrameContent::Lost) {
            assert!(f.t_s > last, "frames out of order at {}", f.t_s);
            last = f.t_s;
            lags.insert(((t.time_s() - f.t_s) / period).round() as i64);
        }
    }
    assert!(t.fault_counts().latency_spikes > 3);
    // The usual one-frame latency, and the spike's 1 + 4.
    assert!(lags.contains(&1) && lags.contains(&5), "{lags:?}");
    assert!(lags.iter().all(|&l| l == 1 || l == 5), "{lags:?}");
}

#[test]
fn corrupted_frames_carry_white_stripes() {
    let mut t = twin(
        FaultSpec {
            corrupt_rate: 0.3,
            ..Default::default()
        },
        SensorKind::Vision,
    );
    let mut striped = 0;
    for _ in 0..40 {
        if let FrameContent::Image(img) = t.next_frame().unwrap().content {
            let w = &img.window;
            let full_white_row =
                (0..w.height()).any(|r| (0..w.width()).all(|c| w.get_pixel(c, r).0[0] == 255));
            striped += usize::from(full_white_row);
        }
    }
    assert_eq!(striped as u64, t.fault_counts().corrupted_frames);
    assert!(striped > 3, "{striped}");
}

#[test]
fn a_failed_coil_measures_zero_and_a_stuck_one_its_current() {
    let mut t = twin(
        FaultSpec {
            coil_fail: Some(CoilFailSpec { coil: 2, at_s: 1.0 }),
            coil_stuck: Some(CoilStuckSpec {
                coil: 5,
                at_s: 1.0,
                current_a: -0.8,
            }),
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    assert_eq!(
        t.measured_currents_a(),
        None,
        "nothing measured before a frame"
    );
    let tol = 5.0 * CURRENT_MONITOR_NOISE_A;
    let mut before = [0.0f64; COIL_COUNT];
    for k in 0..90 {
        let p = program(&t, t.time_s());
        t.command_program(&p).unwrap();
        t.next_frame().unwrap();
        let m = t.measured_currents_a().unwrap();
        assert_eq!(m.len(), COIL_COUNT);
        if k < 30 {
            for c in 0..COIL_COUNT {
                before[c] = before[c].max(m[c].abs());
            }
        } else if k > 35 {
            assert!(m[1].abs() < tol, "coil 2 measures {}", m[1]);
            assert!((m[4] + 0.8).abs() < tol, "coil 5 measures {}", m[4]);
        }
    }
    assert!(before[1] > 0.2 && before[4] > 0.2, "{before:?}");
    let c = t.fault_counts();
    assert_eq!((c.coil_failures_injected, c.coil_sticks_injected), (1, 1));
}

#[test]
fn an_obstacle_appears_on_the_robot_and_the_goal_is_walled_in() {
    let mut t = twin(
        FaultSpec {
            obstacle_on_robot: Some(ObstacleOnRobotSpec {
                at_s: 0.5,
                radius_um: 40.0,
            }),
            goal_unreachable: Some(AtSpec { at_s: 0.5 }),
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    for _ in 0..10 {
        t.next_frame().unwrap();
        assert!(!t.truth().collision);
    }
    for _ in 0..10 {
        t.next_frame().unwrap();
    }
    assert!(t.truth().collision, "the disc covers the robot");
    let obs = t.config().world.obstacles_at(t.time_s());
    let goal = [1500.0, 660.0];
    let d = obs
        .iter()
        .map(|s| s.signed_distance(goal))
        .fold(f64::INFINITY, f64::min);
    assert!((d - GOAL_WALL_HALF_UM).abs() < 1e-9, "{d}");
    let c = t.fault_counts();
    assert_eq!((c.obstacles_on_robot, c.goals_enclosed), (1, 1));
}

#[test]
fn the_invariants_fire_on_deliberately_bad_commands() {
    let mut t = twin(FaultSpec::default(), SensorKind::Ideal);
    t.set_watchdog_deadline_s(0.5);
    let limit = t.config().actuation.max_current_a;
    // A healthy program: nothing.
    let p = program(&t, 0.0);
    t.command_program(&p).unwrap();
    t.next_frame().unwrap();
    assert_eq!(t.safety_counts().violations(), 0);
    // Beyond the limit: every step of the period.
    let mut i = [0.0; COIL_COUNT];
    i[3] = limit * 1.01;
    t.command(&i).unwrap();
    t.next_frame().unwrap();
    let steps = t.safety_counts().steps_checked;
    assert_eq!(t.safety_counts().limit_violations, 34, "{steps} steps");
    // Non-finite: refused, and counted.
    i[3] = f64::NAN;
    assert!(t.command(&i).is_err());
    let mut bad = p;
    bad.sin_a[0] = f64::INFINITY;
    assert!(t.command_program(&bad).is_err());
    assert_eq!(t.safety_counts().nan_commands, 2);
    assert_eq!(t.safety_counts().workspace_violations, 0);
}

#[test]
fn the_watchdog_invariant_catches_a_supervisor_that_keeps_driving() {
    // The camera stops at 1 s: frames captured after 1.5 s are past the 0.5 s deadline.
    let mut t = twin(
        FaultSpec {
            camera_stop: Some(AtSpec { at_s: 1.0 }),
            ..Default::default()
        },
        SensorKind::Ideal,
    );
    t.set_watchdog_deadline_s(0.5);
    let mut obeying = t.clone();
    for k in 0..90 {
        let p = program(&t, t.time_s());
        t.command_program(&p).unwrap();
        t.next_frame().unwrap();
        // The obeying supervisor zeroes once a frame past the deadline arrived.
        let due = obeying.safety_counts().watchdog_deadlines > 0;
        let q = if due {
            FieldProgram::off(obeying.time_s())
        } else {
            program(&obeying, obeying.time_s())
        };
        obeying.command_program(&q).unwrap();
        obeying.next_frame().unwrap();
        let _ = k;
    }
    assert_eq!(t.safety_counts().watchdog_deadlines, 1);
    assert!(t.safety_counts().watchdog_violations > 0);
    assert_eq!(obeying.safety_counts().watchdog_violations, 0);
}
