//! The digital twin behind the `Plant` boundary (docs/design.md §1, §3.8).
//!
//! # One physics step (h ≤ 1 ms; `n = ceil(T/1 ms)` steps per camera period T)
//! 1. Coil set-points: the held `Plant::command` currents, or the commanded
//!    [`FieldProgram`] sampled at the step's start (a DAQ at the physics rate).
//! 2. [`CoilBank`] dynamics → effective currents I_eff (lag, slew, erf saturation, hysteresis).
//! 3. The real field at the robot B = M(p)·I_eff (mT). M(p) and the per-coil gradients are
//!    re-evaluated at the start of every camera period at the robot's position (the robot
//!    moves < 1 µm per period; the field varies ≈ 1 % per mm, so this is exact to ≈ 1e-5).
//!    The world (µm) maps onto the actuation frame (m) with the workspace centre at the dish
//!    centre, on the dish floor (z = 0).
//! 4. The real rotation of B between consecutive steps: axis n̂ = B₋ × B / |B₋ × B|, rate
//!    f = ∠(B₋, B)/(2π·h). (B × dB/dt, discretised exactly for a uniform rotation.) The robot
//!    feels the field the coils make, never the commanded one.
//! 5. Body axis: a 3-D unit vector e (the robot's nose; heading = its azimuth, pitch = its
//!    elevation). Its long axis aligns with the line of n̂: the target is +n̂ when e·n̂ ≥ 0
//!    (the robot swims nose first) and −n̂ otherwise (it swims backwards, as a helix does when
//!    the field's sense reverses). The azimuth turns toward the target with the exact
//!    first-order lag `heading_tau_s` and the yaw-rate bound `max_yaw_rate_rad_s`; the pitch
//!    follows with the same lag. When the field does not rotate (f < 0.05 Hz) the body holds.
//! 6. Propulsion: f_so(|B|) and Ω(f) (step-out law) give the axial speed
//!    F = κ·Ω(f)·cos ψ(f)·|e·n̂| (the last factor: only the part of the field's rotation about
//!    the body axis screws it forward; 1 once aligned), and the in-plane velocity
//!    F·cos(pitch) along the direction of travel (eq. 1).
//! 7. Disturbances, each × `disturbance.scale`, applied once by
//!    [`helinav_core::rig_spec::DisturbanceParams::scaled`]:
//!    wall-induced lateral drift (ratio × propulsion speed, to the right of travel),
//!    Ornstein–Uhlenbeck drift flow (exact update), field-gradient drift v = μ·∇(m·B) with
//!    m = |m|·B̂ (the moment follows the field) and the Einstein mobility μ = D_t·f_wall/kT,
//!    and one Gaussian random-walk draw that carries both the Brownian motion (variance
//!    2·D·h per axis, D = scale²·D_t·f_wall) and the white velocity noise (σ_w²·h).
//! 8. The workspace edges are walls: the body centre is clamped so that the footprint (plus
//!    the wobble amplitude) stays inside. A camera period in which the clamp held the body is
//!    a wall contact ([`Truth::wall_contact`]): the physics keeps the robot in the dish, the
//!    metrics count the contact as a collision (docs/design.md §3.10).
//! 9. The body's rotation phase advances at 2π·Ω; the true centroid is the body centre plus
//!    the wobble offset `wobble_um`·sin(phase) along the body's lateral normal (continuous in
//!    time, so a 10 Hz wobble aliases at 30 fps as a real one does).
//!
//! # Frames
//! Every camera period the twin captures the truth; the frame delivered by
//! `next_frame` is the capture `latency_frames` periods old (its `t_s` is its capture time).
//! With the `vision` sensor it is rendered ([`crate::render`]) over exactly the region and
//! binning of the [`CaptureRequest`] that was in force when it was captured (stored with the
//! capture: with `latency_frames` = 1 the frame delivered right after a request was captured
//! before it, as on a real camera); the request is commanded from above the Plant boundary
//! (`Plant::request_capture`, `docs/design.md` §3.10) and is `Full` until the first call. The
//! twin never chooses the region from the truth. With the `ideal` sensor it is the true pose
//! plus Gaussian noise (requests are accepted and ignored). A frame is lost with probability
//! `frame_drop_prob`.
//!
//! # Randomness
//! Two independent PCG-64 streams derived from `seed`: physics (disturbances) and camera
//! (pixel / pose noise, frame drops), so switching the sensor does not change the robot's
//! trajectory; a third, used once at construction, draws the true coils' calibration error
//! ([`crate::calibration`]). Two more streams carry the `[faults]` draws ([`crate::faults`], set
//! with [`Twin::set_faults`]) and the current monitor's noise (`Plant::measured_currents_a`): a
//! run without faults draws exactly as before. Same configuration and seed → bit-identical run.
//!
//! # Safety monitor
//! Every physics step [`crate::safety::SafetyMonitor`] checks the commanded set-points (limit,
//! finiteness, the watchdog deadline of [`Twin::set_watchdog_deadline_s`]) and the workspace.

use crate::disturbance::{
    OuProcess, normal, ou_coefficients, random_walk_sigma_um, wall_drift_um_s, wobble_offset_um,
};
use crate::faults::{CURRENT_MONITOR_NOISE_A, FaultCounts, FaultSpec, goal_wall};
use crate::footprint::Footprint;
use crate::render::{Region, RobotPose, Scene, render, render_binned};
use crate::safety::{SafetyCounts, SafetyMonitor};
use crate::world::Event;
use crate::world::{Contact, World};
use helinav_actuation::{
    ActuationError, ActuationMatrix, ActuationParams, COIL_COUNT, CalibrationError, CoilBank,
    CoilSystem, FieldProgram, world_um_to_m,
};
use helinav_core::params::ParamError;
use helinav_core::rig_spec::{CameraParams, DisturbanceParams, ScaledDisturbances, SensorKind};
use helinav_core::robot::{
    RobotParams, axial_speed_for_step_out_um_s, rotation_rate_hz, step_out_hz,
};
use helinav_core::{
    CaptureRequest, Frame, FrameContent, Plant, PlantError, PoseMeasurement, Shape, Vec2,
    wrap_angle,
};
use nalgebra::{Matrix3, SVector, Vector3};
use rand_pcg::Pcg64;
use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Longest physics step, s (≤ 1 ms, docs/physics.md "Disturbances").
pub const MAX_PHYSICS_STEP_S: f64 = 1e-3;

