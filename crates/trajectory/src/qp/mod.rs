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

use crate::corridor::safe_box::SafeBox;
use crate::poly::{basis_row, congruence, gram, local_len, local_to_monomial, row_times};
use crate::settings::Limits;
pub use crate::settings::QpSolver;
use crate::solver::ipm::{BandedIpm, Cone, IpmSettings, IpmStart, IpmStatus};
use crate::trajectory::{Segment, State, Trajectory};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use helinav_core::Vec2;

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

/// Row `r` with `r·c = b_i`, the i-th Bernstein control point of the degree-`degree`
/// polynomial with monomial coefficients `c` on τ ∈ [0, 1]:
/// `b_i = Σ_{j ≤ i} C(i, j)/C(N, j) · c_j`.
pub fn bernstein_row(degree: usize, i: usize) -> Vec<f64> {
    let binom = |n: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, t| acc * (n - t) as f64 / (t + 1) as f64)
    };
    (0..=degree)
        .map(|j| {
            if j <= i {
                binom(i, j) / binom(degree, j)
            } else {
                0.0
            }
        })
        .collect()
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

#[derive(Debug, Clone, Copy)]
enum Entry {
    Var(usize, f64),
    Const(f64),
}

/// Variable order along the path, so that every segment's variables are contiguous and the
/// Newton matrix is banded ([`crate::solver::ipm`]): for each segment k its bubbles (x then y), then the
/// joint k + 1 if interior (x: p, v, a; y: p, v, a).
struct Layout {
    nb: usize,
}

impl Layout {
    fn stride(&self) -> usize {
        2 * self.nb + 6
    }
    fn len(&self, m: usize) -> usize {
        m * 2 * self.nb + 6 * (m - 1)
    }
    fn joint(&self, axis: usize, i: usize, what: usize) -> usize {
        (i - 1) * self.stride() + 2 * self.nb + 3 * axis + what
    }
    fn bubble(&self, axis: usize, k: usize, b: usize) -> usize {
        k * self.stride() + axis * self.nb + b
    }
}

fn entries(inp: &QpInput, lay: &Layout, k: usize, axis: usize) -> Vec<Entry> {
    let t = inp.durations;
    let tk = t[k];
    let l = inp.scale;
    let o = inp.origin[axis];
    let mut e = Vec::with_capacity(6 + lay.nb);
    for (end, i) in [(0usize, k), (1usize, k + 1)] {
        let fixed = if end == 0 && i == 0 {
            Some(inp.start)
        } else if end == 1 && i == inp.boxes.len() {
            Some(inp.goal)
        } else {
            None
        };
        match fixed {
            Some(s) => {
                e.push(Entry::Const((s.p[axis] - o) / l));
                e.push(Entry::Const(tk * s.v[axis] / l));
                e.push(Entry::Const(tk * tk * s.a[axis] / l));
            }
            None => {
                let theta = 0.5 * (t[i - 1] + t[i]);
                let r = tk / theta;
                e.push(Entry::Var(lay.joint(axis, i, 0), 1.0));
                e.push(Entry::Var(lay.joint(axis, i, 1), r));
                e.push(Entry::Var(lay.joint(axis, i, 2), r * r));
            }
        }
    }
    for b in 0..lay.nb {
        e.push(Entry::Var(lay.bubble(axis, k, b), 1.0));
    }
    e
}

/// The identity of one inequality row: which segment, which constraint point τ (its bits),
/// which kind ([`BOX_X_MIN`] … [`ACCEL`], or a hull row), and which row of the kind (polygon
/// side, cone row, Bernstein index). Rows keep their keys from one lazy round to the next, so
/// a solve can start from the previous round's slacks and duals ([`QpWarmStart`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct RowKey {
    segment: u32,
    tau_bits: u64,
    kind: u8,
    sub: u8,
}

impl RowKey {
    fn with_sub(mut self, sub: u8) -> Self {
        self.sub = sub;
        self
    }
}

