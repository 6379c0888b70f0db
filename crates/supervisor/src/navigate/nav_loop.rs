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
//!
//! The frame's steps shared with the follow loop (frame, perception, watchdog, actuation,
//! metrics) are [`LoopCore`]'s; the navigation's own are the methods of `NavLoop`, one per
//! numbered step of [`run_navigation`].

use super::blockage::blockage_ahead;
use super::global_plan::GlobalPlan;
use super::local_path::{LocalPath, local_rollout, local_status, plan_local};
use super::mode::{
    Actions, BlockAhead, LocalStatus, ModeInputs, ModeMachine, NavMode, ReplanStatus,
};
use super::record::{NavRecord, PlanRecord, StageTimes, TrackEvent, TrackEventKind};
use super::replan::{PendingReplan, spawn_replan};
use super::report::NavReport;
use crate::capture_log::CaptureLog;
use crate::followed_path::FollowedPath;
use crate::frame_steps::{FieldStep, TruthErrors, TruthProjector, control_position};
use crate::log::LogRow;
use crate::loop_core::{FrameStart, LoopCore, LoopSettings};
use crate::metrics::Metrics;
use crate::rig::{Rig, TruthProbe, TruthSample};
use helinav_actuation::FieldProgram;
use helinav_actuation::system::CoilSystem;
use helinav_control::{Command, Observation, PathFollower, ReferencePath};
use helinav_core::{PlantError, Shape, Vec2};
use helinav_planning::iapf::{IapfParams, LocalOutcome};
use helinav_planning::world_model::{MovingPrediction, WorldConfig, WorldModel};
use helinav_scenario::NavigationSpec;
use helinav_trajectory::{State, TrajectorySettings};
use helinav_vision::{RobotEstimate, TrackEvents, TrackResult, TrackStatus, Tracker};
use std::collections::BTreeSet;
use std::time::{Duration, Instant};

/// A static obstacle's map entry is replaced when its shape estimate has moved by more than
/// this, µm (sub-pixel jitter of the estimate leaves the map alone).
const SHAPE_UPDATE_UM: f64 = 2.0;

/// While moving obstacles are near, or the last local path found no clearance, the local path
/// is planned again this often from the robot's pose, s.
const LOCAL_REPLAN_S: f64 = 0.5;

/// How far two shape estimates differ: the largest change of a bounding-box side, µm.
fn shape_moved_um(a: &Shape, b: &Shape) -> f64 {
    let (x, y) = (a.bbox(), b.bbox());
    (0..4).map(|k| (x[k] - y[k]).abs()).fold(0.0, f64::max)
}

/// The loop's settings.
#[derive(Debug, Clone)]
pub struct NavSettings {
    /// What every loop needs (frame period, watchdog, field, coils, metrics' header).
    pub core: LoopSettings,
    /// Workspace size, µm.
    pub workspace_um: Vec2,
    /// The goal, µm.
    pub goal_um: Vec2,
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

/// The error of a world-model update.
pub(super) fn bad_map(e: impl std::fmt::Display) -> NavError {
    NavError::BadInput(format!("world model: {e}"))
}

/// The blockage found ahead this frame: what the mode machine is told, the index of the
/// first blocked sample among the remaining ones, and the arc length the robot is at, µm.
type Ahead = (BlockAhead, usize, f64);

/// The global plan (or the path that rejoins it) as followed, or why it could not be.
fn followed_global(
    reference: ReferencePath,
    offset_um: f64,
    what: &str,
) -> Result<FollowedPath, NavError> {
    FollowedPath::new(reference, offset_um)
        .ok_or_else(|| NavError::BadInput(format!("{what}: degenerate path")))
}

/// What one frame established before its decisions.
struct Perceived {
    track: TrackResult,
    pose: Option<RobotEstimate>,
    /// A binned scan frame: it measures the obstacles, not the robot.
    scan: bool,
    /// The position to act on, µm.
    here: Vec2,
    watchdog: bool,
}

/// The navigation loop's state across frames.
struct NavLoop<'a> {
    s: &'a NavSettings,
    core: LoopCore,
    world: WorldModel,
    machine: ModeMachine,
    record: NavRecord,
    stages: StageTimes,
    scans: u32,
    est: Option<Vec2>,
    plan: Option<GlobalPlan>,
    global: Option<FollowedPath>,
    local: Option<LocalPath>,
    pending: Option<PendingReplan>,
    moving: Vec<MovingPrediction>,
    in_map: BTreeSet<u32>,
    rejoin_frames: u32,
    projector: TruthProjector,
    metric_path_id: u64,
    /// Bumped whenever the global or the local path is replaced (the metrics re-project).
    path_version: u64,
    min_ttc: f64,
    /// Bumped whenever the map changes (for the rig's report).
    map_version: u64,
    fault_stop: Option<String>,
}

