//! The rig boundary of the loops (docs/design.md §1): what the supervisor drives ([`Rig`]: a
//! [`Plant`] that also plays coil programs) and the one place ground truth may enter, the
//! metrics' [`TruthProbe`]. The digital twin (`helinav-harness`), the ROS 2 plant
//! (`helinav-ros`) and a lab's own driver implement them.

use helinav_actuation::field_program::FieldProgram;
use helinav_core::{Plant, PlantError, Vec2};

/// A rig the loop can drive: a [`Plant`] that can also hold a rotating-field program between
/// frames (a real rig's waveform generator; the twin plays it at its physics rate).
pub trait Rig: Plant {
    /// Plays `program` until the next command.
    fn command_program(&mut self, program: &FieldProgram) -> Result<(), PlantError>;
    /// The navigation loop's state after each frame's command (a rig that publishes it, e.g.
    /// a ROS 2 node); the default ignores it. Nothing flows back into the loop.
    fn report(&mut self, _report: &crate::navigate::NavReport<'_>) {}
    /// Whether the rig's clock waits for the loop (a simulation in lockstep, whose time moves
    /// only when the loop commands it). A lockstep rig gets replans adopted at a fixed frame,
    /// so that its runs repeat bit for bit; a real-time rig (the default) never has a frame
    /// wait for one.
    fn lockstep(&self) -> bool {
        false
    }
}

/// Ground truth for the metrics only (docs/design.md §1: nothing else above the plant reads it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthSample {
    /// Plant time, s.
    pub t_s: f64,
    /// True centroid, µm.
    pub position_um: Vec2,
    /// True body heading, rad.
    pub heading_rad: f64,
    /// True course velocity averaged over N whole field rotations (`metrics.course_rotations`),
    /// µm/s.
    pub course_um_s: Vec2,
    /// The wobble-free body centre at the start and the end of that window, µm (`None` when
    /// the course is not a window average, e.g. before the window has passed): E_θ compares
    /// the course with the path's mean direction over the same window.
    pub course_window_um: Option<[Vec2; 2]>,
    /// The true course over one field rotation, µm/s.
    pub course_1rot_um_s: Vec2,
    /// The ends of the one-rotation window, µm.
    pub course_1rot_window_um: Option<[Vec2; 2]>,
    /// The true footprint overlaps a true obstacle or touches the wall (the workspace edge is
    /// an obstacle: docs/design.md §3.10).
    pub collision: bool,
    /// The true footprint touches the wall (the rig held it inside the workspace), a collision
    /// counted also on its own (`metrics.wall_contact_frames`).
    pub wall_contact: bool,
    /// True clearance, µm (∞ without obstacles).
    pub clearance_um: f64,
}

/// Reads the truth of a rig (for the metrics), once per control frame.
pub trait TruthProbe<R: ?Sized> {
    /// The truth now.
    fn sample(&mut self, rig: &R) -> TruthSample;
}
