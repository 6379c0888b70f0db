//! Exact point-to-cells distance: the nearest blocked (or free) cell square to a world point,
//! searched row by row with 64-cell word scans (docs/design.md §3.1: the distance field also
//! serves clearance queries).
//!
//! The distance from `p` to the square of cell (c, r) separates: `hypot(gx(c), gy(r))` with
//! `gx` the gap between `p.x` and the column's x-range and `gy` the gap to the row's y-range.
//! In one row, the nearest square is therefore the nearest set cell left of (or at) `p`'s
//! column or the nearest right of it; rows are visited outward from `p`'s row and the search
//! stops once `gy` alone exceeds the best distance. The result is exact (no sampling).

use crate::grid::OccupancyGrid;

/// The nearest cell square found by [`nearest_square`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NearestSquare {
    /// Distance from the query point to the square, µm (0 when the point is on or in it).
    pub dist_um: f64,
    /// The point of the square nearest the query point, µm.
    pub point_um: [f64; 2],
    /// The cell (column, row).
    pub cell: (u32, u32),
}

/// Smallest column `≥ from` and `≤ to` whose cell in row `r` is set (blocked, or free when
/// `free`), scanning 64 cells per word. Requires `0 ≤ from`, `to ≤ width − 1`.
fn first_right(g: &OccupancyGrid, r: i64, from: i64, to: i64, free: bool) -> Option<i64> {
    let mut c = from;
    while c <= to {
        let mut word = g.row_bits_fwd(c, r);
        if free {
            word = !word;
        }
        if word != 0 {
            let f = c + word.trailing_zeros() as i64;
            return (f <= to).then_some(f);
        }
        c += 64;
    }
    None
}

/// Largest column `≤ from` and `≥ to` whose cell in row `r` is set (as [`first_right`]).
/// Requires `0 ≤ to`, `from ≤ width − 1`.
fn first_left(g: &OccupancyGrid, r: i64, from: i64, to: i64, free: bool) -> Option<i64> {
    let mut c = from;
    while c >= to {
        let mut word = g.row_bits_bwd(c, r);
        if free {
            word = !word;
        }
        if word != 0 {
            let f = c - word.leading_zeros() as i64;
            return (f >= to).then_some(f);
        }
        c -= 64;
    }
    None
}

/// The nearest square of a blocked cell (`free = false`) or of a free cell (`free = true`) to
/// the in-map point `p_um`, among those within `max_um` (inclusive); `None` when there is none.
/// Cells outside the grid are neither blocked nor free here. Ties go to the first row visited.
pub(crate) fn nearest_square(
    g: &OccupancyGrid,
    p_um: [f64; 2],
    max_um: f64,
    free: bool,
) -> Option<NearestSquare> {
    let (cp, rp) = g.cell_of_world(p_um)?;
    let (cp, rp) = (cp as i64, rp as i64);
    let s = g.cell_um;
    let (w, h) = (g.width as i64, g.height as i64);
    let [px, py] = p_um;
    let lim = (max_um / s).floor() as i64 + 1;
    let (cl, cr) = ((cp - lim).max(0), (cp + lim).min(w - 1));
    let mut best: Option<NearestSquare> = None;
    let mut best_d = max_um;
    let visit = |r: i64, best: &mut Option<NearestSquare>, best_d: &mut f64| -> bool {
        let y0 = (h - 1 - r) as f64 * s;
        let y1 = y0 + s;
        let gy = (y0 - py).max(py - y1).max(0.0);
        if gy > *best_d {
            return false;
        }
        let qy = py.clamp(y0, y1);
        let left = first_left(g, r, cp, cl, free);
        let right = if left == Some(cp) {
            None
        } else {
            first_right(g, r, cp + 1, cr, free)
        };
        for c in [left, right].into_iter().flatten() {
            let x0 = c as f64 * s;
            let x1 = x0 + s;
            let qx = px.clamp(x0, x1);
            let d = (px - qx).hypot(py - qy);
            if d <= *best_d && best.is_none_or(|b| d < b.dist_um) {
                *best_d = d;
                *best = Some(NearestSquare {
                    dist_um: d,
                    point_um: [qx, qy],
                    cell: (c as u32, r as u32),
                });
            }
        }
        true
    };
    let (mut up, mut down) = (true, true);
    visit(rp, &mut best, &mut best_d);
    for k in 1.. {
        if up {
            up = rp - k >= 0 && visit(rp - k, &mut best, &mut best_d);
        }
        if down {
            down = rp + k < h && visit(rp + k, &mut best, &mut best_d);
        }
        if !up && !down {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(g: &OccupancyGrid, p: [f64; 2], free: bool) -> f64 {
        let mut best = f64::INFINITY;
        for r in 0..g.height {
            for c in 0..g.width {
                if g.is_blocked(c, r) != free {
                    let [x0, y0, x1, y1] = g.cell_bounds_world(c, r);
                    let d = (p[0] - p[0].clamp(x0, x1)).hypot(p[1] - p[1].clamp(y0, y1));
                    best = best.min(d);
                }
            }
        }
        best
    }

    #[test]
    fn matches_brute_force_on_a_wide_sparse_grid() {
        // 150 columns so that scans cross word boundaries; a fixed LCG pattern.
        let mut g = OccupancyGrid::new(150, 40, 2.0).unwrap();
        let mut s = 7u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for r in 0..40 {
            for c in 0..150 {
                if next() < 0.01 {
                    g.set_blocked(c, r, true);
                }
            }
        }
        for _ in 0..400 {
            let p = [next() * 300.0, next() * 80.0];
            for free in [false, true] {
                let want = brute(&g, p, free);
                let got = nearest_square(&g, p, 1e9, free).map_or(f64::INFINITY, |n| n.dist_um);
                assert!(
                    (got - want).abs() < 1e-9,
                    "{p:?} free={free}: {got} vs {want}"
                );
                let capped = nearest_square(&g, p, 10.0, free);
                assert_eq!(capped.is_some(), want <= 10.0, "{p:?}");
            }
        }
    }
}
