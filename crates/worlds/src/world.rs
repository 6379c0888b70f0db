//! A generated world: the scenario the twin runs, and what the generator put in it (which
//! obstacles form concave groups and passages, each pop-up's nominal lead time, each mover's
//! kind), with the oracle's verdict.

use crate::oracle::OracleResult;
use crate::schedule::Schedule;
use helinav_core::Vec2;
use helinav_scenario::Scenario;
use serde::Serialize;

/// The shape of a concave group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConcaveKind {
    /// Three touching rectangles: a base and two arms.
    U,
    /// Two touching rectangles meeting at a corner.
    L,
}

/// A concave group of touching rectangles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConcaveGroup {
    /// U or L.
    pub kind: ConcaveKind,
    /// Indices into `world.obstacles`.
    pub obstacles: Vec<usize>,
    /// The goal lies inside this U (a dock).
    pub goal_inside: bool,
}

/// A wall across the dish with one narrow gap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Passage {
    /// Indices into `world.obstacles` (the wall's two parts).
    pub obstacles: Vec<usize>,
    /// Centre of the gap, µm.
    pub gap_centre_um: Vec2,
    /// Gap width, µm (twice the inflation radius plus the grade's slack).
    pub gap_width_um: f64,
}

/// Which pop-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PopupKind {
    /// On the oracle path of the static world, ahead of the robot.
    First,
    /// Appears while the robot avoids a first pop-up, on the oracle path around it.
    Second,
}

/// A pop-up obstacle (an event at rest).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Popup {
    /// Index into `world.events`.
    pub event: usize,
    /// First or second.
    pub kind: PopupKind,
    /// For a second pop-up: the event index of the first pop-up it follows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub follows: Option<usize>,
    /// Appearance time, s.
    pub at_s: f64,
    /// Nominal lead time (on the schedule: the robot's nose to the pop-up's edge along the
    /// path, at cruise speed), s.
    pub lead_s: f64,
    /// Arc length of the pop-up's edge on the path it was placed on, µm.
    pub edge_arc_um: f64,
}

/// How a mover moves relative to the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MoverKind {
    /// Across the path, perpendicular to it, timed to pass near the robot.
    Crossing,
    /// Toward the robot along the path ahead of it.
    Approaching,
}

/// A moving obstacle (an event with a velocity).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mover {
    /// Index into `world.events`.
    pub event: usize,
    /// Crossing or approaching.
    pub kind: MoverKind,
    /// Speed, µm/s.
    pub speed_um_s: f64,
}

/// One generated world.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedWorld {
    /// Grade (0 easiest).
    pub grade: u8,
    /// Generator seed (also the scenario's seed).
    pub seed: u64,
    /// The scenario (navigate mode, vision sensor, docs/physics.md defaults otherwise).
    pub scenario: Scenario,
    /// The oracle on every static obstacle and every pop-up.
    pub oracle: OracleResult,
    /// The oracle path of the static obstacles alone (where the first pop-ups were placed).
    pub static_path_um: Vec<Vec2>,
    /// The schedule pop-ups and movers were timed by.
    pub schedule: Schedule,
    /// Concave groups.
    pub concave_groups: Vec<ConcaveGroup>,
    /// Narrow passages.
    pub passages: Vec<Passage>,
    /// Pop-ups, in event order.
    pub popups: Vec<Popup>,
    /// Movers, in event order.
    pub movers: Vec<Mover>,
    /// Draws of this seed the generator rejected before this one (each infeasible or
    /// unplaceable), with why.
    pub rejected: Vec<String>,
}
