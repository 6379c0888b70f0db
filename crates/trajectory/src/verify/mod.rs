//! Dense verification of a trajectory in continuous world coordinates.
//!
//! Each segment is sampled so that consecutive samples are at most `step_um` (≤ 1 µm) of travel
//! apart (checked on the samples themselves; the sampling is refined until it holds) and at most
//! Δt = √(8·ε/a_max) apart in time, ε = [`BETWEEN_SAMPLES_UM`] = 10 nm: with |a| ≤ a_max a
//! coordinate cannot move more than a_max·Δt²/8 = ε beyond the larger of two neighbouring
//! samples, so the whole curve, not only the samples, is within ε of what the samples show. At
//! every sample:
//! - the position lies in the segment's box (tolerance 1 pm, float rounding);
//! - |v| ≤ v_max and |a| ≤ a_max (relative tolerance 1e-6);
//! - the clearance to the true obstacle geometry (blocked cells as squares, shapes) is at least
//!   the required clearance (inflation radius − stated tolerance, and never less than
//!   [`MIN_CLEARANCE_UM`]: no sample may touch an obstacle), computed exactly in
//!   continuous coordinates. Each segment's box is first certified once: its exact distance to
//!   the true geometry ([`ObstacleIndex::box_clearance_um`], recomputed here from the obstacles,
//!   not taken from the corridor builder) is at least the required clearance. Every sample
//!   lying inside a certified box then has at least that clearance (the distance from a point
//!   of a set to an obstacle is at least the set's distance to it); every other sample gets an
//!   exact point query ([`ObstacleIndex::clearance_um`]). The reported minimum clearance is
//!   still exact: a sample at inset d from its certified box's sides has clearance ≥ box
//!   clearance + d (the shortest way to an obstacle leaves the box), so only samples whose
//!   bound could lower the running minimum are queried.
//!
//! Polynomials are evaluated from precomputed derivative coefficients (Horner, no allocation),
//! eight samples at a time ([`SegmentEval::eval_lanes`]: the same operations per sample, so the
//! same values). A batch of samples all inside a certified box, within the limits and unable to
//! lower the running minimum clearance is accepted in one step (exactly what the sample-by-sample
//! rules do with it); any other batch goes sample by sample. On x86-64 CPUs with AVX2 the pass
//! runs in an AVX2 build of the same code (no FMA, so every rounding is the same): the report is
//! identical on every machine.

pub mod screen;

use crate::corridor::obstacles::ObstacleIndex;
use crate::corridor::safe_box::SafeBox;
use crate::settings::Limits;
use crate::trajectory::{SegmentEval, Trajectory};

/// What a failed check was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViolationKind {
    /// The sample left its segment's box.
    OutsideBox,
    /// Speed above the limit.
    Speed,
    /// Acceleration above the limit.
    Accel,
    /// Clearance below the required clearance.
    Clearance,
}

/// One failed check: the worst sample of a run of consecutive failing samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Segment index.
    pub segment: usize,
    /// Normalised time in the segment, τ ∈ [0, 1].
    pub tau: f64,
    /// Which check.
    pub kind: ViolationKind,
    /// By how much (µm, µm/s or µm/s²).
    pub amount: f64,
    /// Whether the sample was inside its box (a clearance failure inside a box is a bug in the
    /// box, not something more constraint points can fix).
    pub inside_box: bool,
}

/// The outcome of a verification pass.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VerifyReport {
    /// Samples checked.
    pub samples: usize,
    /// Largest travel between consecutive samples, µm.
    pub max_gap_um: f64,
    /// Smallest clearance to the true obstacles over all samples, µm (capped at the required
    /// clearance plus one cell), exact.
    pub min_clearance_um: f64,
    /// Largest speed, µm/s.
    pub max_speed_um_s: f64,
    /// Largest acceleration, µm/s².
    pub max_accel_um_s2: f64,
    /// Largest distance outside a box, µm.
    pub max_box_excess_um: f64,
    /// Every failed check (empty when the trajectory passed).
    pub violations: Vec<Violation>,
}

impl VerifyReport {
    /// True when no check failed.
    pub fn passed(&self) -> bool {
        self.violations.is_empty()
    }
}

/// How far a sample may lie outside its box before [`ViolationKind::OutsideBox`], µm.
pub const BOX_TOL_UM: f64 = 1e-6;
/// Largest excursion of the curve between two verification samples, µm (sets the time step).
pub const BETWEEN_SAMPLES_UM: f64 = 1e-2;
/// Relative tolerance on the speed and acceleration limits before a violation.
pub const LIMIT_REL_TOL: f64 = 1e-6;
/// The smallest clearance any sample must keep from the true obstacle geometry, µm, whatever
/// the required clearance asked for: a required clearance of 0 (no inflation) still rejects a
/// sample on or inside an obstacle.
pub const MIN_CLEARANCE_UM: f64 = 1e-6;
/// Samples evaluated together ([`SegmentEval::eval_lanes`]).
const LANES: usize = 8;

