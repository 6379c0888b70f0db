//! A navigate-mode scenario on the digital twin: scenario → twin, loop parts and settings →
//! [`run_navigation`] → metrics, with the truth-side metrics that need the twin's world (when
//! each pop-up obstacle appeared, to time its detection; which obstacle a contact touched).

use crate::twin_rig::{TwinTruth, rig_reports, twin_for};
use helinav_scenario::Scenario;
use helinav_supervisor::navigate::{NavOutcome, NavSettings, run_navigation};
use helinav_supervisor::{LoopParts, RunError};

/// Runs a navigate-mode scenario (options already applied) on the twin: the outcome, and when
/// each of `sc.world.events` appeared (`None`: a triggered event that never did).
pub fn run_navigation_scenario(
    sc: &Scenario,
    keep_log: bool,
) -> Result<(NavOutcome, Vec<Option<f64>>), RunError> {
    let settings = NavSettings::from_scenario(sc, keep_log)?;
    let mut twin = twin_for(sc)?;
    let mut parts = LoopParts::from_scenario(sc)?;
    let mut probe = TwinTruth::with_rotations(sc.metrics.course_rotations);
    let mut out = run_navigation(
        &mut twin,
        &mut probe,
        &mut parts.tracker,
        parts.controller.as_mut(),
        &parts.coils,
        &settings,
    )
    .map_err(|e| RunError::Failed(e.to_string()))?;
    // Detection latency: each obstacle that appeared during the run, from its appearance to
    // the first confirmation of a track over it (truth side: the harness knows the events).
    let end_s = out.metrics.time_s;
    let appeared = crate::twin_rig::scenario_event_times(&twin, sc);
    let mut lat = Vec::new();
    for (ev, at_s) in sc.world.events.iter().zip(&appeared) {
        let Some(at_s) = at_s.filter(|&t| t < end_s) else {
            continue;
        };
        let Some(shape) = ev.shape() else { continue };
        let seen = out.record.track_events.iter().find(|te| {
            te.t_s >= at_s
                && te.shape.as_ref().is_some_and(|s| {
                    let c = s.bbox_centre();
                    let dt = te.t_s - at_s;
                    let (truth, radius) = shape.bounding_circle();
                    let tc = [
                        truth[0] + ev.velocity_um_s[0] * dt,
                        truth[1] + ev.velocity_um_s[1] * dt,
                    ];
                    (c[0] - tc[0]).hypot(c[1] - tc[1]) <= radius + 20.0
                })
        });
        if let Some(te) = seen {
            lat.push(te.t_s - at_s);
        }
    }
    out.record.detection_latency_s = lat;
    out.metrics.navigation = Some(out.record.nav_metrics());
    rig_reports(&twin, sc, &mut out.metrics);
    Ok((out, appeared))
}
