//! `sensor_msgs/{Image, RegionOfInterest, CameraInfo}`.

use crate::builtin::{HEADER, Header};
use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

/// `sensor_msgs/Image`: an uncompressed image.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Image {
    /// Capture time and camera frame.
    pub header: Header,
    /// Rows, px.
    pub height: u32,
    /// Columns, px.
    pub width: u32,
    /// Pixel encoding, e.g. `mono8`.
    pub encoding: String,
    /// 1 when multi-byte pixels are big-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// `step × height` bytes.
    pub data: Vec<u8>,
}

/// Definition of `sensor_msgs/Image`.
pub const IMAGE: MsgDef = MsgDef {
    name: "sensor_msgs/Image",
    text: "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n",
    deps: &[&HEADER],
};

impl RosMessage for Image {
    const DEF: &'static MsgDef = &IMAGE;
}

/// `sensor_msgs/RegionOfInterest`: a window of the sensor, full-resolution px.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Left column, px.
    pub x_offset: u32,
    /// Top row, px.
    pub y_offset: u32,
    /// Rows, px.
    pub height: u32,
    /// Columns, px.
    pub width: u32,
    /// Whether the window is to be rectified.
    pub do_rectify: bool,
}

/// Definition of `sensor_msgs/RegionOfInterest`.
pub const REGION_OF_INTEREST: MsgDef = MsgDef {
    name: "sensor_msgs/RegionOfInterest",
    text: "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n",
    deps: &[],
};

impl RosMessage for RegionOfInterest {
    const DEF: &'static MsgDef = &REGION_OF_INTEREST;
}

/// `sensor_msgs/CameraInfo`: the sensor's size, calibration, binning and region of interest.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CameraInfo {
    /// Capture time and camera frame.
    pub header: Header,
    /// Full sensor rows, px.
    pub height: u32,
    /// Full sensor columns, px.
    pub width: u32,
    /// Distortion model name (empty: none given).
    pub distortion_model: String,
    /// Distortion parameters.
    pub d: Vec<f64>,
    /// Intrinsic matrix, row-major 3 × 3 (all zero: uncalibrated).
    pub k: [f64; 9],
    /// Rectification matrix, row-major 3 × 3.
    pub r: [f64; 9],
    /// Projection matrix, row-major 3 × 4.
    pub p: [f64; 12],
    /// Horizontal binning (0 or 1: none).
    pub binning_x: u32,
    /// Vertical binning (0 or 1: none).
    pub binning_y: u32,
    /// The captured window, full-resolution px.
    pub roi: RegionOfInterest,
}

/// Definition of `sensor_msgs/CameraInfo`.
pub const CAMERA_INFO: MsgDef = MsgDef {
    name: "sensor_msgs/CameraInfo",
    text: "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\nsensor_msgs/RegionOfInterest roi\n",
    deps: &[&HEADER, &REGION_OF_INTEREST],
};

impl RosMessage for CameraInfo {
    const DEF: &'static MsgDef = &CAMERA_INFO;
}
