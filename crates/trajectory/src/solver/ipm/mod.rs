//! A banded primal–dual interior-point solver for the corridor QP's cone programme.
//!
//! The problem is Clarabel's standard form, with the same data [`crate::qp`] gives Clarabel:
//!
//! ```text
//! minimise ½ xᵀPx + qᵀx   subject to   A x + s = b,   s ∈ K = ℝ₊ˡ × SOC(d₁) × … × SOC(d_c)
//! ```
//!
//! What makes it fast is the structure of the trajectory QP: every constraint row (and every
//! cone) touches the variables of one segment only, and P couples a segment with its two
//! neighbours, so with the variables ordered along the path ([`crate::qp`] does) both P and
//! the reduced Newton matrix `H = P + Aᵀ W⁻² A` are *banded* with a half-bandwidth of about
//! two joints' worth of variables (15 at degree 7). Each iteration forms H directly in band
//! storage and factors it by a banded Cholesky, O(n·w²) work (n = variables, w = half-width),
//! instead of a general sparse LDLᵀ of the (n + m)-dimensional KKT matrix with its symbolic
//! machinery. On the benchmark QP (564 variables, 448–676 rows) one iteration costs
//! 0.12–0.18 ms, setup included, against Clarabel's 0.35–0.7 ms.
//!
//! # Method
//! Mehrotra's predictor–corrector with Nesterov–Todd scaling, as in CVXOPT's `coneqp`
//! (Vandenberghe, "The CVXOPT linear and quadratic cone program solvers", 2010):
//! - scaling W per cone (diagonal `√(s/y)` on ℝ₊; the NT point on each second-order cone),
//!   λ = W y = W⁻¹ s;
//! - Newton system reduced to `H Δx = −r_x − Aᵀ(W⁻² r_p + W⁻¹(λ ⊘ d))`, then
//!   `Δy = W⁻²(A Δx + r_p) + W⁻¹(λ ⊘ d)`, `Δs = −r_p − A Δx`, with `d = −λ∘λ` for the
//!   affine step and `d = −λ∘λ − (W⁻¹Δs_a)∘(WΔy_a) + σμe`, σ = (1 − α_a)³, for the combined
//!   step (∘ the Jordan product, ⊘ its inverse);
//! - one step length for s and y (the objective couples them), 0.99 of the boundary.
//!
//! Termination uses Clarabel's tests (relative primal and dual residuals ≤ `tol_feas`, gap
//! ≤ `tol_gap_abs` or ≤ `tol_gap_rel`·|objective|). Diverging duals along a Farkas direction
//! end [`IpmStatus::Infeasible`] (a checked certificate). A problem that has not converged
//! within `max_iter` iterations, whose Newton matrix loses definiteness or whose step
//! vanishes ends [`IpmStatus::AlmostSolved`] when its iterate meets Clarabel's reduced
//! tolerances, else [`IpmStatus::NotConverged`], and the caller hands the same data to
//! Clarabel (see [`crate::qp::solve`]).

use clarabel::algebra::CscMatrix;

mod band;
mod cones;
mod newton;
mod scaling;
mod setup;

use band::Band;
pub use cones::Cone;
#[cfg(test)]
use cones::soc_max_step;
use cones::{jordan_prod, soc_det, soc_inverse};
use newton::Work;
use scaling::Scaling;

/// Factor by which a warm start with new rows raises the known pairs' mean complementarity
/// before re-centring every pair on it (see [`BandedIpm::solve_from`]).
pub const WARM_RECENTRE: f64 = 1e4;

/// Relative residual tolerance of [`IpmStatus::AlmostSolved`] (Clarabel's `reduced_tol_feas`).
pub const REDUCED_TOL_FEAS: f64 = 1e-4;
/// Gap tolerance (absolute and relative) of [`IpmStatus::AlmostSolved`] (Clarabel's
/// `reduced_tol_gap_abs`/`_rel`).
pub const REDUCED_TOL_GAP: f64 = 5e-5;

