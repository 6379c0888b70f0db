//! Run metrics (docs/design.md §5), computed from the twin's ground truth, never from estimates.
//!
//! Per control frame the loop hands a [`FrameSample`] (true E_d and E_θ from
//! [`crate::geometry`], collision, clearance, saturation, compute time…) to a
//! [`MetricsAccumulator`]; [`MetricsAccumulator::finish`] reduces them to [`Metrics`].
//!
//! Definitions:
//! - `mean_error_um`: mean |E_d| over all control frames;
//! - `steady_error_um`, `steady_heading_error_rad`: mean |E_d| and |E_θ| over the last quarter
//!   of the tracking frames (frames with a valid pose, controller active);
//! - `steady_heading_error_rad` uses the N-rotation course window (`metrics.course_rotations`,
//!   default 8); `steady_heading_error_1rot_rad` is the same over a one-rotation window
//!   (floors of both: [`crate::heading_floor`]);
//! - `tracking_error_um`: mean |E_d| from the settling time to the end ([`crate::tracking`]),
//!   absent when the run never settles;
//! - `mean_heading_error_rad`: mean |E_θ| over all frames where the course is defined;
//! - `overshoot_um`: the largest excursion to the side opposite the initial offset,
//!   max(0, max_t −sign(E_d(0))·E_d(t)) (Fig. 8 claim);
//! - `settling_time_s`: the first time after which |E_d| stays below the settling band
//!   (`supervisor.settle_band_um`, 5 µm) to the end of the run; `null` when it never settles;
//! - `collisions`: frames whose true footprint overlaps a true obstacle or touches the wall
//!   (the workspace edge is an obstacle, docs/design.md §3.10); `wall_contact_frames`: those
//!   against the wall, counted on their own too; `first_contact`: the first of either;
//! - `path_length_um`: distance travelled along the true course (wobble-free), ∫|v_course| dt;
//! - `frame_compute_p50_ms`, `frame_compute_p99_ms`: wall time from frame receipt to the coil
//!   command (perception, control, field, allocation), nearest-rank percentiles;
//! - `frame_cpu_p50_ms`, `frame_cpu_p99_ms`: the same frames' CPU time on the loop's thread
//!   (what a shared machine's scheduler does not inflate), absent where the platform has no
//!   thread clock.

use serde::{Deserialize, Serialize};

/// What the loop records per control frame for the metrics (ground truth where it matters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    /// Time of the frame, s.
    pub t_s: f64,
    /// True signed cross-track error E_d, µm.
    pub e_d_um: f64,
    /// True course-angle error E_θ over the N-rotation window, rad (`None` when the robot
    /// does not move).
    pub e_theta_rad: Option<f64>,
    /// True E_θ over a one-rotation window, rad.
    pub e_theta_1rot_rad: Option<f64>,
    /// The controller was tracking (a valid pose, watchdog not tripped).
    pub tracking: bool,
    /// The true footprint overlaps a true obstacle or touches the wall.
    pub collision: bool,
    /// The true footprint touches the wall (counted in `collision` too).
    pub wall_contact: bool,
    /// True clearance from the footprint to the nearest obstacle, µm (∞ when none).
    pub clearance_um: f64,
    /// True centroid, µm (where a contact happened).
    pub position_um: [f64; 2],
    /// True body heading, rad.
    pub heading_rad: f64,
    /// The allocation had to scale the field down.
    pub saturated: bool,
    /// True course speed, µm/s.
    pub course_speed_um_s: f64,
    /// Wall time of this frame's perception + control + actuation, ms.
    pub compute_ms: f64,
    /// The same frame's CPU time on the loop's thread, ms (`None` without a thread clock).
    pub cpu_ms: Option<f64>,
}

/// Counters the loop keeps itself.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EventCounts {
    /// Frames the plant reported lost.
    pub lost_frames: u64,
    /// Frames with no valid pose (lost, not found, rejected).
    pub no_pose_frames: u64,
    /// Measurements rejected as outliers.
    pub outliers: u64,
    /// Times the watchdog zeroed the currents.
    pub watchdog_trips: u64,
    /// Frames spent with the currents zeroed by the watchdog.
    pub watchdog_frames: u64,
    /// Emergency (IAPF) activations.
    pub emergencies: u64,
    /// Global replans.
    pub replans: u64,
}

