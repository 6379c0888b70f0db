//! The pipeline after the global path: corridors → time allocation → QP → dense verification,
//! with constraint refinement and bounded time lengthening. Never returns an unverified
//! trajectory.

use crate::corridor::obstacles::ObstacleIndex;
use crate::corridor::safe_box::SafeBox;
use crate::corridor::{Corridor, build_corridor};
use crate::error::TrajectoryError;
use crate::profile::SpeedProfile;
use crate::qp::{
    self, ACCEL, BOX, BOX_X_MAX, BOX_X_MIN, BOX_Y_MAX, BOX_Y_MIN, QpFailure, QpInput, QpModel,
    QpOutput, QpWarmStart, SPEED,
};
use crate::reference::segment_moments;
use crate::settings::{Limits, QpSolver, TrajectorySettings};
use crate::trajectory::{Segment, State, Trajectory};
use crate::verify::screen::{NearBand, screen};
use crate::verify::{VerifyReport, Violation, ViolationKind, verify};
use helinav_core::{Shape, Vec2};
use helinav_planning::OccupancyGrid;
use std::time::Instant;

/// `τ` and the midpoints between it and its neighbouring constraint points (0 and 1 when it has
/// none on a side).
fn bracket(pts: &[(f64, u8)], tau: f64) -> [f64; 3] {
    let below = pts
        .iter()
        .map(|p| p.0)
        .filter(|&t| t < tau - 1e-9)
        .fold(0.0f64, f64::max);
    let above = pts
        .iter()
        .map(|p| p.0)
        .filter(|&t| t > tau + 1e-9)
        .fold(1.0f64, f64::min);
    [tau, 0.5 * (below + tau), 0.5 * (tau + above)]
}

/// Constrains a violated `tau` with kind bits `bit`: at `tau` and, with `bracketed`, at the
/// midpoints to its neighbouring constraint points (the peak between points moves when one
/// point is added; bracketing it converges in fewer solves). True when something changed.
fn add_violated(pts: &mut Vec<(f64, u8)>, tau: f64, bit: u8, bracketed: bool) -> bool {
    let taus = if bracketed {
        bracket(pts, tau).to_vec()
    } else {
        vec![tau]
    };
    let mut added = false;
    for t in taus {
        added |= add_point(pts, t, bit, 1e-9);
    }
    added
}

/// Adds kind bits `bit` at `tau`, unless a point within `dedup` already carries them all; an
/// existing point within 1e-9 gets the bits added. True when something changed.
fn add_point(pts: &mut Vec<(f64, u8)>, tau: f64, bit: u8, dedup: f64) -> bool {
    if pts
        .iter()
        .any(|&(t, b)| (t - tau).abs() <= dedup && b & bit == bit)
    {
        return false;
    }
    if let Some(p) = pts.iter_mut().find(|(t, _)| (t - tau).abs() < 1e-9) {
        p.1 |= bit;
    } else {
        pts.push((tau, bit));
    }
    true
}

/// How a plan was obtained (for logs, benchmarks and docs/trajectory.md's figures).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanReport {
    /// QP solves run (all retries and refinements included).
    pub solves: usize,
    /// Refinement rounds that added constraint points.
    pub refinements: usize,
    /// Times the lazy constraint points were abandoned for the fixed grid at the same durations
    /// (an infeasible or failed QP, or refinement without a verified trajectory): lazy points
    /// never lengthen the durations themselves.
    pub lazy_fallbacks: usize,
    /// Solves the banded solver handed to Clarabel (no verdict from it: see
    /// [`crate::settings::QpSolver::Banded`]).
    pub clarabel_fallbacks: usize,
    /// Times all durations were lengthened.
    pub time_retries: usize,
    /// Final factor on the allocated durations.
    pub time_scale: f64,
    /// Decision variables of the last QP.
    pub variables: usize,
    /// Inequality rows of the last QP.
    pub constraints: usize,
    /// Solver iterations of the last QP.
    pub iterations: u32,
    /// Every solve in order: (inequality rows, solver iterations, time in the solver s).
    pub solve_log: Vec<(usize, u32, f64)>,
    /// Time spent building corridors, s.
    pub corridor_s: f64,
    /// Time spent inside the QP solver (all solves), s.
    pub solver_s: f64,
    /// Time spent assembling QPs outside the solver (all solves), s.
    pub assembly_s: f64,
    /// Time spent verifying (all passes), s.
    pub verify_s: f64,
    /// The final verification.
    pub verification: VerifyReport,
}

