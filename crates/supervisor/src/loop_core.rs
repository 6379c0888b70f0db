//! The loop core that the follow loop and the navigation loop share (docs/design.md §3.9):
//! one set of settings ([`LoopSettings`]) and one per-frame machinery ([`LoopCore`]) for what
//! both loops do around their own decisions:
//!
//! 1. [`LoopCore::start`]: the coils off until the first frame is seen;
//! 2. [`LoopCore::next_frame`]: the next frame, the period since the last, the coils as the rig
//!    measured them (a coil fault is a stop reason);
//! 3. [`LoopCore::perceive`]: the robot's pose from the frame, its losses counted;
//! 4. [`LoopCore::watchdog`]: the watchdog and the camera's stop beyond it;
//! 5. [`LoopCore::actuate`]: the field program for the coming frame at the estimated position,
//!    the command, and the capture request for the coming frame (a full frame when the rig
//!    refuses a window);
//! 6. [`LoopCore::record`]: the frame's metrics sample and log row, from the probe's truth;
//! 7. [`LoopCore::finish`]: the metrics and the reactions' summary.
//!
//! Each loop keeps its own state and decisions (the follow loop: one reference; the navigation
//! loop: map, plans, modes) and calls these steps in the same order every frame.

use crate::capture_log::CaptureLog;
use crate::frame_steps::{
    FieldGenerator, FieldStep, TruthErrors, Watchdog, capture_px, log_row, perceive,
};
use crate::log::{LogRow, LoopMode};
use crate::metrics::{EventCounts, FrameSample, Metrics, MetricsAccumulator, RunInfo};
use crate::reactions::FaultSupervisor;
use crate::rig::{Rig, TruthProbe, TruthSample};
use helinav_actuation::field_program::FieldProgram;
use helinav_actuation::layout::world_um_to_m;
use helinav_actuation::params::ActuationParams;
use helinav_actuation::system::CoilSystem;
use helinav_control::Command;
use helinav_core::{CaptureRequest, Frame, PlantError, Vec2};
use helinav_vision::{RobotEstimate, TrackResult, Tracker};
use std::time::Instant;

/// The settings both loops share (from the scenario: [`LoopSettings::from_scenario`]).
#[derive(Debug, Clone)]
pub struct LoopSettings {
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
    /// Success: the true centroid within this distance of the end (the path's or the goal),
    /// µm.
    pub arrive_tolerance_um: f64,
    /// The metrics' header.
    pub info: RunInfo,
    /// Keep the per-frame log.
    pub keep_log: bool,
    /// The coils' parameters (the coil monitor's amplifier model, the allocation's mask).
    pub actuation: ActuationParams,
}

impl LoopSettings {
    /// Most frames a run of `duration_s` may take.
    pub fn max_frames(&self) -> u64 {
        (self.duration_s / self.frame_period_s).ceil() as u64 + 1
    }
}

/// What the start of a frame established ([`LoopCore::next_frame`]).
#[derive(Debug)]
pub struct FrameStart {
    /// The frame.
    pub frame: Frame,
    /// The full-frame pixels its image covers, for the log.
    pub capture_px: Option<[u32; 4]>,
    /// When the frame's compute began (wall clock).
    pub compute_start: Instant,
    /// The loop thread's CPU time then, s (`None` without a thread clock).
    pub cpu_start_s: Option<f64>,
    /// Capture time of the frame, s.
    pub t_s: f64,
    /// The rig's clock now, s.
    pub now_s: f64,
    /// Time since the last frame's capture, s (one period for the first frame).
    pub dt_s: f64,
}

impl FrameStart {
    /// The frame's compute so far: wall time since its receipt less `excluded_s` (time spent
    /// waiting on a lockstep rig's behalf, not computing), and the loop thread's CPU time.
    pub fn compute(&self, excluded_s: f64) -> FrameCompute {
        let wall = (self.compute_start.elapsed().as_secs_f64() - excluded_s).max(0.0);
        FrameCompute {
            wall_ms: wall * 1e3,
            cpu_ms: match (self.cpu_start_s, crate::cpu_clock::thread_cpu_s()) {
                (Some(a), Some(b)) => Some((b - a) * 1e3),
                _ => None,
            },
        }
    }
}

