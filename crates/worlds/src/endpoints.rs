//! Start and goal: far apart along a random axis of the dish (start in the first fifth of it,
//! goal in the last, or the other way round), each at least [`END_MARGIN_UM`] from the wall,
//! with a start heading within ±0.8 rad of the direction to the goal.

use crate::draw::Draws;
use helinav_core::Vec2;

/// Least distance of the start and the goal from the dish wall, µm.
pub const END_MARGIN_UM: f64 = 110.0;

/// Start, goal, start heading (rad) and the axis (0 = x, 1 = y) they are far apart along.
pub fn draw_endpoints(d: &mut Draws, workspace_um: Vec2) -> (Vec2, Vec2, f64, usize) {
    let axis = d.index(2);
    let other = 1 - axis;
    let m = END_MARGIN_UM;
    let (la, lo) = (workspace_um[axis], workspace_um[other]);
    let near = [m, (0.2 * la).max(m)];
    let far = [(0.8 * la).min(la - m), la - m];
    let mut start = [0.0; 2];
    let mut goal = [0.0; 2];
    start[axis] = d.uniform(near);
    goal[axis] = d.uniform(far);
    start[other] = d.uniform([m, lo - m]);
    goal[other] = d.uniform([m, lo - m]);
    if d.chance(0.5) {
        std::mem::swap(&mut start, &mut goal);
    }
    let toward = (goal[1] - start[1]).atan2(goal[0] - start[0]);
    let heading = toward + d.uniform([-0.8, 0.8]);
    (start, goal, heading, axis)
}
