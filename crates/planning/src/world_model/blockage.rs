//! The blockage check (docs/design.md §3.4, §3.9): every frame, the remaining trajectory against
//! the updated inflated map and each moving obstacle's constant-velocity prediction.
//!
//! **Sampling contract.** The caller samples its trajectory from its current time as
//! `(t_s, [x, y] µm)` pairs, in non-decreasing time, densely enough that consecutive points are
//! at most half a cell apart (`cell_um / 2`) and a moving obstacle moves at most that far
//! between samples: the check only looks at the samples (and interpolates linearly between the
//! blocked sample and its predecessor to time the collision).

use super::error::{WorldError, check_point};
use super::model::WorldModel;
use helinav_core::Shape;

/// A moving obstacle's constant-velocity prediction: at time `t` its shape is `shape` moved by
/// `velocity_um_s · (t − t0_s)`.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingPrediction {
    /// Track id.
    pub id: u32,
    /// Shape at time `t0_s`, µm.
    pub shape: Shape,
    /// Velocity, µm/s.
    pub velocity_um_s: [f64; 2],
    /// Time of `shape`, s.
    pub t0_s: f64,
}

impl MovingPrediction {
    /// The predicted shape at time `t_s`.
    pub fn shape_at(&self, t_s: f64) -> Shape {
        let dt = t_s - self.t0_s;
        self.shape
            .translated([self.velocity_um_s[0] * dt, self.velocity_um_s[1] * dt])
    }

    /// True when `p_um` is within `clearance_um` of the predicted shape at `t_s` (signed
    /// distance ≤ clearance: inside counts).
    pub fn blocks(&self, p_um: [f64; 2], t_s: f64, clearance_um: f64) -> bool {
        let dt = t_s - self.t0_s;
        let q = [
            p_um[0] - self.velocity_um_s[0] * dt,
            p_um[1] - self.velocity_um_s[1] * dt,
        ];
        self.shape.signed_distance(q) <= clearance_um
    }
}

/// What blocks a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockCause {
    /// A blocked cell of the inflated map (static obstacles and the prior).
    Static,
    /// The moving obstacle with this track id.
    Moving(u32),
}

/// The first blocked sample of the remaining trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blockage {
    /// Time of the blocked sample, s.
    pub t_s: f64,
    /// Position of the blocked sample, µm.
    pub point_um: [f64; 2],
    /// Time from `now_s` until the trajectory becomes blocked, s (≥ 0): the entry time found by
    /// bisection on the straight segment between the previous sample and this one (exact for a
    /// straight trajectory at constant speed); `t_s − now_s` when this is the first sample.
    pub time_to_collision_s: f64,
    /// What blocks it.
    pub cause: BlockCause,
    /// Index of the sample in the caller's slice.
    pub sample_index: usize,
}

fn check_inputs(
    samples: &[(f64, [f64; 2])],
    moving: &[MovingPrediction],
    clearance_um: f64,
    now_s: f64,
) -> Result<(), WorldError> {
    if !(clearance_um.is_finite() && clearance_um >= 0.0) {
        return Err(WorldError::BadArgument(format!(
            "clearance_um must be a finite number ≥ 0, got {clearance_um}"
        )));
    }
    if !now_s.is_finite() {
        return Err(WorldError::BadArgument(format!(
            "now_s must be finite, got {now_s}"
        )));
    }
    let mut last = f64::NEG_INFINITY;
    for (i, &(t, p)) in samples.iter().enumerate() {
        if !t.is_finite() || t < last {
            return Err(WorldError::BadArgument(format!(
                "samples[{i}].t_s = {t}: times must be finite and non-decreasing"
            )));
        }
        last = t;
        check_point(&format!("samples[{i}] point"), p)?;
    }
    for m in moving {
        m.shape
            .validate()
            .map_err(|e| WorldError::BadArgument(format!("moving obstacle {}: {e}", m.id)))?;
        if !(m.velocity_um_s.iter().all(|v| v.is_finite()) && m.t0_s.is_finite()) {
            return Err(WorldError::BadArgument(format!(
                "moving obstacle {}: velocity_um_s {:?} and t0_s {} must be finite",
                m.id, m.velocity_um_s, m.t0_s
            )));
        }
    }
    Ok(())
}

/// What blocks `p` at `t`, static first, then the moving obstacles in slice order.
fn cause_at(
    model: &WorldModel,
    moving: &[MovingPrediction],
    clearance_um: f64,
    t: f64,
    p: [f64; 2],
) -> Option<BlockCause> {
    if !model.is_free_inflated(p).unwrap_or(false) {
        return Some(BlockCause::Static);
    }
    moving
        .iter()
        .find(|m| m.blocks(p, t, clearance_um))
        .map(|m| BlockCause::Moving(m.id))
}

