//! Calibration error: how a rig's true coils differ from the nominal model (docs/physics.md
//! "Calibration is imperfect").
//!
//! The controller allocates currents with the nominal [`CoilSystem`]; the digital twin's
//! physics uses the true one, each coil k with
//! - its moment per ampere scaled by the gain factor 1 + g_k, g_k = σ_g·z_k, and
//! - its whole body (pole face and equivalent dipole) displaced by Δ_k = σ_p·[z_x, z_y, z_z],
//!
//! where the z are standard normal draws truncated to ±[`TRUNCATION_SIGMA`] (so that a gain
//! factor stays positive at every accepted σ_g), σ_g = `actuation.true_gain_error` and
//! σ_p = `actuation.true_position_error_mm` per axis. The axis direction is not perturbed.
//! With σ_g = σ_p = 0 the true coils are bit-for-bit the nominal ones (1 + 0 = 1, x + 0 = x).
//!
//! The draws themselves come from the caller (the twin draws them from the run's seed on a
//! dedicated stream), so this module is plain data and free functions.

use crate::COIL_COUNT;
use crate::error::ActuationError;
use crate::layout::Coil;
use crate::params::ActuationParams;
use crate::system::CoilSystem;
use nalgebra::Vector3;

/// Unit draws beyond this many σ are clipped to it.
pub const TRUNCATION_SIGMA: f64 = 3.0;

/// The per-coil calibration error of a rig: index k = coil k + 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationError {
    /// Relative gain error g_k: the true moment is (1 + g_k)·nominal.
    pub gain: [f64; COIL_COUNT],
    /// Displacement Δ_k of the coil (face and dipole), m.
    pub offset_m: [Vector3<f64>; COIL_COUNT],
}

impl CalibrationError {
    /// No error: the true coils are the nominal ones.
    pub fn none() -> Self {
        CalibrationError {
            gain: [0.0; COIL_COUNT],
            offset_m: [Vector3::zeros(); COIL_COUNT],
        }
    }

    /// The error for standard-normal unit draws `z_gain[k]` and `z_position[k]` (x, y, z),
    /// scaled by `params.true_gain_error` and `params.true_position_error_mm` (mm → m) after
    /// truncation to ±[`TRUNCATION_SIGMA`].
    pub fn from_unit_draws(
        params: &ActuationParams,
        z_gain: &[f64; COIL_COUNT],
        z_position: &[[f64; 3]; COIL_COUNT],
    ) -> Self {
        let clip = |z: f64| z.clamp(-TRUNCATION_SIGMA, TRUNCATION_SIGMA);
        let sp = params.true_position_error_mm * 1e-3;
        CalibrationError {
            gain: std::array::from_fn(|k| params.true_gain_error * clip(z_gain[k])),
            offset_m: std::array::from_fn(|k| {
                let z = z_position[k];
                Vector3::new(sp * clip(z[0]), sp * clip(z[1]), sp * clip(z[2]))
            }),
        }
    }
}

/// The true coils: `nominal` with `err` applied (see the module docs).
pub fn perturbed_coils(nominal: &[Coil; COIL_COUNT], err: &CalibrationError) -> [Coil; COIL_COUNT] {
    std::array::from_fn(|k| {
        let c = nominal[k];
        Coil {
            face_m: c.face_m + err.offset_m[k],
            dipole_m: c.dipole_m + err.offset_m[k],
            moment_am2_per_a: c.moment_am2_per_a * (1.0 + err.gain[k]),
            ..c
        }
    })
}

/// The true coil system of a rig whose nominal model is `CoilSystem::new(params)`, with `err`
/// applied (current limit and failed coils as in `params`).
pub fn true_coil_system(
    params: &ActuationParams,
    err: &CalibrationError,
) -> Result<CoilSystem, ActuationError> {
    let nominal = CoilSystem::new(params)?;
    CoilSystem::from_coils(perturbed_coils(nominal.coils(), err), params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dipole::dipole_field_mt;

    #[test]
    fn zero_error_is_the_nominal_system_bit_for_bit() {
        let p = ActuationParams::default();
        let z = [1.7, -0.4, 2.2, 0.1, -3.5, 0.9, -1.1, 0.0];
        let zp = [[0.3, -2.0, 1.0]; COIL_COUNT];
        let zero = ActuationParams {
            true_gain_error: 0.0,
            true_position_error_mm: 0.0,
            ..p.clone()
        };
        let e = CalibrationError::from_unit_draws(&zero, &z, &zp);
        assert_eq!(
            true_coil_system(&zero, &e).unwrap(),
            CoilSystem::new(&zero).unwrap()
        );
        assert_eq!(
            true_coil_system(&p, &CalibrationError::none()).unwrap(),
            CoilSystem::new(&p).unwrap()
        );
    }

    #[test]
    fn gain_and_offset_by_closed_form() {
        let p = ActuationParams {
            true_gain_error: 0.05,
            true_position_error_mm: 0.5,
            ..ActuationParams::default()
        };
        let z = [1.0, -2.0, 0.5, 4.0, -0.2, 0.0, 3.0, -9.0];
        let zp = [[1.0, 0.0, -1.0]; COIL_COUNT];
        let e = CalibrationError::from_unit_draws(&p, &z, &zp);
        // Truncation at 3σ.
        assert!((e.gain[3] - 0.15).abs() < 1e-15 && (e.gain[7] + 0.15).abs() < 1e-15);
        assert!((e.gain[1] + 0.10).abs() < 1e-15);
        assert!((e.offset_m[0] - Vector3::new(5e-4, 0.0, -5e-4)).norm() < 1e-18);
        // Gain alone: the centre field of 1 A in coil k is (1 + g_k)·1.5 mT along its axis.
        let gain_only = CalibrationError {
            offset_m: [Vector3::zeros(); COIL_COUNT],
            ..e
        };
        let sys = true_coil_system(&p, &gain_only).unwrap();
        let m = sys.actuation_matrix(&Vector3::zeros());
        for k in 0..COIL_COUNT {
            let want = sys.coils()[k].axis * (1.5 * (1.0 + gain_only.gain[k]));
            assert!((m.column(k) - want).norm() < 1e-12, "coil {}", k + 1);
        }
        // With the offset: the field at the centre is the dipole's at the displaced position
        // (independent recomputation from the nominal coil).
        let sys = true_coil_system(&p, &e).unwrap();
        let nominal = CoilSystem::new(&p).unwrap();
        let m = sys.actuation_matrix(&Vector3::zeros());
        for k in 0..COIL_COUNT {
            let c = nominal.coils()[k];
            let moment = c.axis * (c.moment_am2_per_a * (1.0 + e.gain[k]));
            let want = dipole_field_mt(&moment, &(-(c.dipole_m + e.offset_m[k])));
            assert!((m.column(k) - want).norm() < 1e-12);
            // A 0.5 mm shift at 93.5 mm changes the 1/r³ field by ≈ 3·0.5/93.5 ≈ 1.6 % at most.
            let rel = (m.column(k).norm() / (1.5 * (1.0 + e.gain[k])) - 1.0).abs();
            assert!(rel < 0.03, "coil {}: {rel}", k + 1);
        }
    }
}
