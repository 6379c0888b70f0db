//! What a navigation run records besides the per-frame log: every adopted plan (waypoints,
//! corridors, trajectory), every IAPF local path, the obstacle tracks' confirmations and drops,
//! the mode changes with their reasons, and the per-stage compute times. The figures and the
//! navigation metrics are made from it.

use super::global_plan::GlobalPlan;
use super::mode::NavMode;
use crate::metrics::{NavMetrics, P50Max, P50P99, percentile};
use helinav_core::{Shape, Vec2};
use helinav_planning::OccupancyGrid;
use helinav_planning::iapf::LocalOutcome;

/// Names of the timed stages, in order.
pub const STAGES: [&str; 6] = ["perceive", "map", "check", "mode", "control", "actuate"];

/// Per-frame compute time of each stage, ms.
#[derive(Debug, Clone, Default)]
pub struct StageTimes {
    /// One row per frame, in [`STAGES`] order.
    pub rows: Vec<[f64; 6]>,
}

impl StageTimes {
    /// Adds one frame.
    pub fn push(&mut self, row: [f64; 6]) {
        self.rows.push(row);
    }
}

/// An adopted global plan.
#[derive(Debug, Clone)]
pub struct PlanRecord {
    /// When the plan was started, s.
    pub started_s: f64,
    /// When it was adopted, s.
    pub adopted_s: f64,
    /// JPS waypoints, µm.
    pub waypoints_um: Vec<Vec2>,
    /// Corridor boxes `[x_min, y_min, x_max, y_max]`, µm.
    pub boxes_um: Vec<[f64; 4]>,
    /// The trajectory, sampled every 0.25 s, µm.
    pub trajectory_um: Vec<Vec2>,
}

impl PlanRecord {
    /// The record of `gp`, started at `started_s` and adopted at `adopted_s`.
    pub fn new(gp: &GlobalPlan, started_s: f64, adopted_s: f64) -> Self {
        PlanRecord {
            started_s,
            adopted_s,
            waypoints_um: gp.planned.waypoints_um.clone(),
            boxes_um: gp
                .planned
                .boxes
                .iter()
                .map(|b| [b.x_min, b.y_min, b.x_max, b.y_max])
                .collect(),
            trajectory_um: gp.samples.iter().step_by(10).map(|s| s.1).collect(),
        }
    }
}

/// What happened to an obstacle track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackEventKind {
    /// Confirmed: it entered the map (static) or the predictions (moving).
    Confirmed,
    /// Dropped: it left them.
    Dropped,
}

/// An obstacle track entering or leaving the world model.
#[derive(Debug, Clone)]
pub struct TrackEvent {
    /// Plant time, s.
    pub t_s: f64,
    /// Track id.
    pub id: u32,
    /// Confirmed or dropped.
    pub kind: TrackEventKind,
    /// The shape estimate (confirmations), µm.
    pub shape: Option<Shape>,
    /// It moves.
    pub moving: bool,
}

