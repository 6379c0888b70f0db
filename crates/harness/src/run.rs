//! One scenario run on the digital twin: scenario → twin, loop parts and settings →
//! [`run_follow`] or [`crate::twin_nav::run_navigation_scenario`] → metrics and log.

use crate::twin_rig::{TwinTruth, rig_reports, twin_for};
use helinav_control::ControllerKind;
use helinav_core::rig_spec::SensorKind;
use helinav_scenario::Scenario;
use helinav_scenario::scenario::Mode;
use helinav_supervisor::LoopSettings;
use helinav_supervisor::follow::{FollowOutcome, run_follow};
use helinav_supervisor::parts::follow_task;
use helinav_supervisor::{LoopParts, RunError};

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

/// A finished run: the metrics, the log and what the plots need.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Metrics and log.
    pub outcome: FollowOutcome,
    /// The reference path, µm.
    pub reference: Vec<[f64; 2]>,
    /// The scenario as run (overrides applied; a triggered event that appeared carries the
    /// time it appeared as a plain `at_s`, one that never appeared is left out).
    pub scenario: Scenario,
    /// When each event of the scenario given (before the leaving out) appeared, s (`None`:
    /// a triggered event that never did).
    pub event_appeared_s: Vec<Option<f64>>,
    /// Navigate mode: plans, local paths, obstacle tracks, mode changes.
    pub nav: Option<helinav_supervisor::navigate::NavRecord>,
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
        s = helinav_scenario::randomize::randomized(&s, s.seed)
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
        let (out, appeared) = crate::twin_nav::run_navigation_scenario(&sc, opts.keep_log)?;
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
            scenario: as_run(sc, &appeared),
            event_appeared_s: appeared,
            nav: Some(out.record),
        });
    }
    let mut twin = twin_for(&sc)?;
    let mut parts = LoopParts::from_scenario(&sc)?;
    let mut path = follow_task(&sc)?;
    let settings = LoopSettings::from_scenario(&sc, path.geometry.length_um(), opts.keep_log);
    let mut probe = TwinTruth::with_rotations(sc.metrics.course_rotations);
    let mut outcome = run_follow(
        &mut twin,
        &mut probe,
        &mut parts.tracker,
        parts.controller.as_mut(),
        &mut path,
        &parts.coils,
        &settings,
    )
    .map_err(|e| RunError::Failed(e.to_string()))?;
    rig_reports(&twin, &sc, &mut outcome.metrics);
    let appeared = crate::twin_rig::scenario_event_times(&twin, &sc);
    Ok(RunResult {
        outcome,
        reference: path.points().to_vec(),
        scenario: as_run(sc, &appeared),
        event_appeared_s: appeared,
        nav: None,
    })
}

/// `sc` with its triggered events resolved by `appeared` (when each event appeared): one that
/// appeared becomes a plain event at that time, one that never did is left out.
pub fn as_run(mut sc: Scenario, appeared: &[Option<f64>]) -> Scenario {
    let events = std::mem::take(&mut sc.world.events);
    sc.world.events = events
        .into_iter()
        .zip(appeared.iter().copied().chain(std::iter::repeat(None)))
        .filter_map(|(mut ev, at)| {
            if !ev.is_triggered() {
                return Some(ev);
            }
            ev.at_s = at?;
            ev.when_robot_within_um = None;
            ev.after_event = None;
            Some(ev)
        })
        .collect();
    sc
}

#[cfg(test)]
mod tests {
    use super::as_run;
    use helinav_scenario::Scenario;
    use helinav_scenario::scenario::{CircleSpec, EventSpec};

    fn event(at_s: f64, within: Option<f64>, after: Option<usize>) -> EventSpec {
        EventSpec {
            at_s,
            when_robot_within_um: within,
            after_event: after,
            circle: Some(CircleSpec {
                center: [500.0, 500.0],
                radius: 20.0,
            }),
            rect: None,
            polygon: None,
            velocity_um_s: [0.0, 0.0],
        }
    }

    #[test]
    fn triggered_events_become_what_happened() {
        let mut sc = Scenario::default();
        sc.world.events = vec![
            event(3.0, None, None),
            event(2.0, Some(80.0), None),
            event(2.0, Some(60.0), Some(1)),
            event(2.0, None, Some(0)),
        ];
        let run = as_run(sc, &[Some(3.0), Some(17.5), None, Some(3.0)]);
        assert_eq!(
            run.world.events,
            vec![
                event(3.0, None, None),
                event(17.5, None, None),
                event(3.0, None, None)
            ]
        );
    }
}
