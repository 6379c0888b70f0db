//! Current allocation: exact reproduction when unsaturated, never beyond the limit, the
//! minimum norm (against a Householder-QR solution), failed coils dropped.
//!
//! Independent truth for the minimum-norm solution of M·I = B (M 3 × k, full row rank):
//! with Mᵀ = Q·R (Householder QR, Q k × 3 orthonormal), I = Q·R⁻ᵀ·B. (nalgebra's SVD
//! pseudo-inverse is not used: with two nearly equal singular values, as M has here, it
//! leaves residuals of ≈ 1e-8 mT, above the 1e-9 this test demands.)

use helinav_actuation::{ActuationError, ActuationParams, CoilSystem, allocate};
use nalgebra::{DMatrix, DVector, SVector, Vector3};
use proptest::prelude::*;

fn sys() -> CoilSystem {
    CoilSystem::new(&ActuationParams::default()).unwrap()
}

fn field_of(s: &CoilSystem, p: &Vector3<f64>, i: &[f64; 8]) -> Vector3<f64> {
    // Through the actuation matrix, not through `field`, to check both paths agree too.
    s.actuation_matrix(p) * SVector::<f64, 8>::from_row_slice(i)
}

/// A position in the default field of view (1761 × 1321 µm around the centre, up to 100 µm
/// above the floor), m.
/// Minimum-norm solution of `m`·I = `b` by QR of mᵀ.
fn min_norm_qr(m: DMatrix<f64>, b: &Vector3<f64>) -> DVector<f64> {
    let qr = m.transpose().qr();
    let (q, r) = (qr.q(), qr.r());
    let y = r
        .transpose()
        .solve_lower_triangular(&DVector::from_column_slice(b.as_slice()))
        .expect("full row rank");
    q * y
}

fn fov() -> impl Strategy<Value = Vector3<f64>> {
    (
        -880.5e-6..880.5e-6f64,
        -660.5e-6..660.5e-6f64,
        0.0..100e-6f64,
    )
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn field_mt(max: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-max..max, -max..max, -max..max).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn reproduces_unsaturated_fields_and_never_exceeds_the_limit(p in fov(), b in field_mt(25.0)) {
        let s = sys();
        let a = s.allocate(&p, &b).unwrap();
        let peak = a.currents_a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        prop_assert!(peak <= 5.0, "peak {peak}");
        let made = field_of(&s, &p, &a.currents_a);
        prop_assert!((made - s.field(&p, &a.currents_a)).norm() < 1e-12 * (1.0 + made.norm()));
        if a.saturated {
            prop_assert!(a.scale < 1.0 && a.scale > 0.0);
            // Scaled uniformly: the direction is kept, the limit is reached exactly.
            prop_assert!((made - b * a.scale).norm() < 1e-9);
            prop_assert!((peak - 5.0).abs() < 1e-12);
            prop_assert!((a.field_mt - b * a.scale).norm() < 1e-12);
        } else {
            prop_assert_eq!(a.scale, 1.0);
            prop_assert!((made - b).norm() < 1e-9, "error {}", (made - b).norm());
        }
    }

    #[test]
    fn currents_are_the_minimum_norm_solution(p in fov(), b in field_mt(8.0)) {
        let s = sys();
        let a = s.allocate(&p, &b).unwrap();
        prop_assume!(!a.saturated);
        let m = s.actuation_matrix(&p);
        let i_qr = min_norm_qr(DMatrix::from_column_slice(3, 8, m.as_slice()), &b);
        for k in 0..8 {
            prop_assert!((a.currents_a[k] - i_qr[k]).abs() < 1e-12, "{:?} vs {i_qr}", a.currents_a);
        }
    }

    #[test]
    fn any_single_failed_coil_is_dropped_and_the_field_still_made(
        p in fov(), b in field_mt(6.0), failed in 1usize..=8,
    ) {
        let params = ActuationParams { failed_coils: vec![failed], ..Default::default() };
        let s = CoilSystem::new(&params).unwrap();
        let a = s.allocate(&p, &b).unwrap();
        prop_assert_eq!(a.currents_a[failed - 1], 0.0);
        prop_assert!(a.currents_a.iter().all(|v| v.abs() <= 5.0));
        if !a.saturated {
            prop_assert!((field_of(&s, &p, &a.currents_a) - b).norm() < 1e-9);
        }
        // Minimum norm over the seven remaining coils: the QR solution for the 3 × 7
        // matrix without that column.
        let m = s.actuation_matrix(&p).remove_column(failed - 1);
        let i7 = min_norm_qr(DMatrix::from_column_slice(3, 7, m.as_slice()), &b);
        let mut k = 0;
        for c in 0..8 {
            if c == failed - 1 { continue; }
            prop_assert!((a.currents_a[c] / a.scale - i7[k]).abs() < 1e-9);
            k += 1;
        }
    }
}

