//! helinav-control: path following for helical microrobots (paper Sections II-B and III-C).
//!
//! - [`ReferencePath`] and [`PathProgress`]: the reference path, arc-length parameterised, with
//!   monotone segment progress, signed cross-track error E_d (eq. 2), path direction γ and the
//!   look-ahead point at L = 2·R_min (eq. 17).
//! - [`heading`]: the yaw error E_θ (eq. 3).
//! - [`eso`]: the linear extended state observer (eq. 15) in discrete time.
//! - [`plos`], [`pid`], [`blend`], [`ilos`]: the guidance laws (eqs. 18–20, and an outside
//!   baseline, integral LOS).
//! - [`speed`]: the velocity-space compensation of eq. 21 and the frequency mapping (eq. 1
//!   inverted, never above step-out).
//! - [`PathFollower`]: one camera frame in ([`Observation`]), one field command out
//!   ([`Command`]); [`make_controller`] builds the named controllers from [`ControllerParams`].
//!
//! Units (docs/design.md §2): µm, s, rad, Hz; world frame x right, y up; headings from +x, CCW.
//! Control runs on real hardware too: this crate depends on `helinav-core` only.
//!
//! # Example
//!
//! One step of the paper's controller (`plos-pid-eso`, the default) on a straight path along
//! +x, for a robot 20 µm left of it: the command turns right, toward the path, at a frequency
//! below step-out.
//!
//! ```
//! use helinav_control::{ControllerParams, Observation, PathProgress, ReferencePath, make_controller};
//! use helinav_core::robot::RobotParams;
//!
//! let path = ReferencePath::polyline(&[[0.0, 0.0], [1000.0, 0.0]])?;
//! let mut progress = PathProgress::new(path);
//! let robot = RobotParams::default();
//! let mut controller = make_controller(&ControllerParams::default(), &robot, 10.0)?; // 10 mT
//! assert_eq!(controller.name(), "plos-pid-eso");
//!
//! let obs = Observation { t_s: 0.0, position_um: [100.0, 20.0], heading_rad: Some(0.0) };
//! let cmd = controller.step(&mut progress, &obs, 1.0 / 30.0);
//! assert!((controller.info().cross_track_um - 20.0).abs() < 1e-9); // E_d > 0: left (eq. 2)
//! assert!(cmd.heading_rad < 0.0); // θ_C turns right, toward the path
//! assert!(cmd.frequency_hz > 0.0 && cmd.frequency_hz < 10.0); // below f_so = 10 Hz
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod blend;
pub mod eso;
pub mod follower;
pub mod guidance;
pub mod heading;
pub mod ilos;
pub mod lowpass;
pub mod params;
pub mod path;
pub mod pid;
pub mod plos;
pub mod progress;
pub mod speed;

pub use follower::{
    Command, EsoInput, Follower, FollowerSettings, HeadingSource, Observation, PathFollower,
    StepInfo,
};
pub use helinav_core::params::ParamError;
pub use params::{ControllerKind, ControllerParams, make_controller};
pub use path::{PathError, ReferencePath};
pub use progress::{DEFAULT_WINDOW_UM, PathProgress, Projection};
