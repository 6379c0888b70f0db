//! Coil dynamics against analytic truth: erf (`libm`'s, against tabulated values) and its
//! inverse, the first-order lag's step and frequency response, the slew limit, the saturation
//! curve, the hysteresis width.

use helinav_actuation::erf_inv;
use helinav_actuation::hysteresis::PlayOperator;
use helinav_actuation::{ActuationError, ActuationParams, CoilBank, Saturation};
use libm::erf;
use std::f64::consts::{PI, TAU};

/// (x, erf x) to 16 digits (A&S Table 7.1 extended; values of glibc's erf).
const ERF_TABLE: [(f64, f64); 20] = [
    (1e-10, 1.1283791670955126e-10),
    (0.1, 0.1124629160182849),
    (0.25, 0.2763263901682369),
    (0.44, 0.4662251152779575),
    (0.5, 0.5204998778130465),
    (0.75, 0.7111556336535151),
    (0.84, 0.7651427114549946),
    (0.8437, 0.7671979750524579),
    (0.85, 0.7706680576083526),
    (0.95, 0.8208908072732779),
    (1.0, 0.8427007929497149),
    (1.5, 0.9661051464753108),
    (2.0, 0.9953222650189527),
    (2.5, 0.999593047982555),
    (2.9, 0.9999589021219005),
    (3.0, 0.9999779095030014),
    (3.5, 0.9999992569016276),
    (4.0, 0.9999999845827421),
    (5.0, 0.9999999999984626),
    (5.9, 0.9999999999999999),
];

#[test]
fn erf_matches_tabulated_values() {
    for (x, e) in ERF_TABLE {
        assert!(
            (erf(x) - e).abs() <= 2e-16 + 4e-16 * e,
            "erf({x}) = {} vs {e}",
            erf(x)
        );
        assert!((erf(-x) + e).abs() <= 2e-16 + 4e-16 * e);
    }
    assert_eq!(erf(0.0), 0.0);
    assert_eq!(erf(7.0), 1.0);
    assert_eq!(erf(f64::INFINITY), 1.0);
    assert_eq!(erf(f64::NEG_INFINITY), -1.0);
    assert!(erf(f64::NAN).is_nan());
    // erfc in the tail, where 1 − erf carries the information: erfc(3.5) = 7.430983723414128e-07.
    assert!(((1.0 - erf(3.5)) - 7.430983723414128e-07).abs() < 1e-16 * 1e3);
}

#[test]
fn erf_inverse_round_trips() {
    for k in -999..=999 {
        let y = k as f64 / 1000.0;
        let x = erf_inv(y);
        assert!((erf(x) - y).abs() < 1e-15, "erf(erf_inv({y})) = {}", erf(x));
    }
    assert!(erf_inv(1.5).is_nan());
    assert_eq!(erf_inv(1.0), f64::INFINITY);
}

#[test]
fn saturation_has_slope_one_at_zero_and_limit_a() {
    let i_max = 5.0;
    let s = Saturation::for_max_current(i_max);
    assert_eq!(s.a, 10.0);
    assert!((s.a * s.b - PI.sqrt() / 2.0).abs() < 1e-15);
    // Slope at 0: central difference and the analytic slope.
    let h = 1e-6;
    let slope = (s.apply(h) - s.apply(-h)) / (2.0 * h);
    assert!((slope - 1.0).abs() < 1e-9, "slope {slope}");
    assert!((s.slope(0.0) - 1.0).abs() < 1e-15);
    // Limit a for large currents, odd, monotone.
    assert!((s.apply(1e3 * i_max) - s.a).abs() < 1e-12);
    assert!((s.apply(-1e3 * i_max) + s.a).abs() < 1e-12);
    // At the current limit: 2·erf(√π/4)·I_max = 0.938·I_max.
    let at_max = s.apply(i_max);
    assert!(
        (at_max - 2.0 * 0.4691159489300593 * i_max).abs() < 1e-12,
        "{at_max}"
    );
    let mut prev = s.apply(-20.0);
    for k in -199..=200 {
        let v = s.apply(k as f64 * 0.1);
        assert!(v > prev);
        assert!(
            v.abs() <= (k as f64 * 0.1).abs() + 1e-15,
            "saturation never amplifies"
        );
        prev = v;
    }
    for k in -90..=90 {
        let e = k as f64 * 0.1;
        assert!((s.apply(s.inverse(e)) - e).abs() < 1e-12);
    }
    assert!(s.inverse(10.0).is_nan());
}

fn params(tau_ms: f64, slew: f64, sat: bool, hyst: f64) -> ActuationParams {
    ActuationParams {
        coil_tau_ms: tau_ms,
        slew_a_per_ms: slew,
        saturation: sat,
        hysteresis_frac: hyst,
        ..Default::default()
    }
}

