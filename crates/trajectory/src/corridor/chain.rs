//! The two chains of boxes along the path (see [`crate::corridor`]): the maximal chain (seed,
//! grow, walk to the farthest path point inside, prune, anchor the joints) and the paper's
//! chain of capped boxes around waypoints every l/2 (eq. 4).

use super::Growth;
use crate::corridor::obstacles::point_box_distance;
use crate::corridor::safe_box::SafeBox;
use crate::error::{CorridorStall, TrajectoryError};
use crate::reference::Polyline;
use helinav_core::Vec2;

/// Boxes, the clearance each keeps (µm) and the joints' arc lengths (µm).
pub(super) struct Chain {
    pub(super) boxes: Vec<SafeBox>,
    pub(super) clearance_um: Vec<f64>,
    pub(super) joint_arclen_um: Vec<f64>,
}

/// Path points per chunk of [`DensePath`].
const CHUNK: usize = 32;

/// No cap on a box's growth.
const UNBOUNDED: SafeBox = SafeBox {
    x_min: f64::NEG_INFINITY,
    y_min: f64::NEG_INFINITY,
    x_max: f64::INFINITY,
    y_max: f64::INFINITY,
};

/// The densified path with the bounding boxes of its chunks of [`CHUNK`] points: the bounding
/// box of a run of points from those of the whole chunks it covers (min and max do not depend
/// on the order), and a backward scan for the farthest point inside a box skips what it
/// cannot contain.
pub(super) struct DensePath {
    pts: Vec<Vec2>,
    arc: Vec<f64>,
    chunks: Vec<SafeBox>,
}

fn bbox_of(pts: &[Vec2]) -> SafeBox {
    let mut b = SafeBox::point(pts[0]);
    for p in &pts[1..] {
        b.x_min = b.x_min.min(p[0]);
        b.y_min = b.y_min.min(p[1]);
        b.x_max = b.x_max.max(p[0]);
        b.y_max = b.y_max.max(p[1]);
    }
    b
}

impl DensePath {
    /// Points and their arc lengths (µm).
    pub(super) fn new(pts: Vec<Vec2>, arc: Vec<f64>) -> Self {
        let chunks = pts.chunks(CHUNK).map(bbox_of).collect();
        DensePath { pts, arc, chunks }
    }

    /// Bounding box of points `i..=j`.
    fn range_bbox(&self, i: usize, j: usize) -> SafeBox {
        let pts = &self.pts;
        let (ci, cj) = (i / CHUNK, j / CHUNK);
        if cj <= ci + 1 {
            return bbox_of(&pts[i..=j]);
        }
        let mut b = bbox_of(&pts[i..(ci + 1) * CHUNK]);
        let tail = bbox_of(&pts[cj * CHUNK..=j]);
        for cb in self.chunks[ci + 1..cj].iter().chain(std::iter::once(&tail)) {
            b.x_min = b.x_min.min(cb.x_min);
            b.y_min = b.y_min.min(cb.y_min);
            b.x_max = b.x_max.max(cb.x_max);
            b.y_max = b.y_max.max(cb.y_max);
        }
        b
    }

    /// Seed: the bounding box of the longest run of path points from `i` that keeps
    /// clearance `c`.
    fn seed(&self, g: &Growth, i: usize, c: f64) -> SafeBox {
        let n = self.pts.len();
        let clear = |j: usize| g.idx.box_is_clear(&self.range_bbox(i, j), c);
        if i + 1 >= n || !clear(i + 1) {
            return SafeBox::point(self.pts[i]);
        }
        let mut good = i + 1;
        let mut span = 2;
        while good < n - 1 {
            let j = (i + span).min(n - 1);
            if clear(j) {
                good = j;
                span *= 2;
            } else {
                // Binary search in (good, j).
                let mut bad = j;
                while bad - good > 1 {
                    let mid = (good + bad) / 2;
                    if clear(mid) {
                        good = mid;
                    } else {
                        bad = mid;
                    }
                }
                break;
            }
        }
        self.range_bbox(i, good)
    }

