//! `[metrics]`: how the run's metrics are measured (docs/physics.md "Metrics use ground truth").

use helinav_core::params::ParamError;

/// Largest accepted `metrics.course_rotations`.
pub const MAX_COURSE_ROTATIONS: u32 = 64;

helinav_core::param_table! {
    /// The `[metrics]` section.
    #[derive(Debug, Clone, PartialEq)]
    pub struct MetricsSpec in "metrics" {
        /// E_θ window: whole field rotations of the course (8 = 1 s at 8 Hz). It is the window
        /// of the true course for `steady_heading_error_rad`; the one-rotation window is
        /// reported beside it (`steady_heading_error_1rot_rad`).
        pub course_rotations: u32 = 8, "", range(1 <= x <= MAX_COURSE_ROTATIONS);
    }
}

impl MetricsSpec {
    /// Checks the section against its declared range, naming the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        Ok(())
    }
}
