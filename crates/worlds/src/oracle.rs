//! The oracle: is a world plannable on its TRUE geometry, and how short is its best path?
//!
//! What it plans on: every static obstacle and every pop-up at its place (all at once, as if
//! they had been there from the start), the dish wall as an obstacle; movers are left out
//! (they pass). A cell of [`ORACLE_CELL_UM`] is free when its centre keeps more than the
//! scenario's `navigation.inflation_radius_um` plus [`MAP_RESOLUTION_MARGIN_UM`] from every
//! true shape (exact signed distances, not a rasterised map) and from the dish wall. The
//! margin is one cell of the map the robot plans on (5 µm, built from camera outlines): a gap
//! that leaves the inflated path less than a cell on either side is closed at that resolution,
//! so a world that needs one is not called feasible.
//!
//! How the length is found, honestly: the planning crate's JPS gives the optimal path of the
//! 8-connected grid (`grid_length_um`, exact for that metric: diagonal steps √2, no corner
//! cutting); that path is then string-pulled (each vertex kept only where the straight line
//! past it would cross a blocked cell, checked every quarter cell), which gives an any-angle
//! path (`length_um`). The any-angle length is the true shortest path of the free space to
//! within the grid's resolution (a corner's arc is followed through free cell centres, up to
//! about a cell outside the inflated boundary: 4.3 µm over 1436 µm on the wall-with-a-gap test)
//! and never exceeds the 8-connected one. The
//! optimal time is `length_um / cruise speed` (no acceleration, no survey: a lower bound of
//! what the robot can do).

use crate::error::WorldError;
use crate::polyline::length_um;
use helinav_core::{Shape, Vec2};
use helinav_planning::{OccupancyGrid, PlanError, jps};
use helinav_scenario::Scenario;
use serde::Serialize;

/// The oracle's cell size, µm (half the world model's default 5 µm cells).
pub const ORACLE_CELL_UM: f64 = 2.5;

/// What the oracle's clearance adds to the scenario's inflation radius, µm: one cell of the
/// world model's default map (see the module documentation).
pub const MAP_RESOLUTION_MARGIN_UM: f64 = 5.0;

/// What the oracle plans: a dish, its obstacles, start, goal, clearance and speed.
#[derive(Debug, Clone, PartialEq)]
pub struct OracleQuery {
    /// Dish size `[width, height]`, µm; the wall is its border.
    pub workspace_um: Vec2,
    /// Every obstacle the path must clear (static and pop-ups).
    pub shapes: Vec<Shape>,
    /// Start, µm.
    pub start: Vec2,
    /// Goal, µm.
    pub goal: Vec2,
    /// Clearance every path point keeps from the shapes and the wall, µm.
    pub inflation_um: f64,
    /// Cruise speed for the optimal time, µm/s.
    pub cruise_um_s: f64,
    /// Grid cell, µm.
    pub cell_um: f64,
}

/// The oracle's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OracleResult {
    /// A path exists that keeps the clearance.
    pub feasible: bool,
    /// Why not (when infeasible).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
    /// Any-angle length of the string-pulled path, µm.
    pub length_um: Option<f64>,
    /// Optimal 8-connected length between the start and goal cells, µm.
    pub grid_length_um: Option<f64>,
    /// `length_um / cruise_um_s`, s.
    pub time_s: Option<f64>,
    /// The cruise speed the time assumes, µm/s.
    pub cruise_um_s: f64,
    /// The path's smallest true clearance (sampled every 0.5 µm), µm.
    pub min_clearance_um: Option<f64>,
    /// The any-angle path, start to goal, µm.
    #[serde(skip)]
    pub path_um: Vec<Vec2>,
}

impl OracleResult {
    fn infeasible(why: String, cruise_um_s: f64) -> Self {
        OracleResult {
            feasible: false,
            why: Some(why),
            length_um: None,
            grid_length_um: None,
            time_s: None,
            cruise_um_s,
            min_clearance_um: None,
            path_um: Vec::new(),
        }
    }
}

/// Distance from `p` to the dish wall (negative outside the dish), µm.
pub fn wall_distance_um(workspace_um: Vec2, p: Vec2) -> f64 {
    p[0].min(workspace_um[0] - p[0])
        .min(p[1])
        .min(workspace_um[1] - p[1])
}