/// What a solve leaves for the next one on the same durations: the scaled decision variables
/// and, per row key, the slack and the dual of the interior-point iterate.
#[derive(Debug, Clone, Default)]
pub struct QpWarmStart {
    /// Decision variables (scaled units of [`solve`]).
    pub x: Vec<f64>,
    /// (row key, slack s, dual y), sorted by key.
    pub rows: Vec<(RowKey, f64, f64)>,
}

/// Accumulates inequality rows `Σ coef·z ≤ rhs − const`, or cone rows `s = b − A·z`.
struct Rows {
    ri: Vec<usize>,
    ci: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
    scratch: Vec<(usize, f64)>,
    /// The identity of each row (for warm starts across rounds).
    keys: Vec<RowKey>,
    /// The key the next pushed row gets (its last field is set per row).
    key: RowKey,
}

impl Rows {
    fn push(&mut self, terms: &[(&[Entry], &[f64], f64)], rhs: f64) {
        self.scratch.clear();
        let mut cst = 0.0;
        for (ents, coefs, mult) in terms {
            for (e, c) in ents.iter().zip(coefs.iter()) {
                let c = c * mult;
                if c == 0.0 {
                    continue;
                }
                match *e {
                    Entry::Var(i, s) => self.scratch.push((i, c * s)),
                    Entry::Const(v) => cst += c * v,
                }
            }
        }
        if self.scratch.is_empty() {
            // A row on fixed states only (start or goal): nothing to optimise. Start and goal
            // lie in their boxes by construction (possibly on an edge, inside the margin δ) and
            // their speed and acceleration are validated by the planner; verification checks
            // them again.
            return;
        }
        let row = self.b.len();
        for &(i, c) in &self.scratch {
            self.ri.push(row);
            self.ci.push(i);
            self.v.push(c);
        }
        self.b.push(rhs - cst);
        self.keys.push(self.key);
    }

    /// Pushes a second-order cone `‖(v_x, v_y)‖ ≤ 1` with `v_x`, `v_y` given as terms; skipped
    /// (returns false) when both are constant.
    fn push_cone(&mut self, vx: (&[Entry], &[f64], f64), vy: (&[Entry], &[f64], f64)) -> bool {
        let has_var = |(ents, coefs, _): &(&[Entry], &[f64], f64)| {
            ents.iter()
                .zip(coefs.iter())
                .any(|(e, c)| *c != 0.0 && matches!(e, Entry::Var(..)))
        };
        if !has_var(&vx) && !has_var(&vy) {
            return false;
        }
        self.b.push(1.0);
        self.keys.push(self.key.with_sub(0));
        for (sub, (ents, coefs, mult)) in [vx, vy].into_iter().enumerate() {
            let row = self.b.len();
            let mut cst = 0.0;
            for (e, c) in ents.iter().zip(coefs.iter()) {
                let c = c * mult;
                if c == 0.0 {
                    continue;
                }
                match *e {
                    Entry::Var(i, s) => {
                        self.ri.push(row);
                        self.ci.push(i);
                        self.v.push(-c * s);
                    }
                    Entry::Const(v) => cst += c * v,
                }
            }
            self.b.push(cst);
            self.keys.push(self.key.with_sub(sub as u8 + 1));
        }
        true
    }
}

