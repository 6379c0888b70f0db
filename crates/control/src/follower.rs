//! The path-follower boundary ([`PathFollower`]: observation in, field command out) and the one
//! generic follower [`Follower`] that every named controller is built from: path progress and
//! errors (eqs. 2, 3, 17), a guidance law (PLOS, PID, PLOS-PID, ILOS), optionally the ESO
//! (eq. 15) with the velocity-space compensation of eq. 21, and the speed → frequency map.
//!
//! Timing: the follower is stepped once per camera frame. A measurement may show the robot
//! `latency_frames` frames late; the command computed now acts until the next frame. The ESO
//! therefore predicts each measurement with the command that was acting when it was taken.

use crate::eso::{Discretisation, Eso};
use crate::guidance::{Geometry, GuidanceLaw};
use crate::heading::{CourseFromPositions, heading_error};
use crate::path::dist;
use crate::progress::{PathProgress, Projection};
use crate::speed::{SpeedMap, compensate};
use helinav_core::Vec2;
use std::collections::VecDeque;

/// What the controller is told each frame (from vision or the ideal sensor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Capture time of the measurement, s.
    pub t_s: f64,
    /// Measured centroid, world frame, µm.
    pub position_um: Vec2,
    /// Measured body-axis heading, rad (from +x, CCW), if the sensor resolves it.
    pub heading_rad: Option<f64>,
}

/// What the controller asks of the field generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Commanded propulsion heading θ_C (the field's rotation axis in the plane), rad.
    pub heading_rad: f64,
    /// The in-plane speed the commanded frequency gives by eq. 1, µm/s.
    pub speed_um_s: f64,
    /// Rotation frequency f of the field, Hz (0 = stop), never above step-out.
    pub frequency_hz: f64,
}

impl Command {
    /// A stop (f = 0) keeping `heading_rad`.
    pub fn stop(heading_rad: f64) -> Self {
        Command {
            heading_rad,
            speed_um_s: 0.0,
            frequency_hz: 0.0,
        }
    }

    /// The expected velocity g of eq. 1 this command produces, µm/s.
    pub fn velocity_um_s(&self) -> [f64; 2] {
        [
            self.speed_um_s * self.heading_rad.cos(),
            self.speed_um_s * self.heading_rad.sin(),
        ]
    }
}

helinav_core::named_kinds! {
    /// Where E_θ (eq. 3) comes from.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum HeadingSource for "controller.heading_source", "heading source" {
        /// `estimate` for followers with an ESO, `positions` for the others.
        #[default]
        Auto = "auto",
        /// Eq. 3 from the displacement over the last `course_window_frames` positions.
        Positions = "positions",
        /// The measured body axis (falls back to `positions` when the sensor gives none).
        Body = "body",
        /// The ESO's velocity estimate g + D̂ (falls back to `positions` without an ESO).
        Estimate = "estimate",
    }
}

helinav_core::named_kinds! {
    /// Which heading gives the ESO's expected velocity g (eq. 1).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum EsoInput for "controller.eso_input", "ESO input" {
        /// The commanded heading θ_C that was acting during the predicted interval
        /// (docs/design.md §3.5).
        #[default]
        Command = "command",
        /// The measured body axis, with the commanded speed (falls back to `command`).
        Body = "body",
    }
}

