//! One Newton solve of the reduced system `H Δx = −r_x − Aᵀ(W⁻² r_p + W⁻¹(λ ⊘ d))`, with
//! iterative refinement against the first block row.

use super::band::Band;
use super::cones::jordan_div;
use super::scaling::Scaling;
use super::{BandedIpm, Cone, norm_inf};

/// Scratch vectors of one Newton solve.
pub(super) struct Work {
    pub(super) u: Vec<f64>,
    pub(super) winv_u: Vec<f64>,
    pub(super) t: Vec<f64>,
    pub(super) e: Vec<f64>,
    pub(super) pdx: Vec<f64>,
}

impl BandedIpm<'_> {
    /// Solves the Newton system for the complementarity target `dc` (per cone, in λ space)
    /// with the factor `h` of H: fills `dx`, `dy`, `ds`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn newton(
        &self,
        h: &Band,
        sc: &Scaling,
        rx: &[f64],
        rp: &[f64],
        dc: &[f64],
        refine_below: f64,
        wk: &mut Work,
        dx: &mut [f64],
        dy: &mut [f64],
        ds: &mut [f64],
    ) {
        let m = rp.len();
        let n = dx.len();
        // u = λ ⊘ dc, then W⁻¹u.
        for &(c, o, _) in &self.cones {
            let d = c.dim();
            match c {
                Cone::Nonneg(_) => {
                    for r in o..o + d {
                        wk.u[r] = dc[r] / sc.lambda[r];
                    }
                }
                Cone::Soc(_) => {
                    jordan_div(&sc.lambda[o..o + d], &dc[o..o + d], &mut wk.u[o..o + d])
                }
            }
        }
        self.apply_w(sc, &wk.u, true, &mut wk.winv_u);
        // t = W⁻² r_p + W⁻¹ u.
        self.apply_winv2(sc, rp, &mut wk.t);
        for r in 0..m {
            wk.t[r] += wk.winv_u[r];
        }
        // H Δx = −r_x − Aᵀ t.
        self.at_times(&wk.t, dx);
        for j in 0..n {
            dx[j] = -rx[j] - dx[j];
        }
        h.solve(dx);
        // Iterative refinement against the first block row P Δx + Aᵀ Δy = −r_x: near the
        // solution W⁻² spans many decades, H is ill-conditioned, and the error of the reduced
        // solve, amplified by W⁻² in Δy, would otherwise grow the dual residual (seen: 7e-11
        // → 3e-8 over the last iterations of a random test problem).
        // Far from dual feasibility the solve's error is negligible beside r_x itself.
        let refine = norm_inf(rx) <= 1e4 * refine_below;
        for pass in 0..=2 {
            // Δs = −r_p − A Δx; Δy = W⁻²(AΔx + r_p) + W⁻¹u = −W⁻² Δs + W⁻¹ u.
            self.a_times(dx, ds);
            for r in 0..m {
                ds[r] = -rp[r] - ds[r];
            }
            self.apply_winv2(sc, ds, dy);
            for r in 0..m {
                dy[r] = wk.winv_u[r] - dy[r];
            }
            if pass == 2 || !refine {
                break;
            }
            self.p_times(dx, &mut wk.pdx);
            self.at_times(dy, &mut wk.e);
            for j in 0..n {
                wk.e[j] = -rx[j] - wk.pdx[j] - wk.e[j];
            }
            // Refine only while the error could show in the dual residual's test (it enters
            // the next r_x as α·e): below 1 % of that tolerance a pass changes nothing.
            if norm_inf(&wk.e) <= refine_below {
                break;
            }
            // H δ = e (then δy = W⁻² A δ follows from the update of Δy above).
            h.solve(&mut wk.e);
            for j in 0..n {
                dx[j] += wk.e[j];
            }
        }
    }
}
