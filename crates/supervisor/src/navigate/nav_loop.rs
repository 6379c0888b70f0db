//! The navigation loop (docs/design.md §3.9, §3.10): per camera frame
//!
//! ```text
//! plant frame ─► perceive (robot tracker, obstacle tracks) ─► update the map (local
//!   inflation) ─► check the plan ahead (blockage, time to collision) ─► choose the mode
//!   (state machine) ─► control (follower on the global trajectory or on the IAPF local path)
//!   ─► actuate (field program, allocation) ─► capture request for the coming frames
//! ```
//!
//! Everything here sees the rig only through [`Rig`] (frames, capture requests, coil
//! programs). Ground truth reaches only the metrics, through the [`TruthProbe`] the caller
//! passes, whose samples go to the metrics and the log's `true_*` columns, never back into a
//! decision: the loop's state is built before the probe is read each frame.
//!
//! Global replans run on a worker thread on a snapshot of the world model and are adopted at a
//! fixed number of frames after they were started (`navigation.replan_latency_frames`): the
//! frame never waits for the planner unless it overran that budget (counted), and a run stays
//! bit-for-bit repeatable whatever the machine's speed.

use super::global_plan::GlobalPlan;
use super::mode::{BlockAhead, LocalStatus, ModeInputs, ModeMachine, NavMode, ReplanStatus};
use super::record::{NavRecord, PlanRecord, StageTimes, TrackEvent, TrackEventKind};
use super::report::NavReport;
use crate::capture_log::CaptureLog;
use crate::frame_steps::{
    FieldGenerator, TruthErrors, TruthProjector, Watchdog, capture_px, control_position, log_row,
    perceive,
};
use crate::geometry::PathGeometry;
use crate::log::LogRow;
use crate::metrics::{EventCounts, FrameSample, Metrics, MetricsAccumulator, RunInfo};
use crate::rig::{Rig, TruthProbe};
use helinav_actuation::FieldProgram;
use helinav_actuation::layout::world_um_to_m;
use helinav_actuation::system::CoilSystem;
use helinav_control::{Command, Observation, PathFollower, PathProgress, ReferencePath};
use helinav_core::{PlantError, Shape, Vec2};
use helinav_planning::iapf::{self, IapfParams, LocalOutcome, MovingObstacle, Nearest};
use helinav_planning::world_model::{
    BlockCause, Blockage, MovingPrediction, WorldConfig, WorldModel, first_blockage,
};
use helinav_scenario::NavigationSpec;
use helinav_trajectory::{PlannedTrajectory, State, TrajectoryPlanner, TrajectorySettings};
use helinav_vision::{TrackStatus, Tracker};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Instant;

/// A static obstacle's map entry is replaced when its shape estimate has moved by more than
/// this, µm (sub-pixel jitter of the estimate leaves the map alone).
const SHAPE_UPDATE_UM: f64 = 2.0;

/// How far two shape estimates differ: the largest change of a bounding-box side, µm.
fn shape_moved_um(a: &Shape, b: &Shape) -> f64 {
    let (x, y) = (a.bbox(), b.bbox());
    (0..4).map(|k| (x[k] - y[k]).abs()).fold(0.0, f64::max)
}

/// The loop's settings.
#[derive(Debug, Clone)]
pub struct NavSettings {
    /// Longest run, s.
    pub duration_s: f64,
    /// Camera period, s.
    pub frame_period_s: f64,
    /// Watchdog timeout, s.
    pub watchdog_s: f64,
    /// Field amplitude, mT.
    pub field_mt: f64,
    /// Coil current time constant pre-compensated by the field generator, s.
    pub coil_tau_s: f64,
    /// Propulsion-axis pitch α, rad.
    pub pitch_rad: f64,
    /// Where the dish centre is in the world, µm.
    pub dish_centre_um: Vec2,
    /// Workspace size, µm.
    pub workspace_um: Vec2,
    /// The goal, µm.
    pub goal_um: Vec2,
    /// Success: within this distance of the goal, µm.
    pub arrive_tolerance_um: f64,
    /// Cruise speed of the follower, µm/s.
    pub cruise_um_s: f64,
    /// Half the robot's body length, µm: the local planner keeps the robot's centre at least
    /// this far beyond its clearance from the true obstacles.
    pub robot_half_length_um: f64,
    /// `[navigation]`.
    pub nav: NavigationSpec,
    /// The trajectory planner's settings (inflation radius = `nav.inflation_radius_um`).
    pub trajectory: TrajectorySettings,
    /// The local planner's settings (`[replanner]`).
    pub replanner: IapfParams,
    /// The metrics' header.
    pub info: RunInfo,
    /// Keep the per-frame log.
    pub keep_log: bool,
    /// The coils' parameters (the coil monitor's amplifier model, the allocation's mask).
    pub actuation: helinav_actuation::params::ActuationParams,
}

/// What a navigation run produced.
#[derive(Debug, Clone)]
pub struct NavOutcome {
    /// The metrics.
    pub metrics: Metrics,
    /// Per-frame log (empty unless `keep_log`).
    pub log: Vec<LogRow>,
    /// Plans, local paths, obstacle tracks and mode changes.
    pub record: NavRecord,
    /// The captured camera windows, decimated (empty unless `keep_log`).
    pub captures: CaptureLog,
}

