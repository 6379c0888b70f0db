//! The piecewise-polynomial trajectory of eq. 5 and its evaluation.

use crate::poly::{horner, horner_deriv};
use helinav_core::Vec2;

/// Position, velocity and acceleration at one instant (world µm, µm/s, µm/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Position, µm.
    pub p: Vec2,
    /// Velocity, µm/s.
    pub v: Vec2,
    /// Acceleration, µm/s².
    pub a: Vec2,
}

impl State {
    /// At rest at `p`.
    pub fn rest(p: Vec2) -> Self {
        State {
            p,
            v: [0.0; 2],
            a: [0.0; 2],
        }
    }

    /// Speed |v|, µm/s.
    pub fn speed(&self) -> f64 {
        self.v[0].hypot(self.v[1])
    }

    /// |a|, µm/s².
    pub fn accel(&self) -> f64 {
        self.a[0].hypot(self.a[1])
    }
}

/// One segment of eq. 5: for t ∈ [t0, t1], `x(t) = Σⱼ coef_x[j]·(t − t0)ʲ` and likewise y.
///
/// Coefficient order: ascending powers of the *local* time `t − t0` in seconds, so
/// `coef_x[0]` is x(t0) in µm, `coef_x[1]` the x-velocity at t0 in µm/s, `2·coef_x[2]` the
/// x-acceleration in µm/s², and `coef_x[j]` has units µm/sʲ (the paper's n_ij). docs/design.md §5's
/// `plan --json` prints them in this order.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t1: f64,
    /// x coefficients (µm/sʲ), ascending powers of `t − t0`.
    pub coef_x: Vec<f64>,
    /// y coefficients (µm/sʲ), ascending powers of `t − t0`.
    pub coef_y: Vec<f64>,
}

impl Segment {
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.t1 - self.t0
    }

    /// State at absolute time `t` (not clamped to the segment).
    pub fn eval(&self, t: f64) -> State {
        let d = t - self.t0;
        State {
            p: [horner(&self.coef_x, d), horner(&self.coef_y, d)],
            v: [
                horner_deriv(&self.coef_x, 1, d),
                horner_deriv(&self.coef_y, 1, d),
            ],
            a: [
                horner_deriv(&self.coef_x, 2, d),
                horner_deriv(&self.coef_y, 2, d),
            ],
        }
    }

    /// Jerk (third derivative) at absolute time `t`, µm/s³.
    pub fn jerk(&self, t: f64) -> Vec2 {
        let d = t - self.t0;
        [
            horner_deriv(&self.coef_x, 3, d),
            horner_deriv(&self.coef_y, 3, d),
        ]
    }
}

/// A segment's position, velocity and acceleration coefficients (ascending powers of the local
/// time `t − t0`, s), precomputed for allocation-free Horner evaluation in the hot loops of
/// verification and constraint screening. Degree ≤ 9.
#[derive(Debug, Clone)]
pub struct SegmentEval {
    p: [[f64; 10]; 2],
    v: [[f64; 10]; 2],
    a: [[f64; 10]; 2],
    n: usize,
}

impl SegmentEval {
    /// Precomputes the derivative coefficients of `seg` (panics above degree 9).
    pub fn new(seg: &Segment) -> Self {
        let n = seg.coef_x.len().max(seg.coef_y.len());
        assert!(n <= 10, "segment degree above 9");
        let mut e = SegmentEval {
            p: [[0.0; 10]; 2],
            v: [[0.0; 10]; 2],
            a: [[0.0; 10]; 2],
            n,
        };
        for (axis, c) in [&seg.coef_x, &seg.coef_y].into_iter().enumerate() {
            for (j, &cj) in c.iter().enumerate() {
                e.p[axis][j] = cj;
                if j >= 1 {
                    e.v[axis][j - 1] = j as f64 * cj;
                }
                if j >= 2 {
                    e.a[axis][j - 2] = (j * (j - 1)) as f64 * cj;
                }
            }
        }
        e
    }

    /// `(position µm, velocity µm/s, acceleration µm/s²)` at local time `d` (s after the
    /// segment's start).
    #[inline]
    pub fn eval(&self, d: f64) -> (Vec2, Vec2, Vec2) {
        let h = |c: &[f64; 10], len: usize| c[..len].iter().rev().fold(0.0, |acc, &x| acc * d + x);
        let n = self.n;
        let (n1, n2) = (n.saturating_sub(1), n.saturating_sub(2));
        (
            [h(&self.p[0], n), h(&self.p[1], n)],
            [h(&self.v[0], n1), h(&self.v[1], n1)],
            [h(&self.a[0], n2), h(&self.a[1], n2)],
        )
    }

