//! Pop-ups: obstacles (at rest) that appear ON the oracle's path ahead of the robot.
//!
//! A first pop-up is centred on the static world's oracle path with a lead time `lead_s`: it
//! appears when the robot's nose (centre + half the body length) needs `lead_s` at cruise
//! speed to reach the pop-up's edge. The world file triggers it by the robot's true position
//! (`when_robot_within_um` = half length + cruise · lead, armed from [`EARLIEST_EVENT_S`]);
//! the nominal [`Schedule`] only places it (not where, on that schedule, it would appear before
//! the robot leaves, before [`EARLIEST_EVENT_S`], or over the robot: its edge stays half a body
//! length plus 5 µm from the scheduled centre) and gives its nominal time. A second pop-up
//! appears while the robot avoids a first one: centred on the oracle path around the first
//! pop-up, just past its closest approach to it, with its own lead time on that path, armed
//! once the first has appeared (`after_event`).

use crate::draw::Draws;
use crate::polyline::{first_entry_um, length_um, point_at};
use crate::schedule::Schedule;
use helinav_core::{Shape, Vec2};
use helinav_scenario::scenario::{CircleSpec, EventSpec, RectSpec};

/// No event appears before this time, s (the survey builds the static map from the first
/// frames).
pub const EARLIEST_EVENT_S: f64 = 2.0;

/// A placed pop-up: its shape, appearance time, nominal lead time and the arc length of its
/// edge on the path it was placed on.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedPopup {
    /// The obstacle.
    pub shape: Shape,
    /// Appearance, s.
    pub at_s: f64,
    /// Nominal lead time, s.
    pub lead_s: f64,
    /// Arc length of the edge on the path, µm.
    pub edge_arc_um: f64,
}

/// What pop-ups are placed against.
#[derive(Debug, Clone, Copy)]
pub struct PopupContext<'a> {
    /// The oracle path they sit on, µm.
    pub path: &'a [Vec2],
    /// The nominal schedule.
    pub schedule: Schedule,
    /// Half the robot's body length, µm.
    pub half_length_um: f64,
    /// The planning inflation, µm (a pop-up keeps clear of the goal by it).
    pub inflation_um: f64,
}

/// The scenario event of an obstacle appearing at `at_s` with `velocity`.
pub fn event_of(shape: &Shape, at_s: f64, velocity: Vec2) -> EventSpec {
    let mut e = EventSpec {
        at_s,
        when_robot_within_um: None,
        after_event: None,
        circle: None,
        rect: None,
        polygon: None,
        velocity_um_s: velocity,
    };
    match shape {
        Shape::Circle { center, radius } => {
            e.circle = Some(CircleSpec {
                center: *center,
                radius: *radius,
            })
        }
        Shape::Rect { min, max } => {
            e.rect = Some(RectSpec {
                min: *min,
                max: *max,
            })
        }
        Shape::Polygon { vertices } => {
            e.polygon = Some(helinav_scenario::scenario::PolygonSpec {
                vertices: vertices.clone(),
            })
        }
    }
    e
}

/// A circle (two thirds of the time) or a square centred at `c`.
fn popup_shape(d: &mut Draws, c: Vec2, size_um: f64) -> Shape {
    if d.chance(2.0 / 3.0) {
        Shape::Circle {
            center: c,
            radius: size_um,
        }
    } else {
        let h = 0.9 * size_um;
        Shape::Rect {
            min: [c[0] - h, c[1] - h],
            max: [c[0] + h, c[1] + h],
        }
    }
}

