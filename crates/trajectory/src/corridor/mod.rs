//! Safe corridors: a chain of axis-aligned boxes covering the global path (Section III-A-2).
//!
//! Every box keeps a clearance c from the *true* obstacle geometry (blocked cells of the
//! un-inflated grid as squares, and the shapes), exact in continuous coordinates
//! ([`ObstacleIndex::side_limit`]): a robot centre anywhere in the box is at least c from every
//! obstacle, whatever the cell size. c is the inflation radius, lowered by at most the stated
//! tolerance only where the start, the goal or the (grid-discretised) path come closer. A box
//! that keeps clearance ≥ the inflation radius is free on any inflated grid built from the same
//! obstacles by that radius.
//!
//! Two sizing rules:
//! - [`CorridorMode::Maximal`] (default): from a seed, grow all four sides in rounds of one
//!   growth step until each is blocked (Btraj's cube inflation, in continuous coordinates). The
//!   next box is seeded at the farthest path point inside the current one, so consecutive boxes
//!   always share that point; it is grown and the walk continues from the farthest path point
//!   it contains.
//! - [`CorridorMode::Paper`] (eq. 4): waypoints sampled every l/2 along the path, each the seed
//!   of a box whose sides extend at most 3/4·l from it (sides ≤ 3/2·l; ≥ 3/4·l where the free
//!   space allows).
//!
//! Why maximal is the default: larger boxes give the optimiser room to round corners (shorter,
//! smoother, faster trajectories), need far fewer segments (a smaller QP), and do not fail in
//! passages narrower than 3/4·l, where the paper's lower bound cannot be met.

mod chain;
pub mod grow;
pub mod obstacles;
pub mod safe_box;

pub use grow::grow_box;

use crate::corridor::obstacles::ObstacleIndex;
use crate::corridor::safe_box::SafeBox;
use crate::error::{CorridorStall, TrajectoryError};
use crate::reference::Polyline;
use crate::settings::{CorridorMode, TrajectorySettings};
use helinav_core::Vec2;

/// The corridor chain and how it maps onto the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Corridor {
    /// The boxes, one per trajectory segment, in path order; consecutive boxes intersect.
    pub boxes: Vec<SafeBox>,
    /// The clearance each box keeps from the true obstacles, µm.
    pub clearance_um: Vec<f64>,
    /// Arc length along the path assigned to each joint between boxes k and k+1, µm
    /// (increasing; `boxes.len() − 1` entries). Used for time allocation and f_d.
    pub joint_arclen_um: Vec<f64>,
    /// The path the corridor covers.
    pub path: Polyline,
}

/// Densified path: points at most `step` apart, with their arc lengths.
fn densify(path: &Polyline, step: f64) -> (Vec<Vec2>, Vec<f64>) {
    if path.points.len() == 1 {
        return (vec![path.points[0]], vec![0.0]);
    }
    let count = |e: usize| (((path.cum[e + 1] - path.cum[e]) / step).ceil() as usize).max(1);
    let total = (0..path.points.len() - 1).map(count).sum::<usize>() + 1;
    let mut pts = Vec::with_capacity(total);
    let mut arc = Vec::with_capacity(total);
    for e in 0..path.points.len() - 1 {
        let (a, b) = (path.points[e], path.points[e + 1]);
        let len = path.cum[e + 1] - path.cum[e];
        let n = count(e);
        for i in 0..n {
            let f = i as f64 / n as f64;
            pts.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
            arc.push(path.cum[e] + f * len);
        }
    }
    pts.push(*path.points.last().unwrap());
    arc.push(path.length());
    (pts, arc)
}

/// Builds the corridor along `path` (world µm, start first, goal last).
pub fn build_corridor(
    idx: &ObstacleIndex,
    path: &[Vec2],
    settings: &TrajectorySettings,
) -> Result<Corridor, TrajectoryError> {
    let poly = Polyline::new(path);
    check_path(&poly)?;
    let cell = idx.cell_um();
    let c_full = settings.inflation_radius_um;
    let g = Growth {
        idx,
        c_full,
        c_min: settings.required_clearance_um(),
        step: if settings.growth_step_um > 0.0 {
            settings.growth_step_um
        } else {
            cell.max(settings.robot_length_um / 4.0)
        },
        probe: c_full + cell,
        cell,
    };
    check_endpoints(&g, &poly)?;
    let chain = match settings.corridor {
        CorridorMode::Maximal => {
            let spacing = (cell.min(c_full.max(cell * 0.5)) * 0.5).clamp(0.25, 10.0);
            let (pts, arc) = densify(&poly, spacing);
            chain::maximal(&g, &chain::DensePath::new(pts, arc))?
        }
        CorridorMode::Paper => chain::paper(&g, &poly, settings.robot_length_um)?,
    };
    Ok(Corridor {
        boxes: chain.boxes,
        clearance_um: chain.clearance_um,
        joint_arclen_um: chain.joint_arclen_um,
        path: poly,
    })
}