/// True clearance of `p`: the smallest signed distance to the shapes and the wall, µm.
pub fn clearance_um(workspace_um: Vec2, shapes: &[Shape], p: Vec2) -> f64 {
    shapes
        .iter()
        .map(|s| s.signed_distance(p))
        .fold(wall_distance_um(workspace_um, p), f64::min)
}

/// The oracle's grid: a cell is blocked when its centre is within `inflation_um` (inclusive)
/// of a shape or of the wall (or lies outside the dish).
pub fn clearance_grid(q: &OracleQuery) -> Result<OccupancyGrid, WorldError> {
    let [w, h] = q.workspace_um;
    let s = q.cell_um;
    let (cols, rows) = ((w / s).ceil(), (h / s).ceil());
    if !(cols >= 1.0 && rows >= 1.0 && cols * rows <= 4.0e7) {
        return Err(WorldError::BadSetting(format!(
            "oracle grid: a {w} × {h} µm dish at {s} µm cells is not a usable grid"
        )));
    }
    let mut g = OccupancyGrid::new(cols as u32, rows as u32, s)
        .map_err(|e| WorldError::BadSetting(format!("oracle grid: {e}")))?;
    let r = q.inflation_um;
    for row in 0..g.height {
        for col in 0..g.width {
            if wall_distance_um(q.workspace_um, g.cell_center_world(col, row)) <= r {
                g.set_blocked(col, row, true);
            }
        }
    }
    for shape in &q.shapes {
        let [x0, y0, x1, y1] = shape.bbox();
        let c0 = ((x0 - r) / s).floor().max(0.0) as u32;
        let c1 = (((x1 + r) / s).ceil() as i64).min(g.width as i64 - 1);
        let top = g.height as f64;
        let r0 = ((top - (y1 + r) / s).floor()).max(0.0) as u32;
        let r1 = ((top - (y0 - r) / s).ceil() as i64).min(g.height as i64 - 1);
        if c1 < 0 || r1 < 0 {
            continue;
        }
        for row in r0..=r1 as u32 {
            for col in c0..=c1 as u32 {
                if shape.signed_distance(g.cell_center_world(col, row)) <= r {
                    g.set_blocked(col, row, true);
                }
            }
        }
    }
    Ok(g)
}

/// The straight segment `a`–`b` crosses only free cells (sampled every quarter cell, ends
/// included).
pub fn line_of_sight(g: &OccupancyGrid, a: Vec2, b: Vec2) -> bool {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let n = ((len / (0.25 * g.cell_um)).ceil() as usize).max(1);
    (0..=n).all(|i| {
        let t = i as f64 / n as f64;
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        g.cell_of_world(p).is_some_and(|(c, r)| !g.is_blocked(c, r))
    })
}

/// A free cell for an end point: its own cell, else the nearest free cell within two cells
/// (the end point itself keeps the clearance, checked before; its own cell's centre may not).
fn end_cell(g: &OccupancyGrid, p: Vec2) -> Option<(u32, u32)> {
    let (c, r) = g.cell_of_world(p)?;
    if !g.is_blocked(c, r) {
        return Some((c, r));
    }
    let mut best: Option<((u32, u32), f64)> = None;
    for dr in -2i64..=2 {
        for dc in -2i64..=2 {
            let (cc, rr) = (c as i64 + dc, r as i64 + dr);
            if !g.in_bounds(cc, rr) || g.is_blocked(cc as u32, rr as u32) {
                continue;
            }
            let q = g.cell_center_world(cc as u32, rr as u32);
            let d = (q[0] - p[0]).hypot(q[1] - p[1]);
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some(((cc as u32, rr as u32), d));
            }
        }
    }
    best.map(|(cell, _)| cell)
}

/// String-pulls `pts` on `g`: first every vertex the straight line past it does not need,
/// then, from each kept vertex, straight to the furthest later one in sight.
pub fn string_pull(g: &OccupancyGrid, pts: &[Vec2]) -> Vec<Vec2> {
    if pts.len() <= 2 {
        return pts.to_vec();
    }
    let mut kept = vec![pts[0]];
    for i in 1..pts.len() - 1 {
        if !line_of_sight(g, *kept.last().unwrap(), pts[i + 1]) {
            kept.push(pts[i]);
        }
    }
    kept.push(*pts.last().unwrap());
    let mut out = vec![kept[0]];
    let mut j = 0;
    while j < kept.len() - 1 {
        let k = (j + 1..kept.len())
            .rev()
            .find(|&k| k == j + 1 || line_of_sight(g, kept[j], kept[k]))
            .unwrap_or(j + 1);
        out.push(kept[k]);
        j = k;
    }
    out
}

