//! The true obstacle geometry in continuous world coordinates, and exact clearance queries on it.
//!
//! Obstacles are the blocked cells of the *un-inflated* grid, each a closed square, plus any
//! [`Shape`]s given. Clearance is the Euclidean distance (µm) from a point or a box to the
//! nearest obstacle, exact whatever the cell size (a map cell may be larger than the robot, or
//! much smaller). Queries are answered from per-row and per-column "nearest blocked cell"
//! tables, so a clearance query costs O(clearance / cell) lookups and a box-side limit costs
//! O(box side / cell + clearance / cell).
//!
//! Internally lengths are in cell units with `u = x / s`, `w = y / s` and the row index counted
//! from the bottom (`j = H − 1 − r`), so cell (c, j) covers `[c, c+1] × [j, j+1]`.

use crate::error::TrajectoryError;
use crate::grid_view::GridView;
use crate::safe_box::SafeBox;
use helinav_core::{Shape, Vec2};

/// One side of a box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// `x_max`, growing toward +x.
    Right,
    /// `y_max`, growing toward +y.
    Top,
    /// `x_min`, growing toward −x.
    Left,
    /// `y_min`, growing toward −y.
    Bottom,
}

/// Exact clearance queries on the un-inflated grid and the shapes.
#[derive(Debug, Clone)]
pub struct ObstacleIndex {
    w: usize,
    h: usize,
    s: f64,
    /// `right[j*(w+1) + c]`: smallest blocked column ≥ c in bottom-row j, or `w`.
    right: Vec<u32>,
    /// `left[j*(w+1) + c]`: 1 + largest blocked column ≤ min(c, w−1) in row j, or 0.
    left: Vec<u32>,
    /// `up[c*(h+1) + j]`: smallest blocked bottom-row ≥ j in column c, or `h`.
    up: Vec<u32>,
    /// `down[c*(h+1) + j]`: 1 + largest blocked bottom-row ≤ min(j, h−1) in column c, or 0.
    down: Vec<u32>,
    shapes: Vec<Shape>,
    any_blocked: bool,
}

impl ObstacleIndex {
    /// Builds the tables from the un-inflated grid and validates the shapes.
    pub fn new<G: GridView + ?Sized>(grid: &G, shapes: &[Shape]) -> Result<Self, TrajectoryError> {
        let s = grid.cell_um();
        if !(s.is_finite() && s > 0.0) {
            return Err(TrajectoryError::BadInput(format!(
                "grid cell size must be a positive finite number of µm, got {s}"
            )));
        }
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        if w == 0 || h == 0 {
            return Err(TrajectoryError::BadInput("grid has no cells".into()));
        }
        for (i, sh) in shapes.iter().enumerate() {
            sh.validate()
                .map_err(|e| TrajectoryError::BadInput(format!("shape {i}: {e}")))?;
        }
        // Bottom-based occupancy.
        let mut occ = vec![false; w * h];
        let mut any_blocked = false;
        for j in 0..h {
            let r = (h - 1 - j) as u32;
            for c in 0..w {
                let b = grid.is_blocked(c as u32, r);
                occ[j * w + c] = b;
                any_blocked |= b;
            }
        }
        let mut right = vec![0u32; h * (w + 1)];
        let mut left = vec![0u32; h * (w + 1)];
        for j in 0..h {
            let base = j * (w + 1);
            right[base + w] = w as u32;
            for c in (0..w).rev() {
                right[base + c] = if occ[j * w + c] {
                    c as u32
                } else {
                    right[base + c + 1]
                };
            }
            let mut last = 0u32;
            for c in 0..w {
                if occ[j * w + c] {
                    last = c as u32 + 1;
                }
                left[base + c] = last;
            }
            left[base + w] = last;
        }
        let mut up = vec![0u32; w * (h + 1)];
        let mut down = vec![0u32; w * (h + 1)];
        for c in 0..w {
            let base = c * (h + 1);
            up[base + h] = h as u32;
            for j in (0..h).rev() {
                up[base + j] = if occ[j * w + c] {
                    j as u32
                } else {
                    up[base + j + 1]
                };
            }
            let mut last = 0u32;
            for j in 0..h {
                if occ[j * w + c] {
                    last = j as u32 + 1;
                }
                down[base + j] = last;
            }
            down[base + h] = last;
        }
        Ok(ObstacleIndex {
            w,
            h,
            s,
            right,
            left,
            up,
            down,
            shapes: shapes.to_vec(),
            any_blocked,
        })
    }

