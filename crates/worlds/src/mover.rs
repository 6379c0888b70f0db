//! Movers: discs (radius 30–50 µm) at constant velocity, timed against the nominal
//! [`Schedule`] on the oracle path.
//!
//! - **Crossing**: starts 180–320 µm to one side of a path point (25–80 % of the way) and
//!   moves straight across the path, perpendicular to it, so that it crosses within ±2 s of
//!   the robot's scheduled passage.
//! - **Approaching**: appears on the path 250–400 µm ahead of the robot's scheduled place and
//!   moves straight toward that place (head-on).
//!
//! A mover appears at least 150 µm plus its radius from the robot's scheduled place, inside
//! the dish, not before [`crate::popup::EARLIEST_EVENT_S`]. The world file triggers it by the
//! robot (`when_robot_within_um`: the distance from the scheduled place to the disc's edge at
//! the nominal time), so its timing relative to the robot holds however late the robot is.

use crate::draw::Draws;
use crate::polyline::{direction_at, length_um, point_at};
use crate::popup::EARLIEST_EVENT_S;
use crate::schedule::Schedule;
use crate::world::MoverKind;
use helinav_core::{Shape, Vec2};

/// A placed mover: its disc at appearance, appearance time and velocity (µm/s).
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedMover {
    /// The disc where it appears.
    pub shape: Shape,
    /// Appearance, s.
    pub at_s: f64,
    /// Velocity, µm/s.
    pub velocity_um_s: Vec2,
}

/// Radius of a mover, µm.
const RADIUS_UM: [f64; 2] = [30.0, 50.0];

/// One mover of `kind` at `speed_um_s` (up to 30 tries); `None` when none fits.
pub fn place_mover(
    d: &mut Draws,
    path: &[Vec2],
    schedule: Schedule,
    workspace_um: Vec2,
    kind: MoverKind,
    speed_um_s: f64,
) -> Option<PlacedMover> {
    let len = length_um(path);
    let [w, h] = workspace_um;
    for _ in 0..30 {
        let radius = d.uniform(RADIUS_UM);
        let (p0, at_s, vel) = match kind {
            MoverKind::Crossing => {
                let s_x = d.uniform([0.25 * len, 0.8 * len]);
                let t_x = schedule.time_at(s_x) + d.uniform([-2.0, 2.0]);
                let mut dist = d.uniform([180.0, 320.0]);
                let mut at_s = t_x - dist / speed_um_s;
                if at_s < EARLIEST_EVENT_S {
                    at_s = EARLIEST_EVENT_S;
                    dist = speed_um_s * (t_x - at_s);
                }
                if dist < 120.0 {
                    continue;
                }
                let t = direction_at(path, s_x);
                let side = if d.chance(0.5) { 1.0 } else { -1.0 };
                let n = [-t[1] * side, t[0] * side];
                let x = point_at(path, s_x);
                (
                    [x[0] + n[0] * dist, x[1] + n[1] * dist],
                    at_s,
                    [-n[0] * speed_um_s, -n[1] * speed_um_s],
                )
            }
            MoverKind::Approaching => {
                let at_s = d.uniform([EARLIEST_EVENT_S, schedule.time_at(0.6 * len)]);
                let s_r = schedule.arc_at(at_s);
                let ahead = d.uniform([250.0, 400.0]);
                if s_r + ahead > len - 80.0 {
                    continue;
                }
                let p0 = point_at(path, s_r + ahead);
                let q = point_at(path, s_r);
                let dd = (q[0] - p0[0]).hypot(q[1] - p0[1]);
                if dd < 1.0 {
                    continue;
                }
                let u = [(q[0] - p0[0]) / dd, (q[1] - p0[1]) / dd];
                (p0, at_s, [u[0] * speed_um_s, u[1] * speed_um_s])
            }
        };
        let inside = p0[0] >= radius + 5.0
            && p0[0] <= w - radius - 5.0
            && p0[1] >= radius + 5.0
            && p0[1] <= h - radius - 5.0;
        let robot = point_at(path, schedule.arc_at(at_s));
        let clear = (robot[0] - p0[0]).hypot(robot[1] - p0[1]) >= 150.0 + radius;
        if inside && clear {
            return Some(PlacedMover {
                shape: Shape::Circle { center: p0, radius },
                at_s,
                velocity_um_s: vel,
            });
        }
    }
    None
}
