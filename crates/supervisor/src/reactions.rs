//! The supervisor's reactions to faults (docs/design.md §3.9), shared by the follow and the
//! navigation loops; each is counted (`metrics.json` `reactions`).
//!
//! - **Coil faults**: after every frame the [`CoilMonitor`] compares the commanded and the
//!   measured currents; a declared fault is taken out of the allocation ([`CoilHealth`]) and
//!   the run continues; when the remaining coils cannot make a 3-D field: safe stop.
//! - **Camera stopped**: no valid pose for `supervisor.watchdog_s` + [`CAMERA_STOP_GRACE_S`]:
//!   the watchdog has held the coils off for that long and the camera has not come back: safe
//!   stop (the watchdog alone would wait for ever).
//! - **Obstacle on the robot** (navigate mode): the robot's estimated position lies inside a
//!   mapped obstacle: safe stop (no motion can be planned out of it without touching it).
//! - Lost, corrupted, outlier and late frames need no reaction of their own: the tracker
//!   rejects what does not fit and the controller coasts (counted in the frame counts).

use crate::coil_monitor::{CoilFault, CoilHealth, CoilMonitor};
use helinav_actuation::params::ActuationParams;
use helinav_actuation::{CoilSystem, FieldProgram};
use serde::{Deserialize, Serialize};

/// How long past the watchdog time without a pose the supervisor gives up, s [assume].
pub const CAMERA_STOP_GRACE_S: f64 = 2.0;

/// The reactions of one run (`metrics.json` `reactions`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Reactions {
    /// Coil faults declared from the measured currents.
    pub coil_faults_detected: u64,
    /// What was declared, and when (s).
    pub coil_faults: Vec<(f64, String)>,
    /// Allocations re-planned without a faulty coil.
    pub reallocations: u64,
    /// Frames the controller coasted (no pose).
    pub coasted_frames: u64,
    /// Measurements the tracker rejected as outliers.
    pub outliers_rejected: u64,
    /// Watchdog trips (coils off).
    pub watchdog_trips: u64,
    /// Global replans.
    pub replans: u64,
    /// Safe stops (0 or 1).
    pub safe_stops: u64,
    /// Why the run was stopped safely.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safe_stop_reason: Option<String>,
}

/// The reaction state of one run.
#[derive(Debug, Clone)]
pub struct FaultSupervisor {
    monitor: CoilMonitor,
    health: CoilHealth,
    last_program: FieldProgram,
    last_t0_s: f64,
    last_pose_s: f64,
    watchdog_s: f64,
    /// The counts.
    pub reactions: Reactions,
}

impl FaultSupervisor {
    /// For the coils of `params` / `system` and the watchdog time `watchdog_s` (s).
    pub fn new(params: &ActuationParams, system: &CoilSystem, watchdog_s: f64) -> Self {
        FaultSupervisor {
            monitor: CoilMonitor::new(params),
            health: CoilHealth::new(params, system),
            last_program: FieldProgram::off(0.0),
            last_t0_s: 0.0,
            last_pose_s: 0.0,
            watchdog_s,
            reactions: Reactions::default(),
        }
    }

    /// The coils the allocator uses now.
    pub fn health(&self) -> &CoilHealth {
        &self.health
    }

    /// The program just commanded (it plays from its `t0_s`).
    pub fn commanded(&mut self, program: &FieldProgram) {
        self.last_program = *program;
        self.last_t0_s = program.t0_s;
    }

    /// After a frame period of `period_s` (s) at plant time `now_s` (s): checks the measured
    /// currents. Returns a safe-stop reason when the remaining coils cannot make the field.
    pub fn check_coils(
        &mut self,
        measured_a: Option<Vec<f64>>,
        period_s: f64,
        now_s: f64,
    ) -> Option<String> {
        let m = measured_a?;
        let t0 = self.last_t0_s;
        let faults: Vec<CoilFault> = self.monitor.observe(&self.last_program, t0, period_s, &m);
        for f in faults {
            self.reactions.coil_faults_detected += 1;
            self.reactions.coil_faults.push((now_s, f.to_string()));
            match self.health.exclude(f) {
                Ok(()) => self.reactions.reallocations += 1,
                Err(e) => return Some(e),
            }
        }
        None
    }

    /// A frame at `t_s` (s) with or without a pose. Returns a safe-stop reason when the camera
    /// has delivered no pose for the watchdog time plus the grace time.
    pub fn check_camera(&mut self, pose: bool, t_s: f64) -> Option<String> {
        if pose {
            self.last_pose_s = t_s;
            return None;
        }
        let since = t_s - self.last_pose_s;
        (since > self.watchdog_s + CAMERA_STOP_GRACE_S).then(|| {
            format!(
                "camera: no valid pose for {since:.2} s (watchdog {:.2} s + {CAMERA_STOP_GRACE_S} s)",
                self.watchdog_s
            )
        })
    }

    /// The reactions, with the loop's own counts (coasting, outliers, watchdog, replans).
    pub fn finish(&self, counts: &crate::metrics::EventCounts) -> Reactions {
        Reactions {
            coasted_frames: counts.no_pose_frames,
            outliers_rejected: counts.outliers,
            watchdog_trips: counts.watchdog_trips,
            replans: counts.replans,
            ..self.reactions.clone()
        }
    }

    /// Records a safe stop (once).
    pub fn stop(&mut self, reason: &str) {
        if self.reactions.safe_stop_reason.is_none() {
            self.reactions.safe_stops = 1;
            self.reactions.safe_stop_reason = Some(reason.to_string());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_check_fires_after_the_grace_time_only() {
        let p = ActuationParams::default();
        let sys = CoilSystem::new(&p).unwrap();
        let mut f = FaultSupervisor::new(&p, &sys, 0.5);
        assert!(f.check_camera(true, 1.0).is_none());
        assert!(f.check_camera(false, 3.5).is_none(), "2.5 s: not beyond");
        let r = f.check_camera(false, 3.51).expect("beyond 2.5 s");
        assert!(r.starts_with("camera"), "{r}");
        assert!(f.check_camera(true, 3.6).is_none());
    }
}