/// Largest second-order cone dimension supported (the solver is made for many small cones).
pub const MAX_SOC: usize = 8;

/// Validated solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IpmSettings {
    /// Iteration limit. Default 50.
    pub max_iter: u32,
    /// Absolute gap tolerance on sᵀy. Default 1e-8.
    pub tol_gap_abs: f64,
    /// Relative gap tolerance (sᵀy / |objective|). Default 1e-8.
    pub tol_gap_rel: f64,
    /// Relative primal and dual residual tolerance. Default 1e-8.
    pub tol_feas: f64,
    /// Fraction of the step to the cone boundary taken. Default 0.99.
    pub max_step_fraction: f64,
    /// Relative tolerance of the infeasibility certificate (see [`IpmStatus::Infeasible`]).
    /// Default 1e-8.
    pub tol_infeas: f64,
}

impl Default for IpmSettings {
    fn default() -> Self {
        IpmSettings {
            max_iter: 50,
            tol_gap_abs: 1e-8,
            tol_gap_rel: 1e-8,
            tol_feas: 1e-8,
            max_step_fraction: 0.99,
            tol_infeas: 1e-8,
        }
    }
}

/// Why a problem or its settings were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IpmError {
    /// Dimensions disagree, P is not upper triangular, a value is not finite, a cone is empty.
    #[error("invalid problem: {0}")]
    Problem(String),
    /// A setting is out of range.
    #[error("invalid setting {key}: {why}")]
    Setting {
        /// The setting.
        key: &'static str,
        /// What is wrong.
        why: String,
    },
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IpmStatus {
    /// All termination tests hold.
    Solved,
    /// The duals hold a Farkas certificate of primal infeasibility: y ∈ K (self-dual),
    /// bᵀy < 0 and ‖Aᵀy‖∞ ≤ `tol_infeas`·|bᵀy| (then no x has b − Ax ∈ K, since
    /// 0 ≤ yᵀ(b − Ax) = bᵀy − (Aᵀy)ᵀx < 0 for exact ones).
    Infeasible,
    /// The method stalled (iteration limit, a lost factorisation or a vanishing step, at the
    /// limit of the normal equations' accuracy) at an iterate that meets Clarabel's reduced
    /// tolerances ([`REDUCED_TOL_FEAS`], [`REDUCED_TOL_GAP`]), as Clarabel's `AlmostSolved`.
    AlmostSolved,
    /// Iteration limit, a lost factorisation or a vanishing step: no verdict (hand the data to
    /// another solver).
    NotConverged,
}

/// A warm start for [`BandedIpm::solve_from`]: the primal x and, per row, the slack and the
/// dual of an earlier iterate, NaN where unknown (rows new since then).
#[derive(Debug, Clone, PartialEq)]
pub struct IpmStart {
    /// Primal x (n).
    pub x: Vec<f64>,
    /// Slacks (m), NaN where unknown.
    pub s: Vec<f64>,
    /// Duals (m), NaN where unknown.
    pub y: Vec<f64>,
}

/// The result of [`BandedIpm::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct IpmSolution {
    /// How it ended.
    pub status: IpmStatus,
    /// Primal x.
    pub x: Vec<f64>,
    /// Slacks s = b − A x.
    pub s: Vec<f64>,
    /// Duals y.
    pub y: Vec<f64>,
    /// Iterations taken.
    pub iterations: u32,
    /// ½xᵀPx + qᵀx.
    pub objective: f64,
}