/// The navigation record of a run.
#[derive(Debug, Clone, Default)]
pub struct NavRecord {
    /// Adopted plans, in order (the first is the initial plan).
    pub plans: Vec<PlanRecord>,
    /// IAPF local paths: when planned, the path (µm) and the planner's verdict.
    pub local_paths: Vec<(f64, Vec<Vec2>, LocalOutcome)>,
    /// Obstacle tracks confirmed and dropped.
    pub track_events: Vec<TrackEvent>,
    /// Mode changes: time, new mode, reason.
    pub mode_changes: Vec<(f64, NavMode, String)>,
    /// Wall time of each replan, ms.
    pub replan_ms: Vec<f64>,
    /// CPU time of each replan's thread, ms.
    pub replan_cpu_ms: Vec<f64>,
    /// Replans whose thread's CPU time exceeded the adoption budget
    /// (`navigation.replan_latency_frames` frame periods).
    pub replan_overruns: u64,
    /// Frames at which a lockstep rig waited (wall time, not simulated time) for a replan due
    /// then; the wait is not counted in the frame's compute.
    pub replan_waits: u64,
    /// Frames a real-time rig went on with the old plan because a due replan had not arrived.
    pub replan_late_frames: u64,
    /// Replans whose QP had no trajectory from the moving state and planned from rest.
    pub replan_rest_fallbacks: u64,
    /// Back-away manoeuvres started (inside the clearance or in contact).
    pub escapes: u64,
    /// Per-stage compute times.
    pub stages: StageTimes,
    /// Whole-frame compute time, ms, every frame.
    pub compute_ms: Vec<f64>,
    /// Whole-frame CPU time of the loop's thread, ms, every frame (empty without a clock).
    pub cpu_ms: Vec<f64>,
    /// The true track (metrics and figures only), µm.
    pub true_track: Vec<(f64, Vec2)>,
    /// Smallest time to collision seen on the plan ahead, s.
    pub min_time_to_collision_s: Option<f64>,
    /// Detection latencies of obstacles that appeared during the run, s (filled by the
    /// caller that knows when they appeared: the twin harness).
    pub detection_latency_s: Vec<f64>,
    /// The world model at the end: the blocked cells the camera showed and their inflation.
    pub map: Option<(OccupancyGrid, OccupancyGrid)>,
    /// The final mode.
    pub final_mode: Option<NavMode>,
    /// Why the run ended there.
    pub reason: Option<String>,
}

impl NavRecord {
    /// Time spent in `mode` (as shown: a Coast frame inside an emergency is not counted), s,
    /// from the mode changes up to `end_s`.
    pub fn time_in(&self, mode: NavMode, end_s: f64) -> f64 {
        let mut total = 0.0;
        for (k, (t, m, _)) in self.mode_changes.iter().enumerate() {
            if *m == mode {
                let until = self.mode_changes.get(k + 1).map_or(end_s, |x| x.0);
                total += (until - t).max(0.0);
            }
        }
        total
    }

    /// The navigation metrics (absent parts stay `None`).
    pub fn nav_metrics(&self) -> NavMetrics {
        let pct = |v: &[f64]| -> Option<P50P99> {
            if v.is_empty() {
                return None;
            }
            let mut w = v.to_vec();
            Some(P50P99 {
                p50: percentile(&mut w, 0.5),
                p99: percentile(&mut w, 0.99),
            })
        };
        let detection_latency_s = (!self.detection_latency_s.is_empty()).then(|| {
            let mut w = self.detection_latency_s.clone();
            P50Max {
                p50: percentile(&mut w, 0.5),
                max: percentile(&mut w, 1.0),
            }
        });
        let stage_compute_ms = STAGES
            .iter()
            .enumerate()
            .filter_map(|(k, name)| {
                let col: Vec<f64> = self.stages.rows.iter().map(|r| r[k]).collect();
                pct(&col).map(|p| (name.to_string(), p))
            })
            .collect();
        let mut all = self.compute_ms.clone();
        let mut all_cpu = self.cpu_ms.clone();
        let end_s = self.true_track.last().map_or(0.0, |x| x.0);
        NavMetrics {
            min_time_to_collision_s: self.min_time_to_collision_s,
            detection_latency_s,
            replan_ms: pct(&self.replan_ms),
            replan_cpu_ms: pct(&self.replan_cpu_ms),
            replan_overruns: self.replan_overruns,
            replan_waits: self.replan_waits,
            replan_late_frames: self.replan_late_frames,
            replan_rest_fallbacks: self.replan_rest_fallbacks,
            escapes: self.escapes,
            emergency_s: self.time_in(NavMode::Emergency, end_s),
            yield_s: self.time_in(NavMode::Yield, end_s),
            stage_compute_ms,
            all_frames_compute_p99_ms: (!all.is_empty()).then(|| percentile(&mut all, 0.99)),
            all_frames_cpu_p99_ms: (!all_cpu.is_empty()).then(|| percentile(&mut all_cpu, 0.99)),
            local_paths: self.local_paths.len() as u64,
            final_mode: self.final_mode.map(|m| m.as_str().to_string()),
            reason: self.reason.clone(),
        }
    }
}
