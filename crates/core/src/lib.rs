//! helinav-core: the plain data every stage of helinav shares.
//!
//! Units follow docs/design.md §2: lengths in µm, time in s, angles in rad, field in mT,
//! current in A. World frame: x right, y up, origin at the workspace's lower-left corner.
//! Nothing here depends on any other helinav crate; every other crate may depend on this one.
#![warn(missing_docs)]

pub mod angle;
pub mod calibration;
pub mod capture;
pub mod gray_image;
pub mod grid8;
pub mod named_kinds;
pub mod param_table;
pub mod params;
pub mod plant;
pub mod regular_file;
pub mod rig_spec;
pub mod robot;
pub mod shape;

pub use angle::wrap_angle;
pub use calibration::Calibration;
pub use capture::CaptureRequest;
pub use plant::{Frame, FrameContent, ImageFrame, Plant, PlantError, PoseMeasurement};
pub use shape::Shape;

/// A point or vector in the world frame, µm.
pub type Vec2 = [f64; 2];
