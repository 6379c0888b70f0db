//! Clearance queries: the exact distance from a point or a box to the nearest obstacle, and
//! the test that a box keeps a given clearance everywhere.

use super::ObstacleIndex;
use super::block_count::{first_hit, last_hit};
use super::geometry::{BOX_BOUND_MARGIN_UM, box_box_distance, box_shape_distance};
use super::side_limits::split_lines;
use super::{floor_i64, floor_usize0};
use crate::corridor::safe_box::SafeBox;
use helinav_core::Vec2;

impl ObstacleIndex {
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

    /// Distance (µm) from the closed box `b` to the nearest obstacle (blocked grid squares and
    /// shapes), exact, capped at `cap_um`; 0 when the box meets an obstacle. Every point of `b`
    /// has at least this clearance, so one query certifies all samples inside the box
    /// ([`crate::verify()`]).
    pub fn box_clearance_um(&self, b: &SafeBox, cap_um: f64) -> f64 {
        let s = self.s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        let mut best = cap_um / s;
        if self.any_blocked {
            let jlo = floor_i64(w0 - best).max(0);
            let jhi = floor_i64(w1 + best).min(self.h as i64 - 1);
            // Cells left of column `cl` end at or before u0; cells from `cl` on end after it.
            let cl = floor_i64(u0);
            let gap = |j: i64| {
                let jf = j as f64;
                (jf - w1).max(w0 - (jf + 1.0)).max(0.0)
            };
            // The rows within the cap split into interior rows (gap 0: the nearest blocked
            // cell on either side over all of them decides, found in the summed-area table;
            // hypot(·, 0) is monotone) and fringe rows, taken one by one. The minimum does not
            // depend on the order; a row whose gap is already ≥ the best cannot lower it.
            let (jlo, ia, ib, jhi) = split_lines(jlo, jhi, [w0, w1], best, gap);
            if ia <= ib {
                let rows = |c0: usize, c1: usize| self.count.any(c0, c1, ia as usize, ib as usize);
                if cl < self.w as i64
                    && let Some(c1) = first_hit(cl.max(0) as usize, self.w - 1, rows)
                {
                    let gx = (c1 as f64 - u1).max(0.0);
                    best = best.min(gx.hypot(0.0));
                }
                if cl >= 1
                    && let Some(c0) = last_hit(0, ((cl - 1) as usize).min(self.w - 1), rows)
                {
                    let gx = (u0 - (c0 as f64 + 1.0)).max(0.0);
                    best = best.min(gx.hypot(0.0));
                }
            }
            for band in [[jlo, ia - 1], [ib + 1, jhi]] {
                for j in band[0]..=band[1] {
                    let gy = gap(j);
                    if gy >= best {
                        continue;
                    }
                    let j = j as usize;
                    if cl < self.w as i64 {
                        let c1 = self.next_right(j, cl.max(0) as usize);
                        if c1 < self.w {
                            let gx = (c1 as f64 - u1).max(0.0);
                            best = best.min(gx.hypot(gy));
                        }
                    }
                    if let Some(c0) = self.prev_left(j, cl - 1) {
                        let gx = (u0 - (c0 as f64 + 1.0)).max(0.0);
                        best = best.min(gx.hypot(gy));
                    }
                }
            }
        }
        let mut d = best * s;
        for (sh, bb) in self.shapes.iter().zip(&self.shape_boxes) {
            if box_box_distance(b, bb) > d + BOX_BOUND_MARGIN_UM {
                continue;
            }
            d = d.min(box_shape_distance(b, sh));
        }
        d
    }

    /// True when every point of `b` keeps clearance ≥ `c_um` from every obstacle (exact).
    ///
    /// Row by row, the first blocked cell at or right of column ⌊u0 − need⌋ is the only
    /// candidate (`need` = √(cu² − gap²), `gap` the row's distance from the box): anything left
    /// of it is farther, anything right of it too. The interior rows (gap 0) share `need = cu`
    /// and are decided together from the summed-area table; a fringe row is skipped when its
    /// first blocked cell from the widest window is already too far right.
    pub fn box_is_clear(&self, b: &SafeBox, c_um: f64) -> bool {
        let s = self.s;
        let cu = c_um / s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        if self.any_blocked {
            let jlo = floor_i64(w0 - cu).max(0);
            let jhi = floor_i64(w1 + cu).min(self.h as i64 - 1);
            let gap = |j: i64| {
                let jf = j as f64;
                (jf - w1).max(w0 - (jf + 1.0)).max(0.0)
            };
            // The exact test of one row (the line-by-line rule).
            let row_blocked = |j: i64| -> bool {
                let gy = gap(j);
                if gy >= cu {
                    return false;
                }
                let need = (cu * cu - gy * gy).sqrt();
                let from = floor_usize0(u0 - need);
                let c1 = self.next_right(j as usize, from);
                if c1 < self.w {
                    let cf = c1 as f64;
                    let gx = (cf - u1).max(u0 - (cf + 1.0)).max(0.0);
                    if gx < need {
                        return true;
                    }
                }
                false
            };
            let (jlo, ia, ib, jhi) = split_lines(jlo, jhi, [w0, w1], cu, gap);
            let g0 = 0.0f64;
            let need0 = (cu * cu - g0 * g0).sqrt();
            // Widest window: columns from0..=cmax (a blocked cell right of cmax is ≥ need0
            // beyond u1 in every row).
            let from0 = floor_usize0(u0 - need0);
            let mut cmax = floor_usize0(u1 + need0).saturating_add(2).min(self.w - 1);
            while cmax > from0 && cmax as f64 - u1 >= need0 {
                cmax -= 1;
            }
            let any = |j: [i64; 2]| self.count.any(from0, cmax, j[0] as usize, j[1] as usize);
            if ia <= ib && from0 <= cmax && any([ia, ib]) {
                // Nearest blocked column c* over the interior rows. When even its left gap is
                // below need0, every later column's is too, and the rows are blocked exactly
                // when c* itself is near enough on the right (the row holding c* decides).
                let c = first_hit(from0, cmax, |c0, c1| {
                    self.count.any(c0, c1, ia as usize, ib as usize)
                })
                .expect("the window holds a blocked cell");
                let cf = c as f64;
                let left = u0 - (cf + 1.0);
                if left < need0 {
                    if (cf - u1).max(left).max(0.0) < need0 {
                        return false;
                    }
                } else if (ia..=ib).any(row_blocked) {
                    return false;
                }
            }
            for band in [[jlo, ia - 1], [ib + 1, jhi]] {
                if band[0] > band[1] || from0 > cmax || !any(band) {
                    continue;
                }
                for j in band[0]..=band[1] {
                    if gap(j) >= cu {
                        continue;
                    }
                    // Its window starts at or right of from0: the first blocked cell from0 on
                    // bounds the candidate's distance from below.
                    let c1w = self.next_right(j as usize, from0);
                    if c1w >= self.w || c1w as f64 - u1 >= need0 {
                        continue;
                    }
                    if row_blocked(j) {
                        return false;
                    }
                }
            }
        }
        self.shapes.iter().zip(&self.shape_boxes).all(|(sh, bb)| {
            box_box_distance(b, bb) > c_um + BOX_BOUND_MARGIN_UM
                || box_shape_distance(b, sh) >= c_um
        })
    }
}
