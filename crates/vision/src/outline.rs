//! A blob's outline: the outer boundary of its dark pixels as a simple polygon, concave where
//! the blob is (an L, a U of touching rectangles), the shape estimate of a non-round obstacle.
//!
//! 1. **Trace** by crack following: walk the edges of the pixel squares that separate a dark
//!    pixel of the blob from a bright one, dark on the right (clockwise as seen), from the top
//!    edge of the blob's first pixel. At a corner where the two dark pixels touch only
//!    diagonally the walk turns so that they stay joined (8-connectivity, as the components).
//!    The polygon runs through the midpoints of the walked edges: the pixel squares' outline
//!    with every corner cut by a half-pixel diagonal (what marching squares at the half level
//!    gives on the binary mask), within √2/4 px of it, and simple even where two pixels touch
//!    only at a corner (the midpoints of distinct edges never coincide). Midpoints on a
//!    straight stretch (the directions before and after them equal) are dropped.
//! 2. **Holes are filled**: only the outer boundary is traced, so a ring-shaped blob is a
//!    solid obstacle (a hole the camera sees inside an obstacle is not free space the robot
//!    could reach).
//! 3. **Simplify** by Douglas–Peucker with one tolerance per side: a traced vertex may be
//!    dropped when the segment replacing it passes outside it (the polygon grows there) by at
//!    most [`OUTLINE_TOLERANCE_PX`] (one pixel), or inside it (the polygon shrinks there) by
//!    at most [`OUTLINE_CUT_PX`] (a quarter pixel). The result thus reaches at most 1 px beyond
//!    the traced polygon and cuts into it by at most ¼ px: relative to the pixel squares'
//!    outline, at most 1 + √2/4 ≈ 1.35 px beyond it (at a concave corner) and ¼ + √2/4 ≈
//!    0.6 px inside it (at a convex corner).
//!    When the simplified polygon is not simple (a neck narrower than the tolerance may fold),
//!    both tolerances are halved, three times at most; then the traced polygon is returned.
//!
//! Vertices in (u, v) pixel coordinates, without repeated end point; clockwise as seen
//! (counter-clockwise in the world frame, whose y axis points up).

use crate::components::Run;
use helinav_core::shape::distance_point_segment;

/// How far the simplified outline may pass outside a traced vertex it drops, px of the
/// processed image (a ×k binned scan measures in its own k-times larger pixels).
pub const OUTLINE_TOLERANCE_PX: f64 = 1.0;

/// How far the simplified outline may pass inside a traced vertex it drops, px of the processed
/// image.
pub const OUTLINE_CUT_PX: f64 = 0.25;

/// Walking directions in image coordinates: +u, +v (down as seen), −u, −v. A right turn (as
/// seen) is the next one.
const DIRS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The blob's pixels, looked up in its runs row by row (no mask over its bounding box: a
/// large blob's outline costs its perimeter and its rows, not its area).
struct Rows<'a> {
    /// The runs, ordered by row, then column.
    runs: std::borrow::Cow<'a, [Run]>,
    /// First row.
    y0: i64,
    /// `start[j]..start[j + 1]`: the runs of row `y0 + j`.
    start: Vec<usize>,
}

