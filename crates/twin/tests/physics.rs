//! The twin's physics against independent truth: the step-out law against a direct
//! integration of the lag equation, the OU drift's stationary statistics, Brownian and white
//! noise mean-squared displacements, straight-line propulsion at F(f), the yaw-rate bound,
//! collisions on known geometry, latency and determinism.

use helinav_actuation::{ActuationParams, COIL_COUNT, rotating_field_program, world_um_to_m};
use helinav_core::robot::{RobotParams, forward_speed_um_s, rotation_rate_hz};
use helinav_core::{FrameContent, Plant, Shape, wrap_angle};
use helinav_twin::disturbance::OuProcess;
use helinav_twin::{CameraParams, DisturbanceParams, SensorKind, Twin, TwinConfig, World};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::f64::consts::{PI, TAU};

fn quiet_config() -> TwinConfig {
    TwinConfig {
        disturbance: DisturbanceParams::none(),
        camera: CameraParams {
            sensor: SensorKind::Ideal,
            centroid_noise_px: 0.0,
            heading_noise_rad: 0.0,
            ..CameraParams::default()
        },
        start: [880.0, 660.0],
        ..TwinConfig::default()
    }
}

/// Ideal coils: no saturation, no hysteresis (the lag is pre-compensated by the waveform).
fn ideal_coils() -> ActuationParams {
    ActuationParams {
        saturation: false,
        hysteresis_frac: 0.0,
        ..ActuationParams::default()
    }
}

/// Commands a rotating field at `heading`, `f_hz`, `amp_mt` at the twin's true position
/// (tests only: a supervisor with perfect state), with the lag pre-compensated and the phase
/// continuous (φ = 2πf·t).
fn drive(twin: &mut Twin, heading: f64, f_hz: f64, amp_mt: f64) {
    let phase = (TAU * f_hz * twin.time_s()).rem_euclid(TAU);
    let t = twin.truth();
    let c = twin.config().world.center_um();
    let p = world_um_to_m(t.body_center_um, c, 0.0);
    let tau = twin.config().actuation.coil_tau_ms * 1e-3;
    let cmd = rotating_field_program(
        twin.coil_system(),
        &p,
        heading,
        0.0,
        amp_mt,
        f_hz,
        twin.time_s(),
        phase,
        tau,
    )
    .unwrap();
    twin.command_program(&cmd.program).unwrap();
}

#[test]
fn step_out_law_matches_direct_integration() {
    // dφ/dt = ω − ω_so·sin φ (φ: lag of the body behind the field); body rate = ω − dφ/dt.
    let f_so: f64 = 10.0;
    let w_so = TAU * f_so;
    for &f in &[2.0, 7.5, 9.9, 10.5, 12.0, 15.0, 25.0, 60.0] {
        let w = TAU * f;
        let rhs = |phi: f64| w - w_so * phi.sin();
        let dt = 2e-5;
        let t_end = 12.0;
        let n = (t_end / dt) as usize;
        // Skip a 2-s transient; then time the slips (φ passing π/2 + 2πk upward) so the mean
        // slip rate is taken over whole slip cycles.
        let n0 = (2.0 / dt) as usize;
        let mut phi: f64 = 0.0;
        let mut phi_n0 = 0.0;
        let mut crossings: Vec<f64> = Vec::new();
        let mut next = PI / 2.0;
        for i in 0..n {
            if i == n0 {
                phi_n0 = phi;
                next = PI / 2.0 + TAU * ((phi - PI / 2.0) / TAU).floor() + TAU;
            }
            let k1 = rhs(phi);
            let k2 = rhs(phi + 0.5 * dt * k1);
            let k3 = rhs(phi + 0.5 * dt * k2);
            let k4 = rhs(phi + dt * k3);
            let new = phi + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if i >= n0 && new >= next {
                // Linear interpolation of the crossing time.
                let t = (i as f64 + (next - phi) / (new - phi)) * dt;
                crossings.push(t);
                next += TAU;
            }
            phi = new;
        }
        let slip = if crossings.len() >= 2 {
            let k = crossings.len() - 1;
            TAU * k as f64 / (crossings[k] - crossings[0])
        } else {
            (phi - phi_n0) / ((n - n0) as f64 * dt)
        };
        let body_hz = (w - slip) / TAU;
        let law = rotation_rate_hz(f, f_so);
        assert!(
            (body_hz - law).abs() < 1e-4 * f,
            "f = {f}: integrated {body_hz}, law {law}"
        );
    }
}

