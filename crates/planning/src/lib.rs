//! helinav-planning: occupancy grids, inflation and optimal grid planners (A*, JPS, block-based
//! JPS) — docs/design.md §3.1–3.2, the paper's Section III-A-1.
//!
//! - [`OccupancyGrid`]: cells of `cell_um` µm, row 0 at the top (largest y), world ↔ cell.
//! - Sources: [`read_movingai_map`], [`read_image_map`] (PNG/PGM, dark = obstacle),
//!   [`rasterize_shapes`] / [`add_shapes`] (scenario circles, rectangles, polygons).
//! - [`DistanceField`]: exact Euclidean distance transform; [`inflate`] built on it.
//! - [`wall`]: the workspace edge as an obstacle (the map's border ring blocked).
//! - Planners: [`astar`], [`jps`], [`jps_block`] (free functions), a reusable
//!   [`SearchContext`], and the [`GlobalPlanner`] trait with [`PlannerKind`] / [`Planner`].
//! - [`benchmark_data`]: where tests and benches find the Moving AI benchmarks
//!   (`HELINAV_MOVINGAI_DIR`, default `../shared/data/movingai`).
//!
//! # Example
//!
//! A 20 × 10 grid of 10 µm cells with a wall across column 10 that leaves the bottom two rows
//! open; the wall is inflated by 10 µm and JPS plans around it, at the cost A* finds.
//!
//! ```
//! use helinav_planning::{OccupancyGrid, astar, inflate, jps};
//!
//! let mut grid = OccupancyGrid::new(20, 10, 10.0)?; // 200 × 100 µm, row 0 at the top
//! for row in 0..8 {
//!     grid.set_blocked(10, row, true);
//! }
//! let inflated = inflate(&grid, 10.0); // cells whose centre is within 10 µm of the wall
//! assert!(inflated.is_blocked(9, 0) && inflated.is_blocked(11, 0));
//! assert!(!inflated.is_blocked(10, 9)); // the gap stays open
//!
//! let path = jps(&inflated, (2, 2), (17, 2))?;
//! assert_eq!(path.cells.first(), Some(&(2, 2)));
//! assert_eq!(path.cells.last(), Some(&(17, 2)));
//! assert!(path.cells.iter().all(|&(c, r)| !inflated.is_blocked(c, r)));
//! assert!(path.cells.contains(&(10, 9))); // through the gap
//! let optimum = astar(&inflated, (2, 2), (17, 2))?.cost;
//! assert!((path.cost - optimum).abs() < 1e-9);
//! // World coordinates: x right, y up; cell (2, 2) of a 10-row grid is centred at (25, 75) µm.
//! assert_eq!(grid.cell_center_world(2, 2), [25.0, 75.0]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod astar;
pub mod benchmark_data;
pub mod distance;
pub mod edt_1d;
pub mod error;
pub mod grid;
pub mod iapf;
pub mod image_map;
pub mod jps;
pub mod movingai;
pub mod path;
pub mod planner;
pub mod raster;
pub mod search;
pub mod wall;
pub mod world_model;

pub use astar::astar;
pub use distance::{DEFAULT_INFLATION_UM, DistanceField, inflate, inflate_true};
pub use error::GridError;
pub use grid::OccupancyGrid;
pub use iapf::{
    IapfError, IapfParams, LocalOutcome, LocalPlan, LocalPlanner, LocalPlannerKind, MovingObstacle,
    Nearest,
};
pub use image_map::{MAX_MAP_CELLS, check_map_size, decode_image_map, read_image_map};
pub use jps::{jps, jps_block};
pub use movingai::{
    Scenario, parse_movingai_map, parse_movingai_scen, read_movingai_map, read_movingai_scen,
};
pub use path::{Endpoint, GridPath, PlanError, check_endpoints, octile, turning_points};
pub use planner::{GlobalPlanner, Planner, PlannerKind};
pub use raster::{add_shape, add_shapes, rasterize_shapes, shape_overlaps_box};
pub use search::SearchContext;
pub use wall::{block_border, border_gap_um, is_border_cell};
pub use world_model::{
    BlockCause, Blockage, MovingPrediction, PolylineBlock, WorldConfig, WorldError, WorldModel,
    first_blocked_on_polyline,
};
