//! helinav-trajectory: safe corridors and the minimum-jerk trajectory QP (the paper's
//! Section III-A-2, eqs. 4–8), verified collision-free in continuous world coordinates.
#![warn(missing_docs)]
// Numerical code indexes several parallel arrays with one loop index; iterators would hide it.
#![allow(clippy::needless_range_loop)]

pub mod block_count;
pub mod corridor;
pub mod error;
pub mod global;
pub mod grid_view;
pub mod ipm;
pub mod obstacles;
pub mod planner;
pub mod poly;
pub mod profile;
pub mod qp;
pub mod reference;
pub mod safe_box;
pub mod screen;
pub mod settings;
pub mod trajectory;
pub mod verify;

pub use corridor::{Corridor, build_corridor};
pub use error::TrajectoryError;
pub use global::{global_path, global_path_with, plan_trajectory};
pub use grid_view::{CellGrid, GridView};
pub use obstacles::ObstacleIndex;
pub use planner::{PlanReport, PlannedTrajectory, TrajectoryPlanner};
pub use safe_box::SafeBox;
pub use settings::{CorridorMode, Limits, QpSolver, TrajectorySettings};
pub use trajectory::{Segment, SegmentEval, State, Trajectory};
pub use verify::{VerifyReport, Violation, ViolationKind, verify};