/// The metrics of one run (`metrics.json`, `simulate --json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// Controller kind.
    pub controller: String,
    /// `vision` or `ideal`.
    pub sensor: String,
    /// Seed of the run.
    pub seed: u64,
    /// Mean |E_d| over all control frames, µm.
    pub mean_error_um: f64,
    /// Mean |E_d| over the last quarter of the tracking frames, µm.
    pub steady_error_um: f64,
    /// Mean |E_θ| over the last quarter of the tracking frames (N-rotation course window),
    /// rad.
    pub steady_heading_error_rad: f64,
    /// The same over a one-rotation course window, rad.
    pub steady_heading_error_1rot_rad: f64,
    /// Mean |E_d| from the settling time to the end, µm (absent: never settled).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracking_error_um: Option<f64>,
    /// Mean |E_θ| over all frames with a defined course, rad.
    pub mean_heading_error_rad: f64,
    /// Largest |E_d|, µm.
    pub max_error_um: f64,
    /// Largest excursion opposite to the initial offset, µm.
    pub overshoot_um: f64,
    /// Time after which |E_d| stays inside the settling band, s (`null`: never).
    pub settling_time_s: Option<f64>,
    /// Frames in collision: the true footprint overlaps a true obstacle or touches the wall
    /// (the workspace edge is an obstacle, docs/design.md §3.10).
    pub collisions: u64,
    /// Of those, frames with the footprint against the wall (the rig held it inside the
    /// workspace).
    #[serde(default)]
    pub wall_contact_frames: u64,
    /// Where and when the first collision began (absent when there was none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_contact: Option<FirstContact>,
    /// Smallest true clearance, µm (`null` when there are no obstacles).
    pub min_clearance_um: Option<f64>,
    /// The end of the path (or the goal) was reached.
    pub reached_goal: bool,
    /// Simulated time of the run, s.
    pub time_s: f64,
    /// Distance travelled along the true course, µm.
    pub path_length_um: f64,
    /// Length of the reference path, µm.
    pub reference_length_um: f64,
    /// Emergency activations.
    pub emergencies: u64,
    /// Global replans.
    pub replans: u64,
    /// Frames whose field had to be scaled down.
    pub saturation_frames: u64,
    /// Control frames.
    pub frames: u64,
    /// Tracking frames.
    pub tracking_frames: u64,
    /// Lost frames.
    pub lost_frames: u64,
    /// Frames without a valid pose.
    pub no_pose_frames: u64,
    /// Rejected outliers.
    pub outliers: u64,
    /// Watchdog trips.
    pub watchdog_trips: u64,
    /// Frames with currents zeroed by the watchdog.
    pub watchdog_frames: u64,
    /// Median per-frame compute time, ms.
    pub frame_compute_p50_ms: f64,
    /// 99th-percentile per-frame compute time, ms.
    pub frame_compute_p99_ms: f64,
    /// Median per-frame CPU time of the loop's thread, ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame_cpu_p50_ms: Option<f64>,
    /// 99th-percentile per-frame CPU time of the loop's thread, ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame_cpu_p99_ms: Option<f64>,
    /// Why the run failed (`null` when it succeeded).
    pub failure: Option<String>,
    /// Faults the rig injected (absent without a `[faults]` section).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faults: Option<helinav_core::rig_spec::FaultCounts>,
    /// The supervisor's reactions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reactions: Option<crate::reactions::Reactions>,
    /// The safety invariants as the rig's monitor checked them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<SafetyReport>,
    /// Navigation metrics (navigate mode only; absent otherwise).
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<NavMetrics>,
}

/// The safety invariants of a run (docs/design.md §3.9), checked by the rig's monitor at every
/// physics step (the twin's is `helinav_twin::safety`), and the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SafetyReport {
    /// What the monitor counted.
    #[serde(flatten)]
    pub counts: helinav_core::rig_spec::SafetyCounts,
    /// 1 when the run reports success with a collision frame, else 0.
    pub collision_in_success: u64,
    /// No invariant was violated.
    pub passed: bool,
}

impl SafetyReport {
    /// The verdict for `counts` in a run that reports `success` (bool).
    pub fn judge(counts: helinav_core::rig_spec::SafetyCounts, success: bool) -> Self {
        let collision_in_success = u64::from(success && counts.collision_frames > 0);
        SafetyReport {
            counts,
            collision_in_success,
            passed: counts.violations() == 0 && collision_in_success == 0,
        }
    }

    /// Applies the verdict to `m`: a run that violated an invariant fails, with the reason.
    pub fn apply(self, m: &mut Metrics) {
        if !self.passed {
            let c = &self.counts;
            let why = format!(
                "safety invariant violated: {} limit, {} non-finite, {} watchdog, {} workspace                  steps; {} collision in a successful run",
                c.limit_violations,
                c.nan_commands,
                c.watchdog_violations,
                c.workspace_violations,
                self.collision_in_success
            );
            m.reached_goal = false;
            m.failure = Some(match m.failure.take() {
                Some(f) => format!("{why}; {f}"),
                None => why,
            });
        }
        m.safety = Some(self);
    }
}

