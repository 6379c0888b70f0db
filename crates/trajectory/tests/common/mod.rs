//! Test helpers independent of the crate under test: brute-force inflation, clearance and a
//! grid A* (the `pathfinding` crate), so that the planner is checked against separate truth.
#![allow(dead_code)]

pub mod oracles;

use helinav_trajectory::{OccupancyGrid, PlannedTrajectory, SafeBox};

/// World square of cell (c, r).
pub fn cell_square(g: &OccupancyGrid, c: u32, r: u32) -> SafeBox {
    let s = g.cell_um;
    SafeBox {
        x_min: c as f64 * s,
        x_max: (c + 1) as f64 * s,
        y_min: (g.height - 1 - r) as f64 * s,
        y_max: (g.height - r) as f64 * s,
    }
}

pub fn blocked_squares(g: &OccupancyGrid) -> Vec<SafeBox> {
    let mut v = Vec::new();
    for r in 0..g.height {
        for c in 0..g.width {
            if g.is_blocked(c, r) {
                v.push(cell_square(g, c, r));
            }
        }
    }
    v
}

pub fn point_box(p: [f64; 2], b: &SafeBox) -> f64 {
    let dx = (b.x_min - p[0]).max(p[0] - b.x_max).max(0.0);
    let dy = (b.y_min - p[1]).max(p[1] - b.y_max).max(0.0);
    dx.hypot(dy)
}

pub fn box_box(a: &SafeBox, b: &SafeBox) -> f64 {
    let dx = (a.x_min - b.x_max).max(b.x_min - a.x_max).max(0.0);
    let dy = (a.y_min - b.y_max).max(b.y_min - a.y_max).max(0.0);
    dx.hypot(dy)
}

/// Brute-force clearance of `p` to a set of squares.
pub fn clearance(squares: &[SafeBox], p: [f64; 2]) -> f64 {
    squares
        .iter()
        .map(|b| point_box(p, b))
        .fold(f64::INFINITY, f64::min)
}

/// Brute-force distance from box `b` to the blocked cells of `g` within `reach` µm of it
/// (`reach` when none is nearer).
pub fn window_distance(g: &OccupancyGrid, b: &SafeBox, reach: f64) -> f64 {
    let s = g.cell_um;
    let h = g.height as f64;
    let c0 = ((b.x_min - reach) / s).floor().max(0.0) as u32;
    let c1 = (((b.x_max + reach) / s).floor() as i64).min(g.width as i64 - 1);
    let r0 = ((h - (b.y_max + reach) / s).floor()).max(0.0) as u32;
    let r1 = ((h - (b.y_min - reach) / s).floor() as i64).min(g.height as i64 - 1);
    let mut d = reach;
    if c1 < 0 || r1 < 0 {
        return d;
    }
    for r in r0..=r1 as u32 {
        for c in c0..=c1 as u32 {
            if g.is_blocked(c, r) {
                let q = SafeBox {
                    x_min: c as f64 * s,
                    x_max: (c + 1) as f64 * s,
                    y_min: (h - 1.0 - r as f64) * s,
                    y_max: (h - r as f64) * s,
                };
                d = d.min(box_box(b, &q));
            }
        }
    }
    d
}

/// Centre-to-centre inflation (as an EDT-based inflation does): a cell is blocked when its
/// centre is within `radius` of a blocked cell's centre.
pub fn inflate_centres(g: &OccupancyGrid, radius: f64) -> OccupancyGrid {
    let mut out = g.clone();
    let rc = (radius / g.cell_um).ceil() as i64;
    let lim = (radius / g.cell_um).powi(2) * (1.0 + 1e-12);
    for r in 0..g.height as i64 {
        for c in 0..g.width as i64 {
            if !g.is_blocked(c as u32, r as u32) {
                continue;
            }
            for dr in -rc..=rc {
                for dc in -rc..=rc {
                    let (cc, rr) = (c + dc, r + dr);
                    if cc < 0 || rr < 0 || cc >= g.width as i64 || rr >= g.height as i64 {
                        continue;
                    }
                    if ((dc * dc + dr * dr) as f64) <= lim {
                        out.set_blocked(cc as u32, rr as u32, true);
                    }
                }
            }
        }
    }
    out
}

/// Octile A* on the 8-connected grid without corner cutting; returns turning points as world
/// cell centres.
pub fn grid_path(g: &OccupancyGrid, start: (u32, u32), goal: (u32, u32)) -> Option<Vec<[f64; 2]>> {
    let free = |c: i64, r: i64| {
        c >= 0
            && r >= 0
            && c < g.width as i64
            && r < g.height as i64
            && !g.is_blocked(c as u32, r as u32)
    };
    let h = |p: &(i64, i64)| {
        let (dx, dy) = ((p.0 - goal.0 as i64).abs(), (p.1 - goal.1 as i64).abs());
        let (a, b) = (dx.max(dy), dx.min(dy));
        ((a - b) * 1000 + b * 1414) as u64
    };
    let (path, _) = pathfinding::prelude::astar(
        &(start.0 as i64, start.1 as i64),
        |&(c, r)| {
            let mut v = Vec::with_capacity(8);
            for (dc, dr) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (nc, nr) = (c + dc, r + dr);
                if !free(nc, nr) {
                    continue;
                }
                if dc != 0 && dr != 0 && !(free(c + dc, r) && free(c, r + dr)) {
                    continue;
                }
                v.push(((nc, nr), if dc != 0 && dr != 0 { 1414u64 } else { 1000 }));
            }
            v
        },
        h,
        |&p| p == (goal.0 as i64, goal.1 as i64),
    )?;
    let s = g.cell_um;
    let centre = |&(c, r): &(i64, i64)| {
        [
            (c as f64 + 0.5) * s,
            (g.height as f64 - 1.0 - r as f64 + 0.5) * s,
        ]
    };
    let mut pts = vec![centre(&path[0])];
    for w in 1..path.len() - 1 {
        let d0 = (path[w].0 - path[w - 1].0, path[w].1 - path[w - 1].1);
        let d1 = (path[w + 1].0 - path[w].0, path[w + 1].1 - path[w].1);
        if d0 != d1 {
            pts.push(centre(&path[w]));
        }
    }
    pts.push(centre(path.last().unwrap()));
    Some(pts)
}

