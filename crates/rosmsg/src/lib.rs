//! helinav-rosmsg: every ROS 2 message type helinav uses (Jazzy definitions), once: serde
//! structs whose fields are those of the `.msg` files in order, with their `ros2msg` schema
//! texts and their CDR encoding (through serde, as ros2-client sends them), and the
//! conversions from helinav's data to messages ([`convert`]: metres, the world frame, sim
//! time). Used by the live ROS 2 nodes (crates/ros, over ros2-client) and by the run log
//! (`run.mcap`, profile `ros2`: schema encoding `ros2msg`, message encoding `cdr`;
//! docs/commands.md); no ROS installation.
//!
//! ```
//! use helinav_rosmsg::{PoseStamped, RosMessage, convert};
//! let m: PoseStamped = convert::pose_stamped(1.5, [1000.0, 2000.0], 0.0);
//! assert!((m.pose.position.x - 1e-3).abs() < 1e-18);
//! let bytes = m.to_cdr();
//! assert_eq!(&bytes[..4], &[0, 1, 0, 0]);
//! assert_eq!(PoseStamped::DEF.schema_name(), "geometry_msgs/msg/PoseStamped");
//! ```
#![warn(missing_docs)]

pub mod builtin;
pub mod convert;
pub mod diagnostic;
pub mod geometry;
pub mod message;
pub mod nav;
pub mod sensor;
pub mod std_msgs;

pub use builtin::{Clock, Header, Time, secs_to_nanos};
pub use convert::{CAMERA_FRAME, WORLD_FRAME};
pub use diagnostic::{DiagnosticArray, DiagnosticStatus, KeyValue};
pub use geometry::{Point, Pose, PoseStamped, Quaternion};
pub use message::{CDR_LE_HEADER, MsgDef, RosMessage};
pub use nav::{MapMetaData, OccupancyGrid, Path};
pub use sensor::{CameraInfo, Image, RegionOfInterest};
pub use std_msgs::{Empty, Float64MultiArray, MultiArrayDimension, MultiArrayLayout, StringMsg};
