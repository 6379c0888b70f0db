//! One scenario run on the digital twin: scenario → twin, tracker, controller, coil model →
//! [`crate::follow::run_follow`] → metrics and log.

use crate::follow::{FollowOutcome, FollowSettings, run_follow};
use crate::geometry::PathGeometry;
use crate::metrics::RunInfo;
use crate::scenario::{Mode, ReferenceSpec, Scenario};
use crate::twin_rig::{TwinTruth, arm_twin, rig_reports, twin_config};
use helinav_actuation::system::CoilSystem;
use helinav_control::{ControllerKind, PathProgress, ReferencePath, make_controller};
use helinav_twin::{SensorKind, Twin};
use helinav_vision::Tracker;

/// Overrides of a scenario for one run (the CLI's flags).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Controller kind instead of `controller.kind`.
    pub controller: Option<ControllerKind>,
    /// Seed instead of `seed`.
    pub seed: Option<u64>,
    /// Sensor instead of `camera.sensor`.
    pub sensor: Option<SensorKind>,
    /// Duration instead of `duration_s`.
    pub duration_s: Option<f64>,
    /// Disturbance scale instead of `disturbance.scale`.
    pub disturbance_scale: Option<f64>,
    /// Emergency local planner instead of `replanner.kind` (navigate mode).
    pub local_planner: Option<helinav_planning::iapf::LocalPlannerKind>,
    /// Apply the scenario's `[randomize]` draws for the run's seed (what `helinav
    /// montecarlo` runs; `simulate --randomize --seed N` reproduces its run N).
    pub randomize: bool,
    /// Replace the scenario's `[faults]` by random faults drawn for the run's seed
    /// ([`crate::random_faults`]).
    pub random_faults: bool,
    /// Keep the per-frame log.
    pub keep_log: bool,
}

/// Why a run could not be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// Bad input: a parameter combination the components reject (names the key).
    #[error("{0}")]
    BadInput(String),
    /// The run broke down (a plant error).
    #[error("{0}")]
    Failed(String),
}

impl RunError {
    /// The process exit code a command-line tool gives for it (docs/design.md §6): 2 for bad
    /// input, 1 for a run that broke down.
    pub fn exit_code(&self) -> u8 {
        match self {
            RunError::BadInput(_) => 2,
            RunError::Failed(_) => 1,
        }
    }
}

/// A finished run: the metrics, the log and what the plots need.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Metrics and log.
    pub outcome: FollowOutcome,
    /// The reference path, µm.
    pub reference: Vec<[f64; 2]>,
    /// The scenario as run (overrides applied).
    pub scenario: Scenario,
    /// Navigate mode: plans, local paths, obstacle tracks, mode changes.
    pub nav: Option<crate::navigate::NavRecord>,
}

/// The scenario with the options applied (and re-validated).
pub fn apply_options(sc: &Scenario, opts: &RunOptions) -> Result<Scenario, RunError> {
    let mut s = sc.clone();
    if let Some(k) = opts.controller {
        s.controller.kind = k;
    }
    if let Some(seed) = opts.seed {
        s.seed = seed;
    }
    if let Some(sensor) = opts.sensor {
        s.camera.sensor = sensor;
    }
    if let Some(d) = opts.duration_s {
        s.duration_s = d;
    }
    if let Some(x) = opts.disturbance_scale {
        s.disturbance.scale = x;
    }
    if let Some(k) = opts.local_planner {
        s.replanner.kind = k;
    }
    if opts.randomize {
        s = crate::randomize::randomized(&s, s.seed)
            .map_err(|e| RunError::BadInput(e.to_string()))?;
    }
    if opts.random_faults {
        s.faults = crate::random_faults::random_faults(&s, s.seed);
    }
    s.validate()
        .map_err(|e| RunError::BadInput(e.to_string()))?;
    Ok(s)
}