/// Why a run could not be carried out at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavError {
    /// The plant failed.
    #[error("plant: {0}")]
    Plant(#[from] PlantError),
    /// Bad settings (names the key).
    #[error("{0}")]
    BadInput(String),
}

/// A replan running beside the loop.
struct PendingReplan {
    adopt_at_frame: u64,
    rx: mpsc::Receiver<(Result<PlannedTrajectory, String>, f64)>,
    handle: JoinHandle<()>,
    started_at_s: f64,
    initial: bool,
}

/// The emergency's local path.
struct LocalPath {
    progress: PathProgress,
    geometry: PathGeometry,
    target_um: Vec2,
    /// Arc length of the local target on the global plan, µm.
    target_s_um: f64,
    outcome: LocalOutcome,
    blocked_since_s: Option<f64>,
    /// When this local path was planned, s.
    planned_at_s: f64,
    /// When the emergency began, s.
    began_s: f64,
}

/// While moving obstacles are near, or the last local path found no clearance, the local path
/// is planned again this often from the robot's pose, s.
const LOCAL_REPLAN_S: f64 = 0.5;

/// Points of a local path are at least this far apart, µm.
const LOCAL_PATH_SPACING_UM: f64 = 2.0;

/// A local path that keeps finding no clearance gives up after this long, s.
const LOCAL_GIVE_UP_S: f64 = 20.0;

