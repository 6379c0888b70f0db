//! The true obstacle geometry in continuous world coordinates, and exact clearance queries on it.
//!
//! Obstacles are the blocked cells of the *un-inflated* grid, each a closed square, plus any
//! [`Shape`]s given. Clearance is the Euclidean distance (µm) from a point or a box to the
//! nearest obstacle, exact whatever the cell size (a map cell may be larger than the robot, or
//! much smaller). Queries are answered from per-row and per-column "nearest blocked cell"
//! tables, so a clearance query costs O(clearance / cell) lookups. Box queries split the lines
//! (rows or columns) a box spans into its *interior* lines (gap 0 across, so each needs the
//! full clearance along) and the *fringe* lines beyond its ends (the rounded corners of the
//! clearance region): the interior lines are answered together from a summed-area table of
//! blocked cells ([`BlockCount`]; one rectangle test, or a galloping search for the nearest
//! blocked line), the fringe lines one by one, skipped without a square root where a bound
//! shows they cannot decide the answer. A box-side limit thus costs O(clearance / cell +
//! log(distance / cell)) and a box test O(clearance / cell), whatever the box's size, and both
//! return exactly what a line-by-line scan of every spanned line returns (the tests compare
//! them bit for bit).
//!
//! Internally lengths are in cell units with `u = x / s`, `w = y / s` and the row index counted
//! from the bottom (`j = H − 1 − r`), so cell (c, j) covers `[c, c+1] × [j, j+1]`.

pub mod block_count;
mod clearance;
pub mod geometry;
mod side_limits;

pub use geometry::{box_shape_distance, point_box_distance};
pub use side_limits::{GrowthMemo, Side};

use crate::corridor::obstacles::block_count::BlockCount;
use crate::corridor::safe_box::SafeBox;
use crate::error::TrajectoryError;
use helinav_core::Shape;
use helinav_planning::OccupancyGrid;

/// Exact clearance queries on the un-inflated grid and the shapes.
#[derive(Debug, Clone)]
pub struct ObstacleIndex {
    w: usize,
    h: usize,
    s: f64,
    /// `right[j*(w+1) + c]`: smallest blocked column ≥ c in bottom-row j, or `w`.
    right: Vec<u32>,
    /// `left[j*(w+1) + c]`: 1 + largest blocked column ≤ min(c, w−1) in row j, or 0.
    left: Vec<u32>,
    /// `up[c*(h+1) + j]`: smallest blocked bottom-row ≥ j in column c, or `h`.
    up: Vec<u32>,
    /// `down[c*(h+1) + j]`: 1 + largest blocked bottom-row ≤ min(j, h−1) in column c, or 0.
    down: Vec<u32>,
    /// Summed-area table of the blocked cells (bottom-based rows).
    count: BlockCount,
    shapes: Vec<Shape>,
    /// Each shape's bounding box: a lower bound of its distance that is cheap to take, so that
    /// a shape far from a query is passed over without its exact distance (same answers).
    shape_boxes: Vec<SafeBox>,
    any_blocked: bool,
}

/// `x.floor() as i64`, without a libm call (exact for every f64, NaN → 0, saturating).
#[inline]
pub(crate) fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// `x.ceil() as i64`, without a libm call (exact for every f64, NaN → 0, saturating).
#[inline]
pub(crate) fn ceil_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

/// `x.floor().max(0.0) as usize`, without a libm call (exact for every f64, NaN → 0).
#[inline]
pub(crate) fn floor_usize0(x: f64) -> usize {
    // Truncation is the floor for x ≥ 0; negative values and NaN saturate to 0.
    x as usize
}