#[test]
fn ou_drift_stationary_variance_and_correlation_time() {
    let (sigma, tau, dt) = (0.5, 0.2, 0.01);
    let mut rng = Pcg64::seed_from_u64(11);
    let mut ou = OuProcess::stationary(sigma, tau, &mut rng);
    let n = 1_000_000;
    let mut xs = Vec::with_capacity(n);
    for _ in 0..n {
        xs.push(ou.step(dt, &mut rng)[0]);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    // T/τ = 5e4 correlation times: relative s.e. of the variance ≈ sqrt(2τ/T)·… ≈ 0.6 %.
    assert!(
        (var - sigma * sigma).abs() < 0.03 * sigma * sigma,
        "variance {var} vs {}",
        sigma * sigma
    );
    // Autocorrelation at lag τ must be e^{-1}: estimate τ from it.
    let lag = (tau / dt).round() as usize;
    let c: f64 = (0..n - lag)
        .map(|i| (xs[i] - mean) * (xs[i + lag] - mean))
        .sum::<f64>()
        / (n - lag) as f64;
    let rho = c / var;
    let tau_hat = -(lag as f64 * dt) / rho.ln();
    assert!(
        (tau_hat - tau).abs() < 0.05 * tau,
        "τ estimate {tau_hat} vs {tau}"
    );
}

/// Runs a quiet twin (no field) with only the random-walk terms and returns the MSD at `lag_s`
/// from non-overlapping windows of the true centroid.
fn msd(dist: DisturbanceParams, seconds: f64, lag_s: f64) -> f64 {
    let mut cfg = quiet_config();
    cfg.disturbance = dist;
    let mut twin = Twin::new(cfg).unwrap();
    let per = twin.frame_period_s();
    let frames = (seconds / per).round() as usize;
    let lag = (lag_s / per).round() as usize;
    let mut pos = vec![twin.truth().position_um];
    for _ in 0..frames {
        twin.advance_period();
        pos.push(twin.truth().position_um);
    }
    let mut sum = 0.0;
    let mut cnt = 0;
    let mut i = 0;
    while i + lag < pos.len() {
        let (a, b) = (pos[i], pos[i + lag]);
        sum += (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2);
        cnt += 1;
        i += lag;
    }
    sum / cnt as f64
}

fn only_walk(brownian: bool, white: f64, scale: f64) -> DisturbanceParams {
    DisturbanceParams {
        scale,
        brownian,
        drift_sigma_um_s: 0.0,
        wall_drift_ratio: 0.0,
        wobble_um: 0.0,
        gradient_drift: false,
        white_noise_um_s: white,
        ..DisturbanceParams::default()
    }
}

#[test]
fn brownian_msd_is_4dt() {
    // scale 10 → D = 100 · 0.016 · 0.5 = 0.8 µm²/s.
    let d = only_walk(true, 0.0, 10.0);
    let d_eff = d.brownian_effective_d_um2_s();
    assert!((d_eff - 0.8).abs() < 1e-12);
    // 600 s at lag 0.5 s: 1200 χ²₂ samples → relative s.e. ≈ 2.9 %.
    let m = msd(d, 600.0, 0.5);
    assert!(
        (m - 4.0 * d_eff * 0.5).abs() < 0.12 * 4.0 * d_eff * 0.5,
        "MSD {m}"
    );
}

#[test]
fn white_velocity_noise_msd() {
    // σ_w = 1 µm/s (1-s average) → per axis variance σ²·t → 2-D MSD 2σ²t.
    let d = only_walk(false, 1.0, 1.0);
    // 400 s at lag 1 s: 400 samples → relative s.e. ≈ 5 %.
    let m = msd(d, 400.0, 1.0);
    assert!((m - 2.0).abs() < 0.2 * 2.0, "MSD {m}");
}

#[test]
fn follows_a_constant_rotating_field_in_a_straight_line_at_f() {
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    let heading = 0.4;
    cfg.start_heading_rad = heading;
    let mut twin = Twin::new(cfg).unwrap();
    let f = 6.0;
    drive(&mut twin, heading, f, 10.0);
    // Let the coil transient (10 ms) pass.
    for _ in 0..6 {
        twin.advance_period();
        drive(&mut twin, heading, f, 10.0);
    }
    let p0 = twin.truth().position_um;
    let t0 = twin.time_s();
    let mut bsum = 0.0;
    let mut n = 0.0;
    for _ in 0..300 {
        twin.advance_period();
        drive(&mut twin, heading, f, 10.0);
        let t = twin.truth();
        bsum += (t.field_mt[0].powi(2) + t.field_mt[1].powi(2) + t.field_mt[2].powi(2)).sqrt();
        n += 1.0;
        assert!(
            (t.field_rotation_hz - f).abs() < 0.01 * f,
            "{}",
            t.field_rotation_hz
        );
        assert!(
            wrap_angle(t.heading_rad - heading).abs() < 1e-6,
            "{}",
            t.heading_rad
        );
    }
    let p1 = twin.truth().position_um;
    let dt = twin.time_s() - t0;
    let (dx, dy) = (p1[0] - p0[0], p1[1] - p0[1]);
    let b_mean = bsum / n;
    // The field at the robot (≈ 100 µm moved off centre) is the commanded 10 mT to < 0.1 %.
    assert!((b_mean - 10.0).abs() < 0.01, "|B| {b_mean}");
    let expect = forward_speed_um_s(&RobotParams::default(), f, b_mean);
    let speed = dx.hypot(dy) / dt;
    assert!(
        (speed - expect).abs() < 2e-3 * expect,
        "{speed} vs {expect}"
    );
    // Straight along the commanded heading.
    let dir = dy.atan2(dx);
    assert!(wrap_angle(dir - heading).abs() < 1e-5, "direction {dir}");
}

#[test]
fn default_coils_without_lag_compensation_lose_field_and_step_out() {
    // The real field is what the coils make: with the 10 ms lag uncompensated, an 8 Hz field
    // commanded at 10 mT arrives at ≈ 0.89 × 0.99 × 10 mT, f_so drops below 8 Hz, and the robot
    // slows by the step-out law. The twin must show it (the robot feels the real field).
    let mut twin = Twin::new(quiet_config()).unwrap();
    let c = twin.config().world.center_um();
    let p = world_um_to_m(twin.truth().body_center_um, c, 0.0);
    let cmd =
        rotating_field_program(twin.coil_system(), &p, 0.0, 0.0, 10.0, 8.0, 0.0, 0.0, 0.0).unwrap();
    twin.command_program(&cmd.program).unwrap();
    for _ in 0..10 {
        twin.advance_period();
    }
    let mut bsum = 0.0;
    let x0 = twin.truth().position_um[0];
    let t0 = twin.time_s();
    for _ in 0..150 {
        twin.advance_period();
        let b = twin.truth().field_mt;
        bsum += (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    }
    let b_mean = bsum / 150.0;
    let lag_gain = 1.0 / (1.0 + (TAU * 8.0 * 0.01f64).powi(2)).sqrt();
    assert!(
        b_mean < 10.0 * lag_gain * 1.005 && b_mean > 10.0 * lag_gain * 0.95,
        "{b_mean}"
    );
    let speed = (twin.truth().position_um[0] - x0) / (twin.time_s() - t0);
    let r = RobotParams::default();
    // Within 3 % of the model at the mean real field (the field is not perfectly circular).
    let expect = forward_speed_um_s(&r, 8.0, b_mean);
    assert!(
        (speed - expect).abs() < 0.03 * expect,
        "{speed} vs {expect}"
    );
    assert!(speed < 0.9 * forward_speed_um_s(&r, 8.0, 10.0));
}

#[test]
fn heading_turns_at_the_bounded_yaw_rate() {
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    let mut twin = Twin::new(cfg).unwrap();
    drive(&mut twin, PI / 2.0 * 0.9, 6.0, 10.0);
    let h0 = twin.truth().heading_rad;
    let t0 = twin.time_s();
    for _ in 0..15 {
        twin.advance_period();
        drive(&mut twin, PI / 2.0 * 0.9, 6.0, 10.0);
    }
    let dh = twin.truth().heading_rad - h0;
    let dt = twin.time_s() - t0;
    // Far from the target the lag asks for ≫ 1 rad/s: the bound holds it at exactly 1 rad/s
    // (less the first coil-transient millisecond).
    assert!(dh <= 1.0 * dt + 1e-9, "{dh} in {dt}");
    assert!(dh > 0.97 * dt, "{dh} in {dt}");
    for _ in 0..120 {
        twin.advance_period();
        drive(&mut twin, PI / 2.0 * 0.9, 6.0, 10.0);
    }
    assert!((twin.truth().heading_rad - PI / 2.0 * 0.9).abs() < 1e-6);
}

#[test]
fn collision_with_a_wall_ahead_is_detected_at_the_right_place() {
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    let wall_x = 980.0;
    cfg.world = World {
        obstacles: vec![Shape::Rect {
            min: [wall_x, 500.0],
            max: [wall_x + 50.0, 800.0],
        }],
        ..World::default()
    };
    let mut twin = Twin::new(cfg).unwrap();
    drive(&mut twin, 0.0, 8.0, 10.0);
    let mut hit_at = None;
    for _ in 0..600 {
        twin.advance_period();
        let t = twin.truth();
        let gap = wall_x - (t.position_um[0] + 37.5);
        if t.collision {
            hit_at = Some(t.position_um[0]);
            assert!(gap <= 0.0 && t.clearance_um <= 0.0);
            break;
        }
        assert!(
            (t.clearance_um - gap).abs() < 1e-6,
            "{} vs {gap}",
            t.clearance_um
        );
    }
    let x = hit_at.expect("the robot reaches the wall");
    // Detected within one frame's travel (< 1 µm) of first contact.
    assert!(x + 37.5 - wall_x < 1.0, "hit at {x}");
}

#[test]
fn walls_keep_the_robot_inside() {
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    cfg.start = [1700.0, 660.0];
    let mut twin = Twin::new(cfg).unwrap();
    drive(&mut twin, 0.0, 8.0, 10.0);
    for _ in 0..200 {
        twin.advance_period();
    }
    let t = twin.truth();
    let w = twin.config().world.width_um;
    assert!(
        (t.position_um[0] - (w - 37.5)).abs() < 1e-6,
        "{:?}",
        t.position_um
    );
    assert!(t.wall_clearance_um.abs() < 1e-6);
}

#[test]
fn ideal_frames_are_one_frame_late() {
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    let mut twin = Twin::new(cfg).unwrap();
    drive(&mut twin, 0.0, 8.0, 10.0);
    let mut prev = twin.truth();
    for _ in 0..20 {
        let f = twin.next_frame().unwrap();
        match f.content {
            FrameContent::Pose(p) => {
                assert_eq!(f.t_s, prev.t_s);
                assert_eq!([p.x_um, p.y_um], prev.position_um);
                assert_eq!(p.heading_rad, prev.heading_rad);
            }
            _ => panic!("ideal sensor gives poses"),
        }
        prev = twin.truth();
    }
    assert!(twin.time_s() > prev.t_s - 1e-12 && (twin.time_s() - 20.0 / 30.0).abs() < 1e-9);
}

fn run_frames(seed: u64, frames: usize) -> (Vec<Vec<u8>>, Vec<[f64; 2]>) {
    let cfg = TwinConfig {
        seed,
        start: [880.0, 660.0],
        world: World {
            obstacles: vec![Shape::Circle {
                center: [1000.0, 700.0],
                radius: 40.0,
            }],
            ..World::default()
        },
        ..TwinConfig::default()
    };
    let mut twin = Twin::new(cfg).unwrap();
    drive(&mut twin, 0.2, 8.0, 10.0);
    let mut imgs = Vec::new();
    let mut pos = Vec::new();
    for i in 0..frames {
        if i == 5 {
            twin.command(&[0.5; COIL_COUNT]).unwrap();
        }
        let f = twin.next_frame().unwrap();
        if let FrameContent::Image(im) = f.content {
            imgs.push(im.window.into_raw());
        }
        pos.push(twin.truth().position_um);
    }
    (imgs, pos)
}

#[test]
fn same_seed_same_run_bit_for_bit() {
    let a = run_frames(7, 12);
    let b = run_frames(7, 12);
    assert_eq!(a.0, b.0);
    assert_eq!(
        a.1.iter().map(|p| p.map(f64::to_bits)).collect::<Vec<_>>(),
        b.1.iter().map(|p| p.map(f64::to_bits)).collect::<Vec<_>>()
    );
    let c = run_frames(8, 12);
    assert_ne!(a.1, c.1);
}

#[test]
fn bad_configuration_is_named() {
    let mut cfg = TwinConfig::default();
    cfg.robot.max_yaw_rate_rad_s = -1.0;
    let e = Twin::new(cfg).unwrap_err().to_string();
    assert!(e.contains("robot.max_yaw_rate_rad_s"), "{e}");
    let cfg = TwinConfig {
        start: [5.0, 5.0],
        ..TwinConfig::default()
    };
    let e = Twin::new(cfg).unwrap_err().to_string();
    assert!(e.contains("task.start"), "{e}");
    let mut cfg = TwinConfig::default();
    cfg.camera.fps = f64::NAN;
    assert!(
        Twin::new(cfg)
            .unwrap_err()
            .to_string()
            .contains("camera.fps")
    );
    let mut twin = Twin::new(TwinConfig::default()).unwrap();
    assert!(twin.command(&[0.0; 3]).is_err());
    assert!(twin.command(&[f64::NAN; 8]).is_err());
}

#[test]
fn frames_hold_exactly_the_requested_capture() {
    use helinav_core::CaptureRequest;
    use helinav_twin::Event;
    let cfg = TwinConfig {
        world: World {
            events: vec![Event {
                at_s: 0.2,
                shape: Shape::Circle {
                    center: [1200.0, 900.0],
                    radius: 30.0,
                },
                velocity_um_s: [0.0, 0.0],
                trigger: None,
            }],
            ..World::default()
        },
        start: [880.0, 660.0],
        ..TwinConfig::default()
    };
    let cal = cfg.camera.calibration();
    let (ru, rv) = cal.world_to_image([880.0, 660.0]);
    let (ou, ov) = cal.world_to_image([1200.0, 900.0]);
    // Without any request every frame is full, events or not.
    let mut twin = Twin::new(cfg.clone()).unwrap();
    for k in 0..12 {
        let f = twin.next_frame().unwrap();
        let FrameContent::Image(im) = f.content else {
            panic!("vision sensor gives images")
        };
        assert!(im.is_full(), "frame {k}");
        assert!(im.get(ru.round() as u32, rv.round() as u32) < 100);
    }
    // Requests take effect on the captures after them: with latency 1 the frame delivered
    // right after a request was captured before it.
    let mut twin = Twin::new(cfg).unwrap();
    let win = CaptureRequest::Window {
        origin_px: (900, 700),
        size_px: (300, 200),
    };
    let plan = [
        win,
        CaptureRequest::Binned { factor: 4 },
        win,
        CaptureRequest::Full,
        win,
        win,
        win,
        win,
    ];
    let mut expect = vec![CaptureRequest::Full, CaptureRequest::Full];
    expect.extend_from_slice(&plan[..plan.len() - 1]);
    for (k, req) in plan.iter().enumerate() {
        let f = twin.next_frame().unwrap();
        let FrameContent::Image(im) = f.content else {
            panic!("vision sensor gives images")
        };
        match expect[k] {
            CaptureRequest::Full => assert!(im.is_full(), "frame {k}"),
            CaptureRequest::Binned { factor } => {
                assert_eq!(im.binning, factor, "frame {k}");
                assert_eq!((im.window.width(), im.window.height()), (512, 384));
            }
            CaptureRequest::Window { origin_px, size_px } => {
                assert_eq!(im.binning, 1);
                assert_eq!(im.origin_px, origin_px, "frame {k}");
                assert_eq!((im.window.width(), im.window.height()), size_px);
                // The robot (inside the window) is dark; the obstacle (outside, present
                // from frame 6 on) reads the fill.
                assert!(im.get(ru.round() as u32, rv.round() as u32) < 100);
                assert_eq!(im.get(ou.round() as u32, ov.round() as u32), im.fill);
            }
        }
        twin.request_capture(*req).unwrap();
    }
    // Bad requests are refused with the value named, and leave the request in force.
    let e = twin
        .request_capture(CaptureRequest::Binned { factor: 0 })
        .unwrap_err();
    assert!(e.to_string().contains("got 0"), "{e}");
    let f = twin.next_frame().unwrap();
    let FrameContent::Image(im) = f.content else {
        panic!()
    };
    assert_eq!(im.origin_px, (900, 700));
}

#[test]
fn the_ideal_sensor_ignores_capture_requests() {
    use helinav_core::CaptureRequest;
    let mut cfg = TwinConfig::default();
    cfg.camera.sensor = SensorKind::Ideal;
    let mut a = Twin::new(cfg.clone()).unwrap();
    let mut b = Twin::new(cfg).unwrap();
    b.request_capture(CaptureRequest::Window {
        origin_px: (10, 10),
        size_px: (20, 20),
    })
    .unwrap();
    for k in 0..5 {
        let (fa, fb) = (a.next_frame().unwrap(), b.next_frame().unwrap());
        match (fa.content, fb.content) {
            (FrameContent::Pose(pa), FrameContent::Pose(pb)) => assert_eq!(pa, pb, "frame {k}"),
            other => panic!("the ideal sensor gives poses: {other:?}"),
        }
        b.request_capture(CaptureRequest::Binned { factor: 4 })
            .unwrap();
    }
}

#[test]
fn map_cells_collide_like_obstacles() {
    use helinav_planning::OccupancyGrid;
    use helinav_twin::WorldMap;
    // A 10-µm map over the workspace with a blocked column band at x ∈ [1000, 1020].
    let (cols, rows) = (176, 132);
    let mut grid = OccupancyGrid::new(cols, rows, 10.0).unwrap();
    for r in 0..rows {
        for c in 100..102 {
            grid.set_blocked(c, r, true);
        }
    }
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    cfg.world.map = Some(WorldMap::new(grid));
    let mut twin = Twin::new(cfg).unwrap();
    let mut hit = None;
    for _ in 0..600 {
        drive(&mut twin, 0.0, 8.0, 10.0);
        twin.advance_period();
        let t = twin.truth();
        let gap = 1000.0 - (t.position_um[0] + 37.5);
        if t.collision {
            hit = Some(gap);
            break;
        }
        assert!(
            (t.clearance_um - gap).abs() < 1e-6,
            "{} vs {gap}",
            t.clearance_um
        );
    }
    let gap = hit.expect("reaches the band");
    assert!(gap <= 0.0 && gap > -1.0);
}

#[test]
fn lost_frames_at_the_configured_rate() {
    let mut cfg = quiet_config();
    cfg.camera.frame_drop_prob = 0.25;
    let mut twin = Twin::new(cfg).unwrap();
    let n = 2000;
    let lost = (0..n)
        .filter(|_| matches!(twin.next_frame().unwrap().content, FrameContent::Lost))
        .count();
    // Binomial(2000, 0.25): σ ≈ 19.
    assert!((lost as f64 - 500.0).abs() < 80.0, "{lost}");
}

#[test]
fn the_sensor_does_not_change_the_physics() {
    let run = |sensor: SensorKind| {
        let mut cfg = TwinConfig {
            seed: 21,
            start: [880.0, 660.0],
            ..TwinConfig::default()
        };
        cfg.camera.sensor = sensor;
        cfg.camera.frame_drop_prob = 0.3;
        let mut twin = Twin::new(cfg).unwrap();
        drive(&mut twin, 0.5, 8.0, 10.0);
        (0..10)
            .map(|_| {
                twin.next_frame().unwrap();
                twin.truth().position_um.map(f64::to_bits)
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(SensorKind::Ideal), run(SensorKind::Vision));
}

#[test]
fn triggered_events_appear_when_the_robot_comes_within_reach() {
    use helinav_twin::{Event, Trigger};
    // The robot swims along +x from (500, 660) at f = 6 Hz; four triggered obstacles:
    // 0: a disc at x = 800 (edge at 770), appearing once the centre comes within 150 µm of it;
    // 1: a disc armed only after event 0, reach 500 µm: the robot is already inside it when
    //    event 0 arms it, so its moment has passed and it does not appear in this pass;
    // 2: a disc on the path 30 µm ahead, armed from the start and within reach, but over the
    //    body: never;
    // 3: a disc at x = 900 (edge 870), armed after event 0, reach 100 µm: when the robot
    //    comes within 100 µm of it, after event 0.
    let disc = |x: f64, y: f64, r: f64| Shape::Circle {
        center: [x, y],
        radius: r,
    };
    let trig = |armed_s: f64, within: f64, after: Option<usize>| {
        Some(Trigger {
            armed_s,
            robot_within_um: Some(within),
            after_event: after,
        })
    };
    let pending = |shape: Shape, trigger: Option<Trigger>| Event {
        at_s: f64::INFINITY,
        shape,
        velocity_um_s: [0.0, 0.0],
        trigger,
    };
    let mut cfg = quiet_config();
    cfg.actuation = ideal_coils();
    cfg.start = [500.0, 660.0];
    cfg.start_heading_rad = 0.0;
    cfg.world.events = vec![
        pending(disc(800.0, 660.0, 30.0), trig(0.5, 150.0, None)),
        pending(disc(1000.0, 900.0, 30.0), trig(0.5, 500.0, Some(0))),
        pending(disc(530.0, 660.0, 10.0), trig(0.0, 1000.0, None)),
        pending(disc(900.0, 660.0, 30.0), trig(0.0, 100.0, Some(0))),
    ];
    let mut twin = Twin::new(cfg).unwrap();
    let mut fired_at_x = [None; 4];
    for _ in 0..2000 {
        let x_before = twin.truth().position_um[0];
        let t_before = twin.time_s();
        drive(&mut twin, 0.0, 6.0, 10.0);
        twin.advance_period();
        for (k, t) in twin.event_times_s().iter().enumerate() {
            if let Some(t) = t
                && fired_at_x[k].is_none()
            {
                // Fired at the start of the period just run.
                assert!(
                    (t - t_before).abs() < 1e-9,
                    "event {k} at {t}, period {t_before}"
                );
                fired_at_x[k] = Some(x_before);
            }
        }
        if twin.truth().position_um[0] > 800.0 {
            break;
        }
    }
    assert!(twin.truth().position_um[0] > 800.0, "the robot swam on");
    // Event 0: the first period whose start has the centre within 150 µm of the edge (770).
    let x0 = fired_at_x[0].expect("event 0 appears");
    assert!((620.0..621.0).contains(&x0), "event 0 fired at x = {x0}");
    assert_eq!(
        fired_at_x[1], None,
        "event 1 was armed with the robot inside its reach"
    );
    assert_eq!(fired_at_x[2], None, "event 2 would have covered the body");
    // Event 3: armed by event 0 (robot 250 µm from it then), fired on coming within 100 µm.
    let x3 = fired_at_x[3].expect("event 3 appears");
    assert!((770.0..771.0).contains(&x3), "event 3 fired at x = {x3}");
}
