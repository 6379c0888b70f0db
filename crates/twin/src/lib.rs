//! helinav-twin: the digital twin of the rig (SPEC.md §3.8, PHYSICS.md): robot dynamics,
//! disturbances, world and collisions, the camera renderer, behind the `Plant` boundary.
//!
//! - [`Twin`] implements [`helinav_core::Plant`]; build it from a [`TwinConfig`].
//!   [`Twin::truth`] is the ground truth, **for metrics only**.
//! - Besides `Plant::command` (currents held for a whole camera period), the twin accepts a
//!   current waveform ([`Twin::command_waveform`], [`waveform::rotating_field_waveform`]):
//!   a rotating field at 8–10 Hz needs its currents updated far faster than 30 fps.
//! - [`render::render`] draws a camera frame of any scene on its own (for vision tests).
//! - The robot model itself (step-out law, F(f, α), its inverse) is in
//!   [`helinav_core::robot`], shared with the controller.
#![warn(missing_docs)]

pub mod disturbance;
pub mod footprint;
pub mod params;
pub mod render;
pub mod twin;
pub mod waveform;
pub mod world;

pub use footprint::Footprint;
pub use params::{CameraParams, DisturbanceParams, KT_J, SensorKind};
pub use render::{Region, RobotPose, Scene, render, render_binned};
pub use twin::{MAX_PHYSICS_STEP_S, Truth, Twin, TwinConfig, TwinError};
pub use waveform::{CoilWaveform, rotating_field_waveform};
pub use world::{Contact, Event, MapGrid, World};
