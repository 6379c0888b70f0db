//! Joint field + force allocation: the requested field and force are both made exactly
//! (checked through the independent energy-gradient force and a QR minimum-norm solution),
//! a zero-force rotating field removes the gradient pull, and the limit holds.

use helinav_actuation::{
    ActuationError, ActuationParams, CoilSystem, allocate_field_and_force, allocation_matrix,
    rotating_field,
};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use proptest::prelude::*;

fn sys() -> CoilSystem {
    CoilSystem::new(&ActuationParams::default()).unwrap()
}

/// Force on m from the energy m·B by central differences (N), independent of the gradient code.
fn force_fd(s: &CoilSystem, p: &Vector3<f64>, i: &[f64; 8], m: &Vector3<f64>) -> Vector3<f64> {
    let h = 1e-6;
    Vector3::from_fn(|j, _| {
        let mut e = Vector3::zeros();
        e[j] = h;
        (m.dot(&s.field(&(p + e), i)) - m.dot(&s.field(&(p - e), i))) * 1e-3 / (2.0 * h)
    })
}

const M_ROBOT: f64 = 1.3e-12; // A·m², docs/physics.md

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn field_and_force_are_both_made(
        x in -5e-3f64..5e-3, y in -5e-3f64..5e-3,
        th in -3.1f64..3.1, phi in 0.0f64..std::f64::consts::TAU,
        fx in -1e-13f64..1e-13, fy in -1e-13f64..1e-13, fz in -1e-13f64..1e-13,
    ) {
        let s = sys();
        let p = Vector3::new(x, y, 0.0);
        let b = rotating_field(th, 0.0, phi, 10.0);
        let m = b.normalize() * M_ROBOT;
        let f = Vector3::new(fx, fy, fz);
        let a = allocate_field_and_force(&s, &p, &b, &f, &m, &s.enabled()).unwrap();
        prop_assert!(a.currents_a.iter().all(|v| v.abs() <= 5.0));
        let k = a.scale;
        prop_assert!((s.field(&p, &a.currents_a) - b * k).norm() < 1e-9);
        let made = s.force_n(&p, &a.currents_a, &m);
        prop_assert!((made - f * k).norm() < 1e-9 * 1e-13, "force {made} vs {}", f * k);
        let fd = force_fd(&s, &p, &a.currents_a, &m);
        prop_assert!((fd - made).norm() < 1e-6 * made.norm().max(1e-14));
    }
}

#[test]
fn zero_force_field_removes_the_gradient_pull_at_5_mm() {
    let s = sys();
    let p = Vector3::new(5e-3, 0.0, 0.0);
    let mut worst_plain = 0.0f64;
    let mut worst_zero = 0.0f64;
    let mut peak_plain = 0.0f64;
    let mut peak_zero = 0.0f64;
    for step in 0..32 {
        let b = rotating_field(0.8, 0.0, step as f64 / 32.0 * std::f64::consts::TAU, 10.0);
        let m = b.normalize() * M_ROBOT;
        let plain = s.allocate(&p, &b).unwrap();
        let zero =
            allocate_field_and_force(&s, &p, &b, &Vector3::zeros(), &m, &s.enabled()).unwrap();
        assert!(!zero.saturated);
        assert!((s.field(&p, &zero.currents_a) - b).norm() < 1e-9);
        worst_plain = worst_plain.max(s.force_n(&p, &plain.currents_a, &m).norm());
        worst_zero = worst_zero.max(s.force_n(&p, &zero.currents_a, &m).norm());
        let pk = |c: &[f64; 8]| c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        peak_plain = peak_plain.max(pk(&plain.currents_a));
        peak_zero = peak_zero.max(pk(&zero.currents_a));
        // The field-only allocation is the minimum 2-norm: holding the force costs current.
        let l2 = |c: &[f64; 8]| c.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(l2(&zero.currents_a) >= l2(&plain.currents_a) * (1.0 - 1e-12));
    }
    assert!(
        worst_plain > 1e-14,
        "the plain allocation pulls: {worst_plain:e} N"
    );
    assert!(
        worst_zero < 1e-9 * worst_plain,
        "zero-force allocation: {worst_zero:e} N"
    );
    // Measured: peak currents 2.97 A (field only) vs 2.91 A (zero force) over the rotation —
    // comparable; only the 2-norm is ordered (checked per step above).
    assert!(peak_zero < 5.0 && peak_plain < 5.0);
}

#[test]
fn matches_the_qr_minimum_norm_solution() {
    // Independent: build the 6 × 8 system in SI from the per-coil gradients and solve by QR.
    let s = sys();
    let p = Vector3::new(1e-3, -2e-3, 0.0);
    let b = Vector3::new(3.0, -4.0, 2.0);
    let m = b.normalize() * M_ROBOT;
    let f = Vector3::new(2e-14, 0.0, -1e-14);
    let a = allocate_field_and_force(&s, &p, &b, &f, &m, &s.enabled()).unwrap();
    let mm = s.actuation_matrix(&p);
    let g = s.gradient_matrices(&p);
    let scale = 1e3 / M_ROBOT; // any row scaling gives the same exact solution
    let mut sys6 = DMatrix::zeros(6, 8);
    for k in 0..8 {
        let fk: Vector3<f64> = g[k].transpose() * m * 1e-3;
        for r in 0..3 {
            sys6[(r, k)] = mm[(r, k)];
            sys6[(r + 3, k)] = fk[r] * scale;
        }
    }
    let rhs = DVector::from_vec(vec![b.x, b.y, b.z, f.x * scale, f.y * scale, f.z * scale]);
    let qr = sys6.transpose().qr();
    let yv = qr.r().transpose().solve_lower_triangular(&rhs).unwrap();
    let i = qr.q() * yv;
    for k in 0..8 {
        assert!(
            (a.currents_a[k] - i[k]).abs() < 1e-9,
            "coil {}: {} vs {}",
            k + 1,
            a.currents_a[k],
            i[k]
        );
    }
}

#[test]
fn too_few_coils_for_six_constraints_is_an_error() {
    let s = sys();
    let b = Vector3::new(10.0, 0.0, 0.0);
    let m = Vector3::x() * M_ROBOT;
    let mut five = [true; 8];
    five[0] = false;
    five[4] = false;
    five[5] = false;
    let e = allocate_field_and_force(&s, &Vector3::zeros(), &b, &Vector3::zeros(), &m, &five)
        .unwrap_err();
    assert!(matches!(e, ActuationError::RankDeficient { .. }), "{e}");
    assert!(matches!(
        allocate_field_and_force(
            &s,
            &Vector3::zeros(),
            &b,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &[true; 8]
        ),
        Err(ActuationError::NonFinite { .. })
    ));
}

#[test]
fn allocation_matrix_is_a_right_inverse_with_zero_rows_for_failed_coils() {
    let s = sys();
    let p = Vector3::new(-3e-4, 5e-4, 2e-5);
    let mut mask = [true; 8];
    mask[6] = false;
    let pm = allocation_matrix(&s, &p, &mask).unwrap();
    assert!((s.actuation_matrix(&p) * pm - Matrix3::identity()).amax() < 1e-14);
    assert!(pm.row(6).iter().all(|&v| v == 0.0));
    let b = Vector3::new(1.0, 2.0, -3.0);
    let full = s.allocation_matrix(&p).unwrap() * b;
    let a = s.allocate(&p, &b).unwrap();
    for k in 0..8 {
        assert!((full[k] - a.currents_a[k]).abs() < 1e-15);
    }
}
