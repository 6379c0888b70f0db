//! Follow mode (docs/design.md §3.9): the closed loop at the camera rate.
//!
//! ```text
//! plant frame ─► tracker (vision, or the ideal pose) ─► watchdog ─► controller ─► field
//!   program (eq. 23, phase advancing at 2πf) ─► allocation ─► plant command ─► next frame
//! ```
//!
//! Nothing in this loop reads ground truth except the metrics probe ([`TruthProbe`]), whose
//! samples go only into [`MetricsAccumulator`] and the log's `true_*` columns.
//!
//! Per frame:
//! 1. the plant delivers the next frame (it advanced one camera period under the last
//!    program);
//! 2. the tracker turns it into a pose or reports why not (lost, corrupt, outlier, not found);
//! 3. the watchdog: when no valid pose has arrived for `supervisor.watchdog_s`, the currents
//!    are zeroed (mode `watchdog`) until a pose arrives again; before that, a frame without a
//!    pose lets the controller coast (observer prediction or last command; mode `coast`);
//! 4. the controller steps (O(1)) and returns θ_C and f;
//! 5. the field generator builds the program for the next frame at the estimated position,
//!    scaled when a coil would saturate (counted);
//! 6. the plant is commanded, and the tracker's capture request for the coming capture (a
//!    window around its prediction, a binned scan, or a full frame) is sent; the frame's
//!    compute time (2–6) is recorded;
//! 7. the metrics probe samples the truth.
//!
//! The run ends when the controller reports the end of the path from the estimated pose
//! (then the currents are zeroed: mode `arrived`), or at `duration_s`.

use crate::capture_log::CaptureLog;
use crate::followed_path::FollowedPath;
use crate::frame_steps::{TruthProjector, control_position};
use crate::log::{LogRow, LoopMode};
use crate::loop_core::{LoopCore, LoopSettings};
use crate::metrics::Metrics;
use crate::rig::{Rig, TruthProbe};
use helinav_actuation::field_program::FieldProgram;
use helinav_actuation::system::CoilSystem;
use helinav_control::{Command, Observation, PathFollower};
use helinav_core::PlantError;
use helinav_vision::Tracker;

/// What a run produced.
#[derive(Debug, Clone)]
pub struct FollowOutcome {
    /// The metrics.
    pub metrics: Metrics,
    /// Per-frame log (empty unless `keep_log`).
    pub log: Vec<LogRow>,
    /// The captured camera windows, decimated (empty unless `keep_log`).
    pub captures: CaptureLog,
}

/// Why a run could not be carried out at all (not a task failure).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FollowError {
    /// The plant failed.
    #[error("plant: {0}")]
    Plant(#[from] PlantError),
}

/// Runs the loop on `rig` until the path's end or the duration.
#[allow(clippy::too_many_arguments)]
pub fn run_follow<R: Rig + ?Sized>(
    rig: &mut R,
    probe: &mut dyn TruthProbe<R>,
    tracker: &mut Tracker,
    controller: &mut dyn PathFollower,
    path: &mut FollowedPath,
    coils: &CoilSystem,
    s: &LoopSettings,
) -> Result<FollowOutcome, FollowError> {
    let mut core = LoopCore::start(rig, probe, coils, s)?;
    let mut projector = TruthProjector::default();
    let mut arrived = false;
    let mut last_est = None;
    let mut stop: Option<String> = None;
    for _ in 0..s.max_frames() {
        // 1. The frame, and the coils as the rig measured them over the last period.
        let (start, coil_stop) = core.next_frame(rig)?;
        if let Some(r) = coil_stop {
            stop.get_or_insert(r);
        }
        // 2. Perception.
        let (tr, pose) = core.perceive(tracker, &start.frame);
        // 3. Watchdog (and the camera's stop beyond it).
        let (watchdog_on, camera_stop) = core.watchdog(pose.is_some(), pose.is_some(), start.t_s);
        if let Some(r) = camera_stop {
            stop.get_or_insert(r);
        }
        // 4. Control.
        let last_heading = core.last_cmd.heading_rad;
        let (mode, cmd) = if let Some(r) = stop.as_deref() {
            core.faults.stop(r);
            (LoopMode::SafeStop, Command::stop(last_heading))
        } else if arrived {
            (LoopMode::Arrived, Command::stop(last_heading))
        } else if let Some(p) = pose {
            let obs = Observation {
                t_s: tr.t_s,
                position_um: p.position_um,
                heading_rad: p.heading_resolved.then_some(p.heading_rad),
            };
            last_est = Some(p.position_um);
            (
                LoopMode::Track,
                controller.step(&mut path.progress, &obs, start.dt_s),
            )
        } else if watchdog_on {
            core.counts.watchdog_frames += 1;
            (LoopMode::Watchdog, Command::stop(last_heading))
        } else {
            (
                LoopMode::Coast,
                controller.coast(&mut path.progress, start.dt_s),
            )
        };
        if mode == LoopMode::Track && controller.info().at_end {
            arrived = true;
        }
        core.last_cmd = cmd;
        // 5–6. Field program for the coming frame, allocated at the estimated position; the
        // command and the coming capture.
        let here = control_position(controller, last_est, s.dish_centre_um);
        let off = matches!(
            mode,
            LoopMode::Watchdog | LoopMode::Arrived | LoopMode::SafeStop
        ) || arrived;
        let field = core.actuate(rig, tracker, off, &cmd, here, start.now_s)?;
        let compute = start.compute(0.0);
        // 7. Metrics from the truth.
        let truth = probe.sample(rig);
        let err = projector.measure(&path.geometry, &truth);
        let tracking = mode == LoopMode::Track;
        core.record(
            &start,
            &truth,
            &err,
            true,
            tracking,
            pose.as_ref(),
            mode,
            &cmd,
            &field,
            compute,
        );
        if arrived || mode == LoopMode::SafeStop {
            break;
        }
    }
    if stop.is_some() {
        // Coils off at a safe stop.
        rig.command_program(&FieldProgram::off(rig.time_s()))?;
    }
    let truth = probe.sample(rig);
    let end = path.geometry.end();
    let dist_end = (truth.position_um[0] - end[0]).hypot(truth.position_um[1] - end[1]);
    let collisions = core.collision_frames();
    let reached = arrived && dist_end <= s.arrive_tolerance_um;
    let failure = follow_failure(stop.as_deref(), collisions, arrived, reached, dist_end, s);
    let (metrics, log, captures) = core.finish(
        &s.info,
        reached && collisions == 0 && stop.is_none(),
        failure,
    );
    Ok(FollowOutcome {
        metrics,
        log,
        captures,
    })
}

/// Why a follow run failed (`None`: it did not).
fn follow_failure(
    stop: Option<&str>,
    collisions: usize,
    arrived: bool,
    reached: bool,
    dist_end_um: f64,
    s: &LoopSettings,
) -> Option<String> {
    if let Some(r) = stop {
        Some(if collisions > 0 {
            format!("safe stop: {r} (collision in {collisions} frames)")
        } else {
            format!("safe stop: {r}")
        })
    } else if collisions > 0 {
        Some(format!("collision in {collisions} frames"))
    } else if !arrived {
        Some(format!(
            "the end of the path was not reached within {:.1} s ({:.1} µm short)",
            s.duration_s, dist_end_um
        ))
    } else if !reached {
        Some(format!(
            "stopped {dist_end_um:.1} µm from the end of the path (tolerance {:.1} µm)",
            s.arrive_tolerance_um
        ))
    } else {
        None
    }
}
