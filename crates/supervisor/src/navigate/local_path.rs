//! The emergency's local path (docs/design.md §3.4, §3.10): the IAPF (or plain APF) rollout
//! around a blockage, from the robot to the first free point of the global plan beyond it
//! (eqs. 9–14), and its status each frame.

use super::global_plan::GlobalPlan;
use super::mode::LocalStatus;
use super::nav_loop::{NavError, NavSettings, bad_map};
use crate::followed_path::FollowedPath;
use helinav_control::ReferencePath;
use helinav_core::Vec2;
use helinav_planning::iapf::{self, LocalOutcome, MovingObstacle, Nearest};
use helinav_planning::world_model::{MovingPrediction, WorldModel};
use helinav_scenario::NavigationSpec;

/// Points of a local path are at least this far apart, µm.
const LOCAL_PATH_SPACING_UM: f64 = 2.0;

/// The emergency's local path.
pub(super) struct LocalPath {
    /// The path the follower follows.
    pub(super) path: FollowedPath,
    /// Where it leads: the first free point of the global plan beyond the blockage, µm.
    pub(super) target_um: Vec2,
    /// Arc length of the local target on the global plan, µm.
    pub(super) target_s_um: f64,
    /// How the rollout ended.
    pub(super) outcome: LocalOutcome,
    /// Since when the target has been blocked, s.
    pub(super) blocked_since_s: Option<f64>,
    /// When this local path was planned, s.
    pub(super) planned_at_s: f64,
    /// The world model's version it was planned on (a change re-plans it).
    pub(super) map_version: u64,
}

/// The local path around the blockage: IAPF (or plain APF) from the robot to the first free
/// point of the global path beyond the blocked stretch.
#[allow(clippy::too_many_arguments)]
pub(super) fn plan_local(
    plan: &GlobalPlan,
    s_now_um: f64,
    blocked_index: usize,
    here: Vec2,
    now_s: f64,
    world: &WorldModel,
    moving: &[MovingPrediction],
    s: &NavSettings,
) -> Result<LocalPath, NavError> {
    let nav = &s.nav;
    let start_i = plan.index_at(s_now_um);
    let bi = (start_i + blocked_index).min(plan.samples.len() - 1);
    let required = s.trajectory.required_clearance_um();
    let free = |p: Vec2| world.statically_clear(p, required) && moving_clear(p, moving, now_s, nav);
    // Skip the blocked stretch, then the margin.
    let mut j = bi;
    while j + 1 < plan.samples.len() && !free(plan.samples[j].1) {
        j += 1;
    }
    let target_s = (plan.arclen_um[j] + nav.local_target_beyond_um).min(plan.length_um());
    let (target_s, target) = plan
        .point_beyond(target_s, 0.0, free)
        .unwrap_or((plan.length_um(), plan.goal_um()));
    let (outcome, path) = local_rollout(here, now_s, target, world, moving, s)?;
    Ok(LocalPath {
        path,
        target_um: target,
        target_s_um: target_s,
        outcome,
        blocked_since_s: None,
        planned_at_s: now_s,
        map_version: 0,
    })
}

