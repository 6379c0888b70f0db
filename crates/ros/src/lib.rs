//! helinav-ros: ROS 2 nodes on both sides of the `Plant` boundary (docs/design.md §1), through
//! ros2-client over RustDDS, without a ROS installation (docs/ros.md).
//!
//! - the message types on the wire and the conversions from helinav's data (metres, the
//!   world frame, sim time) are [`helinav_rosmsg`]'s, shared with the run log `run.mcap`;
//! - [`protocol`]: the rig protocol's vector layouts, and a camera frame from its messages;
//! - [`node`]: nodes, topic names, QoS, localhost-only DDS;
//! - [`plant`]: [`RosPlant`], the `Plant` over the rig protocol, and its truth probe;
//! - [`rig`]: the twin as the rig-side node;
//! - [`navigate`]: the supervisor as a ROS 2 node;
//! - [`cli`]: the `helinav ros …` subcommands.
#![warn(missing_docs)]

pub mod cli;
pub mod navigate;
pub mod node;
pub mod plant;
pub mod protocol;
pub mod rig;

pub use node::{NetOptions, RosError};
pub use plant::{RosPlant, RosPlantConfig, RosTruth};