/// One frame's compute time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameCompute {
    /// Wall time, ms.
    pub wall_ms: f64,
    /// CPU time of the loop's thread, ms (`None` without a thread clock).
    pub cpu_ms: Option<f64>,
}

/// The per-frame machinery both loops share, and what it accumulates.
pub struct LoopCore {
    /// The metrics' samples.
    pub acc: MetricsAccumulator,
    /// Event counters of the run.
    pub counts: EventCounts,
    /// The per-frame log (empty unless `keep_log`).
    pub log: Vec<LogRow>,
    /// The captured camera windows, decimated (empty unless `keep_log`).
    pub captures: CaptureLog,
    /// The reactions to faults (coil monitor, re-allocation, camera stop).
    pub faults: FaultSupervisor,
    /// The last command given, held by a stop.
    pub last_cmd: Command,
    generator: FieldGenerator,
    watchdog: Watchdog,
    last_t: Option<f64>,
    frame_period_s: f64,
    watchdog_s: f64,
    dish_centre_um: Vec2,
    keep_log: bool,
}

impl LoopCore {
    /// Starts a run on `rig`: the coils off until the first frame is seen, and the probe's first
    /// sample (the start of its course window).
    pub fn start<R: Rig + ?Sized>(
        rig: &mut R,
        probe: &mut dyn TruthProbe<R>,
        coils: &CoilSystem,
        s: &LoopSettings,
    ) -> Result<Self, PlantError> {
        let mut faults = FaultSupervisor::new(&s.actuation, coils, s.watchdog_s);
        let off0 = FieldProgram::off(rig.time_s());
        rig.command_program(&off0)?;
        faults.commanded(&off0);
        let _ = probe.sample(rig);
        Ok(LoopCore {
            acc: MetricsAccumulator::new(),
            counts: EventCounts::default(),
            log: Vec::new(),
            captures: if s.keep_log {
                CaptureLog::for_camera(s.frame_period_s)
            } else {
                CaptureLog::default()
            },
            faults,
            last_cmd: Command::stop(0.0),
            generator: FieldGenerator::new(s.field_mt, s.pitch_rad, s.coil_tau_s, s.frame_period_s),
            watchdog: Watchdog::default(),
            last_t: None,
            frame_period_s: s.frame_period_s,
            watchdog_s: s.watchdog_s,
            dish_centre_um: s.dish_centre_um,
            keep_log: s.keep_log,
        })
    }

    /// The next frame from the rig (kept for the capture log), and a stop reason when the
    /// coils, as the rig measured them over the last period, show a fault the reactions cannot
    /// mask.
    pub fn next_frame<R: Rig + ?Sized>(
        &mut self,
        rig: &mut R,
    ) -> Result<(FrameStart, Option<String>), PlantError> {
        let frame = rig.next_frame()?;
        self.captures.push(&frame);
        let capture_px = capture_px(&frame);
        let compute_start = Instant::now();
        let cpu_start_s = crate::cpu_clock::thread_cpu_s();
        let t_s = frame.t_s;
        let now_s = rig.time_s();
        let dt_s = self
            .last_t
            .map_or(self.frame_period_s, |t0| (t_s - t0).max(1e-6));
        self.last_t = Some(t_s);
        let stop = self
            .faults
            .check_coils(rig.measured_currents_a(), self.frame_period_s, now_s);
        Ok((
            FrameStart {
                frame,
                capture_px,
                compute_start,
                cpu_start_s,
                t_s,
                now_s,
                dt_s,
            },
            stop,
        ))
    }

