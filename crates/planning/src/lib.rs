//! helinav-planning: occupancy grids, inflation and optimal grid planners (A*, JPS, block-based
//! JPS) — SPEC.md §3.1–3.2, the paper's Section III-A-1.
//!
//! - [`OccupancyGrid`]: cells of `cell_um` µm, row 0 at the top (largest y), world ↔ cell.
//! - Sources: [`read_movingai_map`], [`read_image_map`] (PNG/PGM, dark = obstacle),
//!   [`rasterize_shapes`] / [`add_shapes`] (scenario circles, rectangles, polygons).
//! - [`DistanceField`]: exact Euclidean distance transform; [`inflate`] built on it.
//! - Planners: [`astar`], [`jps`], [`jps_block`] (free functions), a reusable
//!   [`SearchContext`], and the [`GlobalPlanner`] trait with [`PlannerKind`] / [`Planner`].
#![warn(missing_docs)]

pub mod astar;
pub mod distance;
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
pub mod world_model;

pub use astar::astar;
pub use distance::{DEFAULT_INFLATION_UM, DistanceField, inflate, inflate_true};
pub use error::GridError;
pub use grid::OccupancyGrid;
pub use iapf::{
    IapfError, IapfParams, LocalOutcome, LocalPlan, LocalPlanner, LocalPlannerKind, MovingObstacle,
    Nearest,
};
pub use image_map::{decode_image_map, read_image_map};
pub use jps::{jps, jps_block};
pub use movingai::{
    Scenario, parse_movingai_map, parse_movingai_scen, read_movingai_map, read_movingai_scen,
};
pub use path::{Endpoint, GridPath, PlanError, check_endpoints, octile, turning_points};
pub use planner::{GlobalPlanner, Planner, PlannerKind};
pub use raster::{add_shape, add_shapes, rasterize_shapes, shape_overlaps_box};
pub use search::SearchContext;
pub use world_model::{
    BlockCause, Blockage, MovingPrediction, PolylineBlock, WorldConfig, WorldError, WorldModel,
    first_blockage, first_blocked_on_polyline, min_time_to_collision,
};
