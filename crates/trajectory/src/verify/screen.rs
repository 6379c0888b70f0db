//! Lazy constraint generation: where a solved trajectory comes near or past its box or its
//! limits, found by a coarse scan, so that the next QP constrains exactly those instants.
//!
//! The QP imposes box, speed and acceleration constraints only at chosen instants τ of each
//! segment ([`crate::qp`]). Most instants never bind, so instead of a fixed dense grid the
//! planner starts with none (the first solve is the equality-eliminated, unconstrained QP) and
//! adds points where a solution needs them: this scan samples every segment at a few dozen τ
//! and, for each of six margins (the four box sides, |v| and |a|), returns every local peak
//! that comes within a "near" band of the bound (refined by parabolic interpolation between
//! samples). Peaks inside the band but not past the bound anticipate where the next solution
//! would cross. The scan only proposes points: acceptance is always the dense
//! [`crate::verify::verify`] pass, which adds points itself where it still finds a violation.

use crate::corridor::safe_box::SafeBox;
use crate::qp::{ACCEL, BOX_X_MAX, BOX_X_MIN, BOX_Y_MAX, BOX_Y_MIN, SPEED};
use crate::settings::Limits;
use crate::trajectory::{SegmentEval, Trajectory};

/// How close to a bound a peak must come to be proposed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearBand {
    /// Band inside each box side, µm.
    pub box_um: f64,
    /// Band below the speed and acceleration limits, relative (0.05 = within 5 %).
    pub limit_rel: f64,
}

/// One proposed constraint point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Segment index.
    pub segment: usize,
    /// Normalised time in the segment, τ ∈ [0, 1].
    pub tau: f64,
    /// Constraint kind bit ([`crate::qp::BOX_X_MIN`] … [`crate::qp::ACCEL`]).
    pub bit: u8,
    /// True when the peak is past the bound itself (not only inside the band).
    pub violated: bool,
}

/// Scans each segment at `samples + 1` evenly spaced τ and returns the near or violating peaks
/// of the six margins (see the module docs).
pub fn screen(
    traj: &Trajectory,
    boxes: &[SafeBox],
    limits: &Limits,
    band: NearBand,
    samples: usize,
) -> Vec<Candidate> {
    let ns = samples.max(4);
    let mut out = Vec::new();
    let mut f = vec![[0.0f64; 6]; ns + 1];
    for (k, seg) in traj.segments.iter().enumerate() {
        let ev = SegmentEval::new(seg);
        let t_len = seg.duration();
        let b = boxes[k];
        let vl = limits.speed_um_s;
        let al = limits.accel_um_s2;
        // The box band, never more than a quarter of the box.
        let bw = [
            band.box_um.min(0.25 * b.width()),
            band.box_um.min(0.25 * b.height()),
        ];
        // Margins, positive beyond the band edge; the bound itself is at the band above 0.
        let margins = |tau: f64| -> [f64; 6] {
            let (p, v, a) = ev.eval(tau * t_len);
            [
                (b.x_min + bw[0]) - p[0],
                p[0] - (b.x_max - bw[0]),
                (b.y_min + bw[1]) - p[1],
                p[1] - (b.y_max - bw[1]),
                (v[0] * v[0] + v[1] * v[1]).sqrt() / vl - (1.0 - band.limit_rel),
                (a[0] * a[0] + a[1] * a[1]).sqrt() / al - (1.0 - band.limit_rel),
            ]
        };
        // The samples 8 at a time (the same values as `margins`, bit for bit: eval_lanes runs
        // eval's Horner steps), the remainder one by one.
        const L: usize = 8;
        let full = (ns + 1) / L * L;
        for c in (0..full).step_by(L) {
            let d: [f64; L] = std::array::from_fn(|l| (c + l) as f64 / ns as f64 * t_len);
            let [px, py, vx, vy, ax, ay] = ev.eval_lanes(&d);
            for l in 0..L {
                f[c + l] = [
                    (b.x_min + bw[0]) - px[l],
                    px[l] - (b.x_max - bw[0]),
                    (b.y_min + bw[1]) - py[l],
                    py[l] - (b.y_max - bw[1]),
                    (vx[l] * vx[l] + vy[l] * vy[l]).sqrt() / vl - (1.0 - band.limit_rel),
                    (ax[l] * ax[l] + ay[l] * ay[l]).sqrt() / al - (1.0 - band.limit_rel),
                ];
            }
        }
        for (i, row) in f.iter_mut().enumerate().skip(full) {
            *row = margins(i as f64 / ns as f64);
        }
        const BITS: [u8; 6] = [BOX_X_MIN, BOX_X_MAX, BOX_Y_MIN, BOX_Y_MAX, SPEED, ACCEL];
        for c in 0..6 {
            // The bound itself, in the margin's units.
            let bound = if c < 4 { bw[c / 2] } else { band.limit_rel };
            for i in 0..=ns {
                let fi = f[i][c];
                if fi <= 0.0 {
                    continue;
                }
                let left = if i > 0 {
                    f[i - 1][c]
                } else {
                    f64::NEG_INFINITY
                };
                let right = if i < ns {
                    f[i + 1][c]
                } else {
                    f64::NEG_INFINITY
                };
                if fi < left || fi < right || (fi == left && i > 0) {
                    continue;
                }
                // Parabolic refinement through the three samples around the peak.
                let h = 1.0 / ns as f64;
                let mut tau = i as f64 * h;
                if i > 0 && i < ns {
                    let den = left - 2.0 * fi + right;
                    if den < 0.0 {
                        let off = 0.5 * (left - right) / den;
                        tau += off.clamp(-0.5, 0.5) * h;
                    }
                }
                let fv = margins(tau)[c].max(fi);
                out.push(Candidate {
                    segment: k,
                    tau: tau.clamp(0.0, 1.0),
                    bit: BITS[c],
                    violated: fv > bound,
                });
            }
        }
    }
    out
}