    /// The robot's pose from `frame` (a measurement the tracker accepted), its losses counted.
    pub fn perceive(
        &mut self,
        tracker: &mut Tracker,
        frame: &Frame,
    ) -> (TrackResult, Option<RobotEstimate>) {
        perceive(tracker, frame, &mut self.counts)
    }

    /// The watchdog at capture time `t_s` (whether the frame brought a pose) and the camera
    /// check (whether it brought content the loop could use): whether the watchdog is tripped,
    /// and a stop reason when the camera has been gone for longer than it allows.
    pub fn watchdog(&mut self, pose: bool, content: bool, t_s: f64) -> (bool, Option<String>) {
        let tripped = self
            .watchdog
            .update(pose, t_s, self.watchdog_s, &mut self.counts);
        (tripped, self.faults.check_camera(content, t_s))
    }

    /// Actuates the coming frame: the program for `cmd` allocated at `here_um` (coils off when
    /// `off`) on the coils the reactions left healthy, played from `now_s`; then the capture
    /// request for the coming frame (a full frame when the rig refuses a window).
    pub fn actuate<R: Rig + ?Sized>(
        &mut self,
        rig: &mut R,
        tracker: &Tracker,
        off: bool,
        cmd: &Command,
        here_um: Vec2,
        now_s: f64,
    ) -> Result<FieldStep, PlantError> {
        let p_m = world_um_to_m(here_um, self.dish_centre_um, 0.0);
        self.generator.fixed_a = *self.faults.health().fixed_a();
        let field = self
            .generator
            .program(self.faults.health().system(), off, cmd, &p_m, now_s);
        rig.command_program(&field.program)?;
        self.faults.commanded(&field.program);
        // The coming capture is taken one period from now.
        if rig
            .request_capture(tracker.capture_request(now_s + self.frame_period_s))
            .is_err()
        {
            rig.request_capture(CaptureRequest::Full)?;
        }
        Ok(field)
    }

    /// Records one frame from the probe's `truth` and its errors `err` against the path being
    /// followed: the metrics sample when `sample` (with `tracking` for the tracking-only
    /// statistics) and, with `keep_log`, the log row.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        start: &FrameStart,
        truth: &TruthSample,
        err: &TruthErrors,
        sample: bool,
        tracking: bool,
        pose: Option<&RobotEstimate>,
        mode: LoopMode,
        cmd: &Command,
        field: &FieldStep,
        compute: FrameCompute,
    ) {
        let compute_ms = compute.wall_ms;
        if sample {
            self.acc.push(FrameSample {
                t_s: truth.t_s,
                e_d_um: err.e_d_um,
                e_theta_rad: err.e_theta_rad,
                e_theta_1rot_rad: err.e_theta_1rot_rad,
                tracking,
                collision: truth.collision,
                wall_contact: truth.wall_contact,
                clearance_um: truth.clearance_um,
                position_um: truth.position_um,
                heading_rad: truth.heading_rad,
                saturated: field.saturated,
                course_speed_um_s: err.course_speed_um_s,
                compute_ms,
                cpu_ms: compute.cpu_ms,
            });
        }
        if self.keep_log {
            self.log.push(log_row(
                truth,
                start.capture_px,
                pose,
                err,
                mode,
                cmd,
                field,
                start.now_s,
                compute_ms,
            ));
        }
    }

    /// Frames with the true footprint over a true obstacle so far.
    pub fn collision_frames(&self) -> usize {
        self.acc.samples().iter().filter(|x| x.collision).count()
    }

    /// The run's metrics (`success` and `failure` judged by the loop) with the reactions'
    /// summary, and what the core kept: the log and the captures.
    pub fn finish(
        self,
        info: &RunInfo,
        success: bool,
        failure: Option<String>,
    ) -> (Metrics, Vec<LogRow>, CaptureLog) {
        let mut metrics = self.acc.finish(info, &self.counts, success, failure);
        metrics.reactions = Some(self.faults.finish(&self.counts));
        (metrics, self.log, self.captures)
    }
}
