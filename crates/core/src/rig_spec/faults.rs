//! Faults of the rig (`[faults]` in a scenario, docs/design.md §4): what goes wrong in the
//! camera, the link, the coils and the world during a run, as plain data, and what the rig
//! counts of them. The twin injects them (it is the rig); only their effects cross the `Plant`
//! boundary: lost, corrupted, displaced or late
//! frames, coil currents that do not follow their set-points (seen in
//! `Plant::measured_currents_a`), obstacles that appear in the images.
//!
//! Every random draw comes from the twin's own fault stream, derived from the run's seed and
//! independent of its physics and camera streams: a scenario without faults runs bit-for-bit
//! as before, and the same scenario and seed inject the same faults.
//!
//! | key | effect |
//! |---|---|
//! | `drop_rate` | each frame is lost with this probability (≤ 0.3) |
//! | `corrupt_rate` | each frame's image gets Gaussian pixel noise (σ = 60 gray levels) and three white 6-px stripes (an ideal pose gets 30 µm of noise) |
//! | `outlier_rate` | each frame shows the robot displaced by `outlier_jump_um` in a random direction (a jump) |
//! | `latency_spike_rate` | each frame a spike begins with this probability: for `latency_spike_length` frames the frames arrive `latency_spike_frames` periods later than usual (the link stalls, then delivers late; at the end it skips ahead) |
//! | `coil_fail = { coil, at_s }` | the coil's circuit opens at `at_s`: its current is 0 whatever its set-point |
//! | `coil_stuck = { coil, at_s, current_a }` | the coil's amplifier holds `current_a` from `at_s` whatever its set-point |
//! | `obstacle_on_robot = { at_s, radius_um }` | a disc appears centred on the robot at `at_s` |
//! | `goal_unreachable = { at_s }` | a closed square wall appears around the goal at `at_s` |
//! | `camera_stop = { at_s }` | every frame captured from `at_s` on is lost |

use crate::params::ParamError;
use crate::{Shape, Vec2};
use serde::{Deserialize, Serialize};

/// Largest accepted `drop_rate`, `corrupt_rate`, `outlier_rate`.
pub const MAX_FRAME_FAULT_RATE: f64 = 0.3;

/// Standard deviation of the twin's coil current monitor, A (docs/physics.md defines none: a
/// 12-bit monitor over ±10 A reads to ≈ 5 mA) [assume].
pub const CURRENT_MONITOR_NOISE_A: f64 = 0.005;

/// Half the inner side of the wall that `goal_unreachable` builds around the goal, µm.
pub const GOAL_WALL_HALF_UM: f64 = 70.0;

/// Thickness of that wall, µm.
pub const GOAL_WALL_THICKNESS_UM: f64 = 30.0;

/// A coil whose circuit opens.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilFailSpec {
    /// Coil number, 1–8.
    pub coil: usize,
    /// When it opens, s.
    pub at_s: f64,
}

/// A coil whose amplifier sticks at one current.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilStuckSpec {
    /// Coil number, 1–8.
    pub coil: usize,
    /// When it sticks, s.
    pub at_s: f64,
    /// The current it holds, A (within the current limit).
    pub current_a: f64,
}

/// An obstacle that appears on top of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleOnRobotSpec {
    /// When it appears, s.
    pub at_s: f64,
    /// Its radius, µm (default 40).
    #[serde(default = "default_on_robot_radius")]
    pub radius_um: f64,
}

fn default_on_robot_radius() -> f64 {
    40.0
}

/// Something that happens once, at a time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtSpec {
    /// When, s.
    pub at_s: f64,
}

/// Largest accepted `latency_spike_rate`.
pub const MAX_LATENCY_SPIKE_RATE: f64 = 0.1;

