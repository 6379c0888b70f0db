//! Why a corridor or trajectory could not be produced.

use helinav_core::Vec2;

/// Every way planning a trajectory can fail. None of them hands back a trajectory: the
/// planner never returns one that has not passed verification.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// A setting is out of range (NaN, infinite, negative, or inconsistent).
    #[error("bad trajectory setting `{key}`: {why}")]
    BadSetting {
        /// The setting's name, as in [`crate::TrajectorySettings`].
        key: &'static str,
        /// What is wrong with it.
        why: String,
    },
    /// An input (point, state, path, grid) is invalid.
    #[error("bad input: {0}")]
    BadInput(String),
    /// The start or goal lies outside the map.
    #[error("{what} {point:?} µm lies outside the map (0..{width_um} × 0..{height_um} µm)")]
    OutsideMap {
        /// "start" or "goal".
        what: &'static str,
        /// The point, µm.
        point: Vec2,
        /// Map width, µm.
        width_um: f64,
        /// Map height, µm.
        height_um: f64,
    },
    /// The start or goal lies inside an obstacle (a blocked cell of the map).
    #[error("{what} {point:?} µm lies inside an obstacle (cell {}, {})", cell.0, cell.1)]
    InObstacle {
        /// "start" or "goal".
        what: &'static str,
        /// The point, µm.
        point: Vec2,
        /// Its cell (column, row).
        cell: (u32, u32),
    },
    /// The start or goal lies within the inflation radius of an obstacle (in a cell the
    /// inflation blocks).
    #[error("{what} {point:?} µm lies within the inflation radius ({radius_um} µm) of an obstacle")]
    WithinInflation {
        /// "start" or "goal".
        what: &'static str,
        /// The point, µm.
        point: Vec2,
        /// The inflation radius, µm.
        radius_um: f64,
    },
    /// The start or goal is closer to an obstacle than the required clearance.
    #[error(
        "{what} {point:?} µm is {clearance_um:.3} µm from the nearest obstacle; \
         at least {required_um:.3} µm is required"
    )]
    TooClose {
        /// "start" or "goal".
        what: &'static str,
        /// The point, µm.
        point: Vec2,
        /// Its clearance to the true obstacle geometry, µm.
        clearance_um: f64,
        /// Inflation radius minus tolerance, µm.
        required_um: f64,
    },
    /// The global planner (JPS on the inflated grid) failed: endpoint blocked or out of bounds
    /// (bad input), or no path (the task failed).
    #[error("global path: {0}")]
    Global(helinav_planning::PlanError),
    /// No safe box could be grown along the path near `at`.
    #[error(
        "no safe corridor near {at:?} µm: the path passes {clearance_um:.3} µm from an obstacle, \
         {required_um:.3} µm is required"
    )]
    CorridorBlocked {
        /// Where the corridor chain got stuck, µm.
        at: Vec2,
        /// Clearance of the path point there, µm.
        clearance_um: f64,
        /// Clearance every box must keep, µm.
        required_um: f64,
    },
    /// The QP stayed infeasible after lengthening the segment times.
    #[error(
        "trajectory QP infeasible after {retries} time lengthenings (time scale {time_scale:.2})"
    )]
    Infeasible {
        /// How many times the durations were lengthened.
        retries: usize,
        /// Final factor applied to the allocated durations.
        time_scale: f64,
    },
    /// The solver stopped without a usable answer.
    #[error("QP solver failed: {0}")]
    Solver(String),
    /// Dense verification still failed after the allowed refinements and retries.
    #[error("trajectory failed verification: {0}")]
    VerificationFailed(String),
}