    /// [`Self::eval`] at `L` local times at once: `[px, py, vx, vy, ax, ay]`, each lane `l`
    /// holding the value at `d[l]` (µm, µm/s, µm/s²). Bit for bit what `eval(d[l])` returns
    /// (the same Horner steps in the same order; lanes are independent, so the compiler can
    /// run them side by side in SIMD registers).
    #[inline(always)]
    pub fn eval_lanes<const L: usize>(&self, d: &[f64; L]) -> [[f64; L]; 6] {
        #[inline(always)]
        fn horner<const L: usize>(c: &[f64], d: &[f64; L]) -> [f64; L] {
            let mut acc = [0.0f64; L];
            for &x in c.iter().rev() {
                for l in 0..L {
                    acc[l] = acc[l] * d[l] + x;
                }
            }
            acc
        }
        let n = self.n;
        let (n1, n2) = (n.saturating_sub(1), n.saturating_sub(2));
        [
            horner(&self.p[0][..n], d),
            horner(&self.p[1][..n], d),
            horner(&self.v[0][..n1], d),
            horner(&self.v[1][..n1], d),
            horner(&self.a[0][..n2], d),
            horner(&self.a[1][..n2], d),
        ]
    }
}

/// A trajectory: consecutive segments, `segments[k].t1 == segments[k+1].t0`, starting at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The segments in time order.
    pub segments: Vec<Segment>,
}

impl Trajectory {
    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.t1)
    }

    /// Index of the segment holding time `t` (clamped to the trajectory).
    pub fn segment_index(&self, t: f64) -> usize {
        let n = self.segments.len();
        if n == 0 {
            return 0;
        }
        let k = self.segments.partition_point(|s| s.t1 <= t);
        k.min(n - 1)
    }

    /// State at time `t`, s; clamped: before 0 the start state, after the end the final state
    /// with zero velocity and acceleration beyond it.
    pub fn eval(&self, t: f64) -> State {
        let Some(last) = self.segments.last() else {
            return State::default();
        };
        if t >= last.t1 {
            return State::rest(last.eval(last.t1).p);
        }
        let t = t.max(0.0);
        self.segments[self.segment_index(t)].eval(t)
    }

    /// Samples every `dt` s from 0 to the end (the end included), as
    /// `[t, x, y, vx, vy, ax, ay]` (docs/design.md §5's `samples`). `dt` must be > 0.
    pub fn samples(&self, dt: f64) -> Vec<[f64; 7]> {
        let total = self.duration();
        if !(dt.is_finite() && dt > 0.0) || self.segments.is_empty() {
            return Vec::new();
        }
        let n = (total / dt).floor() as usize;
        let mut out = Vec::with_capacity(n + 2);
        for i in 0..=n {
            let t = i as f64 * dt;
            let s = self.segments[self.segment_index(t)].eval(t);
            out.push([t, s.p[0], s.p[1], s.v[0], s.v[1], s.a[0], s.a[1]]);
        }
        if total - n as f64 * dt > 1e-9 {
            let s = self.segments.last().unwrap().eval(total);
            out.push([total, s.p[0], s.p[1], s.v[0], s.v[1], s.a[0], s.a[1]]);
        }
        out
    }

    /// Arc length of the trajectory, µm (numerically, 2000 points per segment).
    pub fn length_um(&self) -> f64 {
        let mut len = 0.0;
        for seg in &self.segments {
            let n = 2000;
            let mut prev = seg.eval(seg.t0).p;
            for i in 1..=n {
                let t = seg.t0 + seg.duration() * i as f64 / n as f64;
                let p = seg.eval(t).p;
                len += (p[0] - prev[0]).hypot(p[1] - prev[1]);
                prev = p;
            }
        }
        len
    }

    /// ∫ |jerk|² dt over the trajectory (eq. 7's cost), µm²/s⁵, by exact polynomial
    /// integration.
    pub fn jerk_cost(&self) -> f64 {
        let mut total = 0.0;
        for seg in &self.segments {
            let t = seg.duration();
            for c in [&seg.coef_x, &seg.coef_y] {
                let deg = c.len() - 1;
                for i in 3..=deg {
                    for j in 3..=deg {
                        let fi = crate::poly::falling(i, 3) * c[i];
                        let fj = crate::poly::falling(j, 3) * c[j];
                        let p = (i + j - 5) as i32;
                        total += fi * fj * t.powi(p) / p as f64;
                    }
                }
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn eval_lanes_is_eval_bit_for_bit() {
        // The scan and the verification rely on it: their batched samples must be the values
        // the one-at-a-time evaluation gives.
        let mut rng = Pcg64::seed_from_u64(5);
        for deg in [1usize, 5, 7, 9] {
            let seg = Segment {
                t0: 3.0,
                t1: 3.0 + rng.random_range(0.5..40.0),
                coef_x: (0..=deg).map(|_| rng.random_range(-50.0..50.0)).collect(),
                coef_y: (0..=deg).map(|_| rng.random_range(-50.0..50.0)).collect(),
            };
            let ev = SegmentEval::new(&seg);
            for _ in 0..50 {
                let d: [f64; 8] = std::array::from_fn(|_| rng.random_range(0.0..seg.duration()));
                let lanes = ev.eval_lanes(&d);
                for l in 0..8 {
                    let (p, v, a) = ev.eval(d[l]);
                    let one = [p[0], p[1], v[0], v[1], a[0], a[1]];
                    for k in 0..6 {
                        assert_eq!(lanes[k][l].to_bits(), one[k].to_bits(), "deg {deg} k {k}");
                    }
                }
            }
        }
    }
}
