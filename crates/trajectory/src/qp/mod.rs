//! The minimum-jerk QP (eqs. 5–8) assembled in closed form and solved as a cone programme:
//! by default with the banded interior-point method of [`crate::solver::ipm`], which exploits the
//! chain structure below (and hands any problem it reaches no verdict on to Clarabel), or with
//! Clarabel alone ([`QpSolver::Clarabel`]). Both take the same sparse data (P upper-triangular
//! CSC, A, b, cones), so either can check the other.
//!
//! # Parameterisation
//! Each segment k of duration T_k is a polynomial in τ = (t − t_k)/T_k of degree N, written as
//! `c = B·ℓ` with local parameters `ℓ = [p₀, T·v₀, T²·a₀, p₁, T·v₁, T²·a₁, β₀, …]`: the
//! quintic Hermite basis on the end states plus `N − 5` bubbles `τ³(1−τ)³τᵐ`
//! ([`crate::poly::local_to_monomial`]). The decision variables are the interior joints'
//! position, velocity and acceleration per axis (shared by the two segments that meet there)
//! and the bubbles, ordered along the path (per segment its bubbles, then the joint it ends
//! at), so that every segment's variables are contiguous and the Newton matrix is banded.
//! Continuity of position, velocity and acceleration (N_φ = 3) and the
//! boundary states therefore hold *by construction*: they are the equality constraints
//! `A_eq p = b_eq` of eq. 6 eliminated exactly, which leaves a smaller, better-conditioned
//! QP with inequalities only. Start and goal states are constants (rest-to-rest, or a
//! mid-course state for replanning).
//!
//! # Conditioning
//! Positions are shifted to an origin and divided by a length scale L; joint velocities and
//! accelerations are scaled by the joint's time scale θ (mean of the adjacent durations), so
//! every variable is O(1). The cost per segment is `T⁻⁵ ℓᵀBᵀQ₃Bℓ + λT(ℓᵀBᵀM₀Bℓ − 2ℓᵀBᵀm)` with
//! Q₃, M₀ the closed-form Gram matrices ([`crate::poly::gram`]) and m the closed-form moments
//! of f_d ([`crate::reference::segment_moments`]); the whole objective is divided by the largest
//! Hessian diagonal. Speed rows are divided by v_max, acceleration rows by a_max.
//!
//! # Inequalities
//! - box, on a segment flagged in `hull_boxes`: each of the N + 1 Bernstein control points
//!   `b_i` of the segment's polynomial (per axis, linear in the coefficients, [`bernstein_row`]) satisfies
//!   `x_min + δ ≤ b_i ≤ x_max − δ` (δ = [`QpInput::box_margin_um`], a margin for the solver's tolerance). A Bézier
//!   curve lies in the convex hull of its control points, so the whole segment — not only
//!   sampled points — is in its box, and no refinement is ever needed for the box. (On other
//!   segments: the same bounds at the constraint points τ below; cheaper and less
//!   conservative, the planner flags a segment only once its box check failed.)
//!
//! At constraint points τ of each segment:
//! - speed: by default the exact disc |v(τ)| ≤ v_max as a second-order cone (both solvers are
//!   conic: a quadratic objective with linear and second-order-cone constraints); or,
//!   with `polygon_sides = n > 0`, the regular n-gon inscribed in the disc,
//!   `u_i·v(τ) ≤ v_max·cos(π/n)` (loses up to 1 − cos(π/n) of the limit);
//! - acceleration: the same for |a(τ)| ≤ a_max.
//!
//! Between constraint points the limits are not assumed: [`crate::verify::verify`] samples densely and
//! the planner adds points where a check fails.
//!
//! # Rounds
//! The layout and the objective depend on the durations only: [`QpModel`] holds them and is
//! reused by every lazy round on the same durations ([`solve_with`]); each row carries a
//! [`RowKey`], so that a round can start the banded solver from the previous round's iterate
//! ([`QpWarmStart`]).

mod constraints;
mod model;
mod solve;

pub use constraints::{QpWarmStart, RowKey, bernstein_row};
pub use model::{QpModel, csc_from_triplets};

use crate::corridor::safe_box::SafeBox;
use crate::settings::Limits;
pub use crate::settings::QpSolver;
use crate::trajectory::{State, Trajectory};
use constraints::constraint_rows;
use helinav_core::Vec2;
use solve::{solve_banded, solve_clarabel, world_segments};

