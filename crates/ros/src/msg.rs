//! The ROS 2 (Jazzy) message types helinav puts on the wire, as serde structs whose field
//! order and types are exactly those of the `.msg` definitions: ros2-client serialises them
//! with CDR (little-endian, 4-byte encapsulation header `00 01 00 00`), so the bytes are what
//! an rclcpp node of the same type sends (docs/ros.md, "Wire format"). Field names follow the
//! `.msg` files (snake case); lengths are `u32`, as CDR sequences.

use ros2_client::{Message, MessageTypeName};
use serde::{Deserialize, Serialize};

/// A ROS message type: its package and name (DDS type `pkg::msg::dds_::Name_`).
pub trait RosType: Message + Clone + std::fmt::Debug + 'static {
    /// Package, e.g. `geometry_msgs`.
    const PACKAGE: &'static str;
    /// Type name, e.g. `PoseStamped`.
    const NAME: &'static str;
    /// The ros2-client type name.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::PACKAGE, Self::NAME)
    }
}

macro_rules! ros_type {
    ($t:ty, $pkg:literal, $name:literal) => {
        impl Message for $t {}
        impl RosType for $t {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
        }
    };
}

/// `builtin_interfaces/Time`: seconds and nanoseconds (sim time in helinav's headers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds, s.
    pub sec: i32,
    /// Nanoseconds, 0–999 999 999.
    pub nanosec: u32,
}

impl Time {
    /// The time `t_s` (s, ≥ 0) rounded to the nearest nanosecond.
    pub fn from_secs(t_s: f64) -> Time {
        let ns = (t_s.max(0.0) * 1e9).round() as i64;
        Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    /// Seconds, s.
    pub fn secs(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

/// `std_msgs/Header`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Time stamp (sim time, docs/ros.md "Time").
    pub stamp: Time,
    /// Coordinate frame, e.g. `world`.
    pub frame_id: String,
}

/// `geometry_msgs/Point`, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `geometry_msgs/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Header.
    pub header: Header,
    /// Pose.
    pub pose: Pose,
}
ros_type!(PoseStamped, "geometry_msgs", "PoseStamped");

/// `nav_msgs/Path`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// Header.
    pub header: Header,
    /// The poses, in order.
    pub poses: Vec<PoseStamped>,
}
ros_type!(Path, "nav_msgs", "Path");

/// `nav_msgs/MapMetaData`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Cell size, m/cell.
    pub resolution: f32,
    /// Width, cells.
    pub width: u32,
    /// Height, cells.
    pub height: u32,
    /// The pose of cell (0, 0)'s corner in the map frame, m.
    pub origin: Pose,
}

/// `nav_msgs/OccupancyGrid`: row-major from (0, 0) at `info.origin`, 0 free, 100 occupied,
/// −1 unknown.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Header.
    pub header: Header,
    /// Geometry.
    pub info: MapMetaData,
    /// Occupancy per cell, %.
    pub data: Vec<i8>,
}
ros_type!(OccupancyGrid, "nav_msgs", "OccupancyGrid");

/// `diagnostic_msgs/KeyValue`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct KeyValue {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `diagnostic_msgs/DiagnosticStatus`; `level` is OK = 0, WARN = 1, ERROR = 2, STALE = 3.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// Level (OK, WARN, ERROR, STALE).
    pub level: u8,
    /// Component name.
    pub name: String,
    /// Human-readable message.
    pub message: String,
    /// Hardware id.
    pub hardware_id: String,
    /// Key/values.
    pub values: Vec<KeyValue>,
}

/// `diagnostic_msgs/DiagnosticArray`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Header.
    pub header: Header,
    /// Statuses.
    pub status: Vec<DiagnosticStatus>,
}
ros_type!(DiagnosticArray, "diagnostic_msgs", "DiagnosticArray");

/// `sensor_msgs/Image`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Image {
    /// Header (stamp: capture time).
    pub header: Header,
    /// Rows, px.
    pub height: u32,
    /// Columns, px.
    pub width: u32,
    /// Pixel encoding (`mono8`).
    pub encoding: String,
    /// Big-endian pixel data (0 or 1).
    pub is_bigendian: u8,
    /// Row length, bytes.
    pub step: u32,
    /// Pixels, row-major.
    pub data: Vec<u8>,
}
ros_type!(Image, "sensor_msgs", "Image");

/// `sensor_msgs/RegionOfInterest`, full-sensor pixels.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Left column, px.
    pub x_offset: u32,
    /// Top row, px.
    pub y_offset: u32,
    /// Height, px.
    pub height: u32,
    /// Width, px.
    pub width: u32,
    /// Rectify the region.
    pub do_rectify: bool,
}

/// `sensor_msgs/CameraInfo`: here the sensor size, the binning and the captured window.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CameraInfo {
    /// Header (same stamp as its image).
    pub header: Header,
    /// Full sensor height, px.
    pub height: u32,
    /// Full sensor width, px.
    pub width: u32,
    /// Distortion model name.
    pub distortion_model: String,
    /// Distortion parameters.
    pub d: Vec<f64>,
    /// Intrinsic matrix (row-major 3×3).
    pub k: [f64; 9],
    /// Rectification matrix.
    pub r: [f64; 9],
    /// Projection matrix (row-major 3×4).
    pub p: [f64; 12],
    /// Horizontal binning.
    pub binning_x: u32,
    /// Vertical binning.
    pub binning_y: u32,
    /// The captured window, full-sensor pixels.
    pub roi: RegionOfInterest,
}
ros_type!(CameraInfo, "sensor_msgs", "CameraInfo");

/// `std_msgs/MultiArrayDimension`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Label.
    pub label: String,
    /// Size.
    pub size: u32,
    /// Stride.
    pub stride: u32,
}

/// `std_msgs/MultiArrayLayout`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// Dimensions.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of data.
    pub data_offset: u32,
}

/// `std_msgs/Float64MultiArray` (helinav's vector messages; layouts in docs/ros.md).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// Layout (one dimension labelled with the message's layout name).
    pub layout: MultiArrayLayout,
    /// Data.
    pub data: Vec<f64>,
}
ros_type!(Float64MultiArray, "std_msgs", "Float64MultiArray");

impl Float64MultiArray {
    /// A one-dimensional array labelled `label`.
    pub fn vector(label: &str, data: Vec<f64>) -> Self {
        Float64MultiArray {
            layout: MultiArrayLayout {
                dim: vec![MultiArrayDimension {
                    label: label.to_string(),
                    size: data.len() as u32,
                    stride: data.len() as u32,
                }],
                data_offset: 0,
            },
            data,
        }
    }
}

/// `rosgraph_msgs/Clock`: the sim time (`/clock`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Clock {
    /// Sim time.
    pub clock: Time,
}
ros_type!(Clock, "rosgraph_msgs", "Clock");

/// `std_msgs/Empty` (the stop command). CDR cannot hold an empty struct: ROS 2's IDL gives it
/// one dummy byte, as here.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Empty {
    /// Always 0.
    pub structure_needs_at_least_one_member: u8,
}
ros_type!(Empty, "std_msgs", "Empty");
