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
//! Global replans run on a worker thread on a snapshot of the world model; the loop keeps
//! following the old plan (or holds, or backs away) until the result is adopted. On a
//! lockstep rig ([`Rig::lockstep`]: the twin, whose clock only moves when the loop commands it)
//! the result is adopted exactly `navigation.replan_latency_frames` frames after the start, so
//! that a run stays bit-for-bit repeatable whatever the machine's speed; the rare wall-clock
//! wait for it is the simulation's, not a frame's (counted apart and left out of the frame's
//! compute). On a real-time rig the frame never waits: the result is adopted on the first frame
//! at or after that one by which it has arrived. Replans whose CPU time exceeded the budget are
//! counted either way.
//!
//! Moving obstacles (docs/navigation.md, "moving obstacles"): the robot yields
//! ([`NavMode::Yield`]) to a mover whose constant-velocity prediction blocks the path ahead
//! (holds, passes behind it) and steps aside across the line of motion of one whose prediction
//! reaches it where it stands. Global replans plan around the static world; the same policy
//! then applies to the new plan's time-stamped samples.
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
use crate::loop_core::{FrameCompute, FrameStart, LoopCore, LoopSettings};
use crate::metrics::Metrics;
use crate::rig::{Rig, TruthProbe, TruthSample};
use helinav_actuation::FieldProgram;
use helinav_actuation::system::CoilSystem;
use helinav_control::{Command, Observation, PathFollower, ReferencePath};
use helinav_core::shape::distance_point_segment;
use helinav_core::{PlantError, Shape, Vec2};
use helinav_planning::iapf::{IapfParams, LocalOutcome};
use helinav_planning::world_model::{
    BlockCause, MovingPrediction, SHAPE_JITTER_UM, WorldConfig, WorldModel,
};
use helinav_scenario::NavigationSpec;
use helinav_trajectory::{State, TrajectorySettings};
use helinav_vision::{RobotEstimate, TrackEvents, TrackResult, TrackStatus, Tracker};
use std::collections::BTreeSet;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A static obstacle's map entry is replaced when its shape estimate has moved by more than
/// this, µm (sub-pixel jitter of the estimate leaves the map alone).
const SHAPE_UPDATE_UM: f64 = 2.0;

/// While a moving obstacle's prediction blocks the rest of the local path (see
/// `NavLoop::local_blocked_by_mover`), the local path is planned again from the robot's pose at
/// most this often, s; a change of the map plans it again at once.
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

/// A back-away manoeuvre starts when the robot's centre is this much closer to an obstacle
/// than the clearance it should keep while holding, µm.
const ESCAPE_DEFICIT_UM: f64 = 2.0;

/// A back-away manoeuvre goes this far beyond the clearance it restores, µm.
const ESCAPE_OVERSHOOT_UM: f64 = 4.0;

/// Speed of a back-away manoeuvre, as a fraction of the cruise speed.
const ESCAPE_SPEED_FRACTION: f64 = 0.5;

/// Directions the step aside from a mover searches.
const SIDESTEP_DIRECTIONS: usize = 24;

/// Farthest the step aside from a mover goes, µm.
const SIDESTEP_REACH_UM: f64 = 180.0;

/// Step of the finite differences of the exact clearance's gradient, µm.
const GRADIENT_STEP_UM: f64 = 0.25;

/// Time step of the check whether a moving obstacle's prediction reaches the robot, s.
const MOVER_REACH_STEP_S: f64 = 0.1;

/// A mover whose prediction reaches the robot within this long interrupts an emergency (the
/// robot steps aside first), s.
const MOVER_THREAT_S: f64 = 4.0;