#[test]
fn first_order_lag_matches_the_analytic_step_response() {
    // Linear chain (no saturation, no hysteresis, slew out of the way): I(t) = I∞ (1 − e^{−t/τ}).
    for dt in [1e-4, 1e-3, 5e-3] {
        let mut bank = CoilBank::new(&params(10.0, 1e6, false, 0.0)).unwrap();
        let set = [2.0, -1.0, 0.5, 0.0, 4.0, -4.0, 3.0, 1.0];
        let mut t = 0.0;
        for _ in 0..(0.1 / dt) as usize {
            let eff = bank.step(&set, dt).unwrap();
            t += dt;
            for k in 0..8 {
                let truth = set[k] * (1.0 - (-t / 0.010f64).exp());
                assert!(
                    (eff[k] - truth).abs() < 1e-12,
                    "dt {dt}, t {t}: {} vs {truth}",
                    eff[k]
                );
                assert_eq!(bank.currents_a()[k], eff[k]);
            }
        }
        assert!((bank.time_s() - 0.1).abs() < 1e-12);
    }
}

#[test]
fn lag_gives_the_analytic_amplitude_and_phase_at_10_hz() {
    // docs/physics.md: τ = 10 ms at 10 Hz → amplitude 1/√(1+(ωτ)²) = 0.847, phase lag atan(ωτ) = 32.1°.
    let mut bank = CoilBank::new(&params(10.0, 1e6, false, 0.0)).unwrap();
    let (f, dt) = (10.0, 1e-5);
    let w = TAU * f;
    let n_per = (1.0 / (f * dt)).round() as usize;
    let (mut c, mut s) = (0.0, 0.0);
    for k in 0..(20 * n_per) {
        // Hold the set-point sampled at the middle of each step (zero-order hold).
        let t_mid = (k as f64 + 0.5) * dt;
        let set = [t_mid.mul_add(w, 0.0).sin(); 8];
        let eff = bank.step(&set, dt).unwrap();
        if k >= 10 * n_per {
            let t = (k + 1) as f64 * dt;
            c += eff[0] * (w * t).cos();
            s += eff[0] * (w * t).sin();
        }
    }
    let n = (10 * n_per) as f64;
    let (c, s) = (2.0 * c / n, 2.0 * s / n);
    let amp = c.hypot(s);
    let lag = (-c).atan2(s);
    let wt = w * 0.010;
    assert!(
        (amp - 1.0 / (1.0 + wt * wt).sqrt()).abs() < 1e-3,
        "amplitude {amp}"
    );
    assert!(
        (lag - wt.atan()).abs() < 2e-3,
        "phase lag {} deg",
        lag.to_degrees()
    );
}

#[test]
fn slew_limit_bounds_the_rate_and_then_hands_over_to_the_lag() {
    // From rest to 5 A with τ = 10 ms wants 0.5·(1 − e^{−0.1}) ≈ 0.476 A in the first ms
    // (below the default 0.5 A/ms), but a −5 → +5 A reversal wants 0.95 A/ms and is limited.
    let mut bank = CoilBank::new(&params(10.0, 0.5, false, 0.0)).unwrap();
    let up = [5.0; 8];
    let down = [-5.0; 8];
    for _ in 0..500 {
        bank.step(&down, 1e-3).unwrap();
    }
    assert!((bank.currents_a()[0] + 5.0).abs() < 1e-9);
    let mut prev = bank.currents_a()[0];
    let mut limited = 0;
    for _ in 0..100 {
        bank.step(&up, 1e-3).unwrap();
        let now = bank.currents_a()[0];
        let lag_step = (5.0 - prev) * (1.0 - (-0.1f64).exp());
        let expect = lag_step.min(0.5);
        assert!(
            (now - prev - expect).abs() < 1e-12,
            "step {} vs {expect}",
            now - prev
        );
        if lag_step > 0.5 {
            limited += 1;
        }
        prev = now;
    }
    // The limit binds while 5 − I > 0.5/(1 − e^{−0.1}) = 5.25 A, i.e. for I < −0.25 A.
    assert!(limited >= 9, "slew-limited steps: {limited}");
    // With a sub-stepped long step the same holds: 10 ms at 0.5 A/ms moves at most 5 A.
    let mut b2 = CoilBank::new(&params(0.0, 0.5, false, 0.0)).unwrap();
    b2.step(&[4.0; 8], 4e-3).unwrap();
    assert!((b2.currents_a()[3] - 2.0).abs() < 1e-12);
    b2.step(&[4.0; 8], 4e-3).unwrap();
    assert!((b2.currents_a()[3] - 4.0).abs() < 1e-12);
}