/// Verifies `traj` (segment k in `boxes[k]`) against the obstacles, limits and required
/// clearance, sampling at most `step_um` of travel apart (clamped to ≤ 1 µm).
pub fn verify(
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
) -> VerifyReport {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { verify_avx2(traj, boxes, idx, limits, required_clearance_um, step_um) };
    }
    verify_body(traj, boxes, idx, limits, required_clearance_um, step_um)
}

/// [`verify`] in its portable build (no AVX2), for the tests that compare the two builds.
#[doc(hidden)]
pub fn verify_portable(
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
) -> VerifyReport {
    verify_body(traj, boxes, idx, limits, required_clearance_um, step_um)
}

/// [`verify_body`] compiled for AVX2 (4 lanes per SIMD instruction instead of SSE2's 2). No
/// FMA: every operation rounds as in the portable build, so the report is the same bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn verify_avx2(
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
) -> VerifyReport {
    verify_body(traj, boxes, idx, limits, required_clearance_um, step_um)
}

/// The thresholds of one verification pass.
struct Bounds {
    /// Sampling step along the curve, µm.
    step: f64,
    /// Clearance cap of the queries, µm.
    cap: f64,
    /// Required clearance, µm.
    required: f64,
    /// Squared speed and acceleration limits with their tolerance, µm²/s², µm²/s⁴.
    vlim2: f64,
    alim2: f64,
    /// Longest time step between samples, s.
    dt_max: f64,
}

/// The running state of one sampling attempt on one segment.
struct Pass {
    /// Largest squared travel between consecutive samples, µm².
    local_gap2: f64,
    /// One open violation run per kind (box, speed, acceleration, clearance).
    open: [Option<Violation>; 4],
    /// The previous sample's position.
    last: [f64; 2],
    /// (minimum clearance, max squared speed, max squared acceleration, max box excess).
    seg_rep: (f64, f64, f64, f64),
}

#[inline(always)]
fn verify_body(
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
) -> VerifyReport {
    // Whatever the inflation radius (0 included), a sample touching the true geometry fails.
    let required_clearance_um = required_clearance_um.max(MIN_CLEARANCE_UM);
    let cap = required_clearance_um + idx.cell_um();
    let mut rep = VerifyReport {
        min_clearance_um: cap,
        ..Default::default()
    };
    let vlim = limits.speed_um_s * (1.0 + LIMIT_REL_TOL);
    let alim = limits.accel_um_s2 * (1.0 + LIMIT_REL_TOL);
    let bounds = Bounds {
        step: step_um.clamp(1e-3, 1.0),
        cap,
        required: required_clearance_um,
        vlim2: vlim * vlim,
        alim2: alim * alim,
        dt_max: (8.0 * BETWEEN_SAMPLES_UM / limits.accel_um_s2).sqrt(),
    };
    let mut prev_p: Option<[f64; 2]> = None;
    let mut runs: Vec<Violation> = Vec::new();
    for (k, seg) in traj.segments.iter().enumerate() {
        let t_len = seg.duration();
        let ev = SegmentEval::new(seg);
        let mut n = sample_count(&ev, t_len, &bounds);
        let bx = boxes[k];
        // Certify the box once: its exact clearance to the true geometry.
        let box_cl = idx.box_clearance_um(&bx, cap);
        for _attempt in 0..6 {
            runs.clear();
            let pass = sample_segment(
                &mut runs, &rep, k, &ev, t_len, n, &bx, box_cl, idx, limits, &bounds,
            );
            let local_gap = pass.local_gap2.sqrt();
            if local_gap <= 1.0 || n > 50_000_000 {
                let seg_rep = pass.seg_rep;
                rep.samples += n + 1;
                rep.max_gap_um = rep.max_gap_um.max(local_gap);
                rep.min_clearance_um = rep.min_clearance_um.min(seg_rep.0);
                rep.max_speed_um_s = rep.max_speed_um_s.max(seg_rep.1.sqrt());
                rep.max_accel_um_s2 = rep.max_accel_um_s2.max(seg_rep.2.sqrt());
                rep.max_box_excess_um = rep.max_box_excess_um.max(seg_rep.3);
                break;
            }
            n *= 2;
        }
        if let Some(pp) = prev_p {
            let p0 = seg.eval(seg.t0).p;
            rep.max_gap_um = rep.max_gap_um.max((p0[0] - pp[0]).hypot(p0[1] - pp[1]));
        }
        prev_p = Some(seg.eval(seg.t1).p);
        keep_worst_runs(&runs, &mut rep);
    }
    rep
}