/// Constraint kind bit: x ≥ the box's `x_min`.
pub const BOX_X_MIN: u8 = 1;
/// Constraint kind bit: x ≤ the box's `x_max`.
pub const BOX_X_MAX: u8 = 2;
/// Constraint kind bit: y ≥ the box's `y_min`.
pub const BOX_Y_MIN: u8 = 4;
/// Constraint kind bit: y ≤ the box's `y_max`.
pub const BOX_Y_MAX: u8 = 8;
/// Constraint kind bits: position inside the segment's box (all four sides).
pub const BOX: u8 = BOX_X_MIN | BOX_X_MAX | BOX_Y_MIN | BOX_Y_MAX;
/// Constraint kind bit: speed limit.
pub const SPEED: u8 = 16;
/// Constraint kind bit: acceleration limit.
pub const ACCEL: u8 = 32;

/// Everything one QP solve needs.
#[derive(Debug, Clone)]
pub struct QpInput<'a> {
    /// Degree N per axis (5..=9).
    pub degree: usize,
    /// One box per segment, µm.
    pub boxes: &'a [SafeBox],
    /// One duration per segment, s.
    pub durations: &'a [f64],
    /// State at t = 0.
    pub start: State,
    /// State at the end (rest at the goal).
    pub goal: State,
    /// λ of eq. 8, s⁻⁶.
    pub lambda: f64,
    /// Per segment, `[x, y]` moments ∫₀¹ τʲ f̂_d dτ in scaled units (origin, scale below).
    pub moments: &'a [[Vec<f64>; 2]],
    /// Origin of the scaled coordinates, µm.
    pub origin: Vec2,
    /// Length scale L, µm.
    pub scale: f64,
    /// Speed and acceleration limits.
    pub limits: Limits,
    /// 0: speed and acceleration limits as exact second-order cones; n ≥ 4: as the inscribed
    /// regular n-gon.
    pub polygon_sides: usize,
    /// Per segment: constraint points `(τ, kinds)`, kinds a mask of [`BOX`], [`SPEED`],
    /// [`ACCEL`].
    pub points: &'a [Vec<(f64, u8)>],
    /// Box rows are tightened by this margin δ, µm (at most a quarter of the box's width or of
    /// its overlap with a neighbour), so that the solver's tolerance and the curve between
    /// constraint points stay inside. The planner passes `qp_box_margin_um` (default 0.05).
    pub box_margin_um: f64,
    /// Speed and acceleration rows are tightened by this fraction of the limit (same purpose).
    /// The planner passes `qp_limit_margin_rel` (default 1e-4).
    pub limit_margin_rel: f64,
    /// Relative and absolute optimality-gap tolerance given to the solver (Clarabel's default
    /// is 1e-8).
    pub tol_gap: f64,
    /// Clarabel's iterative refinement of each KKT solve (its default on). Off, every
    /// interior-point iteration is ~30 % cheaper here; the termination tests (gap, primal and
    /// dual residuals) are computed from the unrefined iterates all the same. A solve that
    /// ends without a solution (infeasibility included) is repeated with refinement.
    pub iterative_refinement: bool,
    /// Which solver runs first ([`QpSolver`]).
    pub solver: QpSolver,
    /// A warm start for the banded solver from an earlier solve on the same durations (rows
    /// are matched by [`RowKey`]; new rows start centred). Ignored by Clarabel.
    pub warm: Option<&'a QpWarmStart>,
    /// Per segment (empty = none): when true, the segment's N + 1 Bernstein (Bézier) control
    /// points are constrained to its box: by the convex-hull property the *whole* segment then
    /// stays in the box, and its [`BOX`] bits in `points` are ignored.
    pub hull_boxes: &'a [bool],
}

/// A solved QP.
#[derive(Debug, Clone)]
pub struct QpOutput {
    /// The trajectory (coefficients in world µm and s).
    pub trajectory: Trajectory,
    /// Number of decision variables.
    pub variables: usize,
    /// Number of inequality rows.
    pub constraints: usize,
    /// Solver iterations.
    pub iterations: u32,
    /// Wall time in the solver (setup + solve), s.
    pub solver_s: f64,
    /// True when the banded solver gave no verdict and Clarabel solved the problem instead.
    pub clarabel_fallback: bool,
    /// The banded solver's final iterate, for a warm start of the next solve (None after
    /// Clarabel).
    pub warm: Option<QpWarmStart>,
    /// The banded solver's final gap sᵀy and objective (scaled units; NaN after Clarabel):
    /// whether the solution already meets a tighter gap tolerance.
    pub final_gap: (f64, f64),
}

