//! The stage boundary for global planners (in the spirit of Nav2's `GlobalPlanner`): a planner
//! turns a grid, a start cell and a goal cell into a [`GridPath`]. Each planner owns a reusable
//! [`SearchContext`], so repeated queries allocate nothing.

use crate::grid::OccupancyGrid;
use crate::path::{GridPath, PlanError};
use crate::search::SearchContext;

/// A global grid planner.
pub trait GlobalPlanner {
    /// The planner's name as the CLI spells it (`astar`, `jps`, `jps-block`).
    fn name(&self) -> &'static str;
    /// An optimal path from `start` to `goal` (cells, (column, row)) on `grid`.
    fn plan(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError>;
}

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// A* with the octile heuristic.
    AStar,
    /// Jump Point Search, cell-by-cell jumps (Harabor & Grastien 2011).
    Jps,
    /// Block-based JPS, 64 cells per word (Harabor & Grastien 2014).
    JpsBlock,
}

impl PlannerKind {
    /// Every planner, in the order the benchmark reports them.
    pub const ALL: [PlannerKind; 3] = [PlannerKind::AStar, PlannerKind::Jps, PlannerKind::JpsBlock];

    /// The CLI spelling.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::AStar => "astar",
            PlannerKind::Jps => "jps",
            PlannerKind::JpsBlock => "jps-block",
        }
    }

    /// A fresh planner of this kind.
    pub fn planner(self) -> Planner {
        Planner {
            kind: self,
            ctx: SearchContext::new(),
        }
    }

    /// An optimal path from `start` to `goal` (cells, (column, row)) on `grid` by this kind of
    /// search, in the search memory `ctx`.
    pub fn search(
        self,
        ctx: &mut SearchContext,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError> {
        match self {
            PlannerKind::AStar => ctx.astar(grid, start, goal),
            PlannerKind::Jps => ctx.jps(grid, start, goal),
            PlannerKind::JpsBlock => ctx.jps_block(grid, start, goal),
        }
    }
}

impl std::fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for PlannerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "astar" | "a*" => Ok(PlannerKind::AStar),
            "jps" => Ok(PlannerKind::Jps),
            "jps-block" | "jps_block" | "bjps" => Ok(PlannerKind::JpsBlock),
            _ => Err(format!(
                "unknown planner `{s}` (expected astar, jps or jps-block)"
            )),
        }
    }
}

/// A planner of a given kind with its own reusable search memory.
#[derive(Debug, Clone)]
pub struct Planner {
    /// Which algorithm.
    pub kind: PlannerKind,
    ctx: SearchContext,
}

impl GlobalPlanner for Planner {
    fn name(&self) -> &'static str {
        self.kind.name()
    }

    fn plan(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError> {
        self.kind.search(&mut self.ctx, grid, start, goal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_parse_and_plan_through_the_trait() {
        let mut g = OccupancyGrid::new(10, 10, 1.0).unwrap();
        for r in 0..9 {
            g.set_blocked(5, r, true);
        }
        let mut costs = Vec::new();
        for kind in PlannerKind::ALL {
            assert_eq!(kind.name().parse::<PlannerKind>(), Ok(kind));
            let mut p: Box<dyn GlobalPlanner> = Box::new(kind.planner());
            assert_eq!(p.name(), kind.name());
            let path = p.plan(&g, (0, 0), (9, 0)).unwrap();
            // Around the wall's bottom end (row 9): down the left, through (5, 9), up the right.
            assert!(path.cells.contains(&(5, 9)));
            costs.push(path.cost);
        }
        assert!(costs.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-12));
        // No corner cutting past the wall's end (5, 8): (0,0)→(4,9) is 4√2 + 5, then
        // (4,9)→(6,9) is 2, then (6,9)→(9,0) is 3√2 + 6.
        let want = 13.0 + 7.0 * std::f64::consts::SQRT_2;
        assert!((costs[0] - want).abs() < 1e-9, "{} vs {want}", costs[0]);
        assert!("dijkstra".parse::<PlannerKind>().is_err());
    }
}
