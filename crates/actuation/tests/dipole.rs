//! The point-dipole field and gradient against the closed-form dipole laws.

use helinav_actuation::dipole::{
    MU0, dipole_field_mt, dipole_gradient_mt_per_m, moment_for_on_axis_field,
};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// μ0/(4π) in mT·m/A from the CODATA 2018 μ0 = 1.256 637 062 12e-6 T·m/A (the independent
/// truth here is the dipole law, not the constant).
const K: f64 = 1.256_637_062_12e-6 / (4.0 * std::f64::consts::PI) * 1e3;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn mu0_is_the_2018_value() {
    assert!(rel(MU0 / (4.0 * std::f64::consts::PI), 1.000_000_000_55e-7) < 1e-11);
}

#[test]
fn on_axis_field_is_2m_over_r3() {
    let m = 3.7; // A·m²
    for &r in &[0.01, 0.0735, 0.0935, 0.2] {
        for dir in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let b = dipole_field_mt(&(dir * m), &(dir * r));
            let expect = 2.0 * K * m / r.powi(3);
            assert!(
                rel(b.norm(), expect) < 1e-12,
                "r = {r}: {} vs {expect}",
                b.norm()
            );
            assert!(
                (b.normalize() - dir).norm() < 1e-12,
                "on-axis field is along m"
            );
            // Behind the dipole (r → −r) the field is the same: B is even in r.
            let back = dipole_field_mt(&(dir * m), &(-dir * r));
            assert!((back - b).norm() < 1e-12 * b.norm());
        }
    }
}

#[test]
fn equatorial_field_is_minus_m_over_r3() {
    let m = 2.0;
    let mom = Vector3::z() * m;
    for &r in &[0.02, 0.05, 0.1] {
        for phi in [0.0f64, 0.7, 2.0, 4.0] {
            let p = Vector3::new(phi.cos(), phi.sin(), 0.0) * r;
            let b = dipole_field_mt(&mom, &p);
            let expect = -K * m / r.powi(3);
            assert!(rel(b.z, expect) < 1e-12);
            assert!(b.x.abs() < 1e-15 * expect.abs() * 10.0 && b.y.abs() < 1e-14 * expect.abs());
        }
    }
}

#[test]
fn spherical_components_match_the_textbook_form() {
    // B_r = 2K m cos ϑ / r³, B_ϑ = K m sin ϑ / r³, m along z.
    let m = 1.3;
    let mom = Vector3::z() * m;
    for &th in &[0.1f64, 0.5, 1.0, 1.4, 2.0, 3.0] {
        let r = 0.08;
        let rhat = Vector3::new(th.sin(), 0.0, th.cos());
        let that = Vector3::new(th.cos(), 0.0, -th.sin());
        let b = dipole_field_mt(&mom, &(rhat * r));
        let scale = K * m / r.powi(3);
        assert!((b.dot(&rhat) - 2.0 * scale * th.cos()).abs() < 1e-12 * scale);
        assert!((b.dot(&that) - scale * th.sin()).abs() < 1e-12 * scale);
    }
}

#[test]
fn calibration_moment_inverts_the_on_axis_law() {
    let m = moment_for_on_axis_field(1.5, 0.0935);
    let b = dipole_field_mt(&(Vector3::x() * m), &(Vector3::x() * 0.0935));
    assert!(rel(b.x, 1.5) < 1e-13);
}

fn numeric_gradient(m: &Vector3<f64>, r: &Vector3<f64>) -> Matrix3<f64> {
    let h = 1e-6 * r.norm();
    let mut g = Matrix3::zeros();
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = h;
        // Fourth-order central difference.
        let d = (dipole_field_mt(m, &(r - e * 2.0)) - dipole_field_mt(m, &(r - e)) * 8.0
            + dipole_field_mt(m, &(r + e)) * 8.0
            - dipole_field_mt(m, &(r + e * 2.0)))
            / (12.0 * h);
        g.set_column(j, &d);
    }
    g
}

proptest! {
    #[test]
    fn gradient_matches_finite_differences_and_is_symmetric_traceless(
        mx in -3.0f64..3.0, my in -3.0f64..3.0, mz in -3.0f64..3.0,
        rx in -0.1f64..0.1, ry in -0.1f64..0.1, rz in -0.1f64..0.1,
    ) {
        let r = Vector3::new(rx, ry, rz);
        prop_assume!(r.norm() > 0.01);
        let m = Vector3::new(mx, my, mz);
        prop_assume!(m.norm() > 0.1);
        let g = dipole_gradient_mt_per_m(&m, &r);
        let n = numeric_gradient(&m, &r);
        let scale = 3.0 * K * m.norm() / r.norm().powi(4);
        prop_assert!((g - n).amax() < 1e-7 * scale, "analytic {g} numeric {n}");
        // Curl-free: symmetric. Divergence-free: traceless.
        prop_assert!((g - g.transpose()).amax() < 1e-12 * scale);
        prop_assert!(g.trace().abs() < 1e-12 * scale);
    }
}