/// Runs the navigation loop on `rig` until the goal, a safe stop, a failure or the duration.
#[allow(clippy::too_many_arguments)]
pub fn run_navigation<R: Rig + ?Sized>(
    rig: &mut R,
    probe: &mut dyn TruthProbe<R>,
    tracker: &mut Tracker,
    controller: &mut dyn PathFollower,
    coils: &CoilSystem,
    s: &NavSettings,
) -> Result<NavOutcome, NavError> {
    let nav = &s.nav;
    let mut world = WorldModel::new(WorldConfig {
        width_um: s.workspace_um[0],
        height_um: s.workspace_um[1],
        cell_um: nav.map_cell_um,
        inflation_radius_um: nav.inflation_radius_um,
        distance_cap_um: helinav_scenario::navigation::world_distance_cap_um(
            nav.inflation_radius_um,
            s.replanner.influence_um,
            s.robot_half_length_um,
        ),
    })
    .map_err(|e| NavError::BadInput(format!("navigation: {e}")))?;
    // An obstacle-free model of the same size: the moving-obstacle part of the blockage check.
    let empty = world.clone();
    let mut machine = ModeMachine::new();
    let mut acc = MetricsAccumulator::new();
    let mut counts = EventCounts::default();
    let mut record = NavRecord::default();
    let mut stages = StageTimes::default();
    let mut log = Vec::new();
    let mut generator =
        FieldGenerator::new(s.field_mt, s.pitch_rad, s.coil_tau_s, s.frame_period_s);
    let mut last_t: Option<f64> = None;
    let mut watchdog = Watchdog::default();
    let mut scans = 0u32;
    let mut est: Option<Vec2> = None;
    let mut plan: Option<GlobalPlan> = None;
    let mut global: Option<(PathProgress, PathGeometry, f64)> = None; // progress, metric path, arc offset
    let mut local: Option<LocalPath> = None;
    let mut pending: Option<PendingReplan> = None;
    let mut moving: Vec<MovingPrediction> = Vec::new();
    let mut in_map: std::collections::BTreeSet<u32> = Default::default();
    let mut rejoin_frames = 0u32;
    let mut projector = TruthProjector::default();
    let mut metric_path_id = u64::MAX;
    // Bumped whenever the global or the local path is replaced (the metrics re-project).
    let mut path_version = 0u64;
    let mut min_ttc = f64::INFINITY;
    // Bumped whenever the map changes (for the rig's report).
    let mut map_version = 0u64;
    let mut last_cmd = Command::stop(0.0);
    let mut captures = if s.keep_log {
        CaptureLog::for_camera(s.frame_period_s)
    } else {
        CaptureLog::default()
    };
    let mut faults = crate::reactions::FaultSupervisor::new(&s.actuation, coils, s.watchdog_s);
    let mut fault_stop: Option<String> = None;
    let off0 = FieldProgram::off(rig.time_s());
    rig.command_program(&off0)?;
    faults.commanded(&off0);
    let _ = probe.sample(rig);
    let max_frames = (s.duration_s / s.frame_period_s).ceil() as u64 + 1;
    for frame_no in 0..max_frames {
        let frame = rig.next_frame()?;
        captures.push(&frame);
        let capture = capture_px(&frame);
        let t0 = Instant::now();
        let t = frame.t_s;
        let now = rig.time_s();
        let dt = last_t.map_or(s.frame_period_s, |a| (t - a).max(1e-6));
        last_t = Some(t);
        if let Some(r) = faults.check_coils(rig.measured_currents_a(), s.frame_period_s, now) {
            fault_stop.get_or_insert(r);
        }
        // 1. Perceive.
        let (tr, pose) = perceive(tracker, &frame, &mut counts);
        let events = tr.obstacle_events.clone();
        if tr.full_frame {
            scans += 1;
        }
        let t_perceive = t0.elapsed();
        // 2. Update the map: confirmed static tracks are cells of the map, moving ones are
        // predictions, dropped ones leave.
        for ev in &events.dropped {
            if in_map.remove(ev) {
                world.remove_obstacle(*ev).map_err(bad_map)?;
                map_version += 1;
            }
            record.track_events.push(TrackEvent {
                t_s: now,
                id: *ev,
                kind: TrackEventKind::Dropped,
                shape: None,
                moving: false,
            });
        }
        moving.clear();
        let tracks = tracker.obstacle_tracker();
        for trk in tracks.confirmed() {
            if trk.moving {
                if in_map.remove(&trk.id) {
                    world.remove_obstacle(trk.id).map_err(bad_map)?;
                    map_version += 1;
                }
                moving.push(MovingPrediction {
                    id: trk.id,
                    shape: trk.shape.clone(),
                    velocity_um_s: trk.velocity_um_s,
                    t0_s: trk.shape_t_s,
                });
            } else if !in_map.contains(&trk.id) {
                world.add_obstacle(trk.id, &trk.shape).map_err(bad_map)?;
                in_map.insert(trk.id);
                map_version += 1;
            } else if events.updated.contains(&trk.id)
                && world
                    .shape(trk.id)
                    .is_some_and(|old| shape_moved_um(old, &trk.shape) > SHAPE_UPDATE_UM)
            {
                world
                    .replace_obstacle(trk.id, &trk.shape)
                    .map_err(bad_map)?;
                map_version += 1;
            }
        }
        for id in &events.confirmed {
            if let Some(trk) = tracks.tracks().iter().find(|k| k.id == *id) {
                record.track_events.push(TrackEvent {
                    t_s: now,
                    id: *id,
                    kind: TrackEventKind::Confirmed,
                    shape: Some(trk.shape.clone()),
                    moving: trk.moving,
                });
            }
        }
        let t_map = t0.elapsed();
        // 3. Watchdog and pose.
        let watchdog_on = watchdog.update(pose.is_some(), t, s.watchdog_s, &mut counts);
        if let Some(p) = pose {
            est = Some(p.position_um);
        }
        let here = control_position(controller, est, s.dish_centre_um);
        // 3b. Faults the supervisor must stop for: the camera gone beyond the watchdog, an
        // obstacle over the robot's own position.
        let scan_frame = matches!(tr.status, TrackStatus::Scan);
        if let Some(r) = faults.check_camera(pose.is_some() || scan_frame, t) {
            fault_stop.get_or_insert(r);
        }
        if est.is_some()
            && let Some((id, _)) = world
                .obstacles()
                .find(|(_, sh)| sh.signed_distance(here) < 0.0)
        {
            fault_stop.get_or_insert(format!(
                "an obstacle (track {id}) lies over the robot at [{:.1}, {:.1}] µm",
                here[0], here[1]
            ));
        }
        // 4. Check the plan ahead.
        let mut blockage = None;
        if let (Some(p), Some((prog, _, off))) = (plan.as_ref(), global.as_ref()) {
            let s_now = prog.last().map_or(0.0, |x| x.s_um) + off;
            let rem = p.remaining_from(s_now, now);
            if let Some(b) = blockage_ahead(&world, &empty, &rem, &moving, now, s)? {
                min_ttc = min_ttc.min(b.time_to_collision_s);
                blockage = Some((
                    BlockAhead {
                        time_to_collision_s: b.time_to_collision_s,
                        within_horizon: b.time_to_collision_s <= nav.emergency_horizon_s,
                    },
                    b.sample_index,
                    s_now,
                ));
            }
        }
        let t_check = t0.elapsed();
        // 5. The replan beside the loop.
        let mut replan_status = if pending.is_some() {
            ReplanStatus::Pending
        } else {
            ReplanStatus::Idle
        };
        let mut arrived_plan = None;
        if pending
            .as_ref()
            .is_some_and(|p| frame_no >= p.adopt_at_frame)
        {
            let p = pending.take().unwrap();
            let waited = Instant::now();
            let got = p.rx.recv();
            let _ = p.handle.join();
            if waited.elapsed().as_secs_f64() > 1e-3 {
                record.replan_overruns += 1;
            }
            match got {
                Ok((Ok(tj), ms)) => {
                    record.replan_ms.push(ms);
                    // Still valid from the robot's state now?
                    let gp = GlobalPlan::new(tj, now);
                    let rem = gp.remaining_from(0.0, now);
                    let still =
                        static_blockage(&world, &rem, now, s.trajectory.required_clearance_um());
                    if still.is_some_and(|b| b.time_to_collision_s <= nav.emergency_horizon_s)
                        && !p.initial
                    {
                        replan_status =
                            ReplanStatus::Failed("the world changed while planning".into());
                    } else {
                        replan_status = ReplanStatus::Arrived;
                        arrived_plan = Some((gp, p.started_at_s));
                    }
                }
                Ok((Err(e), ms)) => {
                    record.replan_ms.push(ms);
                    replan_status = ReplanStatus::Failed(e);
                }
                Err(_) => replan_status = ReplanStatus::Failed("planner thread died".into()),
            }
        }
        // 6. The local path: planned again from the pose while moving obstacles are near or
        // while it found no clearance; then its status (emergency).
        if machine.underlying() == NavMode::Emergency
            && let Some(lp) = local.as_mut()
            && (!moving.is_empty() || matches!(lp.outcome, LocalOutcome::Collision { .. }))
            && now - lp.planned_at_s >= LOCAL_REPLAN_S
        {
            let (outcome, reference, geometry) =
                local_rollout(here, now, lp.target_um, &world, &moving, s)?;
            lp.outcome = outcome;
            lp.progress = PathProgress::new(reference);
            lp.geometry = geometry;
            lp.planned_at_s = now;
            path_version += 1;
            record
                .local_paths
                .push((now, lp.geometry.points().to_vec(), lp.outcome));
        }
        let local_status = match local.as_mut() {
            Some(lp) => local_status(
                lp,
                here,
                now,
                &world,
                nav,
                s.trajectory.required_clearance_um(),
                controller.info().at_end,
            ),
            None => LocalStatus::Following,
        };
        let at_goal = match (machine.underlying(), plan.as_ref(), est) {
            (m, Some(_), Some(p)) if !m.coils_off() => {
                let d = (p[0] - s.goal_um[0]).hypot(p[1] - s.goal_um[1]);
                d <= 0.5 * s.arrive_tolerance_um
                    || (controller.info().at_end
                        && m.follows_global()
                        && d <= s.arrive_tolerance_um)
            }
            _ => false,
        };
        let e_est = controller.info().cross_track_um.abs();
        if machine.underlying() == NavMode::Rejoin && e_est < nav.rejoin_band_um {
            rejoin_frames += 1;
        } else {
            rejoin_frames = 0;
        }
        // A binned scan frame measures the obstacles, not the robot: the controller coasts one
        // frame on its prediction, but the mode does not change for it.
        let scan = matches!(tr.status, TrackStatus::Scan);
        let inputs = ModeInputs {
            pose: pose.is_some() || scan,
            watchdog: watchdog_on,
            map_ready: scans >= nav.survey_scans && est.is_some(),
            blockage: blockage.map(|b| b.0),
            local: local_status,
            replan: replan_status,
            at_goal,
            rejoined: rejoin_frames >= 10,
            time_up: false,
            fault_stop: fault_stop.clone(),
        };
        let before = machine.mode();
        let (mode, why, act) = machine.step(&inputs);
        if let Some(w) = why {
            record.mode_changes.push((now, mode, w));
        }
        // Actions.
        if act.adopt_plan
            && let Some((gp, started)) = arrived_plan.take()
        {
            let reference = gp
                .reference()
                .map_err(|e| NavError::BadInput(e.to_string()))?;
            let geometry = PathGeometry::new(reference_points(&reference))
                .ok_or_else(|| NavError::BadInput("plan: degenerate path".into()))?;
            record.plans.push(PlanRecord::new(&gp, started, now));
            global = Some((PathProgress::new(reference), geometry, 0.0));
            path_version += 1;
            plan = Some(gp);
            local = None;
            if before != NavMode::Plan {
                counts.replans += 1;
            }
        }
        if act.start_replan && pending.is_none() {
            let start = match (plan.as_ref(), global.as_ref()) {
                (Some(p), Some((prog, _, off))) if mode != NavMode::Plan => {
                    let mut st = p.state_at(prog.last().map_or(0.0, |x| x.s_um) + off);
                    st.p = here;
                    st
                }
                _ => State::rest(here),
            };
            pending = Some(spawn_replan(
                &world,
                start,
                s.goal_um,
                s.trajectory.clone(),
                frame_no + nav.replan_latency_frames as u64,
                now,
                mode == NavMode::Plan,
            ));
        }
        if act.enter_emergency {
            counts.emergencies += 1;
            let p = plan.as_ref().unwrap();
            let (_, idx, s_now) = blockage.unwrap();
            local = Some(plan_local(p, s_now, idx, here, now, &world, &moving, s)?);
            path_version += 1;
            if let Some(lp) = local.as_ref() {
                record
                    .local_paths
                    .push((now, lp.geometry.points().to_vec(), lp.outcome));
            }
        }
        if mode == NavMode::Rejoin && before != NavMode::Rejoin {
            // Back onto the global plan from the local target on.
            if let (Some(p), Some(lp)) = (plan.as_ref(), local.take()) {
                let i = p.index_at(lp.target_s_um);
                let pts: Vec<Vec2> = std::iter::once(here)
                    .chain(p.samples[i..].iter().map(|x| x.1))
                    .collect();
                if let Ok(reference) = ReferencePath::polyline(&pts) {
                    let geometry = PathGeometry::new(reference_points(&reference))
                        .ok_or_else(|| NavError::BadInput("rejoin: degenerate path".into()))?;
                    let off = p.arclen_um[i] - (pts[1][0] - here[0]).hypot(pts[1][1] - here[1]);
                    global = Some((PathProgress::new(reference), geometry, off));
                    path_version += 1;
                }
            }
        }
        let t_mode = t0.elapsed();
        // 7. Control.
        let v_want = match (machine.underlying(), plan.as_ref(), global.as_ref()) {
            (NavMode::Emergency, _, _) | (_, None, _) | (_, _, None) => s.cruise_um_s,
            (_, Some(pl), Some(g)) => {
                pl.speed_at(g.0.last().map_or(0.0, |x| x.s_um) + g.2, s.cruise_um_s)
            }
        };
        // A local path without clearance holds the robot where it is (f = 0) until the next
        // local plan finds one.
        let hold = machine.underlying() == NavMode::Emergency
            && local
                .as_ref()
                .is_some_and(|l| matches!(l.outcome, LocalOutcome::Collision { .. }));
        let cmd = if mode.coils_off() || hold {
            Command::stop(last_cmd.heading_rad)
        } else {
            let progress: Option<&mut PathProgress> = match machine.underlying() {
                NavMode::Emergency => local.as_mut().map(|l| &mut l.progress),
                _ => global.as_mut().map(|g| &mut g.0),
            };
            match (progress, pose) {
                (Some(prog), Some(p)) => {
                    controller.set_speed_um_s(v_want);
                    let obs = Observation {
                        t_s: tr.t_s,
                        position_um: p.position_um,
                        heading_rad: p.heading_resolved.then_some(p.heading_rad),
                    };
                    controller.step(prog, &obs, dt)
                }
                (Some(prog), None) => controller.coast(prog, dt),
                (None, _) => Command::stop(last_cmd.heading_rad),
            }
        };
        last_cmd = cmd;
        let t_control = t0.elapsed();
        // 8. Actuate, and ask for the coming frames.
        let p_m = world_um_to_m(here, s.dish_centre_um, 0.0);
        generator.fixed_a = *faults.health().fixed_a();
        let field = generator.program(faults.health().system(), mode.coils_off(), &cmd, &p_m, now);
        let program = field.program;
        rig.command_program(&program)?;
        faults.commanded(&program);
        // A window the plant refuses (outside the sensor) falls back to a full frame, as in
        // the follow loop.
        if rig
            .request_capture(tracker.capture_request(now + s.frame_period_s))
            .is_err()
        {
            rig.request_capture(helinav_core::CaptureRequest::Full)?;
        }
        rig.report(&NavReport {
            t_s: now,
            frame_t_s: t,
            pose: pose.as_ref(),
            mode,
            reason: machine.reason(),
            path_um: match machine.underlying() {
                NavMode::Emergency => local.as_ref().map(|l| l.geometry.points()),
                _ => global.as_ref().map(|g| g.1.points()),
            },
            path_version,
            map: world.blocked(),
            map_version,
            program: &program,
            saturated: field.saturated,
        });
        let t_end = t0.elapsed();
        let compute_ms = t_end.as_secs_f64() * 1e3;
        stages.push([
            t_perceive.as_secs_f64() * 1e3,
            (t_map - t_perceive).as_secs_f64() * 1e3,
            (t_check - t_map).as_secs_f64() * 1e3,
            (t_mode - t_check).as_secs_f64() * 1e3,
            (t_control - t_mode).as_secs_f64() * 1e3,
            (t_end - t_control).as_secs_f64() * 1e3,
        ]);
        // 9. Metrics from the truth, against the path being followed.
        let truth = probe.sample(rig);
        let followed: Option<(&PathGeometry, u64)> = match machine.underlying() {
            NavMode::Emergency => local.as_ref().map(|l| (&l.geometry, path_version)),
            _ => global.as_ref().map(|g| (&g.1, path_version)),
        };
        let err = match followed {
            Some((g, id)) => {
                let id = id * 2 + u64::from(machine.underlying() == NavMode::Emergency);
                if id != metric_path_id {
                    metric_path_id = id;
                    projector.reset();
                }
                projector.measure(g, &truth)
            }
            None => TruthErrors {
                e_d_um: 0.0,
                e_theta_rad: None,
                e_theta_1rot_rad: None,
                ref_um: truth.position_um,
                course_speed_um_s: truth.course_um_s[0].hypot(truth.course_um_s[1]),
            },
        };
        let control_frame = !mode.coils_off() && followed.is_some();
        if control_frame || truth.collision {
            acc.push(FrameSample {
                t_s: truth.t_s,
                e_d_um: err.e_d_um,
                e_theta_rad: err.e_theta_rad,
                e_theta_1rot_rad: err.e_theta_1rot_rad,
                tracking: control_frame && pose.is_some(),
                collision: truth.collision,
                clearance_um: truth.clearance_um,
                position_um: truth.position_um,
                heading_rad: truth.heading_rad,
                saturated: field.saturated,
                course_speed_um_s: err.course_speed_um_s,
                compute_ms,
            });
        }
        record.compute_ms.push(compute_ms);
        record.true_track.push((truth.t_s, truth.position_um));
        if s.keep_log {
            log.push(log_row(
                &truth,
                capture,
                pose.as_ref(),
                &err,
                mode,
                &cmd,
                &field,
                now,
                compute_ms,
            ));
        }
        if mode.is_terminal() {
            break;
        }
    }
    if !machine.mode().is_terminal() {
        let _ = machine.step(&ModeInputs {
            time_up: true,
            ..Default::default()
        });
        record.mode_changes.push((
            rig.time_s(),
            machine.mode(),
            machine.reason().unwrap_or("").into(),
        ));
    }
    if let Some(p) = pending.take() {
        let _ = p.handle.join();
    }
    // Coils off at the end, whatever the reason.
    rig.command_program(&FieldProgram::off(rig.time_s()))?;
    let truth = probe.sample(rig);
    let dist_goal =
        (truth.position_um[0] - s.goal_um[0]).hypot(truth.position_um[1] - s.goal_um[1]);
    let collisions = acc.samples().iter().filter(|x| x.collision).count();
    let arrived = machine.mode() == NavMode::Arrived;
    let reached = arrived && dist_goal <= s.arrive_tolerance_um;
    let failure = if collisions > 0 && !arrived {
        Some(format!(
            "{}: {}; collision in {collisions} frames",
            machine.mode().as_str(),
            machine.reason().unwrap_or("stopped"),
        ))
    } else if collisions > 0 {
        Some(format!("collision in {collisions} frames"))
    } else if !arrived {
        Some(format!(
            "{}: {} ({:.1} µm from the goal)",
            machine.mode().as_str(),
            machine.reason().unwrap_or("stopped"),
            dist_goal
        ))
    } else if !reached {
        Some(format!(
            "stopped {dist_goal:.1} µm from the goal (tolerance {:.1} µm)",
            s.arrive_tolerance_um
        ))
    } else {
        None
    };
    record.map = Some((world.blocked().clone(), world.inflated().clone()));
    record.final_mode = Some(machine.mode());
    record.reason = machine.reason().map(String::from);
    record.stages = stages;
    record.min_time_to_collision_s = min_ttc.is_finite().then_some(min_ttc);
    if machine.mode() == NavMode::SafeStop {
        faults.stop(machine.reason().unwrap_or("stopped"));
    }
    let mut metrics = acc.finish(&s.info, &counts, reached && collisions == 0, failure);
    metrics.reactions = Some(faults.finish(&counts));
    metrics.navigation = Some(record.nav_metrics());
    Ok(NavOutcome {
        metrics,
        log,
        record,
        captures,
    })
}