crate::param_table! {
    /// `[faults]` in a scenario file: every fault is off by default.
    #[derive(Debug, Clone, PartialEq)]
    pub struct FaultSpec in "faults" {
        /// Fault: each frame is lost with this probability (≤ 0.3).
        pub drop_rate: f64 = 0.0, "", range(0.0 <= x <= MAX_FRAME_FAULT_RATE);
        /// Fault: each frame's image gets pixel noise and white stripes with this probability.
        /// At most 0.3.
        pub corrupt_rate: f64 = 0.0, "", range(0.0 <= x <= MAX_FRAME_FAULT_RATE);
        /// Fault: each frame shows the robot displaced by `outlier_jump_um` with this
        /// probability. At most 0.3.
        pub outlier_rate: f64 = 0.0, "", range(0.0 <= x <= MAX_FRAME_FAULT_RATE);
        /// Fault: the outliers' displacement.
        pub outlier_jump_um: f64 = 150.0, "µm", range(0.0 < x <= 10_000.0);
        /// Fault: each frame a latency spike begins with this probability. At most 0.1.
        pub latency_spike_rate: f64 = 0.0, "", range(0.0 <= x <= MAX_LATENCY_SPIKE_RATE);
        /// Fault: the extra delay during a latency spike.
        pub latency_spike_frames: u32 = 3, "frames", range(1 <= x <= 10);
        /// Fault: how long a latency spike lasts.
        pub latency_spike_length: u32 = 10, "frames", range(1 <= x <= 300);
        /// A coil that opens (no default: absent, no coil fails).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub coil_fail: Option<CoilFailSpec> = None, "";
        /// A coil that sticks (no default: absent).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub coil_stuck: Option<CoilStuckSpec> = None, "";
        /// An obstacle that appears on the robot (no default: absent).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub obstacle_on_robot: Option<ObstacleOnRobotSpec> = None, "";
        /// A wall that closes around the goal, navigate mode (no default: absent).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub goal_unreachable: Option<AtSpec> = None, "";
        /// The camera stops delivering (no default: absent).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub camera_stop: Option<AtSpec> = None, "";
    }
}

fn check_time(key: &str, t: f64) -> Result<(), ParamError> {
    if !(t.is_finite() && (0.0..=86_400.0).contains(&t)) {
        return Err(ParamError::new(
            key,
            format!("must be in [0, 86400] s, got {t}"),
        ));
    }
    Ok(())
}

fn check_coil(key: &str, c: usize, coil_count: usize) -> Result<(), ParamError> {
    if !(1..=coil_count).contains(&c) {
        return Err(ParamError::new(
            key,
            format!("coil {c} does not exist (coils are numbered 1–{coil_count})"),
        ));
    }
    Ok(())
}

impl FaultSpec {
    /// True when no fault is injected.
    pub fn is_empty(&self) -> bool {
        self.drop_rate == 0.0
            && self.corrupt_rate == 0.0
            && self.outlier_rate == 0.0
            && self.latency_spike_rate == 0.0
            && self.coil_fail.is_none()
            && self.coil_stuck.is_none()
            && self.obstacle_on_robot.is_none()
            && self.goal_unreachable.is_none()
            && self.camera_stop.is_none()
    }

    /// Checks every key (the error names it, `faults.…`): each scalar key's declared range,
    /// then the optional faults; `max_current_a` (A) bounds a stuck coil's current, and coils
    /// are numbered 1 to `coil_count`.
    pub fn validate(&self, max_current_a: f64, coil_count: usize) -> Result<(), ParamError> {
        self.check_ranges()?;
        if let Some(c) = &self.coil_fail {
            check_coil("faults.coil_fail.coil", c.coil, coil_count)?;
            check_time("faults.coil_fail.at_s", c.at_s)?;
        }
        if let Some(c) = &self.coil_stuck {
            check_coil("faults.coil_stuck.coil", c.coil, coil_count)?;
            check_time("faults.coil_stuck.at_s", c.at_s)?;
            if !(c.current_a.is_finite() && c.current_a.abs() <= max_current_a) {
                return Err(ParamError::new(
                    "faults.coil_stuck.current_a",
                    format!(
                        "must be within the current limit ±{max_current_a} A, got {}",
                        c.current_a
                    ),
                ));
            }
            if self.coil_fail.is_some_and(|f| f.coil == c.coil) {
                return Err(ParamError::new(
                    "faults.coil_stuck.coil",
                    "the same coil cannot both fail open and stick",
                ));
            }
        }
        if let Some(o) = &self.obstacle_on_robot {
            check_time("faults.obstacle_on_robot.at_s", o.at_s)?;
            if !(o.radius_um.is_finite() && o.radius_um > 0.0 && o.radius_um <= 1000.0) {
                return Err(ParamError::new(
                    "faults.obstacle_on_robot.radius_um",
                    format!("must be in (0, 1000] µm, got {}", o.radius_um),
                ));
            }
        }
        if let Some(g) = &self.goal_unreachable {
            check_time("faults.goal_unreachable.at_s", g.at_s)?;
        }
        if let Some(c) = &self.camera_stop {
            check_time("faults.camera_stop.at_s", c.at_s)?;
        }
        Ok(())
    }
}

