//! Image moments up to second order (the raw moments m_pq = Σ w·u^p·v^q of OpenCV's
//! `cv2.moments`, pixel (i, j) at (i, j)), accumulated about a local reference point for
//! numerical accuracy, and what they give: centroid, orientation, axis lengths.

use std::f64::consts::FRAC_PI_2;

use crate::components::Run;

/// Raw moments of order ≤ 2 about the reference point (`ref_u`, `ref_v`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    /// Reference point's u, px (the moments are of u − ref_u).
    pub ref_u: f64,
    /// Reference point's v, px.
    pub ref_v: f64,
    /// Σ w (the area, px², for coverage weights).
    pub m00: f64,
    /// Σ w·du.
    pub m10: f64,
    /// Σ w·dv.
    pub m01: f64,
    /// Σ w·du².
    pub m20: f64,
    /// Σ w·du·dv.
    pub m11: f64,
    /// Σ w·dv².
    pub m02: f64,
}

/// Σ k for k in a..b (exclusive), and Σ k².
fn sums(a: f64, b: f64) -> (f64, f64) {
    // Σ_{k=a}^{b-1} k = (b − a)(a + b − 1)/2;  Σ k² = S(b−1) − S(a−1), S(n) = n(n+1)(2n+1)/6.
    let s2 = |n: f64| n * (n + 1.0) * (2.0 * n + 1.0) / 6.0;
    ((b - a) * (a + b - 1.0) / 2.0, s2(b - 1.0) - s2(a - 1.0))
}

impl Moments {
    /// Empty moments about (`ref_u`, `ref_v`).
    pub fn new(ref_u: f64, ref_v: f64) -> Self {
        Moments {
            ref_u,
            ref_v,
            ..Default::default()
        }
    }

    /// Adds a point of weight `w` at pixel coordinates (u, v).
    #[inline]
    pub fn add(&mut self, u: f64, v: f64, w: f64) {
        let du = u - self.ref_u;
        let dv = v - self.ref_v;
        self.m00 += w;
        self.m10 += w * du;
        self.m01 += w * dv;
        self.m20 += w * du * du;
        self.m11 += w * du * dv;
        self.m02 += w * dv * dv;
    }

    /// Adds every pixel of a run with weight 1 (closed-form sums).
    pub fn add_run(&mut self, r: &Run) {
        let a = r.x0 as f64 - self.ref_u;
        let b = r.x1 as f64 - self.ref_u;
        let dv = r.y as f64 - self.ref_v;
        let n = b - a;
        let (s1, s2) = sums(a, b);
        self.m00 += n;
        self.m10 += s1;
        self.m01 += n * dv;
        self.m20 += s2;
        self.m11 += s1 * dv;
        self.m02 += n * dv * dv;
    }

    /// Binary moments of a set of runs, about its first run's start.
    pub fn of_runs(runs: &[Run]) -> Moments {
        let mut m = match runs.first() {
            Some(r) => Moments::new(r.x0 as f64, r.y as f64),
            None => Moments::default(),
        };
        for r in runs {
            m.add_run(r);
        }
        m
    }

    /// Centroid (u, v), px; `None` when the total weight is not positive.
    pub fn centroid(&self) -> Option<(f64, f64)> {
        if self.m00 > 0.0 && self.m00.is_finite() {
            Some((
                self.ref_u + self.m10 / self.m00,
                self.ref_v + self.m01 / self.m00,
            ))
        } else {
            None
        }
    }

    /// Normalised central second moments (μ20, μ11, μ02)/m00, px²: the covariance of the
    /// weight distribution (u right, v down).
    pub fn covariance(&self) -> Option<(f64, f64, f64)> {
        if !(self.m00 > 0.0 && self.m00.is_finite()) {
            return None;
        }
        let cu = self.m10 / self.m00;
        let cv = self.m01 / self.m00;
        Some((
            self.m20 / self.m00 - cu * cu,
            self.m11 / self.m00 - cu * cv,
            self.m02 / self.m00 - cv * cv,
        ))
    }

    /// Eigenvalues (λ1 ≥ λ2) of the covariance, px².
    pub fn principal_variances(&self) -> Option<(f64, f64)> {
        let (a, b, c) = self.covariance()?;
        let mean = 0.5 * (a + c);
        let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        Some((mean + r, mean - r))
    }

    /// Direction of the major axis, rad, measured from +u toward −v (counter-clockwise as
    /// seen, the same number as the world heading), in (−π/2, π/2]:
    /// −½·atan2(2μ11, μ20 − μ02). `None` when the moments are empty.
    pub fn axis_angle(&self) -> Option<f64> {
        let (a, b, c) = self.covariance()?;
        let theta = -0.5 * (2.0 * b).atan2(a - c);
        Some(if theta <= -FRAC_PI_2 {
            theta + std::f64::consts::PI
        } else {
            theta
        })
    }

    /// Full axis lengths (major, minor), px, of the uniform ellipse with these second moments
    /// (4·√λ), after removing an isotropic blur of variance `blur_var_px2` (px²).
    pub fn axis_lengths(&self, blur_var_px2: f64) -> Option<(f64, f64)> {
        let (l1, l2) = self.principal_variances()?;
        Some((
            4.0 * (l1 - blur_var_px2).max(0.0).sqrt(),
            4.0 * (l2 - blur_var_px2).max(0.0).sqrt(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_sums_match_pixel_sums() {
        let runs = [
            Run { y: 5, x0: 3, x1: 9 },
            Run { y: 6, x0: 1, x1: 4 },
            Run {
                y: 6,
                x0: 7,
                x1: 12,
            },
        ];
        let a = Moments::of_runs(&runs);
        let mut b = Moments::new(100.0, -7.0);
        for r in &runs {
            for x in r.x0..r.x1 {
                b.add(x as f64, r.y as f64, 1.0);
            }
        }
        let (ca, cb) = (a.centroid().unwrap(), b.centroid().unwrap());
        assert!((ca.0 - cb.0).abs() < 1e-12 && (ca.1 - cb.1).abs() < 1e-12);
        let (x, y, z) = a.covariance().unwrap();
        let (p, q, r) = b.covariance().unwrap();
        assert!((x - p).abs() < 1e-10 && (y - q).abs() < 1e-10 && (z - r).abs() < 1e-10);
    }

    #[test]
    fn axis_angle_of_a_rotated_segment() {
        // Points along a line rising to the right on screen (v decreasing as u grows):
        // heading +30° counter-clockwise as seen.
        let th = 30f64.to_radians();
        let mut m = Moments::new(0.0, 0.0);
        for k in -50..=50 {
            let s = k as f64 * 0.3;
            m.add(10.0 + s * th.cos(), 10.0 - s * th.sin(), 1.0);
        }
        assert!((m.axis_angle().unwrap() - th).abs() < 1e-12);
        // A vertical line gives +π/2, never −π/2.
        let mut m = Moments::new(0.0, 0.0);
        for k in 0..10 {
            m.add(3.0, k as f64, 1.0);
        }
        assert!((m.axis_angle().unwrap() - FRAC_PI_2).abs() < 1e-12);
    }
}