fn bad_map(e: impl std::fmt::Display) -> NavError {
    NavError::BadInput(format!("world model: {e}"))
}

/// Is `p` clear of the known static obstacles by `required_um` (less 2 µm of shape-estimate
/// jitter)? The inflated grid answers where it can (a free inflated cell is clear: the blocked
/// cells cover every shape); elsewhere the exact distance to the shapes decides, so that a
/// trajectory verified against the shapes is not called blocked by the cells' discretisation.
fn statically_clear(world: &WorldModel, p: Vec2, required_um: f64) -> bool {
    if world.is_free_inflated(p).unwrap_or(false) {
        return true;
    }
    let inside_map = p[0] >= 0.0
        && p[1] >= 0.0
        && p[0] <= world.blocked().width_um()
        && p[1] <= world.blocked().height_um();
    inside_map
        && world
            .obstacles()
            .all(|(_, sh)| sh.signed_distance(p) >= required_um - 2.0)
}

/// The first static blockage of the remaining samples `rem` (see [`statically_clear`]).
fn static_blockage(
    world: &WorldModel,
    rem: &[(f64, Vec2)],
    now_s: f64,
    required_um: f64,
) -> Option<Blockage> {
    rem.iter()
        .enumerate()
        .find(|(_, (_, p))| !statically_clear(world, *p, required_um))
        .map(|(i, &(t, p))| Blockage {
            t_s: t,
            point_um: p,
            time_to_collision_s: (t - now_s).max(0.0),
            cause: BlockCause::Static,
            sample_index: i,
        })
}