/// Farther than this from the global plan, outside an emergency or a rejoin, the robot does not
/// steer back to it across whatever lies between (a step aside from a mover, a back-out): it
/// holds and replans from where it stands, µm. The plan keeps the inflation radius (45 µm)
/// from every obstacle; the body's half length is 37.5 µm.
const OFF_PLAN_UM: f64 = 25.0;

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
    /// Bumped whenever the map changes (for the rig's report, and to re-plan the local path).
    map_version: u64,
    fault_stop: Option<String>,
    /// The back-away path being followed (inside the clearance or in contact), or the step
    /// aside from a mover.
    escape: Option<FollowedPath>,
    /// The escape path is a step aside from a mover (followed to its end).
    sidestep: bool,
    /// The rig waits for the loop (simulated time): replans are adopted at their fixed frame.
    lockstep: bool,
    /// Wall time this frame waited for a replan on a lockstep rig's behalf, s.
    waited_s: f64,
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
    nl.lockstep = rig.lockstep();
    for frame_no in 0..s.core.max_frames() {
        nl.waited_s = 0.0;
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
        let ahead = nl.check_ahead(seen.here, start.now_s)?;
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
        let compute = start.compute(nl.waited_s);
        let waited = Duration::from_secs_f64(nl.waited_s);
        let (t_mode, t_control, t_end) = (
            t_mode.saturating_sub(waited),
            t_control.saturating_sub(waited),
            t_end.saturating_sub(waited),
        );
        nl.stages.push(stage_ms([
            t_perceive, t_map, t_check, t_mode, t_control, t_end,
        ]));
        // 10. Metrics from the truth, against the path being followed.
        let truth = probe.sample(rig);
        nl.measure(&start, &truth, &seen, mode, &cmd, &field, compute);
        if mode.is_terminal() {
            break;
        }
    }
    nl.finish(rig, probe)
}

