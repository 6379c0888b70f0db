//! helinav-rosmsg: the ROS 2 message types helinav logs (Jazzy definitions) and a CDR encoder,
//! with no ROS installation and no dependencies. Used by the run logs (`run.mcap`, profile
//! `ros2`: schema encoding `ros2msg`, message encoding `cdr`; docs/commands.md) and by tests
//! that compare other serialisers' bytes.
//!
//! ```
//! use helinav_rosmsg::{Header, Pose, PoseStamped, RosMessage};
//! let m = PoseStamped { header: Header::new(1.5, "world"), pose: Pose::planar(1e-3, 2e-3, 0.0) };
//! let bytes = m.to_cdr();
//! assert_eq!(&bytes[..4], &[0, 1, 0, 0]);
//! assert_eq!(PoseStamped::DEF.schema_name(), "geometry_msgs/msg/PoseStamped");
//! ```
#![warn(missing_docs)]

pub mod builtin;
pub mod cdr;
pub mod geometry;
pub mod message;
pub mod nav;
pub mod sensor;
pub mod std_msgs;

pub use builtin::{Header, Time, secs_to_nanos};
pub use cdr::CdrWriter;
pub use geometry::{Point, Pose, PoseStamped, Quaternion};
pub use message::{MsgDef, RosMessage};
pub use nav::{MapMetaData, OccupancyGrid, Path};
pub use sensor::{CameraInfo, Image, RegionOfInterest};
pub use std_msgs::{Float64MultiArray, MultiArrayDimension, MultiArrayLayout, StringMsg};