/// The closed square wall around `goal` (four rectangles, µm) that `goal_unreachable` adds.
pub fn goal_wall(goal: Vec2) -> [Shape; 4] {
    let (a, t) = (GOAL_WALL_HALF_UM, GOAL_WALL_THICKNESS_UM);
    let [x, y] = goal;
    [
        // Bottom and top span the whole outer width; left and right fill between them.
        Shape::Rect {
            min: [x - a - t, y - a - t],
            max: [x + a + t, y - a],
        },
        Shape::Rect {
            min: [x - a - t, y + a],
            max: [x + a + t, y + a + t],
        },
        Shape::Rect {
            min: [x - a - t, y - a],
            max: [x - a, y + a],
        },
        Shape::Rect {
            min: [x + a, y - a],
            max: [x + a + t, y + a],
        },
    ]
}

/// What the twin injected during a run (`metrics.json` `faults`), counted by the rig itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct FaultCounts {
    /// Frames lost by `drop_rate`.
    pub dropped_frames: u64,
    /// Frames corrupted.
    pub corrupted_frames: u64,
    /// Frames showing a displaced robot.
    pub outliers_injected: u64,
    /// Latency spikes begun.
    pub latency_spikes: u64,
    /// Frames delivered late or stalled by a spike.
    pub late_frames: u64,
    /// Frames lost because the camera had stopped.
    pub camera_stopped_frames: u64,
    /// Coils that opened.
    pub coil_failures_injected: u64,
    /// Coils that stuck.
    pub coil_sticks_injected: u64,
    /// Obstacles that appeared on the robot.
    pub obstacles_on_robot: u64,
    /// Walls that closed around the goal.
    pub goals_enclosed: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_key() {
        let bad = |f: FaultSpec| f.validate(2.5, 8).unwrap_err().key;
        let mut f = FaultSpec {
            drop_rate: 0.31,
            ..Default::default()
        };
        assert_eq!(bad(f.clone()), "faults.drop_rate");
        f.drop_rate = 0.3;
        assert!(f.validate(2.5, 8).is_ok());
        f.corrupt_rate = f64::NAN;
        assert_eq!(bad(f.clone()), "faults.corrupt_rate");
        f.corrupt_rate = 0.0;
        f.coil_stuck = Some(CoilStuckSpec {
            coil: 3,
            at_s: 1.0,
            current_a: 2.6,
        });
        assert_eq!(bad(f.clone()), "faults.coil_stuck.current_a");
        f.coil_stuck = Some(CoilStuckSpec {
            coil: 9,
            at_s: 1.0,
            current_a: 1.0,
        });
        assert_eq!(bad(f.clone()), "faults.coil_stuck.coil");
        f.coil_stuck = None;
        f.camera_stop = Some(AtSpec { at_s: -1.0 });
        assert_eq!(bad(f.clone()), "faults.camera_stop.at_s");
        f.camera_stop = None;
        f.latency_spike_frames = 0;
        assert_eq!(bad(f), "faults.latency_spike_frames");
    }

    #[test]
    fn the_goal_wall_is_closed() {
        // Every point on a circle of radius between the inner half-side and the outer corner
        // distance, sampled densely, crosses a wall somewhere: walk outward along 360 rays and
        // check each ray meets a rectangle (so no straight escape exists).
        let g = [500.0, 400.0];
        let walls = goal_wall(g);
        for k in 0..360 {
            let th = (k as f64).to_radians();
            let hit = (0..400).any(|i| {
                let r = i as f64 * 0.5;
                let p = [g[0] + r * th.cos(), g[1] + r * th.sin()];
                walls.iter().any(|w| w.signed_distance(p) <= 0.0)
            });
            assert!(hit, "ray at {k}° escapes");
        }
        // The goal itself is free, at the inner half-side from the wall.
        let d = walls
            .iter()
            .map(|w| w.signed_distance(g))
            .fold(f64::INFINITY, f64::min);
        assert!((d - GOAL_WALL_HALF_UM).abs() < 1e-9, "{d}");
    }
}
