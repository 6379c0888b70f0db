//! The whole plan on an occupancy grid: the grid search on the inflated map → corridors → QP →
//! verification.

use crate::error::TrajectoryError;
use crate::planner::{PlannedTrajectory, TrajectoryPlanner};
use crate::settings::TrajectorySettings;
use crate::trajectory::State;
use helinav_core::{Shape, Vec2};
use helinav_planning::{GridPath, OccupancyGrid, PlannerKind, SearchContext};

/// A global path: what the grid search found, and the world waypoints the corridor follows.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalPath {
    /// The search's path on the inflated map (cells, turning points, cost in cells, nodes
    /// expanded).
    pub grid_path: GridPath,
    /// Its interior turning points as cell centres, µm, with the exact start first and the
    /// exact goal last.
    pub waypoints_um: Vec<Vec2>,
}

/// Every stage's result of [`TrajectoryPlanner::plan_stages`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanStages {
    /// The global path.
    pub global: GlobalPath,
    /// The verified trajectory along it.
    pub planned: PlannedTrajectory,
}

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
    search_path(ctx, PlannerKind::Jps, inflated, start_um, goal_um).map(|g| g.waypoints_um)
}

/// [`global_path_with`] by the grid search `planner`, with the search's own result.
pub fn search_path(
    ctx: &mut SearchContext,
    planner: PlannerKind,
    inflated: &OccupancyGrid,
    start_um: Vec2,
    goal_um: Vec2,
) -> Result<GlobalPath, TrajectoryError> {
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
    let gp = planner
        .search(ctx, inflated, cells[0], cells[1])
        .map_err(TrajectoryError::Global)?;
    let mut pts = vec![start_um];
    let n = gp.waypoints.len();
    for &(c, r) in gp.waypoints.iter().take(n.saturating_sub(1)).skip(1) {
        pts.push(inflated.cell_center_world(c, r));
    }
    pts.push(goal_um);
    Ok(GlobalPath {
        grid_path: gp,
        waypoints_um: pts,
    })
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
    /// The map inflated by the settings' `inflation_radius_um` by their
    /// `global_search.inflation` rule (made on the first call, then kept): the search space of
    /// [`Self::plan`].
    pub fn inflated(&self) -> &OccupancyGrid {
        self.inflated.get_or_init(|| {
            let s = self.settings();
            s.global_search
                .inflation
                .apply(&self.grid, s.inflation_radius_um)
        })
    }

    /// The settings' grid search on [`Self::inflated`] from `start.p` to `goal_um`, then the
    /// corridor, QP and verification. `start` may be a moving state (replanning mid-course).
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
        self.check_query(inflated, start.p, goal_um)?;
        let path = self.search(inflated, start.p, goal_um)?;
        self.plan_path_from(start, &path.waypoints_um)
    }

    /// [`Self::plan`] from rest at `start_um` with every stage's result, and with endpoints
    /// that are refused before the search when they lie inside a true obstacle
    /// ([`TrajectoryError::InObstacle`]) or within the inflation
    /// ([`TrajectoryError::WithinInflation`]), the start's checks first.
    pub fn plan_stages(
        &self,
        start_um: Vec2,
        goal_um: Vec2,
    ) -> Result<PlanStages, TrajectoryError> {
        let inflated = self.inflated();
        self.check_query(inflated, start_um, goal_um)?;
        for (what, p) in [("start", start_um), ("goal", goal_um)] {
            self.check_endpoint(inflated, what, p)?;
        }
        let global = self.search(inflated, start_um, goal_um)?;
        let planned = self.plan_path(&global.waypoints_um)?;
        Ok(PlanStages { global, planned })
    }

    /// A query's points are finite and `inflated` has the map's cell size.
    fn check_query(
        &self,
        inflated: &OccupancyGrid,
        start_um: Vec2,
        goal_um: Vec2,
    ) -> Result<(), TrajectoryError> {
        let fin = |v: Vec2| v[0].is_finite() && v[1].is_finite();
        if !fin(start_um) || !fin(goal_um) {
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
        Ok(())
    }

    /// The start or goal (`what`) `p` (µm) lies on the map, outside its obstacles and outside
    /// `inflated`'s blocked cells.
    fn check_endpoint(
        &self,
        inflated: &OccupancyGrid,
        what: &'static str,
        p: Vec2,
    ) -> Result<(), TrajectoryError> {
        let cell = self
            .grid
            .cell_of_world(p)
            .ok_or(TrajectoryError::OutsideMap {
                what,
                point: p,
                width_um: self.grid.width_um(),
                height_um: self.grid.height_um(),
            })?;
        if self.grid.is_blocked(cell.0, cell.1) {
            return Err(TrajectoryError::InObstacle {
                what,
                point: p,
                cell,
            });
        }
        if inflated.is_blocked(cell.0, cell.1) {
            return Err(TrajectoryError::WithinInflation {
                what,
                point: p,
                radius_um: self.settings().inflation_radius_um,
            });
        }
        Ok(())
    }

    /// The settings' grid search on `inflated` in the planner's search context (a fresh one
    /// when another thread is planning with this planner).
    fn search(
        &self,
        inflated: &OccupancyGrid,
        start_um: Vec2,
        goal_um: Vec2,
    ) -> Result<GlobalPath, TrajectoryError> {
        let planner = self.settings().global_search.planner;
        match self.search.0.try_lock() {
            Ok(mut ctx) => search_path(&mut ctx, planner, inflated, start_um, goal_um),
            Err(_) => search_path(
                &mut SearchContext::new(),
                planner,
                inflated,
                start_um,
                goal_um,
            ),
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::{GlobalSearch, Inflation};
    use helinav_planning::inflate_true;

    /// 40 × 30 cells of 10 µm with a block at x 170–230 µm, y 100–200 µm.
    fn block() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(40, 30, 10.0).unwrap();
        for c in 17..23 {
            for r in 10..20 {
                g.set_blocked(c, r, true);
            }
        }
        g
    }

    fn planner() -> TrajectoryPlanner {
        let settings = TrajectorySettings {
            global_search: GlobalSearch {
                inflation: Inflation::CellSquares,
                planner: PlannerKind::JpsBlock,
            },
            ..Default::default()
        };
        TrajectoryPlanner::new(&block(), &[], settings).unwrap()
    }

    #[test]
    fn plan_stages_names_an_endpoint_off_the_map_in_an_obstacle_or_in_the_inflation() {
        let p = planner();
        let goal = [340.0, 155.0];
        assert!(matches!(
            p.plan_stages([-5.0, 155.0], goal),
            Err(TrajectoryError::OutsideMap { what: "start", .. })
        ));
        assert!(matches!(
            p.plan_stages([205.0, 155.0], goal),
            Err(TrajectoryError::InObstacle {
                what: "start",
                cell: (20, 14),
                ..
            })
        ));
        // 25 µm right of the block, inside the 45 µm inflation.
        match p.plan_stages([60.0, 155.0], [255.0, 155.0]) {
            Err(TrajectoryError::WithinInflation {
                what: "goal",
                radius_um,
                ..
            }) => assert_eq!(radius_um, 45.0),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn plan_stages_searches_the_settings_inflation_and_agrees_with_plan() {
        let p = planner();
        let (a, b) = ([60.0, 155.0], [340.0, 155.0]);
        let stages = p.plan_stages(a, b).unwrap();
        assert_eq!(p.inflated(), &inflate_true(&block(), 45.0));
        let w = &stages.global.waypoints_um;
        assert_eq!((w[0], w[w.len() - 1]), (a, b));
        // Around the block, not through it: longer than the straight 280 µm.
        assert!(stages.global.grid_path.length_um(p.inflated()) > 280.0);
        assert!(w.len() > 2);
        let direct = p.plan(State::rest(a), b).unwrap();
        assert_eq!(stages.planned.trajectory, direct.trajectory);
        assert_eq!(stages.planned.boxes, direct.boxes);
    }
}
