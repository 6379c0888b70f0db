//! Safe corridors: a chain of axis-aligned boxes covering the global path (Section III-A-2).
//!
//! Every box keeps a clearance c from the *true* obstacle geometry (blocked cells of the
//! un-inflated grid as squares, and the shapes), exact in continuous coordinates
//! ([`ObstacleIndex::side_limit`]): a robot centre anywhere in the box is at least c from every
//! obstacle, whatever the cell size. c is the inflation radius, lowered by at most the stated
//! tolerance only where the start, the goal or the (grid-discretised) path come closer. A box
//! that keeps clearance ≥ the inflation radius is free on any inflated grid built from the same
//! obstacles by that radius.
//!
//! Two sizing rules:
//! - [`CorridorMode::Maximal`] (default): from a seed, grow all four sides in rounds of one
//!   growth step until each is blocked (Btraj's cube inflation, in continuous coordinates). The
//!   next box is seeded at the farthest path point inside the current one, so consecutive boxes
//!   always share that point; it is grown and the walk continues from the farthest path point
//!   it contains.
//! - [`CorridorMode::Paper`] (eq. 4): waypoints sampled every l/2 along the path, each the seed
//!   of a box whose sides extend at most 3/4·l from it (sides ≤ 3/2·l; ≥ 3/4·l where the free
//!   space allows).
//!
//! Why maximal is the default: larger boxes give the optimiser room to round corners (shorter,
//! smoother, faster trajectories), need far fewer segments (a smaller QP), and do not fail in
//! passages narrower than 3/4·l, where the paper's lower bound cannot be met.

pub mod grow;
pub mod obstacles;
pub mod safe_box;

pub use grow::grow_box;

use crate::corridor::obstacles::ObstacleIndex;
use crate::corridor::safe_box::SafeBox;
use crate::error::TrajectoryError;
use crate::reference::Polyline;
use crate::settings::{CorridorMode, TrajectorySettings};
use helinav_core::Vec2;

/// The corridor chain and how it maps onto the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Corridor {
    /// The boxes, one per trajectory segment, in path order; consecutive boxes intersect.
    pub boxes: Vec<SafeBox>,
    /// The clearance each box keeps from the true obstacles, µm.
    pub clearance_um: Vec<f64>,
    /// Arc length along the path assigned to each joint between boxes k and k+1, µm
    /// (increasing; `boxes.len() − 1` entries). Used for time allocation and f_d.
    pub joint_arclen_um: Vec<f64>,
    /// The path the corridor covers.
    pub path: Polyline,
}