/// Smallest true clearance along `path`, sampled every 0.5 µm, µm.
fn path_clearance_um(q: &OracleQuery, path: &[Vec2]) -> f64 {
    let mut m = f64::INFINITY;
    for w in path.windows(2) {
        let len = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        let n = ((len / 0.5).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let p = [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
            m = m.min(clearance_um(q.workspace_um, &q.shapes, p));
        }
    }
    m
}

/// Runs the oracle on `q`.
pub fn solve(q: &OracleQuery) -> Result<OracleResult, WorldError> {
    let r = q.inflation_um;
    let v = q.cruise_um_s;
    for (name, p) in [("start", q.start), ("goal", q.goal)] {
        let c = clearance_um(q.workspace_um, &q.shapes, p);
        if c < r {
            return Ok(OracleResult::infeasible(
                format!(
                    "the {name} [{:.1}, {:.1}] µm keeps only {c:.1} µm from an obstacle or \
                     the wall, {r} µm are needed",
                    p[0], p[1]
                ),
                v,
            ));
        }
    }
    let g = clearance_grid(q)?;
    let (Some(sc), Some(gc)) = (end_cell(&g, q.start), end_cell(&g, q.goal)) else {
        return Ok(OracleResult::infeasible(
            "no free oracle cell next to the start or the goal".into(),
            v,
        ));
    };
    let path = match jps(&g, sc, gc) {
        Ok(p) => p,
        Err(PlanError::NoPath { .. }) => {
            return Ok(OracleResult::infeasible(
                format!(
                    "no path from the start to the goal keeps {r} µm from every obstacle and \
                     from the wall"
                ),
                v,
            ));
        }
        Err(e) => return Ok(OracleResult::infeasible(format!("oracle: {e}"), v)),
    };
    let mut pts = vec![q.start];
    pts.extend(path.cells.iter().map(|&(c, rr)| g.cell_center_world(c, rr)));
    pts.push(q.goal);
    let pulled = string_pull(&g, &pts);
    let length = length_um(&pulled);
    Ok(OracleResult {
        feasible: true,
        why: None,
        length_um: Some(length),
        grid_length_um: Some(path.length_um(&g)),
        time_s: Some(length / v),
        cruise_um_s: v,
        min_clearance_um: Some(path_clearance_um(q, &pulled)),
        path_um: pulled,
    })
}

/// The shapes the oracle plans around in `sc`: the static obstacles and every event that
/// does not move (a pop-up, at its place); moving events are left out.
pub fn oracle_shapes(sc: &Scenario) -> Vec<Shape> {
    let mut v = sc.world.obstacles.clone();
    v.extend(
        sc.world
            .events
            .iter()
            .filter(|e| e.velocity_um_s == [0.0, 0.0])
            .filter_map(|e| e.shape()),
    );
    v
}

/// The oracle's query for a navigate-mode scenario (no occupancy map: the oracle plans
/// shapes).
pub fn query_for(sc: &Scenario) -> Result<OracleQuery, WorldError> {
    if sc.world.map.is_some() {
        return Err(WorldError::BadSetting(
            "world.map: the oracle plans the scenario's shapes, not a map file".into(),
        ));
    }
    let goal = sc
        .task
        .goal
        .ok_or_else(|| WorldError::BadSetting("task.goal: the oracle needs a goal".into()))?;
    Ok(OracleQuery {
        workspace_um: sc.workspace_um(),
        shapes: oracle_shapes(sc),
        start: sc.task.start,
        goal,
        inflation_um: sc.navigation.inflation_radius_um + MAP_RESOLUTION_MARGIN_UM,
        cruise_um_s: crate::cruise::cruise_speed_um_s(sc)?,
        cell_um: ORACLE_CELL_UM,
    })
}

/// Runs the oracle on a scenario.
pub fn oracle_for(sc: &Scenario) -> Result<OracleResult, WorldError> {
    solve(&query_for(sc)?)
}
