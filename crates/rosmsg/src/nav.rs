//! `nav_msgs/{Path, MapMetaData, OccupancyGrid}`.

use crate::builtin::{HEADER, Header, TIME, Time};
use crate::geometry::{POSE, POSE_STAMPED, Pose, PoseStamped};
use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

/// `nav_msgs/Path`: a sequence of stamped poses.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// Stamp and frame.
    pub header: Header,
    /// The poses, in order.
    pub poses: Vec<PoseStamped>,
}

/// Definition of `nav_msgs/Path`.
pub const PATH: MsgDef = MsgDef {
    name: "nav_msgs/Path",
    text: "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    deps: &[&HEADER, &POSE_STAMPED],
};

impl RosMessage for Path {
    const DEF: &'static MsgDef = &PATH;
}

/// `nav_msgs/MapMetaData`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Cell side, m/cell.
    pub resolution: f32,
    /// Columns, cells.
    pub width: u32,
    /// Rows, cells.
    pub height: u32,
    /// The pose of cell (0, 0)'s corner in the frame, m (row 0 at the smallest y).
    pub origin: Pose,
}

/// Definition of `nav_msgs/MapMetaData`.
pub const MAP_META_DATA: MsgDef = MsgDef {
    name: "nav_msgs/MapMetaData",
    text: "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
    deps: &[&TIME, &POSE],
};

impl RosMessage for MapMetaData {
    const DEF: &'static MsgDef = &MAP_META_DATA;
}

/// `nav_msgs/OccupancyGrid`: row-major cells, row 0 at the origin; 0–100 occupancy %, −1
/// unknown.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Stamp and frame.
    pub header: Header,
    /// Size, resolution and origin.
    pub info: MapMetaData,
    /// `width × height` cells, row-major.
    pub data: Vec<i8>,
}

/// Definition of `nav_msgs/OccupancyGrid`.
pub const OCCUPANCY_GRID: MsgDef = MsgDef {
    name: "nav_msgs/OccupancyGrid",
    text: "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
    deps: &[&HEADER, &MAP_META_DATA],
};

impl RosMessage for OccupancyGrid {
    const DEF: &'static MsgDef = &OCCUPANCY_GRID;
}