/// A verified trajectory and what it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedTrajectory {
    /// The global path the corridor covers, µm (start first, goal last).
    pub waypoints_um: Vec<Vec2>,
    /// One box per segment, µm.
    pub boxes: Vec<SafeBox>,
    /// Clearance each box keeps from the true obstacles, µm.
    pub box_clearance_um: Vec<f64>,
    /// The trajectory (eq. 5), starting at t = 0.
    pub trajectory: Trajectory,
    /// The limits it satisfies.
    pub limits: Limits,
    /// Clearance it was verified to keep, µm (inflation radius − tolerance).
    pub required_clearance_um: f64,
    /// Statistics.
    pub report: PlanReport,
}

impl PlannedTrajectory {
    /// The segments (coefficient order: see [`Segment`]).
    pub fn segments(&self) -> &[Segment] {
        &self.trajectory.segments
    }

    /// State at time `t` (s), clamped to the trajectory.
    pub fn eval(&self, t: f64) -> State {
        self.trajectory.eval(t)
    }

    /// Samples every `dt` s as `[t, x, y, vx, vy, ax, ay]`.
    pub fn samples(&self, dt: f64) -> Vec<[f64; 7]> {
        self.trajectory.samples(dt)
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }
}

/// Plans trajectories on one map: holds the exact obstacle index (built once), the map and the
/// settings. The supervisor keeps one and calls [`TrajectoryPlanner::plan_path`] or, while
/// moving, [`TrajectoryPlanner::plan_path_from`]; [`TrajectoryPlanner::plan`] adds the global
/// search on the map inflated by the settings' `inflation_radius_um` (the one place the radius
/// is given).
#[derive(Debug, Clone)]
pub struct TrajectoryPlanner {
    index: ObstacleIndex,
    settings: TrajectorySettings,
    /// The un-inflated map.
    pub(crate) grid: OccupancyGrid,
    /// `grid` inflated by `settings.inflation_radius_um`, made on first use.
    pub(crate) inflated: std::sync::OnceLock<OccupancyGrid>,
    /// The JPS context reused by [`TrajectoryPlanner::plan_on`].
    pub(crate) search: crate::global::SearchCache,
}

impl TrajectoryPlanner {
    /// Indexes the *un-inflated* `grid` and `shapes` (the true obstacle geometry).
    pub fn new(
        grid: &OccupancyGrid,
        shapes: &[Shape],
        settings: TrajectorySettings,
    ) -> Result<Self, TrajectoryError> {
        settings.validate()?;
        Ok(TrajectoryPlanner {
            index: ObstacleIndex::new(grid, shapes)?,
            settings,
            grid: grid.clone(),
            inflated: std::sync::OnceLock::new(),
            search: Default::default(),
        })
    }

    /// The obstacle index.
    pub fn index(&self) -> &ObstacleIndex {
        &self.index
    }

    /// The settings.
    pub fn settings(&self) -> &TrajectorySettings {
        &self.settings
    }

    /// Rest-to-rest trajectory along `path_um` (start first, goal last, µm).
    pub fn plan_path(&self, path_um: &[Vec2]) -> Result<PlannedTrajectory, TrajectoryError> {
        let start = path_um
            .first()
            .ok_or_else(|| TrajectoryError::BadInput("empty path".into()))?;
        self.plan_path_from(State::rest(*start), path_um)
    }

    /// Trajectory from a mid-course state (position, velocity, acceleration) to rest at the
    /// path's end. `path_um[0]` is replaced by `start.p`. For replanning while moving.
    pub fn plan_path_from(
        &self,
        start: State,
        path_um: &[Vec2],
    ) -> Result<PlannedTrajectory, TrajectoryError> {
        let s = &self.settings;
        let fin = |v: Vec2| v[0].is_finite() && v[1].is_finite();
        if !(fin(start.p) && fin(start.v) && fin(start.a)) {
            return Err(TrajectoryError::BadInput(
                "start state has a non-finite component".into(),
            ));
        }
        if start.speed() > s.limits.speed_um_s * (1.0 + 1e-9) {
            return Err(TrajectoryError::BadInput(format!(
                "start speed {:.3} µm/s exceeds the limit {} µm/s",
                start.speed(),
                s.limits.speed_um_s
            )));
        }
        if start.accel() > s.limits.accel_um_s2 * (1.0 + 1e-9) {
            return Err(TrajectoryError::BadInput(format!(
                "start acceleration {:.3} µm/s² exceeds the limit {} µm/s²",
                start.accel(),
                s.limits.accel_um_s2
            )));
        }
        if path_um.len() < 2 {
            return Err(TrajectoryError::BadInput(
                "path needs a start and a goal".into(),
            ));
        }
        let mut path = path_um.to_vec();
        path[0] = start.p;
        let goal = *path.last().unwrap();
        if (goal[0] - start.p[0]).hypot(goal[1] - start.p[1]) < 1e-9 && start.speed() == 0.0 {
            return Err(TrajectoryError::BadInput("start and goal coincide".into()));
        }
        let t0 = Instant::now();
        let corridor = build_corridor(&self.index, &path, s)?;
        let corridor_s = t0.elapsed().as_secs_f64();
        let mut out = self.optimise(&corridor, start)?;
        out.report.corridor_s = corridor_s;
        Ok(out)
    }