    /// The farthest path point from `from` on inside `b` (at least a small margin inside, so
    /// that the next box, seeded there, overlaps `b` in a set of positive area).
    fn furthest(&self, b: &SafeBox, from: usize) -> usize {
        let (pts, chunks, n) = (&self.pts, &self.chunks, self.pts.len());
        let m = (0.05f64).min(0.25 * b.width().min(b.height()));
        let last_inside = |tol: f64| -> Option<usize> {
            for ch in (from / CHUNK..chunks.len()).rev() {
                let cb = &chunks[ch];
                if cb.x_max < b.x_min - tol
                    || cb.x_min > b.x_max + tol
                    || cb.y_max < b.y_min - tol
                    || cb.y_min > b.y_max + tol
                {
                    continue;
                }
                let lo = (ch * CHUNK).max(from);
                let hi = ((ch + 1) * CHUNK).min(n);
                if let Some(j) = (lo..hi).rev().find(|&j| b.contains(pts[j], tol)) {
                    return Some(j);
                }
            }
            None
        };
        last_inside(-m).or_else(|| last_inside(0.0)).unwrap_or(from)
    }
}

/// [`crate::settings::CorridorMode::Maximal`]: the boxes walked along the path, pruned, with
/// their joints anchored on it.
pub(super) fn maximal(g: &Growth, path: &DensePath) -> Result<Chain, TrajectoryError> {
    let (raw, raw_c, reach) = walk(g, path)?;
    let kept = prune(&raw);
    let joint_arclen_um = joint_anchors(path, &raw, &reach, &kept);
    Ok(Chain {
        boxes: kept.iter().map(|&k| raw[k]).collect(),
        clearance_um: kept.iter().map(|&k| raw_c[k]).collect(),
        joint_arclen_um,
    })
}

/// The walk: a box grown from the start's seed, then from the farthest path point inside the
/// last box, until the goal is inside. Per box: the box, its clearance and the farthest path
/// point it reaches.
#[allow(clippy::type_complexity)]
fn walk(
    g: &Growth,
    path: &DensePath,
) -> Result<(Vec<SafeBox>, Vec<f64>, Vec<usize>), TrajectoryError> {
    let (pts, n) = (&path.pts, path.pts.len());
    let (c_full, c_min) = (g.c_full, g.c_min);
    let (cur, c0) = g
        .grow(path.seed(g, 0, c_full), &UNBOUNDED, false)
        .or_else(|| g.grow(path.seed(g, 0, c_min), &UNBOUNDED, true))
        .ok_or_else(|| g.blocked_at(pts[0], CorridorStall::NoBoxFurther))?;
    let mut i = path.furthest(&cur, 0);
    let mut raw = vec![cur];
    let mut raw_c = vec![c0];
    let mut reach = vec![i];
    while i < n - 1 {
        let next = next_box(g, path, i, raw.last().unwrap());
        let Some((b, c, j)) = next else {
            return Err(g.blocked_at(pts[(i + 1).min(n - 1)], CorridorStall::NoBoxFurther));
        };
        raw.push(b);
        raw_c.push(c);
        reach.push(j);
        i = j;
    }
    Ok((raw, raw_c, reach))
}

/// The box after `last`, seeded at path point `i` (full clearance, else the required one):
/// the box, its clearance and the farthest path point it reaches (beyond `i`).
fn next_box(
    g: &Growth,
    path: &DensePath,
    i: usize,
    last: &SafeBox,
) -> Option<(SafeBox, f64, usize)> {
    let (pts, arc, n) = (&path.pts, &path.arc, path.pts.len());
    for relax in [false, true] {
        let c = if relax { g.c_min } else { g.c_full };
        if let Some((b, c)) = g.grow(path.seed(g, i, c), &UNBOUNDED, relax) {
            let j = path.furthest(&b, i);
            if j > i {
                return Some((b, c, j));
            }
        }
    }
    // The path right after the seed comes closer than c to an obstacle (a grid path hugging an
    // inflated corner): seed at a later point with enough clearance whose box still meets the
    // current one.
    let window = 4.0 * (g.c_full + g.cell);
    for relax in [false, true] {
        let c = if relax { g.c_min } else { g.c_full };
        for k in i + 1..n {
            if arc[k] - arc[i] > window {
                break;
            }
            if g.idx.clearance_um(pts[k], g.probe) < c {
                continue;
            }
            if let Some((b, c)) = g.grow(path.seed(g, k, c), &UNBOUNDED, relax) {
                let j = path.furthest(&b, k);
                if b.intersection(last).is_some() && j > i {
                    return Some((b, c, j));
                }
            }
        }
    }
    None
}

