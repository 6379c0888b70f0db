//! The true obstacle geometry in continuous world coordinates, and exact clearance queries on it.
//!
//! Obstacles are the blocked cells of the *un-inflated* grid, each a closed square, plus any
//! [`Shape`]s given. Clearance is the Euclidean distance (µm) from a point or a box to the
//! nearest obstacle, exact whatever the cell size (a map cell may be larger than the robot, or
//! much smaller). Queries are answered from per-row and per-column "nearest blocked cell"
//! tables, so a clearance query costs O(clearance / cell) lookups. Box queries split the lines
//! (rows or columns) a box spans into its *interior* lines (gap 0 across, so each needs the
//! full clearance along) and the *fringe* lines beyond its ends (the rounded corners of the
//! clearance region): the interior lines are answered together from a summed-area table of
//! blocked cells ([`BlockCount`]; one rectangle test, or a galloping search for the nearest
//! blocked line), the fringe lines one by one, skipped without a square root where a bound
//! shows they cannot decide the answer. A box-side limit thus costs O(clearance / cell +
//! log(distance / cell)) and a box test O(clearance / cell), whatever the box's size, and both
//! return exactly what a line-by-line scan of every spanned line returns (the tests compare
//! them bit for bit).
//!
//! Internally lengths are in cell units with `u = x / s`, `w = y / s` and the row index counted
//! from the bottom (`j = H − 1 − r`), so cell (c, j) covers `[c, c+1] × [j, j+1]`.

pub mod block_count;

use crate::corridor::obstacles::block_count::{BlockCount, first_hit, last_hit};
use crate::corridor::safe_box::SafeBox;
use crate::error::TrajectoryError;
use crate::grid_view::GridView;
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

/// What [`ObstacleIndex::side_limit_growing`] remembers between the limits of one growing box:
/// per side, the interior lines already searched and the nearest blocked cell found on them.
///
/// Valid only while the box only grows, each side staying within its last limit (as
/// [`crate::corridor::grow_box`] does), with one clearance: then no blocked cell lies between a
/// side and the cell found (the box would not be clear), so the cell stays the nearest on
/// those lines wherever the side has moved, and only lines newly spanned need a search.
#[derive(Debug, Clone, Default)]
pub struct GrowthMemo {
    /// Per side, in [`Side`] order.
    sides: [Option<SideMemo>; 4],
}

/// One side's part of a [`GrowthMemo`].
#[derive(Debug, Clone, Copy)]
struct SideMemo {
    /// Clearance, cells.
    cu: f64,
    /// Interior lines searched, `ia..=ib`.
    lines: [i64; 2],
    /// Nearest blocked position on them (`None`: none in the map).
    nearest: Option<usize>,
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
    /// Summed-area table of the blocked cells (bottom-based rows).
    count: BlockCount,
    shapes: Vec<Shape>,
    any_blocked: bool,
}

/// Splits the lines `lo..=hi` spanned by a box covering `across` (cells) into the fringe
/// `lo'..ia` below, the interior `ia..=ib` and the fringe `ib < line ≤ hi'` above, where the
/// interior lines are those whose `gap` (the box's distance across, as `gap` computes it) is
/// exactly 0 and `lo'`, `hi'` drop the end lines with `gap ≥ cu` (which never count). Returns
/// `(lo', ia, ib, hi')`; the interior is empty (`ia > ib`) when `cu` is not positive.
///
/// `gap(l) = max(l − a1, a0 − (l + 1), 0)` in floats is 0 exactly when `l ≤ a1` and
/// `l + 1 ≥ a0` (a float difference is ≤ 0 exactly when the first operand is ≤ the second, and
/// `l + 1` is exact), so the interior is `max(lo, ⌈a0⌉ − 1) ..= min(hi, ⌊a1⌋)`.
#[inline]
fn split_lines(
    lo: i64,
    hi: i64,
    across: [f64; 2],
    cu: f64,
    gap: impl Fn(i64) -> f64,
) -> (i64, i64, i64, i64) {
    if cu.is_nan() || cu <= 0.0 {
        return (lo, hi + 1, hi, hi);
    }
    let (mut ia, mut ib) = (
        (ceil_i64(across[0]) - 1).max(lo),
        floor_i64(across[1]).min(hi),
    );
    if ia > ib {
        (ia, ib) = (hi + 1, hi);
    }
    debug_assert!(ia > ib || (gap(ia) == 0.0 && gap(ib) == 0.0));
    let (mut lo, mut hi) = (lo, hi);
    while lo < ia.min(hi + 1) && gap(lo) >= cu {
        lo += 1;
    }
    while hi > ib.max(lo - 1) && gap(hi) >= cu {
        hi -= 1;
    }
    (lo, ia, ib, hi)
}

