//! The steps the follow loop and the navigation loop share, each written once: the field
//! program for the coming frame (eq. 23 at the estimated position, the phase carried across
//! frames), the true errors against the path being followed (for the metrics only), and the
//! log row of a frame.

use crate::geometry::{PathGeometry, chord_direction_rad, course_error_rad};
use crate::log::{LogRow, LoopMode};
use crate::metrics::EventCounts;
use crate::rig::TruthSample;
use helinav_actuation::system::CoilSystem;
use helinav_actuation::{FieldProgram, rotating_field_program};
use helinav_control::{Command, PathFollower};
use helinav_core::Vec2;
use helinav_core::{Frame, FrameContent};
use helinav_vision::{RobotEstimate, TrackResult, TrackStatus, Tracker};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Turns each frame's command into the rotating-field program that holds until the next frame,
/// with the field's phase continuous from frame to frame.
#[derive(Debug, Clone)]
pub struct FieldGenerator {
    /// Field amplitude, mT.
    pub field_mt: f64,
    /// Propulsion-axis pitch α, rad.
    pub pitch_rad: f64,
    /// Coil current time constant the program pre-compensates, s.
    pub coil_tau_s: f64,
    /// Camera period, s: the program's phase advances by 2πf over it.
    pub frame_period_s: f64,
    /// Currents of coils stuck at a current of their own, A (0 for the others): their field
    /// is cancelled by the coils the allocation uses.
    pub fixed_a: [f64; helinav_actuation::COIL_COUNT],
    phase_rad: f64,
}

/// What [`FieldGenerator::program`] made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldStep {
    /// The program to play.
    pub program: FieldProgram,
    /// Uniform field scale (1: unsaturated; 0: the coils cannot make the field).
    pub scale: f64,
    /// The field was scaled down (or could not be made).
    pub saturated: bool,
}

impl FieldGenerator {
    /// A generator starting at phase 0.
    pub fn new(field_mt: f64, pitch_rad: f64, coil_tau_s: f64, frame_period_s: f64) -> Self {
        FieldGenerator {
            field_mt,
            pitch_rad,
            coil_tau_s,
            frame_period_s,
            fixed_a: [0.0; helinav_actuation::COIL_COUNT],
            phase_rad: 0.0,
        }
    }

    /// The program for `cmd` allocated at `p_m` (m, actuation frame) from `now_s`; coils off
    /// when `off` or when the command does not rotate. When the coils cannot make the field
    /// (failed coils, rank loss) the coils are off and the frame counts as saturated: never a
    /// silently wrong command.
    pub fn program(
        &mut self,
        coils: &CoilSystem,
        off: bool,
        cmd: &Command,
        p_m: &Vector3<f64>,
        now_s: f64,
    ) -> FieldStep {
        let step = if off || cmd.frequency_hz.is_nan() || cmd.frequency_hz <= 0.0 {
            FieldStep {
                program: FieldProgram::off(now_s),
                scale: 1.0,
                saturated: false,
            }
        } else {
            match rotating_field_program(
                coils,
                p_m,
                cmd.heading_rad,
                self.pitch_rad,
                self.field_mt,
                cmd.frequency_hz,
                now_s,
                self.phase_rad,
                self.coil_tau_s,
            )
            .and_then(|c| helinav_actuation::compensate_fixed_coils(coils, p_m, &self.fixed_a, c))
            {
                Ok(c) => FieldStep {
                    program: c.program,
                    scale: c.scale,
                    saturated: c.saturated,
                },
                Err(_) => FieldStep {
                    program: FieldProgram::off(now_s),
                    scale: 0.0,
                    saturated: true,
                },
            }
        };
        // The commanded (uncompensated) field phase advances at 2πf over the coming period.
        self.phase_rad = (self.phase_rad + TAU * step.program.frequency_hz * self.frame_period_s)
            .rem_euclid(TAU);
        step
    }
}

/// The position to act on: the controller's own estimate (observer or measurement), else the
/// last measurement, else `fallback`.
pub fn control_position(c: &dyn PathFollower, last: Option<Vec2>, fallback: Vec2) -> Vec2 {
    let p = c.info().position_um;
    if p[0].is_finite() && p[1].is_finite() && (p[0] != 0.0 || p[1] != 0.0) {
        p
    } else {
        last.unwrap_or(fallback)
    }
}

/// The true errors of one frame against the path being followed (metrics only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthErrors {
    /// Signed cross-track error E_d of the true centroid, µm.
    pub e_d_um: f64,
    /// Course error E_θ over the N-rotation course window, rad (`None` when the robot does
    /// not move).
    pub e_theta_rad: Option<f64>,
    /// Course error E_θ over the one-rotation window, rad.
    pub e_theta_1rot_rad: Option<f64>,
    /// The true centroid's projection on the path, µm.
    pub ref_um: Vec2,
    /// True course speed, µm/s.
    pub course_speed_um_s: f64,
}

/// Projects the truth onto a path frame after frame, keeping the segment hints.
#[derive(Debug, Clone, Default)]
pub struct TruthProjector {
    segment: usize,
    window: [usize; 2],
    window_1rot: [usize; 2],
}

/// How far ahead of its hint a projection searches, µm.
const PROJECTION_WINDOW_UM: f64 = 150.0;

impl TruthProjector {
    /// Hints at the path's start (after the path changed).
    pub fn reset(&mut self) {
        *self = TruthProjector::default();
    }

