//! The guidance path f_d(t) of eq. 8: the JPS polyline traversed with the time-allocation
//! profile, and the closed-form moments ∫₀¹ τʲ f_d(τ) dτ the QP's linear term needs.
//!
//! Within one segment f_d is piecewise quadratic in τ: the profile's arc length is quadratic in
//! time within a phase, and the polyline is linear along each edge. Pieces break at phase
//! boundaries and at the times the profile passes a polyline vertex, so the moments are exact.

use crate::profile::SpeedProfile;
use helinav_core::Vec2;

/// A polyline with cumulative arc lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    /// Vertices, µm (consecutive duplicates removed).
    pub points: Vec<Vec2>,
    /// Arc length at each vertex, µm (`cum[0] = 0`).
    pub cum: Vec<f64>,
}

impl Polyline {
    /// Builds from vertices, dropping consecutive duplicates.
    pub fn new(pts: &[Vec2]) -> Self {
        let mut points: Vec<Vec2> = Vec::with_capacity(pts.len());
        for &p in pts {
            if points
                .last()
                .is_none_or(|q: &Vec2| (q[0] - p[0]).hypot(q[1] - p[1]) > 1e-12)
            {
                points.push(p);
            }
        }
        let mut cum = vec![0.0; points.len()];
        for i in 1..points.len() {
            let (a, b) = (points[i - 1], points[i]);
            cum[i] = cum[i - 1] + (b[0] - a[0]).hypot(b[1] - a[1]);
        }
        Polyline { points, cum }
    }

    /// Total length, µm.
    pub fn length(&self) -> f64 {
        *self.cum.last().unwrap_or(&0.0)
    }

    /// Index `e` of the edge `points[e]–points[e+1]` holding arc length `s` (clamped).
    pub fn edge_at(&self, s: f64) -> usize {
        if self.points.len() < 2 {
            return 0;
        }
        let n = self.points.len() - 1;
        match self.cum.binary_search_by(|c| c.partial_cmp(&s).unwrap()) {
            Ok(i) => i.min(n - 1),
            Err(i) => i.saturating_sub(1).min(n - 1),
        }
    }

    /// The point at arc length `s` (clamped to the ends), µm.
    pub fn point_at(&self, s: f64) -> Vec2 {
        if self.points.len() < 2 {
            return self.points.first().copied().unwrap_or([0.0, 0.0]);
        }
        let e = self.edge_at(s);
        let (a, b) = (self.points[e], self.points[e + 1]);
        let len = self.cum[e + 1] - self.cum[e];
        let f = if len > 0.0 {
            ((s - self.cum[e]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }

    /// Distance from `p` to the polyline, µm.
    pub fn distance(&self, p: Vec2) -> f64 {
        if self.points.len() == 1 {
            let q = self.points[0];
            return (p[0] - q[0]).hypot(p[1] - q[1]);
        }
        self.points
            .windows(2)
            .map(|w| helinav_core::shape::distance_point_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Moments `[∫₀¹ τʲ f_d,x dτ, ∫₀¹ τʲ f_d,y dτ]` for j = 0..=degree over one segment whose
/// profile time runs from `t_a` to `t_b`. Positions are mapped `(p − origin) / scale` first.
pub fn segment_moments(
    path: &Polyline,
    profile: &SpeedProfile,
    t_a: f64,
    t_b: f64,
    degree: usize,
    origin: Vec2,
    scale: f64,
) -> [Vec<f64>; 2] {
    let mut out = [vec![0.0; degree + 1], vec![0.0; degree + 1]];
    let span = t_b - t_a;
    if span <= 0.0 {
        return out;
    }
    // Break times (in profile time).
    let mut breaks = vec![t_a, t_b];
    breaks.extend(profile.breaks_in(t_a, t_b));
    for &s in &path.cum {
        let t = profile.t_at(s);
        if t > t_a && t < t_b {
            breaks.push(t);
        }
    }
    breaks.sort_by(|a, b| a.partial_cmp(b).unwrap());
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12 * span.max(1.0));
    for w in breaks.windows(2) {
        let (ta, tb) = (w[0], w[1]);
        let (ua, ub) = ((ta - t_a) / span, (tb - t_a) / span);
        if ub - ua <= 0.0 {
            continue;
        }
        let um = 0.5 * (ua + ub);
        let sigma = |u: f64| profile.s_at(t_a + u * span);
        let (sa, sm, sb) = (sigma(ua), sigma(um), sigma(ub));
        // σ(u) quadratic on [ua, ub]: fit in the local variable x = u − ua.
        let h = ub - ua;
        let q2 = 2.0 * (sa - 2.0 * sm + sb) / (h * h);
        let q1 = (sb - sa) / h - q2 * h;
        let q0 = sa;
        // Back to powers of u: σ = A + B u + C u².
        let c2 = q2;
        let c1 = q1 - 2.0 * q2 * ua;
        let c0 = q0 - q1 * ua + q2 * ua * ua;
        let e = path.edge_at(sm);
        let (p0, p1) = if path.points.len() >= 2 {
            (path.points[e], path.points[e + 1])
        } else {
            (path.points[0], path.points[0])
        };
        let len = if path.points.len() >= 2 {
            path.cum[e + 1] - path.cum[e]
        } else {
            0.0
        };
        for axis in 0..2 {
            let dir = if len > 0.0 {
                (p1[axis] - p0[axis]) / len
            } else {
                0.0
            };
            let base = (p0[axis] - origin[axis]) / scale;
            let k = dir / scale;
            // f(u) = base + k (σ(u) − cum[e]) = a0 + a1 u + a2 u².
            let a0 = base + k * (c0 - path.cum[e]);
            let a1 = k * c1;
            let a2 = k * c2;
            for (j, m) in out[axis].iter_mut().enumerate() {
                let int = |pw: usize| {
                    let n = (j + pw + 1) as i32;
                    (ub.powi(n) - ua.powi(n)) / n as f64
                };
                *m += a0 * int(0) + a1 * int(1) + a2 * int(2);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_match_fine_quadrature() {
        let path = Polyline::new(&[[0.0, 0.0], [30.0, 0.0], [30.0, 40.0], [60.0, 80.0]]);
        let prof = SpeedProfile::trapezoid(path.length(), 0.0, 20.0, 5.0);
        let (ta, tb) = (1.0, 6.5);
        let m = segment_moments(&path, &prof, ta, tb, 7, [10.0, -5.0], 50.0);
        let n = 200_000;
        for j in 0..=7 {
            let mut acc = [0.0; 2];
            for i in 0..n {
                let u = (i as f64 + 0.5) / n as f64;
                let p = path.point_at(prof.s_at(ta + u * (tb - ta)));
                acc[0] += u.powi(j as i32) * (p[0] - 10.0) / 50.0 / n as f64;
                acc[1] += u.powi(j as i32) * (p[1] + 5.0) / 50.0 / n as f64;
            }
            for a in 0..2 {
                assert!(
                    (acc[a] - m[a][j]).abs() < 1e-8,
                    "j {j} axis {a}: {} vs {}",
                    acc[a],
                    m[a][j]
                );
            }
        }
    }

    #[test]
    fn polyline_geometry() {
        let p = Polyline::new(&[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0], [3.0, 10.0]]);
        assert_eq!(p.points.len(), 3);
        assert!((p.length() - 11.0).abs() < 1e-12);
        let q = p.point_at(8.0);
        assert!((q[0] - 3.0).abs() < 1e-12 && (q[1] - 7.0).abs() < 1e-12);
        assert!((p.distance([0.0, 10.0]) - 3.0).abs() < 1e-12);
    }
}
