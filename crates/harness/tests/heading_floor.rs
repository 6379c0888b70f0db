//! The floor that Brownian motion puts under the steady heading error E_θ, as the metrics
//! measure it (docs/physics.md "Metrics use ground truth": the true course averaged over N
//! whole field rotations, T = N/f; N = 8 for `steady_heading_error_rad`, N = 1 for
//! `steady_heading_error_1rot_rad`).
//!
//! Over the window the robot advances v·T, while Brownian motion moves it sideways by a
//! Gaussian of variance 2·D·T (D = D_t · near-wall factor). The course angle therefore
//! scatters by σ_θ ≈ √(2·D·T)/(v·T) and its mean absolute value is √(2/π)·σ_θ, whatever a
//! controller does ([`helinav_supervisor::heading_floor`], with the window start interpolated
//! between camera frames).
//!
//! At the docs/physics.md defaults (D = 0.016·0.5 µm²/s, f = 8 Hz, v = F(8 Hz)) the closed form
//! gives mean |E_θ| ≈ 0.0141 rad for one rotation (above the paper's 0.013 rad before any
//! control error is added) and ≈ 0.0051 rad for eight. This test runs the twin open-loop (a
//! constant rotating field straight ahead, Brownian motion the only disturbance) through the
//! metrics' own truth probe and checks the closed form for N = 1 and N = 8.

use helinav_actuation::{ActuationParams, rotating_field_program, world_um_to_m};
use helinav_core::Plant;
use helinav_harness::twin_rig::TwinTruth;
use helinav_supervisor::heading_floor::brownian_heading_floor_sampled_rad;
use helinav_twin::{CameraParams, DisturbanceParams, SensorKind, Twin, TwinConfig};
use std::f64::consts::TAU;

fn drive(twin: &mut Twin, f_hz: f64) {
    let phase = (TAU * f_hz * twin.time_s()).rem_euclid(TAU);
    let c = twin.config().world.center_um();
    let p = world_um_to_m(twin.truth().body_center_um, c, 0.0);
    let tau = twin.config().actuation.coil_tau_ms * 1e-3;
    let t0 = twin.time_s();
    let cmd = rotating_field_program(twin.coil_system(), &p, 0.0, 0.0, 10.0, f_hz, t0, phase, tau)
        .unwrap();
    twin.command_program(&cmd.program).unwrap();
}

/// Open loop: (mean |E_θ| over N rotations, mean |E_θ| over one rotation, mean course speed,
/// D) against the straight path (direction 0).
fn open_loop_heading_error(seed: u64, f_hz: f64, seconds: f64, n: u32) -> [f64; 4] {
    let cfg = TwinConfig {
        seed,
        disturbance: DisturbanceParams {
            drift_sigma_um_s: 0.0,
            wall_drift_ratio: 0.0,
            wobble_um: 0.0,
            gradient_drift: false,
            white_noise_um_s: 0.0,
            ..DisturbanceParams::default()
        },
        actuation: ActuationParams {
            saturation: false,
            hysteresis_frac: 0.0,
            ..ActuationParams::default()
        },
        camera: CameraParams {
            sensor: SensorKind::Ideal,
            ..CameraParams::default()
        },
        start: [150.0, 660.0],
        start_heading_rad: 0.0,
        ..TwinConfig::default()
    };
    let d = cfg.disturbance.brownian_effective_d_um2_s();
    let mut twin = Twin::new(cfg).unwrap();
    let mut probe = TwinTruth::with_rotations(n);
    let (mut sum_n, mut sum_1, mut sum_speed, mut k_n) = (0.0, 0.0, 0.0, 0.0);
    let frames = (seconds * 30.0) as usize;
    for k in 0..frames {
        drive(&mut twin, f_hz);
        twin.advance_period();
        let s = probe.sample_twin(&twin);
        if k < 30 || s.course_window_um.is_none() {
            continue; // the coil transient, and until the whole window of history exists
        }
        let (c, c1) = (s.course_um_s, s.course_1rot_um_s);
        sum_n += c[1].atan2(c[0]).abs();
        sum_1 += c1[1].atan2(c1[0]).abs();
        sum_speed += c[0].hypot(c[1]);
        k_n += 1.0;
    }
    [sum_n / k_n, sum_1 / k_n, sum_speed / k_n, d]
}

#[test]
fn brownian_sets_the_heading_error_floor_of_one_and_eight_rotations() {
    // Runs of 1300 µm of travel across the 1761 µm workspace, 16 seeds each (the 8-rotation
    // windows are 8× fewer independent samples).
    for (f_hz, seconds) in [(8.0, 65.0), (6.0, 85.0)] {
        let runs: Vec<[f64; 4]> = (1..=16u64)
            .map(|seed| open_loop_heading_error(seed, f_hz, seconds, 8))
            .collect();
        let k = runs.len() as f64;
        let mean_8 = runs.iter().map(|r| r[0]).sum::<f64>() / k;
        let mean_1 = runs.iter().map(|r| r[1]).sum::<f64>() / k;
        let v = runs.iter().map(|r| r[2]).sum::<f64>() / k;
        let d = runs[0][3];
        let h = 1.0 / 30.0;
        let want_1 = brownian_heading_floor_sampled_rad(d, v, 1.0 / f_hz, h);
        let want_8 = brownian_heading_floor_sampled_rad(d, v, 8.0 / f_hz, h);
        eprintln!(
            "f = {f_hz} Hz, v = {v:.3} µm/s, D = {d} µm²/s: mean |E_θ| over 1 rotation \
             {mean_1:.5} rad (closed form {want_1:.5}), over 8 rotations {mean_8:.5} rad \
             (closed form {want_8:.5})"
        );
        // 1 rotation: ≈ 8000 independent windows, s.e. of the mean ≈ 0.8 %.
        assert!(
            (mean_1 - want_1).abs() < 0.05 * want_1,
            "1 rotation: {mean_1} against {want_1}"
        );
        // 8 rotations: ≈ 1000 independent windows, s.e. ≈ 2.4 %.
        assert!(
            (mean_8 - want_8).abs() < 0.08 * want_8,
            "8 rotations: {mean_8} against {want_8}"
        );
        // The floors differ by √8, the window's point.
        assert!((want_1 / want_8 - 8f64.sqrt()).abs() < 0.06 * 8f64.sqrt());
    }
}