impl<'a> Rows<'a> {
    fn of(runs: &'a [Run]) -> Rows<'a> {
        let runs = if runs.is_sorted_by_key(|r| (r.y, r.x0)) {
            std::borrow::Cow::Borrowed(runs)
        } else {
            let mut v = runs.to_vec();
            v.sort_by_key(|r| (r.y, r.x0));
            std::borrow::Cow::Owned(v)
        };
        let y0 = runs.first().map_or(0, |r| r.y as i64);
        let y1 = runs.last().map_or(0, |r| r.y as i64 + 1);
        let mut start = Vec::with_capacity((y1 - y0 + 1) as usize);
        let mut k = 0;
        for y in y0..=y1 {
            while k < runs.len() && (runs[k].y as i64) < y {
                k += 1;
            }
            start.push(k);
        }
        Rows { runs, y0, start }
    }

    /// Pixel (x, y) in full-frame coordinates is one of the blob's.
    #[inline]
    fn at(&self, x: i64, y: i64) -> bool {
        let j = y - self.y0;
        if j < 0 || j + 1 >= self.start.len() as i64 {
            return false;
        }
        let row = &self.runs[self.start[j as usize]..self.start[j as usize + 1]];
        // The first run ending after x holds x if it starts at or before it.
        let i = row.partition_point(|r| (r.x1 as i64) <= x);
        i < row.len() && row[i].x0 as i64 <= x
    }
}

/// The traced outer boundary of the pixels of `runs` (step 1 of the module documentation),
/// collinear midpoints dropped. Empty for no runs.
pub fn trace(runs: &[Run]) -> Vec<[f64; 2]> {
    let Some(first) = runs.iter().min_by_key(|r| (r.y, r.x0)) else {
        return Vec::new();
    };
    let m = Rows::of(runs);
    // Corner (a, b) is the top-left corner of pixel (a, b), at (a − ½, b − ½).
    let start = (first.x0 as i64, first.y as i64);
    let (mut a, mut b) = start;
    // The walk always reaches the start going up the first pixel's left edge, then turns
    // right: the direction before the first edge is −v.
    let (mut before, mut d) = (3usize, 0usize);
    let mut out = Vec::new();
    loop {
        let (dx, dy) = DIRS[d];
        let mid = [
            a as f64 - 0.5 + 0.5 * dx as f64,
            b as f64 - 0.5 + 0.5 * dy as f64,
        ];
        a += dx;
        b += dy;
        // The two pixels ahead of the corner, left and right of the walking direction.
        let (left, right) = match d {
            0 => ((a, b - 1), (a, b)),
            1 => ((a, b), (a - 1, b)),
            2 => ((a - 1, b), (a - 1, b - 1)),
            _ => ((a - 1, b - 1), (a, b - 1)),
        };
        let next = if m.at(left.0, left.1) {
            (d + 3) % 4
        } else if m.at(right.0, right.1) {
            d
        } else {
            (d + 1) % 4
        };
        // This edge's midpoint is a vertex unless the edges before and after it are parallel
        // (then it lies on the segment joining their midpoints).
        if before != next {
            out.push(mid);
        }
        (before, d) = (d, next);
        if (a, b) == start && d == 0 {
            break;
        }
    }
    out
}

/// Douglas–Peucker on the closed polygon `p` (interior on the side where
/// [`orient`] is positive, as [`trace`] gives it): anchored at vertex 0 and the vertex farthest
/// from it, each chain reduced to the vertices that the segment replacing them would pass
/// outside by more than `grow` or inside by more than `cut` (the one that exceeds its limit by
/// the largest factor first).
fn douglas_peucker(p: &[[f64; 2]], grow: f64, cut: f64) -> Vec<[f64; 2]> {
    let n = p.len();
    if n <= 3 {
        return p.to_vec();
    }
    let far = (1..n)
        .max_by(|&i, &j| {
            let di = (p[i][0] - p[0][0]).hypot(p[i][1] - p[0][1]);
            let dj = (p[j][0] - p[0][0]).hypot(p[j][1] - p[0][1]);
            di.total_cmp(&dj)
        })
        .expect("n > 3");
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[far] = true;
    // Chains as index ranges into the cyclic sequence (index n is vertex 0 again).
    let mut stack = vec![(0usize, far), (far, n)];
    while let Some((s, e)) = stack.pop() {
        let (a, b) = (p[s % n], p[e % n]);
        let mut worst = (1.0, None);
        for (k, &q) in p.iter().enumerate().take(e).skip(s + 1) {
            // A vertex on the interior side is one the segment passes outside of.
            let limit = if orient(a, b, q) > 0.0 { grow } else { cut };
            let excess = distance_point_segment(q, a, b) / limit;
            if excess > worst.0 {
                worst = (excess, Some(k));
            }
        }
        if let (_, Some(k)) = worst {
            keep[k] = true;
            stack.push((s, k));
            stack.push((k, e));
        }
    }
    (0..n).filter(|&k| keep[k]).map(|k| p[k]).collect()
}

/// Sign of the cross product (b − a) × (c − a): orientation of the turn a → b → c.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// `c`, known collinear with a–b, lies on the closed segment a–b.
fn on_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// The closed segments a–b and c–d share a point.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// True when the closed polygon `p` (≥ 3 vertices) is simple: no two edges meet except
/// consecutive ones at their shared vertex, and no two consecutive edges fold back over each
/// other. A sweep over the edges sorted by their smallest u.
pub fn is_simple(p: &[[f64; 2]]) -> bool {
    let n = p.len();
    if n < 3 {
        return false;
    }
    let edge = |i: usize| (p[i], p[(i + 1) % n]);
    // Consecutive edges: the far end of one must not lie on the other (a fold or a spike).
    for i in 0..n {
        let (a, b) = edge(i);
        let c = p[(i + 2) % n];
        if orient(a, b, c) == 0.0 && (on_segment(a, b, c) || on_segment(b, c, a)) {
            return false;
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    let lo = |i: usize| p[i][0].min(p[(i + 1) % n][0]);
    order.sort_by(|&i, &j| lo(i).total_cmp(&lo(j)));
    for (k, &i) in order.iter().enumerate() {
        let (a, b) = edge(i);
        let hi = a[0].max(b[0]);
        for &j in &order[k + 1..] {
            if lo(j) > hi {
                break;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                continue;
            }
            let (c, d) = edge(j);
            if segments_meet(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// The outline of the pixels of `runs` as a simple polygon (see the module documentation),
/// simplified at [`OUTLINE_TOLERANCE_PX`] and [`OUTLINE_CUT_PX`]. Empty for no runs.
pub fn runs_outline(runs: &[Run]) -> Vec<[f64; 2]> {
    let traced = trace(runs);
    let (mut grow, mut cut) = (OUTLINE_TOLERANCE_PX, OUTLINE_CUT_PX);
    for _ in 0..4 {
        let s = douglas_peucker(&traced, grow, cut);
        if is_simple(&s) {
            return s;
        }
        grow *= 0.5;
        cut *= 0.5;
    }
    traced
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::polygon_area;

    fn runs_of(rows: &[&str]) -> Vec<Run> {
        let mut out = Vec::new();
        for (y, row) in rows.iter().enumerate() {
            let b = row.as_bytes();
            let mut x = 0;
            while x < b.len() {
                if b[x] == b'#' {
                    let s = x;
                    while x < b.len() && b[x] == b'#' {
                        x += 1;
                    }
                    out.push(Run {
                        y: y as u32,
                        x0: s as u32,
                        x1: x as u32,
                    });
                } else {
                    x += 1;
                }
            }
        }
        out
    }

    /// Even–odd point-in-polygon test, written out here as the independent reference.
    fn inside(p: [f64; 2], v: &[[f64; 2]]) -> bool {
        let n = v.len();
        let mut c = false;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            if (a[1] > p[1]) != (b[1] > p[1])
                && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            {
                c = !c;
            }
        }
        c
    }

    #[test]
    fn a_single_pixel_is_the_diamond_of_its_edge_midpoints() {
        let t = trace(&runs_of(&["#"]));
        assert_eq!(t, vec![[0.0, -0.5], [0.5, 0.0], [0.0, 0.5], [-0.5, 0.0]]);
        assert_eq!(polygon_area(&t), 0.5);
        // Simplification never loses it: at 1 px the diamond would collapse to a segment.
        let s = runs_outline(&runs_of(&["#"]));
        assert_eq!(s.len(), 4);
    }

    #[test]
    fn a_rectangle_is_its_eight_cut_corners_and_simplifies_to_them() {
        // 5 × 3 pixels: squares [−½, 4.5] × [−½, 2.5], area 15, less 4 corner triangles of ⅛.
        let r = runs_of(&["#####", "#####", "#####"]);
        let t = trace(&r);
        assert_eq!(t.len(), 8);
        assert!((polygon_area(&t) - (15.0 - 0.5)).abs() < 1e-12);
        // Each cut is √2/4 from its corner: within tolerance, so 1 px keeps all of them or
        // fewer, never a polygon more than the tolerance away.
        let s = runs_outline(&r);
        assert!(s.len() >= 4 && is_simple(&s), "{s:?}");
        for c in [[-0.5, -0.5], [4.5, -0.5], [4.5, 2.5], [-0.5, 2.5]] {
            let d = (0..s.len())
                .map(|i| distance_point_segment(c, s[i], s[(i + 1) % s.len()]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 1.0 + 0.36, "corner {c:?} at {d}");
        }
    }

    #[test]
    fn a_u_keeps_its_notch_and_its_area() {
        // A U 12 wide, 10 tall, arms and base 3 thick: 3·10 + 3·10 + 6·3 = 78 pixels.
        let mut rows = vec!["###......###"; 7];
        rows.extend(["############"; 3]);
        let r = runs_of(&rows);
        let s = runs_outline(&r);
        assert!(is_simple(&s));
        // Pixel area 78, less ⅛ per convex and plus ⅛ per concave corner (6 and 2).
        let t = trace(&r);
        assert!((polygon_area(&t) - (78.0 - 6.0 / 8.0 + 2.0 / 8.0)).abs() < 1e-12);
        assert!(
            (polygon_area(&s) - 78.0).abs() < 3.0,
            "{}",
            polygon_area(&s)
        );
        // Inside the notch is outside the polygon; inside an arm is inside it.
        assert!(!inside([5.5, 3.0], &s));
        assert!(inside([1.0, 3.0], &s) && inside([10.0, 3.0], &s) && inside([5.5, 8.0], &s));
    }

    #[test]
    fn diagonal_contacts_are_joined_and_stay_simple() {
        // Two squares touching at one corner (one 8-connected blob), and a staircase.
        for rows in [
            vec!["##..", "##..", "..##", "..##"],
            vec!["#...", ".#..", "..#.", "...#"],
        ] {
            let r = runs_of(&rows);
            let t = trace(&r);
            assert!(is_simple(&t), "{rows:?}: {t:?}");
            let npx: usize = r.iter().map(|r| r.len() as usize).sum();
            // Every pixel centre is inside the traced polygon.
            for run in &r {
                for x in run.x0..run.x1 {
                    assert!(
                        inside([x as f64, run.y as f64], &t),
                        "{rows:?} ({x}, {})",
                        run.y
                    );
                }
            }
            assert!((polygon_area(&t) - npx as f64).abs() <= 0.25 * npx as f64 + 1.0);
            assert!(is_simple(&runs_outline(&r)));
        }
    }

    #[test]
    fn holes_are_filled() {
        let r = runs_of(&["#####", "#...#", "#...#", "#####"]);
        let s = runs_outline(&r);
        assert!(inside([2.0, 1.5], &s));
        assert!(
            (polygon_area(&s) - 20.0).abs() < 1.5,
            "{}",
            polygon_area(&s)
        );
    }

    #[test]
    fn simplicity_test_finds_crossings_folds_and_touches() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(is_simple(&sq));
        // Bow tie.
        assert!(!is_simple(&[
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 1.0]
        ]));
        // A spike folding back along its edge.
        assert!(!is_simple(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0]
        ]));
        // A vertex touching a non-adjacent edge.
        assert!(!is_simple(&[
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 2.0],
            [2.0, 0.0],
            [0.0, 2.0]
        ]));
    }
}
