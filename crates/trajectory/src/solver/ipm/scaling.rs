//! Nesterov–Todd scaling per cone: W = diag(√(s/y)) on ℝ₊, the NT point's dense W on each
//! second-order cone, λ = W y = W⁻¹ s, and W⁻² (the weights of `Aᵀ W⁻² A`).

use super::cones::{soc_det, soc_w_matrix};
use super::{BandedIpm, Cone, MAX_SOC};

/// Per-cone scaling: diagonal entries on ℝ₊, a dense symmetric W and W⁻¹ on each SOC.
pub(super) struct Scaling {
    /// ℝ₊ rows: w = √(s/y).
    pub(super) w: Vec<f64>,
    /// SOC blocks, row-major d×d, concatenated: W and W⁻¹.
    pub(super) soc_w: Vec<f64>,
    pub(super) soc_winv: Vec<f64>,
    /// λ = W y (all rows).
    pub(super) lambda: Vec<f64>,
    /// W⁻²: `1/w_r²` for every row r (used on ℝ₊ rows), then each SOC's d×d block, in cone
    /// order (the weights of the scatter map [`BandedIpm::gram`]).
    pub(super) winv2: Vec<f64>,
}

impl Scaling {
    /// Fills [`Scaling::winv2`] from `w` and `soc_winv`.
    pub(super) fn finish(&mut self, cones: &[(Cone, usize, usize)]) {
        self.winv2.clear();
        self.winv2.extend(self.w.iter().map(|w| 1.0 / (w * w)));
        for &(c, _, blk) in cones {
            if let Cone::Soc(d) = c {
                let winv = &self.soc_winv[blk..blk + d * d];
                for i in 0..d {
                    for j in 0..d {
                        let v = (0..d).map(|k| winv[i * d + k] * winv[k * d + j]).sum();
                        self.winv2.push(v);
                    }
                }
            }
        }
    }
}

impl BandedIpm<'_> {
    /// The NT scaling at (s, y) into the buffers of `sc`; false when (s, y) is not strictly
    /// inside K.
    pub(super) fn scaling_into(&self, s: &[f64], y: &[f64], sc: &mut Scaling) -> bool {
        let m = s.len();
        sc.w.resize(m, 1.0);
        sc.lambda.resize(m, 0.0);
        sc.soc_w.clear();
        sc.soc_winv.clear();
        for &(c, o, _) in &self.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        if !(s[r] > 0.0 && y[r] > 0.0) {
                            return false;
                        }
                        sc.w[r] = (s[r] / y[r]).sqrt();
                        sc.lambda[r] = (s[r] * y[r]).sqrt();
                    }
                }
                Cone::Soc(d) => {
                    let (sv, yv) = (&s[o..o + d], &y[o..o + d]);
                    let js = soc_det(sv);
                    let jy = soc_det(yv);
                    if !(js > 0.0 && jy > 0.0 && sv[0] > 0.0 && yv[0] > 0.0) {
                        return false;
                    }
                    let (ns, ny) = (js.sqrt(), jy.sqrt());
                    // Normalised s̄, ȳ; γ; w̄ = (s̄ + J ȳ)/(2γ).
                    let sy: f64 = (0..d).map(|i| sv[i] / ns * yv[i] / ny).sum();
                    let gamma = ((1.0 + sy) / 2.0).sqrt();
                    let mut wb = [0.0; MAX_SOC];
                    wb[0] = (sv[0] / ns + yv[0] / ny) / (2.0 * gamma);
                    for i in 1..d {
                        wb[i] = (sv[i] / ns - yv[i] / ny) / (2.0 * gamma);
                    }
                    let eta = (ns / ny).sqrt();
                    let at = sc.soc_w.len();
                    sc.soc_w.resize(at + d * d, 0.0);
                    sc.soc_winv.resize(at + d * d, 0.0);
                    soc_w_matrix(&wb[..d], eta, false, &mut sc.soc_w[at..]);
                    soc_w_matrix(&wb[..d], eta, true, &mut sc.soc_winv[at..]);
                    let wblk = &sc.soc_w[at..];
                    for i in 0..d {
                        sc.lambda[o + i] = (0..d).map(|k| wblk[i * d + k] * yv[k]).sum();
                    }
                }
            }
        }
        sc.finish(&self.cones);
        true
    }

    /// `out = W v` (or `W⁻¹ v` with `inv`).
    pub(super) fn apply_w(&self, sc: &Scaling, v: &[f64], inv: bool, out: &mut [f64]) {
        for &(c, o, blk) in &self.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        out[r] = if inv { v[r] / sc.w[r] } else { v[r] * sc.w[r] };
                    }
                }
                Cone::Soc(d) => {
                    let mat = if inv { &sc.soc_winv } else { &sc.soc_w };
                    let m = &mat[blk..blk + d * d];
                    for i in 0..d {
                        out[o + i] = (0..d).map(|k| m[i * d + k] * v[o + k]).sum();
                    }
                }
            }
        }
    }

    /// `out = W⁻² v`.
    pub(super) fn apply_winv2(&self, sc: &Scaling, v: &[f64], out: &mut [f64]) {
        let m = v.len();
        for &(c, o, blk) in &self.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        out[r] = v[r] * sc.winv2[r];
                    }
                }
                Cone::Soc(d) => {
                    let mat = &sc.winv2[m + blk..m + blk + d * d];
                    for i in 0..d {
                        out[o + i] = (0..d).map(|k| mat[i * d + k] * v[o + k]).sum();
                    }
                }
            }
        }
    }
}
