//! The supervisor as a ROS 2 node (`helinav ros navigate`): the navigation loop of
//! docs/design.md §3.9 on a [`RosPlant`], publishing the pose, the plan, the map, the mode and
//! the commanded currents, and taking goals and a stop command (docs/ros.md).
//!
//! A goal on `/helinav/goal` during a run switches the coils off for a frame and starts a new
//! run to it from where the robot is (a fresh map and plan: the loop surveys again); a stop on
//! `/helinav/stop` switches the coils off and ends the node's work.

use crate::plant::{RosPlant, RosPlantConfig, RosTruth};
use helinav_core::{PlantError, Vec2};
use helinav_scenario::Scenario;
use helinav_supervisor::navigate::{NavError, NavOutcome, NavSettings, run_navigation};
use helinav_supervisor::{LoopParts, RunError};
use ros2_client::Node;

/// How `ros navigate` runs.
#[derive(Debug, Clone)]
pub struct NavigateOptions {
    /// Keep the per-frame log.
    pub keep_log: bool,
    /// Take the first goal from `/helinav/goal` (waiting at most this long, s, wall clock)
    /// instead of the scenario's `task.goal`.
    pub wait_goal_s: Option<f64>,
    /// After a run ends, wait for further goals (until a stop).
    pub serve_goals: bool,
    /// The plant's settings.
    pub plant: RosPlantConfig,
}

/// One run to one goal.
#[derive(Debug, Clone)]
pub struct GoalRun {
    /// The goal, µm.
    pub goal_um: Vec2,
    /// The run's outcome; `None` when it was cut short (a new goal or a stop).
    pub outcome: Option<NavOutcome>,
    /// Why it was cut short.
    pub interrupted: Option<String>,
}

/// What the node did.
#[derive(Debug, Clone, Default)]
pub struct NavigateResult {
    /// The runs, in order.
    pub runs: Vec<GoalRun>,
    /// A stop command ended the node's work.
    pub stopped: bool,
    /// Messages that did not decode.
    pub errors: Vec<String>,
}

/// Runs `sc` (options applied; navigate mode, vision sensor) as a ROS 2 node on `node`.
pub fn navigate(
    node: Node,
    sc: &Scenario,
    opts: &NavigateOptions,
) -> Result<NavigateResult, RunError> {
    let mut settings = NavSettings::from_scenario(sc, opts.keep_log)?;
    // Checked before the plant connects; built anew for every goal (a fresh tracker and
    // controller).
    let mut parts = LoopParts::from_scenario(sc)?;
    let mut cfg = opts.plant.clone();
    cfg.sensor_px = (sc.camera.width_px, sc.camera.height_px);
    let mut plant = RosPlant::connect(node, cfg).map_err(|e| RunError::Failed(e.to_string()))?;
    let mut result = NavigateResult::default();
    let mut goal = match opts.wait_goal_s {
        Some(t) => plant
            .wait_goal(t)
            .ok_or_else(|| RunError::Failed(format!("no goal on /helinav/goal within {t} s")))?,
        None => settings.goal_um,
    };
    loop {
        settings.goal_um = goal;
        let r = run_navigation(
            &mut plant,
            &mut RosTruth,
            &mut parts.tracker,
            parts.controller.as_mut(),
            &parts.coils,
            &settings,
        );
        parts = LoopParts::from_scenario(sc)?;
        match r {
            Ok(out) => {
                let m = &out.metrics;
                let level = if m.failure.is_some() { 2 } else { 0 };
                let msg = m.failure.clone().unwrap_or_else(|| "arrived".into());
                plant.publish_status(
                    level,
                    &msg,
                    &[
                        ("reached_goal", m.reached_goal.to_string()),
                        ("collisions", m.collisions.to_string()),
                        ("mean_error_um", format!("{:.3}", m.mean_error_um)),
                    ],
                );
                result.runs.push(GoalRun {
                    goal_um: goal,
                    outcome: Some(out),
                    interrupted: None,
                });
                if !opts.serve_goals {
                    break;
                }
                match wait_goal_or_stop(&mut plant) {
                    Some(g) => goal = g,
                    None => {
                        result.stopped = true;
                        break;
                    }
                }
            }
            Err(NavError::Plant(PlantError::Stopped(why))) => {
                result.runs.push(GoalRun {
                    goal_um: goal,
                    outcome: None,
                    interrupted: Some(why.clone()),
                });
                if plant.take_stop() {
                    plant.publish_status(1, "stopped by /helinav/stop", &[]);
                    result.stopped = true;
                    break;
                }
                match plant.take_goal() {
                    Some(g) => goal = g,
                    None => return Err(RunError::Failed(format!("plant: {why}"))),
                }
            }
            Err(NavError::Plant(e)) => return Err(RunError::Failed(format!("plant: {e}"))),
            Err(NavError::BadInput(e)) => return Err(RunError::BadInput(e)),
        }
    }
    result.errors = plant.errors().to_vec();
    Ok(result)
}

/// Blocks until a goal (Some) or a stop (None) arrives.
fn wait_goal_or_stop(plant: &mut RosPlant) -> Option<Vec2> {
    loop {
        if plant.take_stop() {
            return None;
        }
        if let Some(g) = plant.take_goal() {
            return Some(g);
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}