/// Times a pop-up of `shape` for `lead_s`: (edge arc, appearance time), or `None` when the
/// robot would not have left yet, the pop-up would appear before [`EARLIEST_EVENT_S`], or
/// over the robot's scheduled place.
fn timed(ctx: &PopupContext, shape: &Shape, lead_s: f64) -> Option<(f64, f64)> {
    let edge = first_entry_um(ctx.path, shape, 1.0)?;
    let v = ctx.schedule.cruise_um_s;
    let s_robot = edge - ctx.half_length_um - v * lead_s;
    if s_robot < 20.0 {
        return None;
    }
    let at_s = ctx.schedule.time_at(s_robot);
    let robot = point_at(ctx.path, s_robot);
    (at_s >= EARLIEST_EVENT_S && shape.signed_distance(robot) > ctx.half_length_um + 5.0)
        .then_some((edge, at_s))
}

/// The last arc length a pop-up of `size_um` may be centred at (clear of the goal).
fn last_centre_um(ctx: &PopupContext, size_um: f64) -> f64 {
    length_um(ctx.path) - size_um - ctx.inflation_um - 60.0
}

/// `count` first pop-ups, the k-th in the k-th share of the path (up to 30 tries each);
/// `None` when one cannot be placed.
pub fn place_first(
    d: &mut Draws,
    ctx: &PopupContext,
    count: u32,
    lead_s: [f64; 2],
    size_um: [f64; 2],
) -> Option<Vec<PlacedPopup>> {
    let lo = 60.0;
    let hi = last_centre_um(ctx, size_um[1]);
    if count == 0 {
        return Some(Vec::new());
    }
    if hi <= lo {
        return None;
    }
    let share = (hi - lo) / count as f64;
    let mut out = Vec::new();
    for k in 0..count {
        let mut placed = None;
        for _ in 0..30 {
            let lead = d.uniform(lead_s);
            let size = d.uniform(size_um);
            let s_c = d.uniform([lo + share * k as f64, lo + share * (k + 1) as f64]);
            let shape = popup_shape(d, point_at(ctx.path, s_c), size);
            if let Some((edge, at_s)) = timed(ctx, &shape, lead) {
                placed = Some(PlacedPopup {
                    shape,
                    at_s,
                    lead_s: lead,
                    edge_arc_um: edge,
                });
                break;
            }
        }
        out.push(placed?);
    }
    Some(out)
}

/// Arc length of the path's point nearest to `q` (sampled every µm).
fn nearest_arc_um(path: &[Vec2], q: Vec2) -> f64 {
    let len = length_um(path);
    let n = len.ceil() as usize;
    (0..=n)
        .map(|i| (i as f64).min(len))
        .min_by(|&a, &b| {
            let (pa, pb) = (point_at(path, a), point_at(path, b));
            let da = (pa[0] - q[0]).hypot(pa[1] - q[1]);
            let db = (pb[0] - q[0]).hypot(pb[1] - q[1]);
            da.total_cmp(&db)
        })
        .unwrap_or(0.0)
}

/// A second pop-up for `first`, on `ctx.path` (the oracle path around the first pop-ups),
/// appearing after `first` has (up to 30 tries); `None` when none fits.
pub fn place_second(
    d: &mut Draws,
    ctx: &PopupContext,
    first: &PlacedPopup,
    lead_s: [f64; 2],
    size_um: [f64; 2],
) -> Option<PlacedPopup> {
    let (c1, _) = first.shape.bounding_circle();
    let s_near = nearest_arc_um(ctx.path, c1);
    for _ in 0..30 {
        let lead = d.uniform(lead_s);
        let drawn = d.uniform(size_um);
        let s_c = s_near + d.uniform([0.0, 60.0]) + 0.5 * drawn;
        if s_c > last_centre_um(ctx, drawn) {
            continue;
        }
        let c = point_at(ctx.path, s_c);
        let size = drawn.min(first.shape.signed_distance(c) - 5.0);
        if size < 20.0 {
            continue;
        }
        let shape = popup_shape(d, c, size);
        if let Some((edge, at_s)) = timed(ctx, &shape, lead)
            && at_s >= first.at_s + 0.5
        {
            return Some(PlacedPopup {
                shape,
                at_s,
                lead_s: lead,
                edge_arc_um: edge,
            });
        }
    }
    None
}
