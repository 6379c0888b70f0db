//! Convex hull of a blob's pixel squares (imageproc's `convex_hull`) and polygon area.

use crate::components::Run;
use imageproc::point::Point;

/// Hull of the pixel squares of a set of runs: pixel (i, j) is the square
/// [i − ½, i + ½] × [j − ½, j + ½]. Only each run's two outer corners per edge can be hull
/// vertices; they are doubled to integers for imageproc's exact integer hull and halved back.
/// Vertices in (u, v) pixel coordinates, without repeated end point.
pub fn runs_hull(runs: &[Run]) -> Vec<[f64; 2]> {
    let mut pts = Vec::with_capacity(runs.len() * 4);
    for r in runs {
        let (a, b) = (2 * r.x0 as i64 - 1, 2 * r.x1 as i64 - 1);
        let (top, bot) = (2 * r.y as i64 - 1, 2 * r.y as i64 + 1);
        pts.extend_from_slice(&[
            Point::new(a, top),
            Point::new(a, bot),
            Point::new(b, top),
            Point::new(b, bot),
        ]);
    }
    imageproc::geometry::convex_hull(pts)
        .iter()
        .map(|p| [p.x as f64 / 2.0, p.y as f64 / 2.0])
        .collect()
}

/// Area of a simple polygon (shoelace), always ≥ 0.
pub fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        s += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * s.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_an_l_is_its_pentagon() {
        // An L: a 3×1 bar over a 1×2 stem.
        let runs = [
            Run { y: 0, x0: 0, x1: 3 },
            Run { y: 1, x0: 0, x1: 1 },
            Run { y: 2, x0: 0, x1: 1 },
        ];
        let h = runs_hull(&runs);
        assert_eq!(h.len(), 5);
        // Hull: (−½,−½), (2.5,−½), (2.5,½), (½,2.5), (−½,2.5): the 3×3 square less a triangle.
        let a = polygon_area(&h);
        assert!((a - (9.0 - 2.0)).abs() < 1e-12, "{a} {h:?}");
    }
}