/// The first sample at or after `now_s` that lies in a blocked cell of the model's inflated map
/// (or outside the map), or within `clearance_um` (R) of a moving obstacle's predicted shape at
/// that sample's time; `None` when the whole remaining trajectory is clear. Samples before
/// `now_s` are skipped. See the module docs for how densely to sample.
///
/// Errors naming the value on a non-finite or decreasing time, a non-finite point, an invalid
/// moving shape or velocity, or a negative clearance.
pub fn first_blockage(
    model: &WorldModel,
    samples: &[(f64, [f64; 2])],
    moving: &[MovingPrediction],
    clearance_um: f64,
    now_s: f64,
) -> Result<Option<Blockage>, WorldError> {
    check_inputs(samples, moving, clearance_um, now_s)?;
    let mut prev: Option<(f64, [f64; 2])> = None;
    for (i, &(t, p)) in samples.iter().enumerate() {
        if t < now_s {
            continue;
        }
        let Some(cause) = cause_at(model, moving, clearance_um, t, p) else {
            prev = Some((t, p));
            continue;
        };
        let t_hit = match prev {
            None => t,
            Some((t0, p0)) => entry_time(t0, p0, t, p, |tt, pp| match cause {
                BlockCause::Static => !model.is_free_inflated(pp).unwrap_or(false),
                BlockCause::Moving(id) => moving
                    .iter()
                    .any(|m| m.id == id && m.blocks(pp, tt, clearance_um)),
            }),
        };
        return Ok(Some(Blockage {
            t_s: t,
            point_um: p,
            time_to_collision_s: (t_hit - now_s).max(0.0),
            cause,
            sample_index: i,
        }));
    }
    Ok(None)
}

/// Bisects the straight segment from the free `(t0, p0)` to the blocked `(t1, p1)` for the
/// first blocked time (to 1e-9 of the interval).
fn entry_time(
    t0: f64,
    p0: [f64; 2],
    t1: f64,
    p1: [f64; 2],
    blocked: impl Fn(f64, [f64; 2]) -> bool,
) -> f64 {
    let at = |u: f64| {
        (
            t0 + u * (t1 - t0),
            [p0[0] + u * (p1[0] - p0[0]), p0[1] + u * (p1[1] - p0[1])],
        )
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..32 {
        let mid = 0.5 * (lo + hi);
        let (t, p) = at(mid);
        if blocked(t, p) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    at(hi).0
}

/// Time from `now_s` to the first blockage of the remaining trajectory, s, as
/// [`first_blockage`]'s `time_to_collision_s`; `f64::INFINITY` when it is clear (a metric).
pub fn min_time_to_collision(
    model: &WorldModel,
    samples: &[(f64, [f64; 2])],
    moving: &[MovingPrediction],
    clearance_um: f64,
    now_s: f64,
) -> Result<f64, WorldError> {
    Ok(first_blockage(model, samples, moving, clearance_um, now_s)?
        .map_or(f64::INFINITY, |b| b.time_to_collision_s))
}

/// The first point of a polyline whose clearance is below the required one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolylineBlock {
    /// Index of the segment (from `polyline[segment_index]` to the next vertex; for a single
    /// point, 0).
    pub segment_index: usize,
    /// The first point found, µm.
    pub point_um: [f64; 2],
    /// Arc length from the polyline's start to that point, µm.
    pub distance_along_um: f64,
}

/// The first point along `polyline` (IAPF's local path) that leaves the map or whose exact
/// clearance ([`WorldModel::clearance_um`]) is below `clearance_um`; `None` when the whole
/// polyline is clear. Static obstacles only (the prior included).
///
/// Marches each segment by sphere tracing: since clearance is 1-Lipschitz, a step of
/// `clearance − clearance_um` cannot skip a blocked point; steps are at least `cell_um / 16`,
/// so a graze deeper than `cell_um / 32` is never missed and the reported point is at most
/// `cell_um / 16` past the true first one.
///
/// Errors on a non-finite vertex, a negative clearance or one above [`WorldModel::cap_um`].
pub fn first_blocked_on_polyline(
    model: &WorldModel,
    polyline: &[[f64; 2]],
    clearance_um: f64,
) -> Result<Option<PolylineBlock>, WorldError> {
    if !(clearance_um.is_finite() && clearance_um >= 0.0 && clearance_um <= model.cap_um()) {
        return Err(WorldError::BadArgument(format!(
            "clearance_um must be in [0, cap_um = {}], got {clearance_um}",
            model.cap_um()
        )));
    }
    for (i, &p) in polyline.iter().enumerate() {
        check_point(&format!("polyline[{i}]"), p)?;
    }
    let min_step = model.config().cell_um / 16.0;
    let blocked_gap = |p: [f64; 2]| -> Option<f64> {
        // None: blocked; Some(gap): clearance to spare.
        let c = model.clearance_um(p).ok()?;
        (c >= clearance_um).then_some(c - clearance_um)
    };
    let mut along = 0.0;
    let n_seg = polyline.len().saturating_sub(1).max(1);
    for k in 0..n_seg.min(polyline.len()) {
        let a = polyline[k];
        let b = *polyline.get(k + 1).unwrap_or(&a);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let mut s = 0.0;
        loop {
            let u = if len > 0.0 { s / len } else { 0.0 };
            let p = [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
            match blocked_gap(p) {
                None => {
                    return Ok(Some(PolylineBlock {
                        segment_index: k,
                        point_um: p,
                        distance_along_um: along + s,
                    }));
                }
                Some(gap) => {
                    if s >= len {
                        break;
                    }
                    s = (s + gap.max(min_step)).min(len);
                }
            }
        }
        along += len;
    }
    Ok(None)
}
