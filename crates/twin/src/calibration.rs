//! The twin's true coils (docs/physics.md "Calibration is imperfect"): the nominal Table I
//! system with a per-coil gain and position error drawn from the run's seed on a stream of its
//! own, so that the draws neither shift nor depend on the disturbance and camera streams.
//! Nothing above the Plant boundary knows them: the controller allocates with the nominal
//! model ([`helinav_actuation::CoilSystem::new`]).

use crate::disturbance::normal;
use helinav_actuation::{ActuationParams, COIL_COUNT, CalibrationError};
use rand_pcg::Pcg64;

/// Stream constant of the calibration draws (distinct from the physics and camera streams).
const CALIBRATION_STREAM: u128 = 0x5ca1_ab1e_c011_5eed_2c0f_fee0_d00d_0001;

/// The calibration error of the rig for `seed`: 8 gain draws, then 8 × (x, y, z) position
/// draws, standard normal, scaled by `params.true_gain_error` and
/// `params.true_position_error_mm` ([`CalibrationError::from_unit_draws`]). Deterministic per
/// seed; the same unit draws at every σ, so a sweep of σ scales one rig's error.
pub fn draw_calibration_error(params: &ActuationParams, seed: u64) -> CalibrationError {
    let mut rng = Pcg64::new(
        0x0dd5_eed5_ca1b_0000_u128 ^ ((seed as u128) << 64) ^ seed as u128,
        CALIBRATION_STREAM,
    );
    let z_gain: [f64; COIL_COUNT] = std::array::from_fn(|_| normal(&mut rng));
    let z_pos: [[f64; 3]; COIL_COUNT] =
        std::array::from_fn(|_| [normal(&mut rng), normal(&mut rng), normal(&mut rng)]);
    CalibrationError::from_unit_draws(params, &z_gain, &z_pos)
}
