//! Growing one safe box: every side pushed outward, in balanced rounds, to its exact limit
//! ([`ObstacleIndex::side_limit`]) while the box keeps its clearance (Section III-A-2, eq. 4;
//! see [`crate::corridor`] for the two sizing rules that call it).

use crate::corridor::obstacles::{GrowthMemo, ObstacleIndex, Side};
use crate::corridor::safe_box::SafeBox;

/// Grows `init` (which must keep clearance `c`) in rounds of `step` per side until every side
/// is blocked or reaches `cap`. `None` when `init` itself is closer than `c` to an obstacle or
/// leaves the map.
pub fn grow_box(
    idx: &ObstacleIndex,
    init: SafeBox,
    c: f64,
    step: f64,
    cap: &SafeBox,
) -> Option<SafeBox> {
    let map = idx.bounds();
    let inside =
        map.contains([init.x_min, init.y_min], 0.0) && map.contains([init.x_max, init.y_max], 0.0);
    if !inside || !idx.box_is_clear(&init, c) {
        return None;
    }
    // Balanced growth: every side advances by the current step while it can; a side that
    // cannot advance a whole step waits, and when no side can, the step halves. A side is thus
    // never pinned at its limit early, where its corner would block the neighbouring sides.
    // While every side that has not yet waited advances, the step doubles (up to 16 steps):
    // open space and long corridors are crossed in few rounds (a side that waited keeps
    // waiting until the halving phase, as before).
    let mut b = init;
    let sides = [Side::Right, Side::Top, Side::Left, Side::Bottom];
    let mut st = step;
    // Halving stops at step/16: the final push below takes every side to its exact limit.
    let eps = (step / 16.0).max(1e-3);
    // A side's limit on the grid depends only on the box's extent across it (while the box
    // stays clear, no blocked cell lies between the side and its limit), so it is cached per
    // perpendicular extent. Not with shapes: their limit is bisected from the current side.
    let cacheable = idx.shapes().is_empty();
    let mut cache: [Option<(f64, f64, f64)>; 4] = [None; 4];
    let mut memo = GrowthMemo::default();
    // The limit, from the cache when it holds one for this extent; otherwise computed when
    // `compute` (else `None`).
    let mut limit = |b: &SafeBox, si: usize, side: Side, compute: bool| -> Option<f64> {
        let perp = match side {
            Side::Right | Side::Left => (b.y_min, b.y_max),
            Side::Top | Side::Bottom => (b.x_min, b.x_max),
        };
        if cacheable
            && let Some((lo, hi, lim)) = cache[si]
            && lo == perp.0
            && hi == perp.1
        {
            return Some(lim);
        }
        if !compute {
            return None;
        }
        let lim = idx.side_limit_growing(b, side, c, &mut memo);
        cache[si] = Some((perp.0, perp.1, lim));
        Some(lim)
    };
    // On the grid a side's limit never loosens while the box grows (more lines across it,
    // each nearer), so the last one computed bounds it: a side whose bound already falls short
    // of its target cannot advance, and its limit need not be recomputed (not with shapes,
    // whose bisected limit is not exactly monotone).
    let mut known = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut halving = false;
    let mut blocked = [false; 4];
    loop {
        let mut moved = false;
        let mut all_moved = true;
        for (si, &side) in sides.iter().enumerate() {
            let (cur, bound, up) = match side {
                Side::Right => (b.x_max, cap.x_max, true),
                Side::Top => (b.y_max, cap.y_max, true),
                Side::Left => (b.x_min, cap.x_min, false),
                Side::Bottom => (b.y_min, cap.y_min, false),
            };
            let target = if up {
                (cur + st).min(bound.max(cur))
            } else {
                (cur - st).max(bound.min(cur))
            };
            let beyond = |lim: f64| if up { lim >= target } else { lim <= target };
            let advances = if up { target > cur } else { target < cur };
            // A side whose target is certainly within its limit (one table test) advances
            // without computing the limit; one whose known limit falls short stays.
            let this = advances
                && (!cacheable || beyond(known[si]))
                && match limit(&b, si, side, false) {
                    Some(lim) => {
                        known[si] = lim;
                        beyond(lim)
                    }
                    None => {
                        idx.side_reaches(&b, side, c, target) || {
                            let lim = limit(&b, si, side, true).expect("computed");
                            known[si] = lim;
                            beyond(lim)
                        }
                    }
                };
            if this {
                match side {
                    Side::Right => b.x_max = target,
                    Side::Top => b.y_max = target,
                    Side::Left => b.x_min = target,
                    Side::Bottom => b.y_min = target,
                }
            }
            moved |= this;
            if !this {
                blocked[si] = true;
            }
            all_moved &= this || blocked[si];
        }
        if !moved {
            if st <= eps {
                break;
            }
            st *= 0.5;
            halving = true;
        } else if !halving && all_moved {
            st = (st * 2.0).min(16.0 * step);
        }
    }
    // Finally push every side to its exact limit (each is within `eps` of it).
    for (si, &side) in sides.iter().enumerate() {
        let lim = limit(&b, si, side, true).expect("computed");
        match side {
            Side::Right => b.x_max = lim.min(cap.x_max.max(b.x_max)),
            Side::Top => b.y_max = lim.min(cap.y_max.max(b.y_max)),
            Side::Left => b.x_min = lim.max(cap.x_min.min(b.x_min)),
            Side::Bottom => b.y_min = lim.max(cap.y_min.min(b.y_min)),
        }
    }
    Some(b)
}
