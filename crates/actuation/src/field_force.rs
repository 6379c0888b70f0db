//! Joint allocation of a field and a gradient force (going beyond the paper): the eight coils
//! have eight degrees of freedom, enough for the three field components and the three force
//! components on a known moment at once (OctoMag-style). With a zero force request this gives
//! a rotating field that exerts no gradient pull on the robot at its position, removing the
//! field-gradient drift at the cost of more current.
//!
//! The 6 × 8 system is [M(p); K(p)]·I = [B; F], with column k of K the force per ampere of
//! coil k on the moment m: K_k = 1e-3·G_kᵀ·m (N/A, G_k in mT/(m·A)). Its force rows are
//! rescaled to field-like units (× 1e3·L/|m| with L = 0.1 m) before the minimum-norm
//! solution I = Aᵀ(A Aᵀ)⁻¹·y, so that the 6 × 6 normal matrix is well conditioned; the
//! exact solution does not depend on that scaling. Uniform scaling to the current limit
//! scales both the field and the force.

use crate::COIL_COUNT;
use crate::allocation::scale_to_limit;
use crate::error::ActuationError;
use crate::system::CoilSystem;
use nalgebra::{SMatrix, SVector, Vector3};

/// Smallest accepted ratio of the smallest to the largest eigenvalue of the 6 × 6 normal
/// matrix of the scaled system.
pub const FIELD_FORCE_RANK_THRESHOLD: f64 = 1e-12;

/// Length that turns a force per moment (mT/m) into a field-like quantity (mT), m.
const FORCE_ROW_LENGTH_M: f64 = 0.1;

/// The result of [`allocate_field_and_force`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldForceAllocation {
    /// Coil currents, A; 0 for disabled coils; |I_k| ≤ the limit.
    pub currents_a: [f64; COIL_COUNT],
    /// Uniform scale applied to both requests (1 when unsaturated).
    pub scale: f64,
    /// True when `scale < 1`.
    pub saturated: bool,
    /// The field made at the position (model), mT.
    pub field_mt: Vector3<f64>,
    /// The force made on the moment (model), N.
    pub force_n: Vector3<f64>,
}

/// Minimum-norm currents that make the field `desired_b_mt` (mT) at `p_m` (m) and the force
/// `desired_force_n` (N) on the moment `moment_am2` (A·m², e.g. the robot's magnet, which
/// aligns with the field: |m|·B̂), with the `enabled` coils.
///
/// Errors: non-finite inputs; a zero moment (the force rows would vanish: use
/// [`crate::allocate`]); [`ActuationError::RankDeficient`] when the enabled coils cannot
/// control field and force independently at `p_m` (e.g. with more than two coils failed).
pub fn allocate_field_and_force(
    system: &CoilSystem,
    p_m: &Vector3<f64>,
    desired_b_mt: &Vector3<f64>,
    desired_force_n: &Vector3<f64>,
    moment_am2: &Vector3<f64>,
    enabled: &[bool; COIL_COUNT],
) -> Result<FieldForceAllocation, ActuationError> {
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if !finite(p_m) {
        return Err(ActuationError::NonFinite { what: "position" });
    }
    if !finite(desired_b_mt) {
        return Err(ActuationError::NonFinite {
            what: "desired field",
        });
    }
    if !finite(desired_force_n) {
        return Err(ActuationError::NonFinite {
            what: "desired force",
        });
    }
    let m_norm = moment_am2.norm();
    if !m_norm.is_finite() {
        return Err(ActuationError::NonFinite { what: "moment" });
    }
    if m_norm == 0.0 {
        return Err(ActuationError::NonFinite {
            what: "moment direction (zero moment)",
        });
    }
    let row_scale = 1e3 * FORCE_ROW_LENGTH_M / m_norm;
    let m = system.actuation_matrix(p_m);
    let grads = system.gradient_matrices(p_m);
    let mut a = SMatrix::<f64, 6, COIL_COUNT>::zeros();
    for k in 0..COIL_COUNT {
        if !enabled[k] {
            continue;
        }
        let f = grads[k].transpose() * moment_am2 * 1e-3; // N per A
        for r in 0..3 {
            a[(r, k)] = m[(r, k)];
            a[(r + 3, k)] = f[r] * row_scale;
        }
    }
    let y = SVector::<f64, 6>::new(
        desired_b_mt.x,
        desired_b_mt.y,
        desired_b_mt.z,
        desired_force_n.x * row_scale,
        desired_force_n.y * row_scale,
        desired_force_n.z * row_scale,
    );
    let g = a * a.transpose();
    let ev = g.symmetric_eigenvalues();
    let (lo, hi) = (ev.min(), ev.max());
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    let rank_error = || ActuationError::RankDeficient {
        enabled: (1..=COIL_COUNT).filter(|&c| enabled[c - 1]).collect(),
        ratio,
        threshold: FIELD_FORCE_RANK_THRESHOLD,
    };
    if ratio.is_nan() || ratio < FIELD_FORCE_RANK_THRESHOLD {
        return Err(rank_error());
    }
    let chol = g.cholesky().ok_or_else(rank_error)?;
    let i = a.transpose() * chol.solve(&y);
    let (currents_a, scale) = scale_to_limit(&i, system.max_current_a(), enabled);
    Ok(FieldForceAllocation {
        currents_a,
        scale,
        saturated: scale < 1.0,
        field_mt: desired_b_mt * scale,
        force_n: desired_force_n * scale,
    })
}
