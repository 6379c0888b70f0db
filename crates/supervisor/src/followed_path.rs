//! What the follower follows (docs/design.md §3.5, §3.9): one type for the follow task's
//! reference, the global plan as the navigation loop follows it, and the emergency's local
//! path. It holds the controller's [`PathProgress`] along the reference and the same path's
//! [`PathGeometry`] for the metrics' projection of the truth.

use crate::geometry::PathGeometry;
use helinav_control::{PathProgress, ReferencePath};
use helinav_core::Vec2;

/// A path being followed.
#[derive(Debug, Clone)]
pub struct FollowedPath {
    /// The controller's progress along the reference.
    pub progress: PathProgress,
    /// The path's geometry, for the metrics (and what a rig's report draws).
    pub geometry: PathGeometry,
    /// Arc length on the global plan where this path starts, µm (0 but for a path that
    /// rejoins the plan part-way).
    pub offset_um: f64,
}

impl FollowedPath {
    /// `reference` followed from its start, with its own points as the metrics' geometry;
    /// `None` when it has no two distinct points.
    pub fn new(reference: ReferencePath, offset_um: f64) -> Option<Self> {
        let geometry = PathGeometry::new(reference.points().to_vec())?;
        Some(Self::with_geometry(reference, geometry, offset_um))
    }

    /// `reference` followed, measured against `geometry` (e.g. the scenario's polyline of a
    /// sampled reference).
    pub fn with_geometry(reference: ReferencePath, geometry: PathGeometry, offset_um: f64) -> Self {
        FollowedPath {
            progress: PathProgress::new(reference),
            geometry,
            offset_um,
        }
    }

    /// Where the follower is, µm of arc length on the global plan (on the path itself when
    /// `offset_um` is 0).
    pub fn s_on_plan_um(&self) -> f64 {
        self.progress.last().map_or(0.0, |x| x.s_um) + self.offset_um
    }

    /// The path's points, µm.
    pub fn points(&self) -> &[Vec2] {
        self.geometry.points()
    }
}
