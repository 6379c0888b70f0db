//! The rotating field of eq. 23: ⟂ A, constant magnitude, rotation at 2πf about +A
//! (right-handed), R(A, φ) a proper rotation equal to the axis-angle rotation.

use helinav_actuation::{
    PhaseAccumulator, field_angular_velocity, initial_field_direction, propulsion_axis,
    rotating_field, rotating_field_rate, rotation_matrix,
};
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

#[test]
fn axis_and_initial_field_for_the_plane_case() {
    // θ = 0, α = 0: A = +x, B_ini = +z; a quarter turn later the field is A × B_ini = −y.
    let a = propulsion_axis(0.0, 0.0);
    assert!((a - Vector3::x()).norm() < 1e-15);
    assert!((initial_field_direction(0.0, 0.0) - Vector3::z()).norm() < 1e-15);
    assert!((rotating_field(0.0, 0.0, 0.0, 10.0) - Vector3::z() * 10.0).norm() < 1e-14);
    assert!((rotating_field(0.0, 0.0, FRAC_PI_2, 10.0) + Vector3::y() * 10.0).norm() < 1e-14);
    // Heading 90°: A = +y; a quarter turn from +z gives +x (y × z = x).
    assert!((propulsion_axis(FRAC_PI_2, 0.0) - Vector3::y()).norm() < 1e-15);
    assert!((rotating_field(FRAC_PI_2, 0.0, FRAC_PI_2, 1.0) - Vector3::x()).norm() < 1e-15);
    // Pitch 90° (straight up): A = +z, B_ini = −(cos θ, sin θ, 0): no singularity.
    let up = propulsion_axis(0.3, FRAC_PI_2);
    assert!((up - Vector3::z()).norm() < 1e-15);
    let bi = initial_field_direction(0.3, FRAC_PI_2);
    assert!((bi + Vector3::new(0.3f64.cos(), 0.3f64.sin(), 0.0)).norm() < 1e-15);
}

proptest! {
    #[test]
    fn field_is_perpendicular_to_a_with_constant_magnitude(
        th in -PI..PI, al in -1.5f64..1.5, phi in -20.0f64..20.0, amp in 0.1f64..30.0,
    ) {
        let a = propulsion_axis(th, al);
        prop_assert!((a.norm() - 1.0).abs() < 1e-15);
        prop_assert!((a - Vector3::new(th.cos() * al.cos(), th.sin() * al.cos(), al.sin())).norm() < 1e-15);
        let b = rotating_field(th, al, phi, amp);
        prop_assert!(b.dot(&a).abs() < 1e-13 * amp);
        prop_assert!((b.norm() - amp).abs() < 1e-13 * amp);
        // B_ini is ⟂ A, unit, and upward (B_ini·z = cos α ≥ 0).
        let bi = initial_field_direction(th, al);
        prop_assert!(bi.dot(&a).abs() < 1e-15 && (bi.norm() - 1.0).abs() < 1e-15 && bi.z >= 0.0);
    }

    #[test]
    fn eq23_matrix_is_the_right_handed_axis_angle_rotation(
        th in -PI..PI, al in -1.5f64..1.5, phi in -10.0f64..10.0,
    ) {
        let a = propulsion_axis(th, al);
        let r = rotation_matrix(&a, phi);
        let truth = Rotation3::from_axis_angle(&Unit::new_normalize(a), phi);
        prop_assert!((r - truth.matrix()).amax() < 1e-14);
        prop_assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() < 1e-14);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-14);
        prop_assert!((r * a - a).norm() < 1e-14);
    }

    #[test]
    fn field_turns_at_2pi_f_about_plus_a(
        th in -PI..PI, al in -1.2f64..1.2, f in 0.5f64..20.0, t0 in 0.0f64..1.0,
    ) {
        // Sample the field's history and differentiate numerically (step h with 2πf·h = 1e-3,
        // so the central difference is good to ≈ 2e-7): the field's angular velocity
        // B × dB/dt / |B|² is 2πf·A (right-handed about +A).
        let amp = 10.0;
        let h = 1e-3 / (TAU * f);
        let b_at = |t: f64| rotating_field(th, al, TAU * f * t, amp);
        let db = (b_at(t0 + h) - b_at(t0 - h)) / (2.0 * h);
        let w = field_angular_velocity(&b_at(t0), &db).unwrap();
        let a = propulsion_axis(th, al);
        let rel = (w - a * (TAU * f)).norm() / (TAU * f);
        prop_assert!(rel < 1e-6, "ω = {w}, expected {}", a * (TAU * f));
        // The analytic rate agrees to rounding.
        let dba = rotating_field_rate(th, al, TAU * f * t0, amp, f);
        prop_assert!((dba - db).norm() < 1e-4 * dba.norm());
        // Over a quarter period the field turns by exactly 90° about A, in the +A sense.
        let (b0, b1) = (b_at(t0), b_at(t0 + 0.25 / f));
        prop_assert!(b0.dot(&b1).abs() < 1e-11 * amp * amp);
        prop_assert!((b0.cross(&b1) / (amp * amp) - a).norm() < 1e-11);
    }
}

#[test]
fn phase_accumulator_is_continuous_when_f_changes() {
    let mut p = PhaseAccumulator::new(-0.5);
    assert!((p.phase_rad() - (TAU - 0.5)).abs() < 1e-15);
    let mut total = TAU - 0.5;
    for k in 0..10_000 {
        let f = if k < 5000 { 8.0 } else { 3.0 };
        let before = p.phase_rad();
        let after = p.advance(f, 1e-3);
        total += TAU * f * 1e-3;
        let step = (after - before).rem_euclid(TAU);
        assert!((step - TAU * f * 1e-3).abs() < 1e-9);
        assert!((0.0..TAU).contains(&after));
    }
    assert!((p.phase_rad() - total.rem_euclid(TAU)).abs() < 1e-9);
    let keep = p.phase_rad();
    assert_eq!(p.advance(f64::NAN, 1e-3), keep);
}

#[test]
fn angular_velocity_of_a_zero_field_is_none() {
    assert!(field_angular_velocity(&Vector3::zeros(), &Vector3::x()).is_none());
}