#[test]
fn set_points_are_clipped_to_the_limit() {
    let mut bank = CoilBank::new(&params(0.0, 1e6, false, 0.0)).unwrap();
    let eff = bank
        .step(&[9.0, -9.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 1e-3)
        .unwrap();
    assert_eq!(&eff[..3], &[5.0, -5.0, 1.0]);
}

#[test]
fn hysteresis_loop_has_the_configured_width() {
    // Play operator alone: ascending branch y = x − w/2, descending y = x + w/2.
    let w = 0.15;
    let mut p = PlayOperator::new(w);
    let mut up_cross = None;
    let mut down_cross = None;
    let mut prev = (0.0, p.output());
    let tri = |k: usize| {
        let s = (k % 4000) as f64 / 1000.0; // 0..4
        if s < 1.0 {
            s
        } else if s < 3.0 {
            2.0 - s
        } else {
            s - 4.0
        }
    };
    for k in 0..8000 {
        let x = tri(k);
        let y = p.update(x);
        assert!((y - x).abs() <= w / 2.0 + 1e-15);
        if k >= 4000 {
            let rising = x > prev.0;
            if prev.1 < 0.0 && y >= 0.0 && rising {
                up_cross.get_or_insert(x);
            }
            if prev.1 > 0.0 && y <= 0.0 && !rising {
                down_cross.get_or_insert(x);
            }
        }
        prev = (x, y);
    }
    let width = up_cross.unwrap() - down_cross.unwrap();
    assert!((width - w).abs() < 1.1e-3, "loop width {width}");
    assert!((p.width() - w).abs() < 1e-15);

    // In the bank: width hysteresis_frac·I_max = 0.15 A on the effective current; remanence w/2.
    let mut bank = CoilBank::new(&params(0.0, 1e6, false, 0.03)).unwrap();
    bank.step(&[3.0; 8], 1e-3).unwrap();
    let up = bank.effective_currents_a()[0];
    assert!((up - (3.0 - 0.075)).abs() < 1e-12);
    let rem = bank.step(&[0.0; 8], 1e-3).unwrap()[0];
    assert!((rem - 0.075).abs() < 1e-12, "remanence {rem}");
    // Reversing by less than the width changes nothing.
    let held = bank.step(&[0.1; 8], 1e-3).unwrap()[0];
    assert!((held - 0.075).abs() < 1e-12);
    bank.reset();
    assert_eq!(bank.effective_currents_a(), [0.0; 8]);
}

#[test]
fn full_chain_saturates_and_lags() {
    // Defaults: a held 5 A set-point settles at I_eff = a·erf(b·5) − w/2.
    let mut bank = CoilBank::new(&ActuationParams::default()).unwrap();
    for _ in 0..300 {
        bank.step(&[5.0; 8], 1e-3).unwrap();
    }
    let eff = bank.effective_currents_a()[0];
    let expect = 2.0 * 0.4691159489300593 * 5.0 - 0.075;
    assert!((eff - expect).abs() < 1e-9, "{eff} vs {expect}");
}

#[test]
fn failed_coils_carry_no_current() {
    let p = ActuationParams {
        failed_coils: vec![3],
        ..Default::default()
    };
    let mut bank = CoilBank::new(&p).unwrap();
    let eff = bank.step(&[1.0; 8], 1e-3).unwrap();
    assert_eq!(eff[2], 0.0);
    assert!(eff[0] > 0.0);
    bank.set_failed(1, true).unwrap();
    assert_eq!(bank.step(&[1.0; 8], 1e-3).unwrap()[0], 0.0);
    assert_eq!(bank.failed()[..3], [true, false, true]);
    assert!(bank.set_failed(9, true).is_err());
}

#[test]
fn bad_steps_and_set_points_are_errors_and_leave_the_state() {
    let mut bank = CoilBank::new(&ActuationParams::default()).unwrap();
    bank.step(&[1.0; 8], 1e-3).unwrap();
    let before = bank.clone();
    assert!(matches!(
        bank.step(&[1.0; 8], 0.0),
        Err(ActuationError::BadTimeStep { .. })
    ));
    assert!(matches!(
        bank.step(&[1.0; 8], -1e-3),
        Err(ActuationError::BadTimeStep { .. })
    ));
    assert!(matches!(
        bank.step(&[1.0; 8], f64::NAN),
        Err(ActuationError::BadTimeStep { .. })
    ));
    let mut bad = [0.0; 8];
    bad[4] = f64::INFINITY;
    assert!(matches!(
        bank.step(&bad, 1e-3),
        Err(ActuationError::NonFinite { .. })
    ));
    assert_eq!(bank, before);
}

#[test]
fn saturation_precompensation_restores_the_effective_currents() {
    // No lag, no hysteresis: the bank applies only the saturation curve.
    let mut bank = CoilBank::new(&params(0.0, 1e6, true, 0.0)).unwrap();
    let sat = Saturation::for_max_current(5.0);
    let want = [2.2, -2.2, 4.6, -1.0, 0.0, 0.3, -4.6, 3.9];
    let set = sat.precompensate(&want, 5.0);
    let eff = bank.step(&set, 1e-3).unwrap();
    for k in 0..8 {
        assert!(
            (eff[k] - want[k]).abs() < 1e-12,
            "coil {}: {} vs {}",
            k + 1,
            eff[k],
            want[k]
        );
        assert!(
            set[k].abs() >= want[k].abs(),
            "saturation needs more current, never less"
        );
    }
    // Without compensation 2.2 A gives 1.3 % less.
    let raw = CoilBank::new(&params(0.0, 1e6, true, 0.0))
        .unwrap()
        .step(&[2.2; 8], 1e-3)
        .unwrap()[0];
    assert!((raw / 2.2 - 1.0 + 0.0127).abs() < 5e-4, "{}", raw / 2.2);
    // Out of reach: clipped to the limit.
    let far = sat.precompensate(&[6.0, -4.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 5.0);
    assert_eq!((far[0], far[1]), (5.0, -5.0));
}
