//! A* on the 8-connected grid (docs/design.md §3.2): orthogonal cost 1, diagonal √2, a diagonal move
//! only when both orthogonally adjacent cells are free (the Moving AI rule), octile heuristic
//! (admissible and consistent under these rules, so the first expansion of the goal is optimal).

use crate::grid::OccupancyGrid;
use crate::path::{GridPath, PlanError, SQRT2};
use crate::search::SearchContext;

/// Optimal path by A* (allocates a fresh [`SearchContext`]; reuse one for repeated queries).
pub fn astar(
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<GridPath, PlanError> {
    SearchContext::new().astar(grid, start, goal)
}

pub(crate) fn run(
    ctx: &mut SearchContext,
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<GridPath, PlanError> {
    ctx.begin(grid, start, goal)?;
    ctx.push_start(start);
    let goal_idx = ctx.idx(goal.0, goal.1);
    while let Some(i) = ctx.pop() {
        if i == goal_idx {
            let expanded = ctx.expanded;
            return Ok(GridPath::from_chain(&ctx.chain_to(i), expanded));
        }
        let (c, r) = ctx.cell(i);
        let g = ctx.g_of(i);
        let (ci, ri) = (c as i64, r as i64);
        // The 3×3 neighbourhood in three word loads: bit k of row line = column c − 1 + k.
        let up = grid.row_bits_fwd(ci - 1, ri - 1) & 7;
        let mid = grid.row_bits_fwd(ci - 1, ri) & 7;
        let dn = grid.row_bits_fwd(ci - 1, ri + 1) & 7;
        let free = |line: u64, k: u32| (line >> k) & 1 == 0;
        let w = free(mid, 0);
        let e = free(mid, 2);
        let n = free(up, 1);
        let s = free(dn, 1);
        if w {
            ctx.relax((c - 1, r), g + 1.0, i);
        }
        if e {
            ctx.relax((c + 1, r), g + 1.0, i);
        }
        if n {
            ctx.relax((c, r - 1), g + 1.0, i);
        }
        if s {
            ctx.relax((c, r + 1), g + 1.0, i);
        }
        if n && w && free(up, 0) {
            ctx.relax((c - 1, r - 1), g + SQRT2, i);
        }
        if n && e && free(up, 2) {
            ctx.relax((c + 1, r - 1), g + SQRT2, i);
        }
        if s && w && free(dn, 0) {
            ctx.relax((c - 1, r + 1), g + SQRT2, i);
        }
        if s && e && free(dn, 2) {
            ctx.relax((c + 1, r + 1), g + SQRT2, i);
        }
    }
    Err(PlanError::NoPath { start, goal })
}
