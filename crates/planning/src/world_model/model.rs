//! The world model: what the camera has shown, as one blocked grid, its inflation and its
//! distance field, kept up to date locally (docs/design.md §3.1, §3.10: one world model serves
//! the blockage check, the replan, IAPF's repulsion and the safety checks).
//!
//! Layers, all over the same `width × height` cells of `cell_um` µm (world frame as
//! docs/design.md §2: row 0 at the top):
//! - per-cell reference counts of the obstacles (shapes rasterised conservatively, every cell
//!   whose open square the shape's interior overlaps, as [`crate::rasterize_shapes`]), and an
//!   optional prior map ([`WorldModel::set_prior`]) kept as its own layer;
//! - the wall: the map's border ring of cells, always blocked ([`crate::wall`]: the workspace
//!   edge is an obstacle for every stage, docs/design.md §3.10);
//! - `blocked` = count > 0 or prior or wall;
//! - the squared centre-to-centre distance to the nearest blocked cell, exact up to the cap
//!   (`distance_cap_um`) and "beyond the cap" past it;
//! - `inflated` = every blocked cell, every cell whose centre lies within `inflation_radius_um`
//!   of an obstacle's *shape* (its exact signed distance: per-cell reference counts of each
//!   obstacle's R-neighbourhood), and every cell whose centre lies within the radius of a wall
//!   or prior cell's *square* ([`crate::inflate_true`] of those fixed layers). A grid path
//!   through free cell centres keeps the full radius from the known geometry, the clearance the
//!   corridors and their verification require (with the centre-to-centre rule of
//!   [`crate::inflate`] a free centre could lie `cell/√2` closer, and the corridor then failed on
//!   a path the grid allowed). The shapes are inflated from the shapes themselves, not from
//!   their conservative cells: inflating the cells as well would add up to a cell's width on
//!   either side of every passage (the cells reach up to a cell beyond the shape), and a passage
//!   that keeps the radius plus less than a cell from both walls was closed (the oracle's
//!   margin is one cell, and the camera's outlines already take some of it).
//!
//! An update re-rasterises only the changed shape and its R-neighbourhood and refreshes the
//! distance field on a window around the changed cells ([`super::local_inflation`]), never the
//! whole map.

use super::clearance::nearest_square;
use super::error::{WorldError, check_point};
use super::local_inflation::{BEYOND_CAP, Caps, CellRect, merge_dirty, refresh_window};
use crate::grid::OccupancyGrid;
use crate::raster::shape_cells;
use crate::wall::{block_border, border_gap_um, is_border_cell};
use helinav_core::Shape;
use std::collections::BTreeMap;

/// Size and radii of a [`WorldModel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldConfig {
    /// Workspace width, µm (> 0). The grid has `⌈width_um / cell_um⌉` columns, as
    /// [`crate::rasterize_shapes`].
    pub width_um: f64,
    /// Workspace height, µm (> 0); `⌈height_um / cell_um⌉` rows.
    pub height_um: f64,
    /// Cell side, µm (> 0), e.g. 5.
    pub cell_um: f64,
    /// Inflation radius R, µm (≥ 0): half the robot length plus a margin
    /// ([`crate::DEFAULT_INFLATION_UM`]).
    pub inflation_radius_um: f64,
    /// Distance cap, µm (≥ `inflation_radius_um`, > 0): distances and clearances are exact up
    /// to it; a larger cap makes updates slower (the refresh window grows with it). Set it to at
    /// least the largest clearance anyone asks about (e.g. IAPF's influence range λ_o).
    pub distance_cap_um: f64,
}

/// One obstacle: its true shape, the cells it set, those of them wholly inside the shape and
/// the cells of its R-neighbourhood (row-major indices), for exact removal.
#[derive(Debug, Clone)]
struct ObstacleRecord {
    shape: Shape,
    cells: Vec<u32>,
    core: Vec<u32>,
    near: Vec<u32>,
}

