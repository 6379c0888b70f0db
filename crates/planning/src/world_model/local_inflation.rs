//! Local refresh of the distance field after a change of the blocked grid inside a small
//! rectangle of cells (docs/design.md §3.1, §3.10).
//!
//! **Why a window suffices.** Let `D` be the rectangle of cells whose blocked state changed and
//! `k = ⌈cap / cell⌉` (the distance cap in cells). A cell farther than `k` cells (Chebyshev)
//! from `D` is more than `cap` away from every changed cell, so its distance, *capped*, cannot
//! change: the inner window is `W₁ = D ⊕ k`. A cell of `W₁` whose true distance is ≤ `cap` has
//! its nearest blocked cell within `k` cells, i.e. inside `W₂ = W₁ ⊕ k`. So the exact EDT of
//! the blocked cells of `W₂` alone, read on `W₁` and capped, equals the whole map's EDT capped
//! there (a subset's minimum is ≥ the true one and contains the true minimiser).
//!
//! The inflated layer is not derived here: it is the union of each obstacle's exact
//! R-neighbourhood (cell centres within R of its shape) and the square-rule inflation of the
//! wall and the prior, kept by [`super::model::WorldModel`] cell by cell.

use crate::grid::OccupancyGrid;

/// Stored squared distance meaning "more than the cap from every blocked cell".
pub(crate) const BEYOND_CAP: u32 = u32::MAX;

/// An inclusive rectangle of cells: columns `c0..=c1`, rows `r0..=r1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct CellRect {
    pub c0: i64,
    pub r0: i64,
    pub c1: i64,
    pub r1: i64,
}

impl CellRect {
    /// The single cell (c, r).
    pub fn cell(c: i64, r: i64) -> Self {
        CellRect {
            c0: c,
            r0: r,
            c1: c,
            r1: r,
        }
    }

    /// Every cell of a `w` × `h` grid.
    pub fn whole(w: u32, h: u32) -> Self {
        CellRect {
            c0: 0,
            r0: 0,
            c1: w as i64 - 1,
            r1: h as i64 - 1,
        }
    }

    /// Grows to include cell (c, r).
    pub fn include(&mut self, c: i64, r: i64) {
        self.c0 = self.c0.min(c);
        self.r0 = self.r0.min(r);
        self.c1 = self.c1.max(c);
        self.r1 = self.r1.max(r);
    }

    /// The smallest rectangle holding both.
    pub fn union(self, o: CellRect) -> CellRect {
        CellRect {
            c0: self.c0.min(o.c0),
            r0: self.r0.min(o.r0),
            c1: self.c1.max(o.c1),
            r1: self.r1.max(o.r1),
        }
    }

    /// Widened by `n` cells on every side and clipped to a `w` × `h` grid.
    pub fn grown(self, n: i64, w: u32, h: u32) -> CellRect {
        CellRect {
            c0: (self.c0 - n).max(0),
            r0: (self.r0 - n).max(0),
            c1: (self.c1 + n).min(w as i64 - 1),
            r1: (self.r1 + n).min(h as i64 - 1),
        }
    }
}

/// Caps of the refresh, in cell units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Caps {
    /// `k = ⌈max(cap / cell, R / cell + 1)⌉`, cells.
    pub reach: i64,
    /// Largest stored squared distance, cells² (`(cap/cell)²` with a 1e-12 relative slack).
    pub cap2: f64,
}

