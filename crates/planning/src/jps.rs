//! Jump Point Search (Harabor & Grastien, AAAI 2011; the paper's Section III-A-1, Fig. 2) on the
//! 8-connected grid without corner cutting, and its block-based variant (Harabor & Grastien,
//! ICAPS 2014, "Improving Jump Point Search"), which scans 64 cells per machine word.
//!
//! Pruning rules with no corner cutting (a diagonal move needs both orthogonal neighbours free):
//! - arriving at n = (x, y) by a straight move east (parent side x − 1): the natural neighbour is
//!   east; north (and north-east) is *forced* when (x − 1, y − 1) is blocked and (x, y − 1) free,
//!   and likewise south. Other directions by symmetry.
//! - arriving by a diagonal move: natural neighbours are the two orthogonal components and the
//!   diagonal itself; there are no forced neighbours (the move itself required both orthogonal
//!   cells free).
//! - a straight jump stops at the goal, at a cell with a forced neighbour (a jump point), or
//!   dies at an obstacle; a diagonal jump stops at the goal or at a cell from which either
//!   straight component jump finds a jump point.
//!
//! Every edge between consecutive jump points is a straight or diagonal run, costed exactly.

use crate::grid::OccupancyGrid;
use crate::path::{GridPath, PlanError};
use crate::search::{SearchContext, run_cost};
use helinav_core::grid8::NEIGHBOURS_8;