#[test]
fn failed_coils_cost_current() {
    // Dropping coils can only raise the minimum norm.
    let p = Vector3::new(2e-4, -1e-4, 0.0);
    let b = Vector3::new(7.0, -3.0, 4.0);
    let norm =
        |a: &helinav_actuation::Allocation| a.currents_a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let all = sys().allocate(&p, &b).unwrap();
    let s = CoilSystem::new(&ActuationParams {
        failed_coils: vec![1, 6],
        ..Default::default()
    })
    .unwrap();
    let two = s.allocate(&p, &b).unwrap();
    assert!(norm(&two) > norm(&all));
    assert_eq!((two.currents_a[0], two.currents_a[5]), (0.0, 0.0));
    assert!((field_of(&s, &p, &two.currents_a) - b).norm() < 1e-9);
    // Masks passed explicitly override the system's own set.
    let mut mask = [true; 8];
    mask[2] = false;
    let m = allocate(&sys(), &p, &b, &mask).unwrap();
    assert_eq!(m.currents_a[2], 0.0);
    assert!((field_of(&sys(), &p, &m.currents_a) - b).norm() < 1e-9);
}

#[test]
fn in_plane_coils_alone_cannot_make_a_vertical_field() {
    // Coils 1–4 lie in the plane z = 0: at the centre their fields are horizontal.
    let err = CoilSystem::new(&ActuationParams {
        failed_coils: vec![5, 6, 7, 8],
        ..Default::default()
    })
    .unwrap_err();
    assert!(
        matches!(
            err,
            ActuationError::InvalidParam {
                key: "failed_coils",
                ..
            }
        ),
        "{err}"
    );
    let mut mask = [false; 8];
    mask[..4].fill(true);
    let e = allocate(
        &sys(),
        &Vector3::zeros(),
        &Vector3::new(1.0, 0.0, 0.0),
        &mask,
    )
    .unwrap_err();
    match e {
        ActuationError::RankDeficient { enabled, .. } => assert_eq!(enabled, vec![1, 2, 3, 4]),
        other => panic!("expected RankDeficient, got {other}"),
    }
    // The four tilted coils alone still span 3-D.
    let s = CoilSystem::new(&ActuationParams {
        failed_coils: vec![1, 2, 3, 4],
        ..Default::default()
    })
    .unwrap();
    let b = Vector3::new(3.0, -2.0, 1.0);
    let a = s.allocate(&Vector3::zeros(), &b).unwrap();
    assert!((field_of(&s, &Vector3::zeros(), &a.currents_a) - b).norm() < 1e-9);
    // Two coils never span 3-D.
    let mut two = [false; 8];
    two[0] = true;
    two[4] = true;
    assert!(allocate(&sys(), &Vector3::zeros(), &b, &two).is_err());
}

#[test]
fn saturation_is_reported_with_the_exact_scale() {
    // 10 mT along +x needs 2.222 A in coils 1 and 3 (docs/physics.md: ≈ 2.2 A); 30 mT needs 6.67 A,
    // so the scale is 5 / 6.667 = 0.75.
    let s = sys();
    let a10 = s
        .allocate(&Vector3::zeros(), &Vector3::new(10.0, 0.0, 0.0))
        .unwrap();
    assert!(!a10.saturated && a10.scale == 1.0);
    let i1 = a10.currents_a[0].abs();
    assert!((i1 - 2.222).abs() < 1e-3, "coil 1: {i1} A");
    let a30 = s
        .allocate(&Vector3::zeros(), &Vector3::new(30.0, 0.0, 0.0))
        .unwrap();
    assert!(a30.saturated);
    assert!((a30.scale - 5.0 / (3.0 * i1)).abs() < 1e-12);
    assert!((a30.currents_a[0].abs() - 5.0).abs() < 1e-12);
    // The zero field needs no current.
    let z = s
        .allocate(&Vector3::new(1e-4, 0.0, 0.0), &Vector3::zeros())
        .unwrap();
    assert_eq!(z.currents_a, [0.0; 8]);
    assert!(!z.saturated);
}

#[test]
fn non_finite_inputs_are_errors() {
    let s = sys();
    assert!(matches!(
        s.allocate(&Vector3::new(f64::NAN, 0.0, 0.0), &Vector3::x()),
        Err(ActuationError::NonFinite { what: "position" })
    ));
    assert!(matches!(
        s.allocate(&Vector3::zeros(), &Vector3::new(0.0, f64::INFINITY, 0.0)),
        Err(ActuationError::NonFinite {
            what: "desired field"
        })
    ));
}

#[test]
fn the_limit_follows_the_parameter() {
    let s = CoilSystem::new(&ActuationParams {
        max_current_a: 1.0,
        ..Default::default()
    })
    .unwrap();
    let a = s
        .allocate(&Vector3::zeros(), &Vector3::new(0.0, 0.0, 10.0))
        .unwrap();
    assert!(a.saturated);
    assert!(a.currents_a.iter().all(|v| v.abs() <= 1.0));
    assert!(
        (a.scale - 1.0 / 2.357_022_603_955_158).abs() < 1e-9,
        "{}",
        a.scale
    );
}
