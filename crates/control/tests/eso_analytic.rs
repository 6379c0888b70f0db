//! The ESO (eq. 15) against its closed-form error dynamics.

use helinav_control::ControllerParams;
use helinav_control::eso::{Discretisation, Eso, error_matrix, spectral_radius_2x2};

const T: f64 = 1.0 / 30.0;

#[test]
fn default_gains_give_stable_discrete_error_dynamics() {
    let p = ControllerParams::default();
    for disc in [Discretisation::Exact, Discretisation::Euler] {
        let m = error_matrix(p.eso_bandwidth_rad_s, T, disc);
        let rho = spectral_radius_2x2(m);
        assert!(rho < 1.0, "{disc:?}: spectral radius {rho}");
        // And the matrix really contracts: M^k → 0.
        let mut e = [1.0, 1.0];
        for _ in 0..3000 {
            e = [
                m[0][0] * e[0] + m[0][1] * e[1],
                m[1][0] * e[0] + m[1][1] * e[1],
            ];
        }
        assert!(e[0].abs() < 1e-9 && e[1].abs() < 1e-9, "{disc:?}: {e:?}");
    }
    // With the default discretisation the radius is exactly e^(−ω_o T).
    let rho = spectral_radius_2x2(error_matrix(p.eso_bandwidth_rad_s, T, p.eso_discretisation));
    assert!((rho - (-p.eso_bandwidth_rad_s * T).exp()).abs() < 1e-6);
}

/// Simulates the true plant ṗ = g + D (exact sampling of a constant-velocity interval) and the
/// observer on its samples; returns the D̂ error after each sample.
fn run(omega: f64, disc: Discretisation, d: [f64; 2], g: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    let mut eso = Eso::new(omega, disc);
    let mut p = [12.0, -3.0];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        eso.update(p, g, T);
        let dh = eso.disturbance_um_s();
        out.push([d[0] - dh[0], d[1] - dh[1]]);
        p = [p[0] + T * (g[0] + d[0]), p[1] + T * (g[1] + d[1])];
    }
    out
}

#[test]
fn estimate_converges_to_a_constant_disturbance_with_the_predicted_time_constant() {
    let omega = ControllerParams::default().eso_bandwidth_rad_s;
    let d = [2.0, -1.5];
    let g = [19.7, 0.4];
    let errs = run(omega, Discretisation::Exact, d, g, 600);
    let beta = (-omega * T).exp();
    // The first sample initialises p̂ = p, D̂ = 0 (error e0 = [0, D]) and then predicts, so
    // errs[j] = M^(j+1)·e0: the D̂ error after k = j+1 steps is exactly D·β^k·(1 + k(1−β)/β)
    // (double eigenvalue β of M, M^k = β^k I + kβ^(k−1)(M − βI)).
    for (j, e) in errs.iter().enumerate() {
        let k = j + 1;
        let kf = k as f64;
        let predicted = beta.powf(kf) * (1.0 + kf * (1.0 - beta) / beta);
        for i in 0..2 {
            assert!(
                (e[i] - d[i] * predicted).abs() < 1e-9,
                "k={k} axis {i}: {} vs {}",
                e[i],
                d[i] * predicted
            );
        }
        // Close to the continuous-time law (1 + ω t)e^(−ω t) (eq. 16 with both poles at −ω_o).
        let t = kf * T;
        let cont = (1.0 + omega * t) * (-omega * t).exp();
        assert!((predicted - cont).abs() < 2.0 * omega * T, "k={k}");
    }
    // 5 % settling: (1 + x)e^(−x) = 0.05 at x ≈ 4.744 → t = 4.744/ω_o.
    let x = {
        let (mut a, mut b) = (1.0f64, 10.0f64);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if (1.0 + m) * (-m).exp() > 0.05 {
                a = m
            } else {
                b = m
            }
        }
        a
    };
    // errs[j] is the error at t = (j+1)·T; settled from the sample after the last one outside.
    let settle = errs
        .iter()
        .rposition(|e| e[0].abs() > 0.05 * d[0].abs())
        .unwrap()
        + 1;
    let t_settle = (settle + 1) as f64 * T;
    assert!(
        (t_settle - x / omega).abs() < 2.0 * T,
        "settled after {t_settle} s, predicted {} s",
        x / omega
    );
    // Finally the estimate is the disturbance.
    let last = errs.last().unwrap();
    assert!(last[0].abs() < 1e-6 && last[1].abs() < 1e-6);
}

#[test]
fn euler_discretisation_matches_its_own_poles() {
    let omega = 3.0;
    let d = [1.0, 0.0];
    let errs = run(omega, Discretisation::Euler, d, [0.0, 0.0], 200);
    let beta = 1.0 - omega * T;
    for (j, e) in errs.iter().enumerate() {
        let kf = (j + 1) as f64;
        let predicted = beta.powf(kf) * (1.0 + kf * (1.0 - beta) / beta);
        assert!((e[0] - predicted).abs() < 1e-9, "j={j}");
    }
}
