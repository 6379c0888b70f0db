//! Narrow passages: a wall across the whole dish, perpendicular to the start–goal axis and
//! between them, with one gap a little wider than twice the inflation radius (the planner's
//! room in it is the grade's slack). Each wall is two rectangles, from the dish wall to the
//! gap's edges.

use crate::draw::Draws;
use crate::layout::Layout;
use crate::world::Passage;
use helinav_core::Shape;

/// Wall thickness, µm.
pub const WALL_THICKNESS_UM: [f64; 2] = [20.0, 40.0];

/// Adds `count` walls with gaps of `2·inflation + slack` to `lay`; `None` when they do not
/// fit between the start and the goal.
pub fn add_passages(
    d: &mut Draws,
    lay: &mut Layout,
    count: u32,
    inflation_um: f64,
    slack_um: [f64; 2],
) -> Option<Vec<Passage>> {
    let a = lay.axis;
    let o = 1 - a;
    let (lo, hi) = {
        let (s, g) = (lay.start[a], lay.goal[a]);
        (
            s.min(g) + inflation_um + 60.0,
            s.max(g) - inflation_um - 60.0,
        )
    };
    if count == 0 {
        return Some(Vec::new());
    }
    if hi - lo < 100.0 * count as f64 {
        return None;
    }
    let len_o = lay.workspace_um[o];
    let mut out = Vec::new();
    for k in 0..count {
        // Wall k in the k-th share of the interval between start and goal.
        let share = (hi - lo) / count as f64;
        let t = d.uniform(WALL_THICKNESS_UM);
        let at = lo + share * k as f64 + d.uniform([0.25 * share, 0.75 * share - t]);
        let gap = 2.0 * inflation_um + d.uniform(slack_um);
        let edge = inflation_um + 60.0;
        let centre_o = d.uniform([edge + 0.5 * gap, len_o - edge - 0.5 * gap]);
        let rect = |from_o: f64, to_o: f64| {
            let mut min = [0.0; 2];
            let mut max = [0.0; 2];
            min[a] = at;
            max[a] = at + t;
            min[o] = from_o;
            max[o] = to_o;
            Shape::Rect { min, max }
        };
        let parts = [
            rect(0.0, centre_o - 0.5 * gap),
            rect(centre_o + 0.5 * gap, len_o),
        ];
        if !lay.group_fits(&parts) {
            return None;
        }
        let first = lay.obstacles.len();
        lay.obstacles.extend(parts);
        let mut gap_centre = [0.0; 2];
        gap_centre[a] = at + 0.5 * t;
        gap_centre[o] = centre_o;
        // Nothing else may narrow the gap or block its approaches.
        lay.keep_out
            .push((gap_centre, 0.5 * gap + inflation_um + 60.0));
        out.push(Passage {
            obstacles: vec![first, first + 1],
            gap_centre_um: gap_centre,
            gap_width_um: gap,
        });
    }
    Some(out)
}