/// The first blockage of the remaining samples `rem`: the static obstacles over all of it, the
/// moving obstacles' predictions (with the extra margin) over the prediction horizon. A moving
/// obstacle's blockage counts only within the emergency horizon: further ahead its prediction
/// is too uncertain to replan around (and a global replan does not know moving obstacles).
fn blockage_ahead(
    world: &WorldModel,
    empty: &WorldModel,
    rem: &[(f64, Vec2)],
    moving: &[MovingPrediction],
    now_s: f64,
    s: &NavSettings,
) -> Result<Option<Blockage>, NavError> {
    let nav = &s.nav;
    let stat = static_blockage(world, rem, now_s, s.trajectory.required_clearance_um());
    if moving.is_empty() {
        return Ok(stat);
    }
    let end = rem
        .partition_point(|x| x.0 <= now_s + nav.prediction_horizon_s.min(nav.emergency_horizon_s));
    let mov = first_blockage(
        empty,
        &rem[..end],
        moving,
        nav.inflation_radius_um + nav.moving_margin_um,
        now_s,
    )
    .map_err(bad_map)?;
    Ok(match (stat, mov) {
        (Some(a), Some(b)) => Some(if b.t_s < a.t_s { b } else { a }),
        (a, b) => a.or(b),
    })
}

