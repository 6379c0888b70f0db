//! The world model and the blockage check (docs/design.md §3.4, §3.9, §3.10).
//!
//! - [`WorldModel`]: the map the camera has shown (obstacle shapes rasterised conservatively,
//!   an optional prior layer), its exact Euclidean inflation by R and its distance field,
//!   updated locally per obstacle; clearance and nearest-obstacle queries for IAPF and the
//!   safety checks.
//! - [`WorldModel::first_blockage`] (in [`blockage`]): the remaining trajectory against the
//!   known static obstacles and each moving obstacle's constant-velocity prediction;
//!   [`first_blocked_on_polyline`] for IAPF's local paths.
//! - [`WorldModel::obstacles_near`] (in [`near`]): every obstacle (shape, wall, prior cell)
//!   within reach of a point, for IAPF's summed repulsion.

pub mod blockage;
mod clearance;
pub mod error;
mod local_inflation;
pub mod model;
pub mod near;

pub use blockage::{
    BlockCause, Blockage, MovingPrediction, PolylineBlock, SHAPE_JITTER_UM,
    first_blocked_on_polyline,
};
pub use error::WorldError;
pub use model::{MAX_DISTANCE_CAP_CELLS, WorldConfig, WorldModel};
pub use near::{NearObstacle, NearSource};