/// The initial sample count of a segment from a coarse speed estimate (65 samples): enough
/// for `step` of travel and `dt_max` of time between samples (doubled later until the travel
/// gap holds).
#[inline(always)]
fn sample_count(ev: &SegmentEval, t_len: f64, bounds: &Bounds) -> usize {
    let mut vmax2: f64 = 0.0;
    for i0 in (0..=64).step_by(LANES) {
        let d: [f64; LANES] = std::array::from_fn(|l| t_len * (i0 + l) as f64 / 64.0);
        let e = ev.eval_lanes(&d);
        for l in 0..LANES.min(65 - i0) {
            vmax2 = vmax2.max(e[2][l] * e[2][l] + e[3][l] * e[3][l]);
        }
    }
    ((t_len * vmax2.sqrt() * 1.25 / bounds.step).ceil() as usize)
        .max((t_len / bounds.dt_max).ceil() as usize)
        .max(8)
}

/// One attempt on segment `k` with `n + 1` samples: the batch fast path where a whole batch
/// is clean, the sample-by-sample checks elsewhere; the violation runs go to `runs`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn sample_segment(
    runs: &mut Vec<Violation>,
    rep: &VerifyReport,
    k: usize,
    ev: &SegmentEval,
    t_len: f64,
    n: usize,
    bx: &SafeBox,
    box_cl: f64,
    idx: &ObstacleIndex,
    limits: &Limits,
    bounds: &Bounds,
) -> Pass {
    let certified = box_cl >= bounds.required;
    let mut pass = Pass {
        local_gap2: 0.0,
        open: [None; 4],
        last: ev.eval(0.0).0,
        seg_rep: (bounds.cap, 0.0f64, 0.0f64, 0.0f64),
    };
    let mut lanes = [[0.0f64; LANES]; 6];
    let inv_n = 1.0 / n as f64;
    let mut next = 0;
    while next <= n {
        let i = next;
        next += 1;
        let l = i % LANES;
        if l == 0 {
            // The next LANES samples at once (the same values one by one would give).
            let d: [f64; LANES] = std::array::from_fn(|k| (i + k) as f64 * inv_n * t_len);
            lanes = ev.eval_lanes(&d);
            if certified
                && i + LANES <= n + 1
                && pass.open.iter().all(Option::is_none)
                && clean_batch(&mut pass, &lanes, bx, box_cl, rep, bounds)
            {
                next = i + LANES;
                continue;
            }
        }
        let tau = i as f64 * inv_n;
        let e = &lanes;
        let (p, v, a) = ([e[0][l], e[1][l]], [e[2][l], e[3][l]], [e[4][l], e[5][l]]);
        let sample = Sample { k, tau, p, v, a };
        check_sample(
            &mut pass, runs, rep, &sample, bx, box_cl, certified, idx, limits, bounds,
        );
    }
    runs.extend(pass.open.iter().flatten().copied());
    pass
}

/// A whole batch that fails nothing and whose clearance bounds cannot lower the minimum is
/// taken at once: exactly what the sample-by-sample pass does with it (a sample that needs no
/// query leaves the query threshold min(rep, seg) unchanged, so the threshold holds for the
/// whole batch). True (and `pass` updated) when the batch was taken.
#[inline(always)]
fn clean_batch(
    pass: &mut Pass,
    e: &[[f64; LANES]; 6],
    bx: &SafeBox,
    box_cl: f64,
    rep: &VerifyReport,
    bounds: &Bounds,
) -> bool {
    let thr = rep.min_clearance_um.min(pass.seg_rep.0);
    let last = pass.last;
    // Lane-wise first (independent lanes: SIMD), then the reductions (max and min are
    // order-free).
    let mut q = [[0.0f64; LANES]; 4];
    let mut ok = [false; LANES];
    for k in 0..LANES {
        let p = [e[0][k], e[1][k]];
        let (px, py) = if k == 0 {
            (last[0], last[1])
        } else {
            (e[0][k - 1], e[1][k - 1])
        };
        let (gx, gy) = (p[0] - px, p[1] - py);
        let sp2 = e[2][k] * e[2][k] + e[3][k] * e[3][k];
        let ac2 = e[4][k] * e[4][k] + e[5][k] * e[5][k];
        let inset = (p[0] - bx.x_min)
            .min(bx.x_max - p[0])
            .min(p[1] - bx.y_min)
            .min(bx.y_max - p[1]);
        let bound = (box_cl + inset).min(bounds.cap);
        q[0][k] = gx * gx + gy * gy;
        q[1][k] = sp2;
        q[2][k] = ac2;
        q[3][k] = bound;
        ok[k] =
            bx.outside_by(p) == 0.0 && bound >= thr && sp2 <= bounds.vlim2 && ac2 <= bounds.alim2;
    }
    if !ok.iter().all(|&x| x) {
        return false;
    }
    // bound ≥ box_cl ≥ required: no clearance failure either.
    let fold =
        |a: &[f64; LANES], f: fn(f64, f64) -> f64, init: f64| a.iter().fold(init, |m, &x| f(m, x));
    pass.local_gap2 = fold(&q[0], f64::max, pass.local_gap2);
    pass.seg_rep.1 = fold(&q[1], f64::max, pass.seg_rep.1);
    pass.seg_rep.2 = fold(&q[2], f64::max, pass.seg_rep.2);
    pass.seg_rep.0 = fold(&q[3], f64::min, pass.seg_rep.0);
    pass.last = [e[0][LANES - 1], e[1][LANES - 1]];
    true
}