/// Runs a follow-mode scenario on the twin.
pub fn run_scenario(sc: &Scenario, opts: &RunOptions) -> Result<RunResult, RunError> {
    let sc = apply_options(sc, opts)?;
    if sc.mode == Mode::Navigate {
        let out = crate::navigate::twin_run::run_navigation_scenario(&sc, opts.keep_log)?;
        let reference = out
            .record
            .plans
            .first()
            .map(|p| p.trajectory_um.clone())
            .unwrap_or_default();
        return Ok(RunResult {
            outcome: FollowOutcome {
                metrics: out.metrics,
                log: out.log,
                captures: out.captures,
            },
            reference,
            scenario: sc,
            nav: Some(out.record),
        });
    }
    let bad = |e: &dyn std::fmt::Display| RunError::BadInput(e.to_string());
    let cfg = twin_config(&sc, sc.seed).map_err(|e| bad(&e))?;
    let mut twin = Twin::new(cfg).map_err(|e| bad(&e))?;
    arm_twin(&mut twin, &sc).map_err(|e| bad(&e))?;
    // The supervisor's own coil model (a real rig's calibrated model; here the same params).
    let coils = CoilSystem::new(&sc.actuation).map_err(|e| bad(&e))?;
    let mut tracker = Tracker::new(sc.vision.clone()).map_err(|e| bad(&e))?;
    let mut controller =
        make_controller(&sc.controller, &sc.robot, sc.actuation.field_mt).map_err(|e| bad(&e))?;
    let path = match sc.task.reference.as_ref() {
        Some(ReferenceSpec::Polyline(p)) => ReferencePath::polyline(p),
        Some(ReferenceSpec::Sine(s)) => {
            ReferencePath::sine(s.from, s.to, s.amplitude_um, s.periods)
        }
        None => return Err(RunError::BadInput("task.reference: missing".into())),
    }
    .map_err(|e| RunError::BadInput(format!("task.reference: {e}")))?;
    let mut progress = PathProgress::new(path);
    let reference = sc.reference_polyline();
    let geometry = PathGeometry::new(reference.clone())
        .ok_or_else(|| RunError::BadInput("task.reference: needs two distinct points".into()))?;
    let settings = FollowSettings {
        duration_s: sc.duration_s,
        frame_period_s: sc.camera.period_s(),
        watchdog_s: sc.supervisor.watchdog_s,
        field_mt: sc.actuation.field_mt,
        coil_tau_s: sc.actuation.coil_tau_ms * 1e-3,
        pitch_rad: sc.robot.pitch_deg.to_radians(),
        dish_centre_um: {
            let [w, h] = sc.workspace_um();
            [0.5 * w, 0.5 * h]
        },
        arrive_tolerance_um: sc.supervisor.arrive_tolerance_um,
        info: RunInfo {
            scenario: sc.name.clone(),
            controller: sc.controller.kind.as_str().to_string(),
            sensor: match sc.camera.sensor {
                SensorKind::Vision => "vision".into(),
                SensorKind::Ideal => "ideal".into(),
            },
            seed: sc.seed,
            reference_length_um: geometry.length_um(),
            settle_band_um: sc.supervisor.settle_band_um,
        },
        keep_log: opts.keep_log,
        actuation: sc.actuation.clone(),
    };
    let mut probe = TwinTruth::with_rotations(sc.metrics.course_rotations);
    let mut outcome = run_follow(
        &mut twin,
        &mut probe,
        &mut tracker,
        controller.as_mut(),
        &mut progress,
        &coils,
        &geometry,
        &settings,
    )
    .map_err(|e| RunError::Failed(e.to_string()))?;
    rig_reports(&twin, &sc, &mut outcome.metrics);
    crate::contact::name_first_contact(
        &mut outcome.metrics,
        &twin.config().world,
        sc.robot.length_um,
        sc.robot.width_um,
    );
    Ok(RunResult {
        outcome,
        reference,
        scenario: sc,
        nav: None,
    })
}