impl ObstacleIndex {
    /// Builds the tables from the un-inflated grid and validates the shapes.
    pub fn new(grid: &OccupancyGrid, shapes: &[Shape]) -> Result<Self, TrajectoryError> {
        let s = grid.cell_um;
        if !(s.is_finite() && s > 0.0) {
            return Err(TrajectoryError::BadInput(format!(
                "grid cell size must be a positive finite number of µm, got {s}"
            )));
        }
        let (w, h) = (grid.width as usize, grid.height as usize);
        if w == 0 || h == 0 {
            return Err(TrajectoryError::BadInput("grid has no cells".into()));
        }
        for (i, sh) in shapes.iter().enumerate() {
            sh.validate()
                .map_err(|e| TrajectoryError::BadInput(format!("shape {i}: {e}")))?;
        }
        // Bottom-based occupancy.
        let mut occ = vec![false; w * h];
        let mut any_blocked = false;
        for j in 0..h {
            let r = (h - 1 - j) as u32;
            for c in 0..w {
                let b = grid.is_blocked(c as u32, r);
                occ[j * w + c] = b;
                any_blocked |= b;
            }
        }
        let mut right = vec![0u32; h * (w + 1)];
        let mut left = vec![0u32; h * (w + 1)];
        for j in 0..h {
            let base = j * (w + 1);
            right[base + w] = w as u32;
            for c in (0..w).rev() {
                right[base + c] = if occ[j * w + c] {
                    c as u32
                } else {
                    right[base + c + 1]
                };
            }
            let mut last = 0u32;
            for c in 0..w {
                if occ[j * w + c] {
                    last = c as u32 + 1;
                }
                left[base + c] = last;
            }
            left[base + w] = last;
        }
        let mut up = vec![0u32; w * (h + 1)];
        let mut down = vec![0u32; w * (h + 1)];
        for c in 0..w {
            let base = c * (h + 1);
            up[base + h] = h as u32;
            for j in (0..h).rev() {
                up[base + j] = if occ[j * w + c] {
                    j as u32
                } else {
                    up[base + j + 1]
                };
            }
            let mut last = 0u32;
            for j in 0..h {
                if occ[j * w + c] {
                    last = j as u32 + 1;
                }
                down[base + j] = last;
            }
            down[base + h] = last;
        }
        Ok(ObstacleIndex {
            w,
            h,
            s,
            right,
            left,
            up,
            down,
            count: BlockCount::new(w, h, &occ),
            shapes: shapes.to_vec(),
            shape_boxes: shapes
                .iter()
                .map(|sh| {
                    let [x_min, y_min, x_max, y_max] = sh.bbox();
                    SafeBox {
                        x_min,
                        y_min,
                        x_max,
                        y_max,
                    }
                })
                .collect(),
            any_blocked,
        })
    }

    /// Cell size, µm.
    pub fn cell_um(&self) -> f64 {
        self.s
    }

    /// The map's extent `[0, width_um] × [0, height_um]`.
    pub fn bounds(&self) -> SafeBox {
        SafeBox {
            x_min: 0.0,
            y_min: 0.0,
            x_max: self.w as f64 * self.s,
            y_max: self.h as f64 * self.s,
        }
    }