    /// Cell size, µm.
    pub fn cell_um(&self) -> f64 {
        self.s
    }

    /// The map's extent `[0, width_um] × [0, height_um]`.
    pub fn bounds(&self) -> SafeBox {
        SafeBox {
            x_min: 0.0,
            y_min: 0.0,
            x_max: self.w as f64 * self.s,
            y_max: self.h as f64 * self.s,
        }
    }

    /// The shapes this index checks besides the grid.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    #[inline]
    fn next_right(&self, j: usize, c: usize) -> usize {
        self.right[j * (self.w + 1) + c.min(self.w)] as usize
    }
    /// Largest blocked column ≤ c, or None.
    #[inline]
    fn prev_left(&self, j: usize, c: i64) -> Option<usize> {
        if c < 0 {
            return None;
        }
        let v = self.left[j * (self.w + 1) + (c as usize).min(self.w)];
        (v > 0).then(|| v as usize - 1)
    }
    #[inline]
    fn next_up(&self, c: usize, j: usize) -> usize {
        self.up[c * (self.h + 1) + j.min(self.h)] as usize
    }
    #[inline]
    fn prev_down(&self, c: usize, j: i64) -> Option<usize> {
        if j < 0 {
            return None;
        }
        let v = self.down[c * (self.h + 1) + (j as usize).min(self.h)];
        (v > 0).then(|| v as usize - 1)
    }

    /// Distance (µm) from `p` to the nearest blocked grid cell, exact, capped at `cap_um`.
    /// 0 when `p` lies in or on a blocked cell.
    pub fn grid_clearance_um(&self, p: Vec2, cap_um: f64) -> f64 {
        if !self.any_blocked {
            return cap_um;
        }
        let (u, w) = (p[0] / self.s, p[1] / self.s);
        let cap = cap_um / self.s;
        let mut best = cap;
        let cu = (u.floor().max(0.0) as usize).min(self.w);
        let jlo = (w - cap).floor().max(0.0) as i64;
        let jhi = ((w + cap).floor() as i64).min(self.h as i64 - 1);
        for j in jlo..=jhi {
            let jf = j as f64;
            let gy = (jf - w).max(w - (jf + 1.0)).max(0.0);
            if gy >= best {
                continue;
            }
            let j = j as usize;
            let c1 = self.next_right(j, cu);
            if c1 < self.w {
                let gx = (c1 as f64 - u).max(0.0);
                best = best.min(gx.hypot(gy));
            }
            if let Some(c0) = self.prev_left(j, cu as i64) {
                let gx = (u - (c0 as f64 + 1.0)).max(0.0);
                best = best.min(gx.hypot(gy));
            }
        }
        best * self.s
    }

    /// Clearance (µm) from `p` to the true obstacle geometry (grid cells and shapes), capped at
    /// `cap_um`; negative inside a shape, 0 inside a blocked cell.
    pub fn clearance_um(&self, p: Vec2, cap_um: f64) -> f64 {
        let mut d = self.grid_clearance_um(p, cap_um);
        for sh in &self.shapes {
            d = d.min(sh.signed_distance(p));
        }
        d
    }