/// The solver: the problem, validated, with its band layout.
pub struct BandedIpm<'a> {
    q: &'a [f64],
    a: &'a CscMatrix<f64>,
    b: &'a [f64],
    /// (cone, first row, offset of its d×d block among the SOC scalings).
    cones: Vec<(Cone, usize, usize)>,
    settings: IpmSettings,
    /// A by rows: (row_ptr, col, val).
    a_rp: Vec<usize>,
    a_ci: Vec<usize>,
    a_v: Vec<f64>,
    /// Half-bandwidth of H.
    w: usize,
    /// Envelope of H: first nonzero column per row.
    first: Vec<usize>,
    /// P in band storage.
    p_band: Vec<f64>,
    /// P with both triangles by rows (row pointers, columns, values), for products.
    p_rp: Vec<usize>,
    p_ci: Vec<usize>,
    p_v: Vec<f64>,
    /// Scatter map of `Aᵀ W⁻² A`: (band index, weight index, a_i·a_j). Weight index r < m is
    /// row r's `1/w_r²` (ℝ₊); past m come the d×d entries of each SOC's W⁻², in cone order.
    gram: Vec<(u32, u32, f64)>,
    /// Number of ℝ₊ rows, number of cones (the degree ν of K).
    degree: f64,
}

#[inline]
fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<'a> BandedIpm<'a> {
    /// Slacks and duals for a warm start: known pairs strictly inside their cone are kept;
    /// every other cone gets s = b − A x (raised to at least √μ inside the cone, μ the known
    /// pairs' mean complementarity) and the centred dual y = μ s⁻¹. False when no pair is known.
    fn warm_pairs(&self, w: &IpmStart, x: &[f64], s: &mut [f64], y: &mut [f64]) -> bool {
        let m = s.len();
        let mut ax = vec![0.0; m];
        self.a_times(x, &mut ax);
        let (mut comp, mut deg) = (0.0, 0.0);
        let mut known = vec![false; self.cones.len()];
        for (ci, &(c, o, _)) in self.cones.iter().enumerate() {
            let d = c.dim();
            let (ws, wy) = (&w.s[o..o + d], &w.y[o..o + d]);
            if !ws.iter().chain(wy).all(|v| v.is_finite()) {
                continue;
            }
            match c {
                Cone::Nonneg(_) => {
                    // Row by row: a nonnegative cone holds many rows, old and new.
                    for r in o..o + d {
                        if w.s[r] > 0.0 && w.y[r] > 0.0 && w.s[r].is_finite() && w.y[r].is_finite()
                        {
                            comp += w.s[r] * w.y[r];
                            deg += 1.0;
                        }
                    }
                }
                Cone::Soc(_) => {
                    if soc_det(ws) > 0.0 && soc_det(wy) > 0.0 && ws[0] > 0.0 && wy[0] > 0.0 {
                        known[ci] = true;
                        comp += dot(ws, wy);
                        deg += 1.0;
                    }
                }
            }
        }
        if deg == 0.0 {
            return false;
        }
        let all_known = w.s.iter().chain(&w.y).all(|v| v.is_finite());
        // New rows: the whole iterate is re-centred at a larger μ (WARM_RECENTRE × the known
        // pairs' mean): an iterate that has converged sits on the boundary, and new rows
        // started there cost more iterations than a cold start (measured on the benchmark:
        // 20–29 against 14–16); re-centred at 1e4 × μ they take 6–12.
        let mu = if all_known {
            comp / deg
        } else {
            WARM_RECENTRE * comp / deg
        };
        let floor = mu.sqrt();
        for (ci, &(c, o, _)) in self.cones.iter().enumerate() {
            let d = c.dim();
            match c {
                Cone::Nonneg(_) => {
                    for r in o..o + d {
                        let ok = w.s[r] > 0.0 && w.y[r] > 0.0;
                        if ok && w.s[r].is_finite() && w.y[r].is_finite() {
                            s[r] = w.s[r];
                            y[r] = w.y[r];
                            if !all_known {
                                s[r] = s[r].max(floor);
                                y[r] = mu / s[r];
                            }
                        } else {
                            s[r] = (self.b[r] - ax[r]).max(floor);
                            y[r] = mu / s[r];
                        }
                    }
                }
                Cone::Soc(_) => {
                    if known[ci] && all_known {
                        s[o..o + d].copy_from_slice(&w.s[o..o + d]);
                        y[o..o + d].copy_from_slice(&w.y[o..o + d]);
                    } else {
                        for r in o..o + d {
                            s[r] = self.b[r] - ax[r];
                        }
                        let nu = s[o + 1..o + d].iter().map(|v| v * v).sum::<f64>().sqrt();
                        s[o] = s[o].max(nu + floor);
                        soc_inverse(&s[o..o + d], &mut y[o..o + d]);
                        y[o..o + d].iter_mut().for_each(|v| *v *= mu);
                    }
                }
            }
        }
        true
    }

    /// Half-bandwidth of the Newton matrix in the given variable order.
    pub fn half_bandwidth(&self) -> usize {
        self.w
    }

    fn p_times(&self, x: &[f64], out: &mut [f64]) {
        // Both triangles by rows: one gathered dot product per row, no scattered writes.
        for (i, o) in out.iter_mut().enumerate() {
            let (k0, k1) = (self.p_rp[i], self.p_rp[i + 1]);
            *o = self.p_ci[k0..k1]
                .iter()
                .zip(&self.p_v[k0..k1])
                .map(|(&c, v)| v * x[c])
                .sum();
        }
    }

    fn a_times(&self, x: &[f64], out: &mut [f64]) {
        for r in 0..out.len() {
            let mut s = 0.0;
            for k in self.a_rp[r]..self.a_rp[r + 1] {
                s += self.a_v[k] * x[self.a_ci[k]];
            }
            out[r] = s;
        }
    }

    fn at_times(&self, y: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        let a = self.a;
        for j in 0..a.n {
            let mut s = 0.0;
            for k in a.colptr[j]..a.colptr[j + 1] {
                s += a.nzval[k] * y[a.rowval[k]];
            }
            out[j] = s;
        }
    }

    /// The band with P's entries.
    fn band_p(&self) -> Band {
        Band {
            n: self.q.len(),
            w: self.w,
            v: self.p_band.clone(),
            first: self.first.clone(),
            inv_diag: Vec::new(),
        }
    }

    /// Adds `Aᵀ W⁻² A` to `h` through the scatter map built in [`BandedIpm::new`].
    fn add_scaled_gram(&self, h: &mut Band, sc: &Scaling) {
        let wt = &sc.winv2;
        for &(bi, wi, coef) in &self.gram {
            h.v[bi as usize] += wt[wi as usize] * coef;
        }
    }

    /// Runs the interior-point method from its own (cold) starting point.
    pub fn solve(&self) -> IpmSolution {
        self.solve_from(None)
    }

    /// Runs the interior-point method, from `start` when given (a warm start; see
    /// [`IpmStart`]), else from the cold starting point.
    pub fn solve_from(&self, start: Option<&IpmStart>) -> IpmSolution {
        let n = self.q.len();
        let m = self.b.len();
        let st = self.settings;
        if m == 0 {
            return self.solve_unconstrained();
        }
        let mut x = vec![0.0; n];
        let (mut s, mut y) = (vec![0.0; m], vec![0.0; m]);
        let mut warmed = false;
        if let Some(w) = start.filter(|w| w.x.len() == n && w.s.len() == m && w.y.len() == m) {
            x.copy_from_slice(&w.x);
            warmed = self.warm_pairs(w, &x, &mut s, &mut y);
        }
        if !warmed && !self.cold_start(&mut x, &mut s, &mut y) {
            return stalled(x, vec![0.0; m], vec![0.0; m], 0, f64::NAN, false);
        }
        let mut r = Residuals::new(n, m);
        let mut dir = Directions::new(n, m);
        let mut sc = Scaling {
            w: Vec::new(),
            soc_w: Vec::new(),
            soc_winv: Vec::new(),
            lambda: Vec::new(),
            winv2: Vec::new(),
        };
        let mut h = self.band_p();
        for it in 0..=st.max_iter {
            self.residuals(&x, &s, &y, &mut r);
            let obj = r.obj;
            let gap_ok = r.gap <= st.tol_gap_abs || r.gap <= st.tol_gap_rel * obj.abs();
            if r.feas_p && r.feas_d && gap_ok {
                return IpmSolution {
                    status: IpmStatus::Solved,
                    x,
                    s,
                    y,
                    iterations: it,
                    objective: obj,
                };
            }
            // Primal infeasibility: the iterates' y diverge along a Farkas certificate.
            let by = dot(self.b, &y);
            if by < 0.0 && norm_inf(&r.aty) <= st.tol_infeas * -by {
                return IpmSolution {
                    status: IpmStatus::Infeasible,
                    x,
                    s,
                    y,
                    iterations: it,
                    objective: obj,
                };
            }
            let almost = r.almost;
            if it == st.max_iter {
                return stalled(x, s, y, it, obj, almost);
            }
            if !self.scaling_into(&s, &y, &mut sc) {
                return stalled(x, s, y, it, obj, almost);
            }
            h.v.copy_from_slice(&self.p_band);
            self.add_scaled_gram(&mut h, &sc);
            if !h.cholesky() {
                return stalled(x, s, y, it, obj, almost);
            }
            let alpha = self.step(&h, &sc, &r, &s, &y, &mut dir);
            if alpha.is_nan() || alpha <= 1e-12 {
                return stalled(x, s, y, it, obj, almost);
            }
            for j in 0..n {
                x[j] += alpha * dir.dx[j];
            }
            for i in 0..m {
                s[i] += alpha * dir.ds[i];
                y[i] += alpha * dir.dy[i];
            }
        }
        unreachable!()
    }

    /// No constraints: one Cholesky of P.
    fn solve_unconstrained(&self) -> IpmSolution {
        let n = self.q.len();
        let mut x = vec![0.0; n];
        let mut px = vec![0.0; n];
        let mut h = self.band_p();
        let ok = h.cholesky();
        if ok {
            x.iter_mut().zip(self.q).for_each(|(v, q)| *v = -q);
            h.solve(&mut x);
        }
        self.p_times(&x, &mut px);
        IpmSolution {
            status: if ok {
                IpmStatus::Solved
            } else {
                IpmStatus::NotConverged
            },
            objective: self.objective(&x, &px),
            x,
            s: Vec::new(),
            y: Vec::new(),
            iterations: 0,
        }
    }

    /// ½xᵀPx + qᵀx, given `px` = P x.
    fn objective(&self, x: &[f64], px: &[f64]) -> f64 {
        0.5 * dot(x, px) + dot(self.q, x)
    }

    /// The cold starting point: x from (P + AᵀA) x = −q + Aᵀb (CVXOPT's), s = b − A x shifted
    /// into the interior, y centred on s. False when P + AᵀA is not positive definite.
    fn cold_start(&self, x: &mut [f64], s: &mut [f64], y: &mut [f64]) -> bool {
        let (n, m) = (self.q.len(), self.b.len());
        let mut unit = Scaling {
            w: vec![1.0; m],
            soc_w: self.identity_blocks(),
            soc_winv: self.identity_blocks(),
            lambda: vec![1.0; m],
            winv2: Vec::new(),
        };
        unit.finish(&self.cones);
        let mut h = self.band_p();
        self.add_scaled_gram(&mut h, &unit);
        if !h.cholesky() {
            return false;
        }
        self.at_times(self.b, x);
        for j in 0..n {
            x[j] -= self.q[j];
        }
        h.solve(x);
        self.a_times(x, s);
        for r in 0..m {
            s[r] = self.b[r] - s[r];
        }
        self.shift_into_cone(s);
        // y = μ₀ s⁻¹ per cone (a perfectly centred start, s∘y = μ₀e), with μ₀ chosen so that
        // Aᵀy is of the size of the gradient P x + q it must balance: the duals of this QP
        // scale with its objective (here ~1e-3), and a unit start (CVXOPT's shift of −s) put
        // the first gap 6 decades above it and cost 20 iterations instead of 12.
        self.jordan_inverse(s, y);
        let mut px = vec![0.0; n];
        self.p_times(x, &mut px);
        let g: Vec<f64> = px.iter().zip(self.q).map(|(a, b)| a + b).collect();
        let mut aty = vec![0.0; n];
        self.at_times(y, &mut aty);
        let (gn, tn) = (norm_inf(&g), norm_inf(&aty));
        let mu0 = if gn > 0.0 && tn > 0.0 { gn / tn } else { 1.0 };
        y.iter_mut().for_each(|v| *v *= mu0);
        true
    }

    /// The residuals of (x, s, y), their norms and the termination tests that depend on them.
    fn residuals(&self, x: &[f64], s: &[f64], y: &[f64], r: &mut Residuals) {
        let (n, m) = (x.len(), s.len());
        let st = self.settings;
        self.p_times(x, &mut r.px);
        self.at_times(y, &mut r.aty);
        self.a_times(x, &mut r.ax);
        for j in 0..n {
            r.rx[j] = r.px[j] + self.q[j] + r.aty[j];
        }
        for i in 0..m {
            r.rp[i] = r.ax[i] + s[i] - self.b[i];
        }
        r.gap = dot(s, y);
        r.obj = self.objective(x, &r.px);
        let (bn, qn) = (norm_inf(self.b), norm_inf(self.q));
        // Residual norms and the scales they are measured against.
        let (pn, pscale) = (
            norm_inf(&r.rp),
            1.0 + bn.max(norm_inf(&r.ax)).max(norm_inf(s)),
        );
        let (dn, dscale) = (
            norm_inf(&r.rx),
            1.0 + qn.max(norm_inf(&r.px)).max(norm_inf(&r.aty)),
        );
        r.feas_p = pn <= st.tol_feas * pscale;
        r.feas_d = dn <= st.tol_feas * dscale;
        // Clarabel's reduced tolerances, for an iterate where the method stalls.
        let (gap, obj) = (r.gap, r.obj);
        r.almost = pn / pscale <= REDUCED_TOL_FEAS
            && dn / dscale <= REDUCED_TOL_FEAS
            && (gap <= REDUCED_TOL_GAP || gap <= REDUCED_TOL_GAP * obj.abs());
        r.refine_below = 0.01 * st.tol_feas * dscale;
    }

    /// Mehrotra's predictor–corrector step with the factor `h` of H at the scaling `sc`: the
    /// combined direction in `dir` and the step length to take along it.
    fn step(
        &self,
        h: &Band,
        sc: &Scaling,
        r: &Residuals,
        s: &[f64],
        y: &[f64],
        dir: &mut Directions,
    ) -> f64 {
        let mu = r.gap / self.degree;
        let d = dir;
        // Affine (predictor) direction: dc = −λ∘λ.
        self.jordan_square_neg(&sc.lambda, &mut d.dc);
        self.newton(
            h,
            sc,
            &r.rx,
            &r.rp,
            &d.dc,
            r.refine_below,
            &mut d.wk,
            &mut d.dxa,
            &mut d.dya,
            &mut d.dsa,
        );
        let alpha_a = self
            .max_step(s, &d.dsa)
            .min(self.max_step(y, &d.dya))
            .min(1.0);
        let sigma = (1.0 - alpha_a).powi(3);
        self.corrector_target(sc, sigma * mu, d);
        self.newton(
            h,
            sc,
            &r.rx,
            &r.rp,
            &d.dc,
            r.refine_below,
            &mut d.wk,
            &mut d.dx,
            &mut d.dy,
            &mut d.ds,
        );
        let alpha_max = self.max_step(s, &d.ds).min(self.max_step(y, &d.dy));
        (self.settings.max_step_fraction * alpha_max).min(1.0)
    }

    /// The combined direction's target: `dc = −λ∘λ − (W⁻¹Δs_a)∘(WΔy_a) + σμe` (`dc` holds
    /// −λ∘λ on entry; `sigma_mu` = σμ).
    fn corrector_target(&self, sc: &Scaling, sigma_mu: f64, d: &mut Directions) {
        self.apply_w(sc, &d.dsa, true, &mut d.ws);
        self.apply_w(sc, &d.dya, false, &mut d.wy);
        let (dc, ws, wy) = (&mut d.dc, &d.ws, &d.wy);
        for &(c, o, _) in &self.cones {
            let dim = c.dim();
            match c {
                Cone::Nonneg(_) => {
                    for r in o..o + dim {
                        dc[r] -= ws[r] * wy[r];
                        dc[r] += sigma_mu;
                    }
                }
                Cone::Soc(_) => {
                    let mut prod = [0.0; MAX_SOC];
                    jordan_prod(&ws[o..o + dim], &wy[o..o + dim], &mut prod[..dim]);
                    for i in 0..dim {
                        dc[o + i] -= prod[i];
                    }
                    dc[o] += sigma_mu;
                }
            }
        }
    }
}