/// Runs the navigation loop on `rig` until the goal, a safe stop, a failure or the duration.
pub fn run_navigation<R: Rig + ?Sized>(
    rig: &mut R,
    probe: &mut dyn TruthProbe<R>,
    tracker: &mut Tracker,
    controller: &mut dyn PathFollower,
    coils: &CoilSystem,
    s: &NavSettings,
) -> Result<NavOutcome, NavError> {
    let world = NavLoop::world_model(s)?;
    let core = LoopCore::start(rig, probe, coils, &s.core)?;
    let mut nl = NavLoop::new(s, core, world);
    for frame_no in 0..s.core.max_frames() {
        // 1. The frame; the coils as the rig measured them.
        let (start, coil_stop) = nl.core.next_frame(rig)?;
        if let Some(r) = coil_stop {
            nl.fault_stop.get_or_insert(r);
        }
        // 2. Perceive, and update the map.
        let (track, pose) = nl.core.perceive(tracker, &start.frame);
        if track.full_frame {
            nl.scans += 1;
        }
        let t_perceive = start.compute_start.elapsed();
        nl.update_map(tracker, &track.obstacle_events, start.now_s)?;
        let t_map = start.compute_start.elapsed();
        // 3. Watchdog, pose and the faults to stop for.
        let seen = nl.pose_and_faults(controller, track, pose, &start);
        // 4. Check the plan ahead.
        let ahead = nl.check_ahead(start.now_s)?;
        let t_check = start.compute_start.elapsed();
        // 5. The replan beside the loop.
        let (replan, arrived_plan) = nl.poll_replan(frame_no, start.now_s);
        // 6. The local path (emergency).
        let local = nl.refresh_local(controller, seen.here, start.now_s)?;
        // 7. The mode, and its actions.
        let before = nl.machine.mode();
        let (mode, act) = nl.choose_mode(controller, &seen, ahead, local, replan, start.now_s);
        nl.act(
            &act,
            mode,
            before,
            arrived_plan,
            ahead,
            &seen,
            &start,
            frame_no,
        )?;
        let t_mode = start.compute_start.elapsed();
        // 8. Control.
        let cmd = nl.control(controller, mode, &seen, start.dt_s);
        nl.core.last_cmd = cmd;
        let t_control = start.compute_start.elapsed();
        // 9. Actuate, ask for the coming frames, and report.
        let off = mode.coils_off();
        let field = nl
            .core
            .actuate(rig, tracker, off, &cmd, seen.here, start.now_s)?;
        rig.report(&nl.report(&start, seen.pose.as_ref(), mode, &field));
        let t_end = start.compute_start.elapsed();
        let compute_ms = t_end.as_secs_f64() * 1e3;
        nl.stages.push(stage_ms([
            t_perceive, t_map, t_check, t_mode, t_control, t_end,
        ]));
        // 10. Metrics from the truth, against the path being followed.
        let truth = probe.sample(rig);
        nl.measure(&start, &truth, &seen, mode, &cmd, &field, compute_ms);
        if mode.is_terminal() {
            break;
        }
    }
    nl.finish(rig, probe)
}

/// The path the follower follows: the local path in an emergency, the global plan otherwise.
fn followed_path<'p>(
    emergency: bool,
    local: Option<&'p LocalPath>,
    global: Option<&'p FollowedPath>,
) -> Option<&'p FollowedPath> {
    if emergency {
        local.map(|l| &l.path)
    } else {
        global
    }
}

