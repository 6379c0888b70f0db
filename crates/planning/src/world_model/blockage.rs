//! The blockage check (docs/design.md §3.4, §3.9, §3.10): every frame, the remaining trajectory
//! against the known static obstacles (the inflated map, the exact distance to the shapes) and
//! each moving obstacle's constant-velocity prediction, in one call
//! ([`WorldModel::first_blockage`]).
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
    /// A known static obstacle (see [`WorldModel::statically_clear`]; the prior included), or
    /// the wall (the workspace edge).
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
    /// Time from `now_s` until the trajectory becomes blocked, s (≥ 0). A moving obstacle's: the
    /// entry time found by bisection on the straight segment between the previous sample and
    /// this one (exact for a straight trajectory at constant speed), `t_s − now_s` when this is
    /// the first sample checked; a static obstacle's: `t_s − now_s`.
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

/// Shape-estimate jitter the static check tolerates, µm: a point is statically clear when its
/// exact distance to every obstacle shape is at least the required clearance less this.
pub const SHAPE_JITTER_UM: f64 = 2.0;

impl WorldModel {
    /// Is `p_um` clear of the known static obstacles and the wall by `required_um` µm (less
    /// [`SHAPE_JITTER_UM`] of shape-estimate jitter)? The inflated grid answers where it can (a
    /// free inflated cell is clear: the blocked cells cover every shape and the wall); elsewhere
    /// the exact distance to the shapes and to the wall ([`WorldModel::wall_gap_um`]) decides,
    /// so that a trajectory verified against the true geometry is not called blocked by the
    /// cells' discretisation. A point outside the map (or not finite) is never clear.
    pub fn statically_clear(&self, p_um: [f64; 2], required_um: f64) -> bool {
        if self.is_free_inflated(p_um).unwrap_or(false) {
            return true;
        }
        let inside_map = p_um[0] >= 0.0
            && p_um[1] >= 0.0
            && p_um[0] <= self.blocked().width_um()
            && p_um[1] <= self.blocked().height_um();
        inside_map
            && self.wall_gap_um(p_um) >= required_um - SHAPE_JITTER_UM
            && self
                .obstacles()
                .all(|(_, sh)| sh.signed_distance(p_um) >= required_um - SHAPE_JITTER_UM)
    }

    /// The first of `samples` (`(t_s, [x, y] µm)`) that is not [statically
    /// clear](Self::statically_clear) by `required_um` µm, with cause [`BlockCause::Static`] and
    /// time to collision `t_s − now_s` (at least 0); `None` when every sample is clear. Every
    /// sample counts, those before `now_s` included.
    pub fn first_static_blockage(
        &self,
        samples: &[(f64, [f64; 2])],
        now_s: f64,
        required_um: f64,
    ) -> Option<Blockage> {
        samples
            .iter()
            .enumerate()
            .find(|(_, (_, p))| !self.statically_clear(*p, required_um))
            .map(|(i, &(t, p))| Blockage {
                t_s: t,
                point_um: p,
                time_to_collision_s: (t - now_s).max(0.0),
                cause: BlockCause::Static,
                sample_index: i,
            })
    }

    /// The blockage check: the first blockage of `samples` (`(t_s, [x, y] µm)`, sampled as the
    /// module docs say), the static obstacles ([`Self::first_static_blockage`] by `required_um`
    /// µm) over all of them, the moving obstacles' predictions over the samples up to
    /// `moving_until_s` (s, absolute time): a sample at or after `now_s` (s) blocks when it lies
    /// within `moving_clearance_um` µm of a predicted shape at its time (signed distance ≤
    /// clearance, the moving obstacles in slice order), timed by bisection from the previous
    /// clear sample. When both find a blockage the earlier sample time wins (the static one on a
    /// tie); `None` when the samples are clear of both.
    ///
    /// With moving predictions, errors naming the value on a non-finite or decreasing time or a
    /// non-finite point among the samples up to `moving_until_s`, an invalid moving shape or
    /// velocity, a negative `moving_clearance_um` or a non-finite `now_s`; without any, the
    /// static check needs no validation (a non-finite point is not statically clear).
    pub fn first_blockage(
        &self,
        samples: &[(f64, [f64; 2])],
        moving: &[MovingPrediction],
        moving_clearance_um: f64,
        moving_until_s: f64,
        now_s: f64,
        required_um: f64,
    ) -> Result<Option<Blockage>, WorldError> {
        let stat = self.first_static_blockage(samples, now_s, required_um);
        if moving.is_empty() {
            return Ok(stat);
        }
        let end = samples.partition_point(|x| x.0 <= moving_until_s);
        let mov = first_moving_blockage(&samples[..end], moving, moving_clearance_um, now_s)?;
        Ok(match (stat, mov) {
            (Some(a), Some(b)) => Some(if b.t_s < a.t_s { b } else { a }),
            (a, b) => a.or(b),
        })
    }
}

/// The first sample at or after `now_s` within `clearance_um` of a moving obstacle's predicted
/// shape at that sample's time (see [`WorldModel::first_blockage`]); `None` when none is. Reads
/// only the predictions and the samples, not the map.
fn first_moving_blockage(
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
        let Some(id) = moving
            .iter()
            .find(|m| m.blocks(p, t, clearance_um))
            .map(|m| m.id)
        else {
            prev = Some((t, p));
            continue;
        };
        let t_hit = match prev {
            None => t,
            Some((t0, p0)) => entry_time(t0, p0, t, p, |tt, pp| {
                moving
                    .iter()
                    .any(|m| m.id == id && m.blocks(pp, tt, clearance_um))
            }),
        };
        return Ok(Some(Blockage {
            t_s: t,
            point_um: p,
            time_to_collision_s: (t_hit - now_s).max(0.0),
            cause: BlockCause::Moving(id),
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
