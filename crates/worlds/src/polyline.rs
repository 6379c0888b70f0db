//! Arc length along a polyline (the oracle's path), µm: length, the point and direction at an
//! arc length, and where the polyline first enters a shape.

use helinav_core::{Shape, Vec2};

fn dist(a: Vec2, b: Vec2) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// Total length, µm.
pub fn length_um(p: &[Vec2]) -> f64 {
    p.windows(2).map(|w| dist(w[0], w[1])).sum()
}

/// The point at arc length `s` (clamped to the ends), µm.
pub fn point_at(p: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    for w in p.windows(2) {
        let l = dist(w[0], w[1]);
        if left <= l && l > 0.0 {
            let t = left / l;
            return [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
        }
        left -= l;
    }
    p.last().copied().unwrap_or([0.0, 0.0])
}

/// The unit direction of the segment at arc length `s` ([1, 0] for a degenerate polyline).
pub fn direction_at(p: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    let mut last = [1.0, 0.0];
    for w in p.windows(2) {
        let l = dist(w[0], w[1]);
        if l > 0.0 {
            last = [(w[1][0] - w[0][0]) / l, (w[1][1] - w[0][1]) / l];
            if left <= l {
                return last;
            }
        }
        left -= l;
    }
    last
}

/// The first arc length at which the polyline is inside `shape`, searched in steps of
/// `step_um` and refined to 0.01 µm; `None` when no sample is inside.
pub fn first_entry_um(p: &[Vec2], shape: &Shape, step_um: f64) -> Option<f64> {
    let len = length_um(p);
    let n = (len / step_um).ceil() as usize;
    let inside = |s: f64| shape.signed_distance(point_at(p, s)) <= 0.0;
    let mut prev = 0.0;
    for i in 0..=n {
        let s = (i as f64 * step_um).min(len);
        if inside(s) {
            if i == 0 {
                return Some(0.0);
            }
            let (mut lo, mut hi) = (prev, s);
            while hi - lo > 0.01 {
                let mid = 0.5 * (lo + hi);
                if inside(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        prev = s;
    }
    None
}

/// Distance from `q` to the polyline, µm.
pub fn distance_to(p: &[Vec2], q: Vec2) -> f64 {
    match p {
        [] => f64::INFINITY,
        [a] => dist(*a, q),
        _ => p
            .windows(2)
            .map(|w| helinav_core::shape::distance_point_segment(q, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_length_walks_the_segments() {
        let p = [[0.0, 0.0], [100.0, 0.0], [100.0, 50.0]];
        assert_eq!(length_um(&p), 150.0);
        assert_eq!(point_at(&p, 50.0), [50.0, 0.0]);
        assert_eq!(point_at(&p, 120.0), [100.0, 20.0]);
        assert_eq!(point_at(&p, 1e9), [100.0, 50.0]);
        assert_eq!(direction_at(&p, 120.0), [0.0, 1.0]);
        let c = Shape::Circle {
            center: [100.0, 30.0],
            radius: 10.0,
        };
        let s = first_entry_um(&p, &c, 1.0).unwrap();
        assert!((s - 120.0).abs() < 0.02, "{s}");
        assert_eq!(distance_to(&p, [50.0, 10.0]), 10.0);
    }
}