/// The onset of the first collision: the first frame whose true footprint overlaps a true
/// obstacle (docs/design.md §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FirstContact {
    /// Time of the first frame in contact, s.
    pub t_s: f64,
    /// True centroid x at that frame, µm.
    pub x_um: f64,
    /// True centroid y at that frame, µm.
    pub y_um: f64,
    /// True body heading at that frame, rad.
    pub heading_rad: f64,
    /// What was hit: `world.obstacles[i]`, `world.events[i]` or `map cell (column, row)`,
    /// with its shape; absent when the run harness could not tell (see
    /// `helinav_harness::contact::name_first_contact`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<String>,
}

/// Median and maximum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct P50Max {
    /// Median.
    pub p50: f64,
    /// Maximum.
    pub max: f64,
}

/// Median and 99th percentile (nearest rank).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct P50P99 {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// What a navigation run measures besides the path-following metrics (docs/design.md §5).
/// Every field is measured; one that could not be (no replan, no obstacle appeared) is absent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavMetrics {
    /// Smallest time to collision seen on the plan ahead, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_time_to_collision_s: Option<f64>,
    /// Obstacle appears → in the world model, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detection_latency_s: Option<P50Max>,
    /// Wall time of the global replans (beside the loop), ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan_ms: Option<P50P99>,
    /// CPU time of the global replans' threads, ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan_cpu_ms: Option<P50P99>,
    /// Replans whose thread's CPU time exceeded the adoption budget
    /// (`navigation.replan_latency_frames` frame periods).
    pub replan_overruns: u64,
    /// Frames at which a lockstep rig waited in wall time (not in simulated time) for a due
    /// replan.
    #[serde(default)]
    pub replan_waits: u64,
    /// Frames a real-time rig went on with the old plan because a due replan had not arrived.
    #[serde(default)]
    pub replan_late_frames: u64,
    /// Replans planned from rest because the QP had no trajectory from the moving state.
    #[serde(default)]
    pub replan_rest_fallbacks: u64,
    /// Back-away manoeuvres (inside the clearance or in contact).
    #[serde(default)]
    pub escapes: u64,
    /// Time in emergency (IAPF), s.
    #[serde(default)]
    pub emergency_s: f64,
    /// Time yielding to a moving obstacle, s.
    #[serde(default)]
    pub yield_s: f64,
    /// Compute time of each stage of the frame, ms.
    pub stage_compute_ms: std::collections::BTreeMap<String, P50P99>,
    /// 99th percentile of the whole frame's compute over every frame (survey and plan
    /// included), ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub all_frames_compute_p99_ms: Option<f64>,
    /// 99th percentile of the whole frame's CPU time (loop thread) over every frame, ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub all_frames_cpu_p99_ms: Option<f64>,
    /// IAPF local paths planned.
    pub local_paths: u64,
    /// The supervisor's final mode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_mode: Option<String>,
    /// Why it ended there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl Metrics {
    /// The metrics without the wall-clock fields, for determinism comparisons.
    pub fn without_timing(&self) -> Metrics {
        Metrics {
            frame_compute_p50_ms: 0.0,
            frame_compute_p99_ms: 0.0,
            frame_cpu_p50_ms: None,
            frame_cpu_p99_ms: None,
            navigation: self.navigation.as_ref().map(|n| NavMetrics {
                replan_ms: None,
                replan_cpu_ms: None,
                replan_overruns: 0,
                replan_waits: 0,
                replan_late_frames: 0,
                stage_compute_ms: Default::default(),
                all_frames_compute_p99_ms: None,
                all_frames_cpu_p99_ms: None,
                ..n.clone()
            }),
            ..self.clone()
        }
    }
}

/// Nearest-rank percentile `q` ∈ [0, 1] of `v` (sorted in place); 0 for an empty slice.
pub fn percentile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// Collects [`FrameSample`]s and reduces them to [`Metrics`].
#[derive(Debug, Clone, Default)]
pub struct MetricsAccumulator {
    samples: Vec<FrameSample>,
    last_t: Option<f64>,
    path_length_um: f64,
}

/// What the run was, for the metrics' header fields.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// Scenario name.
    pub scenario: String,
    /// Controller kind.
    pub controller: String,
    /// Sensor mode.
    pub sensor: String,
    /// Seed.
    pub seed: u64,
    /// Reference length, µm.
    pub reference_length_um: f64,
    /// Settling band, µm.
    pub settle_band_um: f64,
}

