//! The world model and the blockage check (docs/design.md §3.4, §3.9, §3.10).
//!
//! - [`WorldModel`]: the map the camera has shown (obstacle shapes rasterised conservatively,
//!   an optional prior layer), its exact Euclidean inflation by R and its distance field,
//!   updated locally per obstacle; clearance and nearest-obstacle queries for IAPF and the
//!   safety checks.
//! - [`first_blockage`] / [`min_time_to_collision`]: the remaining trajectory against the
//!   inflated map and each moving obstacle's constant-velocity prediction;
//!   [`first_blocked_on_polyline`] for IAPF's local paths.

pub mod blockage;
mod clearance;
pub mod error;
mod local_inflation;
pub mod model;

pub use blockage::{
    BlockCause, Blockage, MovingPrediction, PolylineBlock, first_blockage,
    first_blocked_on_polyline, min_time_to_collision,
};
pub use error::WorldError;
pub use model::{MAX_DISTANCE_CAP_CELLS, WorldConfig, WorldModel};
