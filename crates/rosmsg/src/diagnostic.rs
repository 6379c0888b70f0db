//! `diagnostic_msgs/{KeyValue, DiagnosticStatus, DiagnosticArray}`.

use crate::builtin::{HEADER, Header};
use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

/// `diagnostic_msgs/KeyValue`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct KeyValue {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// Definition of `diagnostic_msgs/KeyValue`.
pub const KEY_VALUE: MsgDef = MsgDef {
    name: "diagnostic_msgs/KeyValue",
    text: "string key\nstring value\n",
    deps: &[],
};

impl RosMessage for KeyValue {
    const DEF: &'static MsgDef = &KEY_VALUE;
}

/// `diagnostic_msgs/DiagnosticStatus`; `level` is OK = 0, WARN = 1, ERROR = 2, STALE = 3.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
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

/// Definition of `diagnostic_msgs/DiagnosticStatus` (its level constants, then its fields).
pub const DIAGNOSTIC_STATUS: MsgDef = MsgDef {
    name: "diagnostic_msgs/DiagnosticStatus",
    text: "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\nstring hardware_id\ndiagnostic_msgs/KeyValue[] values\n",
    deps: &[&KEY_VALUE],
};

impl RosMessage for DiagnosticStatus {
    const DEF: &'static MsgDef = &DIAGNOSTIC_STATUS;
}

/// `diagnostic_msgs/DiagnosticArray`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Stamp and frame.
    pub header: Header,
    /// Statuses.
    pub status: Vec<DiagnosticStatus>,
}

/// Definition of `diagnostic_msgs/DiagnosticArray`.
pub const DIAGNOSTIC_ARRAY: MsgDef = MsgDef {
    name: "diagnostic_msgs/DiagnosticArray",
    text: "std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n",
    deps: &[&HEADER, &DIAGNOSTIC_STATUS],
};

impl RosMessage for DiagnosticArray {
    const DEF: &'static MsgDef = &DIAGNOSTIC_ARRAY;
}
