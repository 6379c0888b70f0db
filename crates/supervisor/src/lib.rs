//! helinav-supervisor: the supervisor's loops that close the loop through a rig (docs/design.md
//! §1, §3.9, §5): follow mode ([`follow`]) and navigation ([`navigate`]), the per-frame steps
//! they share, the reactions to faults, the metrics and the per-frame log. A rig is anything
//! that implements [`rig::Rig`] (the digital twin in `helinav-harness`, a ROS 2 plant in
//! `helinav-ros`, a lab's own driver); this crate links no simulator. [`parts`] builds the
//! loops' settings and components from a scenario (`helinav-scenario`).
#![warn(missing_docs)]

pub mod capture_log;
pub mod coil_monitor;
pub mod cpu_clock;
pub mod follow;
pub mod followed_path;
pub mod frame_steps;
pub mod geometry;
pub mod heading_floor;
pub mod log;
pub mod loop_core;
pub mod metrics;
pub mod navigate;
pub mod parts;
pub mod reactions;
pub mod rig;
pub mod tracking;

pub use followed_path::FollowedPath;
pub use loop_core::{LoopCore, LoopSettings};
pub use parts::{LoopParts, RunError};
pub use rig::{Rig, TruthProbe, TruthSample};