/// The six stage times of a frame, ms, from the elapsed times at the end of each stage.
fn stage_ms(ends: [Duration; 6]) -> [f64; 6] {
    let mut row = [0.0; 6];
    let mut from = Duration::ZERO;
    for (k, end) in ends.iter().enumerate() {
        row[k] = (*end - from).as_secs_f64() * 1e3;
        from = *end;
    }
    row
}

impl<'a> NavLoop<'a> {
    /// The world model of the workspace (the map, its inflation, the obstacle index).
    fn world_model(s: &NavSettings) -> Result<WorldModel, NavError> {
        let nav = &s.nav;
        WorldModel::new(WorldConfig {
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
        .map_err(|e| NavError::BadInput(format!("navigation: {e}")))
    }

    fn new(s: &'a NavSettings, core: LoopCore, world: WorldModel) -> Self {
        NavLoop {
            s,
            core,
            world,
            machine: ModeMachine::new(),
            record: NavRecord::default(),
            stages: StageTimes::default(),
            scans: 0,
            est: None,
            plan: None,
            global: None,
            local: None,
            pending: None,
            moving: Vec::new(),
            in_map: BTreeSet::new(),
            rejoin_frames: 0,
            projector: TruthProjector::default(),
            metric_path_id: u64::MAX,
            path_version: 0,
            min_ttc: f64::INFINITY,
            map_version: 0,
            fault_stop: None,
        }
    }

    /// Step 2: confirmed static tracks are cells of the map, moving ones are predictions,
    /// dropped ones leave.
    fn update_map(
        &mut self,
        tracker: &Tracker,
        events: &TrackEvents,
        now: f64,
    ) -> Result<(), NavError> {
        for ev in &events.dropped {
            if self.in_map.remove(ev) {
                self.world.remove_obstacle(*ev).map_err(bad_map)?;
                self.map_version += 1;
            }
            self.record.track_events.push(TrackEvent {
                t_s: now,
                id: *ev,
                kind: TrackEventKind::Dropped,
                shape: None,
                moving: false,
            });
        }
        self.moving.clear();
        let tracks = tracker.obstacle_tracker();
        for trk in tracks.confirmed() {
            if trk.moving {
                if self.in_map.remove(&trk.id) {
                    self.world.remove_obstacle(trk.id).map_err(bad_map)?;
                    self.map_version += 1;
                }
                self.moving.push(MovingPrediction {
                    id: trk.id,
                    shape: trk.shape.clone(),
                    velocity_um_s: trk.velocity_um_s,
                    t0_s: trk.shape_t_s,
                });
            } else if !self.in_map.contains(&trk.id) {
                self.world
                    .add_obstacle(trk.id, &trk.shape)
                    .map_err(bad_map)?;
                self.in_map.insert(trk.id);
                self.map_version += 1;
            } else if events.updated.contains(&trk.id)
                && self
                    .world
                    .shape(trk.id)
                    .is_some_and(|old| shape_moved_um(old, &trk.shape) > SHAPE_UPDATE_UM)
            {
                self.world
                    .replace_obstacle(trk.id, &trk.shape)
                    .map_err(bad_map)?;
                self.map_version += 1;
            }
        }
        for id in &events.confirmed {
            if let Some(trk) = tracks.tracks().iter().find(|k| k.id == *id) {
                self.record.track_events.push(TrackEvent {
                    t_s: now,
                    id: *id,
                    kind: TrackEventKind::Confirmed,
                    shape: Some(trk.shape.clone()),
                    moving: trk.moving,
                });
            }
        }
        Ok(())
    }

    /// Step 3: the watchdog, the pose estimate and where to act, and the faults the supervisor
    /// must stop for: the camera gone beyond the watchdog, an obstacle over the robot.
    fn pose_and_faults(
        &mut self,
        controller: &dyn PathFollower,
        track: TrackResult,
        pose: Option<RobotEstimate>,
        start: &FrameStart,
    ) -> Perceived {
        // A binned scan frame measures the obstacles, not the robot: the controller coasts one
        // frame on its prediction, but the mode does not change for it.
        let scan = matches!(track.status, TrackStatus::Scan);
        let (watchdog, camera_stop) =
            self.core
                .watchdog(pose.is_some(), pose.is_some() || scan, start.t_s);
        if let Some(p) = pose {
            self.est = Some(p.position_um);
        }
        let here = control_position(controller, self.est, self.s.core.dish_centre_um);
        if let Some(r) = camera_stop {
            self.fault_stop.get_or_insert(r);
        }
        if self.est.is_some()
            && let Some((id, _)) = self
                .world
                .obstacles()
                .find(|(_, sh)| sh.signed_distance(here) < 0.0)
        {
            self.fault_stop.get_or_insert(format!(
                "an obstacle (track {id}) lies over the robot at [{:.1}, {:.1}] µm",
                here[0], here[1]
            ));
        }
        Perceived {
            track,
            pose,
            scan,
            here,
            watchdog,
        }
    }

    /// Step 4: the first blockage of the global plan ahead of the robot.
    fn check_ahead(&mut self, now: f64) -> Result<Option<Ahead>, NavError> {
        let (Some(p), Some(g)) = (self.plan.as_ref(), self.global.as_ref()) else {
            return Ok(None);
        };
        let s_now = g.s_on_plan_um();
        let rem = p.remaining_from(s_now, now);
        let Some(b) = blockage_ahead(&self.world, &rem, &self.moving, now, self.s)? else {
            return Ok(None);
        };
        self.min_ttc = self.min_ttc.min(b.time_to_collision_s);
        Ok(Some((
            BlockAhead {
                time_to_collision_s: b.time_to_collision_s,
                within_horizon: b.time_to_collision_s <= self.s.nav.emergency_horizon_s,
            },
            b.sample_index,
            s_now,
        )))
    }

    /// Step 5: a replan due this frame is taken from its thread and checked against the world
    /// now; returns its status and the plan to adopt (with when it was started, s).
    fn poll_replan(
        &mut self,
        frame_no: u64,
        now: f64,
    ) -> (ReplanStatus, Option<(GlobalPlan, f64)>) {
        let due = self
            .pending
            .as_ref()
            .is_some_and(|p| frame_no >= p.adopt_at_frame);
        if !due {
            let status = if self.pending.is_some() {
                ReplanStatus::Pending
            } else {
                ReplanStatus::Idle
            };
            return (status, None);
        }
        let p = self.pending.take().unwrap();
        let waited = Instant::now();
        let got = p.rx.recv();
        let _ = p.handle.join();
        if waited.elapsed().as_secs_f64() > 1e-3 {
            self.record.replan_overruns += 1;
        }
        match got {
            Ok((Ok(tj), ms)) => {
                self.record.replan_ms.push(ms);
                // Still valid from the robot's state now?
                let gp = GlobalPlan::new(tj, now);
                let rem = gp.remaining_from(0.0, now);
                let required = self.s.trajectory.required_clearance_um();
                let still = self.world.first_static_blockage(&rem, now, required);
                if still.is_some_and(|b| b.time_to_collision_s <= self.s.nav.emergency_horizon_s)
                    && !p.initial
                {
                    (
                        ReplanStatus::Failed("the world changed while planning".into()),
                        None,
                    )
                } else {
                    (ReplanStatus::Arrived, Some((gp, p.started_at_s)))
                }
            }
            Ok((Err(e), ms)) => {
                self.record.replan_ms.push(ms);
                (ReplanStatus::Failed(e), None)
            }
            Err(_) => (ReplanStatus::Failed("planner thread died".into()), None),
        }
    }

    /// Step 6: the local path, planned again from the pose while moving obstacles are near or
    /// while it found no clearance; then its status (emergency).
    fn refresh_local(
        &mut self,
        controller: &dyn PathFollower,
        here: Vec2,
        now: f64,
    ) -> Result<LocalStatus, NavError> {
        if self.machine.underlying() == NavMode::Emergency
            && let Some(lp) = self.local.as_mut()
            && (!self.moving.is_empty() || matches!(lp.outcome, LocalOutcome::Collision { .. }))
            && now - lp.planned_at_s >= LOCAL_REPLAN_S
        {
            let (outcome, path) =
                local_rollout(here, now, lp.target_um, &self.world, &self.moving, self.s)?;
            lp.outcome = outcome;
            lp.path = path;
            lp.planned_at_s = now;
            self.path_version += 1;
            self.record
                .local_paths
                .push((now, lp.path.points().to_vec(), lp.outcome));
        }
        Ok(match self.local.as_mut() {
            Some(lp) => local_status(
                lp,
                here,
                now,
                &self.world,
                &self.s.nav,
                self.s.trajectory.required_clearance_um(),
                controller.info().at_end,
            ),
            None => LocalStatus::Following,
        })
    }

    /// Step 7: what the frame established, through the mode machine; a mode change is
    /// recorded with its reason.
    fn choose_mode(
        &mut self,
        controller: &dyn PathFollower,
        seen: &Perceived,
        ahead: Option<Ahead>,
        local: LocalStatus,
        replan: ReplanStatus,
        now: f64,
    ) -> (NavMode, Actions) {
        let s = self.s;
        let at_goal = match (self.machine.underlying(), self.plan.as_ref(), self.est) {
            (m, Some(_), Some(p)) if !m.coils_off() => {
                let d = (p[0] - s.goal_um[0]).hypot(p[1] - s.goal_um[1]);
                d <= 0.5 * s.core.arrive_tolerance_um
                    || (controller.info().at_end
                        && m.follows_global()
                        && d <= s.core.arrive_tolerance_um)
            }
            _ => false,
        };
        let e_est = controller.info().cross_track_um.abs();
        if self.machine.underlying() == NavMode::Rejoin && e_est < s.nav.rejoin_band_um {
            self.rejoin_frames += 1;
        } else {
            self.rejoin_frames = 0;
        }
        let inputs = ModeInputs {
            pose: seen.pose.is_some() || seen.scan,
            watchdog: seen.watchdog,
            map_ready: self.scans >= s.nav.survey_scans && self.est.is_some(),
            blockage: ahead.map(|b| b.0),
            local,
            replan,
            at_goal,
            rejoined: self.rejoin_frames >= 10,
            time_up: false,
            fault_stop: self.fault_stop.clone(),
        };
        let (mode, why, act) = self.machine.step(&inputs);
        if let Some(w) = why {
            self.record.mode_changes.push((now, mode, w));
        }
        (mode, act)
    }

    /// Step 7's actions: adopt an arrived plan, start a replan, enter an emergency, rejoin.
    #[allow(clippy::too_many_arguments)]
    fn act(
        &mut self,
        act: &Actions,
        mode: NavMode,
        before: NavMode,
        arrived_plan: Option<(GlobalPlan, f64)>,
        ahead: Option<Ahead>,
        seen: &Perceived,
        start: &FrameStart,
        frame_no: u64,
    ) -> Result<(), NavError> {
        let (here, now) = (seen.here, start.now_s);
        if act.adopt_plan
            && let Some((gp, started)) = arrived_plan
        {
            self.adopt(gp, started, before, now)?;
        }
        if act.start_replan && self.pending.is_none() {
            self.start_replan(mode, here, now, frame_no);
        }
        if act.enter_emergency {
            self.core.counts.emergencies += 1;
            let p = self.plan.as_ref().unwrap();
            let (_, idx, s_now) = ahead.unwrap();
            let lp = plan_local(p, s_now, idx, here, now, &self.world, &self.moving, self.s)?;
            self.path_version += 1;
            self.record
                .local_paths
                .push((now, lp.path.points().to_vec(), lp.outcome));
            self.local = Some(lp);
        }
        if mode == NavMode::Rejoin && before != NavMode::Rejoin {
            self.rejoin(here)?;
        }
        Ok(())
    }

    /// Follows the plan `gp` (started at `started` s) from now on.
    fn adopt(
        &mut self,
        gp: GlobalPlan,
        started: f64,
        before: NavMode,
        now: f64,
    ) -> Result<(), NavError> {
        let reference = gp
            .reference()
            .map_err(|e| NavError::BadInput(e.to_string()))?;
        let followed = followed_global(reference, 0.0, "plan")?;
        self.record.plans.push(PlanRecord::new(&gp, started, now));
        self.global = Some(followed);
        self.path_version += 1;
        self.plan = Some(gp);
        self.local = None;
        if before != NavMode::Plan {
            self.core.counts.replans += 1;
        }
        Ok(())
    }

    /// Starts a global replan from the robot's moving state (from rest for the first plan).
    fn start_replan(&mut self, mode: NavMode, here: Vec2, now: f64, frame_no: u64) {
        let start = match (self.plan.as_ref(), self.global.as_ref()) {
            (Some(p), Some(g)) if mode != NavMode::Plan => {
                let mut st = p.state_at(g.s_on_plan_um());
                st.p = here;
                st
            }
            _ => State::rest(here),
        };
        self.pending = Some(spawn_replan(
            &self.world,
            start,
            self.s.goal_um,
            self.s.trajectory.clone(),
            frame_no + self.s.nav.replan_latency_frames as u64,
            now,
            mode == NavMode::Plan,
        ));
    }

    /// Back onto the global plan from the local target on.
    fn rejoin(&mut self, here: Vec2) -> Result<(), NavError> {
        let (Some(p), Some(lp)) = (self.plan.as_ref(), self.local.take()) else {
            return Ok(());
        };
        let i = p.index_at(lp.target_s_um);
        let pts: Vec<Vec2> = std::iter::once(here)
            .chain(p.samples[i..].iter().map(|x| x.1))
            .collect();
        if let Ok(reference) = ReferencePath::polyline(&pts) {
            let off = p.arclen_um[i] - (pts[1][0] - here[0]).hypot(pts[1][1] - here[1]);
            self.global = Some(followed_global(reference, off, "rejoin")?);
            self.path_version += 1;
        }
        Ok(())
    }

    /// Step 8: the command, on the local path in an emergency and on the global plan otherwise;
    /// a local path without clearance holds the robot where it is (f = 0) until the next local
    /// plan finds one.
    fn control(
        &mut self,
        controller: &mut dyn PathFollower,
        mode: NavMode,
        seen: &Perceived,
        dt: f64,
    ) -> Command {
        let s = self.s;
        let last_heading = self.core.last_cmd.heading_rad;
        let v_want = match (
            self.machine.underlying(),
            self.plan.as_ref(),
            self.global.as_ref(),
        ) {
            (NavMode::Emergency, _, _) | (_, None, _) | (_, _, None) => s.cruise_um_s,
            (_, Some(pl), Some(g)) => pl.speed_at(g.s_on_plan_um(), s.cruise_um_s),
        };
        let hold = self.machine.underlying() == NavMode::Emergency
            && self
                .local
                .as_ref()
                .is_some_and(|l| matches!(l.outcome, LocalOutcome::Collision { .. }));
        if mode.coils_off() || hold {
            return Command::stop(last_heading);
        }
        let emergency = self.machine.underlying() == NavMode::Emergency;
        let progress = if emergency {
            self.local.as_mut().map(|l| &mut l.path)
        } else {
            self.global.as_mut()
        }
        .map(|f| &mut f.progress);
        match (progress, seen.pose) {
            (Some(prog), Some(p)) => {
                controller.set_speed_um_s(v_want);
                let obs = Observation {
                    t_s: seen.track.t_s,
                    position_um: p.position_um,
                    heading_rad: p.heading_resolved.then_some(p.heading_rad),
                };
                controller.step(prog, &obs, dt)
            }
            (Some(prog), None) => controller.coast(prog, dt),
            (None, _) => Command::stop(last_heading),
        }
    }

    /// The path being followed now (see [`followed_path`]).
    fn followed(&self) -> Option<&FollowedPath> {
        followed_path(
            self.machine.underlying() == NavMode::Emergency,
            self.local.as_ref(),
            self.global.as_ref(),
        )
    }

    /// Step 9's report: the loop's state after the frame's command, for a rig that publishes
    /// it.
    fn report<'r>(
        &'r self,
        start: &FrameStart,
        pose: Option<&'r RobotEstimate>,
        mode: NavMode,
        field: &'r FieldStep,
    ) -> NavReport<'r> {
        NavReport {
            t_s: start.now_s,
            frame_t_s: start.t_s,
            pose,
            mode,
            reason: self.machine.reason(),
            path_um: self.followed().map(|g| g.points()),
            path_version: self.path_version,
            map: self.world.blocked(),
            map_version: self.map_version,
            program: &field.program,
            saturated: field.saturated,
        }
    }

