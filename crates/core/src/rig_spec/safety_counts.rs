//! What a rig's safety monitor counts (`metrics.json` `safety`; docs/design.md §3.9): the
//! invariants checked on the rig's side of the `Plant` boundary at every physics step. The
//! twin's monitor is `helinav_twin::safety::SafetyMonitor`.

use serde::{Deserialize, Serialize};

/// What the monitor saw (`metrics.json` `safety`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SafetyCounts {
    /// Physics steps checked.
    pub steps_checked: u64,
    /// Steps with a commanded set-point beyond the limit.
    pub limit_violations: u64,
    /// Commands holding a NaN or an infinite number.
    pub nan_commands: u64,
    /// Steps with a non-zero set-point past the watchdog deadline.
    pub watchdog_violations: u64,
    /// Times the watchdog deadline came due (content missing for longer than the watchdog).
    pub watchdog_deadlines: u64,
    /// Steps with the footprint outside the workspace.
    pub workspace_violations: u64,
    /// Camera periods with the footprint overlapping an obstacle.
    pub collision_frames: u64,
}

impl SafetyCounts {
    /// Violations of the invariants that do not depend on the run's outcome.
    pub fn violations(&self) -> u64 {
        self.limit_violations
            + self.nan_commands
            + self.watchdog_violations
            + self.workspace_violations
    }
}