/// An ended solve without a verdict: [`IpmStatus::AlmostSolved`] when the iterate meets the
/// reduced tolerances (`almost`), else [`IpmStatus::NotConverged`].
fn stalled(x: Vec<f64>, s: Vec<f64>, y: Vec<f64>, it: u32, obj: f64, almost: bool) -> IpmSolution {
    IpmSolution {
        status: if almost {
            IpmStatus::AlmostSolved
        } else {
            IpmStatus::NotConverged
        },
        x,
        s,
        y,
        iterations: it,
        objective: obj,
    }
}

/// The residuals of one iterate and the tests on them.
struct Residuals {
    /// P x, Aᵀy (n), A x (m).
    px: Vec<f64>,
    aty: Vec<f64>,
    ax: Vec<f64>,
    /// Dual residual P x + q + Aᵀy (n), primal residual A x + s − b (m).
    rx: Vec<f64>,
    rp: Vec<f64>,
    /// sᵀy and the objective.
    gap: f64,
    obj: f64,
    /// The primal and dual feasibility tests, and Clarabel's reduced tolerances.
    feas_p: bool,
    feas_d: bool,
    almost: bool,
    /// Below this dual error iterative refinement stops.
    refine_below: f64,
}

impl Residuals {
    fn new(n: usize, m: usize) -> Self {
        Residuals {
            px: vec![0.0; n],
            aty: vec![0.0; n],
            ax: vec![0.0; m],
            rx: vec![0.0; n],
            rp: vec![0.0; m],
            gap: 0.0,
            obj: 0.0,
            feas_p: false,
            feas_d: false,
            almost: false,
            refine_below: 0.0,
        }
    }
}

/// The affine and combined directions of one step, the complementarity target and scratch.
struct Directions {
    dxa: Vec<f64>,
    dya: Vec<f64>,
    dsa: Vec<f64>,
    dx: Vec<f64>,
    dy: Vec<f64>,
    ds: Vec<f64>,
    dc: Vec<f64>,
    ws: Vec<f64>,
    wy: Vec<f64>,
    wk: Work,
}

impl Directions {
    fn new(n: usize, m: usize) -> Self {
        Directions {
            dxa: vec![0.0; n],
            dya: vec![0.0; m],
            dsa: vec![0.0; m],
            dx: vec![0.0; n],
            dy: vec![0.0; m],
            ds: vec![0.0; m],
            dc: vec![0.0; m],
            ws: vec![0.0; m],
            wy: vec![0.0; m],
            wk: Work {
                u: vec![0.0; m],
                winv_u: vec![0.0; m],
                t: vec![0.0; m],
                e: vec![0.0; n],
                pdx: vec![0.0; n],
            },
        }
    }
}

#[cfg(test)]
mod tests;
