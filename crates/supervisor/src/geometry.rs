//! The metrics' own path geometry (independent of the controllers' `ReferencePath`, so that a
//! bug in a controller's projection cannot hide in its own score).
//!
//! E_d (eq. 2): signed distance from a point to the path, positive when the point is left of
//! the path direction (docs/design.md §2). The projection runs on a polyline with monotone progress:
//! the current segment never moves backwards, and each query searches forward only within a
//! bounded arc-length window, so a path that comes back near itself is not confused with its
//! later part.

use helinav_core::Vec2;

/// A polyline with cumulative arc length, µm.
#[derive(Debug, Clone)]
pub struct PathGeometry {
    points: Vec<Vec2>,
    /// Arc length at each point, µm.
    s: Vec<f64>,
}

/// Where a point projects on the metrics' path (clamped to its segments, unlike the
/// controllers' `helinav_control::Projection`, which extends the end segments).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricProjection {
    /// Segment index (segment i joins point i and i+1).
    pub segment: usize,
    /// Arc length of the projection, µm.
    pub s_um: f64,
    /// The projected point, µm.
    pub point: Vec2,
    /// Signed cross-track error E_d (eq. 2), µm: positive left of the path direction.
    pub e_d_um: f64,
    /// Path direction γ at the projection, rad.
    pub gamma_rad: f64,
}

impl PathGeometry {
    /// A path through `points` (≥ 2 points, consecutive points distinct).
    pub fn new(points: Vec<Vec2>) -> Option<Self> {
        if points.len() < 2 {
            return None;
        }
        let mut s = Vec::with_capacity(points.len());
        s.push(0.0);
        for i in 1..points.len() {
            let d = (points[i][0] - points[i - 1][0]).hypot(points[i][1] - points[i - 1][1]);
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            s.push(s[i - 1] + d);
        }
        Some(PathGeometry { points, s })
    }

    /// The points, µm.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Total length, µm.
    pub fn length_um(&self) -> f64 {
        *self.s.last().unwrap_or(&0.0)
    }

    /// The last point, µm.
    pub fn end(&self) -> Vec2 {
        *self.points.last().expect("at least two points")
    }

    fn project_on(&self, i: usize, p: Vec2) -> (f64, MetricProjection) {
        let a = self.points[i];
        let b = self.points[i + 1];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = self.s[i + 1] - self.s[i];
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (len * len)).clamp(0.0, 1.0);
        let q = [a[0] + t * dx, a[1] + t * dy];
        let dist = (p[0] - q[0]).hypot(p[1] - q[1]);
        // Sign: cross(direction, p − a) > 0 → left.
        let cross = dx * (p[1] - a[1]) - dy * (p[0] - a[0]);
        let e_d = if cross >= 0.0 { dist } else { -dist };
        (
            dist,
            MetricProjection {
                segment: i,
                s_um: self.s[i] + t * len,
                point: q,
                e_d_um: e_d,
                gamma_rad: dy.atan2(dx),
            },
        )
    }

    /// Projects `p` with monotone progress from segment `from_segment`, searching forward over
    /// at most `window_um` of arc length beyond the current segment's end. O(window) per call.
    pub fn project(&self, p: Vec2, from_segment: usize, window_um: f64) -> MetricProjection {
        let start = from_segment.min(self.points.len() - 2);
        let mut best = self.project_on(start, p);
        let limit = self.s[start + 1] + window_um;
        let mut i = start + 1;
        while i + 1 < self.points.len() && self.s[i] <= limit {
            let c = self.project_on(i, p);
            if c.0 < best.0 - 1e-12 {
                best = c;
            }
            i += 1;
        }
        best.1
    }
}

/// Course-angle error E_θ (eq. 3 with the true course, docs/physics.md "Metrics use ground truth"):
/// the signed angle from the path direction `gamma_rad` to the velocity `course_um_s`, rad in
/// (−π, π]. `None` when the robot does not move (the angle is undefined).
pub fn course_error_rad(gamma_rad: f64, course_um_s: Vec2) -> Option<f64> {
    let speed = course_um_s[0].hypot(course_um_s[1]);
    if speed.is_nan() || speed <= 1e-9 {
        return None;
    }
    Some(helinav_core::wrap_angle(
        course_um_s[1].atan2(course_um_s[0]) - gamma_rad,
    ))
}

