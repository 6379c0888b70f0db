//! What a grid planner returns, and why it may fail.

use crate::grid::OccupancyGrid;

/// √2, the cost of a diagonal step (cells).
pub const SQRT2: f64 = std::f64::consts::SQRT_2;

/// A path on the 8-connected grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Every cell visited, from start to goal inclusive; consecutive cells are 8-neighbours.
    pub cells: Vec<(u32, u32)>,
    /// Turning points: the start, every cell where the move direction changes, and the goal
    /// (a single cell when start == goal). The straight lines between consecutive waypoints are
    /// exactly the 8-direction runs of `cells`.
    pub waypoints: Vec<(u32, u32)>,
    /// Path cost in cells: orthogonal step 1, diagonal step √2 (computed as
    /// `straight + √2·diagonal` from integer step counts, so equal-length paths compare equal).
    pub cost: f64,
    /// Nodes expanded (closed) by the search.
    pub expanded: usize,
}

impl GridPath {
    /// Builds the path through a chain of cells that are joined by straight or diagonal runs
    /// (any chain of 8-direction lines; e.g. JPS jump points or A* cells).
    pub(crate) fn from_chain(chain: &[(u32, u32)], expanded: usize) -> GridPath {
        let mut cells = Vec::new();
        let (mut straight, mut diagonal) = (0u64, 0u64);
        if let Some(&first) = chain.first() {
            cells.push(first);
        }
        for w in chain.windows(2) {
            let (a, b) = (w[0], w[1]);
            let dx = (b.0 as i64 - a.0 as i64).signum();
            let dy = (b.1 as i64 - a.1 as i64).signum();
            let n = (b.0 as i64 - a.0 as i64)
                .abs()
                .max((b.1 as i64 - a.1 as i64).abs());
            debug_assert!(
                (b.0 as i64 - a.0 as i64).abs() == 0
                    || (b.1 as i64 - a.1 as i64).abs() == 0
                    || (b.0 as i64 - a.0 as i64).abs() == (b.1 as i64 - a.1 as i64).abs()
            );
            let (mut c, mut r) = (a.0 as i64, a.1 as i64);
            for _ in 0..n {
                c += dx;
                r += dy;
                cells.push((c as u32, r as u32));
            }
            if dx != 0 && dy != 0 {
                diagonal += n as u64;
            } else {
                straight += n as u64;
            }
        }
        let waypoints = turning_points(&cells);
        GridPath {
            cells,
            waypoints,
            cost: straight as f64 + SQRT2 * diagonal as f64,
            expanded,
        }
    }

    /// Waypoints as world points (cell centres), µm.
    pub fn waypoints_world(&self, grid: &OccupancyGrid) -> Vec<[f64; 2]> {
        self.waypoints
            .iter()
            .map(|&(c, r)| grid.cell_center_world(c, r))
            .collect()
    }

    /// Path length in µm: `cost · cell_um`.
    pub fn length_um(&self, grid: &OccupancyGrid) -> f64 {
        self.cost * grid.cell_um
    }
}

/// Start, goal and every cell where the step direction changes.
pub fn turning_points(cells: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let Some(&first) = cells.first() else {
        return out;
    };
    out.push(first);
    let dir = |a: (u32, u32), b: (u32, u32)| {
        (
            (b.0 as i64 - a.0 as i64).signum(),
            (b.1 as i64 - a.1 as i64).signum(),
        )
    };
    for i in 1..cells.len().saturating_sub(1) {
        if dir(cells[i - 1], cells[i]) != dir(cells[i], cells[i + 1]) {
            out.push(cells[i]);
        }
    }
    if cells.len() > 1 {
        out.push(*cells.last().unwrap());
    }
    out
}

/// Which end of a query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endpoint {
    /// The start cell.
    Start,
    /// The goal cell.
    Goal,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// Why a planner returned no path.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// The start or goal cell lies outside the grid.
    #[error("{which} cell ({}, {}) is outside the {width} × {height} grid", cell.0, cell.1)]
    OutOfBounds {
        /// Start or goal.
        which: Endpoint,
        /// The offending cell (column, row).
        cell: (u32, u32),
        /// Grid width, cells.
        width: u32,
        /// Grid height, cells.
        height: u32,
    },
    /// The start or goal cell is blocked.
    #[error("{which} cell ({}, {}) is blocked", cell.0, cell.1)]
    Blocked {
        /// Start or goal.
        which: Endpoint,
        /// The offending cell (column, row).
        cell: (u32, u32),
    },
    /// No collision-free path joins start and goal.
    #[error("no path from ({}, {}) to ({}, {})", start.0, start.1, goal.0, goal.1)]
    NoPath {
        /// Start cell.
        start: (u32, u32),
        /// Goal cell.
        goal: (u32, u32),
    },
}

/// Checks the endpoints of a query: in bounds (start first), then free (start first).
pub fn check_endpoints(
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<(), PlanError> {
    for (which, cell) in [(Endpoint::Start, start), (Endpoint::Goal, goal)] {
        if cell.0 >= grid.width || cell.1 >= grid.height {
            return Err(PlanError::OutOfBounds {
                which,
                cell,
                width: grid.width,
                height: grid.height,
            });
        }
    }
    for (which, cell) in [(Endpoint::Start, start), (Endpoint::Goal, goal)] {
        if grid.is_blocked(cell.0, cell.1) {
            return Err(PlanError::Blocked { which, cell });
        }
    }
    Ok(())
}

/// Octile distance between two cells (cells): `max(dx, dy) + (√2 − 1)·min(dx, dy)`.
#[inline]
pub fn octile(a: (u32, u32), b: (u32, u32)) -> f64 {
    let dx = (a.0 as i64 - b.0 as i64).unsigned_abs();
    let dy = (a.1 as i64 - b.1 as i64).unsigned_abs();
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    (hi - lo) as f64 + SQRT2 * lo as f64
}