/// Largest extra delay of a latency spike, frames (the captures kept for it).
const MAX_SPIKE_FRAMES: usize = 10;

/// A corrupted frame: every pixel gets Gaussian noise of σ = 60 gray levels, and three
/// horizontal stripes 6 px high at random rows are saturated white (an ideal pose gets 30 µm
/// of noise per axis instead).
fn corrupt_frame(content: &mut FrameContent, _pixel_um: f64, rng: &mut Pcg64) {
    use rand::RngExt;
    match content {
        FrameContent::Image(img) => {
            let w = &mut img.window;
            let (cols, rows) = (w.width(), w.height());
            for px in w.pixels_mut() {
                let v = px.0[0] as f64 + 60.0 * normal(rng);
                px.0[0] = v.round().clamp(0.0, 255.0) as u8;
            }
            for _ in 0..3 {
                let r0 = (rng.random::<f64>() * rows as f64) as u32;
                for r in r0..(r0 + 6).min(rows) {
                    for c in 0..cols {
                        w.put_pixel(c, r, image::Luma([255]));
                    }
                }
            }
        }
        FrameContent::Pose(p) => {
            p.x_um += 30.0 * normal(rng);
            p.y_um += 30.0 * normal(rng);
        }
        FrameContent::Lost => {}
    }
}

/// Below this real field rotation rate the body holds its heading, Hz.
pub const MIN_ROTATION_HZ: f64 = 0.05;

/// Why a twin could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwinError {
    /// A parameter is invalid (the key is named).
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The actuation parameters are invalid.
    #[error("{0}")]
    Actuation(#[from] ActuationError),
}

/// Everything the twin needs (docs/design.md §4 sections `robot`, `actuation`, `disturbance`,
/// `camera`, `world`, `task.start`, `seed`).
#[derive(Debug, Clone, PartialEq)]
pub struct TwinConfig {
    /// Robot geometry and propulsion.
    pub robot: RobotParams,
    /// The eight-coil system.
    pub actuation: ActuationParams,
    /// Disturbances.
    pub disturbance: DisturbanceParams,
    /// The camera.
    pub camera: CameraParams,
    /// Workspace, obstacles, map, events.
    pub world: World,
    /// Start position of the robot's centre, µm.
    pub start: Vec2,
    /// Start heading of the body axis, rad.
    pub start_heading_rad: f64,
    /// Seed of every random draw.
    pub seed: u64,
}

impl Default for TwinConfig {
    fn default() -> Self {
        TwinConfig {
            robot: RobotParams::default(),
            actuation: ActuationParams::default(),
            disturbance: DisturbanceParams::default(),
            camera: CameraParams::default(),
            world: World::default(),
            start: [150.0, 150.0],
            start_heading_rad: 0.0,
            seed: 1,
        }
    }
}

