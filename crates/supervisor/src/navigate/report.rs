//! What the navigation loop tells its rig each frame, after the command (docs/design.md §3.9):
//! the estimate, the mode, the path being followed, the map and the commanded field. A rig
//! that publishes the loop's state (a ROS 2 node) reads it through
//! [`crate::rig::Rig::report`]; the loop never reads anything back from it, so a report
//! cannot change a decision.

use super::mode::NavMode;
use helinav_actuation::FieldProgram;
use helinav_core::Vec2;
use helinav_planning::OccupancyGrid;
use helinav_vision::RobotEstimate;

/// One frame's state of the navigation loop.
#[derive(Debug, Clone, Copy)]
pub struct NavReport<'a> {
    /// Plant time of the frame's command, s.
    pub t_s: f64,
    /// Capture time of the frame the estimate came from, s.
    pub frame_t_s: f64,
    /// The robot estimate of this frame (`None`: no valid pose this frame).
    pub pose: Option<&'a RobotEstimate>,
    /// The mode after this frame's step.
    pub mode: NavMode,
    /// Why the mode last changed (the stop reason in a terminal mode).
    pub reason: Option<&'a str>,
    /// The path being followed (global plan, rejoin or local path), µm; `None` before the
    /// first plan.
    pub path_um: Option<&'a [Vec2]>,
    /// Bumped whenever `path_um` is replaced.
    pub path_version: u64,
    /// The map of known obstacles (blocked cells, not inflated).
    pub map: &'a OccupancyGrid,
    /// Bumped whenever the map changes.
    pub map_version: u64,
    /// The field program commanded for the coming frame (coil currents, A).
    pub program: &'a FieldProgram,
    /// The program was scaled down to the current limit.
    pub saturated: bool,
}
