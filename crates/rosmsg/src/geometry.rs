//! `geometry_msgs/{Point, Quaternion, Pose, PoseStamped}`.

use crate::builtin::{HEADER, Header};
use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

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

/// Definition of `geometry_msgs/Point`.
pub const POINT: MsgDef = MsgDef {
    name: "geometry_msgs/Point",
    text: "float64 x\nfloat64 y\nfloat64 z\n",
    deps: &[],
};

impl RosMessage for Point {
    const DEF: &'static MsgDef = &POINT;
}

/// `geometry_msgs/Quaternion` (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    /// A rotation by `yaw_rad` about +z (the plane's heading, counter-clockwise from +x).
    pub fn from_yaw(yaw_rad: f64) -> Self {
        let h = 0.5 * yaw_rad;
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: h.sin(),
            w: h.cos(),
        }
    }
}

/// Definition of `geometry_msgs/Quaternion`.
pub const QUATERNION: MsgDef = MsgDef {
    name: "geometry_msgs/Quaternion",
    text: "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
    deps: &[],
};

impl RosMessage for Quaternion {
    const DEF: &'static MsgDef = &QUATERNION;
}

/// `geometry_msgs/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// Definition of `geometry_msgs/Pose`.
pub const POSE: MsgDef = MsgDef {
    name: "geometry_msgs/Pose",
    text: "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    deps: &[&POINT, &QUATERNION],
};

impl RosMessage for Pose {
    const DEF: &'static MsgDef = &POSE;
}

/// `geometry_msgs/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// Definition of `geometry_msgs/PoseStamped`.
pub const POSE_STAMPED: MsgDef = MsgDef {
    name: "geometry_msgs/PoseStamped",
    text: "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
    deps: &[&HEADER, &POSE],
};

impl RosMessage for PoseStamped {
    const DEF: &'static MsgDef = &POSE_STAMPED;
}
