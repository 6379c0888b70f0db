//! Concave groups: touching axis-aligned rectangles whose union is not convex. A U is a base
//! and two arms (inner width 2·inflation + 40…110 µm, depth 150–260 µm), an L two bars meeting
//! at a corner (legs 150–300 µm); walls 25–45 µm thick. Touching rectangles overlap by
//! [`OVERLAP_UM`] so that their union is one connected blob. A dock is a U with the goal
//! inside it, its mouth facing the start.

use crate::draw::Draws;
use crate::layout::Layout;
use crate::world::{ConcaveGroup, ConcaveKind};
use helinav_core::{Shape, Vec2};

/// Overlap of touching rectangles, µm.
pub const OVERLAP_UM: f64 = 0.5;

/// Wall thickness of a group, µm.
const THICKNESS_UM: [f64; 2] = [25.0, 45.0];

/// A rectangle in a local frame (`u` along `o`, `v` along `l`, both ±unit axis vectors,
/// from `origin`) as a world rectangle.
fn local_rect(origin: Vec2, o: Vec2, l: Vec2, u: [f64; 2], v: [f64; 2]) -> Shape {
    let corner = |uu: f64, vv: f64| {
        [
            origin[0] + o[0] * uu + l[0] * vv,
            origin[1] + o[1] * uu + l[1] * vv,
        ]
    };
    let (a, b) = (corner(u[0], v[0]), corner(u[1], v[1]));
    Shape::Rect {
        min: [a[0].min(b[0]), a[1].min(b[1])],
        max: [a[0].max(b[0]), a[1].max(b[1])],
    }
}

/// A U whose inner space starts at `inner` (the middle of the base's inner face) and opens
/// along `o`: base, then the two arms.
fn u_rects(inner: Vec2, o: Vec2, width: f64, depth: f64, t: f64) -> Vec<Shape> {
    let l = [-o[1], o[0]];
    let half = 0.5 * width;
    vec![
        local_rect(inner, o, l, [-t, 0.0], [-half - t, half + t]),
        local_rect(inner, o, l, [-OVERLAP_UM, depth], [half, half + t]),
        local_rect(inner, o, l, [-OVERLAP_UM, depth], [-half - t, -half]),
    ]
}

/// An L with its outer corner at `corner`, legs along `o` and `l`.
fn l_rects(corner: Vec2, o: Vec2, l: Vec2, leg_o: f64, leg_l: f64, t: f64) -> Vec<Shape> {
    vec![
        local_rect(corner, o, l, [0.0, leg_o], [0.0, t]),
        local_rect(corner, o, l, [0.0, t], [t - OVERLAP_UM, leg_l]),
    ]
}

const DIRS: [Vec2; 4] = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];

fn push_group(
    lay: &mut Layout,
    rects: Vec<Shape>,
    kind: ConcaveKind,
    goal_inside: bool,
) -> ConcaveGroup {
    let first = lay.obstacles.len();
    let n = rects.len();
    lay.obstacles.extend(rects);
    ConcaveGroup {
        kind,
        obstacles: (first..first + n).collect(),
        goal_inside,
    }
}

/// A U dock around the goal, its mouth toward the start; `None` when it does not fit. Keeps
/// the dock's inside and mouth free of other obstacles.
pub fn add_dock(d: &mut Draws, lay: &mut Layout, inflation_um: f64) -> Option<ConcaveGroup> {
    let a = lay.axis;
    let mut o = [0.0; 2];
    o[a] = (lay.start[a] - lay.goal[a]).signum();
    let width = 2.0 * inflation_um + d.uniform([50.0, 110.0]);
    let depth = d.uniform([180.0, 260.0]);
    let t = d.uniform(THICKNESS_UM);
    // The goal lies `back` from the base's inner face, well inside the U.
    let back = d.uniform([
        inflation_um + 15.0,
        (depth - 120.0).max(inflation_um + 15.0),
    ]);
    let inner = [lay.goal[0] - o[0] * back, lay.goal[1] - o[1] * back];
    let rects = u_rects(inner, o, width, depth, t);
    // Only the start and earlier obstacles matter here: the goal is meant to be inside.
    let saved = std::mem::take(&mut lay.keep_out);
    lay.keep_out = saved
        .iter()
        .copied()
        .filter(|&(c, _)| c != lay.goal)
        .collect();
    let fits = lay.group_fits(&rects);
    lay.keep_out = saved;
    if !fits {
        return None;
    }
    let mouth = [
        inner[0] + o[0] * (depth + 60.0),
        inner[1] + o[1] * (depth + 60.0),
    ];
    let interior = [inner[0] + o[0] * 0.5 * depth, inner[1] + o[1] * 0.5 * depth];
    lay.keep_out.push((mouth, inflation_um + 60.0));
    lay.keep_out.push((interior, 0.5 * depth));
    Some(push_group(lay, rects, ConcaveKind::U, true))
}

/// A U or an L at a random place and orientation (up to 40 tries); `None` when none fits.
pub fn add_group(d: &mut Draws, lay: &mut Layout, inflation_um: f64) -> Option<ConcaveGroup> {
    let [w, h] = lay.workspace_um;
    for _ in 0..40 {
        let t = d.uniform(THICKNESS_UM);
        let o = DIRS[d.index(4)];
        let p = [d.uniform([0.0, w]), d.uniform([0.0, h])];
        let (rects, kind) = if d.chance(0.6) {
            let width = 2.0 * inflation_um + d.uniform([40.0, 110.0]);
            let depth = d.uniform([150.0, 260.0]);
            (u_rects(p, o, width, depth, t), ConcaveKind::U)
        } else {
            let l = if d.chance(0.5) {
                [-o[1], o[0]]
            } else {
                [o[1], -o[0]]
            };
            let legs = [d.uniform([150.0, 300.0]), d.uniform([150.0, 300.0])];
            (l_rects(p, o, l, legs[0], legs[1], t), ConcaveKind::L)
        };
        if lay.group_fits(&rects) {
            return Some(push_group(lay, rects, kind, false));
        }
    }
    None
}
