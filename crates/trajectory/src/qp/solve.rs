//! Solving the assembled cone programme: the banded interior-point method first (warm-started
//! from the previous round's iterate by row key), Clarabel where it gives no verdict or when
//! chosen; and the solution mapped back to world coefficients.

use super::constraints::ConstraintRows;
use super::model::{Entry, QpModel};
use super::{QpFailure, QpInput, QpWarmStart, RowKey};
use crate::poly::local_len;
use crate::solver::ipm::{BandedIpm, Cone, IpmSettings, IpmStart, IpmStatus};
use crate::trajectory::Segment;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// The banded solver's final (gap sᵀy, objective) and its iterate for the next warm start.
pub(super) type BandedSolution = ((f64, f64), QpWarmStart);

/// The banded solver on the rows `cr` (A = `a`): `Some((final gap, objective), iterate)` with
/// the solution in `x`, or `None` when it reached no verdict (then Clarabel); the iterations
/// are added to `iterations`.
pub(super) fn solve_banded(
    inp: &QpInput,
    model: &QpModel,
    a: &CscMatrix<f64>,
    cr: &ConstraintRows,
    x: &mut [f64],
    iterations: &mut u32,
) -> Result<Option<BandedSolution>, QpFailure> {
    let (p, q) = (&model.p, &model.q);
    let (n, mrows) = (model.n, cr.rows.b.len());
    let (rows, m_lin, n_cones) = (&cr.rows, cr.m_lin, cr.n_cones);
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
    let ipm = BandedIpm::new(p, q, a, &rows.b, &ipm_cones, settings)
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
        *iterations += sol.iterations;
        sol = ipm.solve();
    }
    *iterations += sol.iterations;
    if matches!(sol.status, IpmStatus::Solved | IpmStatus::AlmostSolved) {
        x.copy_from_slice(&sol.x);
        let final_gap = (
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
        Ok(Some((
            final_gap,
            QpWarmStart {
                x: sol.x.clone(),
                rows: keyed,
            },
        )))
    } else if sol.status == IpmStatus::Infeasible {
        Err(QpFailure::Infeasible)
    } else {
        Ok(None)
    }
}

/// Clarabel on the rows `cr` (A = `a`): the solution in `x`; the iterations are added to
/// `iterations`.
pub(super) fn solve_clarabel(
    inp: &QpInput,
    model: &QpModel,
    a: &CscMatrix<f64>,
    cr: &ConstraintRows,
    x: &mut [f64],
    iterations: &mut u32,
) -> Result<(), QpFailure> {
    let (p, q) = (&model.p, &model.q);
    let (rows, m_lin, n_cones) = (&cr.rows, cr.m_lin, cr.n_cones);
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
        let mut solver = DefaultSolver::new(p, q, a, &rows.b, &cones, settings)
            .map_err(|e| QpFailure::Solver(format!("setup: {e}")))?;
        solver.solve();
        let sol = &solver.solution;
        *iterations += sol.iterations;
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
    Ok(())
}

/// The solution `x` back in world coefficients, in powers of (t − t0) seconds.
pub(super) fn world_segments(inp: &QpInput, model: &QpModel, x: &[f64]) -> Vec<Segment> {
    let m = inp.boxes.len();
    let deg = inp.degree;
    let nl = local_len(deg);
    let bmat = &model.bmat;
    let ents = &model.ents;
    let l = inp.scale;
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
    segments
}