    /// QP + verification on a given corridor: the refinement rounds of [`Self::refine`] at the
    /// allocated durations; when they end without a verified trajectory, the lazy constraint
    /// points give way to the fixed grid at the same durations, then every duration is
    /// lengthened by `retry_time_factor` (at most `max_time_retries` times).
    pub fn optimise(
        &self,
        corridor: &Corridor,
        start: State,
    ) -> Result<PlannedTrajectory, TrajectoryError> {
        let s = &self.settings;
        let m = corridor.boxes.len();
        let path = &corridor.path;
        let goal = State::rest(*path.points.last().unwrap());
        let alloc = allocate(corridor, start, s);
        let grid = || grid_points(m, s.constraint_points);
        let mut st = Refinement {
            points: if s.lazy_constraints {
                lazy_start_points(m)
            } else {
                grid()
            },
            hull: vec![false; m],
            hull_allowed: s.hull_boxes,
            lazy: s.lazy_constraints,
            last_failure: None,
        };
        let required = s.required_clearance_um();
        let mut rep = PlanReport {
            time_scale: 1.0,
            ..Default::default()
        };
        let mut time_scale = 1.0;
        loop {
            let durations: Vec<f64> = alloc.base.iter().map(|t| t * time_scale).collect();
            st.last_failure = None;
            let ends = [start, goal];
            if let Some((trajectory, ver)) =
                self.refine(corridor, &alloc, ends, &durations, &mut st, &mut rep)?
            {
                rep.time_scale = time_scale;
                rep.verification = ver;
                return Ok(PlannedTrajectory {
                    waypoints_um: path.points.clone(),
                    boxes: corridor.boxes.clone(),
                    box_clearance_um: corridor.clearance_um.clone(),
                    trajectory,
                    limits: s.limits,
                    required_clearance_um: required,
                    report: rep,
                });
            }
            if st.lazy {
                // No verified trajectory from lazily chosen points (an infeasible or failed QP,
                // or refinement exhausted): the fixed grid at the same durations, so that the
                // durations are lengthened exactly when the grid fails too. (Lazy rows were
                // seen to be certified infeasible, and to leave a joint 3 pm outside a sliver of
                // box overlap, where the grid found a verified trajectory.)
                rep.lazy_fallbacks += 1;
                st.lazy = false;
                st.points = grid();
                continue;
            }
            if rep.time_retries >= s.max_time_retries {
                break;
            }
            rep.time_retries += 1;
            time_scale *= s.retry_time_factor;
        }
        Err(exhausted(st.last_failure, &rep, time_scale))
    }

