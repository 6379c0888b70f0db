//! Global replans beside the loop (docs/design.md §3.10): a snapshot of the world model goes
//! to a worker thread that plans JPS + corridors + QP from the robot's moving state; the loop
//! adopts the result a fixed number of frames later.

use helinav_core::{Shape, Vec2};
use helinav_planning::world_model::WorldModel;
use helinav_trajectory::{PlannedTrajectory, State, TrajectoryPlanner, TrajectorySettings};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Instant;

/// A replan running beside the loop.
pub(super) struct PendingReplan {
    /// The frame at which its result is adopted.
    pub(super) adopt_at_frame: u64,
    /// The planned trajectory (or why not) and the planner's time, ms.
    pub(super) rx: mpsc::Receiver<(Result<PlannedTrajectory, String>, f64)>,
    /// The planner's thread.
    pub(super) handle: JoinHandle<()>,
    /// When it was started, s.
    pub(super) started_at_s: f64,
    /// The first plan of the run (from rest, adopted whatever the world did meanwhile).
    pub(super) initial: bool,
}

/// Starts a global replan on a snapshot of the world model (JPS + corridors + QP from the
/// moving state `start`).
pub(super) fn spawn_replan(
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