    /// Step 10: the truth's errors against the path being followed, into the metrics (frames
    /// under control, and every collision) and the log.
    #[allow(clippy::too_many_arguments)]
    fn measure(
        &mut self,
        start: &FrameStart,
        truth: &TruthSample,
        seen: &Perceived,
        mode: NavMode,
        cmd: &Command,
        field: &FieldStep,
        compute_ms: f64,
    ) {
        let emergency = self.machine.underlying() == NavMode::Emergency;
        // The followed path, borrowed from its fields beside the projector.
        let followed = followed_path(emergency, self.local.as_ref(), self.global.as_ref());
        let err = match followed.map(|f| &f.geometry) {
            Some(g) => {
                let id = self.path_version * 2 + u64::from(emergency);
                if id != self.metric_path_id {
                    self.metric_path_id = id;
                    self.projector.reset();
                }
                self.projector.measure(g, truth)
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
        self.core.record(
            start,
            truth,
            &err,
            control_frame || truth.collision,
            control_frame && seen.pose.is_some(),
            seen.pose.as_ref(),
            mode,
            cmd,
            field,
            compute_ms,
        );
        self.record.compute_ms.push(compute_ms);
        self.record.true_track.push((truth.t_s, truth.position_um));
    }

    /// The end of the run: time up when still going, the coils off whatever the reason, the
    /// outcome judged against the goal.
    fn finish<R: Rig + ?Sized>(
        mut self,
        rig: &mut R,
        probe: &mut dyn TruthProbe<R>,
    ) -> Result<NavOutcome, NavError> {
        let s = self.s;
        if !self.machine.mode().is_terminal() {
            let _ = self.machine.step(&ModeInputs {
                time_up: true,
                ..Default::default()
            });
            self.record.mode_changes.push((
                rig.time_s(),
                self.machine.mode(),
                self.machine.reason().unwrap_or("").into(),
            ));
        }
        if let Some(p) = self.pending.take() {
            let _ = p.handle.join();
        }
        // Coils off at the end, whatever the reason.
        rig.command_program(&FieldProgram::off(rig.time_s()))?;
        let truth = probe.sample(rig);
        let dist_goal =
            (truth.position_um[0] - s.goal_um[0]).hypot(truth.position_um[1] - s.goal_um[1]);
        let collisions = self.core.collision_frames();
        let arrived = self.machine.mode() == NavMode::Arrived;
        let reached = arrived && dist_goal <= s.core.arrive_tolerance_um;
        let failure = self.failure(collisions, arrived, reached, dist_goal);
        let mut record = std::mem::take(&mut self.record);
        record.map = Some((self.world.blocked().clone(), self.world.inflated().clone()));
        record.final_mode = Some(self.machine.mode());
        record.reason = self.machine.reason().map(String::from);
        record.stages = std::mem::take(&mut self.stages);
        record.min_time_to_collision_s = self.min_ttc.is_finite().then_some(self.min_ttc);
        if self.machine.mode() == NavMode::SafeStop {
            self.core
                .faults
                .stop(self.machine.reason().unwrap_or("stopped"));
        }
        let (mut metrics, log, captures) =
            self.core
                .finish(&s.core.info, reached && collisions == 0, failure);
        metrics.navigation = Some(record.nav_metrics());
        Ok(NavOutcome {
            metrics,
            log,
            record,
            captures,
        })
    }

    /// Why the run failed (`None`: it did not).
    fn failure(
        &self,
        collisions: usize,
        arrived: bool,
        reached: bool,
        dist_goal: f64,
    ) -> Option<String> {
        let mode = self.machine.mode().as_str();
        let reason = self.machine.reason().unwrap_or("stopped");
        if collisions > 0 && !arrived {
            Some(format!(
                "{mode}: {reason}; collision in {collisions} frames"
            ))
        } else if collisions > 0 {
            Some(format!("collision in {collisions} frames"))
        } else if !arrived {
            Some(format!(
                "{mode}: {reason} ({dist_goal:.1} µm from the goal)"
            ))
        } else if !reached {
            Some(format!(
                "stopped {dist_goal:.1} µm from the goal (tolerance {:.1} µm)",
                self.s.core.arrive_tolerance_um
            ))
        } else {
            None
        }
    }
}