/// The IAPF (or plain APF) rollout from `here` to `target` (eqs. 9–14). The repulsion sums
/// every obstacle within reach (eq. 11): each known shape and each wall of the workspace
/// ([`WorldModel::obstacles_near`]), its distance taken from the robot's body: less half the
/// body length; moving obstacles are inflated by `replanner.moving_inflation_um`. Where the
/// robot is already closer than that (a moving obstacle came near, an obstacle appeared beside
/// it), the offsets shrink to what it has, so that the repulsion pushes it out instead of the
/// rollout refusing to start.
pub(super) fn local_rollout(
    here: Vec2,
    now_s: f64,
    target: Vec2,
    world: &WorldModel,
    moving: &[MovingPrediction],
    s: &NavSettings,
) -> Result<(LocalOutcome, FollowedPath), NavError> {
    // The offset is the clearance the global plan keeps (the inflation radius less its
    // tolerance, ≥ half the body length): a local path that only cleared the body would leave
    // no room for the robot's tracking error. Where the robot already stands closer, the
    // offset starts at what it has and grows back by 1 µm per µm of path from the start.
    let body = s
        .robot_half_length_um
        .max(s.trajectory.required_clearance_um());
    let reach = body + s.replanner.clearance_offset_um + s.replanner.influence_um;
    let near_here = world.obstacles_near(here, reach).map_err(bad_map)?;
    let d_here = near_here
        .iter()
        .map(|n| n.distance_um)
        .fold(f64::INFINITY, f64::min);
    let half_here = body.min((d_here - 2.0).max(0.0));
    let query = |p: Vec2| -> Vec<Nearest> {
        let from_start = (p[0] - here[0]).hypot(p[1] - here[1]);
        let half = body.min(half_here + from_start);
        world
            .obstacles_near(p, reach)
            .map(|v| {
                v.into_iter()
                    .map(|n| Nearest {
                        distance_um: n.distance_um - half,
                        away: n.away,
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    let movers: Vec<MovingObstacle> = moving.iter().map(|m| moving_obstacle(m, now_s)).collect();
    let mut params = s.replanner;
    for m in &movers {
        let d = (here[0] - m.center_um[0]).hypot(here[1] - m.center_um[1]) - m.radius_um;
        params.moving_inflation_um = params.moving_inflation_um.min((d - 2.0).max(0.0));
    }
    let dist = (target[0] - here[0]).hypot(target[1] - here[1]);
    let horizon = params.horizon_s.max(4.0 * dist / params.speed_um_s + 20.0);
    let lp = iapf::rollout(
        &params,
        params.kind,
        here,
        [0.0, 0.0],
        now_s,
        target,
        &query,
        &movers,
        horizon,
    )
    .map_err(|e| NavError::BadInput(e.to_string()))?;
    // The rollout's points, at least LOCAL_PATH_SPACING_UM apart: where the virtual point
    // stalls (a local minimum before the rotating force frees it) it jitters back and forth
    // by fractions of a micrometre, which as a path would reverse direction at every point.
    let mut pts: Vec<Vec2> = Vec::with_capacity(lp.path.len());
    for &(p, _) in &lp.path {
        let far = pts
            .last()
            .is_none_or(|q: &Vec2| (p[0] - q[0]).hypot(p[1] - q[1]) >= LOCAL_PATH_SPACING_UM);
        if far {
            pts.push(p);
        }
    }
    if pts.len() > 1
        && let (Some(&(end, _)), Some(last)) = (lp.path.last(), pts.last_mut())
    {
        *last = end;
    }
    let n = pts.len();
    if n < 2 || (pts[0][0] - pts[n - 1][0]).hypot(pts[0][1] - pts[n - 1][1]) < 1e-3 {
        // No motion: a stub path to hold on (the follower stops at its end).
        pts = vec![here, [here[0] + 1e-2, here[1]]];
    }
    let reference = ReferencePath::polyline(&pts).map_err(|e| NavError::BadInput(e.to_string()))?;
    let path = FollowedPath::new(reference, 0.0)
        .ok_or_else(|| NavError::BadInput("local path: degenerate".into()))?;
    Ok((lp.outcome, path))
}

fn moving_obstacle(m: &MovingPrediction, now_s: f64) -> MovingObstacle {
    let (c, r) = m.shape.bounding_circle();
    let dt = now_s - m.t0_s;
    MovingObstacle {
        center_um: [
            c[0] + m.velocity_um_s[0] * dt,
            c[1] + m.velocity_um_s[1] * dt,
        ],
        radius_um: r,
        velocity_um_s: m.velocity_um_s,
    }
}

fn moving_clear(p: Vec2, moving: &[MovingPrediction], now_s: f64, nav: &NavigationSpec) -> bool {
    moving.iter().all(|m| {
        let o = moving_obstacle(m, now_s);
        let d = (p[0] - o.center_um[0]).hypot(p[1] - o.center_um[1]);
        d > o.radius_um + nav.inflation_radius_um + nav.moving_margin_um
    })
}

/// The emergency's state this frame. A local path that does not reach its target (no
/// clearance, stuck, oscillating, out of horizon) hands over at once to a global replan
/// (SPEC §3.10: give-up rules hand over upward); the robot holds meanwhile.
pub(super) fn local_status(
    lp: &mut LocalPath,
    here: Vec2,
    now_s: f64,
    world: &WorldModel,
    nav: &NavigationSpec,
    required_um: f64,
    follower_at_end: bool,
) -> LocalStatus {
    let end = *lp.path.points().last().unwrap();
    let d_end = (here[0] - end[0]).hypot(here[1] - end[1]);
    let target_free = world.statically_clear(lp.target_um, required_um);
    if !target_free {
        let since = *lp.blocked_since_s.get_or_insert(now_s);
        if now_s - since >= nav.local_target_blocked_s {
            return LocalStatus::TargetBlocked;
        }
    } else {
        lp.blocked_since_s = None;
    }
    let at_end = d_end <= nav.local_end_tolerance_um || follower_at_end;
    match &lp.outcome {
        LocalOutcome::Reached if at_end => LocalStatus::PastObstacle,
        LocalOutcome::Reached => LocalStatus::Following,
        LocalOutcome::Collision { at_um } => LocalStatus::Stuck(format!(
            "no clearance for a local path at [{:.1}, {:.1}] µm",
            at_um[0], at_um[1]
        )),
        LocalOutcome::Stuck { at_um, reason } => LocalStatus::Stuck(format!(
            "stuck at [{:.1}, {:.1}] µm ({reason:?})",
            at_um[0], at_um[1]
        )),
        LocalOutcome::Oscillating { at_um } => LocalStatus::Stuck(format!(
            "oscillating at [{:.1}, {:.1}] µm",
            at_um[0], at_um[1]
        )),
        LocalOutcome::Horizon => LocalStatus::Stuck("the local path ends before its target".into()),
    }
}
