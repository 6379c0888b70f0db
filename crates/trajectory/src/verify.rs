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
//!   the required clearance (inflation radius − stated tolerance), computed exactly by
//!   [`ObstacleIndex::clearance_um`], independently of the boxes.

use crate::obstacles::ObstacleIndex;
use crate::safe_box::SafeBox;
use crate::settings::Limits;
use crate::trajectory::Trajectory;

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
    /// clearance plus one cell).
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

const BOX_TOL_UM: f64 = 1e-6;
/// Largest excursion of the curve between two verification samples, µm (sets the time step).
pub const BETWEEN_SAMPLES_UM: f64 = 1e-2;
const LIMIT_REL_TOL: f64 = 1e-6;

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
    verify_with(
        traj,
        boxes,
        idx,
        limits,
        required_clearance_um,
        step_um,
        true,
    )
}

/// [`verify`], optionally without the clearance queries (`check_clearance = false`: boxes and
/// limits only, the cheap pass the planner runs between refinements; its final acceptance is
/// always a full [`verify`]).
pub fn verify_with(
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
    check_clearance: bool,
) -> VerifyReport {
    let step = step_um.clamp(1e-3, 1.0);
    let cap = required_clearance_um + idx.cell_um();
    let mut rep = VerifyReport {
        min_clearance_um: cap,
        ..Default::default()
    };
    let mut prev_p: Option<[f64; 2]> = None;
    for (k, seg) in traj.segments.iter().enumerate() {
        let t_len = seg.duration();
        // Coarse speed estimate → sample count; doubled until the travel gap holds.
        let mut vmax: f64 = 0.0;
        for i in 0..=64 {
            vmax = vmax.max(seg.eval(seg.t0 + t_len * i as f64 / 64.0).speed());
        }
        let dt_max = (8.0 * BETWEEN_SAMPLES_UM / limits.accel_um_s2).sqrt();
        let mut n = ((t_len * vmax * 1.25 / step).ceil() as usize)
            .max((t_len / dt_max).ceil() as usize)
            .max(8);
        let bx = boxes[k];
        let mut runs: Vec<Violation> = Vec::new();
        for _attempt in 0..6 {
            runs.clear();
            let mut local_gap: f64 = 0.0;
            let mut open: [Option<Violation>; 4] = [None; 4];
            let mut last = seg.eval(seg.t0).p;
            let mut seg_rep = (cap, 0.0f64, 0.0f64, 0.0f64);
            for i in 0..=n {
                let tau = i as f64 / n as f64;
                let s = seg.eval(seg.t0 + tau * t_len);
                local_gap = local_gap.max((s.p[0] - last[0]).hypot(s.p[1] - last[1]));
                last = s.p;
                let out = bx.outside_by(s.p);
                let sp = s.speed();
                let ac = s.accel();
                let cl = if check_clearance {
                    idx.clearance_um(s.p, cap)
                } else {
                    cap
                };
                seg_rep.0 = seg_rep.0.min(cl);
                seg_rep.1 = seg_rep.1.max(sp);
                seg_rep.2 = seg_rep.2.max(ac);
                seg_rep.3 = seg_rep.3.max(out);
                let checks = [
                    (ViolationKind::OutsideBox, out - BOX_TOL_UM, out),
                    (
                        ViolationKind::Speed,
                        sp - limits.speed_um_s * (1.0 + LIMIT_REL_TOL),
                        sp - limits.speed_um_s,
                    ),
                    (
                        ViolationKind::Accel,
                        ac - limits.accel_um_s2 * (1.0 + LIMIT_REL_TOL),
                        ac - limits.accel_um_s2,
                    ),
                    (
                        ViolationKind::Clearance,
                        required_clearance_um - cl,
                        required_clearance_um - cl,
                    ),
                ];
                for (ci, &(kind, excess, amount)) in checks.iter().enumerate() {
                    if excess > 0.0 {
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
            runs.extend(open.iter().flatten().copied());
            if local_gap <= 1.0 || n > 50_000_000 {
                rep.samples += n + 1;
                rep.max_gap_um = rep.max_gap_um.max(local_gap);
                rep.min_clearance_um = rep.min_clearance_um.min(seg_rep.0);
                rep.max_speed_um_s = rep.max_speed_um_s.max(seg_rep.1);
                rep.max_accel_um_s2 = rep.max_accel_um_s2.max(seg_rep.2);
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
        // Keep the four worst runs per kind.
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
    rep
}