/// Merges dirty rectangles whose refresh windows would overlap (one EDT instead of two), so
/// that far-apart changes (an obstacle jumping across the map) stay two small windows.
pub(crate) fn merge_dirty(mut rects: Vec<CellRect>, reach: i64) -> Vec<CellRect> {
    let mut merged = true;
    while merged {
        merged = false;
        'outer: for i in 0..rects.len() {
            for j in i + 1..rects.len() {
                let (a, b) = (rects[i], rects[j]);
                let m = 2 * reach;
                let near =
                    a.c0 - m <= b.c1 && b.c0 - m <= a.c1 && a.r0 - m <= b.r1 && b.r0 - m <= a.r1;
                if near {
                    rects[i] = a.union(b);
                    rects.swap_remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
    }
    rects
}

/// True when column `c` has a blocked cell in rows `r0..=r1` (in the grid), 64 rows per word.
fn column_has_blocked(g: &OccupancyGrid, c: i64, r0: i64, r1: i64) -> bool {
    let mut r = r0;
    while r <= r1 {
        let n = (r1 - r + 1).min(64);
        let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
        if g.col_bits_fwd(r, c) & mask != 0 {
            return true;
        }
        r += 64;
    }
    false
}

/// Recomputes the capped squared distances (`dist2`, row-major, [`BEYOND_CAP`] beyond the cap)
/// on the window
/// `W₁ = dirty ⊕ reach`, from the blocked cells of `W₂ = W₁ ⊕ reach` (see the module docs for
/// why this is exact).
///
/// The EDT is the separable one of Felzenszwalb & Huttenlocher restricted to what `W₁` needs:
/// the vertical pass (nearest blocked cell in the same column, a linear scan) on the columns of
/// `W₂` for the rows of `W₁` only, with vertical distances beyond the cap dropped (they cannot
/// give a capped result); then the 1-D lower envelope along each row of `W₁` over `W₂`'s width.
pub(crate) fn refresh_window(
    blocked: &OccupancyGrid,
    dist2: &mut [u32],
    dirty: CellRect,
    caps: Caps,
) {
    let (w, h) = (blocked.width, blocked.height);
    let k = caps.reach;
    let w1 = dirty.grown(k, w, h);
    let w2 = w1.grown(k, w, h);
    let ww = (w2.c1 - w2.c0 + 1) as usize;
    let n1 = (w1.r1 - w1.r0 + 1) as usize;
    let nh = (w2.r1 - w2.r0 + 1) as usize;
    // Vertical pass: vert[(r − w1.r0) · ww + (c − w2.c0)] = (Δr to the nearest blocked cell of
    // column c within k rows)², or ∞.
    let mut vert = vec![f64::INFINITY; n1 * ww];
    let mut near = vec![i64::MAX; nh];
    for x in 0..ww {
        let c = w2.c0 + x as i64;
        if !column_has_blocked(blocked, c, w2.r0, w2.r1) {
            continue; // stays ∞
        }
        // Distance to the nearest blocked row at or above, then at or below.
        let mut last = i64::MIN / 2;
        for (y, slot) in near.iter_mut().enumerate() {
            let r = w2.r0 + y as i64;
            if blocked.bit(c, r) {
                last = r;
            }
            *slot = r - last;
        }
        let mut last = i64::MAX / 2;
        for y in (0..nh).rev() {
            let r = w2.r0 + y as i64;
            if blocked.bit(c, r) {
                last = r;
            }
            near[y] = near[y].min(last - r);
        }
        for y in 0..n1 {
            let d = near[(w1.r0 - w2.r0) as usize + y];
            if d <= k {
                vert[y * ww + x] = (d * d) as f64;
            }
        }
    }
    // Horizontal pass along each row of W₁.
    let mut out = vec![0.0; ww];
    let mut v = vec![0usize; ww];
    let mut z = vec![0.0; ww + 1];
    let stride = w as usize;
    for y in 0..n1 {
        let r = w1.r0 + y as i64;
        crate::edt_1d::edt_1d(&vert[y * ww..(y + 1) * ww], &mut out, &mut v, &mut z);
        for c in w1.c0..=w1.c1 {
            let d2 = out[(c - w2.c0) as usize];
            dist2[r as usize * stride + c as usize] = if d2 <= caps.cap2 {
                d2 as u32
            } else {
                BEYOND_CAP
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_far_rects_apart_and_joins_near_ones() {
        let a = CellRect::cell(0, 0);
        let b = CellRect::cell(100, 100);
        let c = CellRect::cell(5, 0);
        let m = merge_dirty(vec![a, b], 3);
        assert_eq!(m.len(), 2);
        let m = merge_dirty(vec![a, b, c], 3);
        assert_eq!(m.len(), 2);
        assert!(m.contains(&CellRect {
            c0: 0,
            r0: 0,
            c1: 5,
            r1: 0
        }));
        assert_eq!(CellRect::cell(1, 1).grown(5, 4, 3), CellRect::whole(4, 3));
    }
}