/// The map as the camera has shown it, with its inflation and distance field. `Clone` copies
/// every layer: a snapshot for a replan thread (bench `world_model`: ≈ 40–60 µs for the
/// 353 × 265 cells of a 2048 × 1536-px frame at 5 µm cells, on a loaded 2-core machine).
#[derive(Debug, Clone)]
pub struct WorldModel {
    config: WorldConfig,
    caps: Caps,
    /// Obstacles covering each cell (row-major).
    counts: Vec<u16>,
    /// Obstacles whose shape lies within R of each cell's centre (row-major).
    near_counts: Vec<u16>,
    /// Obstacles whose shape holds each cell's whole square (row-major).
    core_counts: Vec<u16>,
    prior: Option<OccupancyGrid>,
    blocked: OccupancyGrid,
    /// The wall and the prior alone (the cells no obstacle shape stands for).
    fixed: OccupancyGrid,
    /// `fixed` inflated by the square rule ([`crate::inflate_true`]).
    fixed_inflated: OccupancyGrid,
    /// `fixed` and every cell whose square lies wholly inside an obstacle's shape.
    interior: OccupancyGrid,
    inflated: OccupancyGrid,
    /// Squared centre distance to the nearest blocked cell, cells²; `BEYOND_CAP` past the cap.
    dist2: Vec<u32>,
    obstacles: BTreeMap<u32, ObstacleRecord>,
    version: u64,
}

fn positive(name: &str, v: f64) -> Result<(), WorldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(WorldError::BadArgument(format!(
            "{name} must be a positive finite number, got {v}"
        )))
    }
}

/// Largest `distance_cap_um` in cells: the distance field is kept exact up to this reach.
pub const MAX_DISTANCE_CAP_CELLS: f64 = 4096.0;

impl WorldModel {
    /// An empty world (no obstacle, no prior) of the configured size.
    ///
    /// Errors naming the key when a size is not positive and finite, the radius is negative or
    /// not finite, the cap is below the radius, or the grid would be too large.
    pub fn new(config: WorldConfig) -> Result<Self, WorldError> {
        positive("width_um", config.width_um)?;
        positive("height_um", config.height_um)?;
        positive("cell_um", config.cell_um)?;
        positive("distance_cap_um", config.distance_cap_um)?;
        let r = config.inflation_radius_um;
        if !(r.is_finite() && r >= 0.0) {
            return Err(WorldError::BadArgument(format!(
                "inflation_radius_um must be a finite number ≥ 0, got {r}"
            )));
        }
        if config.distance_cap_um < r {
            return Err(WorldError::BadArgument(format!(
                "distance_cap_um ({}) must be ≥ inflation_radius_um ({r})",
                config.distance_cap_um
            )));
        }
        let capc = config.distance_cap_um / config.cell_um;
        if capc > MAX_DISTANCE_CAP_CELLS {
            return Err(WorldError::BadArgument(format!(
                "distance_cap_um {} is {capc} cells of {} µm (max {MAX_DISTANCE_CAP_CELLS} cells)",
                config.distance_cap_um, config.cell_um
            )));
        }
        let mut blocked =
            crate::raster::rasterize_shapes(config.width_um, config.height_um, config.cell_um, &[])
                .map_err(|e| WorldError::BadArgument(e.to_string()))?;
        block_border(&mut blocked);
        let rc = r / config.cell_um;
        let caps = Caps {
            reach: capc.max(rc + 1.0).ceil() as i64,
            cap2: capc * capc * (1.0 + 1e-12),
        };
        let n = blocked.len();
        let (w, h) = (blocked.width, blocked.height);
        let fixed_inflated = crate::distance::inflate_true(&blocked, r);
        let mut m = WorldModel {
            config,
            caps,
            counts: vec![0; n],
            near_counts: vec![0; n],
            core_counts: vec![0; n],
            prior: None,
            inflated: fixed_inflated.clone(),
            fixed: blocked.clone(),
            interior: blocked.clone(),
            fixed_inflated,
            blocked,
            dist2: vec![BEYOND_CAP; n],
            obstacles: BTreeMap::new(),
            version: 0,
        };
        refresh_window(&m.blocked, &mut m.dist2, CellRect::whole(w, h), m.caps);
        Ok(m)
    }

    /// The configuration this model was built with.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// Inflation radius R, µm.
    pub fn inflation_radius_um(&self) -> f64 {
        self.config.inflation_radius_um
    }

    /// Distance cap, µm: clearances and distances are exact up to it.
    pub fn cap_um(&self) -> f64 {
        self.config.distance_cap_um
    }

