//! helinav-twin: the digital twin of the rig (SPEC.md §3.8, PHYSICS.md): robot dynamics,
//! disturbances, world and collisions, the camera renderer, behind the `Plant` boundary.
#![warn(missing_docs)]

pub mod footprint;
pub mod params;

pub use params::{CameraParams, DisturbanceParams, KT_J, SensorKind};