/// The path must have a point and only finite ones.
fn check_path(poly: &Polyline) -> Result<(), TrajectoryError> {
    if poly.points.is_empty() {
        return Err(TrajectoryError::BadInput("empty path".into()));
    }
    if poly
        .points
        .iter()
        .any(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(TrajectoryError::BadInput(
            "path has a non-finite point".into(),
        ));
    }
    Ok(())
}

/// The start and the goal must lie in the map and keep the required clearance.
fn check_endpoints(g: &Growth, poly: &Polyline) -> Result<(), TrajectoryError> {
    for (what, p) in [
        ("start", poly.points[0]),
        ("goal", *poly.points.last().unwrap()),
    ] {
        let b = g.idx.bounds();
        if !b.contains(p, 0.0) {
            return Err(TrajectoryError::OutsideMap {
                what,
                point: p,
                width_um: b.x_max,
                height_um: b.y_max,
            });
        }
        let cl = g.idx.clearance_um(p, g.probe);
        if cl < g.c_min {
            return Err(TrajectoryError::TooClose {
                what,
                point: p,
                clearance_um: cl,
                required_um: g.c_min,
            });
        }
    }
    Ok(())
}

/// How boxes are grown: the index, the two clearances and the growth step.
struct Growth<'a> {
    idx: &'a ObstacleIndex,
    /// The full clearance (the inflation radius), µm.
    c_full: f64,
    /// The required clearance (the inflation radius less the tolerance), µm.
    c_min: f64,
    /// Growth step, µm.
    step: f64,
    /// Cap of the clearance queries, µm.
    probe: f64,
    /// Cell size, µm.
    cell: f64,
}

impl Growth<'_> {
    /// A box grown from `init` within `cap` keeping the full clearance, or (`relax`) the
    /// required one; with the clearance it keeps.
    fn grow(&self, init: SafeBox, cap: &SafeBox, relax: bool) -> Option<(SafeBox, f64)> {
        let c = if relax { self.c_min } else { self.c_full };
        grow_box(self.idx, init, c, self.step, cap).map(|b| (b, c))
    }

    /// The error of a corridor that cannot continue at `p` because of `stall`; a path point
    /// closer than the required clearance is reported as that, whatever the chain tried.
    fn blocked_at(&self, p: Vec2, stall: CorridorStall) -> TrajectoryError {
        let clearance_um = self.idx.clearance_um(p, self.probe);
        TrajectoryError::CorridorBlocked {
            at: p,
            clearance_um,
            required_um: self.c_min,
            stall: if clearance_um < self.c_min {
                CorridorStall::PathTooClose
            } else {
                stall
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_planning::OccupancyGrid;

    #[test]
    fn maximal_boxes_reach_obstacles_exactly_and_chain() {
        // A wall with a gap: 40 × 20 cells of 5 µm.
        let mut rows = vec![String::from("........................................"); 20];
        for (r, row) in rows.iter_mut().enumerate() {
            if !(7..=12).contains(&r) {
                row.replace_range(20..21, "#");
            }
        }
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        let g = OccupancyGrid::from_rows(&refs, 5.0).unwrap();
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let s = TrajectorySettings {
            inflation_radius_um: 6.0,
            clearance_tolerance_um: 0.5,
            robot_length_um: 10.0,
            ..Default::default()
        };
        let path = [[20.0, 20.0], [100.0, 50.0], [180.0, 80.0]];
        let cor = build_corridor(&idx, &path, &s).unwrap();
        assert!(cor.boxes.len() >= 2);
        assert_eq!(cor.joint_arclen_um.len(), cor.boxes.len() - 1);
        for (k, b) in cor.boxes.iter().enumerate() {
            assert!(idx.box_is_clear(b, 6.0 - 1e-6), "box {k} {b:?}");
            if k > 0 {
                assert!(b.intersection(&cor.boxes[k - 1]).is_some());
            }
        }
        assert!(cor.boxes[0].contains(path[0], 0.0));
        assert!(cor.boxes.last().unwrap().contains(path[2], 0.0));
        // The first box spans the left room up to 6 µm before the wall at x = 100.
        assert!(
            (cor.boxes[0].x_max - 94.0).abs() < 1e-6,
            "{:?}",
            cor.boxes[0]
        );
    }
}
