//! Errors of the world model and the blockage check.

/// Why a world-model update, query or blockage check was refused. Every message names the
/// offending key or value; nothing is changed by a refused update.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// A configuration value, point, time or shape is invalid (NaN, non-positive, …).
    #[error("{0}")]
    BadArgument(String),
    /// No obstacle with this id is in the model.
    #[error("no obstacle with id {0} in the world model")]
    UnknownObstacle(u32),
    /// An obstacle with this id is already in the model (use `replace_obstacle`).
    #[error("an obstacle with id {0} is already in the world model")]
    DuplicateObstacle(u32),
    /// The shape touches no cell of the map.
    #[error(
        "obstacle {id}: shape with bounding box {bbox_um:?} µm touches no cell of the {width_um} × {height_um} µm map"
    )]
    OutsideMap {
        /// Obstacle id.
        id: u32,
        /// The shape's bounding box `[x_min, y_min, x_max, y_max]`, µm.
        bbox_um: [f64; 4],
        /// Map width, µm.
        width_um: f64,
        /// Map height, µm.
        height_um: f64,
    },
    /// A query point lies outside the map.
    #[error("point {point_um:?} µm lies outside the {width_um} × {height_um} µm map")]
    PointOutsideMap {
        /// The point, µm.
        point_um: [f64; 2],
        /// Map width, µm.
        width_um: f64,
        /// Map height, µm.
        height_um: f64,
    },
}

/// `BadArgument` unless `p` is finite; `what` names the argument.
pub(crate) fn check_point(what: &str, p: [f64; 2]) -> Result<(), WorldError> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(())
    } else {
        Err(WorldError::BadArgument(format!(
            "{what} must be a finite point in µm, got {p:?}"
        )))
    }
}