    /// Blocked cells: every obstacle's cells, the prior's and the wall (the border ring,
    /// [`crate::wall`]).
    pub fn blocked(&self) -> &OccupancyGrid {
        &self.blocked
    }

    /// The inflated grid: every blocked cell, every cell whose centre lies within R of an
    /// obstacle's shape, and every cell whose centre lies within R of a wall or prior cell's
    /// square (see the module docs). The planners and the blockage check read this.
    pub fn inflated(&self) -> &OccupancyGrid {
        &self.inflated
    }

    /// The wall (the border ring), the prior, and every cell whose square lies wholly inside
    /// an obstacle's shape (its centre at least half a cell diagonal inside): cells that are
    /// obstacle through and through. With [`Self::shapes`] this is the exact geometry the
    /// corridors and the verification need: [`Self::blocked`] over-approximates each shape by
    /// up to a cell, and without the interior cells the corridor's clearance queries, which
    /// scan the grid outward to the nearest blocked cell, would cross the map to the wall.
    pub fn interior_blocked(&self) -> &OccupancyGrid {
        &self.interior
    }

    /// The prior map layer, if one was set.
    pub fn prior(&self) -> Option<&OccupancyGrid> {
        self.prior.as_ref()
    }

    /// Bumped by every successful update (add, remove, replace, prior); snapshots compare it.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The true shapes of the obstacles in the model, in increasing id order.
    pub fn shapes(&self) -> Vec<Shape> {
        self.obstacles.values().map(|o| o.shape.clone()).collect()
    }

