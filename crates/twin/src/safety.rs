//! The rig's safety monitor (docs/design.md §3.9): invariants checked on the twin's side of
//! the `Plant` boundary at every physics step. It may read the truth (it is the monitor, not
//! the controller); nothing above the boundary reads it back.
//!
//! Invariants:
//! - **current limit**: every commanded set-point |I_k| ≤ `actuation.max_current_a` (+1 nA);
//! - **finite command**: no NaN or infinite number in a command (the command is refused as
//!   well, and counted here);
//! - **watchdog deadline**: once the rig has delivered a frame captured more than
//!   `supervisor.watchdog_s` after the last frame that carried content (an image or a pose),
//!   every set-point is 0 from the next command on, until content is delivered again;
//! - **workspace**: the robot's footprint stays inside the workspace (1 nm slack);
//! - **no collision in a successful run**: counted here per camera period (the twin's contact
//!   check runs at the camera rate), judged by the harness against the run's outcome.

pub use helinav_core::rig_spec::SafetyCounts;

/// Slack on the current limit, A.
pub const LIMIT_SLACK_A: f64 = 1e-9;

/// The monitor's state.
#[derive(Debug, Clone, Default)]
pub struct SafetyMonitor {
    counts: SafetyCounts,
    /// Capture time of the last delivered frame with content, s.
    last_content_s: Option<f64>,
    /// Deadline passed at the last delivery.
    due: bool,
    /// The deadline applies to the commands given after the delivery that made it due.
    armed: bool,
}

impl SafetyMonitor {
    /// A fresh monitor.
    pub fn new() -> Self {
        Self::default()
    }

    /// The counts so far.
    pub fn counts(&self) -> SafetyCounts {
        self.counts
    }

    /// A command arrived; `finite` says whether every number in it was finite.
    pub fn on_command(&mut self, finite: bool) {
        if !finite {
            self.counts.nan_commands += 1;
        }
        // Commands given after a due delivery must be zero.
        self.armed = self.due;
    }

    /// A frame captured at `capture_s` (s) was delivered, with content or lost.
    pub fn on_delivery(&mut self, capture_s: f64, content: bool, watchdog_s: f64) {
        if content {
            self.last_content_s = Some(capture_s);
            self.due = false;
            self.armed = false;
            return;
        }
        let since = capture_s - self.last_content_s.unwrap_or(0.0);
        if since > watchdog_s && !self.due {
            self.due = true;
            self.counts.watchdog_deadlines += 1;
        }
    }

    /// One physics step: the commanded set-points (A), the limit (A), and whether the
    /// footprint lies inside the workspace.
    pub fn on_step(&mut self, setpoints_a: &[f64], limit_a: f64, inside: bool) {
        let c = &mut self.counts;
        c.steps_checked += 1;
        if setpoints_a
            .iter()
            .any(|i| i.is_nan() || i.abs() > limit_a + LIMIT_SLACK_A)
        {
            c.limit_violations += 1;
        }
        if self.armed && setpoints_a.iter().any(|&i| i != 0.0) {
            c.watchdog_violations += 1;
        }
        if !inside {
            c.workspace_violations += 1;
        }
    }

    /// One camera period ended with the footprint overlapping an obstacle or touching a wall
    /// (a collision), or not.
    pub fn on_contact(&mut self, collision: bool) {
        if collision {
            self.counts.collision_frames += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_invariant_fires_on_its_violation_only() {
        let mut m = SafetyMonitor::new();
        m.on_command(true);
        m.on_step(&[2.5, -2.5, 0.0], 2.5, true);
        assert_eq!(m.counts().violations(), 0);
        m.on_step(&[2.5 + 1e-6, 0.0], 2.5, true);
        assert_eq!(m.counts().limit_violations, 1);
        m.on_step(&[f64::NAN], 2.5, true);
        assert_eq!(
            m.counts().limit_violations,
            2,
            "NaN is not within the limit"
        );
        m.on_command(false);
        assert_eq!(m.counts().nan_commands, 1);
        m.on_step(&[0.0], 2.5, false);
        assert_eq!(m.counts().workspace_violations, 1);
        // Watchdog 0.5 s: content at 0; lost frames at 0.4, 0.6 → due at 0.6.
        m.on_delivery(0.0, true, 0.5);
        m.on_delivery(0.4, false, 0.5);
        m.on_command(true);
        m.on_step(&[1.0], 2.5, true);
        assert_eq!(m.counts().watchdog_violations, 0, "not due yet");
        m.on_delivery(0.6, false, 0.5);
        assert_eq!(m.counts().watchdog_deadlines, 1);
        // The step before the next command still plays the old command: not judged.
        m.on_step(&[1.0], 2.5, true);
        assert_eq!(m.counts().watchdog_violations, 0);
        m.on_command(true);
        m.on_step(&[0.0; 3], 2.5, true);
        assert_eq!(m.counts().watchdog_violations, 0);
        m.on_step(&[0.0, 0.1], 2.5, true);
        assert_eq!(m.counts().watchdog_violations, 1);
        // Content again: released.
        m.on_delivery(0.7, true, 0.5);
        m.on_command(true);
        m.on_step(&[1.0], 2.5, true);
        assert_eq!(m.counts().watchdog_violations, 1);
    }
}
