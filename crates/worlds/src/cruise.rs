//! The follower's cruise speed, as the navigation loop takes it (`NavSettings::from_scenario`
//! in helinav-supervisor): the controller's nominal speed F(planner.nominal_hz) (eq. 1),
//! capped at the trajectory limit `robot.advance_per_rev_um × f_step-out`.

use crate::error::WorldError;
use helinav_scenario::Scenario;

/// The cruise speed of `sc`'s follower, µm/s.
pub fn cruise_speed_um_s(sc: &Scenario) -> Result<f64, WorldError> {
    let field = sc.actuation.field_mt;
    let nominal = sc
        .controller
        .nominal_speed_um_s(&sc.robot, field)
        .map_err(|e| WorldError::BadSetting(e.to_string()))?;
    let limit = sc.robot.advance_per_rev_um * helinav_core::robot::step_out_hz(&sc.robot, field);
    let v = nominal.min(limit);
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(WorldError::BadSetting(format!(
            "the follower's cruise speed is {v} µm/s (planner.nominal_hz, robot.*)"
        )))
    }
}
