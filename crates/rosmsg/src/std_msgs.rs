//! `std_msgs/{String, Empty, Float64MultiArray}` and the array layout types.

use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

/// `std_msgs/String`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}

/// Definition of `std_msgs/String`.
pub const STRING: MsgDef = MsgDef {
    name: "std_msgs/String",
    text: "string data\n",
    deps: &[],
};

impl RosMessage for StringMsg {
    const DEF: &'static MsgDef = &STRING;
}

/// `std_msgs/Empty` (the stop command). CDR cannot hold an empty struct: ROS 2's IDL gives it
/// one dummy byte, as here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Empty {
    /// Always 0.
    pub structure_needs_at_least_one_member: u8,
}

/// Definition of `std_msgs/Empty` (no fields).
pub const EMPTY: MsgDef = MsgDef {
    name: "std_msgs/Empty",
    text: "",
    deps: &[],
};

impl RosMessage for Empty {
    const DEF: &'static MsgDef = &EMPTY;
}

/// `std_msgs/MultiArrayDimension`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Name of the dimension.
    pub label: String,
    /// Elements along it.
    pub size: u32,
    /// Stride: elements of this and all inner dimensions.
    pub stride: u32,
}

/// Definition of `std_msgs/MultiArrayDimension`.
pub const MULTI_ARRAY_DIMENSION: MsgDef = MsgDef {
    name: "std_msgs/MultiArrayDimension",
    text: "string label\nuint32 size\nuint32 stride\n",
    deps: &[],
};

impl RosMessage for MultiArrayDimension {
    const DEF: &'static MsgDef = &MULTI_ARRAY_DIMENSION;
}

/// `std_msgs/MultiArrayLayout`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// Dimensions, outermost first.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of the data.
    pub data_offset: u32,
}

/// Definition of `std_msgs/MultiArrayLayout`.
pub const MULTI_ARRAY_LAYOUT: MsgDef = MsgDef {
    name: "std_msgs/MultiArrayLayout",
    text: "std_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n",
    deps: &[&MULTI_ARRAY_DIMENSION],
};

impl RosMessage for MultiArrayLayout {
    const DEF: &'static MsgDef = &MULTI_ARRAY_LAYOUT;
}

/// `std_msgs/Float64MultiArray`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// The layout.
    pub layout: MultiArrayLayout,
    /// The values.
    pub data: Vec<f64>,
}

impl Float64MultiArray {
    /// A one-dimensional array whose dimension is named `label`.
    pub fn vector(label: &str, data: Vec<f64>) -> Self {
        let n = data.len() as u32;
        Float64MultiArray {
            layout: MultiArrayLayout {
                dim: vec![MultiArrayDimension {
                    label: label.to_string(),
                    size: n,
                    stride: n,
                }],
                data_offset: 0,
            },
            data,
        }
    }
}

/// Definition of `std_msgs/Float64MultiArray`.
pub const FLOAT64_MULTI_ARRAY: MsgDef = MsgDef {
    name: "std_msgs/Float64MultiArray",
    text: "std_msgs/MultiArrayLayout layout\nfloat64[] data\n",
    deps: &[&MULTI_ARRAY_LAYOUT],
};

impl RosMessage for Float64MultiArray {
    const DEF: &'static MsgDef = &FLOAT64_MULTI_ARRAY;
}