impl MetricsAccumulator {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one control frame.
    pub fn push(&mut self, s: FrameSample) {
        if let Some(t0) = self.last_t {
            self.path_length_um += s.course_speed_um_s * (s.t_s - t0).max(0.0);
        }
        self.last_t = Some(s.t_s);
        self.samples.push(s);
    }

    /// The samples so far.
    pub fn samples(&self) -> &[FrameSample] {
        &self.samples
    }

    /// Reduces to metrics.
    pub fn finish(
        &self,
        info: &RunInfo,
        counts: &EventCounts,
        reached_goal: bool,
        failure: Option<String>,
    ) -> Metrics {
        let s = &self.samples;
        let n = s.len();
        let mean = |it: &mut dyn Iterator<Item = f64>| {
            let (sum, k) = it.fold((0.0, 0usize), |(a, k), x| (a + x, k + 1));
            if k == 0 { 0.0 } else { sum / k as f64 }
        };
        let mean_error_um = mean(&mut s.iter().map(|x| x.e_d_um.abs()));
        let max_error_um = s.iter().map(|x| x.e_d_um.abs()).fold(0.0, f64::max);
        let tracking: Vec<&FrameSample> = s.iter().filter(|x| x.tracking).collect();
        let quarter = tracking.len() - tracking.len() * 3 / 4;
        let tail = &tracking[tracking.len() - quarter..];
        let steady_error_um = mean(&mut tail.iter().map(|x| x.e_d_um.abs()));
        let steady_heading_error_rad =
            mean(&mut tail.iter().filter_map(|x| x.e_theta_rad.map(f64::abs)));
        let steady_heading_error_1rot_rad =
            mean(&mut tail.iter().filter_map(|x| x.e_theta_1rot_rad.map(f64::abs)));
        let tracking_error_um = crate::tracking::tracking_error_um(s, info.settle_band_um);
        let mean_heading_error_rad =
            mean(&mut s.iter().filter_map(|x| x.e_theta_rad.map(f64::abs)));
        let sign0 = s.first().map(|x| x.e_d_um.signum()).unwrap_or(1.0);
        let overshoot_um = s.iter().map(|x| -sign0 * x.e_d_um).fold(0.0, f64::max);
        let band = info.settle_band_um;
        let settling_time_s = match s.iter().rposition(|x| x.e_d_um.abs() >= band) {
            None => s.first().map(|x| x.t_s),
            Some(i) if i + 1 < n => Some(s[i + 1].t_s),
            Some(_) => None,
        };
        let min_clearance_um = {
            let m = s
                .iter()
                .map(|x| x.clearance_um)
                .fold(f64::INFINITY, f64::min);
            m.is_finite().then_some(m)
        };
        let mut compute: Vec<f64> = s.iter().map(|x| x.compute_ms).collect();
        let p50 = percentile(&mut compute, 0.50);
        let p99 = percentile(&mut compute, 0.99);
        let mut cpu: Vec<f64> = s.iter().filter_map(|x| x.cpu_ms).collect();
        let (cpu50, cpu99) = if cpu.is_empty() {
            (None, None)
        } else {
            (
                Some(percentile(&mut cpu, 0.50)),
                Some(percentile(&mut cpu, 0.99)),
            )
        };
        Metrics {
            scenario: info.scenario.clone(),
            controller: info.controller.clone(),
            sensor: info.sensor.clone(),
            seed: info.seed,
            mean_error_um,
            steady_error_um,
            steady_heading_error_rad,
            steady_heading_error_1rot_rad,
            tracking_error_um,
            mean_heading_error_rad,
            max_error_um,
            overshoot_um,
            settling_time_s,
            collisions: s.iter().filter(|x| x.collision).count() as u64,
            wall_contact_frames: s.iter().filter(|x| x.wall_contact).count() as u64,
            first_contact: s.iter().find(|x| x.collision).map(|x| FirstContact {
                t_s: x.t_s,
                x_um: x.position_um[0],
                y_um: x.position_um[1],
                heading_rad: x.heading_rad,
                obstacle: None,
            }),
            min_clearance_um,
            reached_goal,
            time_s: s.last().map(|x| x.t_s).unwrap_or(0.0),
            path_length_um: self.path_length_um,
            reference_length_um: info.reference_length_um,
            emergencies: counts.emergencies,
            replans: counts.replans,
            saturation_frames: s.iter().filter(|x| x.saturated).count() as u64,
            frames: n as u64,
            tracking_frames: tracking.len() as u64,
            lost_frames: counts.lost_frames,
            no_pose_frames: counts.no_pose_frames,
            outliers: counts.outliers,
            watchdog_trips: counts.watchdog_trips,
            watchdog_frames: counts.watchdog_frames,
            frame_compute_p50_ms: p50,
            frame_compute_p99_ms: p99,
            frame_cpu_p50_ms: cpu50,
            frame_cpu_p99_ms: cpu99,
            failure,
            faults: None,
            reactions: None,
            safety: None,
            navigation: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, e_d: f64, e_th: f64) -> FrameSample {
        FrameSample {
            t_s: t,
            e_d_um: e_d,
            e_theta_rad: Some(e_th),
            e_theta_1rot_rad: Some(2.0 * e_th),
            tracking: true,
            collision: false,
            wall_contact: false,
            clearance_um: f64::INFINITY,
            position_um: [t, -t],
            heading_rad: 0.5,
            saturated: false,
            course_speed_um_s: 2.0,
            compute_ms: t,
            cpu_ms: None,
        }
    }

    fn info() -> RunInfo {
        RunInfo {
            scenario: "t".into(),
            controller: "c".into(),
            sensor: "ideal".into(),
            seed: 1,
            reference_length_um: 10.0,
            settle_band_um: 5.0,
        }
    }

    #[test]
    fn hand_computed_reduction() {
        // E_d: 30, 10, −6, 4, 2, −1, 1, 0 at t = 0..7; E_θ alternating ±0.1, ±0.02 at the end.
        let e = [30.0, 10.0, -6.0, 4.0, 2.0, -1.0, 1.0, 0.0];
        let th = [0.5, -0.3, 0.2, 0.1, -0.1, 0.05, -0.02, 0.02];
        let mut acc = MetricsAccumulator::new();
        for (i, (&d, &h)) in e.iter().zip(th.iter()).enumerate() {
            acc.push(sample(i as f64, d, h));
        }
        let m = acc.finish(&info(), &EventCounts::default(), true, None);
        assert!((m.mean_error_um - 54.0 / 8.0).abs() < 1e-12);
        assert_eq!(m.max_error_um, 30.0);
        // Last quarter of 8 tracking frames = frames 6, 7: |E_d| 1, 0; |E_θ| 0.02, 0.02.
        assert!((m.steady_error_um - 0.5).abs() < 1e-12);
        assert!((m.steady_heading_error_rad - 0.02).abs() < 1e-12);
        assert!((m.steady_heading_error_1rot_rad - 0.04).abs() < 1e-12);
        // Settled from t = 3: mean of 4, 2, 1, 1, 0.
        assert_eq!(m.tracking_error_um, Some(8.0 / 5.0));
        // Initial offset positive; the largest negative excursion is −6.
        assert_eq!(m.overshoot_um, 6.0);
        // |E_d| ≥ 5 last at t = 2 (−6): settled from t = 3.
        assert_eq!(m.settling_time_s, Some(3.0));
        // Course speed 2 µm/s over 7 s.
        assert!((m.path_length_um - 14.0).abs() < 1e-12);
        assert_eq!(m.time_s, 7.0);
        assert_eq!(m.min_clearance_um, None);
        assert_eq!(m.first_contact, None);
        // compute_ms = t: nearest-rank p50 of 0..7 is the 4th value (3), p99 the 8th (7).
        assert_eq!(m.frame_compute_p50_ms, 3.0);
        assert_eq!(m.frame_compute_p99_ms, 7.0);
    }

    #[test]
    fn never_settles_and_counts() {
        let mut acc = MetricsAccumulator::new();
        for i in 0..4 {
            let mut s = sample(i as f64, 6.0, 0.0);
            s.collision = i == 2 || i == 3;
            s.wall_contact = i == 3;
            s.saturated = i >= 2;
            s.clearance_um = 10.0 - i as f64;
            s.tracking = i != 1;
            acc.push(s);
        }
        let m = acc.finish(&info(), &EventCounts::default(), false, Some("x".into()));
        assert_eq!(m.settling_time_s, None);
        assert_eq!(m.tracking_error_um, None);
        // Frame 3 touched the wall: a collision, and a wall contact on its own.
        assert_eq!(m.collisions, 2);
        assert_eq!(m.wall_contact_frames, 1);
        // The first contact is frame 2: its time and pose.
        let c = m.first_contact.as_ref().expect("a contact");
        assert_eq!(
            (c.t_s, c.x_um, c.y_um, c.heading_rad),
            (2.0, 2.0, -2.0, 0.5)
        );
        assert_eq!(m.saturation_frames, 2);
        assert_eq!(m.min_clearance_um, Some(7.0));
        assert_eq!(m.tracking_frames, 3);
        assert_eq!(m.overshoot_um, 0.0);
    }
}
