//! Global replans beside the loop (docs/design.md §3.10): a snapshot of the world model goes
//! to a worker thread that plans JPS + corridors + QP from the robot's moving state; the loop
//! adopts the result a fixed number of frames later on a lockstep rig, or on the first frame
//! after it arrived on a real-time one (the frame never waits for it there).

use crate::cpu_clock::thread_cpu_s;
use helinav_core::{Shape, Vec2};
use helinav_planning::PlanError;
use helinav_planning::path::Endpoint;
use helinav_planning::world_model::WorldModel;
use helinav_trajectory::{
    PlannedTrajectory, State, TrajectoryError, TrajectoryPlanner, TrajectorySettings,
};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Instant;

/// Why a replan produced no trajectory.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ReplanError {
    /// The planner's message.
    pub(super) message: String,
    /// The global planner found no path in the world model (or the goal is blocked): the task
    /// cannot go on. Any other failure may be retried.
    pub(super) no_path: bool,
}

/// A finished replan.
pub(super) struct ReplanResult {
    /// The planned trajectory, or why not.
    pub(super) trajectory: Result<PlannedTrajectory, ReplanError>,
    /// The planner's wall time, ms.
    pub(super) wall_ms: f64,
    /// The planner thread's CPU time, ms (`None` where the platform has no thread clock).
    pub(super) cpu_ms: Option<f64>,
    /// The QP found no trajectory from the moving state and planned from rest instead.
    pub(super) rest_fallback: bool,
}

/// A replan running beside the loop.
pub(super) struct PendingReplan {
    /// The first frame at which its result is adopted.
    pub(super) adopt_at_frame: u64,
    /// The result, when it arrives.
    pub(super) rx: mpsc::Receiver<ReplanResult>,
    /// The planner's thread.
    pub(super) handle: JoinHandle<()>,
    /// When it was started, s.
    pub(super) started_at_s: f64,
    /// The first plan of the run (from rest, adopted whatever the world did meanwhile).
    pub(super) initial: bool,
}

/// Does this planner error mean that the world model holds no path to the goal?
fn is_no_path(e: &TrajectoryError) -> bool {
    match e {
        TrajectoryError::Global(PlanError::NoPath { .. })
        | TrajectoryError::Global(PlanError::Blocked {
            which: Endpoint::Goal,
            ..
        }) => true,
        TrajectoryError::InObstacle { what, .. }
        | TrajectoryError::WithinInflation { what, .. }
        | TrajectoryError::TooClose { what, .. } => *what == "goal",
        _ => false,
    }
}

/// Starts a global replan on a snapshot of the world model (JPS + corridors + QP from the
/// moving state `start`; from rest at the same point when the QP has no trajectory from it,
/// reported in [`ReplanResult::rest_fallback`]).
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
        let (t, cpu0) = (Instant::now(), thread_cpu_s());
        let shapes: Vec<Shape> = snapshot.shapes();
        let mut rest_fallback = false;
        // The corridors and the verification take the obstacles as their shapes, with only
        // the cells wholly inside them (and the wall and the prior) as cells: the obstacles'
        // raster cells reach up to a cell beyond the shapes, and the inflated grid lets paths
        // pass that close to them.
        let r =
            TrajectoryPlanner::new(snapshot.interior_blocked(), &shapes, settings).and_then(|p| {
                p.plan_on(snapshot.inflated(), start, goal_um).or_else(|e| {
                    if (start.speed() > 0.0 || start.accel() > 0.0) && !is_no_path(&e) {
                        rest_fallback = true;
                        p.plan_on(snapshot.inflated(), State::rest(start.p), goal_um)
                    } else {
                        Err(e)
                    }
                })
            });
        let trajectory = r.map_err(|e| ReplanError {
            message: e.to_string(),
            no_path: is_no_path(&e),
        });
        let cpu_ms = match (cpu0, thread_cpu_s()) {
            (Some(a), Some(b)) => Some((b - a) * 1e3),
            _ => None,
        };
        let _ = tx.send(ReplanResult {
            trajectory,
            wall_ms: t.elapsed().as_secs_f64() * 1e3,
            cpu_ms,
            rest_fallback,
        });
    });
    PendingReplan {
        adopt_at_frame,
        rx,
        handle,
        started_at_s: now_s,
        initial,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_planning::world_model::WorldConfig;

    /// A passage 8 µm wider than twice the inflation radius, between two walls whose cells
    /// reach 4 µm beyond their shapes into it (bench-g4-s2026000254 stopped with "no plan:
    /// global path: no path" on such a gap): the replan goes through it, and its corridors and
    /// verification, on the exact shapes, accept the path the inflated grid allows.
    #[test]
    fn a_replan_goes_through_a_passage_a_cell_wider_than_the_inflation() {
        let mut world = WorldModel::new(WorldConfig {
            width_um: 600.0,
            height_um: 400.0,
            cell_um: 5.0,
            inflation_radius_um: 45.0,
            distance_cap_um: 130.0,
        })
        .unwrap();
        let walls = [
            Shape::Rect {
                min: [280.0, 0.0],
                max: [320.0, 201.0],
            },
            Shape::Rect {
                min: [280.0, 299.0],
                max: [320.0, 400.0],
            },
        ];
        for (i, w) in walls.iter().enumerate() {
            world.add_obstacle(i as u32 + 1, w).unwrap();
        }
        let pending = spawn_replan(
            &world,
            State::rest([100.0, 250.0]),
            [500.0, 250.0],
            TrajectorySettings::default(),
            0,
            0.0,
            true,
        );
        let result = pending.rx.recv().unwrap();
        pending.handle.join().unwrap();
        let planned = result.trajectory.expect("a trajectory through the passage");
        let clearance = (0..=400)
            .map(|k| {
                planned
                    .trajectory
                    .eval(planned.trajectory.duration() * k as f64 / 400.0)
                    .p
            })
            .map(|p| {
                walls
                    .iter()
                    .map(|w| w.signed_distance(p))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(clearance >= 44.0, "closest {clearance} µm");
    }
}
