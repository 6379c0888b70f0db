//! The workspace edge as an obstacle (docs/design.md §3.10: "the dish wall is an obstacle for
//! every stage"): the map's border ring of cells is blocked.
//!
//! A dish (or a map the robot is planned on) has a wall where the map ends. It is put into the
//! map as its outermost ring of cells (column 0, the last column, row 0 and the last row), so
//! that every stage that reads blocked cells sees it without a case of its own: the inflation
//! and the distance field, the clearance queries, the grid search, the corridors and their
//! verification. The grid has `⌈extent / cell⌉` cells per axis, so its last cell holds the true
//! edge (or ends on it): the ring always covers the edge, and its inner side lies at most one
//! cell inside it (conservative by up to one cell, as the obstacles' conservative
//! rasterisation).
//!
//! The pure grid search used on Moving AI benchmarks (`gridbench`) has no wall added: those
//! maps carry their own borders and their optimal lengths are for the map as given.

use crate::grid::OccupancyGrid;

/// True when cell (c, r) lies on the border ring of a `width` × `height` grid.
#[inline]
pub fn is_border_cell(width: u32, height: u32, c: u32, r: u32) -> bool {
    c == 0 || r == 0 || c + 1 == width || r + 1 == height
}

/// Blocks the border ring of `grid` (the wall): every cell of the first and last column and
/// row.
pub fn block_border(grid: &mut OccupancyGrid) {
    let (w, h) = (grid.width, grid.height);
    for c in 0..w {
        grid.set_blocked(c, 0, true);
        grid.set_blocked(c, h - 1, true);
    }
    for r in 0..h {
        grid.set_blocked(0, r, true);
        grid.set_blocked(w - 1, r, true);
    }
}

/// Signed distance, µm, from `p_um` to the border ring of `grid` (the wall as
/// [`block_border`] puts it into the map): `min(x − s, (W − 1)·s − x, y − s, (H − 1)·s − y)`,
/// the gap to the ring's inner side for a point inside it, ≤ 0 on or in the ring (and off the
/// map), as a shape's signed distance. Exact.
pub fn border_gap_um(grid: &OccupancyGrid, p_um: [f64; 2]) -> f64 {
    let s = grid.cell_um;
    let (x1, y1) = (grid.width_um() - s, grid.height_um() - s);
    let [x, y] = p_um;
    (x - s).min(x1 - x).min(y - s).min(y1 - y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ring_is_blocked_and_its_gap_is_exact() {
        let mut g = OccupancyGrid::new(7, 5, 10.0).unwrap();
        block_border(&mut g);
        for r in 0..5 {
            for c in 0..7 {
                assert_eq!(g.is_blocked(c, r), is_border_cell(7, 5, c, r), "({c}, {r})");
            }
        }
        assert_eq!(g.count_blocked(), 2 * 7 + 2 * 3);
        // 70 × 50 µm; the ring's inner side is [10, 60] × [10, 40].
        assert_eq!(border_gap_um(&g, [35.0, 25.0]), 15.0);
        assert_eq!(border_gap_um(&g, [12.0, 25.0]), 2.0);
        assert_eq!(border_gap_um(&g, [35.0, 39.5]), 0.5);
        assert_eq!(border_gap_um(&g, [10.0, 25.0]), 0.0);
        assert_eq!(border_gap_um(&g, [5.0, 25.0]), -5.0);
        assert_eq!(border_gap_um(&g, [-5.0, 25.0]), -15.0);
    }
}