fn reference_points(r: &ReferencePath) -> Vec<Vec2> {
    r.points().to_vec()
}

/// Starts a global replan on a snapshot of the world model (JPS + corridors + QP from the
/// moving state `start`).
fn spawn_replan(
    world: &WorldModel,
    start: State,
    goal_um: Vec2,
    settings: TrajectorySettings,
    adopt_at_frame: u64,
    now_s: f64,
    initial: bool,
) -> PendingReplan {
    let snapshot = world.clone();
    let (tx, rx) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        let t = Instant::now();
        let shapes: Vec<Shape> = snapshot.shapes();
        // From the moving state; where its velocity and acceleration leave the QP no feasible
        // trajectory, from rest at the same point (the follower re-projects onto whatever it
        // is given, so continuity of the command does not depend on it).
        let r = TrajectoryPlanner::new(snapshot.blocked(), &shapes, settings).and_then(|p| {
            p.plan_on(snapshot.inflated(), start, goal_um).or_else(|e| {
                if start.speed() > 0.0 || start.accel() > 0.0 {
                    p.plan_on(snapshot.inflated(), State::rest(start.p), goal_um)
                } else {
                    Err(e)
                }
            })
        });
        let r = r.map_err(|e| e.to_string());
        let _ = tx.send((r, t.elapsed().as_secs_f64() * 1e3));
    });
    PendingReplan {
        adopt_at_frame,
        rx,
        handle,
        started_at_s: now_s,
        initial,
    }
}

