//! Box-side limits: how far one side of a box can move outward while the box keeps its
//! clearance (exact, rounded corners of the clearance region included), with the memo that a
//! growing box carries from one limit to the next.

use super::ObstacleIndex;
use super::block_count::{first_hit, last_hit};
use super::geometry::{BOX_BOUND_MARGIN_UM, box_box_distance, box_shape_distance};
use super::{ceil_i64, floor_i64, floor_usize0};
use crate::corridor::safe_box::SafeBox;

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
pub(super) fn split_lines(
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

impl ObstacleIndex {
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
        for (sh, bb) in self.shapes.iter().zip(&self.shape_boxes) {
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
            let reach = with(lim);
            if box_box_distance(&reach, bb) > c_um + BOX_BOUND_MARGIN_UM
                || box_shape_distance(&reach, sh) >= c_um
            {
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
}