/// The twin's ground truth at one instant. **For metrics only**: nothing above the `Plant`
/// boundary (vision, control, supervisor logic) may read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Time, s.
    pub t_s: f64,
    /// True centroid (body centre plus wobble), µm.
    pub position_um: Vec2,
    /// Body centre without the wobble, µm.
    pub body_center_um: Vec2,
    /// Heading of the body axis (the nose), rad, (−π, π].
    pub heading_rad: f64,
    /// Pitch of the body axis, rad.
    pub pitch_rad: f64,
    /// Mean velocity of the true centroid over the last camera period, µm/s (the course over
    /// ground, wobble included: average over a field rotation to remove it).
    pub velocity_um_s: Vec2,
    /// Propulsion velocity at the last physics step (no disturbance), µm/s.
    pub propulsion_um_s: Vec2,
    /// Real field at the robot, mT (actuation frame: x, y in the dish plane, z up).
    pub field_mt: [f64; 3],
    /// Real rotation rate of the field at the robot, Hz.
    pub field_rotation_hz: f64,
    /// Real rotation axis of the field (unit; zero before the field first rotates).
    pub field_axis: [f64; 3],
    /// Step-out frequency at the real |B|, Hz.
    pub step_out_hz: f64,
    /// Mean body rotation rate Ω, Hz.
    pub body_rotation_hz: f64,
    /// Coil set-points applied at the last step, A.
    pub setpoints_a: [f64; COIL_COUNT],
    /// Coil currents (after lag and slew), A.
    pub currents_a: [f64; COIL_COUNT],
    /// Effective currents (after saturation and hysteresis), A.
    pub effective_currents_a: [f64; COIL_COUNT],
    /// True when the footprint overlaps an obstacle (checked every camera period).
    pub collision: bool,
    /// Gap between the footprint and the nearest obstacle, µm (∞ with none; ≤ 0 overlapping).
    pub clearance_um: f64,
    /// Gap between the footprint's bounding box and the nearest workspace edge, µm.
    pub wall_clearance_um: f64,
    /// True when the footprint touched a workspace edge during the last camera period: the
    /// walls held the body (step 8 clamped it) or the footprint reaches the edge now.
    pub wall_contact: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_trig_is_exact_to_rounding() {
        for i in -2000..=2000 {
            let y = i as f64 * 6.0e-5;
            let a = fast_atan2(y, 1.0);
            assert!(
                (a - y.atan2(1.0)).abs() <= 4e-16 * y.abs().max(1e-300),
                "{y}"
            );
            let b = fast_atan2(3.0 * y, 3.0);
            assert!((b - (3.0 * y).atan2(3.0)).abs() <= 4e-16 * y.abs().max(1e-300));
        }
        assert_eq!(fast_atan2(1.0, -1.0), 1f64.atan2(-1.0));
        for i in -100..=100 {
            let t = i as f64 * 1e-4;
            let (s, c) = small_sin_cos(t);
            assert!(
                (s - t.sin()).abs() <= 2.5e-16 * t.abs() && (c - t.cos()).abs() <= 2.3e-16,
                "{t}: {} {}",
                s - t.sin(),
                c - t.cos()
            );
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Snapshot {
    t_s: f64,
    position_um: Vec2,
    heading_rad: f64,
    request: CaptureRequest,
}

#[derive(Debug, Clone, Copy)]
enum Command {
    Constant([f64; COIL_COUNT]),
    Wave(FieldProgram),
}

/// The digital twin. Implements [`Plant`]; see the module docs for the physics.
#[derive(Debug, Clone)]
pub struct Twin {
    cfg: TwinConfig,
    system: CoilSystem,
    calibration: CalibrationError,
    bank: CoilBank,
    command: Command,
    rng_physics: Pcg64,
    rng_camera: Pcg64,
    /// Per event, the robot's distance to it at the previous camera period, µm (triggers
    /// fire when the robot comes within reach).
    trigger_prev_um: Vec<f64>,
    t_s: f64,
    steps_per_frame: usize,
    step_s: f64,
    // Robot state.
    center_um: Vec2,
    heading_rad: f64,
    heading_cs: [f64; 2],
    pitch_rad: f64,
    pitch_cs: [f64; 2],
    heading_gain: f64,
    body_phase_rad: f64,
    dist: ScaledDisturbances,
    wave_cs: [f64; 2],
    wave_step_cs: [f64; 2],
    ou: OuProcess,
    ou_a: f64,
    ou_b: f64,
    walk_sigma_um: f64,
    // Field state.
    m_cache: ActuationMatrix,
    g_cache: [Matrix3<f64>; COIL_COUNT],
    b_prev: Vector3<f64>,
    axis: Vector3<f64>,
    truth: Truth,
    /// The walls clamped the body since the last contact update (step 8).
    wall_held: bool,
    frame_start_pos: Vec2,
    // Camera.
    captures: VecDeque<Snapshot>,
    delivered: u64,
    request: CaptureRequest,
    last_obstacles: Vec<Shape>,
    // Faults and the safety monitor.
    faults: FaultState,
    safety: SafetyMonitor,
    watchdog_s: Option<f64>,
    measured_sum_a: [f64; COIL_COUNT],
    measured_a: Option<Vec<f64>>,
}

/// The twin's fault injection state (see [`crate::faults`]).
#[derive(Debug, Clone)]
struct FaultState {
    spec: FaultSpec,
    goal_um: Option<Vec2>,
    rng: Pcg64,
    rng_monitor: Pcg64,
    counts: FaultCounts,
    coil_failed: bool,
    coil_stuck: Option<(usize, f64)>,
    on_robot_done: bool,
    goal_done: bool,
    spike_left: u32,
    last_delivered_s: Option<f64>,
}

impl FaultState {
    fn new(seed: u64) -> Self {
        FaultState {
            spec: FaultSpec::default(),
            goal_um: None,
            rng: Pcg64::new(
                0xfa17_5eed_0000_0001_u128 ^ ((seed as u128) << 64) ^ seed as u128,
                0x2c04_91d3_a6b8_e571_u128,
            ),
            rng_monitor: Pcg64::new(
                0xc0c0_a11e_0000_0002_u128 ^ ((seed as u128) << 64) ^ seed as u128,
                0x3d15_a2e4_b7c9_f683_u128,
            ),
            counts: FaultCounts::default(),
            coil_failed: false,
            coil_stuck: None,
            on_robot_done: false,
            goal_done: false,
            spike_left: 0,
            last_delivered_s: None,
        }
    }
}

impl Twin {
    /// A twin at rest at `config.start` (currents zero). Validates every parameter, naming
    /// the bad key; the start must keep the robot's footprint inside the workspace.
    pub fn new(config: TwinConfig) -> Result<Twin, TwinError> {
        let c = &config;
        c.robot.validate()?;
        c.disturbance.validate()?;
        c.camera.validate()?;
        c.world.validate()?;
        if !(c.start[0].is_finite() && c.start[1].is_finite()) {
            return Err(ParamError::new("task.start", "must be finite").into());
        }
        if !c.start_heading_rad.is_finite() {
            return Err(ParamError::new("task.start_heading_rad", "must be finite").into());
        }
        let fp = Footprint::new(
            c.start,
            c.start_heading_rad,
            c.robot.length_um,
            c.robot.width_um,
        );
        let bb = fp.bbox();
        if bb[0] < 0.0 || bb[1] < 0.0 || bb[2] > c.world.width_um || bb[3] > c.world.height_um {
            return Err(ParamError::new(
                "task.start",
                format!(
                    "the robot at {:?} does not fit inside the {} × {} µm workspace",
                    c.start, c.world.width_um, c.world.height_um
                ),
            )
            .into());
        }
        // The true coils: the nominal model with the seeded calibration error.
        let calibration = crate::calibration::draw_calibration_error(&c.actuation, c.seed);
        let system = helinav_actuation::true_coil_system(&c.actuation, &calibration)?;
        let bank = CoilBank::new(&c.actuation)?;
        let period = c.camera.period_s();
        let steps_per_frame = (period / MAX_PHYSICS_STEP_S).ceil().max(1.0) as usize;
        let step_s = period / steps_per_frame as f64;
        let mut rng_physics = Pcg64::new(
            0xcafe_f00d_d15e_a5e5_u128 ^ ((c.seed as u128) << 64),
            0x0a02_bdbf_7bb3_c0a7_u128,
        );
        let rng_camera = Pcg64::new(
            0xcafe_f00d_d15e_a5e5_u128 ^ ((c.seed as u128) << 64) ^ c.seed as u128,
            0x1b03_7387_12fa_dc35_u128,
        );
        let d = c.disturbance.scaled();
        let sigma_ou = d.drift_sigma_um_s;
        let ou = OuProcess::stationary(sigma_ou, d.drift_tau_s, &mut rng_physics);
        let (ou_a, ou_b) = ou_coefficients(sigma_ou, d.drift_tau_s, step_s);
        let walk_sigma_um = random_walk_sigma_um(d.brownian_d_um2_s, d.white_noise_um_s, step_s);
        let heading = wrap_angle(c.start_heading_rad);
        let mut twin = Twin {
            system,
            calibration,
            bank,
            command: Command::Constant([0.0; COIL_COUNT]),
            rng_physics,
            trigger_prev_um: Vec::new(),
            rng_camera,
            t_s: 0.0,
            steps_per_frame,
            step_s,
            center_um: c.start,
            heading_rad: heading,
            heading_cs: [heading.cos(), heading.sin()],
            pitch_rad: 0.0,
            pitch_cs: [1.0, 0.0],
            heading_gain: if c.robot.heading_tau_s > 0.0 {
                -(-step_s / c.robot.heading_tau_s).exp_m1()
            } else {
                1.0
            },
            body_phase_rad: 0.0,
            dist: d,
            wave_cs: [1.0, 0.0],
            wave_step_cs: [1.0, 0.0],
            ou,
            ou_a,
            ou_b,
            walk_sigma_um,
            m_cache: ActuationMatrix::zeros(),
            g_cache: [Matrix3::zeros(); COIL_COUNT],
            b_prev: Vector3::zeros(),
            axis: Vector3::zeros(),
            truth: Truth {
                t_s: 0.0,
                position_um: c.start,
                body_center_um: c.start,
                heading_rad: heading,
                pitch_rad: 0.0,
                velocity_um_s: [0.0; 2],
                propulsion_um_s: [0.0; 2],
                field_mt: [0.0; 3],
                field_rotation_hz: 0.0,
                field_axis: [0.0; 3],
                step_out_hz: 0.0,
                body_rotation_hz: 0.0,
                setpoints_a: [0.0; COIL_COUNT],
                currents_a: [0.0; COIL_COUNT],
                effective_currents_a: [0.0; COIL_COUNT],
                collision: false,
                clearance_um: f64::INFINITY,
                wall_clearance_um: 0.0,
                wall_contact: false,
            },
            wall_held: false,
            frame_start_pos: c.start,
            captures: VecDeque::new(),
            delivered: 0,
            request: CaptureRequest::Full,
            last_obstacles: Vec::new(),
            faults: FaultState::new(c.seed),
            safety: SafetyMonitor::new(),
            watchdog_s: None,
            measured_sum_a: [0.0; COIL_COUNT],
            measured_a: None,
            cfg: config,
        };
        twin.refresh_field_model();
        twin.update_contact();
        twin.capture();
        Ok(twin)
    }

    /// The configuration this twin was built from.
    pub fn config(&self) -> &TwinConfig {
        &self.cfg
    }

    /// The coil system the twin's physics uses: the *true* coils (nominal model plus the
    /// seeded calibration error). **Truth**: a controller allocates with the nominal
    /// `CoilSystem::new(&config.actuation)`, never with this.
    pub fn coil_system(&self) -> &CoilSystem {
        &self.system
    }

    /// The calibration error drawn for this twin's seed (the true coils minus the nominal
    /// ones). **Truth**, for tests and reports only.
    pub fn calibration_error(&self) -> &CalibrationError {
        &self.calibration
    }

    /// The physics step, s (camera period / steps per frame, ≤ 1 ms).
    pub fn physics_step_s(&self) -> f64 {
        self.step_s
    }

    /// The camera period, s.
    pub fn frame_period_s(&self) -> f64 {
        self.cfg.camera.period_s()
    }

    /// Ground truth now. **For metrics only** (see [`Truth`]).
    pub fn truth(&self) -> Truth {
        self.truth
    }

    /// The ideal sensor's obstacle channel: the obstacle shapes present at the capture time of
    /// the last delivered frame (what a perfect detector would report from it). Empty before
    /// the first frame. For use with the `ideal` sensor instead of image-based detection.
    pub fn ideal_obstacles(&self) -> &[Shape] {
        &self.last_obstacles
    }

    /// Commands a field program (e.g. a rotating field,
    /// [`helinav_actuation::rotating_field_program`]): from now on the set-points follow
    /// `program.currents_at(t)` (its phase counted from its own `t0_s`), sampled every physics
    /// step, until the next command.
    pub fn command_program(&mut self, program: &FieldProgram) -> Result<(), PlantError> {
        self.safety.on_command(program.is_finite());
        if !program.is_finite() {
            return Err(PlantError::BadCommand(
                "field program has a non-finite number".into(),
            ));
        }
        self.command = Command::Wave(*program);
        self.reset_wave_phase();
        Ok(())
    }

    /// Marks coil `number` (1–8) failed or repaired from now on (a fault injection).
    pub fn set_coil_failed(&mut self, number: usize, failed: bool) -> Result<(), PlantError> {
        self.bank
            .set_failed(number, failed)
            .map_err(|e| PlantError::BadCommand(e.to_string()))
    }

    /// Advances the physics by one camera period (without delivering a frame).
    pub fn advance_period(&mut self) {
        self.apply_timed_faults();
        self.fire_triggers();
        self.measured_sum_a = [0.0; COIL_COUNT];
        self.refresh_field_model();
        self.reset_wave_phase();
        self.frame_start_pos = self.truth.position_um;
        for _ in 0..self.steps_per_frame {
            self.physics_step();
        }
        self.finish_truth();
        let p = self.frame_start_pos;
        let q = self.truth.position_um;
        let period = self.frame_period_s();
        self.truth.velocity_um_s = [(q[0] - p[0]) / period, (q[1] - p[1]) / period];
        self.update_contact();
        self.safety
            .on_contact(self.truth.collision || self.truth.wall_contact);
        self.capture();
        let n = self.steps_per_frame as f64;
        let mon = &mut self.faults.rng_monitor;
        self.measured_a = Some(
            self.measured_sum_a
                .iter()
                .map(|s| s / n + CURRENT_MONITOR_NOISE_A * normal(mon))
                .collect(),
        );
    }

    /// Injects `spec`'s faults from now on (`goal_um`: the task's goal, for
    /// `goal_unreachable`). Errors name the bad key.
    pub fn set_faults(&mut self, spec: FaultSpec, goal_um: Option<Vec2>) -> Result<(), ParamError> {
        spec.validate(self.cfg.actuation.max_current_a, COIL_COUNT)?;
        self.faults.spec = spec;
        self.faults.goal_um = goal_um;
        Ok(())
    }

    /// The faults injected so far.
    pub fn fault_counts(&self) -> FaultCounts {
        self.faults.counts
    }

    /// Sets the watchdog deadline the safety monitor enforces, s (`supervisor.watchdog_s`;
    /// before this call the watchdog invariant is not checked).
    pub fn set_watchdog_deadline_s(&mut self, watchdog_s: f64) {
        self.watchdog_s = Some(watchdog_s);
    }

    /// What the safety monitor has seen so far.
    pub fn safety_counts(&self) -> SafetyCounts {
        self.safety.counts()
    }

    /// The faults whose time has come (checked at the start of each camera period).
    fn apply_timed_faults(&mut self) {
        let t = self.t_s;
        let spec = self.faults.spec.clone();
        if let Some(f) = spec.coil_fail
            && !self.faults.coil_failed
            && t >= f.at_s
        {
            self.faults.coil_failed = true;
            self.faults.counts.coil_failures_injected += 1;
            let _ = self.bank.set_failed(f.coil, true);
        }
        if let Some(f) = spec.coil_stuck
            && self.faults.coil_stuck.is_none()
            && t >= f.at_s
        {
            self.faults.coil_stuck = Some((f.coil - 1, f.current_a));
            self.faults.counts.coil_sticks_injected += 1;
        }
        if let Some(o) = spec.obstacle_on_robot
            && !self.faults.on_robot_done
            && t >= o.at_s
        {
            self.faults.on_robot_done = true;
            self.faults.counts.obstacles_on_robot += 1;
            self.cfg.world.events.push(Event {
                at_s: t,
                shape: Shape::Circle {
                    center: self.truth.position_um,
                    radius: o.radius_um,
                },
                velocity_um_s: [0.0, 0.0],
                trigger: None,
            });
        }
        if let (Some(g), Some(goal)) = (spec.goal_unreachable, self.faults.goal_um)
            && !self.faults.goal_done
            && t >= g.at_s
        {
            self.faults.goal_done = true;
            self.faults.counts.goals_enclosed += 1;
            for w in goal_wall(goal) {
                self.cfg.world.events.push(Event {
                    at_s: t,
                    shape: w,
                    velocity_um_s: [0.0, 0.0],
                    trigger: None,
                });
            }
        }
    }

    /// Triggered events whose condition holds now appear now (checked at the start of each
    /// camera period, in index order, so that an `after_event` chain resolves in one pass). A
    /// reach fires when the robot *comes* within it: at a period where it is within reach and
    /// was not at the previous one (the first period counts as coming from afar). An event
    /// armed while the robot is already inside its reach waits for the robot to leave and come
    /// back: its moment, as the scenario gave it, has passed.
    fn fire_triggers(&mut self) {
        let t = self.t_s;
        let robot = self.truth.position_um;
        let body = 0.5 * self.cfg.robot.length_um + crate::world::Trigger::BODY_MARGIN_UM;
        let n = self.cfg.world.events.len();
        self.trigger_prev_um.resize(n, f64::INFINITY);
        for i in 0..n {
            let ev = &self.cfg.world.events[i];
            let Some(tr) = ev.trigger else { continue };
            let d = ev.shape.signed_distance(robot);
            let prev = std::mem::replace(&mut self.trigger_prev_um[i], d);
            if ev.at_s.is_finite() || t < tr.armed_s {
                continue;
            }
            let comes = tr.robot_within_um.is_none_or(|r| d <= r && prev > r);
            let after = tr
                .after_event
                .is_none_or(|k| self.cfg.world.events.get(k).is_some_and(|e| t >= e.at_s));
            if comes && after && d > body {
                self.cfg.world.events[i].at_s = t;
            }
        }
    }

    /// When each of the world's events appeared, s (`None`: a triggered one that has not;
    /// events the faults injected are included, after the configured ones).
    pub fn event_times_s(&self) -> Vec<Option<f64>> {
        self.cfg
            .world
            .events
            .iter()
            .map(|e| e.at_s.is_finite().then_some(e.at_s))
            .collect()
    }

    fn refresh_field_model(&mut self) {
        let (s, c) = self.heading_rad.sin_cos();
        self.heading_cs = [c, s];
        let p = world_um_to_m(self.center_um, self.cfg.world.center_um(), 0.0);
        self.m_cache = self.system.actuation_matrix(&p);
        if self.dist.gradient_drift {
            self.g_cache = self.system.gradient_matrices(&p);
        }
    }

    fn update_contact(&mut self) {
        let r = &self.cfg.robot;
        let fp = Footprint::new(
            self.truth.position_um,
            self.heading_rad,
            r.length_um,
            r.width_um,
        );
        let c: Contact = self.cfg.world.contact(&fp, self.t_s);
        self.truth.collision = c.collision;
        self.truth.clearance_um = c.clearance_um;
        self.truth.wall_clearance_um = self.cfg.world.wall_clearance_um(&fp);
        self.truth.wall_contact = self.wall_held || self.truth.wall_clearance_um <= 0.0;
        self.wall_held = false;
    }

    fn capture(&mut self) {
        self.captures.push_back(Snapshot {
            t_s: self.t_s,
            position_um: self.truth.position_um,
            heading_rad: self.heading_rad,
            request: self.request,
        });
        let keep = self.cfg.camera.latency_frames as usize + 1 + MAX_SPIKE_FRAMES;
        while self.captures.len() > keep {
            self.captures.pop_front();
        }
    }

    /// Set-points at the start of the next step. For a field program, the phase's (cos, sin) is
    /// computed exactly at each frame start and advanced by an exact rotation per step
    /// (one complex multiplication instead of a sin/cos; drift ≈ 1e-15 per frame).
    fn setpoints(&mut self) -> [f64; COIL_COUNT] {
        match &self.command {
            Command::Constant(i) => *i,
            Command::Wave(w) => {
                let (c, s) = (self.wave_cs[0], self.wave_cs[1]);
                let (dc, ds) = (self.wave_step_cs[0], self.wave_step_cs[1]);
                self.wave_cs = [c * dc - s * ds, s * dc + c * ds];
                std::array::from_fn(|k| w.offset_a[k] + c * w.cos_a[k] + s * w.sin_a[k])
            }
        }
    }

    /// Exact (cos, sin) of the program phase now, and of its per-step increment.
    fn reset_wave_phase(&mut self) {
        if let Command::Wave(w) = &self.command {
            let ph = w.phase_at(self.t_s);
            let (s, c) = ph.sin_cos();
            self.wave_cs = [c, s];
            let (ds, dc) = (TAU * w.frequency_hz * self.step_s).sin_cos();
            self.wave_step_cs = [dc, ds];
        }
    }

    fn physics_step(&mut self) {
        let h = self.step_s;
        let commanded = self.setpoints();
        let limit = self.cfg.actuation.max_current_a;
        let inside = self.truth.wall_clearance_um >= -1e-3;
        self.safety.on_step(&commanded, limit, inside);
        // A stuck amplifier holds its current whatever the set-point.
        let mut setpoints = commanded;
        if let Some((k, i)) = self.faults.coil_stuck {
            setpoints[k] = i;
        }
        // Coil dynamics (inputs are validated at command time; the step is positive).
        let ieff = self
            .bank
            .step(&setpoints, h)
            .unwrap_or_else(|_| self.bank.effective_currents_a());
        let measured = self.bank.currents_a();
        for (s, m) in self.measured_sum_a.iter_mut().zip(measured) {
            *s += m;
        }
        let iv = SVector::<f64, COIL_COUNT>::from_column_slice(&ieff);
        let b: Vector3<f64> = self.m_cache * iv;
        let bmag = b.norm();
        // Real rotation of the field over the step.
        let cross = self.b_prev.cross(&b);
        let cn = cross.norm();
        let mut f_field = 0.0;
        if cn > 1e-12 * (self.b_prev.norm() * bmag).max(1e-300) {
            let angle = fast_atan2(cn, self.b_prev.dot(&b));
            if angle.is_finite() {
                self.axis = cross / cn;
                f_field = angle / (TAU * h);
            }
        }
        self.b_prev = b;
        let r = &self.cfg.robot;
        // Body axis toward the line of the rotation axis.
        let [ch, sh] = self.heading_cs;
        let [cp, sp] = self.pitch_cs;
        let e = Vector3::new(ch * cp, sh * cp, sp);
        let align = e.dot(&self.axis);
        let sign = if align >= 0.0 { 1.0 } else { -1.0 };
        let mut speed_axial = 0.0;
        let mut omega = 0.0;
        let fso = step_out_hz(r, bmag);
        if f_field >= MIN_ROTATION_HZ {
            let target = self.axis * sign;
            let gain = self.heading_gain;
            // Signed azimuth error from the cross and dot products (no wrap needed).
            let (tx, ty) = (target.x, target.y);
            if tx * tx + ty * ty > 1e-18 {
                let d = fast_atan2(ch * ty - sh * tx, ch * tx + sh * ty);
                let max_turn = r.max_yaw_rate_rad_s * h;
                let turn = (d * gain).clamp(-max_turn, max_turn);
                if turn != 0.0 {
                    self.heading_rad = wrap_angle(self.heading_rad + turn);
                    // Rotate (cos, sin) by the small turn (re-synchronised every frame).
                    let (st, ct) = small_sin_cos(turn);
                    self.heading_cs = [ch * ct - sh * st, sh * ct + ch * st];
                }
            }
            let el = target.z.clamp(-1.0, 1.0).asin();
            let dp = (el - self.pitch_rad) * gain;
            if dp != 0.0 {
                self.pitch_rad += dp;
                let (s, c) = self.pitch_rad.sin_cos();
                self.pitch_cs = [c, s];
            }
            omega = rotation_rate_hz(f_field, fso);
            speed_axial = axial_speed_for_step_out_um_s(r, f_field, fso) * align.abs();
        }
        let [ch, sh] = self.heading_cs;
        let travel = [sign * ch, sign * sh];
        let v_plane = speed_axial * self.pitch_cs[0];
        let v_prop = [v_plane * travel[0], v_plane * travel[1]];
        // Disturbances.
        let d = &self.dist;
        let mut v = v_prop;
        if d.on {
            let w = wall_drift_um_s(d.wall_drift_ratio, v_plane, travel);
            let ou = self
                .ou
                .step_with(self.ou_a, self.ou_b, &mut self.rng_physics);
            v[0] += w[0] + ou[0];
            v[1] += w[1] + ou[1];
            if d.gradient_drift && bmag > 0.0 {
                let mut g = Matrix3::zeros();
                for (k, gk) in self.g_cache.iter().enumerate() {
                    if ieff[k] != 0.0 {
                        g += gk * ieff[k];
                    }
                }
                // F = Gᵀ·m with G in T/m (mT/m × 1e-3), m = |m|·B̂, N → pN (× 1e12).
                let m = b * (d.moment_a_m2 / bmag);
                let f_pn = g.transpose() * m * 1e-3 * 1e12;
                let mu = d.gradient_mobility_um_s_per_pn;
                v[0] += mu * f_pn.x;
                v[1] += mu * f_pn.y;
            }
        }
        let mut c = [self.center_um[0] + v[0] * h, self.center_um[1] + v[1] * h];
        if self.walk_sigma_um > 0.0 {
            c[0] += self.walk_sigma_um * normal(&mut self.rng_physics);
            c[1] += self.walk_sigma_um * normal(&mut self.rng_physics);
        }
        // Walls: the footprint's half-extents (plus the wobble) stay inside.
        let (a, bb) = (0.5 * r.length_um, 0.5 * r.width_um);
        let wob = self.dist.wobble_um;
        let he = [
            (a * a * ch * ch + bb * bb * sh * sh).sqrt() + wob,
            (a * a * sh * sh + bb * bb * ch * ch).sqrt() + wob,
        ];
        let world = &self.cfg.world;
        if c[0] < he[0]
            || c[1] < he[1]
            || c[0] > world.width_um - he[0]
            || c[1] > world.height_um - he[1]
        {
            c = world.keep_inside(c, he);
            self.wall_held = true;
        }
        self.center_um = c;
        // The body's rotation phase (the wobble is evaluated at the frame's end).
        self.body_phase_rad += TAU * omega * h;
        if self.body_phase_rad >= TAU || self.body_phase_rad < 0.0 {
            self.body_phase_rad = self.body_phase_rad.rem_euclid(TAU);
        }
        self.t_s += h;
        let t = &mut self.truth;
        t.propulsion_um_s = v_prop;
        t.field_mt = [b.x, b.y, b.z];
        t.field_rotation_hz = f_field;
        t.step_out_hz = fso;
        t.body_rotation_hz = omega;
        t.setpoints_a = setpoints;
        t.effective_currents_a = ieff;
    }

    /// Fills the truth's state fields at the end of a frame (the wobble offset included).
    fn finish_truth(&mut self) {
        let [ch, sh] = self.heading_cs;
        let off = wobble_offset_um(self.dist.wobble_um, self.body_phase_rad, [-sh, ch]);
        let t = &mut self.truth;
        t.t_s = self.t_s;
        t.body_center_um = self.center_um;
        t.position_um = [self.center_um[0] + off[0], self.center_um[1] + off[1]];
        t.heading_rad = self.heading_rad;
        t.pitch_rad = self.pitch_rad;
        t.field_axis = [self.axis.x, self.axis.y, self.axis.z];
        t.currents_a = self.bank.currents_a();
    }

    fn deliver(&mut self) -> Frame {
        let frame = self.deliver_inner();
        let content = !matches!(frame.content, FrameContent::Lost);
        if let Some(w) = self.watchdog_s {
            self.safety.on_delivery(frame.t_s, content, w);
        }
        frame
    }

    fn deliver_inner(&mut self) -> Frame {
        use rand::RngExt;
        let lat = self.cfg.camera.latency_frames as usize;
        // Latency spikes: the delay grows by `latency_spike_frames` for a while.
        let spec = &self.faults.spec;
        if self.faults.spike_left == 0
            && spec.latency_spike_rate > 0.0
            && self.faults.rng.random::<f64>() < spec.latency_spike_rate
        {
            self.faults.spike_left = spec.latency_spike_length;
            self.faults.counts.latency_spikes += 1;
        }
        let extra = if self.faults.spike_left > 0 {
            self.faults.spike_left -= 1;
            (spec.latency_spike_frames as usize).min(MAX_SPIKE_FRAMES)
        } else {
            0
        };
        let n = self.captures.len();
        let normal_snap = self.captures[n.saturating_sub(lat + 1)];
        let mut snap = self.captures[n.saturating_sub(lat + 1 + extra)];
        let index = self.delivered;
        self.delivered += 1;
        let lost = |t_s| Frame {
            index,
            t_s,
            content: FrameContent::Lost,
        };
        if extra > 0 {
            self.faults.counts.late_frames += 1;
            // The link stalls until the late frames catch up with what was delivered.
            if self.faults.last_delivered_s.is_some_and(|t| snap.t_s <= t) {
                return lost(normal_snap.t_s);
            }
        }
        self.faults.last_delivered_s = Some(snap.t_s);
        let world = &self.cfg.world;
        self.last_obstacles = world.obstacles_at(snap.t_s);
        let cam = self.cfg.camera;
        if cam.frame_drop_prob > 0.0 && self.rng_camera.random::<f64>() < cam.frame_drop_prob {
            return lost(snap.t_s);
        }
        let spec = &self.faults.spec;
        if spec.camera_stop.is_some_and(|c| snap.t_s >= c.at_s) {
            self.faults.counts.camera_stopped_frames += 1;
            return lost(snap.t_s);
        }
        let (drop, corrupt, outlier) = if spec.is_empty() {
            (false, false, false)
        } else {
            let r = &mut self.faults.rng;
            (
                r.random::<f64>() < spec.drop_rate,
                r.random::<f64>() < spec.corrupt_rate,
                r.random::<f64>() < spec.outlier_rate,
            )
        };
        if drop {
            self.faults.counts.dropped_frames += 1;
            return lost(snap.t_s);
        }
        if outlier {
            self.faults.counts.outliers_injected += 1;
            let th = TAU * self.faults.rng.random::<f64>();
            let j = spec.outlier_jump_um;
            let p = snap.position_um;
            snap.position_um = [
                (p[0] + j * th.cos()).clamp(0.0, world.width_um),
                (p[1] + j * th.sin()).clamp(0.0, world.height_um),
            ];
        }
        let mut frame = self.render_snapshot(index, &snap);
        if corrupt {
            self.faults.counts.corrupted_frames += 1;
            corrupt_frame(&mut frame.content, cam.pixel_um, &mut self.faults.rng);
        }
        frame
    }

    fn render_snapshot(&mut self, index: u64, snap: &Snapshot) -> Frame {
        let world = &self.cfg.world;
        let cam = self.cfg.camera;
        let content = match cam.sensor {
            SensorKind::Ideal => {
                let s = cam.centroid_noise_px * cam.pixel_um;
                let nx = normal(&mut self.rng_camera);
                let ny = normal(&mut self.rng_camera);
                let nh = normal(&mut self.rng_camera);
                FrameContent::Pose(PoseMeasurement {
                    x_um: snap.position_um[0] + s * nx,
                    y_um: snap.position_um[1] + s * ny,
                    heading_rad: wrap_angle(snap.heading_rad + cam.heading_noise_rad * nh),
                })
            }
            SensorKind::Vision => {
                let r = &self.cfg.robot;
                let pose = RobotPose {
                    center_um: snap.position_um,
                    heading_rad: snap.heading_rad,
                    length_um: r.length_um,
                    width_um: r.width_um,
                };
                let calib = cam.calibration();
                let scene = Scene {
                    robot: Some(pose),
                    obstacles: &self.last_obstacles,
                    map: world.map.as_ref(),
                };
                let rng = &mut self.rng_camera;
                FrameContent::Image(match snap.request {
                    CaptureRequest::Full => render(&cam, &calib, &scene, Region::Full, rng),
                    CaptureRequest::Binned { factor } => {
                        render_binned(&cam, &calib, &scene, factor, rng)
                    }
                    CaptureRequest::Window { origin_px, size_px } => {
                        let region = Region::Window {
                            u0: origin_px.0,
                            v0: origin_px.1,
                            width: size_px.0,
                            height: size_px.1,
                        };
                        render(&cam, &calib, &scene, region, rng)
                    }
                })
            }
        };
        Frame {
            index,
            t_s: snap.t_s,
            content,
        }
    }
}

/// atan2 with a series fast path for small angles in the right half-plane (|y| < x/8: the
/// per-step field rotation and heading error), exact to double rounding (the first omitted
/// term is below 8⁻¹⁷/17 ≈ 3e-17 relative); atan2 otherwise.
fn fast_atan2(y: f64, x: f64) -> f64 {
    if x > 0.0 && y.abs() < 0.125 * x {
        let t = y / x;
        let t2 = t * t;
        // atan t = t − t³/3 + t⁵/5 − … − t¹⁵/15.
        let mut p = -1.0 / 15.0;
        for k in [13.0, 11.0, 9.0, 7.0, 5.0, 3.0] {
            p = p * t2
                + if (k as i32 / 2) % 2 == 0 {
                    1.0 / k
                } else {
                    -1.0 / k
                };
        }
        t * (1.0 + t2 * p)
    } else {
        y.atan2(x)
    }
}

/// (sin t, cos t) by Taylor series for |t| ≤ 0.01 (error < t⁹/9! ≈ 3e-24), sin_cos otherwise.
fn small_sin_cos(t: f64) -> (f64, f64) {
    if t.abs() <= 0.01 {
        let t2 = t * t;
        let s = t * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0)));
        let c = 1.0 - t2 / 2.0 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0)));
        (s, c)
    } else {
        t.sin_cos()
    }
}

impl Plant for Twin {
    fn coil_count(&self) -> usize {
        COIL_COUNT
    }

    fn command(&mut self, currents_a: &[f64]) -> Result<(), PlantError> {
        self.safety
            .on_command(currents_a.iter().all(|v| v.is_finite()));
        helinav_core::plant::check_command(currents_a, COIL_COUNT)?;
        let mut i = [0.0; COIL_COUNT];
        i.copy_from_slice(currents_a);
        self.command = Command::Constant(i);
        Ok(())
    }

    fn next_frame(&mut self) -> Result<Frame, PlantError> {
        self.advance_period();
        Ok(self.deliver())
    }

    fn time_s(&self) -> f64 {
        self.t_s
    }

    fn request_capture(&mut self, req: CaptureRequest) -> Result<(), PlantError> {
        let cam = &self.cfg.camera;
        self.request = req.clipped(cam.width_px, cam.height_px)?;
        Ok(())
    }

    fn measured_currents_a(&self) -> Option<Vec<f64>> {
        self.measured_a.clone()
    }
}
