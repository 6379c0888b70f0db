//! The rotating field of eq. 23: B = R(A, φ)·B_ini.
//!
//! - Propulsion axis A = [cos θ cos α, sin θ cos α, sin α] for heading θ (from +x, CCW) and
//!   pitch α (positive = nose up, out of the dish).
//! - B_ini = [−cos θ sin α, −sin θ sin α, cos α] = ∂A/∂α: the unit vector perpendicular to A
//!   in the vertical plane through A, on the upper side (for α = 0 it is +z). It is defined
//!   for every θ, α (no singularity at α = ±90°); (A, B_ini, A × B_ini) is a right-handed
//!   orthonormal triad.
//! - R(A, φ) is the right-handed rotation by φ about the unit axis A (eq. 23, Rodrigues'
//!   formula). With φ = 2πf·t the field turns counter-clockwise seen from the tip of A looking
//!   back (its angular velocity is +2πf·A). A rigid magnetised body follows it, and a
//!   **right-handed** helix rotating with angular velocity along +A advances along +A (it
//!   screws forward like a corkscrew); a left-handed helix advances along −A, so give it
//!   f < 0 (or θ + π). helinav's robot is taken right-handed.
//! - At φ = 0 the field is `amplitude_mt`·B_ini; at φ = π/2 it is `amplitude_mt`·(A × B_ini).

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// Propulsion axis A (unit) for heading `heading_rad` and pitch `pitch_rad` (eq. 23).
pub fn propulsion_axis(heading_rad: f64, pitch_rad: f64) -> Vector3<f64> {
    let (st, ct) = heading_rad.sin_cos();
    let (sa, ca) = pitch_rad.sin_cos();
    Vector3::new(ct * ca, st * ca, sa)
}

/// Initial field direction B_ini (unit, ⟂ A): ∂A/∂α, the upward normal of A in its vertical
/// plane (see the module docs).
pub fn initial_field_direction(heading_rad: f64, pitch_rad: f64) -> Vector3<f64> {
    let (st, ct) = heading_rad.sin_cos();
    let (sa, ca) = pitch_rad.sin_cos();
    Vector3::new(-ct * sa, -st * sa, ca)
}

/// The rotation matrix R(A, φ) of eq. 23 (C = cos φ, S = sin φ) for a unit axis `axis`:
/// the right-handed rotation by `phase_rad` about it.
pub fn rotation_matrix(axis: &Vector3<f64>, phase_rad: f64) -> Matrix3<f64> {
    let (s, c) = phase_rad.sin_cos();
    let (ax, ay, az) = (axis.x, axis.y, axis.z);
    let t = 1.0 - c;
    Matrix3::new(
        c + ax * ax * t,
        ax * ay * t - az * s,
        ax * az * t + ay * s,
        ax * ay * t + az * s,
        c + ay * ay * t,
        ay * az * t - ax * s,
        ax * az * t - ay * s,
        ay * az * t + ax * s,
        c + az * az * t,
    )
}

/// The field of eq. 23, mT: `amplitude_mt`·R(A, φ)·B_ini with A and B_ini from heading and
/// pitch. Constant magnitude `amplitude_mt`, always ⟂ A.
pub fn rotating_field(
    heading_rad: f64,
    pitch_rad: f64,
    phase_rad: f64,
    amplitude_mt: f64,
) -> Vector3<f64> {
    let a = propulsion_axis(heading_rad, pitch_rad);
    rotation_matrix(&a, phase_rad) * initial_field_direction(heading_rad, pitch_rad) * amplitude_mt
}

/// Time derivative of [`rotating_field`] at constant heading, pitch and frequency, mT/s:
/// dB/dt = 2πf·A × B.
pub fn rotating_field_rate(
    heading_rad: f64,
    pitch_rad: f64,
    phase_rad: f64,
    amplitude_mt: f64,
    frequency_hz: f64,
) -> Vector3<f64> {
    let a = propulsion_axis(heading_rad, pitch_rad);
    a.cross(&rotating_field(
        heading_rad,
        pitch_rad,
        phase_rad,
        amplitude_mt,
    )) * (TAU * frequency_hz)
}

/// Instantaneous rotation axis and rate of any field history: ω = B × dB/dt / |B|², rad/s
/// (the component of the field's angular velocity perpendicular to B, which is all of it for
/// a field rotating in a plane). For eq. 23 it is 2πf·A. `None` when |B| is 0 or the inputs
/// are not finite.
pub fn field_angular_velocity(b: &Vector3<f64>, db_dt: &Vector3<f64>) -> Option<Vector3<f64>> {
    let b2 = b.norm_squared();
    let w = b.cross(db_dt) / b2;
    (b2 > 0.0 && w.iter().all(|v| v.is_finite())).then_some(w)
}

/// A phase φ that advances continuously at a possibly varying frequency: φ += 2πf·dt,
/// kept in [0, 2π). Changing f never makes the field jump.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseAccumulator {
    phase_rad: f64,
}

impl PhaseAccumulator {
    /// Starts at φ = `phase_rad` (wrapped into [0, 2π)).
    pub fn new(phase_rad: f64) -> Self {
        PhaseAccumulator {
            phase_rad: phase_rad.rem_euclid(TAU),
        }
    }

    /// The current phase, rad, in [0, 2π).
    pub fn phase_rad(&self) -> f64 {
        self.phase_rad
    }

    /// Advances by `dt_s` at `frequency_hz` and returns the new phase. Non-finite inputs leave
    /// the phase unchanged.
    pub fn advance(&mut self, frequency_hz: f64, dt_s: f64) -> f64 {
        let d = TAU * frequency_hz * dt_s;
        if d.is_finite() {
            self.phase_rad = (self.phase_rad + d).rem_euclid(TAU);
            if self.phase_rad >= TAU {
                self.phase_rad = 0.0;
            }
        }
        self.phase_rad
    }
}