    /// The refinement rounds at fixed `durations` (s): solve the QP from `ends[0]` to
    /// `ends[1]`, and while the solution fails, add constraint points (`st`) and solve again,
    /// at most `max_refinements` times. With lazy constraints a coarse scan chooses the points
    /// ([`screen_round`]) before the dense verification decides. The banded solver's
    /// exploratory rounds stop at the looser `qp_explore_tol_gap`; once a round proposes no
    /// violated point, the same iterate is resumed to `qp_tol_gap` (warm: a few more
    /// iterations), and each new round starts from the last iterate. Returns the verified
    /// trajectory with its verification, or `None` (the reason in `st.last_failure`); an
    /// unsafe box is an error.
    fn refine(
        &self,
        corridor: &Corridor,
        alloc: &Allocation,
        ends: [State; 2],
        durations: &[f64],
        st: &mut Refinement,
        rep: &mut PlanReport,
    ) -> Result<Option<(Trajectory, VerifyReport)>, TrajectoryError> {
        let s = &self.settings;
        let required = s.required_clearance_um();
        let banded = s.qp_solver == QpSolver::Banded;
        let mut warm: Option<QpWarmStart> = None;
        let mut model: Option<QpModel> = None;
        let mut tight = !(st.lazy && banded);
        for round in 0..=s.max_refinements {
            let rows = RoundRows {
                durations,
                points: &st.points,
                hull: &st.hull,
                tight,
                warm: warm.as_ref(),
            };
            let inp = qp_input(s, corridor, alloc, ends, rows);
            let ta = Instant::now();
            let model = model.get_or_insert_with(|| QpModel::new(&inp));
            let res = qp::solve_with(&inp, model);
            let total = ta.elapsed().as_secs_f64();
            rep.solves += 1;
            let mut sol = match res {
                Ok(sol) => sol,
                Err(_) if st.lazy => {
                    // Handled by the caller: the fixed grid at the same durations.
                    rep.assembly_s += total;
                    break;
                }
                Err(QpFailure::Infeasible) => {
                    st.last_failure = Some(Err(()));
                    rep.assembly_s += total;
                    if st.hull.iter().any(|&h| h) && round < s.max_refinements {
                        // The convex-hull condition is only sufficient: fall back to the
                        // constraint points (already added where the box check failed).
                        st.hull.iter_mut().for_each(|h| *h = false);
                        st.hull_allowed = false;
                        continue;
                    }
                    break;
                }
                Err(QpFailure::Solver(msg)) => {
                    rep.assembly_s += total;
                    st.last_failure = Some(Ok(format!("solver: {msg}")));
                    break;
                }
            };
            record_solve(rep, &sol, total);
            warm = sol.warm.take();
            let tv = Instant::now();
            if st.lazy && round < s.max_refinements {
                // Lazy constraints: a coarse scan proposes points where the solution comes
                // near or past a bound; re-solve while it finds a bound violated.
                let added_violated = screen_round(&sol.trajectory, corridor, s, &mut st.points);
                rep.verify_s += tv.elapsed().as_secs_f64();
                if added_violated {
                    rep.refinements += 1;
                    tight = !(st.lazy && banded);
                    continue;
                }
                if !tight {
                    tight = true;
                    let (gap, obj) = sol.final_gap;
                    if !(gap <= s.qp_tol_gap || gap <= s.qp_tol_gap * obj.abs()) {
                        // Nothing violated at the exploratory tolerance: resume to the
                        // full one (unless the iterate already meets it).
                        continue;
                    }
                }
            }
            let tv = Instant::now();
            // One full pass: with the boxes certified once, the clearance costs a query only
            // for samples outside their box.
            let ver = verify(
                &sol.trajectory,
                &corridor.boxes,
                &self.index,
                &s.limits,
                required,
                s.verify_step_um,
            );
            rep.verify_s += tv.elapsed().as_secs_f64();
            if ver.passed() {
                return Ok(Some((sol.trajectory, ver)));
            }
            if let Some(e) = unsafe_box(&ver, required) {
                return Err(e);
            }
            st.last_failure = Some(Ok(worst_violation(&ver)));
            if round == s.max_refinements {
                break;
            }
            if !st.add_violations(&ver, &sol.trajectory, corridor, s.refine_bracket) {
                break;
            }
            rep.refinements += 1;
            tight = !(st.lazy && banded);
        }
        Ok(None)
    }
}

/// The constraints [`TrajectoryPlanner::optimise`] carries from one round and one set of
/// durations to the next.
struct Refinement {
    /// Constraint points per segment: (τ, kind bits).
    points: Vec<Vec<(f64, u8)>>,
    /// Segments whose box is imposed on all Bernstein control points (see `hull_boxes`).
    hull: Vec<bool>,
    /// Whether a segment may still be given its hull box (false once a QP with hull boxes was
    /// infeasible).
    hull_allowed: bool,
    /// Lazy constraint generation (until the fallback to the fixed grid).
    lazy: bool,
    /// The last failure at the current durations (`Err(())`: an infeasible QP; `Ok(msg)`: a
    /// failed verification or a solver error).
    last_failure: Option<Result<String, ()>>,
}

impl Refinement {
    /// Constrains every violation of `ver` (of `traj` on `corridor`): its hull box when a box
    /// side is violated and hull boxes are allowed, and constraint points at its τ (bracketed
    /// with `bracketed`). True when something changed.
    fn add_violations(
        &mut self,
        ver: &VerifyReport,
        traj: &Trajectory,
        corridor: &Corridor,
        bracketed: bool,
    ) -> bool {
        let mut added = false;
        for v in &ver.violations {
            let bit = violation_bits(traj, corridor, v);
            if bit & BOX != 0 && self.hull_allowed && !self.hull[v.segment] {
                self.hull[v.segment] = true;
                added = true;
            }
            added |= add_violated(&mut self.points[v.segment], v.tau, bit, bracketed);
        }
        added
    }
}

