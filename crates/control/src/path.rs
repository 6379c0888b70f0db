//! The reference path: a polyline parameterised by arc length (paper Section II-B: "the desired
//! arbitrary path as a series of waypoints P_d(K)").
//!
//! A path is at least one segment long; consecutive duplicate vertices are dropped when it is
//! built. Arc length `s` (µm) runs from 0 at the first vertex to [`ReferencePath::length_um`] at
//! the last. Every query that walks along the path starts from a segment hint and walks
//! forward, so that a follower that knows where it is never scans the whole path.

use helinav_core::Vec2;
use std::f64::consts::PI;

/// Why a path could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A coordinate or parameter is NaN or infinite.
    #[error("path: non-finite value in {0}")]
    NonFinite(String),
    /// Fewer than two distinct vertices.
    #[error("path: needs at least two distinct points, got {0}")]
    TooShort(usize),
    /// A parameter is out of its range.
    #[error("path: {0}")]
    Bad(String),
}

/// Vertices closer than this are merged, µm.
const MERGE_UM: f64 = 1e-9;

/// A polyline reference path, arc-length parameterised. Lengths in µm, directions in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferencePath {
    points: Vec<Vec2>,
    /// Arc length at each vertex, µm (`cum_um[0] = 0`).
    cum_um: Vec<f64>,
    /// Direction of each segment, rad, from +x counter-clockwise.
    heading_rad: Vec<f64>,
}

impl ReferencePath {
    /// A polyline through `points` (µm, world frame). Consecutive duplicates are dropped.
    ///
    /// Errors on a non-finite coordinate or fewer than two distinct points.
    pub fn polyline(points: &[Vec2]) -> Result<Self, PathError> {
        let mut pts: Vec<Vec2> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(PathError::NonFinite(format!("point {i}: {p:?}")));
            }
            match pts.last() {
                Some(q) if dist(*q, *p) <= MERGE_UM => {}
                _ => pts.push(*p),
            }
        }
        if pts.len() < 2 {
            return Err(PathError::TooShort(pts.len()));
        }
        let mut cum_um = Vec::with_capacity(pts.len());
        let mut heading_rad = Vec::with_capacity(pts.len() - 1);
        cum_um.push(0.0);
        for w in pts.windows(2) {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            cum_um.push(cum_um.last().unwrap() + dx.hypot(dy));
            heading_rad.push(dy.atan2(dx));
        }
        Ok(ReferencePath {
            points: pts,
            cum_um,
            heading_rad,
        })
    }

    /// A sine wave from `from` to `to` (µm): the point at fraction u ∈ [0, 1] is
    /// `from + u·(to − from) + amplitude_um·sin(2π·periods·u)·n`, with n the unit normal to the
    /// left of `from → to`. Sampled densely: the chord between samples deviates from the curve
    /// by at most ≈ 0.005 µm, and no sample is more than 2 µm from the next.
    pub fn sine(from: Vec2, to: Vec2, amplitude_um: f64, periods: f64) -> Result<Self, PathError> {
        for (name, v) in [
            ("sine.from", from[0]),
            ("sine.from", from[1]),
            ("sine.to", to[0]),
            ("sine.to", to[1]),
            ("sine.amplitude_um", amplitude_um),
            ("sine.periods", periods),
        ] {
            if !v.is_finite() {
                return Err(PathError::NonFinite(name.to_string()));
            }
        }
        if periods < 0.0 {
            return Err(PathError::Bad(format!(
                "sine.periods must be >= 0, got {periods}"
            )));
        }
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        let span = dx.hypot(dy);
        if span <= MERGE_UM {
            return Err(PathError::Bad("sine: `from` and `to` coincide".into()));
        }
        let n = [-dy / span, dx / span];
        let k = 2.0 * PI * periods;
        let at = |u: f64| {
            let a = amplitude_um * (k * u).sin();
            [from[0] + u * dx + a * n[0], from[1] + u * dy + a * n[1]]
        };
        // Largest curvature ≈ A·(k/D)² (at the crests); chord sag ≈ κ·h²/8 ≤ 0.005 µm.
        let kappa = amplitude_um.abs() * (k / span).powi(2);
        let h = if kappa > 0.0 {
            (8.0 * 0.005 / kappa).sqrt().min(2.0)
        } else {
            2.0
        };
        // Arc length estimate from a fine pre-sampling.
        let pre = 4096;
        let mut len = 0.0;
        let mut prev = at(0.0);
        for i in 1..=pre {
            let p = at(i as f64 / pre as f64);
            len += dist(prev, p);
            prev = p;
        }
        let count = ((len / h).ceil() as usize).max(16);
        if count > 10_000_000 {
            return Err(PathError::Bad(format!(
                "sine: would need {count} samples (too long or too curved)"
            )));
        }
        let pts: Vec<Vec2> = (0..=count).map(|i| at(i as f64 / count as f64)).collect();
        Self::polyline(&pts)
    }

    /// Total arc length, µm.
    pub fn length_um(&self) -> f64 {
        *self.cum_um.last().unwrap()
    }

    /// The vertices, µm.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Number of segments (vertices − 1, at least 1).
    pub fn segment_count(&self) -> usize {
        self.points.len() - 1
    }

    /// Arc length at the start of segment `k`, µm.
    pub fn segment_start_um(&self, k: usize) -> f64 {
        self.cum_um[k]
    }

    /// Length of segment `k`, µm.
    pub fn segment_length_um(&self, k: usize) -> f64 {
        self.cum_um[k + 1] - self.cum_um[k]
    }

    /// Direction γ of segment `k`, rad (from +x, counter-clockwise, (−π, π]).
    pub fn segment_heading_rad(&self, k: usize) -> f64 {
        self.heading_rad[k]
    }

    /// End points (P_K, P_K+1) of segment `k`, µm.
    pub fn segment(&self, k: usize) -> (Vec2, Vec2) {
        (self.points[k], self.points[k + 1])
    }

    /// The first vertex, µm.
    pub fn start(&self) -> Vec2 {
        self.points[0]
    }

    /// The last vertex, µm.
    pub fn end(&self) -> Vec2 {
        *self.points.last().unwrap()
    }

    /// The segment containing arc length `s_um`, found by walking forward from `hint`
    /// (amortised O(1) when `s_um` moves forward by little). Arc lengths before `hint`'s start
    /// give `hint` (never walks back); beyond the end give the last segment.
    pub fn segment_at_from(&self, hint: usize, s_um: f64) -> usize {
        let last = self.segment_count() - 1;
        let mut k = hint.min(last);
        while k < last && self.cum_um[k + 1] <= s_um {
            k += 1;
        }
        k
    }

    /// The point at arc length `s_um`, walking forward from segment `hint`. Beyond the last
    /// vertex the last segment is extended in a straight line; before the start of `hint` its
    /// line is extended backwards. µm.
    pub fn point_at_from(&self, hint: usize, s_um: f64) -> (Vec2, usize) {
        let k = self.segment_at_from(hint, s_um);
        let (a, b) = self.segment(k);
        let l = self.segment_length_um(k);
        let t = (s_um - self.cum_um[k]) / l;
        ([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], k)
    }

    /// The point at arc length `s_um` (binary search; for random access), µm.
    pub fn point_at(&self, s_um: f64) -> Vec2 {
        let k = match self
            .cum_um
            .binary_search_by(|c| c.partial_cmp(&s_um).unwrap_or(std::cmp::Ordering::Less))
        {
            Ok(i) | Err(i) => i.saturating_sub(1),
        };
        self.point_at_from(k.min(self.segment_count() - 1), s_um).0
    }
}