    /// The shapes this index checks besides the grid.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    #[inline]
    fn next_right(&self, j: usize, c: usize) -> usize {
        self.right[j * (self.w + 1) + c.min(self.w)] as usize
    }
    /// Largest blocked column ≤ c, or None.
    #[inline]
    fn prev_left(&self, j: usize, c: i64) -> Option<usize> {
        if c < 0 {
            return None;
        }
        let v = self.left[j * (self.w + 1) + (c as usize).min(self.w)];
        (v > 0).then(|| v as usize - 1)
    }
    #[inline]
    fn next_up(&self, c: usize, j: usize) -> usize {
        self.up[c * (self.h + 1) + j.min(self.h)] as usize
    }
    #[inline]
    fn prev_down(&self, c: usize, j: i64) -> Option<usize> {
        if j < 0 {
            return None;
        }
        let v = self.down[c * (self.h + 1) + (j as usize).min(self.h)];
        (v > 0).then(|| v as usize - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_core::Vec2;

    fn brute_clearance(g: &OccupancyGrid, p: Vec2) -> f64 {
        let mut d = f64::INFINITY;
        for r in 0..g.height {
            for c in 0..g.width {
                if g.is_blocked(c, r) {
                    let s = g.cell_um;
                    let b = SafeBox {
                        x_min: c as f64 * s,
                        x_max: (c + 1) as f64 * s,
                        y_min: (g.height - 1 - r) as f64 * s,
                        y_max: (g.height - r) as f64 * s,
                    };
                    d = d.min(point_box_distance(p, &b));
                }
            }
        }
        d
    }

    /// A 10 × 6 grid of 7 µm cells with scattered blocked cells and a 2-cell bar.
    fn scattered_grid() -> OccupancyGrid {
        OccupancyGrid::from_rows(
            &[
                "..........",
                "..#.......",
                "......##..",
                "..........",
                "#.........",
                ".......#..",
            ],
            7.0,
        )
        .unwrap()
    }

    #[test]
    fn clearance_matches_brute_force() {
        let g = scattered_grid();
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        for i in 0..50 {
            for k in 0..30 {
                let p = [i as f64 * 1.37 + 0.1, k as f64 * 1.41 + 0.05];
                let want = brute_clearance(&g, p).min(1e9);
                let got = idx.grid_clearance_um(p, 1e9);
                assert!((want - got).abs() < 1e-9, "{p:?}: {want} vs {got}");
            }
        }
    }

    #[test]
    fn box_clearance_matches_brute_force() {
        let g = scattered_grid();
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let mut squares = Vec::new();
        for r in 0..g.height {
            for c in 0..g.width {
                if g.is_blocked(c, r) {
                    let s = g.cell_um;
                    squares.push(SafeBox {
                        x_min: c as f64 * s,
                        x_max: (c + 1) as f64 * s,
                        y_min: (g.height - 1 - r) as f64 * s,
                        y_max: (g.height - r) as f64 * s,
                    });
                }
            }
        }
        let box_box = |a: &SafeBox, b: &SafeBox| {
            let dx = (a.x_min - b.x_max).max(b.x_min - a.x_max).max(0.0);
            let dy = (a.y_min - b.y_max).max(b.y_min - a.y_max).max(0.0);
            dx.hypot(dy)
        };
        let mut checked = 0;
        for i in 0..40 {
            for k in 0..25 {
                let (x, y) = (i as f64 * 1.73 - 3.0, k as f64 * 1.69 - 2.0);
                for (wd, ht) in [(0.0, 0.0), (3.1, 0.7), (9.4, 12.2), (0.2, 20.5)] {
                    let b = SafeBox {
                        x_min: x,
                        y_min: y,
                        x_max: x + wd,
                        y_max: y + ht,
                    };
                    let want = squares
                        .iter()
                        .map(|q| box_box(&b, q))
                        .fold(1e9f64, f64::min);
                    for cap in [1e9, 6.0] {
                        let got = idx.box_clearance_um(&b, cap);
                        assert!(
                            (want.min(cap) - got).abs() < 1e-9,
                            "{b:?} cap {cap}: {want} vs {got}"
                        );
                    }
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 4000);
        // With a shape: the smaller of the two distances.
        let circle = Shape::Circle {
            center: [100.0, 100.0],
            radius: 5.0,
        };
        let idx2 =
            ObstacleIndex::new(&OccupancyGrid::new(20, 20, 10.0).unwrap(), &[circle]).unwrap();
        let b = SafeBox {
            x_min: 10.0,
            y_min: 90.0,
            x_max: 80.0,
            y_max: 110.0,
        };
        assert!((idx2.box_clearance_um(&b, 1e9) - 15.0).abs() < 1e-9);
    }

    #[test]
    fn side_limit_is_exact_against_a_corner() {
        // One blocked cell at column 5, bottom-row 5 (cell [50,60]x[50,60] µm with s = 10).
        let mut g = OccupancyGrid::new(10, 10, 10.0).unwrap();
        g.set_blocked(5, 4, true);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        // Box below-left of the cell: y range [0, 46]: vertical gap 4 µm, clearance 5 µm.
        let b = SafeBox {
            x_min: 10.0,
            x_max: 20.0,
            y_min: 0.0,
            y_max: 46.0,
        };
        let lim = idx.side_limit(&b, Side::Right, 5.0);
        let want = 50.0 - (25.0f64 - 16.0).sqrt();
        assert!((lim - want).abs() < 1e-6, "{lim} vs {want}");
        // Box vertically overlapping the cell: limit = 50 − 5.
        let b2 = SafeBox { y_max: 52.0, ..b };
        assert!((idx.side_limit(&b2, Side::Right, 5.0) - 45.0).abs() < 1e-6);
        // Top side of a box below the cell.
        let b3 = SafeBox {
            x_min: 52.0,
            x_max: 55.0,
            y_min: 10.0,
            y_max: 20.0,
        };
        assert!((idx.side_limit(&b3, Side::Top, 5.0) - 45.0).abs() < 1e-6);
        assert!((idx.side_limit(&b3, Side::Bottom, 5.0) - 0.0).abs() < 1e-12);
        // Left side of a box right of the cell.
        let b4 = SafeBox {
            x_min: 80.0,
            x_max: 90.0,
            y_min: 52.0,
            y_max: 58.0,
        };
        assert!((idx.side_limit(&b4, Side::Left, 5.0) - 65.0).abs() < 1e-6);
        let grown = SafeBox { x_min: 65.0, ..b4 };
        assert!(idx.box_is_clear(&grown, 5.0 - 1e-6));
        assert!(!idx.box_is_clear(&SafeBox { x_min: 64.0, ..b4 }, 5.0));
    }

    #[test]
    fn shapes_limit_growth_and_clearance() {
        let g = OccupancyGrid::new(20, 20, 10.0).unwrap();
        let circle = Shape::Circle {
            center: [100.0, 100.0],
            radius: 20.0,
        };
        let idx = ObstacleIndex::new(&g, std::slice::from_ref(&circle)).unwrap();
        let b = SafeBox {
            x_min: 10.0,
            x_max: 20.0,
            y_min: 95.0,
            y_max: 105.0,
        };
        let lim = idx.side_limit(&b, Side::Right, 5.0);
        assert!((lim - 75.0).abs() < 1e-6, "{lim}");
        assert!((idx.clearance_um([50.0, 100.0], 1e9) - 30.0).abs() < 1e-9);
        let poly = Shape::Polygon {
            vertices: vec![[0.0, 0.0], [30.0, 0.0], [0.0, 30.0]],
        };
        let bb = SafeBox {
            x_min: 20.0,
            x_max: 30.0,
            y_min: 20.0,
            y_max: 30.0,
        };
        let want = (40.0 - 30.0) / 2f64.sqrt();
        assert!((box_shape_distance(&bb, &poly) - want).abs() < 1e-9);
    }
}