    /// [`Self::side_limit`] on the grid alone, in cells, for the side moving along one axis: the
    /// box spans `across` (cells, the other axis, `n[0]` lines) and `along` (this axis, `n[1]`
    /// cells); `forward` moves its upper end up, otherwise its lower end down. `next(line, i)` is
    /// the first blocked cell ≥ i on a line, `prev(line, i)` the last blocked cell ≤ i.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn grid_side_limit(
        &self,
        across: [f64; 2],
        along: [f64; 2],
        n: [usize; 2],
        forward: bool,
        cu: f64,
        next: impl Fn(usize, usize) -> usize,
        prev: impl Fn(usize, i64) -> Option<usize>,
    ) -> f64 {
        const EPS: f64 = 1e-9;
        let [a0, a1] = across;
        let [l0, l1] = along;
        let mut lim = if forward { n[1] as f64 } else { 0.0 };
        if self.any_blocked {
            let lo = (a0 - cu).floor().max(0.0) as i64;
            let hi = ((a1 + cu).floor() as i64).min(n[0] as i64 - 1);
            for line in lo..=hi {
                let lf = line as f64;
                let gap = (lf - a1).max(a0 - (lf + 1.0)).max(0.0);
                if gap >= cu {
                    continue;
                }
                let need = (cu * cu - gap * gap).sqrt();
                if forward {
                    let i1 = next(line as usize, l1.floor().max(0.0) as usize);
                    if i1 < n[1] {
                        lim = lim.min(i1 as f64 - need - EPS);
                    }
                } else if let Some(i0) = prev(line as usize, l0.ceil() as i64 - 1) {
                    lim = lim.max(i0 as f64 + 1.0 + need + EPS);
                }
            }
        }
        if forward { lim.max(l1) } else { lim.min(l0) }
    }

    /// The farthest position (µm) side `side` of box `b` can move outward while the box keeps
    /// clearance ≥ `c_um` from every obstacle and stays inside the map. `b` itself must already
    /// keep that clearance. The answer is exact (rounded corners of the clearance region
    /// included) and never inside `b`.
    pub fn side_limit(&self, b: &SafeBox, side: Side, c_um: f64) -> f64 {
        let s = self.s;
        let cu = c_um / s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        let grid_lim = match side {
            Side::Right | Side::Left => self.grid_side_limit(
                [w0, w1],
                [u0, u1],
                [self.h, self.w],
                side == Side::Right,
                cu,
                |j, c| self.next_right(j, c),
                |j, c| self.prev_left(j, c),
            ),
            Side::Top | Side::Bottom => self.grid_side_limit(
                [u0, u1],
                [w0, w1],
                [self.w, self.h],
                side == Side::Top,
                cu,
                |c, j| self.next_up(c, j),
                |c, j| self.prev_down(c, j),
            ),
        };
        let mut lim = grid_lim * s;
        // Shapes: bisection on the (monotone) box-to-shape distance.
        for sh in &self.shapes {
            let with = |v: f64| {
                let mut bb = *b;
                match side {
                    Side::Right => bb.x_max = v,
                    Side::Left => bb.x_min = v,
                    Side::Top => bb.y_max = v,
                    Side::Bottom => bb.y_min = v,
                }
                bb
            };
            if box_shape_distance(&with(lim), sh) >= c_um {
                continue;
            }
            let cur = match side {
                Side::Right => b.x_max,
                Side::Left => b.x_min,
                Side::Top => b.y_max,
                Side::Bottom => b.y_min,
            };
            let (mut ok, mut bad) = (cur, lim);
            for _ in 0..60 {
                let mid = 0.5 * (ok + bad);
                if box_shape_distance(&with(mid), sh) >= c_um {
                    ok = mid;
                } else {
                    bad = mid;
                }
                if (bad - ok).abs() < 1e-9 {
                    break;
                }
            }
            lim = ok;
        }
        lim
    }

    /// Distance (µm) from the closed box `b` to the nearest obstacle (blocked grid squares and
    /// shapes), exact, capped at `cap_um`; 0 when the box meets an obstacle. Every point of `b`
    /// has at least this clearance, so one query certifies all samples inside the box
    /// ([`crate::verify`]).
    pub fn box_clearance_um(&self, b: &SafeBox, cap_um: f64) -> f64 {
        let s = self.s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        let mut best = cap_um / s;
        if self.any_blocked {
            let jlo = (w0 - best).floor().max(0.0) as i64;
            let jhi = ((w1 + best).floor() as i64).min(self.h as i64 - 1);
            // Cells left of column `cl` end at or before u0; cells from `cl` on end after it.
            let cl = u0.floor();
            for j in jlo..=jhi {
                let jf = j as f64;
                let gy = (jf - w1).max(w0 - (jf + 1.0)).max(0.0);
                if gy >= best {
                    continue;
                }
                let j = j as usize;
                if cl < self.w as f64 {
                    let c1 = self.next_right(j, cl.max(0.0) as usize);
                    if c1 < self.w {
                        let gx = (c1 as f64 - u1).max(0.0);
                        best = best.min(gx.hypot(gy));
                    }
                }
                if let Some(c0) = self.prev_left(j, cl as i64 - 1) {
                    let gx = (u0 - (c0 as f64 + 1.0)).max(0.0);
                    best = best.min(gx.hypot(gy));
                }
            }
        }
        let mut d = best * s;
        for sh in &self.shapes {
            d = d.min(box_shape_distance(b, sh));
        }
        d
    }

    /// True when every point of `b` keeps clearance ≥ `c_um` from every obstacle (exact).
    pub fn box_is_clear(&self, b: &SafeBox, c_um: f64) -> bool {
        let s = self.s;
        let cu = c_um / s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        if self.any_blocked {
            let jlo = (w0 - cu).floor().max(0.0) as i64;
            let jhi = ((w1 + cu).floor() as i64).min(self.h as i64 - 1);
            for j in jlo..=jhi {
                let jf = j as f64;
                let gy = (jf - w1).max(w0 - (jf + 1.0)).max(0.0);
                if gy >= cu {
                    continue;
                }
                let need = (cu * cu - gy * gy).sqrt();
                // The first blocked cell at or right of column floor(u0 − need) is the only
                // candidate: anything left of it is farther, anything right of it too.
                let from = (u0 - need).floor().max(0.0) as usize;
                let c1 = self.next_right(j as usize, from);
                if c1 < self.w {
                    let cf = c1 as f64;
                    let gx = (cf - u1).max(u0 - (cf + 1.0)).max(0.0);
                    if gx < need {
                        return false;
                    }
                }
            }
        }
        self.shapes
            .iter()
            .all(|sh| box_shape_distance(b, sh) >= c_um)
    }
}