/// Densified path: points at most `step` apart, with their arc lengths.
fn densify(path: &Polyline, step: f64) -> (Vec<Vec2>, Vec<f64>) {
    if path.points.len() == 1 {
        return (vec![path.points[0]], vec![0.0]);
    }
    let count = |e: usize| (((path.cum[e + 1] - path.cum[e]) / step).ceil() as usize).max(1);
    let total = (0..path.points.len() - 1).map(count).sum::<usize>() + 1;
    let mut pts = Vec::with_capacity(total);
    let mut arc = Vec::with_capacity(total);
    for e in 0..path.points.len() - 1 {
        let (a, b) = (path.points[e], path.points[e + 1]);
        let len = path.cum[e + 1] - path.cum[e];
        let n = count(e);
        for i in 0..n {
            let f = i as f64 / n as f64;
            pts.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
            arc.push(path.cum[e] + f * len);
        }
    }
    pts.push(*path.points.last().unwrap());
    arc.push(path.length());
    (pts, arc)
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

/// Builds the corridor along `path` (world µm, start first, goal last).
pub fn build_corridor(
    idx: &ObstacleIndex,
    path: &[Vec2],
    settings: &TrajectorySettings,
) -> Result<Corridor, TrajectoryError> {
    let poly = Polyline::new(path);
    if poly.points.is_empty() {
        return Err(TrajectoryError::BadInput("empty path".into()));
    }
    if poly
        .points
        .iter()
        .any(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(TrajectoryError::BadInput(
            "path has a non-finite point".into(),
        ));
    }
    let c_full = settings.inflation_radius_um;
    let c_min = settings.required_clearance_um();
    let cell = idx.cell_um();
    let step = if settings.growth_step_um > 0.0 {
        settings.growth_step_um
    } else {
        cell.max(settings.robot_length_um / 4.0)
    };
    let probe = c_full + cell;
    // Endpoints must keep the required clearance.
    for (what, p) in [
        ("start", poly.points[0]),
        ("goal", *poly.points.last().unwrap()),
    ] {
        let b = idx.bounds();
        if !b.contains(p, 0.0) {
            return Err(TrajectoryError::OutsideMap {
                what,
                point: p,
                width_um: b.x_max,
                height_um: b.y_max,
            });
        }
        let cl = idx.clearance_um(p, probe);
        if cl < c_min {
            return Err(TrajectoryError::TooClose {
                what,
                point: p,
                clearance_um: cl,
                required_um: c_min,
            });
        }
    }
    // A box seeded at p keeping the full clearance, or (relaxed) the required one.
    let unbounded = SafeBox {
        x_min: f64::NEG_INFINITY,
        y_min: f64::NEG_INFINITY,
        x_max: f64::INFINITY,
        y_max: f64::INFINITY,
    };
    let grow = |init: SafeBox, cap: &SafeBox, relax: bool| -> Option<(SafeBox, f64)> {
        let c = if relax { c_min } else { c_full };
        grow_box(idx, init, c, step, cap).map(|b| (b, c))
    };
    let blocked_at = |p: Vec2| TrajectoryError::CorridorBlocked {
        at: p,
        clearance_um: idx.clearance_um(p, probe),
        required_um: c_min,
    };
    let spacing = (cell.min(c_full.max(cell * 0.5)) * 0.5).clamp(0.25, 10.0);
    let (pts, arc) = densify(&poly, spacing);
    let n = pts.len();
    let mut boxes = Vec::new();
    let mut clear = Vec::new();
    let mut joints = Vec::new();
    match settings.corridor {
        CorridorMode::Maximal => {
            // Bounding boxes of chunks of the path: the bounding box of a run of points from
            // those of the whole chunks it covers (min and max do not depend on the order), and
            // a backward scan for the farthest point inside a box skips what it cannot contain.
            const CHUNK: usize = 32;
            let chunks: Vec<SafeBox> = pts.chunks(CHUNK).map(bbox_of).collect();
            let range_bbox = |i: usize, j: usize| -> SafeBox {
                let (ci, cj) = (i / CHUNK, j / CHUNK);
                if cj <= ci + 1 {
                    return bbox_of(&pts[i..=j]);
                }
                let mut b = bbox_of(&pts[i..(ci + 1) * CHUNK]);
                let tail = bbox_of(&pts[cj * CHUNK..=j]);
                for cb in chunks[ci + 1..cj].iter().chain(std::iter::once(&tail)) {
                    b.x_min = b.x_min.min(cb.x_min);
                    b.y_min = b.y_min.min(cb.y_min);
                    b.x_max = b.x_max.max(cb.x_max);
                    b.y_max = b.y_max.max(cb.y_max);
                }
                b
            };
            // Seed: the bounding box of the longest run of path points from `i` that is clear.
            let seed = |i: usize, c: f64| -> SafeBox {
                let clear = |j: usize| idx.box_is_clear(&range_bbox(i, j), c);
                if i + 1 >= n || !clear(i + 1) {
                    return SafeBox::point(pts[i]);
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
                range_bbox(i, good)
            };
            let (cur, c0) = grow(seed(0, c_full), &unbounded, false)
                .or_else(|| grow(seed(0, c_min), &unbounded, true))
                .ok_or_else(|| blocked_at(pts[0]))?;
            // The farthest path point inside `b` (at least a small margin inside, so that the
            // next box, seeded there, overlaps `b` in a set of positive area).
            let furthest = |b: &SafeBox, from: usize| -> usize {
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
            };
            let mut i = furthest(&cur, 0);
            let mut raw = vec![cur];
            let mut raw_c = vec![c0];
            let mut reach = vec![i];
            while i < n - 1 {
                let mut next = None;
                for relax in [false, true] {
                    let c = if relax { c_min } else { c_full };
                    if let Some((b, c)) = grow(seed(i, c), &unbounded, relax) {
                        let j = furthest(&b, i);
                        if j > i {
                            next = Some((b, c, j));
                            break;
                        }
                    }
                }
                if next.is_none() {
                    // The path right after the seed comes closer than c to an obstacle (a grid
                    // path hugging an inflated corner): seed at a later point with enough
                    // clearance whose box still meets the current one.
                    let window = 4.0 * (c_full + cell);
                    'outer: for relax in [false, true] {
                        let c = if relax { c_min } else { c_full };
                        for k in i + 1..n {
                            if arc[k] - arc[i] > window {
                                break;
                            }
                            if idx.clearance_um(pts[k], probe) < c {
                                continue;
                            }
                            if let Some((b, c)) = grow(seed(k, c), &unbounded, relax) {
                                let j = furthest(&b, k);
                                if b.intersection(raw.last().unwrap()).is_some() && j > i {
                                    next = Some((b, c, j));
                                    break 'outer;
                                }
                            }
                        }
                    }
                }
                let Some((b, c, j)) = next else {
                    return Err(blocked_at(pts[(i + 1).min(n - 1)]));
                };
                raw.push(b);
                raw_c.push(c);
                reach.push(j);
                i = j;
            }
            // Prune: from box a jump to the farthest later box it overlaps by ≥ 1 µm in both
            // axes (the boxes between are redundant); consecutive boxes are always allowed.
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
            // Joint anchors: the path point nearest to (ideally inside) each overlap, in order.
            let mut from = 0usize;
            for w in kept.windows(2) {
                let x = raw[w[0]].intersection(&raw[w[1]]).unwrap();
                let to = reach[w[1]].max(from);
                let mut best = (f64::INFINITY, from);
                let mut zero_run: Option<(usize, usize)> = None;
                for idx in from..=to {
                    // hypot(dx, dy) ≥ max(|dx|, |dy|): the distance is only computed where it
                    // could be 0 or below the best so far.
                    let p = pts[idx];
                    let dx = (x.x_min - p[0]).max(p[0] - x.x_max).max(0.0);
                    let dy = (x.y_min - p[1]).max(p[1] - x.y_max).max(0.0);
                    let d = if dx == 0.0 && dy == 0.0 {
                        0.0
                    } else if dx.max(dy) >= best.0 {
                        continue;
                    } else {
                        crate::corridor::obstacles::point_box_distance(p, &x)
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
            for k in kept {
                boxes.push(raw[k]);
                clear.push(raw_c[k]);
            }
        }
        CorridorMode::Paper => {
            let l = settings.robot_length_um;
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
                let (b, c) = grow(SafeBox::point(p), &capb, false)
                    .or_else(|| grow(SafeBox::point(p), &capb, true))
                    .ok_or_else(|| blocked_at(p))?;
                if let Some(last) = boxes.last() {
                    if b.intersection(last).is_none() {
                        return Err(blocked_at(p));
                    }
                    joints.push(0.5 * (prev_s + s));
                }
                boxes.push(b);
                clear.push(c);
                prev_s = s;
            }
        }
    }
    Ok(Corridor {
        boxes,
        clearance_um: clear,
        joint_arclen_um: joints,
        path: poly,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid_view::CellGrid;

    #[test]
    fn maximal_boxes_reach_obstacles_exactly_and_chain() {
        // A wall with a gap: 40 × 20 cells of 5 µm.
        let mut rows = vec![String::from("........................................"); 20];
        for (r, row) in rows.iter_mut().enumerate() {
            if !(7..=12).contains(&r) {
                row.replace_range(20..21, "#");
            }
        }
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        let g = CellGrid::from_rows(&refs, 5.0);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let s = TrajectorySettings {
            inflation_radius_um: 6.0,
            clearance_tolerance_um: 0.5,
            robot_length_um: 10.0,
            ..Default::default()
        };
        let path = [[20.0, 20.0], [100.0, 50.0], [180.0, 80.0]];
        let cor = build_corridor(&idx, &path, &s).unwrap();
        assert!(cor.boxes.len() >= 2);
        assert_eq!(cor.joint_arclen_um.len(), cor.boxes.len() - 1);
        for (k, b) in cor.boxes.iter().enumerate() {
            assert!(idx.box_is_clear(b, 6.0 - 1e-6), "box {k} {b:?}");
            if k > 0 {
                assert!(b.intersection(&cor.boxes[k - 1]).is_some());
            }
        }
        assert!(cor.boxes[0].contains(path[0], 0.0));
        assert!(cor.boxes.last().unwrap().contains(path[2], 0.0));
        // The first box spans the left room up to 6 µm before the wall at x = 100.
        assert!(
            (cor.boxes[0].x_max - 94.0).abs() < 1e-6,
            "{:?}",
            cor.boxes[0]
        );
    }
}