/// One sample: segment, τ, position, velocity, acceleration.
struct Sample {
    k: usize,
    tau: f64,
    p: [f64; 2],
    v: [f64; 2],
    a: [f64; 2],
}

/// Checks one sample: box, speed, acceleration and clearance (a query only where the box's
/// certificate cannot bound it), opening, extending or closing the violation runs.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn check_sample(
    pass: &mut Pass,
    runs: &mut Vec<Violation>,
    rep: &VerifyReport,
    sample: &Sample,
    bx: &SafeBox,
    box_cl: f64,
    certified: bool,
    idx: &ObstacleIndex,
    limits: &Limits,
    bounds: &Bounds,
) {
    let Sample { k, tau, p, v, a } = *sample;
    let cap = bounds.cap;
    let required_clearance_um = bounds.required;
    let seg_rep = &mut pass.seg_rep;
    let last = pass.last;
    let (gx, gy) = (p[0] - last[0], p[1] - last[1]);
    pass.local_gap2 = pass.local_gap2.max(gx * gx + gy * gy);
    pass.last = p;
    let out = bx.outside_by(p);
    let sp2 = v[0] * v[0] + v[1] * v[1];
    let ac2 = a[0] * a[0] + a[1] * a[1];
    seg_rep.1 = seg_rep.1.max(sp2);
    seg_rep.2 = seg_rep.2.max(ac2);
    seg_rep.3 = seg_rep.3.max(out);
    let cl = if certified && out == 0.0 {
        // The shortest way from p to an obstacle leaves the box through a point of it, itself
        // ≥ box_cl from every obstacle: clearance ≥ box_cl + inset.
        let inset = (p[0] - bx.x_min)
            .min(bx.x_max - p[0])
            .min(p[1] - bx.y_min)
            .min(bx.y_max - p[1]);
        let bound = (box_cl + inset).min(cap);
        if bound >= rep.min_clearance_um.min(seg_rep.0) {
            // Cannot lower the minimum so far: no query needed.
            bound
        } else {
            idx.clearance_um(p, cap)
        }
    } else {
        idx.clearance_um(p, cap)
    };
    seg_rep.0 = seg_rep.0.min(cl);
    let bad_box = out > BOX_TOL_UM;
    let bad_v = sp2 > bounds.vlim2;
    let bad_a = ac2 > bounds.alim2;
    let bad_c = cl < required_clearance_um;
    let open = &mut pass.open;
    if !(bad_box || bad_v || bad_a || bad_c || open.iter().any(Option::is_some)) {
        return;
    }
    let checks = [
        (ViolationKind::OutsideBox, bad_box, out),
        (ViolationKind::Speed, bad_v, sp2.sqrt() - limits.speed_um_s),
        (ViolationKind::Accel, bad_a, ac2.sqrt() - limits.accel_um_s2),
        (ViolationKind::Clearance, bad_c, required_clearance_um - cl),
    ];
    for (ci, &(kind, bad, amount)) in checks.iter().enumerate() {
        if bad {
            let v = Violation {
                segment: k,
                tau,
                kind,
                amount,
                inside_box: out <= BOX_TOL_UM,
            };
            match &mut open[ci] {
                Some(o) if o.amount >= amount => {}
                slot => *slot = Some(v),
            }
        } else if let Some(v) = open[ci].take() {
            runs.push(v);
        }
    }
}

/// Keeps the four worst runs of each kind of one segment in the report.
#[inline(always)]
fn keep_worst_runs(runs: &[Violation], rep: &mut VerifyReport) {
    for kind in [
        ViolationKind::OutsideBox,
        ViolationKind::Speed,
        ViolationKind::Accel,
        ViolationKind::Clearance,
    ] {
        let mut of: Vec<Violation> = runs.iter().copied().filter(|v| v.kind == kind).collect();
        of.sort_by(|a, b| b.amount.partial_cmp(&a.amount).unwrap());
        rep.violations.extend(of.into_iter().take(4));
    }
}