/// What one round's QP adds to the corridor's fixed data: the durations (s), the constraint
/// points, the hull flags, the tolerance (tight: `qp_tol_gap`, else the exploratory one) and
/// the warm start.
struct RoundRows<'a> {
    durations: &'a [f64],
    points: &'a [Vec<(f64, u8)>],
    hull: &'a [bool],
    tight: bool,
    warm: Option<&'a QpWarmStart>,
}

/// The QP of one round from `start` to `goal` (`ends`).
fn qp_input<'a>(
    s: &TrajectorySettings,
    corridor: &'a Corridor,
    alloc: &'a Allocation,
    ends: [State; 2],
    rows: RoundRows<'a>,
) -> QpInput<'a> {
    QpInput {
        degree: s.degree,
        boxes: &corridor.boxes,
        durations: rows.durations,
        start: ends[0],
        goal: ends[1],
        lambda: s.lambda,
        moments: &alloc.moments,
        origin: alloc.origin,
        scale: alloc.scale,
        limits: s.limits,
        polygon_sides: s.polygon_sides,
        points: rows.points,
        hull_boxes: rows.hull,
        box_margin_um: s.qp_box_margin_um,
        limit_margin_rel: s.qp_limit_margin_rel,
        tol_gap: if rows.tight {
            s.qp_tol_gap
        } else {
            s.qp_explore_tol_gap.max(s.qp_tol_gap)
        },
        iterative_refinement: s.qp_iterative_refinement,
        solver: s.qp_solver,
        warm: rows.warm,
    }
}

/// The error once every refinement and time lengthening failed: the last failure (`Err(())`:
/// an infeasible QP; `Ok(msg)`: a failed verification or a solver error).
fn exhausted(
    last_failure: Option<Result<String, ()>>,
    rep: &PlanReport,
    time_scale: f64,
) -> TrajectoryError {
    match last_failure {
        Some(Err(())) | None => TrajectoryError::Infeasible {
            retries: rep.time_retries,
            time_scale,
        },
        Some(Ok(msg)) => TrajectoryError::VerificationFailed(format!(
            "{msg} (after {} refinements, {} time lengthenings, time scale {time_scale:.2})",
            rep.refinements, rep.time_retries
        )),
    }
}

/// The time allocation and the scaled data of one corridor: per segment its base duration (s,
/// from the trapezoidal speed profile at the joints' arc lengths), the scaled coordinates'
/// origin (µm) and length scale (µm), and the moments of f_d (eq. 8).
struct Allocation {
    base: Vec<f64>,
    origin: Vec2,
    scale: f64,
    moments: Vec<[Vec<f64>; 2]>,
}

fn allocate(corridor: &Corridor, start: State, s: &TrajectorySettings) -> Allocation {
    let m = corridor.boxes.len();
    let path = &corridor.path;
    let profile = SpeedProfile::trapezoid(
        path.length(),
        start.speed(),
        s.cruise_speed_um_s,
        s.alloc_accel_um_s2,
    );
    let mut tj = vec![0.0];
    tj.extend(corridor.joint_arclen_um.iter().map(|&a| profile.t_at(a)));
    tj.push(profile.duration());
    let base: Vec<f64> = (0..m)
        .map(|k| (tj[k + 1] - tj[k]).max(s.min_segment_s))
        .collect();
    // Scaled coordinates.
    let origin = start.p;
    let mut ext: f64 = 1.0;
    for p in &path.points {
        ext = ext
            .max((p[0] - origin[0]).abs())
            .max((p[1] - origin[1]).abs());
    }
    let scale = ext;
    let moments: Vec<[Vec<f64>; 2]> = (0..m)
        .map(|k| segment_moments(path, &profile, tj[k], tj[k + 1], s.degree, origin, scale))
        .collect();
    Allocation {
        base,
        origin,
        scale,
        moments,
    }
}

/// The fixed grid of constraint points for `m` segments: every kind at τ = 0 and `kpts`
/// interior points, the box at τ = 1.
fn grid_points(m: usize, kpts: usize) -> Vec<Vec<(f64, u8)>> {
    let all = BOX | SPEED | ACCEL;
    (0..m)
        .map(|_| {
            let mut v = vec![(0.0, all)];
            v.extend((1..=kpts).map(|i| (i as f64 / (kpts + 1) as f64, all)));
            v.push((1.0, BOX));
            v
        })
        .collect()
}

