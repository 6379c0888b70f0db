//! A navigate-mode scenario on the digital twin: scenario → twin, trackers, controller, coil
//! model, loop settings → [`run_navigation`] → metrics, with the truth-side metrics that
//! need the twin's world (when each pop-up obstacle appeared, to time its detection).

use super::nav_loop::{NavOutcome, NavSettings, run_navigation};
use crate::metrics::RunInfo;
use crate::run::RunError;
use crate::scenario::Scenario;
use crate::twin_rig::{TwinTruth, arm_twin, rig_reports, twin_config};
use helinav_actuation::system::CoilSystem;
use helinav_control::make_controller;
use helinav_core::{Shape, Vec2};
use helinav_trajectory::{Limits, TrajectorySettings};
use helinav_twin::{SensorKind, Twin};
use helinav_vision::Tracker;

/// The loop settings of a navigate-mode scenario.
pub fn nav_settings(sc: &Scenario, keep_log: bool) -> Result<NavSettings, RunError> {
    let bad = |e: &dyn std::fmt::Display| RunError::BadInput(e.to_string());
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
    let [w, h] = sc.workspace_um();
    Ok(NavSettings {
        duration_s: sc.duration_s,
        frame_period_s: sc.camera.period_s(),
        watchdog_s: sc.supervisor.watchdog_s,
        field_mt: sc.actuation.field_mt,
        coil_tau_s: sc.actuation.coil_tau_ms * 1e-3,
        pitch_rad: sc.robot.pitch_deg.to_radians(),
        dish_centre_um: [0.5 * w, 0.5 * h],
        workspace_um: [w, h],
        goal_um: goal,
        arrive_tolerance_um: sc.supervisor.arrive_tolerance_um,
        cruise_um_s: trajectory.cruise_speed_um_s,
        robot_half_length_um: 0.5 * r.length_um,
        nav: sc.navigation.clone(),
        trajectory,
        replanner: sc.replanner,
        info: RunInfo {
            scenario: sc.name.clone(),
            controller: sc.controller.kind.as_str().to_string(),
            sensor: "vision".into(),
            seed: sc.seed,
            reference_length_um: (goal[0] - sc.task.start[0]).hypot(goal[1] - sc.task.start[1]),
            settle_band_um: sc.supervisor.settle_band_um,
        },
        keep_log,
        actuation: sc.actuation.clone(),
    })
}

/// Runs a navigate-mode scenario (options already applied) on the twin.
pub fn run_navigation_scenario(sc: &Scenario, keep_log: bool) -> Result<NavOutcome, RunError> {
    let bad = |e: &dyn std::fmt::Display| RunError::BadInput(e.to_string());
    if sc.camera.sensor != SensorKind::Vision {
        return Err(RunError::BadInput(
            "camera.sensor: navigate mode needs \"vision\" (the obstacles come from the camera \
             frames; the ideal sensor measures the robot only)"
                .into(),
        ));
    }
    let settings = nav_settings(sc, keep_log)?;
    let cfg = twin_config(sc, sc.seed).map_err(|e| bad(&e))?;
    let mut twin = Twin::new(cfg).map_err(|e| bad(&e))?;
    arm_twin(&mut twin, sc).map_err(|e| bad(&e))?;
    let coils = CoilSystem::new(&sc.actuation).map_err(|e| bad(&e))?;
    let mut tracker = Tracker::new(sc.vision.clone()).map_err(|e| bad(&e))?;
    let mut controller =
        make_controller(&sc.controller, &sc.robot, sc.actuation.field_mt).map_err(|e| bad(&e))?;
    let mut probe = TwinTruth::with_rotations(sc.metrics.course_rotations);
    let mut out = run_navigation(
        &mut twin,
        &mut probe,
        &mut tracker,
        controller.as_mut(),
        &coils,
        &settings,
    )
    .map_err(|e| RunError::Failed(e.to_string()))?;
    // Detection latency: each obstacle that appeared during the run, from its appearance to
    // the first confirmation of a track over it (truth side: the harness knows the events).
    let end_s = out.metrics.time_s;
    let mut lat = Vec::new();
    for ev in sc.world.events.iter().filter(|e| e.at_s < end_s) {
        let Some(shape) = ev.shape() else { continue };
        let seen = out.record.track_events.iter().find(|te| {
            te.t_s >= ev.at_s
                && te.shape.as_ref().is_some_and(|s| {
                    let c = centre(s);
                    let dt = te.t_s - ev.at_s;
                    let truth = centre(&shape);
                    let tc = [
                        truth[0] + ev.velocity_um_s[0] * dt,
                        truth[1] + ev.velocity_um_s[1] * dt,
                    ];
                    (c[0] - tc[0]).hypot(c[1] - tc[1]) <= radius(&shape) + 20.0
                })
        });
        if let Some(te) = seen {
            lat.push(te.t_s - ev.at_s);
        }
    }
    out.record.detection_latency_s = lat;
    out.metrics.navigation = Some(out.record.nav_metrics());
    rig_reports(&twin, sc, &mut out.metrics);
    crate::contact::name_first_contact(
        &mut out.metrics,
        &twin.config().world,
        sc.robot.length_um,
        sc.robot.width_um,
    );
    Ok(out)
}

fn centre(s: &Shape) -> Vec2 {
    let b = s.bbox();
    [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])]
}

fn radius(s: &Shape) -> f64 {
    let b = s.bbox();
    0.5 * (b[2] - b[0]).max(b[3] - b[1])
}
