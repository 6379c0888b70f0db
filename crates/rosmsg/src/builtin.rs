//! `builtin_interfaces/Time`, `std_msgs/Header` and `rosgraph_msgs/Clock`.

use crate::message::{MsgDef, RosMessage};
use serde::{Deserialize, Serialize};

/// `builtin_interfaces/Time`: seconds and nanoseconds (sim time in helinav's headers,
/// docs/ros.md "Time").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds, s.
    pub sec: i32,
    /// Nanoseconds within the second, 0–999 999 999 ns.
    pub nanosec: u32,
}

impl Time {
    /// The time `t_s` seconds, rounded to the nearest nanosecond (negative or non-finite
    /// times read as 0; times beyond `i32::MAX` s saturate).
    pub fn from_secs(t_s: f64) -> Self {
        Time::from_nanos(secs_to_nanos(t_s))
    }

    /// The time `ns` nanoseconds.
    pub fn from_nanos(ns: u64) -> Self {
        let sec = (ns / 1_000_000_000).min(i32::MAX as u64) as i32;
        Time {
            sec,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `t_s` seconds in nanoseconds, rounded (negative or non-finite: 0; saturating at `u64::MAX`).
pub fn secs_to_nanos(t_s: f64) -> u64 {
    if t_s.is_finite() && t_s > 0.0 {
        (t_s * 1e9).round().min(u64::MAX as f64) as u64
    } else {
        0
    }
}

/// Definition of `builtin_interfaces/Time`.
pub const TIME: MsgDef = MsgDef {
    name: "builtin_interfaces/Time",
    text: "int32 sec\nuint32 nanosec\n",
    deps: &[],
};

impl RosMessage for Time {
    const DEF: &'static MsgDef = &TIME;
}

/// `std_msgs/Header`: a stamp and a coordinate frame.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken (sim time).
    pub stamp: Time,
    /// The coordinate frame, e.g. `world`.
    pub frame_id: String,
}

impl Header {
    /// A header stamped `t_s` seconds in frame `frame_id`.
    pub fn new(t_s: f64, frame_id: &str) -> Self {
        Header {
            stamp: Time::from_secs(t_s),
            frame_id: frame_id.to_string(),
        }
    }
}

/// Definition of `std_msgs/Header`.
pub const HEADER: MsgDef = MsgDef {
    name: "std_msgs/Header",
    text: "builtin_interfaces/Time stamp\nstring frame_id\n",
    deps: &[&TIME],
};

impl RosMessage for Header {
    const DEF: &'static MsgDef = &HEADER;
}

/// `rosgraph_msgs/Clock`: the sim time (`/clock`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Clock {
    /// Sim time.
    pub clock: Time,
}

/// Definition of `rosgraph_msgs/Clock`.
pub const CLOCK: MsgDef = MsgDef {
    name: "rosgraph_msgs/Clock",
    text: "builtin_interfaces/Time clock\n",
    deps: &[&TIME],
};

impl RosMessage for Clock {
    const DEF: &'static MsgDef = &CLOCK;
}
