//! The whole plan on an occupancy grid: JPS on the inflated grid → corridors → QP →
//! verification.

use crate::error::TrajectoryError;
use crate::planner::{PlannedTrajectory, TrajectoryPlanner};
use crate::settings::TrajectorySettings;
use crate::trajectory::State;
use helinav_core::{Shape, Vec2};
use helinav_planning::{OccupancyGrid, SearchContext, inflate};

/// The global path in world µm: JPS on `inflated` from the cell holding `start_um` to the cell
/// holding `goal_um`, its turning points as cell centres, with the exact start and goal as
/// first and last points.
pub fn global_path(
    inflated: &OccupancyGrid,
    start_um: Vec2,
    goal_um: Vec2,
) -> Result<Vec<Vec2>, TrajectoryError> {
    global_path_with(&mut SearchContext::new(), inflated, start_um, goal_um)
}

/// [`global_path`] with a reusable search context (no per-query allocation and clearing of
/// the node table: on a 512 × 512 map that was a third of the JPS time).
pub fn global_path_with(
    ctx: &mut SearchContext,
    inflated: &OccupancyGrid,
    start_um: Vec2,
    goal_um: Vec2,
) -> Result<Vec<Vec2>, TrajectoryError> {
    let mut cells = [(0u32, 0u32); 2];
    for (k, (what, p)) in [("start", start_um), ("goal", goal_um)]
        .into_iter()
        .enumerate()
    {
        cells[k] = inflated
            .cell_of_world(p)
            .ok_or(TrajectoryError::OutsideMap {
                what,
                point: p,
                width_um: inflated.width_um(),
                height_um: inflated.height_um(),
            })?;
    }
    let gp = ctx
        .jps(inflated, cells[0], cells[1])
        .map_err(TrajectoryError::Global)?;
    let mut pts = vec![start_um];
    let n = gp.waypoints.len();
    for &(c, r) in gp.waypoints.iter().take(n.saturating_sub(1)).skip(1) {
        pts.push(inflated.cell_center_world(c, r));
    }
    pts.push(goal_um);
    Ok(pts)
}

/// Plans a verified rest-to-rest trajectory from `start_um` to `goal_um` (world µm).
///
/// `grid` is the un-inflated map (the true obstacles, as squares; the JPS search runs on it
/// inflated by `settings.inflation_radius_um`), `shapes` any true obstacle shapes (already
/// rasterised into `grid`; checked exactly as well). Builds the obstacle index and the
/// inflated map each call: for repeated plans on one map keep a [`TrajectoryPlanner`] and
/// call [`TrajectoryPlanner::plan`].
pub fn plan_trajectory(
    grid: &OccupancyGrid,
    shapes: &[Shape],
    start_um: Vec2,
    goal_um: Vec2,
    settings: &TrajectorySettings,
) -> Result<PlannedTrajectory, TrajectoryError> {
    TrajectoryPlanner::new(grid, shapes, settings.clone())?.plan(State::rest(start_um), goal_um)
}

impl TrajectoryPlanner {
    /// The map inflated by the settings' `inflation_radius_um` (made on the first call, then
    /// kept): the search space of [`Self::plan`].
    pub fn inflated(&self) -> &OccupancyGrid {
        self.inflated
            .get_or_init(|| inflate(&self.grid, self.settings().inflation_radius_um))
    }

    /// JPS on [`Self::inflated`] from `start.p` to `goal_um`, then the corridor, QP and
    /// verification. `start` may be a moving state (replanning mid-course).
    pub fn plan(&self, start: State, goal_um: Vec2) -> Result<PlannedTrajectory, TrajectoryError> {
        self.plan_on(self.inflated(), start, goal_um)
    }

    /// [`Self::plan`] on a grid the caller inflated (by the settings' `inflation_radius_um`:
    /// prefer [`Self::plan`], which cannot be handed another radius).
    pub fn plan_on(
        &self,
        inflated: &OccupancyGrid,
        start: State,
        goal_um: Vec2,
    ) -> Result<PlannedTrajectory, TrajectoryError> {
        let fin = |v: Vec2| v[0].is_finite() && v[1].is_finite();
        if !fin(start.p) || !fin(goal_um) {
            return Err(TrajectoryError::BadInput(
                "start or goal is not a finite point".into(),
            ));
        }
        if (inflated.cell_um - self.index().cell_um()).abs() > 1e-12 * inflated.cell_um {
            return Err(TrajectoryError::BadInput(format!(
                "inflated grid has {} µm cells, the map {} µm",
                inflated.cell_um,
                self.index().cell_um()
            )));
        }
        let path = match self.search.0.try_lock() {
            Ok(mut ctx) => global_path_with(&mut ctx, inflated, start.p, goal_um)?,
            // Another thread is planning with this planner: a context of our own.
            Err(_) => global_path(inflated, start.p, goal_um)?,
        };
        self.plan_path_from(start, &path)
    }
}

/// A JPS search context kept by a [`crate::TrajectoryPlanner`] for its queries, behind a lock
/// (a query that finds it taken uses a fresh one). Cloning gives an empty cache.
#[derive(Debug, Default)]
pub(crate) struct SearchCache(pub(crate) std::sync::Mutex<SearchContext>);

impl Clone for SearchCache {
    fn clone(&self) -> Self {
        SearchCache::default()
    }
}
