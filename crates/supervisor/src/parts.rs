//! What a loop runs with, built from a scenario once for every rig (docs/design.md §5): the
//! loops' settings ([`NavSettings::from_scenario`], [`LoopSettings::from_scenario`]), the
//! components ([`LoopParts`]: the supervisor's coil model, the tracker, the controller) and the
//! followed reference of a follow-mode run ([`follow_task`]). The digital-twin harness, the
//! ROS 2 node and a lab's own driver all assemble their runs here.

use crate::followed_path::FollowedPath;
use crate::geometry::PathGeometry;
use crate::loop_core::LoopSettings;
use crate::metrics::RunInfo;
use crate::navigate::NavSettings;
use helinav_actuation::system::CoilSystem;
use helinav_control::{PathFollower, ReferencePath, make_controller};
use helinav_core::Vec2;
use helinav_core::rig_spec::SensorKind;
use helinav_scenario::Scenario;
use helinav_scenario::scenario::ReferenceSpec;
use helinav_trajectory::{Limits, TrajectorySettings};
use helinav_vision::Tracker;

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

fn bad(e: &dyn std::fmt::Display) -> RunError {
    RunError::BadInput(e.to_string())
}

/// The components a loop drives with: the supervisor's own coil model (a real rig's calibrated
/// model; on the twin the scenario's nominal one), the tracker and the controller.
pub struct LoopParts {
    /// The coil model the field generator allocates with.
    pub coils: CoilSystem,
    /// The robot and obstacle tracker (`[vision]`).
    pub tracker: Tracker,
    /// The path follower (`[controller]`).
    pub controller: Box<dyn PathFollower>,
}

/// The first acquisition looks for the robot within this distance of the task's start, µm
/// (two body lengths: where the user put it, give or take).
pub const START_HINT_RADIUS_UM: f64 = 150.0;

impl LoopParts {
    /// The components of `sc`, each checked (the error names the key).
    pub fn from_scenario(sc: &Scenario) -> Result<Self, RunError> {
        let coils = CoilSystem::new(&sc.actuation).map_err(|e| bad(&e))?;
        let mut tracker = Tracker::new(sc.vision.clone()).map_err(|e| bad(&e))?;
        tracker.set_start_hint(sc.task.start, START_HINT_RADIUS_UM);
        let controller = make_controller(&sc.controller, &sc.robot, sc.actuation.field_mt)
            .map_err(|e| bad(&e))?;
        Ok(LoopParts {
            coils,
            tracker,
            controller,
        })
    }
}

/// The dish centre of `sc`'s workspace, µm (the actuation frame's origin).
fn dish_centre_um(sc: &Scenario) -> Vec2 {
    let [w, h] = sc.workspace_um();
    [0.5 * w, 0.5 * h]
}

/// A follow-mode run's `task.reference` as followed: the controller's reference, measured
/// against the scenario's polyline (errors name the key).
pub fn follow_task(sc: &Scenario) -> Result<FollowedPath, RunError> {
    let path = match sc.task.reference.as_ref() {
        Some(ReferenceSpec::Polyline(p)) => ReferencePath::polyline(p),
        Some(ReferenceSpec::Sine(s)) => {
            ReferencePath::sine(s.from, s.to, s.amplitude_um, s.periods)
        }
        None => return Err(RunError::BadInput("task.reference: missing".into())),
    }
    .map_err(|e| RunError::BadInput(format!("task.reference: {e}")))?;
    let geometry = PathGeometry::new(sc.reference_polyline())
        .ok_or_else(|| RunError::BadInput("task.reference: needs two distinct points".into()))?;
    Ok(FollowedPath::with_geometry(path, geometry, 0.0))
}

impl LoopSettings {
    /// The settings every loop shares of `sc`, for a reference (or straight line to the goal)
    /// `reference_length_um` long.
    pub fn from_scenario(sc: &Scenario, reference_length_um: f64, keep_log: bool) -> Self {
        LoopSettings {
            duration_s: sc.duration_s,
            frame_period_s: sc.camera.period_s(),
            watchdog_s: sc.supervisor.watchdog_s,
            field_mt: sc.actuation.field_mt,
            coil_tau_s: sc.actuation.coil_tau_ms * 1e-3,
            pitch_rad: sc.robot.pitch_deg.to_radians(),
            dish_centre_um: dish_centre_um(sc),
            arrive_tolerance_um: sc.supervisor.arrive_tolerance_um,
            info: RunInfo {
                scenario: sc.name.clone(),
                controller: sc.controller.kind.as_str().to_string(),
                sensor: sc.camera.sensor.as_str().into(),
                seed: sc.seed,
                reference_length_um,
                settle_band_um: sc.supervisor.settle_band_um,
            },
            keep_log,
            actuation: sc.actuation.clone(),
        }
    }
}

impl NavSettings {
    /// The navigation loop's settings of `sc` (navigate mode: a goal, the vision sensor).
    pub fn from_scenario(sc: &Scenario, keep_log: bool) -> Result<Self, RunError> {
        if sc.camera.sensor != SensorKind::Vision {
            return Err(RunError::BadInput(
                "camera.sensor: navigate mode needs \"vision\" (the obstacles come from the \
                 camera frames; the ideal sensor measures the robot only)"
                    .into(),
            ));
        }
        let goal = sc
            .task
            .goal
            .ok_or_else(|| RunError::BadInput("task.goal: missing (navigate mode)".into()))?;
        sc.navigation.validate().map_err(|e| bad(&e))?;
        let r = &sc.robot;
        let limits = Limits::for_robot(r, sc.actuation.field_mt);
        let cruise = sc
            .controller
            .nominal_speed_um_s(r, sc.actuation.field_mt)
            .map_err(|e| bad(&e))?;
        let trajectory = TrajectorySettings {
            robot_length_um: r.length_um,
            inflation_radius_um: sc.navigation.inflation_radius_um,
            limits,
            cruise_speed_um_s: cruise.min(limits.speed_um_s),
            ..TrajectorySettings::default()
        };
        trajectory
            .validate()
            .map_err(|e| bad(&format!("navigation: {e}")))?;
        let straight_um = (goal[0] - sc.task.start[0]).hypot(goal[1] - sc.task.start[1]);
        Ok(NavSettings {
            core: LoopSettings::from_scenario(sc, straight_um, keep_log),
            workspace_um: sc.workspace_um(),
            goal_um: goal,
            cruise_um_s: trajectory.cruise_speed_um_s,
            robot_half_length_um: 0.5 * r.length_um,
            nav: sc.navigation.clone(),
            trajectory,
            replanner: sc.replanner,
        })
    }
}
