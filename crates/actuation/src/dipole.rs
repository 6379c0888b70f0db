//! The magnetic point dipole: field and field gradient in free space.
//!
//! B(r) = μ0/(4π) · (3 (m·r̂) r̂ − m) / |r|³, with r the vector from the dipole to the point.
//! Its gradient G_ij = ∂B_i/∂x_j is
//! 3μ0/(4π|r|⁵) · (m_i r_j + m_j r_i + (m·r) δ_ij − 5 (m·r) r_i r_j / |r|²):
//! symmetric (curl-free) and traceless (divergence-free), as a source-free field must be.

use nalgebra::{Matrix3, Vector3};

/// Vacuum permeability μ0, T·m/A (CODATA 2018). The coils are calibrated in mT/A at the
/// centre, so μ0 cancels from every field this crate computes; it only converts a moment to
/// physical units.
pub const MU0: f64 = 1.256_637_062_12e-6;

/// μ0/(4π) in mT·m/A (= 1e3 · 1e-7 T·m/A): the prefactor of the dipole formulas in mT.
const K_MT: f64 = MU0 / (4.0 * std::f64::consts::PI) * 1e3;

/// Field of a point dipole of moment `moment_am2` (A·m²) at offset `r_m` (m, from the dipole
/// to the point), mT. Singular at r = 0 (returns non-finite values there).
pub fn dipole_field_mt(moment_am2: &Vector3<f64>, r_m: &Vector3<f64>) -> Vector3<f64> {
    let r2 = r_m.norm_squared();
    let r = r2.sqrt();
    let r3 = r2 * r;
    let mr = moment_am2.dot(r_m);
    (r_m * (3.0 * mr / r2) - moment_am2) * (K_MT / r3)
}

/// Gradient of [`dipole_field_mt`]: entry (i, j) is ∂B_i/∂x_j, mT/m.
pub fn dipole_gradient_mt_per_m(moment_am2: &Vector3<f64>, r_m: &Vector3<f64>) -> Matrix3<f64> {
    let r2 = r_m.norm_squared();
    let r = r2.sqrt();
    let r5 = r2 * r2 * r;
    let mr = moment_am2.dot(r_m);
    let outer_mr = moment_am2 * r_m.transpose();
    let g = outer_mr + outer_mr.transpose() + Matrix3::identity() * mr
        - (r_m * r_m.transpose()) * (5.0 * mr / r2);
    g * (3.0 * K_MT / r5)
}

/// Moment (A·m²) of a dipole that makes `field_mt` on its axis at distance `distance_m`:
/// the inverse of the on-axis law B = μ0·2m/(4π r³).
pub fn moment_for_on_axis_field(field_mt: f64, distance_m: f64) -> f64 {
    field_mt * distance_m.powi(3) / (2.0 * K_MT)
}
