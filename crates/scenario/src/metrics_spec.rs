//! `[metrics]`: how the run's metrics are measured (docs/physics.md "Metrics use ground truth").

use helinav_core::params::ParamError;
use serde::{Deserialize, Serialize};

/// Largest accepted `metrics.course_rotations`.
pub const MAX_COURSE_ROTATIONS: u32 = 64;

/// The `[metrics]` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetricsSpec {
    /// Window of the true course for E_θ (`steady_heading_error_rad`), in whole field
    /// rotations N (default 8: 1 s at 8 Hz). The one-rotation window is reported beside it
    /// (`steady_heading_error_1rot_rad`).
    pub course_rotations: u32,
}

impl Default for MetricsSpec {
    fn default() -> Self {
        MetricsSpec {
            course_rotations: 8,
        }
    }
}

impl MetricsSpec {
    /// Checks the section, naming the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(1..=MAX_COURSE_ROTATIONS).contains(&self.course_rotations) {
            return Err(ParamError::new(
                "metrics.course_rotations",
                format!(
                    "must be a whole number of rotations in [1, {MAX_COURSE_ROTATIONS}], got {}",
                    self.course_rotations
                ),
            ));
        }
        Ok(())
    }
}