/// The settings of a [`Follower`], already validated (see `ControllerParams`).
#[derive(Debug, Clone)]
pub struct FollowerSettings {
    /// The controller's name (its `kind`).
    pub name: String,
    /// Speed ↔ frequency map of the robot.
    pub speed_map: SpeedMap,
    /// Nominal speed v, µm/s.
    pub speed_um_s: f64,
    /// Look-ahead distance L, µm (eq. 17).
    pub lookahead_um: f64,
    /// ESO bandwidth and discretisation, if the follower runs the observer (eq. 15).
    pub eso: Option<(f64, Discretisation)>,
    /// Subtract the observer's D̂ from the desired velocity (eq. 21); `false` keeps the
    /// observer for the heading source and lost frames only (the ablation `plos-pid-esoh`).
    pub eso_compensate: bool,
    /// Heading for the ESO's g.
    pub eso_input: EsoInput,
    /// Control from the ESO's latency-compensated position instead of the raw measurement.
    pub eso_predict_position: bool,
    /// Measurement latency, frames.
    pub latency_frames: usize,
    /// Source of E_θ.
    pub heading_source: HeadingSource,
    /// Window of the position-based course, frames.
    pub course_window_frames: usize,
    /// Stop (f = 0) once past the end of the path.
    pub stop_at_end: bool,
    /// Slew limit of the commanded heading θ_C, rad/s (∞: none). A helix follows its field's
    /// rotation axis as a line: asked to turn by more than 90° at once it swims backwards
    /// instead of turning, so θ_C turns no faster than the body can (≈ ω_max). The first
    /// command starts from the measured body axis, or without one from the path direction.
    pub max_turn_rate_rad_s: f64,
}

/// Diagnostics of the last step (for logs and plots; estimates, never ground truth).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// Time of the observation used, s.
    pub t_s: f64,
    /// True when this step had a measurement (false: coasting on a lost frame).
    pub measured: bool,
    /// Position used for control, µm.
    pub position_um: Vec2,
    /// Estimated E_d, µm.
    pub cross_track_um: f64,
    /// Estimated E_θ, rad.
    pub heading_error_rad: f64,
    /// Path direction γ, rad.
    pub gamma_rad: f64,
    /// Reference point (projection D_K), µm.
    pub reference_um: Vec2,
    /// Look-ahead point, µm.
    pub lookahead_point_um: Vec2,
    /// Current segment K.
    pub segment: usize,
    /// Arc length of the projection, µm.
    pub s_um: f64,
    /// Desired course ψ before compensation, rad.
    pub desired_course_rad: f64,
    /// ESO disturbance estimate D̂, µm/s (zero without an ESO).
    pub disturbance_um_s: [f64; 2],
    /// The robot has passed the end of the path.
    pub at_end: bool,
    /// The desired speed exceeded what the frequency cap allows.
    pub speed_saturated: bool,
}

/// A path follower: one camera frame in, one field command out. Each step is O(1) in the
/// path's length.
pub trait PathFollower: Send {
    /// The controller's name (its scenario `kind`).
    fn name(&self) -> &str;
    /// Sets the speed v the follower asks for from now on, µm/s (a trajectory's speed
    /// profile); clamped to (0, the robot's top speed]; a non-finite value is ignored.
    fn set_speed_um_s(&mut self, speed_um_s: f64);
    /// The speed v the follower asks for, µm/s.
    fn speed_um_s(&self) -> f64;
    /// Back to the initial state (observer, integrators, filters, histories).
    fn reset(&mut self);
    /// One frame: the measurement `obs`, `dt_s` seconds after the previous step; advances
    /// `path`'s progress and returns the command to hold until the next frame.
    fn step(&mut self, path: &mut PathProgress, obs: &Observation, dt_s: f64) -> Command;
    /// One frame without a measurement (lost or rejected frame): followers with an observer
    /// steer on its prediction, the others hold their last command.
    fn coast(&mut self, path: &mut PathProgress, dt_s: f64) -> Command;
    /// Diagnostics of the last step.
    fn info(&self) -> &StepInfo;
}

/// The generic follower behind every named controller.
#[derive(Debug)]
pub struct Follower<G: GuidanceLaw> {
    s: FollowerSettings,
    law: G,
    eso: Option<Eso>,
    course: CourseFromPositions,
    /// Commands issued, newest last; keeps `latency_frames + 1`.
    history: VecDeque<Command>,
    last: Command,
    info: StepInfo,
    last_dt_s: f64,
}