    /// The obstacles as (id, shape), in increasing id order.
    pub fn obstacles(&self) -> impl Iterator<Item = (u32, &Shape)> + '_ {
        self.obstacles.iter().map(|(&id, o)| (id, &o.shape))
    }

    /// The shape of obstacle `id`, if present.
    pub fn shape(&self, id: u32) -> Option<&Shape> {
        self.obstacles.get(&id).map(|o| &o.shape)
    }

    /// Distance, µm, from the centre of cell (c, r) to the centre of the nearest blocked cell
    /// (as [`crate::DistanceField::distance_um`]) when it is ≤ the cap; `None` beyond the cap
    /// or for a cell outside the grid.
    pub fn centre_distance_um(&self, c: u32, r: u32) -> Option<f64> {
        if c >= self.blocked.width || r >= self.blocked.height {
            return None;
        }
        let d2 = self.dist2[r as usize * self.blocked.width as usize + c as usize];
        (d2 != BEYOND_CAP).then(|| (d2 as f64).sqrt() * self.config.cell_um)
    }

    /// Adds obstacle `id` with its true shape: every cell the shape's interior overlaps becomes
    /// blocked; inflation and distances are refreshed locally.
    ///
    /// Errors (changing nothing) on an invalid shape, an id already present, a shape that
    /// touches no cell of the map, or more than 65 535 obstacles on one cell.
    pub fn add_obstacle(&mut self, id: u32, shape: &Shape) -> Result<(), WorldError> {
        if self.obstacles.contains_key(&id) {
            return Err(WorldError::DuplicateObstacle(id));
        }
        let cells = self.raster_cells(id, shape)?;
        let near = self.near_cells(shape);
        let core = self.core_cells(shape, &cells);
        let mut dirty = None;
        self.stamp(&cells, true, &mut dirty);
        self.stamp_near(&near, true);
        self.stamp_core(&core, true);
        self.obstacles.insert(
            id,
            ObstacleRecord {
                shape: shape.clone(),
                cells,
                core,
                near,
            },
        );
        self.refresh(dirty.into_iter().collect());
        Ok(())
    }

    /// Removes obstacle `id` and returns its shape; a cell stays blocked while another obstacle
    /// or the prior still covers it. Errors when `id` is unknown.
    pub fn remove_obstacle(&mut self, id: u32) -> Result<Shape, WorldError> {
        let rec = self
            .obstacles
            .remove(&id)
            .ok_or(WorldError::UnknownObstacle(id))?;
        let mut dirty = None;
        self.stamp(&rec.cells, false, &mut dirty);
        self.stamp_near(&rec.near, false);
        self.stamp_core(&rec.core, false);
        self.refresh(dirty.into_iter().collect());
        Ok(rec.shape)
    }

    /// Replaces obstacle `id`'s shape (a moved or re-estimated obstacle): one update refreshing
    /// the windows around the old and the new cells. Errors (changing nothing) when `id` is
    /// unknown or the new shape is refused as by [`Self::add_obstacle`].
    pub fn replace_obstacle(&mut self, id: u32, shape: &Shape) -> Result<(), WorldError> {
        if !self.obstacles.contains_key(&id) {
            return Err(WorldError::UnknownObstacle(id));
        }
        let cells = self.raster_cells(id, shape)?;
        let near = self.near_cells(shape);
        let core = self.core_cells(shape, &cells);
        let old = self.obstacles.remove(&id).expect("checked above");
        let (mut d_old, mut d_new) = (None, None);
        self.stamp(&old.cells, false, &mut d_old);
        self.stamp_near(&old.near, false);
        self.stamp_core(&old.core, false);
        self.stamp(&cells, true, &mut d_new);
        self.stamp_near(&near, true);
        self.stamp_core(&core, true);
        self.obstacles.insert(
            id,
            ObstacleRecord {
                shape: shape.clone(),
                cells,
                core,
                near,
            },
        );
        self.refresh(d_old.into_iter().chain(d_new).collect());
        Ok(())
    }

    /// Sets the prior map (a map the planner is given, e.g. a channel design; docs/design.md
    /// §3.10) as its own layer: its blocked cells count as blocked until [`Self::clear_prior`].
    /// Recomputes the whole map (a one-off). Errors when its size or cell size differ.
    pub fn set_prior(&mut self, prior: &OccupancyGrid) -> Result<(), WorldError> {
        let b = &self.blocked;
        if prior.width != b.width || prior.height != b.height || prior.cell_um != b.cell_um {
            return Err(WorldError::BadArgument(format!(
                "prior map is {} × {} cells of {} µm, the world model {} × {} cells of {} µm",
                prior.width, prior.height, prior.cell_um, b.width, b.height, b.cell_um
            )));
        }
        self.prior = Some(prior.clone());
        self.rebuild_blocked();
        Ok(())
    }

    /// Removes the prior layer (whole-map recompute).
    pub fn clear_prior(&mut self) {
        self.prior = None;
        self.rebuild_blocked();
    }

    /// True when `p_um` lies in a free cell of the inflated grid; a point outside the map is
    /// not free. Errors on a non-finite point.
    pub fn is_free_inflated(&self, p_um: [f64; 2]) -> Result<bool, WorldError> {
        check_point("p_um", p_um)?;
        Ok(self
            .inflated
            .cell_of_world(p_um)
            .is_some_and(|(c, r)| !self.inflated.is_blocked(c, r)))
    }

    /// Clearance of `p_um`, µm: the exact Euclidean distance to the nearest blocked cell's
    /// square (0 on or inside one), saturated at [`Self::cap_um`] (a value equal to the cap means
    /// "at least the cap"). The wall (the map's border ring) is blocked, so this is also at most
    /// the distance to the workspace edge. Errors on a non-finite point or one outside the map.
    pub fn clearance_um(&self, p_um: [f64; 2]) -> Result<f64, WorldError> {
        self.check_in_map(p_um)?;
        Ok(nearest_square(&self.blocked, p_um, self.cap_um(), false)
            .map_or(self.cap_um(), |n| n.dist_um))
    }

    /// The nearest blocked cell within the cap, the wall's (the border ring) included: `(distance
    /// µm, unit vector pointing away from it)`, or `None` when none lies within
    /// [`Self::cap_um`]. Near the workspace edge and away from obstacles this is the wall's
    /// distance and its inward normal. Exact: the distance is to the
    /// nearest point `q` of the nearest blocked square and the direction is `(p − q)/|p − q|`
    /// (the distance field's gradient, for IAPF's repulsion, eq. 11). Inside a blocked cell the
    /// distance is 0 and the direction points toward the nearest free cell (its nearest point,
    /// or its centre when `p` is on its edge); `[0, 0]` when no free cell lies within the cap.
    /// Errors on a non-finite point or one outside the map.
    pub fn nearest_obstacle(&self, p_um: [f64; 2]) -> Result<Option<(f64, [f64; 2])>, WorldError> {
        self.check_in_map(p_um)?;
        let Some(n) = nearest_square(&self.blocked, p_um, self.cap_um(), false) else {
            return Ok(None);
        };
        if n.dist_um > 0.0 {
            let v = [p_um[0] - n.point_um[0], p_um[1] - n.point_um[1]];
            return Ok(Some((n.dist_um, [v[0] / n.dist_um, v[1] / n.dist_um])));
        }
        let dir = match nearest_square(&self.blocked, p_um, self.cap_um(), true) {
            None => [0.0, 0.0],
            Some(f) => {
                let target = if f.dist_um > 0.0 {
                    f.point_um
                } else {
                    self.blocked.cell_center_world(f.cell.0, f.cell.1)
                };
                let v = [target[0] - p_um[0], target[1] - p_um[1]];
                let len = v[0].hypot(v[1]);
                [v[0] / len, v[1] / len]
            }
        };
        Ok(Some((0.0, dir)))
    }

    fn check_in_map(&self, p_um: [f64; 2]) -> Result<(), WorldError> {
        check_point("p_um", p_um)?;
        if self.blocked.cell_of_world(p_um).is_none() {
            return Err(WorldError::PointOutsideMap {
                point_um: p_um,
                width_um: self.blocked.width_um(),
                height_um: self.blocked.height_um(),
            });
        }
        Ok(())
    }

    /// The cells (row-major indices) a valid shape overlaps; errors as `add_obstacle`.
    fn raster_cells(&self, id: u32, shape: &Shape) -> Result<Vec<u32>, WorldError> {
        shape
            .validate()
            .map_err(|e| WorldError::BadArgument(format!("obstacle {id}: {e}")))?;
        let g = &self.blocked;
        let mut cells = Vec::new();
        for (c, r) in shape_cells(g, shape) {
            let i = r * g.width + c;
            if self.counts[i as usize] == u16::MAX {
                return Err(WorldError::BadArgument(format!(
                    "obstacle {id}: more than {} obstacles on cell ({c}, {r})",
                    u16::MAX
                )));
            }
            cells.push(i);
        }
        if cells.is_empty() {
            return Err(WorldError::OutsideMap {
                id,
                bbox_um: shape.bbox(),
                width_um: g.width_um(),
                height_um: g.height_um(),
            });
        }
        Ok(cells)
    }

    /// Adds (or removes) one reference on each cell; records the cells whose blocked state
    /// changed in `dirty`.
    fn stamp(&mut self, cells: &[u32], add: bool, dirty: &mut Option<CellRect>) {
        let w = self.blocked.width;
        for &i in cells {
            let n = &mut self.counts[i as usize];
            let was = *n > 0;
            if add {
                *n += 1;
            } else {
                *n -= 1;
            }
            let now = *n > 0;
            let (c, r) = (i % w, i / w);
            let fixed = is_border_cell(w, self.blocked.height, c, r)
                || self.prior.as_ref().is_some_and(|p| p.is_blocked(c, r));
            if was != now && !fixed {
                self.blocked.set_blocked(c, r, now);
                self.refresh_inflated_cell(i);
                let (c, r) = (c as i64, r as i64);
                match dirty {
                    Some(d) => d.include(c, r),
                    None => *dirty = Some(CellRect::cell(c, r)),
                }
            }
        }
    }

    /// The cells (row-major indices) whose centre lies within R of a (valid) shape (signed
    /// distance ≤ R, with the slack of [`crate::inflate_true`]): the shape's bounding box grown
    /// by R, clipped to the map, each centre tested exactly.
    fn near_cells(&self, shape: &Shape) -> Vec<u32> {
        let g = &self.blocked;
        let s = g.cell_um;
        let r = self.config.inflation_radius_um * (1.0 + 5e-13);
        let [x0, y0, x1, y1] = shape.bbox();
        let (w, h) = (g.width as f64, g.height as f64);
        // Columns whose centre x = (c + ½)s lies in [x0 − R, x1 + R]; rows likewise from the
        // bottom (j = H − 1 − r).
        let c0 = ((x0 - r) / s - 0.5).ceil().max(0.0);
        let c1 = ((x1 + r) / s - 0.5).floor().min(w - 1.0);
        let j0 = ((y0 - r) / s - 0.5).ceil().max(0.0);
        let j1 = ((y1 + r) / s - 0.5).floor().min(h - 1.0);
        let mut out = Vec::new();
        if c0 > c1 || j0 > j1 {
            return out;
        }
        for j in (j0 as u32..=j1 as u32).rev() {
            let row = g.height - 1 - j;
            for c in c0 as u32..=c1 as u32 {
                if shape.signed_distance(g.cell_center_world(c, row)) <= r {
                    out.push(row * g.width + c);
                }
            }
        }
        out
    }

    /// The cells of `cells` (a shape's raster cells) whose square lies wholly inside the shape:
    /// centre at least half a cell diagonal inside (signed distance).
    fn core_cells(&self, shape: &Shape, cells: &[u32]) -> Vec<u32> {
        let g = &self.blocked;
        let depth = g.cell_um * std::f64::consts::FRAC_1_SQRT_2 * (1.0 + 1e-9);
        cells
            .iter()
            .copied()
            .filter(|&i| {
                let p = g.cell_center_world(i % g.width, i / g.width);
                shape.signed_distance(p) <= -depth
            })
            .collect()
    }

    /// Adds (or removes) one obstacle's interior reference on each cell, keeping the interior
    /// layer in step.
    fn stamp_core(&mut self, cells: &[u32], add: bool) {
        let w = self.blocked.width;
        for &i in cells {
            let n = &mut self.core_counts[i as usize];
            if add {
                *n += 1;
            } else {
                *n -= 1;
            }
            let (c, r) = (i % w, i / w);
            let v = *n > 0 || self.fixed.is_blocked(c, r);
            self.interior.set_blocked(c, r, v);
        }
    }

    /// Adds (or removes) one obstacle's R-neighbourhood reference on each cell, keeping the
    /// inflated layer in step.
    fn stamp_near(&mut self, cells: &[u32], add: bool) {
        for &i in cells {
            let n = &mut self.near_counts[i as usize];
            let was = *n > 0;
            if add {
                *n = n.saturating_add(1);
            } else {
                *n -= 1;
            }
            if was != (*n > 0) {
                self.refresh_inflated_cell(i);
            }
        }
    }

    /// Sets one cell of the inflated layer from the layers it is the union of.
    fn refresh_inflated_cell(&mut self, i: u32) {
        let w = self.blocked.width;
        let (c, r) = (i % w, i / w);
        let v = self.near_counts[i as usize] > 0
            || self.blocked.is_blocked(c, r)
            || self.fixed_inflated.is_blocked(c, r);
        self.inflated.set_blocked(c, r, v);
    }

    /// Refreshes the distance field around the changed rectangles and bumps the version.
    fn refresh(&mut self, dirty: Vec<CellRect>) {
        for d in merge_dirty(dirty, self.caps.reach) {
            refresh_window(&self.blocked, &mut self.dist2, d, self.caps);
        }
        self.version += 1;
    }

    /// Signed distance, µm, from `p_um` to the wall (the inner side of the border ring,
    /// [`crate::border_gap_um`]); ≤ 0 on the ring or off the map.
    pub fn wall_gap_um(&self, p_um: [f64; 2]) -> f64 {
        border_gap_um(&self.blocked, p_um)
    }

    /// Rebuilds `blocked` and the fixed layers from the counts, the prior and the wall, then
    /// every derived layer.
    fn rebuild_blocked(&mut self) {
        let (w, h) = (self.blocked.width, self.blocked.height);
        for r in 0..h {
            for c in 0..w {
                let f = is_border_cell(w, h, c, r)
                    || self.prior.as_ref().is_some_and(|p| p.is_blocked(c, r));
                self.fixed.set_blocked(c, r, f);
                self.interior
                    .set_blocked(c, r, f || self.core_counts[(r * w + c) as usize] > 0);
                self.blocked
                    .set_blocked(c, r, f || self.counts[(r * w + c) as usize] > 0);
            }
        }
        self.fixed_inflated =
            crate::distance::inflate_true(&self.fixed, self.config.inflation_radius_um);
        for i in 0..w * h {
            self.refresh_inflated_cell(i);
        }
        self.refresh(vec![CellRect::whole(w, h)]);
    }
}
