//! Current allocation: the minimum-norm currents that make a desired field at a position,
//! scaled uniformly to the current limit (docs/design.md §3.6).

use crate::COIL_COUNT;
use crate::error::ActuationError;
use crate::system::CoilSystem;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The 8 × 3 allocation matrix P(p), A/mT: the minimum-norm currents for a field B are P·B.
pub type AllocationMatrix = SMatrix<f64, COIL_COUNT, 3>;

/// Smallest accepted ratio of the smallest to the largest eigenvalue of M·Mᵀ (the squared
/// condition number of M). Below it the enabled coils cannot make an arbitrary 3-D field.
pub const RANK_THRESHOLD: f64 = 1e-10;

/// The result of [`allocate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Coil currents, A, index k = coil k + 1; 0 for disabled coils; |I_k| ≤ the limit.
    pub currents_a: [f64; COIL_COUNT],
    /// Uniform scale applied to the requested field: 1 when unsaturated, in (0, 1) when the
    /// requested field would have needed more than the current limit in some coil.
    pub scale: f64,
    /// True when `scale < 1` (the field was reduced to stay within the limit).
    pub saturated: bool,
    /// The field these currents make at the position (model), mT: `scale` × requested.
    pub field_mt: Vector3<f64>,
}

/// Minimum-norm coil currents for the field `desired_b_mt` (mT) at `p_m` (m), using only
/// the coils with `enabled[k]` (index k = coil k + 1).
///
/// With M_e = M(p) restricted to the enabled columns, I = M_eᵀ (M_e M_eᵀ)⁻¹ B (the
/// Moore–Penrose pseudo-inverse of the full-row-rank 3 × k matrix, solved by Cholesky on the
/// 3 × 3 normal matrix). When some |I_k| would exceed the system's limit, every current (and
/// so the field) is scaled by the same factor, which preserves the field's direction, and
/// the result says so. Disabled coils get exactly 0 A and the others are re-allocated.
///
/// Errors: a non-finite position or field; [`ActuationError::RankDeficient`] when the
/// enabled coils cannot make a 3-D field at `p_m`.
pub fn allocate(
    system: &CoilSystem,
    p_m: &Vector3<f64>,
    desired_b_mt: &Vector3<f64>,
    enabled: &[bool; COIL_COUNT],
) -> Result<Allocation, ActuationError> {
    if !p_m.iter().all(|v| v.is_finite()) {
        return Err(ActuationError::NonFinite { what: "position" });
    }
    if !desired_b_mt.iter().all(|v| v.is_finite()) {
        return Err(ActuationError::NonFinite {
            what: "desired field",
        });
    }
    let i = allocation_matrix(system, p_m, enabled)? * desired_b_mt;
    let (currents_a, scale) = scale_to_limit(&i, system.max_current_a(), enabled);
    Ok(Allocation {
        currents_a,
        scale,
        saturated: scale < 1.0,
        field_mt: desired_b_mt * scale,
    })
}

/// Scales unsaturated currents `i` (A) uniformly so that no coil exceeds `limit_a`, and zeroes
/// the disabled coils. Returns the currents and the scale (1 when no coil was over the limit).
pub(crate) fn scale_to_limit(
    i: &SMatrix<f64, COIL_COUNT, 1>,
    limit_a: f64,
    enabled: &[bool; COIL_COUNT],
) -> ([f64; COIL_COUNT], f64) {
    let peak = i.amax();
    let scale = if peak > limit_a { limit_a / peak } else { 1.0 };
    let mut currents_a = [0.0; COIL_COUNT];
    for (k, out) in currents_a.iter_mut().enumerate() {
        if enabled[k] {
            *out = (i[k] * scale).clamp(-limit_a, limit_a);
        }
    }
    (currents_a, scale)
}

/// The allocation matrix P(p) = M_eᵀ (M_e M_eᵀ)⁻¹ (8 × 3, A/mT) over the `enabled` coils at
/// `p_m` (m): rows of disabled coils are 0, and M(p)·P(p) = 1 (3 × 3). The minimum-norm
/// currents of any field B are P·B before scaling to the limit; because they are linear in B,
/// the currents of a rotating field are a sinusoid per coil (I(φ) = cos φ·P·B_ini + sin φ·P·
/// (A × B_ini), times the amplitude), which a waveform generator can play between frames.
///
/// Errors: a non-finite position; [`ActuationError::RankDeficient`] when the enabled coils
/// cannot make a 3-D field at `p_m`.
pub fn allocation_matrix(
    system: &CoilSystem,
    p_m: &Vector3<f64>,
    enabled: &[bool; COIL_COUNT],
) -> Result<AllocationMatrix, ActuationError> {
    if !p_m.iter().all(|v| v.is_finite()) {
        return Err(ActuationError::NonFinite { what: "position" });
    }
    let mut m = system.actuation_matrix(p_m);
    for (k, &on) in enabled.iter().enumerate() {
        if !on {
            m.column_mut(k).fill(0.0);
        }
    }
    let g: Matrix3<f64> = m * m.transpose();
    let (lo, hi) = sym3_eigen_range(&g);
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    let rank_error = || ActuationError::RankDeficient {
        enabled: (1..=COIL_COUNT).filter(|&c| enabled[c - 1]).collect(),
        ratio,
        threshold: RANK_THRESHOLD,
    };
    if ratio.is_nan() || ratio < RANK_THRESHOLD {
        return Err(rank_error());
    }
    let chol = g.cholesky().ok_or_else(rank_error)?;
    Ok(m.transpose() * chol.inverse())
}

/// Smallest and largest eigenvalue of a symmetric 3 × 3 matrix, in closed form (the
/// trigonometric solution of the characteristic cubic, O. K. Smith, CACM 4(4), 1961); the
/// absolute error is a few ulp of the largest eigenvalue, enough for the rank test.
fn sym3_eigen_range(a: &Matrix3<f64>) -> (f64, f64) {
    let p1 = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let q = a.trace() / 3.0;
    let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * p1;
    if p2 == 0.0 {
        return (q, q);
    }
    let p = (p2 / 6.0).sqrt();
    let b = (a - Matrix3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let hi = q + 2.0 * p * phi.cos();
    let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_eigenvalues_match_the_iterative_solver() {
        let mats = [
            Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 2.0),
            Matrix3::new(2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0),
            Matrix3::new(1.0, 0.0, 0.0, 0.0, 1e-12, 0.0, 0.0, 0.0, 5.0),
            Matrix3::new(6.0, 2.0, 1.0, 2.0, 5.0, 2.0, 1.0, 2.0, 4.0),
        ];
        for m in mats {
            let ev = m.symmetric_eigenvalues();
            let (lo, hi) = sym3_eigen_range(&m);
            assert!(
                (lo - ev.min()).abs() < 1e-14 * ev.max(),
                "{lo} vs {}",
                ev.min()
            );
            assert!(
                (hi - ev.max()).abs() < 1e-14 * ev.max(),
                "{hi} vs {}",
                ev.max()
            );
        }
    }
}
