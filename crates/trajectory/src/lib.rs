//! helinav-trajectory: safe corridors and the minimum-jerk trajectory QP (the paper's
//! Section III-A-2, eqs. 4–8), verified collision-free in continuous world coordinates.
//!
//! The pipeline, one module per stage:
//! 1. [`corridor`]: the true obstacle geometry ([`corridor::obstacles`]) and the chain of safe
//!    boxes grown along the global path (eq. 4);
//! 2. [`qp`]: the minimum-jerk QP on that chain (eqs. 5–8): its layout, objective and rows;
//! 3. [`solver`]: the banded interior-point method that solves it (Clarabel as the fallback);
//! 4. [`verify`]: the dense continuous check of the result, and the screening that feeds the
//!    lazy constraint rounds;
//!
//! tied together by [`planner::TrajectoryPlanner`].
#![warn(missing_docs)]
// Numerical code indexes several parallel arrays with one loop index; iterators would hide it.
#![allow(clippy::needless_range_loop)]

pub mod corridor;
pub mod error;
pub mod global;
pub mod planner;
pub mod poly;
pub mod profile;
pub mod qp;
pub mod reference;
pub mod settings;
pub mod solver;
pub mod trajectory;
pub mod verify;

// The modules' former flat paths (`helinav_trajectory::ipm`, `::obstacles`, …).
pub use corridor::obstacles::{self, block_count};
pub use corridor::safe_box;
pub use solver::ipm;
pub use verify::screen;

pub use corridor::{Corridor, build_corridor};
pub use error::TrajectoryError;
pub use global::{global_path, global_path_with, plan_trajectory};
pub use helinav_planning::OccupancyGrid;
pub use obstacles::ObstacleIndex;
pub use planner::{PlanReport, PlannedTrajectory, TrajectoryPlanner};
pub use safe_box::SafeBox;
pub use settings::{CorridorMode, Limits, QpSolver, TrajectorySettings};
pub use trajectory::{Segment, SegmentEval, State, Trajectory};
pub use verify::{VerifyReport, Violation, ViolationKind, verify};