/// The margin (cells) by which a grid side limit stays short of the clearance boundary.
const GRID_EPS: f64 = 1e-9;

/// `x.floor() as i64`, without a libm call (exact for every f64, NaN → 0, saturating).
#[inline]
pub(crate) fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// `x.ceil() as i64`, without a libm call (exact for every f64, NaN → 0, saturating).
#[inline]
pub(crate) fn ceil_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

/// `x.floor().max(0.0) as usize`, without a libm call (exact for every f64, NaN → 0).
#[inline]
pub(crate) fn floor_usize0(x: f64) -> usize {
    // Truncation is the floor for x ≥ 0; negative values and NaN saturate to 0.
    x as usize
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
            count: BlockCount::new(w, h, &occ),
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
    /// the first blocked cell ≥ i on a line, `prev(line, i)` the last blocked cell ≤ i;
    /// `lines_are_rows` tells the summed-area table which axis the lines run along.
    ///
    /// Every line within `cu` across contributes `i1 − need − EPS` (forward; `need` =
    /// √(cu² − gap²), `gap` its distance across), and the limit is their minimum. The interior
    /// lines (gap 0) share `need = cu`, so their minimum is that of the nearest blocked cell
    /// over all of them: one galloping search in the summed-area table. A fringe line is
    /// skipped when even `need = cu` could not lower the running limit, and a whole fringe band
    /// when the table shows no blocked cell near enough.
    ///
    /// With `memo` (a growing box, see [`GrowthMemo`]) only the interior lines not searched
    /// before are searched, and only for cells nearer than the one remembered.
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
        lines_are_rows: bool,
        memo: Option<&mut Option<SideMemo>>,
    ) -> f64 {
        const EPS: f64 = GRID_EPS;
        let [a0, a1] = across;
        let [l0, l1] = along;
        let mut lim = if forward { n[1] as f64 } else { 0.0 };
        if self.any_blocked {
            let lo = floor_i64(a0 - cu).max(0);
            let hi = floor_i64(a1 + cu).min(n[0] as i64 - 1);
            let gap = |line: i64| {
                let lf = line as f64;
                (lf - a1).max(a0 - (lf + 1.0)).max(0.0)
            };
            let (lo, ia, ib, hi) = split_lines(lo, hi, across, cu, gap);
            let g0 = 0.0f64;
            let need0 = (cu * cu - g0 * g0).sqrt();
            let any = |l: [i64; 2], p: [usize; 2]| {
                self.count
                    .any_lines(lines_are_rows, [l[0] as usize, l[1] as usize], p)
            };
            let bands = [[lo, ia - 1], [ib + 1, hi]];
            // The interior lines to search, and the nearest blocked cell known on the others.
            let (fresh, known) = match memo.as_deref() {
                Some(&Some(SideMemo {
                    cu: c,
                    lines: [ma, mb],
                    nearest,
                })) if c == cu && ia <= ma && mb <= ib && ma <= mb => {
                    ([[ia, ma - 1], [mb + 1, ib]], Some(nearest))
                }
                _ => ([[ia, ib], [ib + 1, ib]], None),
            };
            let nearest: Option<usize>;
            if forward {
                let x = floor_usize0(l1);
                let last = n[1] - 1;
                let mut best = known.flatten();
                for f in fresh {
                    let to = best.map_or(last, |h| h.saturating_sub(1));
                    if f[0] <= f[1]
                        && (best != Some(0))
                        && let Some(i1) = first_hit(x, to, |p0, p1| any(f, [p0, p1]))
                    {
                        best = Some(i1);
                    }
                }
                nearest = best;
                if ia <= ib
                    && let Some(i1) = best
                {
                    lim = lim.min(i1 as f64 - need0 - EPS);
                }
                for band in bands {
                    if band[0] > band[1] || x > last {
                        continue;
                    }
                    // A blocked cell beyond `reach` cannot lower `lim` even with need = cu.
                    let mut reach = floor_usize0(lim + need0 + 2.0).min(last) as i64;
                    while reach >= x as i64 && reach as f64 - need0 - EPS >= lim {
                        reach -= 1;
                    }
                    if reach < x as i64 || !any(band, [x, reach as usize]) {
                        continue;
                    }
                    for line in band[0]..=band[1] {
                        let g = gap(line);
                        if g >= cu {
                            continue;
                        }
                        let i1 = next(line as usize, x);
                        if i1 >= n[1] || i1 as f64 - need0 - EPS >= lim {
                            continue;
                        }
                        let need = (cu * cu - g * g).sqrt();
                        lim = lim.min(i1 as f64 - need - EPS);
                    }
                }
            } else {
                let x = ceil_i64(l0) - 1;
                let xc = x.min(n[1] as i64 - 1);
                let mut best = known.flatten();
                for f in fresh {
                    let from = best.map_or(0, |h| h + 1);
                    if f[0] <= f[1]
                        && xc >= 0
                        && let Some(i0) = last_hit(from, xc as usize, |p0, p1| any(f, [p0, p1]))
                    {
                        best = Some(i0);
                    }
                }
                nearest = best;
                if ia <= ib
                    && let Some(i0) = best
                {
                    lim = lim.max(i0 as f64 + 1.0 + need0 + EPS);
                }
                for band in bands {
                    if band[0] > band[1] || xc < 0 {
                        continue;
                    }
                    // A blocked cell before `reach` cannot raise `lim` even with need = cu.
                    let mut reach = floor_usize0(lim - need0 - 2.0).min(xc as usize) as i64;
                    while reach <= xc && reach as f64 + 1.0 + need0 + EPS <= lim {
                        reach += 1;
                    }
                    if reach > xc || !any(band, [reach as usize, xc as usize]) {
                        continue;
                    }
                    for line in band[0]..=band[1] {
                        let g = gap(line);
                        if g >= cu {
                            continue;
                        }
                        let Some(i0) = prev(line as usize, x) else {
                            continue;
                        };
                        if i0 as f64 + 1.0 + need0 + EPS <= lim {
                            continue;
                        }
                        let need = (cu * cu - g * g).sqrt();
                        lim = lim.max(i0 as f64 + 1.0 + need + EPS);
                    }
                }
            }
            if let Some(m) = memo
                && ia <= ib
            {
                *m = Some(SideMemo {
                    cu,
                    lines: [ia, ib],
                    nearest,
                });
            }
        }
        if forward { lim.max(l1) } else { lim.min(l0) }
    }

    /// The farthest position (µm) side `side` of box `b` can move outward while the box keeps
    /// clearance ≥ `c_um` from every obstacle and stays inside the map. `b` itself must already
    /// keep that clearance. The answer is exact (rounded corners of the clearance region
    /// included) and never inside `b`.
    pub fn side_limit(&self, b: &SafeBox, side: Side, c_um: f64) -> f64 {
        self.side_limit_with(b, side, c_um, None)
    }

    /// [`Self::side_limit`] for a box being grown (see [`GrowthMemo`]; one memo per box, used
    /// for every limit of it): the same value, with less searching.
    pub fn side_limit_growing(
        &self,
        b: &SafeBox,
        side: Side,
        c_um: f64,
        memo: &mut GrowthMemo,
    ) -> f64 {
        let si = match side {
            Side::Right => 0,
            Side::Top => 1,
            Side::Left => 2,
            Side::Bottom => 3,
        };
        self.side_limit_with(b, side, c_um, Some(&mut memo.sides[si]))
    }

    /// True when side `side` of `b` can certainly move to `target_um`: then
    /// [`Self::side_limit`] is ≥ `target_um` (`Right`, `Top`) or ≤ it (`Left`, `Bottom`).
    /// Decided by one summed-area-table test: no blocked cell on any line within `c_um` across
    /// lies near enough to pull the limit short of the target, even with the full clearance
    /// along (the target is widened by 1e-12 relative so that the conversion to µm cannot
    /// round across it). `false` means "not known": compute the limit. Always `false` with
    /// shapes.
    pub fn side_reaches(&self, b: &SafeBox, side: Side, c_um: f64, target_um: f64) -> bool {
        const EPS: f64 = GRID_EPS;
        if !self.shapes.is_empty() {
            return false;
        }
        let s = self.s;
        let cu = c_um / s;
        let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
        let (across, along, n, forward, rows) = match side {
            Side::Right => ([w0, w1], [u0, u1], [self.h, self.w], true, true),
            Side::Left => ([w0, w1], [u0, u1], [self.h, self.w], false, true),
            Side::Top => ([u0, u1], [w0, w1], [self.w, self.h], true, false),
            Side::Bottom => ([u0, u1], [w0, w1], [self.w, self.h], false, false),
        };
        let t = target_um / s;
        let m = 1e-12 * t.abs().max(1.0);
        if !(t.is_finite() && cu.is_finite() && cu >= 0.0) {
            return false;
        }
        let lo = floor_i64(across[0] - cu).max(0);
        let hi = floor_i64(across[1] + cu).min(n[0] as i64 - 1);
        let g0 = 0.0f64;
        let need0 = (cu * cu - g0 * g0).sqrt();
        let any = |p0: i64, p1: i64| {
            lo <= hi
                && p0 <= p1
                && self.any_blocked
                && self.count.any_lines(
                    rows,
                    [lo as usize, hi as usize],
                    [p0 as usize, p1 as usize],
                )
        };
        let last = n[1] as i64 - 1;
        if forward {
            let tt = t + m;
            if tt > n[1] as f64 {
                return false;
            }
            // Cells at p ≥ x count (next(line, x)); only those with p − need0 − EPS < tt could
            // pull the limit below tt.
            let x = floor_usize0(along[1]) as i64;
            let mut p = floor_i64(tt + need0 + EPS).saturating_add(3).min(last);
            while p >= x && p as f64 - need0 - EPS >= tt {
                p -= 1;
            }
            !any(x, p)
        } else {
            let tt = t - m;
            if tt < 0.0 {
                return false;
            }
            // Cells at p ≤ x count; only those with p + 1 + need0 + EPS > tt could push the
            // limit above tt.
            let x = (ceil_i64(along[0]) - 1).min(last);
            let mut p = floor_i64(tt - need0 - EPS).saturating_sub(3).max(0);
            while p <= x && p as f64 + 1.0 + need0 + EPS <= tt {
                p += 1;
            }
            !any(p, x)
        }
    }

    fn side_limit_with(
        &self,
        b: &SafeBox,
        side: Side,
        c_um: f64,
        memo: Option<&mut Option<SideMemo>>,
    ) -> f64 {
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
                true,
                memo,
            ),
            Side::Top | Side::Bottom => self.grid_side_limit(
                [u0, u1],
                [w0, w1],
                [self.w, self.h],
                side == Side::Top,
                cu,
                |c, j| self.next_up(c, j),
                |c, j| self.prev_down(c, j),
                false,
                memo,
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
        for sh in &self.shapes {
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
