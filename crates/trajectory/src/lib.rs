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
//!
//! # Example
//!
//! A minimum-jerk trajectory around a block on a 400 × 300 µm map (10 µm cells): JPS on the
//! inflated grid, safe corridors, the QP of eqs. 6–8, then verification against the true
//! geometry. What comes back is verified: rest to rest, inside the limits, clear of the block.
//!
//! ```
//! use helinav_planning::OccupancyGrid;
//! use helinav_trajectory::{TrajectorySettings, plan_trajectory};
//!
//! let mut grid = OccupancyGrid::new(40, 30, 10.0)?;
//! for c in 17..23 {
//!     for r in 10..20 {
//!         grid.set_blocked(c, r, true); // a 60 × 100 µm block in the middle
//!     }
//! }
//! let settings = TrajectorySettings::default(); // inflation radius 45 µm
//! let plan = plan_trajectory(&grid, &[], [60.0, 150.0], [340.0, 150.0], &settings)?;
//!
//! let traj = &plan.trajectory;
//! let (start, end) = (traj.eval(0.0), traj.eval(traj.duration()));
//! assert!((start.p[0] - 60.0).abs() < 1e-6 && (end.p[0] - 340.0).abs() < 1e-6);
//! assert!(end.v[0].abs() < 1e-6 && end.v[1].abs() < 1e-6); // at rest at the goal
//! for [t, x, y, vx, vy, ..] in traj.samples(0.1) {
//!     assert!(vx.hypot(vy) <= plan.limits.speed_um_s + 1e-6, "too fast at t = {t}");
//!     // The block's true outline is x ∈ [170, 230], y ∈ [100, 200]: stay clear of it.
//!     let dx = (170.0 - x).max(x - 230.0).max(0.0);
//!     let dy = (100.0 - y).max(y - 200.0).max(0.0);
//!     assert!(dx.hypot(dy) >= plan.required_clearance_um - 1e-6);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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
pub use error::{CorridorStall, TrajectoryError};
pub use global::{
    GlobalPath, PlanStages, global_path, global_path_with, plan_trajectory, search_path,
};
pub use helinav_planning::OccupancyGrid;
pub use obstacles::ObstacleIndex;
pub use planner::{PlanReport, PlannedTrajectory, TrajectoryPlanner};
pub use safe_box::SafeBox;
pub use settings::{CorridorMode, GlobalSearch, Inflation, Limits, QpSolver, TrajectorySettings};
pub use trajectory::{Segment, SegmentEval, State, Trajectory};
pub use verify::{VerifyReport, Violation, ViolationKind, verify};
