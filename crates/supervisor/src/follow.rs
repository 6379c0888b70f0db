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
use crate::frame_steps::{
    FieldGenerator, TruthProjector, Watchdog, capture_px, control_position, log_row, perceive,
};
use crate::geometry::PathGeometry;
use crate::log::{LogRow, LoopMode};
use crate::metrics::{EventCounts, FrameSample, Metrics, MetricsAccumulator, RunInfo};
use crate::reactions::FaultSupervisor;
use crate::rig::{Rig, TruthProbe};
use helinav_actuation::field_program::FieldProgram;
use helinav_actuation::layout::world_um_to_m;
use helinav_actuation::params::ActuationParams;
use helinav_actuation::system::CoilSystem;
use helinav_control::{Command, Observation, PathFollower, PathProgress};
use helinav_core::{CaptureRequest, PlantError, Vec2};
use helinav_vision::Tracker;
use std::time::Instant;

/// The loop's settings (from the scenario).
#[derive(Debug, Clone)]
pub struct FollowSettings {
    /// Longest run, s.
    pub duration_s: f64,
    /// Camera period, s.
    pub frame_period_s: f64,
    /// Watchdog timeout, s.
    pub watchdog_s: f64,
    /// Field amplitude, mT.
    pub field_mt: f64,
    /// Coil current time constant the field generator pre-compensates, s.
    pub coil_tau_s: f64,
    /// Propulsion-axis pitch α, rad.
    pub pitch_rad: f64,
    /// Where the dish centre is in the world, µm (actuation frame origin).
    pub dish_centre_um: Vec2,
    /// Success: the true centroid within this distance of the path's end, µm.
    pub arrive_tolerance_um: f64,
    /// The metrics' header.
    pub info: RunInfo,
    /// Keep the per-frame log.
    pub keep_log: bool,
    /// The coils' parameters (the coil monitor's amplifier model, the allocation's mask).
    pub actuation: ActuationParams,
}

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
    progress: &mut PathProgress,
    coils: &CoilSystem,
    metrics_path: &PathGeometry,
    s: &FollowSettings,
) -> Result<FollowOutcome, FollowError> {
    let mut acc = MetricsAccumulator::new();
    let mut counts = EventCounts::default();
    let mut log = Vec::new();
    let mut captures = if s.keep_log {
        CaptureLog::for_camera(s.frame_period_s)
    } else {
        CaptureLog::default()
    };
    let mut generator =
        FieldGenerator::new(s.field_mt, s.pitch_rad, s.coil_tau_s, s.frame_period_s);
    let mut last_t: Option<f64> = None;
    let mut projector = TruthProjector::default();
    let mut last_cmd = Command::stop(0.0);
    let mut watchdog = Watchdog::default();
    let mut arrived = false;
    let mut last_est: Option<Vec2> = None;
    let mut faults = FaultSupervisor::new(&s.actuation, coils, s.watchdog_s);
    let mut stop: Option<String> = None;
    // Start with the coils off until the first frame is seen.
    let off0 = FieldProgram::off(rig.time_s());
    rig.command_program(&off0)?;
    faults.commanded(&off0);
    let _ = probe.sample(rig);
    let max_frames = (s.duration_s / s.frame_period_s).ceil() as u64 + 1;
    for _ in 0..max_frames {
        let frame = rig.next_frame()?;
        captures.push(&frame);
        let capture = capture_px(&frame);
        let t_start = Instant::now();
        let t = frame.t_s;
        let dt = last_t.map_or(s.frame_period_s, |t0| (t - t0).max(1e-6));
        last_t = Some(t);
        // 1b. The coils as the rig measured them over the last period.
        if let Some(r) =
            faults.check_coils(rig.measured_currents_a(), s.frame_period_s, rig.time_s())
        {
            stop.get_or_insert(r);
        }
        // 2. Perception.
        let (tr, pose) = perceive(tracker, &frame, &mut counts);
        // 3. Watchdog (and the camera's stop beyond it).
        let watchdog_on = watchdog.update(pose.is_some(), t, s.watchdog_s, &mut counts);
        if let Some(r) = faults.check_camera(pose.is_some(), t) {
            stop.get_or_insert(r);
        }
        // 4. Control.
        let (mode, cmd) = if let Some(r) = stop.as_deref() {
            faults.stop(r);
            (LoopMode::SafeStop, Command::stop(last_cmd.heading_rad))
        } else if arrived {
            (LoopMode::Arrived, Command::stop(last_cmd.heading_rad))
        } else if let Some(p) = pose {
            let obs = Observation {
                t_s: tr.t_s,
                position_um: p.position_um,
                heading_rad: p.heading_resolved.then_some(p.heading_rad),
            };
            last_est = Some(p.position_um);
            (LoopMode::Track, controller.step(progress, &obs, dt))
        } else if watchdog_on {
            counts.watchdog_frames += 1;
            (LoopMode::Watchdog, Command::stop(last_cmd.heading_rad))
        } else {
            (LoopMode::Coast, controller.coast(progress, dt))
        };
        if mode == LoopMode::Track && controller.info().at_end {
            arrived = true;
        }
        last_cmd = cmd;
        // 5. Field program for the coming frame, allocated at the estimated position.
        let est_p = control_position(controller, last_est, s.dish_centre_um);
        let p_m = world_um_to_m(est_p, s.dish_centre_um, 0.0);
        let off = matches!(
            mode,
            LoopMode::Watchdog | LoopMode::Arrived | LoopMode::SafeStop
        ) || arrived;
        let now = rig.time_s();
        generator.fixed_a = *faults.health().fixed_a();
        let field = generator.program(faults.health().system(), off, &cmd, &p_m, now);
        let (program, saturated) = (field.program, field.saturated);
        // 6. Command.
        rig.command_program(&program)?;
        faults.commanded(&program);
        // The coming capture is taken one period from now.
        let req = tracker.capture_request(rig.time_s() + s.frame_period_s);
        if rig.request_capture(req).is_err() {
            rig.request_capture(CaptureRequest::Full)?;
        }
        let compute_ms = t_start.elapsed().as_secs_f64() * 1e3;
        // 7. Metrics from the truth.
        let truth = probe.sample(rig);
        let err = projector.measure(metrics_path, &truth);
        acc.push(FrameSample {
            t_s: truth.t_s,
            e_d_um: err.e_d_um,
            e_theta_rad: err.e_theta_rad,
            e_theta_1rot_rad: err.e_theta_1rot_rad,
            tracking: mode == LoopMode::Track,
            collision: truth.collision,
            clearance_um: truth.clearance_um,
            position_um: truth.position_um,
            heading_rad: truth.heading_rad,
            saturated,
            course_speed_um_s: err.course_speed_um_s,
            compute_ms,
        });
        if s.keep_log {
            log.push(log_row(
                &truth,
                capture,
                pose.as_ref(),
                &err,
                mode,
                &cmd,
                &field,
                now,
                compute_ms,
            ));
        }
        if arrived || mode == LoopMode::SafeStop {
            break;
        }
    }
    if stop.is_some() {
        // Coils off at a safe stop.
        rig.command_program(&FieldProgram::off(rig.time_s()))?;
    }
    let truth = probe.sample(rig);
    let end = metrics_path.end();
    let dist_end = (truth.position_um[0] - end[0]).hypot(truth.position_um[1] - end[1]);
    let collisions = acc.samples().iter().filter(|x| x.collision).count();
    let reached = arrived && dist_end <= s.arrive_tolerance_um;
    let failure = if let Some(r) = &stop {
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
            s.duration_s, dist_end
        ))
    } else if !reached {
        Some(format!(
            "stopped {dist_end:.1} µm from the end of the path (tolerance {:.1} µm)",
            s.arrive_tolerance_um
        ))
    } else {
        None
    };
    let mut metrics = acc.finish(
        &s.info,
        &counts,
        reached && collisions == 0 && stop.is_none(),
        failure,
    );
    metrics.reactions = Some(faults.finish(&counts));
    Ok(FollowOutcome {
        metrics,
        log,
        captures,
    })
}