/// The lazy start: every box side at both ends of every segment. A joint must lie in both
/// boxes it joins, and the unconstrained optimum leaves most joints outside one of them (on
/// the benchmark, ~70 of the first scan's violations were at τ = 0 or 1), so these rows would
/// be added by the first round anyway; each touches one joint position variable, which makes
/// it nearly free in the solve. (4 solves instead of 6 on the benchmark.)
fn lazy_start_points(m: usize) -> Vec<Vec<(f64, u8)>> {
    vec![vec![(0.0, BOX), (1.0, BOX)]; m]
}

/// Adds one solve to the report (`total_s` its wall time, assembly included).
fn record_solve(rep: &mut PlanReport, sol: &QpOutput, total_s: f64) {
    rep.solver_s += sol.solver_s;
    rep.assembly_s += total_s - sol.solver_s;
    rep.variables = sol.variables;
    rep.constraints = sol.constraints;
    rep.iterations = sol.iterations;
    rep.clarabel_fallbacks += usize::from(sol.clarabel_fallback);
    rep.solve_log
        .push((sol.constraints, sol.iterations, sol.solver_s));
}

/// One lazy round's screening: the coarse scan's candidates added to `points`; true when one
/// of them was violated (another solve is needed).
///
/// Only a violated bound calls for another solve: points added where the solution merely
/// comes near a bound are constraints it already meets, so the same solution is optimal with
/// them too; they stay for later rounds (anticipating where a re-solve would cross), and the
/// dense verification decides now.
fn screen_round(
    traj: &Trajectory,
    corridor: &Corridor,
    s: &TrajectorySettings,
    points: &mut [Vec<(f64, u8)>],
) -> bool {
    let cands = screen(
        traj,
        &corridor.boxes,
        &s.limits,
        NearBand {
            box_um: s.screen_band_um,
            limit_rel: s.screen_band_rel,
        },
        s.screen_samples,
    );
    let mut added_violated = false;
    for c in &cands {
        let pts = &mut points[c.segment];
        if c.violated {
            added_violated |= add_violated(pts, c.tau, c.bit, s.refine_bracket);
        } else {
            add_point(pts, c.tau, c.bit, s.screen_dedup_tau);
        }
    }
    added_violated
}

/// The error when a sample inside its box is closer than `required` (µm) to an obstacle: the
/// box itself is not safe, and no refinement can help.
fn unsafe_box(ver: &VerifyReport, required: f64) -> Option<TrajectoryError> {
    let v = ver
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Clearance && v.inside_box)?;
    Some(TrajectoryError::VerificationFailed(format!(
        "segment {} at τ = {:.4} lies in its box but only {:.3} µm from an \
         obstacle ({required:.3} µm required): the box is not safe",
        v.segment,
        v.tau,
        required - v.amount
    )))
}

/// The failed verification in one line: the count and the worst violation.
fn worst_violation(ver: &VerifyReport) -> String {
    let worst = ver
        .violations
        .iter()
        .max_by(|a, b| a.amount.partial_cmp(&b.amount).unwrap())
        .copied()
        .unwrap();
    format!(
        "{} violation(s); worst {:?} by {:.3e} in segment {} at τ = {:.4}",
        ver.violations.len(),
        worst.kind,
        worst.amount,
        worst.segment,
        worst.tau
    )
}

/// The constraint kinds to add for a violation: the box sides the sample is outside of (all
/// four when it is inside, for a clearance failure), or the limit.
fn violation_bits(traj: &Trajectory, corridor: &Corridor, v: &Violation) -> u8 {
    match v.kind {
        ViolationKind::OutsideBox | ViolationKind::Clearance => {
            let seg = &traj.segments[v.segment];
            let p = seg.eval(seg.t0 + v.tau * seg.duration()).p;
            let b = &corridor.boxes[v.segment];
            let mut bits = 0;
            if p[0] < b.x_min {
                bits |= BOX_X_MIN;
            }
            if p[0] > b.x_max {
                bits |= BOX_X_MAX;
            }
            if p[1] < b.y_min {
                bits |= BOX_Y_MIN;
            }
            if p[1] > b.y_max {
                bits |= BOX_Y_MAX;
            }
            if bits == 0 { BOX } else { bits }
        }
        ViolationKind::Speed => SPEED,
        ViolationKind::Accel => ACCEL,
    }
}