    /// E_d, E_θ (both windows) and the reference point of `truth` on `path`. E_θ compares the
    /// true course with the path's mean direction over the same window (the chord between
    /// the window's ends projected on the path), so that curvature adds no lag to it.
    pub fn measure(&mut self, path: &PathGeometry, truth: &TruthSample) -> TruthErrors {
        let proj = path.project(truth.position_um, self.segment, PROJECTION_WINDOW_UM);
        self.segment = proj.segment;
        let e_theta_rad = window_error(
            path,
            &proj,
            &mut self.window,
            truth.course_window_um,
            truth.course_um_s,
        );
        let e_theta_1rot_rad = window_error(
            path,
            &proj,
            &mut self.window_1rot,
            truth.course_1rot_window_um,
            truth.course_1rot_um_s,
        );
        TruthErrors {
            e_d_um: proj.e_d_um,
            e_theta_rad,
            e_theta_1rot_rad,
            ref_um: proj.point,
            course_speed_um_s: truth.course_um_s[0].hypot(truth.course_um_s[1]),
        }
    }
}

/// E_θ of one course window: the course against the chord of the window ends' projections
/// (the path direction at the current projection when the window is not defined).
fn window_error(
    path: &PathGeometry,
    proj: &crate::geometry::MetricProjection,
    hints: &mut [usize; 2],
    window: Option<[Vec2; 2]>,
    course_um_s: Vec2,
) -> Option<f64> {
    let gamma = match window {
        Some([w0, w1]) => {
            let a = path.project(w0, hints[0], PROJECTION_WINDOW_UM);
            let b = path.project(w1, hints[1], PROJECTION_WINDOW_UM);
            *hints = [a.segment, b.segment];
            chord_direction_rad(&a, &b).unwrap_or(proj.gamma_rad)
        }
        None => proj.gamma_rad,
    };
    course_error_rad(gamma, course_um_s)
}

/// The log row of one frame; `capture_px` is the frame's covered full-frame pixels
/// (column, row, width, height), px, when it carried an image.
#[allow(clippy::too_many_arguments)]
pub fn log_row(
    truth: &TruthSample,
    capture_px: Option<[u32; 4]>,
    pose: Option<&RobotEstimate>,
    err: &TruthErrors,
    mode: LoopMode,
    cmd: &Command,
    field: &FieldStep,
    now_s: f64,
    compute_ms: f64,
) -> LogRow {
    LogRow {
        t_s: truth.t_s,
        true_um: truth.position_um,
        true_heading_rad: truth.heading_rad,
        true_course_rad: if err.course_speed_um_s > 1e-9 {
            truth.course_um_s[1].atan2(truth.course_um_s[0])
        } else {
            f64::NAN
        },
        est_um: pose.map(|p| p.position_um),
        est_heading_rad: pose.map(|p| p.heading_rad),
        ref_um: err.ref_um,
        e_d_um: err.e_d_um,
        e_theta_rad: err.e_theta_rad.unwrap_or(f64::NAN),
        mode,
        cmd_heading_rad: cmd.heading_rad,
        cmd_speed_um_s: cmd.speed_um_s,
        cmd_frequency_hz: cmd.frequency_hz,
        field_scale: field.scale,
        currents_a: field.program.currents_at(now_s).to_vec(),
        compute_ms,
        capture_px,
        collision: truth.collision,
    }
}

/// The full-frame pixels a frame's image covers, (column, row, width, height), px (`None`
/// for pose and lost frames).
pub fn capture_px(frame: &Frame) -> Option<[u32; 4]> {
    match &frame.content {
        FrameContent::Image(img) => {
            let (c, r, w, h) = img.covered_px();
            Some([c, r, w, h])
        }
        _ => None,
    }
}

/// The robot's pose from one frame (a measurement the tracker accepted, never a prediction),
/// with the frame's losses counted.
pub fn perceive(
    tracker: &mut Tracker,
    frame: &Frame,
    counts: &mut EventCounts,
) -> (TrackResult, Option<RobotEstimate>) {
    let tr = tracker.update(frame);
    let pose = tr
        .robot
        .filter(|_| matches!(tr.status, TrackStatus::Tracked | TrackStatus::Acquired));
    match &tr.status {
        TrackStatus::FrameLost => counts.lost_frames += 1,
        TrackStatus::Outlier { .. } => counts.outliers += 1,
        _ => {}
    }
    if pose.is_none() {
        counts.no_pose_frames += 1;
    }
    (tr, pose)
}

/// The watchdog (docs/design.md §3.9): trips when no valid pose has arrived for its timeout,
/// and stays tripped until one arrives.
#[derive(Debug, Clone, Default)]
pub struct Watchdog {
    last_pose_s: Option<f64>,
    tripped: bool,
}

impl Watchdog {
    /// One frame at `t_s`: whether it brought a pose; returns whether the watchdog is tripped
    /// (a trip is counted once, when it happens).
    pub fn update(
        &mut self,
        pose: bool,
        t_s: f64,
        timeout_s: f64,
        counts: &mut EventCounts,
    ) -> bool {
        if pose {
            self.last_pose_s = Some(t_s);
            self.tripped = false;
        } else {
            let since = self.last_pose_s.map_or(f64::INFINITY, |t0| t_s - t0);
            if since > timeout_s && !self.tripped {
                self.tripped = true;
                counts.watchdog_trips += 1;
            }
        }
        self.tripped
    }
}