/// Independent checks of a plan: dense samples (≤ 0.5 µm apart at the speed limit) inside
/// their boxes, within limits, clear of the squares by `required`; joints continuous to 1e-6;
/// rest at both ends; consecutive boxes overlapping; every box clear by its own clearance.
pub fn check_plan(plan: &PlannedTrajectory, squares: &[SafeBox], required: f64) {
    let s0 = plan.trajectory.segments[0].eval(0.0);
    assert!(
        s0.speed() < 1e-9 && s0.accel() < 1e-9,
        "not at rest at t = 0"
    );
    check_plan_with(
        plan,
        &|p| clearance(squares, p),
        &|b| {
            squares
                .iter()
                .map(|q| box_box(b, q))
                .fold(f64::INFINITY, f64::min)
        },
        required,
        required + squares.first().map_or(f64::INFINITY, |q| q.x_max - q.x_min),
    );
}

/// [`check_plan`] on a grid, with windowed brute-force distances.
pub fn check_plan_grid(plan: &PlannedTrajectory, g: &OccupancyGrid, required: f64) {
    let reach = required + 2.0 * g.cell_um;
    check_plan_with(
        plan,
        &|p| window_distance(g, &SafeBox::point(p), reach),
        &|b| window_distance(g, b, reach),
        required,
        required + g.cell_um,
    );
}

/// The checks of [`check_plan`] with given point and box clearance functions. `cap` is the
/// cap of the verification's reported minimum clearance (required + one cell).
pub fn check_plan_with(
    plan: &PlannedTrajectory,
    point_clear: &dyn Fn([f64; 2]) -> f64,
    box_clear: &dyn Fn(&SafeBox) -> f64,
    required: f64,
    cap: f64,
) {
    let mut own_min = f64::INFINITY;
    let tr = &plan.trajectory;
    assert!(plan.report.verification.passed());
    assert_eq!(plan.boxes.len(), tr.segments.len());
    for (k, b) in plan.boxes.iter().enumerate() {
        let near = box_clear(b);
        assert!(
            near >= plan.box_clearance_um[k] - 1e-6,
            "box {k} {b:?} only {near} from an obstacle"
        );
        assert!(plan.box_clearance_um[k] >= required - 1e-9);
        if k > 0 {
            assert!(
                b.intersection(&plan.boxes[k - 1]).is_some(),
                "boxes {} and {k} do not overlap",
                k - 1
            );
        }
    }
    for w in tr.segments.windows(2) {
        let (a, b) = (w[0].eval(w[0].t1), w[1].eval(w[1].t0));
        for (x, y) in [(a.p, b.p), (a.v, b.v), (a.a, b.a)] {
            assert!(
                (x[0] - y[0]).abs() < 1e-6 && (x[1] - y[1]).abs() < 1e-6,
                "joint at {}: {x:?} vs {y:?}",
                w[0].t1
            );
        }
    }
    let s0 = tr.segments[0].eval(0.0);
    let last = tr.segments.last().unwrap();
    let s1 = last.eval(last.t1);
    assert!(s1.speed() < 1e-6 && s1.accel() < 1e-6);
    assert!((s0.p[0] - plan.waypoints_um[0][0]).abs() < 1e-9);
    let goal = plan.waypoints_um.last().unwrap();
    assert!((s1.p[0] - goal[0]).abs() < 1e-6 && (s1.p[1] - goal[1]).abs() < 1e-6);
    let lim = plan.limits;
    for (k, seg) in tr.segments.iter().enumerate() {
        let n = ((seg.duration() * lim.speed_um_s / 0.5).ceil() as usize).max(4);
        for i in 0..=n {
            let t = seg.t0 + seg.duration() * i as f64 / n as f64;
            let st = seg.eval(t);
            assert!(
                plan.boxes[k].contains(st.p, 1e-2),
                "segment {k} leaves its box at t = {t}"
            );
            assert!(
                st.speed() <= lim.speed_um_s * (1.0 + 1e-4),
                "speed {} at t = {t}",
                st.speed()
            );
            assert!(
                st.accel() <= lim.accel_um_s2 * (1.0 + 1e-4),
                "accel {} at t = {t}",
                st.accel()
            );
            let cl = point_clear(st.p);
            own_min = own_min.min(cl);
            assert!(
                cl >= required - 1e-2,
                "clearance {cl} < {required} at t = {t}, p = {:?}",
                st.p
            );
        }
    }
    // The reported minimum clearance is the exact minimum over samples ≤ 1 µm apart (capped):
    // within 0.5 µm of the true minimum, as this sampling (≤ 0.5 µm apart) is within 0.25.
    let rep = plan.report.verification.min_clearance_um;
    assert!(
        rep <= own_min + 0.51 && rep >= own_min.min(cap) - 0.26,
        "reported minimum clearance {rep} vs {own_min} from independent samples (cap {cap})"
    );
}
