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
    /// No safe box could be grown along the path near `at`; `stall` says what failed there.
    #[error(
        "no safe corridor near ({:.1}, {:.1}) µm: {}",
        .at[0],
        .at[1],
        .stall.describe(*.clearance_um, *.required_um)
    )]
    CorridorBlocked {
        /// Where the corridor chain got stuck, µm.
        at: Vec2,
        /// Clearance of the path point there from the obstacles and the wall, µm.
        clearance_um: f64,
        /// Clearance every box must keep, µm.
        required_um: f64,
        /// What failed there.
        stall: CorridorStall,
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

/// What stopped a corridor chain ([`TrajectoryError::CorridorBlocked`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorridorStall {
    /// The path point itself is closer than the required clearance to an obstacle or the wall
    /// (a grid path the inflation allowed but the corridor does not).
    PathTooClose,
    /// The path point keeps the clearance, but no box grown from the path there (nor from the
    /// next points within reach) keeps it and reaches further along the path while meeting the
    /// previous box.
    NoBoxFurther,
    /// The box grown at this waypoint keeps the clearance but does not meet the previous box
    /// (the paper's eq. 4 sizing).
    NoOverlap,
}

impl CorridorStall {
    /// The failure in words, with the path point's clearance and the required one (µm).
    pub fn describe(self, clearance_um: f64, required_um: f64) -> String {
        match self {
            CorridorStall::PathTooClose => format!(
                "the path passes {clearance_um:.2} µm from an obstacle or the wall there, \
                 {required_um:.2} µm is required"
            ),
            CorridorStall::NoBoxFurther => format!(
                "no box keeping {required_um:.2} µm from the obstacles and the wall could be \
                 grown from the path there that reaches further along it (the path itself keeps \
                 {clearance_um:.2} µm there)"
            ),
            CorridorStall::NoOverlap => format!(
                "the box keeping {required_um:.2} µm grown at this waypoint does not meet the \
                 previous one (the path keeps {clearance_um:.2} µm there)"
            ),
        }
    }
}