/// The local path around the blockage: IAPF (or plain APF) from the robot to the first free
/// point of the global path beyond the blocked stretch.
#[allow(clippy::too_many_arguments)]
fn plan_local(
    plan: &GlobalPlan,
    s_now_um: f64,
    blocked_index: usize,
    here: Vec2,
    now_s: f64,
    world: &WorldModel,
    moving: &[MovingPrediction],
    s: &NavSettings,
) -> Result<LocalPath, NavError> {
    let nav = &s.nav;
    let start_i = plan.index_at(s_now_um);
    let bi = (start_i + blocked_index).min(plan.samples.len() - 1);
    let required = s.trajectory.required_clearance_um();
    let free =
        |p: Vec2| statically_clear(world, p, required) && moving_clear(p, moving, now_s, nav);
    // Skip the blocked stretch, then the margin.
    let mut j = bi;
    while j + 1 < plan.samples.len() && !free(plan.samples[j].1) {
        j += 1;
    }
    let target_s = (plan.arclen_um[j] + nav.local_target_beyond_um).min(plan.length_um());
    let (target_s, target) = plan
        .point_beyond(target_s, 0.0, free)
        .unwrap_or((plan.length_um(), plan.goal_um()));
    let (outcome, reference, geometry) = local_rollout(here, now_s, target, world, moving, s)?;
    Ok(LocalPath {
        progress: PathProgress::new(reference),
        geometry,
        target_um: target,
        target_s_um: target_s,
        outcome,
        blocked_since_s: None,
        planned_at_s: now_s,
        began_s: now_s,
    })
}

