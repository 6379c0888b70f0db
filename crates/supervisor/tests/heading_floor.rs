//! The floor that Brownian motion puts under the steady heading error E_θ, as the metrics
//! measure it (docs/physics.md "Metrics use ground truth": the true course averaged over one field
//! rotation period T = 1/f).
//!
//! Over one period the robot advances v·T = κ (one advance per revolution, 2.5 µm), while
//! Brownian motion moves it sideways by a Gaussian of variance 2·D·T (D = D_t · near-wall
//! factor). The course angle therefore scatters by σ_θ ≈ √(2·D·T)/(v·T) and its mean absolute
//! value is √(2/π)·σ_θ, whatever a controller does: the displacement happens inside the window,
//! faster than the camera (0.26 µm centroid noise) can see it. The window's start is
//! interpolated linearly between camera frames (h = 1/fps, a fraction `a` of a frame after a
//! sample), which lowers the variance to 2·D·(T − a(1 − a)·h).
//!
//! At the docs/physics.md defaults (D = 0.016·0.5 µm²/s, f = 8 Hz, v = F(8 Hz)) the closed form gives
//! mean |E_θ| ≈ 0.0141 rad: above the paper's 0.013 rad before any control error is added.
//! This test runs the twin open-loop (a constant rotating field straight ahead, Brownian motion
//! the only disturbance) through the metrics' own truth probe and checks the closed form.

use helinav_actuation::{ActuationParams, rotating_field_program, world_um_to_m};
use helinav_core::Plant;
use helinav_supervisor::follow::TruthProbe;
use helinav_supervisor::twin_rig::TwinTruth;
use helinav_twin::{CameraParams, DisturbanceParams, SensorKind, Twin, TwinConfig};
use std::f64::consts::{PI, TAU};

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

/// Mean |E_θ| against the straight path (direction 0) and the mean course speed, open loop.
fn open_loop_heading_error(seed: u64, f_hz: f64, seconds: f64) -> (f64, f64, f64) {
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
    let mut probe = TwinTruth::new();
    let (mut sum_abs, mut sum_speed, mut n) = (0.0, 0.0, 0.0);
    let frames = (seconds * 30.0) as usize;
    for k in 0..frames {
        drive(&mut twin, f_hz);
        twin.advance_period();
        let s = probe.sample(&twin);
        if k < 30 || s.course_window_um.is_none() {
            continue; // the coil transient, and until one period of history exists
        }
        let c = s.course_um_s;
        sum_abs += c[1].atan2(c[0]).abs();
        sum_speed += c[0].hypot(c[1]);
        n += 1.0;
    }
    (sum_abs / n, sum_speed / n, d)
}

fn closed_form(d: f64, f_hz: f64, v: f64, fps: f64) -> f64 {
    let t = 1.0 / f_hz;
    let h = 1.0 / fps;
    // Fraction of a frame between the sample before the window start and the start.
    let back = t / h;
    let a = 1.0 - (back - back.floor());
    let a = if (a - 1.0).abs() < 1e-12 { 0.0 } else { a };
    let var = 2.0 * d * (t - a * (1.0 - a) * h);
    (2.0 / PI).sqrt() * var.sqrt() / (v * t)
}

#[test]
fn brownian_sets_the_heading_error_floor() {
    // Runs of 1300 µm of travel across the 1761 µm workspace, several seeds each.
    for (f_hz, seconds) in [(8.0, 65.0), (6.0, 85.0)] {
        let runs: Vec<(f64, f64, f64)> = (1..=6u64)
            .map(|seed| open_loop_heading_error(seed, f_hz, seconds))
            .collect();
        let k = runs.len() as f64;
        let mean_abs = runs.iter().map(|r| r.0).sum::<f64>() / k;
        let v = runs.iter().map(|r| r.1).sum::<f64>() / k;
        let d = runs[0].2;
        let want = closed_form(d, f_hz, v, 30.0);
        eprintln!(
            "f = {f_hz} Hz, v = {v:.3} µm/s, D = {d} µm²/s: mean |E_θ| {mean_abs:.5} rad, closed form {want:.5}"
        );
        // ≈ 3100 independent windows at 8 Hz: s.e. of the mean ≈ 1.4 %.
        assert!(
            (mean_abs - want).abs() < 0.07 * want,
            "mean |E_θ| {mean_abs} against {want}"
        );
    }
}