/// Euclidean distance, µm.
pub(crate) fn dist(a: Vec2, b: Vec2) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyline_lengths_and_duplicates() {
        let p =
            ReferencePath::polyline(&[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0], [3.0, 10.0]]).unwrap();
        assert_eq!(p.segment_count(), 2);
        assert!((p.length_um() - 11.0).abs() < 1e-12);
        assert!((p.segment_heading_rad(1) - PI / 2.0).abs() < 1e-12);
        let q = p.point_at(7.0);
        assert!((q[0] - 3.0).abs() < 1e-12 && (q[1] - 6.0).abs() < 1e-12);
        let q = p.point_at(2.5);
        assert!((q[0] - 1.5).abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12);
        // Beyond the end: straight extension of the last segment.
        let q = p.point_at(13.0);
        assert!((q[0] - 3.0).abs() < 1e-12 && (q[1] - 12.0).abs() < 1e-12);
    }

    #[test]
    fn polyline_rejects_bad_input() {
        assert_eq!(
            ReferencePath::polyline(&[[1.0, 1.0], [1.0, 1.0]]),
            Err(PathError::TooShort(1))
        );
        assert!(matches!(
            ReferencePath::polyline(&[[0.0, 0.0], [f64::NAN, 1.0]]),
            Err(PathError::NonFinite(_))
        ));
        assert!(ReferencePath::sine([0.0, 0.0], [0.0, 0.0], 1.0, 1.0).is_err());
        assert!(ReferencePath::sine([0.0, 0.0], [1.0, 0.0], f64::INFINITY, 1.0).is_err());
        assert!(ReferencePath::sine([0.0, 0.0], [1.0, 0.0], 1.0, -1.0).is_err());
    }

    #[test]
    fn sine_matches_its_closed_form() {
        // Two periods over 1000 µm, amplitude 100: length from the integral of
        // sqrt(1 + (A k cos(k x))²), k = 4π/1000, by Simpson's rule on 20000 intervals.
        let (a, d, per) = (100.0, 1000.0, 2.0);
        let p = ReferencePath::sine([0.0, 0.0], [d, 0.0], a, per).unwrap();
        let k = 2.0 * PI * per / d;
        let f = |x: f64| (1.0 + (a * k * (k * x).cos()).powi(2)).sqrt();
        let n = 20000;
        let h = d / n as f64;
        let mut s = f(0.0) + f(d);
        for i in 1..n {
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
        }
        let exact = s * h / 3.0;
        assert!(
            (p.length_um() - exact).abs() < 1e-3 * exact,
            "{} vs {exact}",
            p.length_um()
        );
        // Every vertex lies on the curve y = A sin(k x).
        for q in p.points() {
            assert!((q[1] - a * (k * q[0]).sin()).abs() < 1e-9);
        }
        // Starts at `from`, ends at `to`, left normal for +x is +y (first crest positive).
        assert_eq!(p.start(), [0.0, 0.0]);
        assert!((p.end()[0] - d).abs() < 1e-9 && p.end()[1].abs() < 1e-9);
        assert!(p.point_at(exact / 8.0)[1] > 90.0);
        for k in 0..p.segment_count() {
            assert!(p.segment_length_um(k) <= 2.0 + 1e-9);
        }
    }
}
