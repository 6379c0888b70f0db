//! The navigation loop's blockage policy (docs/design.md §3.10): the world model's blockage
//! check ([`WorldModel::first_blockage`]) on the remaining global plan, with the clearance the
//! plan keeps against the static obstacles and, against the moving ones, the extra margin and
//! the horizon the loop trusts their predictions over.

use super::nav_loop::{NavError, NavSettings, bad_map};
use helinav_core::Vec2;
use helinav_planning::world_model::{Blockage, MovingPrediction, WorldModel};

/// The first blockage of the remaining samples `rem`: the static obstacles over all of it, the
/// moving obstacles' predictions (with the extra margin) over the prediction horizon. A moving
/// obstacle's blockage counts only within the emergency horizon: further ahead its prediction
/// is too uncertain to replan around (and a global replan does not know moving obstacles).
pub(super) fn blockage_ahead(
    world: &WorldModel,
    rem: &[(f64, Vec2)],
    moving: &[MovingPrediction],
    now_s: f64,
    s: &NavSettings,
) -> Result<Option<Blockage>, NavError> {
    let nav = &s.nav;
    world
        .first_blockage(
            rem,
            moving,
            nav.inflation_radius_um + nav.moving_margin_um,
            now_s + nav.prediction_horizon_s.min(nav.emergency_horizon_s),
            now_s,
            s.trajectory.required_clearance_um(),
        )
        .map_err(bad_map)
}