impl<G: GuidanceLaw> Follower<G> {
    /// A follower with `settings` and guidance law `law`.
    pub fn new(settings: FollowerSettings, law: G) -> Self {
        let eso = settings.eso.map(|(w, d)| Eso::new(w, d));
        let course = CourseFromPositions::new(settings.course_window_frames);
        let cap = settings.latency_frames + 1;
        Follower {
            s: settings,
            law,
            eso,
            course,
            history: VecDeque::with_capacity(cap),
            last: Command::stop(0.0),
            info: StepInfo::default(),
            last_dt_s: 1.0 / 30.0,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &FollowerSettings {
        &self.s
    }

    /// The guidance law.
    pub fn law(&self) -> &G {
        &self.law
    }

    /// The observer, if this follower has one.
    pub fn eso(&self) -> Option<&Eso> {
        self.eso.as_ref()
    }

    /// The command issued `frames_ago` steps ago (0 = the last), or a stop before any.
    fn past_command(&self, frames_ago: usize) -> Command {
        let n = self.history.len();
        if frames_ago < n {
            self.history[n - 1 - frames_ago]
        } else {
            Command::stop(self.last.heading_rad)
        }
    }

    /// Expected velocity g of eq. 1 for the command `c` (and the measured body axis, if the
    /// settings ask for it).
    fn g_of(&self, c: &Command, body: Option<f64>) -> [f64; 2] {
        match (self.s.eso_input, body) {
            (EsoInput::Body, Some(h)) if h.is_finite() => {
                [c.speed_um_s * h.cos(), c.speed_um_s * h.sin()]
            }
            _ => c.velocity_um_s(),
        }
    }

    fn sanitize_dt(&mut self, dt_s: f64) -> f64 {
        if dt_s.is_finite() && dt_s > 0.0 {
            self.last_dt_s = dt_s;
            dt_s
        } else {
            self.last_dt_s
        }
    }

    /// The core of a step. `y` is the measurement (None while coasting).
    fn run(
        &mut self,
        path: &mut PathProgress,
        y: Option<(&Observation, Vec2)>,
        dt_s: f64,
    ) -> Command {
        let dt = self.sanitize_dt(dt_s);
        let body = y.and_then(|(o, _)| o.heading_rad).filter(|h| h.is_finite());
        // 1. Observer.
        let (pending_r, g_used) = self.observe(y.map(|(_, p)| p), body, dt);
        // 2. The position to control from.
        let measured = y.map(|(_, p)| p);
        let Some(pos) = self.control_position(measured, dt) else {
            // Nothing to steer on: hold.
            self.info.measured = false;
            return self.last;
        };
        // 3. Errors against the path (eqs. 2, 3, 17).
        let proj: Projection = path.update(pos);
        let course_pos = if measured.is_some() {
            self.course.push(pos)
        } else {
            self.course.course()
        };
        let d_hat = self
            .eso
            .as_ref()
            .map_or([0.0, 0.0], |e| e.disturbance_um_s());
        let course = self.course_over_ground(course_pos, body, g_used, d_hat);
        let e_theta = course.map_or(0.0, |c| heading_error(proj.gamma_rad, c));
        let la = path.lookahead(&proj, self.s.lookahead_um);
        let geom = Geometry {
            position_um: pos,
            cross_track_um: proj.cross_track_um,
            heading_error_rad: e_theta,
            gamma_rad: proj.gamma_rad,
            lookahead_um: self.s.lookahead_um,
            lookahead_point_um: la,
            chord_um: dist(proj.point_um, la).max(1e-9),
            speed_um_s: self.s.speed_um_s,
        };
        // 4. Guidance, compensation (eq. 21 in velocity space), frequency.
        let (cmd, psi, sat) = self.guide(&proj, &geom, d_hat, body, dt);
        // 5. Bookkeeping.
        self.issue(cmd, pending_r, body, dt);
        self.info = StepInfo {
            t_s: y.map_or(self.info.t_s + dt, |(o, _)| o.t_s),
            measured: measured.is_some(),
            position_um: pos,
            cross_track_um: proj.cross_track_um,
            heading_error_rad: e_theta,
            gamma_rad: proj.gamma_rad,
            reference_um: proj.point_um,
            lookahead_point_um: la,
            segment: proj.segment,
            s_um: proj.s_um,
            desired_course_rad: psi,
            disturbance_um_s: d_hat,
            at_end: proj.at_end,
            speed_saturated: sat,
        };
        cmd
    }

    /// Step 1, the observer (eq. 15): the innovation of the measured position `measured_um`
    /// (zero while coasting), and the prediction of the next measurement with the command that
    /// acts over that interval when it is already known (latency ≥ 1). Returns the innovation
    /// still to be applied with this step's own command (latency 0: see [`Self::issue`]) and
    /// the expected velocity g the observer predicts with, µm/s ([0, 0] without an observer).
    fn observe(
        &mut self,
        measured_um: Option<Vec2>,
        body: Option<f64>,
        dt: f64,
    ) -> (Option<[f64; 2]>, [f64; 2]) {
        let n = self.s.latency_frames;
        let mut pending_r = None;
        let mut g_used = [0.0, 0.0];
        if self.eso.is_some() {
            let c = self.past_command(n.saturating_sub(1));
            g_used = self.g_of(&c, body);
            if let Some(eso) = self.eso.as_mut() {
                let r = match measured_um {
                    Some(p) => eso.innovation(p),
                    None => [0.0, 0.0],
                };
                if n >= 1 {
                    eso.advance(r, g_used, dt);
                } else {
                    pending_r = Some(r);
                }
            }
        }
        (pending_r, g_used)
    }

    /// Step 2, the position to control from, µm: the measurement, or the observer's estimate
    /// brought to now (always while coasting; instead of a measurement within 1 mm of it when
    /// the settings ask to predict the position). `None`: neither.
    fn control_position(&self, measured: Option<Vec2>, dt: f64) -> Option<Vec2> {
        let n = self.s.latency_frames;
        let estimate = self.eso.as_ref().and_then(|e| e.position_um()).map(|p| {
            // p̂ predicts the measurement after next (latency n ≥ 1: the state at t − (n−1)T);
            // bring it to now with the commands issued since.
            let d = self.eso.as_ref().unwrap().disturbance_um_s();
            let mut q = p;
            for j in 0..n.saturating_sub(1) {
                let g = self.past_command(j).velocity_um_s();
                q[0] += dt * (g[0] + d[0]);
                q[1] += dt * (g[1] + d[1]);
            }
            q
        });
        match (measured, estimate) {
            (Some(m), Some(e)) if self.s.eso_predict_position => {
                if dist(m, e) < 1e3 {
                    Some(e)
                } else {
                    Some(m)
                }
            }
            (Some(m), _) => Some(m),
            (None, Some(e)) => Some(e),
            (None, None) => None,
        }
    }

    /// The robot's course, rad, from the settings' heading source: the course of the recent
    /// positions (`course_pos`), the measured body axis (`body`), or the direction of the
    /// observer's velocity estimate g + d̂ (`g_used`, `d_hat`, µm/s), each falling back to the
    /// positions' course and then to the body axis.
    fn course_over_ground(
        &self,
        course_pos: Option<f64>,
        body: Option<f64>,
        g_used: [f64; 2],
        d_hat: [f64; 2],
    ) -> Option<f64> {
        let est_course = if self.eso.is_some() {
            let v = [g_used[0] + d_hat[0], g_used[1] + d_hat[1]];
            if v[0].hypot(v[1]) > 1e-6 {
                Some(v[1].atan2(v[0]))
            } else {
                None
            }
        } else {
            None
        };
        let source = match self.s.heading_source {
            HeadingSource::Auto if self.eso.is_some() => HeadingSource::Estimate,
            HeadingSource::Auto => HeadingSource::Positions,
            s => s,
        };
        match source {
            HeadingSource::Body => body.or(course_pos),
            HeadingSource::Estimate => est_course.or(course_pos),
            _ => course_pos,
        }
        .or(body)
    }

    /// Step 4: the command, the desired course ψ (rad) and whether the speed map saturated.
    /// A stop at the path's end (with `stop_at_end`); else the guidance law's deviation from
    /// the path direction, the disturbance compensation of eq. 21 (`d_hat`, µm/s, when the
    /// settings ask for it), the speed → frequency map, and the slew limit from the last
    /// commanded heading (at the first step from the measured body axis `body`, or without one
    /// from the path direction).
    fn guide(
        &mut self,
        proj: &Projection,
        geom: &Geometry,
        d_hat: [f64; 2],
        body: Option<f64>,
        dt: f64,
    ) -> (Command, f64, bool) {
        if proj.at_end && self.s.stop_at_end {
            return (
                Command::stop(self.last.heading_rad),
                self.last.heading_rad,
                false,
            );
        }
        let dev = self.law.deviation_rad(geom, dt);
        let psi = helinav_core::wrap_angle(proj.gamma_rad + dev);
        let d_comp = if self.s.eso_compensate {
            d_hat
        } else {
            [0.0, 0.0]
        };
        let v = compensate(self.s.speed_um_s, psi, d_comp);
        let (mut c, sat) = self.s.speed_map.command(v, psi);
        let prev = if self.history.is_empty() {
            body.unwrap_or(proj.gamma_rad)
        } else {
            self.last.heading_rad
        };
        let max = self.s.max_turn_rate_rad_s * dt;
        let turn = helinav_core::wrap_angle(c.heading_rad - prev).clamp(-max, max);
        c.heading_rad = helinav_core::wrap_angle(prev + turn);
        (c, psi, sat)
    }

    /// Step 5: records `cmd` as issued (the history keeps the last latency + 1 commands); with
    /// zero latency the observer predicts with this very command (the innovation `pending_r`
    /// of [`Self::observe`]).
    fn issue(&mut self, cmd: Command, pending_r: Option<[f64; 2]>, body: Option<f64>, dt: f64) {
        if self.history.len() == self.s.latency_frames + 1 {
            self.history.pop_front();
        }
        self.history.push_back(cmd);
        if let Some(r) = pending_r {
            let g = self.g_of(&cmd, body);
            self.eso.as_mut().unwrap().advance(r, g, dt);
        }
        self.last = cmd;
    }
}

impl<G: GuidanceLaw> PathFollower for Follower<G> {
    fn name(&self) -> &str {
        &self.s.name
    }

    fn set_speed_um_s(&mut self, speed_um_s: f64) {
        if speed_um_s.is_finite() && speed_um_s > 0.0 {
            self.s.speed_um_s = speed_um_s.min(self.s.speed_map.top_speed_um_s());
        }
    }

    fn speed_um_s(&self) -> f64 {
        self.s.speed_um_s
    }

    fn reset(&mut self) {
        self.law.reset();
        if let Some(e) = self.eso.as_mut() {
            e.reset();
        }
        self.course.reset();
        self.history.clear();
        self.last = Command::stop(0.0);
        self.info = StepInfo::default();
    }

    fn step(&mut self, path: &mut PathProgress, obs: &Observation, dt_s: f64) -> Command {
        let p = obs.position_um;
        if !(p[0].is_finite() && p[1].is_finite()) {
            return self.coast(path, dt_s);
        }
        self.run(path, Some((obs, p)), dt_s)
    }

    fn coast(&mut self, path: &mut PathProgress, dt_s: f64) -> Command {
        if self.eso.as_ref().is_some_and(|e| e.is_initialised()) {
            self.run(path, None, dt_s)
        } else {
            let dt = self.sanitize_dt(dt_s);
            self.info.measured = false;
            self.info.t_s += dt;
            if self.history.len() == self.s.latency_frames + 1 {
                self.history.pop_front();
            }
            self.history.push_back(self.last);
            self.last
        }
    }

    fn info(&self) -> &StepInfo {
        &self.info
    }
}