/// The IAPF (or plain APF) rollout from `here` to `target` (eqs. 9–14). Distances are taken
/// from the robot's body: the query reports the distance to the nearest map cell less half
/// the body length, and moving obstacles are inflated by `replanner.moving_inflation_um`;
/// where the robot is already closer than that (a moving obstacle came near), the offsets
/// shrink to what it has, so that the repulsion pushes it out instead of the rollout
/// refusing to start.
fn local_rollout(
    here: Vec2,
    now_s: f64,
    target: Vec2,
    world: &WorldModel,
    moving: &[MovingPrediction],
    s: &NavSettings,
) -> Result<(LocalOutcome, ReferencePath, PathGeometry), NavError> {
    let d_here = world
        .nearest_obstacle(here)
        .ok()
        .flatten()
        .map_or(f64::INFINITY, |x| x.0);
    // The offset is the clearance the global plan keeps (the inflation radius less its
    // tolerance, ≥ half the body length): a local path that only cleared the body would leave
    // no room for the robot's tracking error. Where the robot already stands closer, the
    // offset starts at what it has and grows back by 1 µm per µm of path from the start.
    let body = s
        .robot_half_length_um
        .max(s.trajectory.required_clearance_um());
    let half_here = body.min((d_here - 2.0).max(0.0));
    let query = |p: Vec2| -> Option<Nearest> {
        let from_start = (p[0] - here[0]).hypot(p[1] - here[1]);
        let half = body.min(half_here + from_start);
        world
            .nearest_obstacle(p)
            .ok()
            .flatten()
            .map(|(d, away)| Nearest {
                distance_um: d - half,
                away,
            })
    };
    let movers: Vec<MovingObstacle> = moving.iter().map(|m| moving_obstacle(m, now_s)).collect();
    let mut params = s.replanner;
    for m in &movers {
        let d = (here[0] - m.center_um[0]).hypot(here[1] - m.center_um[1]) - m.radius_um;
        params.moving_inflation_um = params.moving_inflation_um.min((d - 2.0).max(0.0));
    }
    let dist = (target[0] - here[0]).hypot(target[1] - here[1]);
    let horizon = params.horizon_s.max(4.0 * dist / params.speed_um_s + 20.0);
    let lp = iapf::rollout(
        &params,
        params.kind,
        here,
        [0.0, 0.0],
        now_s,
        target,
        &query,
        &movers,
        horizon,
    )
    .map_err(|e| NavError::BadInput(e.to_string()))?;
    // The rollout's points, at least LOCAL_PATH_SPACING_UM apart: where the virtual point
    // stalls (a local minimum before the rotating force frees it) it jitters back and forth
    // by fractions of a micrometre, which as a path would reverse direction at every point.
    let mut pts: Vec<Vec2> = Vec::with_capacity(lp.path.len());
    for &(p, _) in &lp.path {
        let far = pts
            .last()
            .is_none_or(|q: &Vec2| (p[0] - q[0]).hypot(p[1] - q[1]) >= LOCAL_PATH_SPACING_UM);
        if far {
            pts.push(p);
        }
    }
    if pts.len() > 1
        && let (Some(&(end, _)), Some(last)) = (lp.path.last(), pts.last_mut())
    {
        *last = end;
    }
    let n = pts.len();
    if n < 2 || (pts[0][0] - pts[n - 1][0]).hypot(pts[0][1] - pts[n - 1][1]) < 1e-3 {
        // No motion: a stub path to hold on (the follower stops at its end).
        pts = vec![here, [here[0] + 1e-2, here[1]]];
    }
    let reference = ReferencePath::polyline(&pts).map_err(|e| NavError::BadInput(e.to_string()))?;
    let geometry = PathGeometry::new(reference.points().to_vec())
        .ok_or_else(|| NavError::BadInput("local path: degenerate".into()))?;
    Ok((lp.outcome, reference, geometry))
}

fn moving_obstacle(m: &MovingPrediction, now_s: f64) -> MovingObstacle {
    let (c, r) = circle_of(&m.shape);
    let dt = now_s - m.t0_s;
    MovingObstacle {
        center_um: [
            c[0] + m.velocity_um_s[0] * dt,
            c[1] + m.velocity_um_s[1] * dt,
        ],
        radius_um: r,
        velocity_um_s: m.velocity_um_s,
    }
}

/// The circle that encloses a shape (centre, radius), µm.
fn circle_of(shape: &Shape) -> (Vec2, f64) {
    let b = shape.bbox();
    let c = [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])];
    (c, 0.5 * (b[2] - b[0]).hypot(b[3] - b[1]))
}

fn moving_clear(p: Vec2, moving: &[MovingPrediction], now_s: f64, nav: &NavigationSpec) -> bool {
    moving.iter().all(|m| {
        let o = moving_obstacle(m, now_s);
        let d = (p[0] - o.center_um[0]).hypot(p[1] - o.center_um[1]);
        d > o.radius_um + nav.inflation_radius_um + nav.moving_margin_um
    })
}

/// The emergency's state this frame.
fn local_status(
    lp: &mut LocalPath,
    here: Vec2,
    now_s: f64,
    world: &WorldModel,
    nav: &NavigationSpec,
    required_um: f64,
    follower_at_end: bool,
) -> LocalStatus {
    let end = *lp.geometry.points().last().unwrap();
    let d_end = (here[0] - end[0]).hypot(here[1] - end[1]);
    let target_free = statically_clear(world, lp.target_um, required_um);
    if !target_free {
        let since = *lp.blocked_since_s.get_or_insert(now_s);
        if now_s - since >= nav.local_target_blocked_s {
            return LocalStatus::TargetBlocked;
        }
    } else {
        lp.blocked_since_s = None;
    }
    let at_end = d_end <= nav.local_end_tolerance_um || follower_at_end;
    match (&lp.outcome, at_end) {
        (LocalOutcome::Reached, true) => return LocalStatus::PastObstacle,
        (LocalOutcome::Collision { at_um }, _) if now_s - lp.began_s >= LOCAL_GIVE_UP_S => {
            return LocalStatus::Stuck(format!(
                "no clearance for a local path for {LOCAL_GIVE_UP_S} s (last at [{:.1}, {:.1}] µm)",
                at_um[0], at_um[1]
            ));
        }
        (LocalOutcome::Collision { .. }, _) => {}
        (LocalOutcome::Stuck { at_um, reason }, true) => {
            return LocalStatus::Stuck(format!(
                "stuck at [{:.1}, {:.1}] µm ({reason:?})",
                at_um[0], at_um[1]
            ));
        }
        (LocalOutcome::Oscillating { at_um }, true) => {
            return LocalStatus::Stuck(format!(
                "oscillating at [{:.1}, {:.1}] µm",
                at_um[0], at_um[1]
            ));
        }
        (LocalOutcome::Horizon, true) => {
            return LocalStatus::Stuck("the local path ended before its target".into());
        }
        _ => {}
    }
    LocalStatus::Following
}