/// Mean path direction between two projections, rad: the direction of the chord from `from`
/// to `to` (∫ t̂ ds over the arc between them, normalised), `None` when they coincide.
///
/// The true course is a velocity averaged over one field rotation, i.e. the chord of the
/// robot's positions across that window; the path direction it is compared with must be
/// averaged over the same stretch of path, or a curved path adds a lag bias of ≈ κ·v·T/2
/// (κ the curvature, T the window) to E_θ that no controller can remove.
pub fn chord_direction_rad(from: &MetricProjection, to: &MetricProjection) -> Option<f64> {
    let (dx, dy) = (to.point[0] - from.point[0], to.point[1] - from.point[1]);
    if dx.hypot(dy) <= 1e-9 {
        return None;
    }
    Some(dy.atan2(dx))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn signed_error_on_a_straight_path_by_hand() {
        let g = PathGeometry::new(vec![[0.0, 0.0], [100.0, 0.0]]).unwrap();
        let p = g.project([30.0, 7.0], 0, 100.0);
        assert_eq!(p.e_d_um, 7.0);
        assert_eq!(p.s_um, 30.0);
        assert_eq!(p.gamma_rad, 0.0);
        let p = g.project([30.0, -4.0], 0, 100.0);
        assert_eq!(p.e_d_um, -4.0);
        // The same path driven the other way flips the sign.
        let g = PathGeometry::new(vec![[100.0, 0.0], [0.0, 0.0]]).unwrap();
        assert_eq!(g.project([30.0, 7.0], 0, 100.0).e_d_um, -7.0);
        assert!((g.project([30.0, 7.0], 0, 100.0).gamma_rad - PI).abs() < 1e-12);
    }

    #[test]
    fn corner_and_progress() {
        // An L: east then north. A point inside the corner at (90, 5) is 5 from the first leg
        // and 10 from the second.
        let g = PathGeometry::new(vec![[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]]).unwrap();
        let p = g.project([90.0, 5.0], 0, 500.0);
        assert_eq!(p.segment, 0);
        assert!((p.e_d_um - 5.0).abs() < 1e-12);
        // (95, 50): 5 left of... no: the north leg runs up x = 100; (95, 50) is left of it.
        let p = g.project([95.0, 50.0], 0, 500.0);
        assert_eq!(p.segment, 1);
        assert!((p.e_d_um - 5.0).abs() < 1e-12);
        assert!((p.gamma_rad - FRAC_PI_2).abs() < 1e-12);
        assert!((p.s_um - 150.0).abs() < 1e-12);
        // Progress never runs backwards: from segment 1, a point near the first leg still
        // projects on segment 1.
        let back = g.project([20.0, 1.0], 1, 500.0);
        assert_eq!(back.segment, 1);
    }

    #[test]
    fn window_bounds_the_search() {
        // A hairpin: out along y = 0 and back along y = 10. From segment 0 with a 5 µm window
        // the return leg (starting 210 µm along, beyond 200 + 5) is not considered; with a
        // 50 µm window it is, and it is nearer.
        let g =
            PathGeometry::new(vec![[0.0, 0.0], [200.0, 0.0], [200.0, 10.0], [0.0, 10.0]]).unwrap();
        let p = g.project([50.0, 8.0], 0, 5.0);
        assert_eq!(p.segment, 0);
        assert!((p.e_d_um - 8.0).abs() < 1e-12);
        let p = g.project([50.0, 8.0], 0, 50.0);
        assert_eq!(p.segment, 2);
        // Heading −x along y = 10: the point (50, 8) is below, i.e. to the left.
        assert!((p.e_d_um - 2.0).abs() < 1e-12);
    }

    #[test]
    fn window_chord_removes_the_curvature_lag() {
        // A robot exactly on a circle of radius 100 µm at 20 µm/s, course averaged over one
        // rotation (T = 0.125 s at 8 Hz) and over eight (T = 1 s): the course is the chord of
        // the arc travelled, and E_θ must be 0.
        let r = 100.0;
        let pts: Vec<Vec2> = (0..=3600)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 3600.0 * 0.5;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let path = PathGeometry::new(pts).unwrap();
        let v = 20.0;
        let w = v / r;
        for (t_win, t) in [0.125, 1.0]
            .into_iter()
            .flat_map(|tw| [1.0, 3.0, 7.0].map(|t| (tw, t)))
        {
            let at = |t: f64| [r * (w * t).cos(), r * (w * t).sin()];
            let (p0, p1) = (at(t - t_win), at(t));
            let course = [(p1[0] - p0[0]) / t_win, (p1[1] - p0[1]) / t_win];
            let now = path.project(p1, 0, 1e9);
            let from = path.project(p0, 0, 1e9);
            // Against γ at the current point: the lag κ·v·T/2 (0.0125 rad for one rotation,
            // 0.1 rad for eight).
            let lagged = course_error_rad(now.gamma_rad, course).unwrap();
            assert!((lagged + w * t_win / 2.0).abs() < 1e-3, "{t_win}: {lagged}");
            let gamma_w = chord_direction_rad(&from, &now).unwrap();
            let e = course_error_rad(gamma_w, course).unwrap();
            assert!(e.abs() < 2e-5, "{t_win}: {e}"); // the polyline's own discretisation
        }
        // On a straight path the chord is the path direction.
        let line = PathGeometry::new(vec![[0.0, 0.0], [100.0, 100.0]]).unwrap();
        let a = line.project([10.0, 12.0], 0, 1e9);
        let b = line.project([14.0, 15.0], 0, 1e9);
        assert!((chord_direction_rad(&a, &b).unwrap() - FRAC_PI_4).abs() < 1e-12);
        assert_eq!(chord_direction_rad(&a, &a), None);
    }

    #[test]
    fn course_error_by_hand() {
        assert!((course_error_rad(0.0, [1.0, 1.0]).unwrap() - FRAC_PI_4).abs() < 1e-12);
        assert!((course_error_rad(FRAC_PI_2, [1.0, 0.0]).unwrap() + FRAC_PI_2).abs() < 1e-12);
        assert!(
            (course_error_rad(3.0, [-1.0, -0.1]).unwrap()
                - helinav_core::wrap_angle((-0.1f64).atan2(-1.0) - 3.0))
            .abs()
                < 1e-12
        );
        assert_eq!(course_error_rad(0.0, [0.0, 0.0]), None);
    }
}