/// Why a solve produced no trajectory.
#[derive(Debug, Clone, PartialEq)]
pub enum QpFailure {
    /// The constraints cannot all hold (the solver's certificate, or a constant row violated).
    Infeasible,
    /// The solver stopped for another reason.
    Solver(String),
}

/// Assembles and solves the QP.
pub fn solve(inp: &QpInput) -> Result<QpOutput, QpFailure> {
    solve_with(inp, &QpModel::new(inp))
}

/// Assembles the inequalities of `inp` and solves the QP with the objective of `model`
/// (which must have been built from the same durations, states, λ and moments), in three
/// steps: the rows, the solve (the banded solver and, where it gives no verdict, Clarabel),
/// the solution back in world coefficients.
pub fn solve_with(inp: &QpInput, model: &QpModel) -> Result<QpOutput, QpFailure> {
    let m = inp.boxes.len();
    assert!(m >= 1 && inp.durations.len() == m && inp.points.len() == m);
    let n = model.n;
    let cr = constraint_rows(inp, model);
    let mrows = cr.rows.b.len();
    let mut x = vec![0.0; n];
    let mut iterations = 0;
    let mut solver_s = 0.0;
    let mut clarabel_fallback = false;
    let mut warm_out = None;
    let mut final_gap = (f64::NAN, f64::NAN);
    if n > 0 {
        let rows = &cr.rows;
        let a = csc_from_triplets(mrows, n, &rows.ri, &rows.ci, &rows.v);
        let t0 = std::time::Instant::now();
        let mut solved = false;
        if inp.solver == QpSolver::Banded {
            match solve_banded(inp, model, &a, &cr, &mut x, &mut iterations)? {
                Some((gap, warm)) => {
                    solved = true;
                    final_gap = gap;
                    warm_out = Some(warm);
                }
                None => clarabel_fallback = true,
            }
        }
        if !solved {
            solve_clarabel(inp, model, &a, &cr, &mut x, &mut iterations)?;
        }
        solver_s = t0.elapsed().as_secs_f64();
    }
    Ok(QpOutput {
        trajectory: Trajectory {
            segments: world_segments(inp, model, &x),
        },
        variables: n,
        constraints: mrows,
        iterations,
        solver_s,
        clarabel_fallback,
        warm: warm_out,
        final_gap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::horner;
    use clarabel::algebra::CscMatrix;

    #[test]
    fn csc_from_triplets_matches_clarabel() {
        // Unsorted triplets with repeats, an empty column and an empty row.
        let ri = vec![3, 0, 2, 0, 3, 1, 0, 4, 2, 3];
        let ci = vec![0, 2, 0, 2, 4, 1, 0, 4, 2, 0];
        let v = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
        let a = csc_from_triplets(6, 5, &ri, &ci, &v);
        let b = CscMatrix::new_from_triplets(6, 5, ri, ci, v);
        assert_eq!(a.colptr, b.colptr);
        assert_eq!(a.rowval, b.rowval);
        assert_eq!(a.nzval, b.nzval);
        assert_eq!((a.m, a.n), (6, 5));
    }

    #[test]
    fn bernstein_rows_reproduce_the_polynomial() {
        // Σ b_i·C(N,i)·τⁱ(1−τ)^{N−i} must equal Σ c_j τʲ for any coefficients.
        let c = [0.3, -1.0, 2.0, 0.5, -0.25, 0.125, 0.7, -0.4];
        let n = c.len() - 1;
        let b: Vec<f64> = (0..=n)
            .map(|i| bernstein_row(n, i).iter().zip(&c).map(|(r, v)| r * v).sum())
            .collect();
        let binom = |n: usize, k: usize| -> f64 {
            (0..k).fold(1.0, |acc, t| acc * (n - t) as f64 / (t + 1) as f64)
        };
        for s in 0..=20 {
            let tau = s as f64 / 20.0;
            let bez: f64 = (0..=n)
                .map(|i| b[i] * binom(n, i) * tau.powi(i as i32) * (1.0 - tau).powi((n - i) as i32))
                .sum();
            assert!((bez - horner(&c, tau)).abs() < 1e-12, "τ = {tau}");
        }
        // End control points are the end values.
        assert!((b[0] - c[0]).abs() < 1e-15);
        assert!((b[n] - c.iter().sum::<f64>()).abs() < 1e-12);
    }
}