/// The `m × n` compressed-sparse-column matrix of the triplets `(ri, ci, v)`, repeated
/// entries summed: a counting sort by column and an insertion sort of each (short) column
/// (what `CscMatrix::new_from_triplets` does with a general sort, ~10× the work here).
pub fn csc_from_triplets(
    m: usize,
    n: usize,
    ri: &[usize],
    ci: &[usize],
    v: &[f64],
) -> CscMatrix<f64> {
    let mut colptr = vec![0usize; n + 1];
    for &c in ci {
        colptr[c + 1] += 1;
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    let mut next = colptr.clone();
    let mut rows = vec![0usize; v.len()];
    let mut vals = vec![0.0f64; v.len()];
    for ((&r, &c), &x) in ri.iter().zip(ci).zip(v) {
        let k = next[c];
        rows[k] = r;
        vals[k] = x;
        next[c] += 1;
    }
    // Sort each column by row and merge repeats, compacting in place.
    let mut out_ptr = vec![0usize; n + 1];
    let mut w = 0usize;
    for c in 0..n {
        let (lo, hi) = (colptr[c], colptr[c + 1]);
        for i in lo + 1..hi {
            let (r, x) = (rows[i], vals[i]);
            let mut j = i;
            while j > lo && rows[j - 1] > r {
                rows[j] = rows[j - 1];
                vals[j] = vals[j - 1];
                j -= 1;
            }
            rows[j] = r;
            vals[j] = x;
        }
        let start = w;
        for i in lo..hi {
            if w > start && rows[w - 1] == rows[i] {
                vals[w - 1] += vals[i];
            } else {
                rows[w] = rows[i];
                vals[w] = vals[i];
                w += 1;
            }
        }
        out_ptr[c + 1] = w;
    }
    rows.truncate(w);
    vals.truncate(w);
    CscMatrix::new(m, n, out_ptr, rows, vals)
}

/// The part of the QP that depends on the durations, not on the constraint points: the
/// variable layout, each segment's local-parameter map and the objective (P upper-triangular
/// CSC and q, scaled). Built once per set of durations and reused by every lazy round.
#[derive(Debug, Clone)]
pub struct QpModel {
    n: usize,
    bmat: Vec<Vec<f64>>,
    ents: Vec<[Vec<Entry>; 2]>,
    p: CscMatrix<f64>,
    q: Vec<f64>,
}

impl QpModel {
    /// Builds the model of `inp` (its points, boxes and limits are not read).
    pub fn new(inp: &QpInput) -> QpModel {
        let m = inp.boxes.len();
        assert!(m >= 1 && inp.durations.len() == m);
        let deg = inp.degree;
        let nl = local_len(deg);
        let lay = Layout { nb: deg - 5 };
        let n = lay.len(m);
        let bmat = local_to_monomial(deg);
        let bqb = congruence(&bmat, &gram(deg, 3));
        let bmb = congruence(&bmat, &gram(deg, 0));

        let ents: Vec<[Vec<Entry>; 2]> = (0..m)
            .map(|k| [entries(inp, &lay, k, 0), entries(inp, &lay, k, 1)])
            .collect();

        // Objective.
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        let mut q = vec![0.0; n];
        for k in 0..m {
            let tk = inp.durations[k];
            let wj = tk.powi(-5);
            let wl = inp.lambda * tk;
            for axis in 0..2 {
                let e = &ents[k][axis];
                let g: Vec<f64> = if wl > 0.0 {
                    row_times(&inp.moments[k][axis], &bmat)
                        .iter()
                        .map(|v| -2.0 * wl * v)
                        .collect()
                } else {
                    vec![0.0; nl]
                };
                for a in 0..nl {
                    let Entry::Var(ia, sa) = e[a] else { continue };
                    q[ia] += g[a] * sa;
                    for b in 0..nl {
                        let kab = wj * bqb[a][b] + wl * bmb[a][b];
                        match e[b] {
                            Entry::Var(ib, sb) => {
                                if ia <= ib {
                                    pi.push(ia);
                                    pj.push(ib);
                                    pv.push(2.0 * kab * sa * sb);
                                }
                            }
                            Entry::Const(cb) => q[ia] += 2.0 * kab * sa * cb,
                        }
                    }
                }
            }
        }
        // The objective divided by its largest Hessian diagonal.
        let mut diag = vec![0.0f64; n];
        for ((&i, &j), &v) in pi.iter().zip(&pj).zip(&pv) {
            if i == j {
                diag[i] += v;
            }
        }
        let dmax = diag.iter().fold(0.0f64, |a, &d| a.max(d.abs()));
        let norm = if dmax > 0.0 { 1.0 / dmax } else { 1.0 };
        pv.iter_mut().for_each(|v| *v *= norm);
        q.iter_mut().for_each(|v| *v *= norm);
        let p = csc_from_triplets(n, n, &pi, &pj, &pv);
        QpModel {
            n,
            bmat,
            ents,
            p,
            q,
        }
    }
}

/// Assembles and solves the QP.
pub fn solve(inp: &QpInput) -> Result<QpOutput, QpFailure> {
    solve_with(inp, &QpModel::new(inp))
}

/// Assembles the inequalities of `inp` and solves the QP with the objective of `model`
/// (which must have been built from the same durations, states, λ and moments).
pub fn solve_with(inp: &QpInput, model: &QpModel) -> Result<QpOutput, QpFailure> {
    let m = inp.boxes.len();
    assert!(m >= 1 && inp.durations.len() == m && inp.points.len() == m);
    let deg = inp.degree;
    let nl = local_len(deg);
    let n = model.n;
    let bmat = &model.bmat;
    let ents = &model.ents;
    let (p, q) = (&model.p, &model.q);
    let l = inp.scale;

    // Inequalities.
    let new_rows = || Rows {
        ri: Vec::new(),
        ci: Vec::new(),
        v: Vec::new(),
        b: Vec::new(),
        scratch: Vec::new(),
        keys: Vec::new(),
        key: RowKey::default(),
    };
    let mut rows = new_rows();
    let mut soc = new_rows();
    let mut n_cones = 0usize;
    let ns = inp.polygon_sides;
    let h = (std::f64::consts::PI / ns.max(1) as f64).cos() * (1.0 - inp.limit_margin_rel);
    let dirs: Vec<(f64, f64)> = (0..ns)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / ns as f64;
            (a.cos(), a.sin())
        })
        .collect();
    // Margin δ per box and axis: `box_margin_um`, but never more than a quarter of the box's width or
    // of its overlap with a neighbour (so a thin overlap stays feasible).
    let margins: Vec<[f64; 2]> = (0..m)
        .map(|k| {
            let b = &inp.boxes[k];
            let mut w = [b.width(), b.height()];
            for nb in [k.checked_sub(1), (k + 1 < m).then_some(k + 1)]
                .into_iter()
                .flatten()
            {
                if let Some(x) = b.intersection(&inp.boxes[nb]) {
                    w[0] = w[0].min(x.width());
                    w[1] = w[1].min(x.height());
                }
            }
            let d = inp.box_margin_um;
            [d.min(0.25 * w[0]), d.min(0.25 * w[1])]
        })
        .collect();
    for k in 0..m {
        let tk = inp.durations[k];
        let bx = &inp.boxes[k];
        let lo = [bx.x_min, bx.y_min];
        let hi = [bx.x_max, bx.y_max];
        let hull = inp.hull_boxes.get(k).copied().unwrap_or(false);
        if hull {
            for i in 0..=deg {
                let r = row_times(&bernstein_row(deg, i), bmat);
                for axis in 0..2 {
                    rows.key = RowKey {
                        segment: k as u32,
                        tau_bits: u64::MAX,
                        kind: 64 + axis as u8,
                        sub: i as u8,
                    };
                    let delta = margins[k][axis];
                    let up = (hi[axis] - delta - inp.origin[axis]) / l;
                    let dn = (lo[axis] + delta - inp.origin[axis]) / l;
                    rows.push(&[(&ents[k][axis], &r, 1.0)], up);
                    rows.key.kind += 2;
                    rows.push(&[(&ents[k][axis], &r, -1.0)], -dn);
                }
            }
        }
        for &(tau, mask) in &inp.points[k] {
            if mask & BOX != 0 && !hull {
                let r = row_times(&basis_row(deg, 0, tau), bmat);
                for axis in 0..2 {
                    let (bit_lo, bit_hi) = if axis == 0 {
                        (BOX_X_MIN, BOX_X_MAX)
                    } else {
                        (BOX_Y_MIN, BOX_Y_MAX)
                    };
                    let delta = margins[k][axis];
                    let key = |kind: u8| RowKey {
                        segment: k as u32,
                        tau_bits: tau.to_bits(),
                        kind,
                        sub: 0,
                    };
                    if mask & bit_hi != 0 {
                        let up = (hi[axis] - delta - inp.origin[axis]) / l;
                        rows.key = key(bit_hi);
                        rows.push(&[(&ents[k][axis], &r, 1.0)], up);
                    }
                    if mask & bit_lo != 0 {
                        let dn = (lo[axis] + delta - inp.origin[axis]) / l;
                        rows.key = key(bit_lo);
                        rows.push(&[(&ents[k][axis], &r, -1.0)], -dn);
                    }
                }
            }
            for (bit, deriv, limit) in [
                (SPEED, 1usize, inp.limits.speed_um_s),
                (ACCEL, 2usize, inp.limits.accel_um_s2),
            ] {
                if mask & bit == 0 {
                    continue;
                }
                let r = row_times(&basis_row(deg, deriv, tau), bmat);
                let f = l / (tk.powi(deriv as i32) * limit);
                let key = RowKey {
                    segment: k as u32,
                    tau_bits: tau.to_bits(),
                    kind: bit,
                    sub: 0,
                };
                soc.key = key;
                if ns == 0 {
                    // Exact disc, shrunk by `limit_margin_rel` so that the solver's tolerance and
                    // the curve between constraint points stay inside the limit.
                    let g = f / (1.0 - inp.limit_margin_rel);
                    if soc.push_cone((&ents[k][0], &r, g), (&ents[k][1], &r, g)) {
                        n_cones += 1;
                    }
                } else {
                    for (side, &(cx, cy)) in dirs.iter().enumerate() {
                        rows.key = key.with_sub(side as u8);
                        rows.push(&[(&ents[k][0], &r, f * cx), (&ents[k][1], &r, f * cy)], h);
                    }
                }
            }
        }
    }
    let m_lin = rows.b.len();
    let mrows = m_lin + soc.b.len();
    rows.ri.extend(soc.ri.iter().map(|r| r + m_lin));
    rows.ci.extend(soc.ci);
    rows.v.extend(soc.v);
    rows.b.extend(soc.b);
    rows.keys.extend(soc.keys);

    let mut x = vec![0.0; n];
    let mut iterations = 0;
    let mut solver_s = 0.0;
    let mut clarabel_fallback = false;
    let mut warm_out = None;
    let mut final_gap = (f64::NAN, f64::NAN);
    if n > 0 {
        let a = csc_from_triplets(mrows, n, &rows.ri, &rows.ci, &rows.v);
        let t0 = std::time::Instant::now();
        let mut solved = false;
        if inp.solver == QpSolver::Banded {
            let ipm_cones: Vec<Cone> = (m_lin > 0)
                .then_some(Cone::Nonneg(m_lin))
                .into_iter()
                .chain((0..n_cones).map(|_| Cone::Soc(3)))
                .collect();
            let settings = IpmSettings {
                tol_gap_abs: inp.tol_gap,
                tol_gap_rel: inp.tol_gap,
                ..IpmSettings::default()
            };
            let ipm = BandedIpm::new(p, q, &a, &rows.b, &ipm_cones, settings)
                .map_err(|e| QpFailure::Solver(format!("banded IPM: {e}")))?;
            let start = inp.warm.filter(|w| w.x.len() == n).map(|w| {
                let (mut ws, mut wy) = (vec![f64::NAN; mrows], vec![f64::NAN; mrows]);
                for (r, key) in rows.keys.iter().enumerate() {
                    if let Ok(i) = w.rows.binary_search_by(|e| e.0.cmp(key)) {
                        ws[r] = w.rows[i].1;
                        wy[r] = w.rows[i].2;
                    }
                }
                IpmStart {
                    x: w.x.clone(),
                    s: ws,
                    y: wy,
                }
            });
            let mut sol = ipm.solve_from(start.as_ref());
            if sol.status == IpmStatus::NotConverged && start.is_some() {
                // A warm start that did not work out: the cold start before Clarabel.
                iterations += sol.iterations;
                sol = ipm.solve();
            }
            iterations += sol.iterations;
            if matches!(sol.status, IpmStatus::Solved | IpmStatus::AlmostSolved) {
                x.copy_from_slice(&sol.x);
                solved = true;
                final_gap = (
                    sol.s.iter().zip(&sol.y).map(|(a, b)| a * b).sum(),
                    sol.objective,
                );
                let mut keyed: Vec<(RowKey, f64, f64)> = rows
                    .keys
                    .iter()
                    .zip(sol.s.iter().zip(&sol.y))
                    .map(|(k, (s, y))| (*k, *s, *y))
                    .collect();
                keyed.sort_unstable_by_key(|e| e.0);
                warm_out = Some(QpWarmStart {
                    x: sol.x.clone(),
                    rows: keyed,
                });
            } else if sol.status == IpmStatus::Infeasible {
                return Err(QpFailure::Infeasible);
            } else {
                clarabel_fallback = true;
            }
        }
        if !solved {
            let mut cones: Vec<SupportedConeT<f64>> = Vec::with_capacity(1 + n_cones);
            if m_lin > 0 {
                cones.push(SupportedConeT::NonnegativeConeT(m_lin));
            }
            cones.extend((0..n_cones).map(|_| SupportedConeT::SecondOrderConeT(3)));
            // Without iterative refinement first (when so configured); if Clarabel then stops
            // for any reason but a solution (an infeasibility certificate included: without
            // refinement it was seen to certify a feasible problem), the same problem again
            // with it.
            let mut refine = inp.iterative_refinement;
            loop {
                let settings = DefaultSettingsBuilder::default()
                    .verbose(false)
                    .max_iter(200)
                    .tol_gap_abs(inp.tol_gap)
                    .tol_gap_rel(inp.tol_gap)
                    .iterative_refinement_enable(refine)
                    .build()
                    .map_err(|e| QpFailure::Solver(format!("settings: {e:?}")))?;
                let mut solver = DefaultSolver::new(p, q, &a, &rows.b, &cones, settings)
                    .map_err(|e| QpFailure::Solver(format!("setup: {e}")))?;
                solver.solve();
                let sol = &solver.solution;
                iterations += sol.iterations;
                match sol.status {
                    SolverStatus::Solved | SolverStatus::AlmostSolved => {
                        x.copy_from_slice(&sol.x);
                        break;
                    }
                    _ if !refine => refine = true,
                    SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                        return Err(QpFailure::Infeasible);
                    }
                    other => return Err(QpFailure::Solver(format!("{other:?}"))),
                }
            }
        }
        solver_s = t0.elapsed().as_secs_f64();
    }

    // Back to world coefficients in powers of (t − t0) seconds.
    let mut segments = Vec::with_capacity(m);
    let mut t0 = 0.0;
    for k in 0..m {
        let tk = inp.durations[k];
        let mut coefs: [Vec<f64>; 2] = [vec![0.0; deg + 1], vec![0.0; deg + 1]];
        for axis in 0..2 {
            let lv: Vec<f64> = ents[k][axis]
                .iter()
                .map(|e| match *e {
                    Entry::Var(i, s) => x[i] * s,
                    Entry::Const(c) => c,
                })
                .collect();
            for (j, out) in coefs[axis].iter_mut().enumerate() {
                let c: f64 = (0..nl).map(|e| bmat[j][e] * lv[e]).sum();
                *out = l * c / tk.powi(j as i32);
            }
            coefs[axis][0] += inp.origin[axis];
        }
        let [coef_x, coef_y] = coefs;
        segments.push(Segment {
            t0,
            t1: t0 + tk,
            coef_x,
            coef_y,
        });
        t0 += tk;
    }
    Ok(QpOutput {
        trajectory: Trajectory { segments },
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