/// The path the follower follows: a back-away path first, the local path in an emergency, the
/// global plan otherwise.
fn followed_path<'p>(
    emergency: bool,
    escape: Option<&'p FollowedPath>,
    local: Option<&'p LocalPath>,
    global: Option<&'p FollowedPath>,
) -> Option<&'p FollowedPath> {
    if escape.is_some() {
        escape
    } else if emergency {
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
            escape: None,
            sidestep: false,
            lockstep: true,
            waited_s: 0.0,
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

    /// Step 4: the first blockage of the global plan ahead of the robot, in every mode; a
    /// moving obstacle's is one to wait for when its prediction never comes near the robot
    /// where it stands.
    fn check_ahead(&mut self, here: Vec2, now: f64) -> Result<Option<Ahead>, NavError> {
        let (Some(p), Some(g)) = (self.plan.as_ref(), self.global.as_ref()) else {
            return Ok(None);
        };
        let s_now = g.s_on_plan_um();
        let rem = p.remaining_from(s_now, now);
        let Some(b) = blockage_ahead(&self.world, &rem, &self.moving, now, self.s)? else {
            // A mover coming at the robot off its path is yielded to as well (it steps aside).
            let horizon = self.s.nav.prediction_horizon_s;
            if self
                .moving
                .iter()
                .any(|m| self.mover_reaches(m, here, now, horizon))
            {
                return Ok(Some((
                    BlockAhead {
                        time_to_collision_s: 0.0,
                        within_horizon: true,
                        yield_to_mover: true,
                    },
                    0,
                    s_now,
                )));
            }
            return Ok(None);
        };
        self.min_ttc = self.min_ttc.min(b.time_to_collision_s);
        // Wait for a mover that crosses the path; one that comes down the path toward the robot
        // (within 45° of head-on) would not pass for as long as it takes to arrive: the robot
        // goes round it (an emergency, the mover in the IAPF at its predicted places), and
        // steps aside if it comes at the robot.
        let yield_to_mover = match b.cause {
            BlockCause::Moving(id) => {
                let i = b.sample_index.min(rem.len().saturating_sub(2));
                let head_on = rem
                    .get(i + 1)
                    .zip(self.moving.iter().find(|m| m.id == id))
                    .is_some_and(|(next, m)| {
                        let t = [next.1[0] - rem[i].1[0], next.1[1] - rem[i].1[1]];
                        let (lt, lv) = (
                            t[0].hypot(t[1]),
                            m.velocity_um_s[0].hypot(m.velocity_um_s[1]),
                        );
                        lt > 1e-9
                            && lv > 1e-9
                            && -(t[0] * m.velocity_um_s[0] + t[1] * m.velocity_um_s[1]) / (lt * lv)
                                > std::f64::consts::FRAC_1_SQRT_2
                    });
                !head_on
            }
            _ => false,
        };
        Ok(Some((
            BlockAhead {
                time_to_collision_s: b.time_to_collision_s,
                within_horizon: b.time_to_collision_s <= self.s.nav.emergency_horizon_s,
                yield_to_mover,
            },
            b.sample_index,
            s_now,
        )))
    }

    /// Is the robot farther than [`OFF_PLAN_UM`] from the global path it follows?
    fn off_plan(&self, here: Vec2) -> bool {
        let Some(g) = self.global.as_ref() else {
            return false;
        };
        let d = g
            .geometry
            .points()
            .windows(2)
            .map(|w| distance_point_segment(here, w[0], w[1]))
            .fold(f64::INFINITY, f64::min);
        d > OFF_PLAN_UM
    }

    /// Does the moving obstacle's prediction come within the clearance the robot keeps from
    /// movers (the body, the inflation and the moving margin) of `here` within `horizon_s`?
    fn mover_reaches(&self, m: &MovingPrediction, here: Vec2, now: f64, horizon_s: f64) -> bool {
        let nav = &self.s.nav;
        let keep = self.s.robot_half_length_um.max(nav.inflation_radius_um) + nav.moving_margin_um;
        let n = (horizon_s / MOVER_REACH_STEP_S).ceil() as usize;
        (0..=n).any(|k| m.blocks(here, now + k as f64 * MOVER_REACH_STEP_S, keep))
    }

    /// Does the map as it is now block the rest of the local path? A point is blocked when its
    /// exact clearance to the known shapes and the walls is below what the rollout kept there
    /// (half the body and the offset, less the shape jitter the static check tolerates).
    fn local_blocked_statically(&self) -> bool {
        let Some(lp) = self.local.as_ref() else {
            return false;
        };
        let s = self.s;
        let body = s
            .robot_half_length_um
            .max(s.trajectory.required_clearance_um());
        let keep = body + s.replanner.clearance_offset_um - SHAPE_JITTER_UM;
        let s0 = lp.path.s_on_plan_um();
        let pts = lp.path.points();
        let mut arc = 0.0;
        for k in 0..pts.len() {
            if k > 0 {
                arc += (pts[k][0] - pts[k - 1][0]).hypot(pts[k][1] - pts[k - 1][1]);
            }
            // Near its start the rollout kept only what the robot had (it shrinks the offset
            // there); checking from one body length on leaves that stretch to the robot.
            if arc < s0 + body {
                continue;
            }
            let d = self
                .world
                .obstacles_near(pts[k], keep.max(0.0))
                .map_or(0.0, |v| {
                    v.iter()
                        .map(|n| n.distance_um)
                        .fold(f64::INFINITY, f64::min)
                });
            if d < keep {
                return true;
            }
        }
        false
    }

    /// Does a moving obstacle's prediction, as tracked now, block the rest of the local path?
    /// The robot is taken along it at the cruise speed from where the follower is; a point is
    /// blocked when it comes within 80 % of the IAPF's moving inflation of the predicted shape
    /// (the path was planned to keep the whole inflation from the prediction it had). Only
    /// then is the local path planned again: re-planning it for every frame a mover is near
    /// would flip its side back and forth in front of the mover.
    fn local_blocked_by_mover(&self, now: f64) -> bool {
        let Some(lp) = self.local.as_ref() else {
            return false;
        };
        if self.moving.is_empty() {
            return false;
        }
        let s = self.s;
        let keep = 0.8 * s.replanner.moving_inflation_um;
        let until = now + s.nav.prediction_horizon_s;
        let s0 = lp.path.s_on_plan_um();
        let pts = lp.path.points();
        let mut arc = 0.0;
        for k in 0..pts.len() {
            if k > 0 {
                arc += (pts[k][0] - pts[k - 1][0]).hypot(pts[k][1] - pts[k - 1][1]);
            }
            if arc < s0 {
                continue;
            }
            let t = now + (arc - s0) / s.cruise_um_s;
            if t > until {
                break;
            }
            if self.moving.iter().any(|m| m.blocks(pts[k], t, keep)) {
                return true;
            }
        }
        false
    }

    /// Where to step aside to from a mover whose prediction reaches the robot where it stands:
    /// the nearest point (24 directions, 15 µm steps up to [`SIDESTEP_REACH_UM`]) that the
    /// body reaches along a straight line clear of the static world (half the body length
    /// from every known shape and the wall), that no mover's prediction reaches within the
    /// prediction horizon after the robot gets there (at the cruise speed), and on the way to
    /// which no mover touches the body. Straight across the mover's line of motion is the
    /// usual answer; in clutter it may be diagonal, or back along the robot's way. `None`
    /// when nothing within reach qualifies (the robot then holds).
    fn sidestep_target(&self, here: Vec2, now: f64) -> Option<Vec2> {
        let s = self.s;
        let horizon = s.nav.prediction_horizon_s;
        self.moving
            .iter()
            .find(|m| self.mover_reaches(m, here, now, horizon))?;
        let v = s.cruise_um_s.max(1e-6);
        let body = s.robot_half_length_um;
        let touch = body + SHAPE_JITTER_UM;
        let mut best: Option<(f64, Vec2)> = None;
        for k in 0..SIDESTEP_DIRECTIONS {
            let a = std::f64::consts::TAU * k as f64 / SIDESTEP_DIRECTIONS as f64;
            let u = [a.cos(), a.sin()];
            let mut d = 0.0;
            'out: while d < SIDESTEP_REACH_UM {
                // Advance one step, checking the body's static room every 5 µm and that no
                // mover touches it on the way.
                for _ in 0..3 {
                    d += 5.0;
                    let p = [here[0] + d * u[0], here[1] + d * u[1]];
                    if self.static_clearance(p) < body {
                        break 'out;
                    }
                    let t = now + d / v;
                    if self.moving.iter().any(|m| m.blocks(p, t, touch)) {
                        break 'out;
                    }
                }
                if best.is_some_and(|(bd, _)| bd <= d) {
                    break;
                }
                let end = [here[0] + d * u[0], here[1] + d * u[1]];
                let t_end = now + d / v;
                if !self
                    .moving
                    .iter()
                    .any(|m| self.mover_reaches(m, end, t_end, horizon))
                {
                    best = Some((d, end));
                    break;
                }
            }
        }
        best.map(|(_, end)| end)
    }

    /// The exact clearance of `p` to the known static shapes and the workspace edge, µm.
    fn static_clearance(&self, p: Vec2) -> f64 {
        let (w, h) = (self.s.workspace_um[0], self.s.workspace_um[1]);
        let walls = p[0].min(w - p[0]).min(p[1]).min(h - p[1]);
        self.world
            .obstacles()
            .map(|(_, sh)| sh.signed_distance(p))
            .fold(walls, f64::min)
    }

    /// The exact clearance of `p` (µm: the distance to the nearest known obstacle shape, moving
    /// obstacles where predicted now, or the workspace edge) and its gradient, the unit
    /// direction in which it grows (central differences; `None` on a ridge).
    fn clearance_gradient(&self, p: Vec2, now: f64) -> (f64, Option<Vec2>) {
        let at = |q: Vec2| -> f64 {
            self.moving
                .iter()
                .map(|m| m.shape_at(now).signed_distance(q))
                .fold(self.static_clearance(q), f64::min)
        };
        let d = at(p);
        let e = GRADIENT_STEP_UM;
        let gx = at([p[0] + e, p[1]]) - at([p[0] - e, p[1]]);
        let gy = at([p[0], p[1] + e]) - at([p[0], p[1] - e]);
        let n = gx.hypot(gy);
        (d, (n > 1e-9).then(|| [gx / n, gy / n]))
    }

    /// Step 5: a replan due this frame is taken from its thread (on a lockstep rig at its
    /// frame, waiting on the simulation's behalf if need be; on a real-time rig only once it
    /// has arrived) and checked against the world now; returns its status and the plan to
    /// adopt (with when it was started, s).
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
        let got = {
            let p = self.pending.as_ref().unwrap();
            if self.lockstep {
                let waited = Instant::now();
                let got = p.rx.recv().ok();
                let w = waited.elapsed().as_secs_f64();
                if w > 1e-3 {
                    self.record.replan_waits += 1;
                }
                self.waited_s += w;
                got
            } else {
                match p.rx.try_recv() {
                    Ok(r) => Some(r),
                    Err(mpsc::TryRecvError::Empty) => {
                        self.record.replan_late_frames += 1;
                        return (ReplanStatus::Pending, None);
                    }
                    Err(mpsc::TryRecvError::Disconnected) => None,
                }
            }
        };
        let p = self.pending.take().unwrap();
        let _ = p.handle.join();
        let Some(r) = got else {
            return (ReplanStatus::Failed("planner thread died".into()), None);
        };
        self.record.replan_ms.push(r.wall_ms);
        if let Some(c) = r.cpu_ms {
            self.record.replan_cpu_ms.push(c);
            let budget_ms =
                self.s.nav.replan_latency_frames as f64 * self.s.core.frame_period_s * 1e3;
            if c > budget_ms {
                self.record.replan_overruns += 1;
            }
        }
        if r.rest_fallback {
            self.record.replan_rest_fallbacks += 1;
        }
        match r.trajectory {
            Ok(tj) => {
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
            Err(e) if e.no_path => (ReplanStatus::NoPath(e.message), None),
            Err(e) => (ReplanStatus::Failed(e.message), None),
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
        let map_version = self.map_version;
        let mover_blocks = self.local_blocked_by_mover(now);
        let static_blocks = self
            .local
            .as_ref()
            .is_some_and(|lp| lp.map_version != map_version && self.local_blocked_statically());
        if self.machine.underlying() == NavMode::Emergency
            && let Some(lp) = self.local.as_mut()
            && ((lp.map_version != map_version && static_blocks)
                || (mover_blocks && now - lp.planned_at_s >= LOCAL_REPLAN_S))
        {
            let (outcome, path) =
                local_rollout(here, now, lp.target_um, &self.world, &self.moving, self.s)?;
            lp.outcome = outcome;
            lp.path = path;
            lp.planned_at_s = now;
            lp.map_version = map_version;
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
            t_s: now,
            mover_threat: self
                .moving
                .iter()
                .any(|m| self.mover_reaches(m, seen.here, now, MOVER_THREAT_S)),
            off_plan: self.off_plan(seen.here),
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
            let mut lp = plan_local(p, s_now, idx, here, now, &self.world, &self.moving, self.s)?;
            lp.map_version = self.map_version;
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

    /// Starts a global replan from the robot's estimated moving state: where it is, moving
    /// with the velocity its last command gives (eq. 1), at rest for the first plan. A robot
    /// inside the map's inflation (after an emergency it may stand closer than the plan's
    /// clearance) starts the plan from the nearest point up its clearance gradient that the
    /// inflation leaves free.
    fn start_replan(&mut self, mode: NavMode, here: Vec2, now: f64, frame_no: u64) {
        let p = self.free_start(here, now);
        let start = if mode == NavMode::Plan || p != here {
            State::rest(p)
        } else {
            let mut st = State::rest(p);
            st.v = self.core.last_cmd.velocity_um_s();
            st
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

    /// `here`, or the nearest point up the clearance gradient from it in a free cell of the
    /// inflated map whose exact clearance is what the planner requires of a start (within
    /// twice the inflation radius; `here` when there is none).
    fn free_start(&self, here: Vec2, now: f64) -> Vec2 {
        let required = self.s.trajectory.required_clearance_um() + 1.0;
        let ok = |p: Vec2| {
            self.world.is_free_inflated(p).unwrap_or(false)
                && self.clearance_gradient(p, now).0 >= required
        };
        if ok(here) {
            return here;
        }
        let step = 0.5 * self.s.nav.map_cell_um;
        let mut p = here;
        let n = (2.0 * self.s.nav.inflation_radius_um / step).ceil() as usize;
        for _ in 0..n {
            let Some(g) = self.clearance_gradient(p, now).1 else {
                break;
            };
            p = [p[0] + step * g[0], p[1] + step * g[1]];
            if ok(p) {
                return p;
            }
        }
        // On a ridge (a narrow gap, equidistant sides) or where the gradient walk finds
        // nothing: the nearest qualifying point on rings of 16 directions, one step apart.
        for k in 1..=n {
            let r = k as f64 * step;
            for j in 0..16 {
                let a = std::f64::consts::TAU * j as f64 / 16.0;
                let q = [here[0] + r * a.cos(), here[1] + r * a.sin()];
                if ok(q) {
                    return q;
                }
            }
        }
        here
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

    /// Step 8: the command, on the local path in an emergency and on the global plan otherwise.
    /// While the robot must hold (waiting for a moving obstacle to pass, or for the global
    /// replan a failed local path handed over to) it stops (f = 0); and whenever it stands
    /// inside the clearance it should keep (in contact, or in a hold) it first backs out along
    /// the clearance gradient (SPEC §3.10).
    fn control(
        &mut self,
        controller: &mut dyn PathFollower,
        mode: NavMode,
        seen: &Perceived,
        dt: f64,
    ) -> Command {
        let s = self.s;
        let last_heading = self.core.last_cmd.heading_rad;
        let under = self.machine.underlying();
        let hold = under == NavMode::Yield
            || (under == NavMode::Replan && self.off_plan(seen.here))
            || (under == NavMode::Emergency
                && self
                    .local
                    .as_ref()
                    .is_none_or(|l| l.outcome != LocalOutcome::Reached));
        if mode.coils_off() {
            self.escape = None;
            self.sidestep = false;
            return Command::stop(last_heading);
        }
        let inside_matters = hold || under == NavMode::Emergency;
        let was_escaping = self.escape.is_some();
        self.update_escape(controller, hold, inside_matters, seen.here, seen.track.t_s);
        let escaping = self.escape.is_some();
        if was_escaping && !escaping {
            // The back-out was commanded past the follower (see below): its observer and its
            // heading slew start again from the robot as it stands.
            controller.reset();
        }
        if hold && !escaping {
            return Command::stop(last_heading);
        }
        let v_want = match (under, self.plan.as_ref(), self.global.as_ref()) {
            _ if escaping && self.sidestep => s.cruise_um_s,
            _ if escaping => ESCAPE_SPEED_FRACTION * s.cruise_um_s,
            (NavMode::Emergency, _, _) | (_, None, _) | (_, _, None) => s.cruise_um_s,
            (_, Some(pl), Some(g)) => pl.speed_at(g.s_on_plan_um(), s.cruise_um_s),
        };
        let progress = if escaping {
            self.escape.as_mut()
        } else if under == NavMode::Emergency {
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
                let cmd = controller.step(prog, &obs, dt);
                self.straight_escape(cmd, p.position_um)
            }
            (Some(prog), None) => {
                let cmd = controller.coast(prog, dt);
                self.straight_escape(cmd, seen.here)
            }
            (None, _) => Command::stop(last_heading),
        }
    }

    /// While escaping, the command points straight along the escape, without the follower's
    /// heading slew: a helix commanded more than 90° from its nose swims backwards along its
    /// axis (docs/physics.md), which is how it backs out of a contact; slewing the heading
    /// round instead would swing the body through the obstacle.
    fn straight_escape(&self, mut cmd: Command, here: Vec2) -> Command {
        if let Some(e) = self.escape.as_ref()
            && cmd.frequency_hz > 0.0
        {
            let end = e.geometry.end();
            let (dx, dy) = (end[0] - here[0], end[1] - here[1]);
            if dx.hypot(dy) > 1e-6 {
                cmd.heading_rad = dy.atan2(dx);
            }
        }
        cmd
    }

    /// Starts, keeps or ends the back-away path: it starts when the robot's centre is closer to
    /// an obstacle than half its body length (in contact, whatever the mode) or, in a hold or an
    /// emergency (`inside_matters`), than the clearance the plan keeps, and leads straight up the clearance gradient to that
    /// clearance and a little beyond; it ends at its end or once the clearance is restored.
    fn update_escape(
        &mut self,
        controller: &dyn PathFollower,
        hold: bool,
        inside_matters: bool,
        here: Vec2,
        now: f64,
    ) {
        let s = self.s;
        let keep = if inside_matters {
            s.robot_half_length_um
                .max(s.trajectory.required_clearance_um())
        } else {
            s.robot_half_length_um
        };
        let (d, grad) = self.clearance_gradient(here, now);
        if self.escape.is_some() {
            let done = if self.sidestep {
                controller.info().at_end
            } else {
                controller.info().at_end || d >= keep + 0.5 * ESCAPE_OVERSHOOT_UM
            };
            if done {
                self.escape = None;
                self.sidestep = false;
                self.path_version += 1;
            }
            return;
        }
        if hold && let Some(end) = self.sidestep_target(here, now) {
            if let Ok(r) = ReferencePath::polyline(&[here, end])
                && let Some(f) = FollowedPath::new(r, 0.0)
            {
                self.escape = Some(f);
                self.sidestep = true;
                self.path_version += 1;
                self.record.escapes += 1;
            }
            return;
        }
        let Some(g) = grad else {
            return;
        };
        if d < keep - ESCAPE_DEFICIT_UM {
            let run = keep - d + ESCAPE_OVERSHOOT_UM;
            let end = [here[0] + run * g[0], here[1] + run * g[1]];
            if let Ok(r) = ReferencePath::polyline(&[here, end])
                && let Some(f) = FollowedPath::new(r, 0.0)
            {
                self.escape = Some(f);
                self.path_version += 1;
                self.record.escapes += 1;
            }
        }
    }

    /// The path being followed now (see [`followed_path`]).
    fn followed(&self) -> Option<&FollowedPath> {
        followed_path(
            self.machine.underlying() == NavMode::Emergency,
            self.escape.as_ref(),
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
        compute: FrameCompute,
    ) {
        let emergency = self.machine.underlying() == NavMode::Emergency;
        // The followed path, borrowed from its fields beside the projector.
        let followed = followed_path(
            emergency,
            self.escape.as_ref(),
            self.local.as_ref(),
            self.global.as_ref(),
        );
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
            compute,
        );
        self.record.compute_ms.push(compute.wall_ms);
        if let Some(c) = compute.cpu_ms {
            self.record.cpu_ms.push(c);
        }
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
