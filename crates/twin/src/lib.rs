//! helinav-twin: the digital twin of the rig (docs/design.md §3.8, docs/physics.md): robot dynamics,
//! disturbances, world and collisions, the camera renderer, behind the `Plant` boundary.
//!
//! - [`Twin`] implements [`helinav_core::Plant`]; build it from a [`TwinConfig`].
//!   [`Twin::truth`] is the ground truth, **for metrics only**.
//! - Besides `Plant::command` (currents held for a whole camera period), the twin accepts a
//!   field program ([`Twin::command_program`], [`helinav_actuation::rotating_field_program`]):
//!   a rotating field at 8–10 Hz needs its currents updated far faster than 30 fps.
//! - The twin's coils are the *true* ones ([`calibration`]: a seeded per-coil gain and
//!   position error, docs/physics.md "Calibration is imperfect"); a controller keeps the
//!   nominal model.
//! - [`render::render`] draws a camera frame of any scene on its own (for vision tests).
//! - The robot model itself (step-out law, F(f, α), its inverse) is in
//!   [`helinav_core::robot`], shared with the controller.
//!
//! # Example
//!
//! A twin at the default parameters with the `ideal` sensor, driven for one second (30 frames)
//! by an 8 Hz, 10 mT field rotating about +x, through the [`helinav_core::Plant`] boundary:
//! the robot swims ≈ F(8 Hz) ≈ 19.7 µm along +x.
//!
//! ```
//! use helinav_actuation::{rotating_field_program, world_um_to_m};
//! use helinav_core::{FrameContent, Plant};
//! use helinav_twin::{CameraParams, SensorKind, Twin, TwinConfig};
//!
//! let config = TwinConfig {
//!     camera: CameraParams { sensor: SensorKind::Ideal, ..CameraParams::default() },
//!     start: [300.0, 600.0],
//!     seed: 7,
//!     ..TwinConfig::default()
//! };
//! let mut twin = Twin::new(config)?;
//! let start = twin.truth().body_center_um;
//! // Eq. 23 as a coil program (heading 0, pitch 0, 10 mT, 8 Hz, from t = 0 at phase 0, coil
//! // lag 10 ms compensated).
//! let p_m = world_um_to_m(start, twin.config().world.center_um(), 0.0); // centre = dish centre
//! let sys = twin.coil_system();
//! let cmd = rotating_field_program(sys, &p_m, 0.0, 0.0, 10.0, 8.0, 0.0, 0.0, 0.010)?;
//! twin.command_program(&cmd.program)?;
//! let mut last_pose = None;
//! for k in 0..30 {
//!     let frame = twin.next_frame()?;
//!     assert_eq!(frame.index, k);
//!     if let FrameContent::Pose(p) = frame.content {
//!         last_pose = Some(p);
//!     }
//! }
//! assert!((twin.time_s() - 1.0).abs() < 1e-9);
//! let moved = twin.truth().body_center_um[0] - start[0];
//! assert!(moved > 15.0 && moved < 22.0, "moved {moved} µm");
//! // The sensor sees the robot one frame late, with 0.3 px of noise.
//! let seen = last_pose.expect("a pose");
//! assert!((seen.x_um - twin.truth().position_um[0]).abs() < 3.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod calibration;
pub mod disturbance;
pub mod footprint;
pub mod render;
pub mod safety;
pub mod twin;
pub mod world;

pub use calibration::draw_calibration_error;
pub use footprint::Footprint;
pub use helinav_core::rig_spec::faults;
pub use helinav_core::rig_spec::{
    CameraParams, DisturbanceParams, FaultCounts, FaultSpec, KT_J, ScaledDisturbances, SensorKind,
};
pub use render::{Region, RobotPose, Scene, render, render_binned};
pub use safety::{SafetyCounts, SafetyMonitor};
pub use twin::{MAX_PHYSICS_STEP_S, Truth, Twin, TwinConfig, TwinError};
pub use world::{Contact, Event, Trigger, World, WorldMap};
