//! The blockage check of the navigation loop (docs/design.md §3.10): the first sample of the
//! remaining global plan that the known static obstacles (their inflated cells, the exact
//! distance to their shapes) or the moving obstacles' predictions leave without the clearance
//! the plan keeps.

use super::nav_loop::{NavError, NavSettings, bad_map};
use helinav_core::Vec2;
use helinav_planning::world_model::{
    BlockCause, Blockage, MovingPrediction, WorldModel, first_blockage,
};

/// Is `p` clear of the known static obstacles by `required_um` (less 2 µm of shape-estimate
/// jitter)? The inflated grid answers where it can (a free inflated cell is clear: the blocked
/// cells cover every shape); elsewhere the exact distance to the shapes decides, so that a
/// trajectory verified against the shapes is not called blocked by the cells' discretisation.
pub(super) fn statically_clear(world: &WorldModel, p: Vec2, required_um: f64) -> bool {
    if world.is_free_inflated(p).unwrap_or(false) {
        return true;
    }
    let inside_map = p[0] >= 0.0
        && p[1] >= 0.0
        && p[0] <= world.blocked().width_um()
        && p[1] <= world.blocked().height_um();
    inside_map
        && world
            .obstacles()
            .all(|(_, sh)| sh.signed_distance(p) >= required_um - 2.0)
}

/// The first static blockage of the remaining samples `rem` (see [`statically_clear`]).
pub(super) fn static_blockage(
    world: &WorldModel,
    rem: &[(f64, Vec2)],
    now_s: f64,
    required_um: f64,
) -> Option<Blockage> {
    rem.iter()
        .enumerate()
        .find(|(_, (_, p))| !statically_clear(world, *p, required_um))
        .map(|(i, &(t, p))| Blockage {
            t_s: t,
            point_um: p,
            time_to_collision_s: (t - now_s).max(0.0),
            cause: BlockCause::Static,
            sample_index: i,
        })
}

/// The first blockage of the remaining samples `rem`: the static obstacles over all of it, the
/// moving obstacles' predictions (with the extra margin) over the prediction horizon. A moving
/// obstacle's blockage counts only within the emergency horizon: further ahead its prediction
/// is too uncertain to replan around (and a global replan does not know moving obstacles).
pub(super) fn blockage_ahead(
    world: &WorldModel,
    empty: &WorldModel,
    rem: &[(f64, Vec2)],
    moving: &[MovingPrediction],
    now_s: f64,
    s: &NavSettings,
) -> Result<Option<Blockage>, NavError> {
    let nav = &s.nav;
    let stat = static_blockage(world, rem, now_s, s.trajectory.required_clearance_um());
    if moving.is_empty() {
        return Ok(stat);
    }
    let end = rem
        .partition_point(|x| x.0 <= now_s + nav.prediction_horizon_s.min(nav.emergency_horizon_s));
    let mov = first_blockage(
        empty,
        &rem[..end],
        moving,
        nav.inflation_radius_um + nav.moving_margin_um,
        now_s,
    )
    .map_err(bad_map)?;
    Ok(match (stat, mov) {
        (Some(a), Some(b)) => Some(if b.t_s < a.t_s { b } else { a }),
        (a, b) => a.or(b),
    })
}