/// Prune: from box a jump to the farthest later box it overlaps by ≥ 1 µm in both axes (the
/// boxes between are redundant); consecutive boxes are always allowed. The kept indices.
fn prune(raw: &[SafeBox]) -> Vec<usize> {
    let mut kept = vec![0usize];
    let mut a = 0;
    while a + 1 < raw.len() {
        let mut b = a + 1;
        for cand in (a + 2..raw.len()).rev() {
            if raw[a]
                .intersection(&raw[cand])
                .is_some_and(|x| x.width() >= 1.0 && x.height() >= 1.0)
            {
                b = cand;
                break;
            }
        }
        kept.push(b);
        a = b;
    }
    kept
}

/// Joint anchors: the path point nearest to (ideally inside) each overlap of consecutive kept
/// boxes, in order; their arc lengths.
fn joint_anchors(path: &DensePath, raw: &[SafeBox], reach: &[usize], kept: &[usize]) -> Vec<f64> {
    let (pts, arc) = (&path.pts, &path.arc);
    let mut joints = Vec::with_capacity(kept.len().saturating_sub(1));
    let mut from = 0usize;
    for w in kept.windows(2) {
        let x = raw[w[0]].intersection(&raw[w[1]]).unwrap();
        let to = reach[w[1]].max(from);
        let mut best = (f64::INFINITY, from);
        let mut zero_run: Option<(usize, usize)> = None;
        for idx in from..=to {
            // hypot(dx, dy) ≥ max(|dx|, |dy|): the distance is only computed where it could be
            // 0 or below the best so far.
            let p = pts[idx];
            let dx = (x.x_min - p[0]).max(p[0] - x.x_max).max(0.0);
            let dy = (x.y_min - p[1]).max(p[1] - x.y_max).max(0.0);
            let d = if dx == 0.0 && dy == 0.0 {
                0.0
            } else if dx.max(dy) >= best.0 {
                continue;
            } else {
                point_box_distance(p, &x)
            };
            if d == 0.0 {
                zero_run = match zero_run {
                    None => Some((idx, idx)),
                    Some((lo, hi)) if hi + 1 == idx => Some((lo, idx)),
                    keep => keep,
                };
            }
            if d < best.0 {
                best = (d, idx);
            }
        }
        let idx = zero_run.map_or(best.1, |(lo, hi)| (lo + hi) / 2);
        joints.push(arc[idx]);
        from = idx;
    }
    joints
}

/// [`crate::settings::CorridorMode::Paper`] (eq. 4): waypoints every l/2 along the path (l the
/// robot length, µm), each the seed of a box whose sides extend at most 3/4·l from it.
pub(super) fn paper(g: &Growth, poly: &Polyline, l: f64) -> Result<Chain, TrajectoryError> {
    let (mut boxes, mut clear, mut joints) = (Vec::new(), Vec::new(), Vec::new());
    let cap = 0.75 * l;
    let total = poly.length();
    let k = ((total / (0.5 * l)).ceil() as usize).max(1);
    let seeds: Vec<(Vec2, f64)> = (0..=k)
        .map(|i| {
            let s = total * i as f64 / k as f64;
            (poly.point_at(s), s)
        })
        .collect();
    let mut prev_s = 0.0;
    for &(p, s) in &seeds {
        let capb = SafeBox {
            x_min: p[0] - cap,
            y_min: p[1] - cap,
            x_max: p[0] + cap,
            y_max: p[1] + cap,
        };
        let (b, c) = g
            .grow(SafeBox::point(p), &capb, false)
            .or_else(|| g.grow(SafeBox::point(p), &capb, true))
            .ok_or_else(|| g.blocked_at(p, CorridorStall::NoBoxFurther))?;
        if let Some(last) = boxes.last() {
            if b.intersection(last).is_none() {
                return Err(g.blocked_at(p, CorridorStall::NoOverlap));
            }
            joints.push(0.5 * (prev_s + s));
        }
        boxes.push(b);
        clear.push(c);
        prev_s = s;
    }
    Ok(Chain {
        boxes,
        clearance_um: clear,
        joint_arclen_um: joints,
    })
}