/// Optimal path by JPS with cell-by-cell jumps (allocates a fresh [`SearchContext`]).
pub fn jps(
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<GridPath, PlanError> {
    SearchContext::new().jps(grid, start, goal)
}

/// Optimal path by block-based JPS (allocates a fresh [`SearchContext`]).
pub fn jps_block(
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<GridPath, PlanError> {
    SearchContext::new().jps_block(grid, start, goal)
}

pub(crate) fn run(
    ctx: &mut SearchContext,
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
    block: bool,
) -> Result<GridPath, PlanError> {
    if block {
        search::<true>(ctx, grid, start, goal)
    } else {
        search::<false>(ctx, grid, start, goal)
    }
}

fn search<const BLOCK: bool>(
    ctx: &mut SearchContext,
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<GridPath, PlanError> {
    ctx.begin(grid, start, goal)?;
    ctx.push_start(start);
    let goal_idx = ctx.idx(goal.0, goal.1);
    let gl = (goal.0 as i64, goal.1 as i64);
    let mut dirs: [(i64, i64); 8] = [(0, 0); 8];
    while let Some(i) = ctx.pop() {
        if i == goal_idx {
            let expanded = ctx.expanded;
            return Ok(GridPath::from_chain(&ctx.chain_to(i), expanded));
        }
        let (c, r) = ctx.cell(i);
        let (x, y) = (c as i64, r as i64);
        let g = ctx.g_of(i);
        let nd = match ctx.parent_of(i) {
            None => {
                // The start expands in all eight directions (y, the row, grows downward).
                dirs = NEIGHBOURS_8.map(|(dx, dy, _)| (dx, dy));
                8
            }
            Some(p) => {
                let (pc, pr) = ctx.cell(p);
                let dx = (x - pc as i64).signum();
                let dy = (y - pr as i64).signum();
                successor_dirs(grid, x, y, dx, dy, &mut dirs)
            }
        };
        for &(dx, dy) in &dirs[..nd] {
            let found = if dx != 0 && dy != 0 {
                jump_diag::<BLOCK>(grid, x, y, dx, dy, gl)
            } else {
                jump_straight::<BLOCK>(grid, x, y, dx, dy, gl)
            };
            if let Some((jx, jy)) = found {
                let n = ((jx - x).abs()).max((jy - y).abs()) as u32;
                let ng = g + run_cost(n, dx != 0 && dy != 0);
                ctx.relax((jx as u32, jy as u32), ng, i);
            }
        }
    }
    Err(PlanError::NoPath { start, goal })
}

#[inline]
fn blocked(g: &OccupancyGrid, x: i64, y: i64) -> bool {
    g.bit(x, y)
}

/// The pruned set of directions to search from (x, y), reached by a move (dx, dy).
#[inline]
fn successor_dirs(
    g: &OccupancyGrid,
    x: i64,
    y: i64,
    dx: i64,
    dy: i64,
    out: &mut [(i64, i64); 8],
) -> usize {
    let mut n = 0;
    let mut add = |d: (i64, i64)| {
        out[n] = d;
        n += 1;
    };
    if dx != 0 && dy != 0 {
        add((dx, 0));
        add((0, dy));
        add((dx, dy));
    } else if dx != 0 {
        add((dx, 0));
        for s in [-1, 1] {
            if blocked(g, x - dx, y + s) && !blocked(g, x, y + s) {
                add((0, s));
                add((dx, s));
            }
        }
    } else {
        add((0, dy));
        for s in [-1, 1] {
            if blocked(g, x + s, y - dy) && !blocked(g, x + s, y) {
                add((s, 0));
                add((s, dy));
            }
        }
    }
    n
}

/// Whether the diagonal step from (x, y) by (dx, dy) is legal (target and both orthogonal
/// neighbours free).
#[inline]
fn diag_ok(g: &OccupancyGrid, x: i64, y: i64, dx: i64, dy: i64) -> bool {
    !blocked(g, x + dx, y + dy) && !blocked(g, x + dx, y) && !blocked(g, x, y + dy)
}

/// Diagonal jump from (x, y): the first cell along (dx, dy) that is the goal or from which a
/// straight component jump finds a jump point; `None` when the diagonal run hits an obstacle.
#[inline]
fn jump_diag<const BLOCK: bool>(
    g: &OccupancyGrid,
    mut x: i64,
    mut y: i64,
    dx: i64,
    dy: i64,
    goal: (i64, i64),
) -> Option<(i64, i64)> {
    loop {
        if !diag_ok(g, x, y, dx, dy) {
            return None;
        }
        x += dx;
        y += dy;
        if (x, y) == goal {
            return Some((x, y));
        }
        if jump_straight::<BLOCK>(g, x, y, dx, 0, goal).is_some()
            || jump_straight::<BLOCK>(g, x, y, 0, dy, goal).is_some()
        {
            return Some((x, y));
        }
    }
}

/// Straight jump from (x, y) (which is free) along (dx, 0) or (0, dy).
#[inline]
fn jump_straight<const BLOCK: bool>(
    g: &OccupancyGrid,
    x: i64,
    y: i64,
    dx: i64,
    dy: i64,
    goal: (i64, i64),
) -> Option<(i64, i64)> {
    if BLOCK {
        match (dx, dy) {
            (1, 0) => scan_fwd::<false>(g, x, y, goal.0, goal.1 == y).map(|c| (c, y)),
            (-1, 0) => scan_bwd::<false>(g, x, y, goal.0, goal.1 == y).map(|c| (c, y)),
            (0, 1) => scan_fwd::<true>(g, y, x, goal.1, goal.0 == x).map(|r| (x, r)),
            _ => scan_bwd::<true>(g, y, x, goal.1, goal.0 == x).map(|r| (x, r)),
        }
    } else {
        jump_straight_cells(g, x, y, dx, dy, goal)
    }
}

/// Cell-by-cell straight jump.
fn jump_straight_cells(
    g: &OccupancyGrid,
    mut x: i64,
    mut y: i64,
    dx: i64,
    dy: i64,
    goal: (i64, i64),
) -> Option<(i64, i64)> {
    loop {
        x += dx;
        y += dy;
        if blocked(g, x, y) {
            return None;
        }
        if (x, y) == goal {
            return Some((x, y));
        }
        let forced = if dx != 0 {
            (blocked(g, x - dx, y - 1) && !blocked(g, x, y - 1))
                || (blocked(g, x - dx, y + 1) && !blocked(g, x, y + 1))
        } else {
            (blocked(g, x - 1, y - dy) && !blocked(g, x - 1, y))
                || (blocked(g, x + 1, y - dy) && !blocked(g, x + 1, y))
        };
        if forced {
            return Some((x, y));
        }
    }
}

/// 64 bits of line `line` starting at position `pos` (bit i = position pos + i). `VERT`: lines
/// are columns and positions rows (the transposed grid); otherwise lines are rows.
#[inline(always)]
fn load_fwd<const VERT: bool>(g: &OccupancyGrid, pos: i64, line: i64) -> u64 {
    if VERT {
        g.col_bits_fwd(pos, line)
    } else {
        g.row_bits_fwd(pos, line)
    }
}

/// 64 bits of line `line` ending at position `pos` (bit 63 = pos, bit 63 − i = pos − i).
#[inline(always)]
fn load_bwd<const VERT: bool>(g: &OccupancyGrid, pos: i64, line: i64) -> u64 {
    if VERT {
        g.col_bits_bwd(pos, line)
    } else {
        g.row_bits_bwd(pos, line)
    }
}

/// Block scan toward increasing positions along `line` from `pos` (free). Returns the position
/// of the jump point (forced cell or the goal), or `None` when an obstacle comes first.
/// A cell p is forced when, on a neighbouring line, p − 1 is blocked and p is free.
#[inline]
fn scan_fwd<const VERT: bool>(
    g: &OccupancyGrid,
    pos: i64,
    line: i64,
    goal_pos: i64,
    goal_on_line: bool,
) -> Option<i64> {
    let mut base = pos + 1;
    loop {
        let b = load_fwd::<VERT>(g, base, line);
        let a_prev = load_fwd::<VERT>(g, base - 1, line - 1);
        let a = load_fwd::<VERT>(g, base, line - 1);
        let c_prev = load_fwd::<VERT>(g, base - 1, line + 1);
        let c = load_fwd::<VERT>(g, base, line + 1);
        let mut stops = b | (a_prev & !a) | (c_prev & !c);
        if goal_on_line && goal_pos >= base && goal_pos < base + 64 {
            stops |= 1u64 << (goal_pos - base);
        }
        if stops != 0 {
            let i = stops.trailing_zeros();
            return if (b >> i) & 1 == 1 {
                None
            } else {
                Some(base + i as i64)
            };
        }
        base += 64;
    }
}

/// Block scan toward decreasing positions (mirror of [`scan_fwd`]): a cell p is forced when, on
/// a neighbouring line, p + 1 is blocked and p is free.
#[inline]
fn scan_bwd<const VERT: bool>(
    g: &OccupancyGrid,
    pos: i64,
    line: i64,
    goal_pos: i64,
    goal_on_line: bool,
) -> Option<i64> {
    let mut top = pos - 1;
    loop {
        let b = load_bwd::<VERT>(g, top, line);
        let a_next = load_bwd::<VERT>(g, top + 1, line - 1);
        let a = load_bwd::<VERT>(g, top, line - 1);
        let c_next = load_bwd::<VERT>(g, top + 1, line + 1);
        let c = load_bwd::<VERT>(g, top, line + 1);
        let mut stops = b | (a_next & !a) | (c_next & !c);
        if goal_on_line && goal_pos <= top && goal_pos > top - 64 {
            stops |= 1u64 << (63 - (top - goal_pos));
        }
        if stops != 0 {
            let i = stops.leading_zeros();
            return if (b >> (63 - i)) & 1 == 1 {
                None
            } else {
                Some(top - i as i64)
            };
        }
        top -= 64;
    }
}