/// Distance (µm) from a point to a closed box (0 inside).
pub fn point_box_distance(p: Vec2, b: &SafeBox) -> f64 {
    let dx = (b.x_min - p[0]).max(p[0] - b.x_max).max(0.0);
    let dy = (b.y_min - p[1]).max(p[1] - b.y_max).max(0.0);
    dx.hypot(dy)
}

fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    helinav_core::shape::distance_point_segment(p, a, b)
}

/// True when segment a–b meets the closed box (Liang–Barsky clipping).
fn segment_meets_box(a: Vec2, b: Vec2, bx: &SafeBox) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let lims = [(bx.x_min, bx.x_max), (bx.y_min, bx.y_max)];
    for k in 0..2 {
        let (lo, hi) = lims[k];
        if d[k].abs() < 1e-300 {
            if a[k] < lo || a[k] > hi {
                return false;
            }
        } else {
            let (mut ta, mut tb) = ((lo - a[k]) / d[k], (hi - a[k]) / d[k]);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Distance (µm) from a closed box to a shape (0 when they meet).
pub fn box_shape_distance(b: &SafeBox, shape: &Shape) -> f64 {
    match shape {
        Shape::Circle { center, radius } => (point_box_distance(*center, b) - radius).max(0.0),
        Shape::Rect { min, max } => {
            let dx = (min[0] - b.x_max).max(b.x_min - max[0]).max(0.0);
            let dy = (min[1] - b.y_max).max(b.y_min - max[1]).max(0.0);
            dx.hypot(dy)
        }
        Shape::Polygon { vertices } => {
            let corners = [
                [b.x_min, b.y_min],
                [b.x_max, b.y_min],
                [b.x_max, b.y_max],
                [b.x_min, b.y_max],
            ];
            if corners.iter().any(|&c| shape.contains(c)) {
                return 0.0;
            }
            let n = vertices.len();
            let mut d = f64::INFINITY;
            for i in 0..n {
                let (a, e) = (vertices[i], vertices[(i + 1) % n]);
                if segment_meets_box(a, e, b) {
                    return 0.0;
                }
                d = d.min(point_box_distance(a, b));
                for &c in &corners {
                    d = d.min(point_segment_distance(c, a, e));
                }
            }
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid_view::CellGrid;

    fn brute_clearance(g: &CellGrid, p: Vec2) -> f64 {
        let mut d = f64::INFINITY;
        for r in 0..g.height {
            for c in 0..g.width {
                if g.is_blocked(c, r) {
                    let s = g.cell_um;
                    let b = SafeBox {
                        x_min: c as f64 * s,
                        x_max: (c + 1) as f64 * s,
                        y_min: (g.height - 1 - r) as f64 * s,
                        y_max: (g.height - r) as f64 * s,
                    };
                    d = d.min(point_box_distance(p, &b));
                }
            }
        }
        d
    }

    /// A 10 × 6 grid of 7 µm cells with scattered blocked cells and a 2-cell bar.
    fn scattered_grid() -> CellGrid {
        CellGrid::from_rows(
            &[
                "..........",
                "..#.......",
                "......##..",
                "..........",
                "#.........",
                ".......#..",
            ],
            7.0,
        )
    }

    #[test]
    fn clearance_matches_brute_force() {
        let g = scattered_grid();
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        for i in 0..50 {
            for k in 0..30 {
                let p = [i as f64 * 1.37 + 0.1, k as f64 * 1.41 + 0.05];
                let want = brute_clearance(&g, p).min(1e9);
                let got = idx.grid_clearance_um(p, 1e9);
                assert!((want - got).abs() < 1e-9, "{p:?}: {want} vs {got}");
            }
        }
    }

    #[test]
    fn box_clearance_matches_brute_force() {
        let g = scattered_grid();
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let mut squares = Vec::new();
        for r in 0..g.height {
            for c in 0..g.width {
                if g.is_blocked(c, r) {
                    let s = g.cell_um;
                    squares.push(SafeBox {
                        x_min: c as f64 * s,
                        x_max: (c + 1) as f64 * s,
                        y_min: (g.height - 1 - r) as f64 * s,
                        y_max: (g.height - r) as f64 * s,
                    });
                }
            }
        }
        let box_box = |a: &SafeBox, b: &SafeBox| {
            let dx = (a.x_min - b.x_max).max(b.x_min - a.x_max).max(0.0);
            let dy = (a.y_min - b.y_max).max(b.y_min - a.y_max).max(0.0);
            dx.hypot(dy)
        };
        let mut checked = 0;
        for i in 0..40 {
            for k in 0..25 {
                let (x, y) = (i as f64 * 1.73 - 3.0, k as f64 * 1.69 - 2.0);
                for (wd, ht) in [(0.0, 0.0), (3.1, 0.7), (9.4, 12.2), (0.2, 20.5)] {
                    let b = SafeBox {
                        x_min: x,
                        y_min: y,
                        x_max: x + wd,
                        y_max: y + ht,
                    };
                    let want = squares
                        .iter()
                        .map(|q| box_box(&b, q))
                        .fold(1e9f64, f64::min);
                    for cap in [1e9, 6.0] {
                        let got = idx.box_clearance_um(&b, cap);
                        assert!(
                            (want.min(cap) - got).abs() < 1e-9,
                            "{b:?} cap {cap}: {want} vs {got}"
                        );
                    }
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 4000);
        // With a shape: the smaller of the two distances.
        let circle = Shape::Circle {
            center: [100.0, 100.0],
            radius: 5.0,
        };
        let idx2 = ObstacleIndex::new(&CellGrid::new(20, 20, 10.0), &[circle]).unwrap();
        let b = SafeBox {
            x_min: 10.0,
            y_min: 90.0,
            x_max: 80.0,
            y_max: 110.0,
        };
        assert!((idx2.box_clearance_um(&b, 1e9) - 15.0).abs() < 1e-9);
    }

    #[test]
    fn side_limit_is_exact_against_a_corner() {
        // One blocked cell at column 5, bottom-row 5 (cell [50,60]x[50,60] µm with s = 10).
        let mut g = CellGrid::new(10, 10, 10.0);
        g.set(5, 4, true);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        // Box below-left of the cell: y range [0, 46]: vertical gap 4 µm, clearance 5 µm.
        let b = SafeBox {
            x_min: 10.0,
            x_max: 20.0,
            y_min: 0.0,
            y_max: 46.0,
        };
        let lim = idx.side_limit(&b, Side::Right, 5.0);
        let want = 50.0 - (25.0f64 - 16.0).sqrt();
        assert!((lim - want).abs() < 1e-6, "{lim} vs {want}");
        // Box vertically overlapping the cell: limit = 50 − 5.
        let b2 = SafeBox { y_max: 52.0, ..b };
        assert!((idx.side_limit(&b2, Side::Right, 5.0) - 45.0).abs() < 1e-6);
        // Top side of a box below the cell.
        let b3 = SafeBox {
            x_min: 52.0,
            x_max: 55.0,
            y_min: 10.0,
            y_max: 20.0,
        };
        assert!((idx.side_limit(&b3, Side::Top, 5.0) - 45.0).abs() < 1e-6);
        assert!((idx.side_limit(&b3, Side::Bottom, 5.0) - 0.0).abs() < 1e-12);
        // Left side of a box right of the cell.
        let b4 = SafeBox {
            x_min: 80.0,
            x_max: 90.0,
            y_min: 52.0,
            y_max: 58.0,
        };
        assert!((idx.side_limit(&b4, Side::Left, 5.0) - 65.0).abs() < 1e-6);
        let grown = SafeBox { x_min: 65.0, ..b4 };
        assert!(idx.box_is_clear(&grown, 5.0 - 1e-6));
        assert!(!idx.box_is_clear(&SafeBox { x_min: 64.0, ..b4 }, 5.0));
    }

    #[test]
    fn shapes_limit_growth_and_clearance() {
        let g = CellGrid::new(20, 20, 10.0);
        let circle = Shape::Circle {
            center: [100.0, 100.0],
            radius: 20.0,
        };
        let idx = ObstacleIndex::new(&g, std::slice::from_ref(&circle)).unwrap();
        let b = SafeBox {
            x_min: 10.0,
            x_max: 20.0,
            y_min: 95.0,
            y_max: 105.0,
        };
        let lim = idx.side_limit(&b, Side::Right, 5.0);
        assert!((lim - 75.0).abs() < 1e-6, "{lim}");
        assert!((idx.clearance_um([50.0, 100.0], 1e9) - 30.0).abs() < 1e-9);
        let poly = Shape::Polygon {
            vertices: vec![[0.0, 0.0], [30.0, 0.0], [0.0, 30.0]],
        };
        let bb = SafeBox {
            x_min: 20.0,
            x_max: 30.0,
            y_min: 20.0,
            y_max: 30.0,
        };
        let want = (40.0 - 30.0) / 2f64.sqrt();
        assert!((box_shape_distance(&bb, &poly) - want).abs() < 1e-9);
    }
}
