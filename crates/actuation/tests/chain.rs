//! The whole chain the twin runs: eq. 23 → allocation → coil bank (1 ms steps) → field made
//! by the coils. Against linear theory when saturation and hysteresis are off; with the
//! defaults, the field still rotates about A at f.

use helinav_actuation::{
    ActuationParams, CoilBank, CoilSystem, field_angular_velocity, propulsion_axis, rotating_field,
};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Runs 2 s of an 8 Hz rotating field at heading θ = 0.6 and returns, over the last second,
/// (min |B|, max |B|, mean angular velocity vector, phase lag of the made field behind the
/// commanded one at the end, rad).
fn run(params: &ActuationParams) -> (f64, f64, Vector3<f64>, f64) {
    let sys = CoilSystem::new(params).unwrap();
    let mut bank = CoilBank::new(params).unwrap();
    let (f, h, th) = (8.0, 1e-3, 0.6);
    let p = Vector3::new(2e-4, -1e-4, 0.0);
    let n = 2000;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let mut w_sum = Vector3::zeros();
    let mut count = 0.0;
    let mut prev_b: Option<Vector3<f64>> = None;
    let mut lag = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        // The set-point is held over [t, t + h) (zero-order hold, as a DAQ does).
        let cmd = rotating_field(th, 0.0, TAU * f * t, params.field_mt);
        let i = sys.allocate(&p, &cmd).unwrap().currents_a;
        let eff = bank.step(&i, h).unwrap();
        let b = sys.field(&p, &eff);
        if k >= n / 2 {
            lo = lo.min(b.norm());
            hi = hi.max(b.norm());
            if let Some(pb) = prev_b {
                let mid = (b + pb) / 2.0;
                if let Some(w) = field_angular_velocity(&mid, &((b - pb) / h)) {
                    w_sum += w;
                    count += 1.0;
                }
            }
            // Phase of the made field (at t + h) behind the command at t + h.
            let target = rotating_field(th, 0.0, TAU * f * (t + h), 1.0);
            lag = (b.normalize().dot(&target)).clamp(-1.0, 1.0).acos();
        }
        prev_b = Some(b);
    }
    (lo, hi, w_sum / count, lag)
}

#[test]
fn linear_chain_matches_first_order_theory() {
    let params = ActuationParams {
        saturation: false,
        hysteresis_frac: 0.0,
        ..Default::default()
    };
    let (lo, hi, w, lag) = run(&params);
    eprintln!(
        "linear: |B| in [{lo:.4}, {hi:.4}] mT, lag {lag:.4} rad, ω {:.4} Hz",
        w.norm() / TAU
    );
    let wt = TAU * 8.0 * 0.010;
    let gain = 1.0 / (1.0 + wt * wt).sqrt(); // 0.893
    // Zero-order hold adds half a step of delay: lag = atan(ωτ) + ω·h/2.
    let expect_lag = wt.atan() + TAU * 8.0 * 0.5e-3;
    assert!(
        (lo - gain * 10.0).abs() < 0.005 && (hi - gain * 10.0).abs() < 0.005,
        "|B| in [{lo}, {hi}], theory {}",
        gain * 10.0
    );
    assert!(
        (lag - expect_lag).abs() < 0.01,
        "lag {lag} rad vs {expect_lag}"
    );
    let a = propulsion_axis(0.6, 0.0);
    assert!((w - a * TAU * 8.0).norm() < 0.01 * TAU * 8.0, "ω = {w}");
}

#[test]
fn default_chain_still_rotates_about_a_at_f() {
    let (lo, hi, w, lag) = run(&ActuationParams::default());
    eprintln!(
        "default: |B| in [{lo:.4}, {hi:.4}] mT, lag {lag:.4} rad, ω {:.4} Hz, axis error {:.2e} rad",
        w.norm() / TAU,
        w.normalize()
            .dot(&propulsion_axis(0.6, 0.0))
            .clamp(-1.0, 1.0)
            .acos()
    );
    let a = propulsion_axis(0.6, 0.0);
    // Axis: within 0.02 rad of A; rate: 2πf within 1 %.
    assert!(w.normalize().dot(&a) > (0.02f64).cos(), "axis {w}");
    assert!(
        (w.norm() / (TAU * 8.0) - 1.0).abs() < 0.01,
        "rate {}",
        w.norm() / TAU
    );
    // Amplitude: the lag's 0.893, a little less from saturation (≈ 1 % at 2 A) and hysteresis.
    assert!(lo > 8.2 && hi < 9.0, "|B| in [{lo}, {hi}]");
}
