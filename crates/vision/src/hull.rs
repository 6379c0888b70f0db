//! Convex hull of a blob's pixel squares (Andrew's monotone chain) and polygon area.

use crate::components::Run;

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Convex hull of a point set, counter-clockwise in (u, v) coordinates as stored (which is
/// clockwise as seen, v pointing down), without repeated end point. Fewer than three distinct
/// points give them back.
pub fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Hull of the pixel squares of a set of runs: pixel (i, j) is the square
/// [i − ½, i + ½] × [j − ½, j + ½]. Only each run's two outer corners per edge can be hull
/// vertices.
pub fn runs_hull(runs: &[Run]) -> Vec<[f64; 2]> {
    let mut pts = Vec::with_capacity(runs.len() * 4);
    for r in runs {
        let (a, b) = (r.x0 as f64 - 0.5, r.x1 as f64 - 0.5);
        let (top, bot) = (r.y as f64 - 0.5, r.y as f64 + 0.5);
        pts.extend_from_slice(&[[a, top], [a, bot], [b, top], [b, bot]]);
    }
    convex_hull(pts)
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
