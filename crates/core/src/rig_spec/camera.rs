//! The camera section `[camera]` (docs/physics.md "Camera and vision", docs/design.md §3.8):
//! frame rate, pixel size, frame size and latency (what a rig's camera is), and the twin's
//! imaging model (noise, blur, levels). Every key is optional in a scenario file; missing keys
//! take the docs/physics.md defaults, unknown keys are an error; `validate()` names the first
//! bad key.

use crate::params::ParamError;

/// Largest accepted `camera.width_px` and `camera.height_px`, px.
pub const MAX_FRAME_SIDE_PX: u32 = 16384;

crate::named_kinds! {
    /// Which sensor the twin's camera is (scenario `camera.sensor`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum SensorKind for "camera.sensor", "sensor" {
        /// Render grayscale frames for the vision pipeline (the default).
        #[default]
        Vision = "vision",
        /// Return the true pose plus Gaussian noise, no image (large Monte Carlo runs).
        Ideal = "ideal",
    }
}

crate::param_table! {
    /// The camera (docs/physics.md "Camera and vision"; docs/design.md §3.8).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct CameraParams in "camera" {
        /// Which sensor: rendered frames for the vision pipeline, or the true pose + noise.
        pub sensor: SensorKind = SensorKind::Vision, "", choices(SensorKind::NAMES);
        /// Frame rate (paper: 30).
        pub fps: f64 = 30.0, "Hz", range(0.1 <= x <= 1e4);
        /// Pixel size in the object plane. The default is 3.45 µm pixels behind 4×.
        pub pixel_um: f64 = 0.86, "µm/px", range(x > 0.0);
        /// Frame width.
        pub width_px: u32 = 2048, "px", range(1 <= x <= MAX_FRAME_SIDE_PX);
        /// Frame height.
        pub height_px: u32 = 1536, "px", range(1 <= x <= MAX_FRAME_SIDE_PX);
        /// Ideal sensor: standard deviation of the centroid noise, per axis.
        pub centroid_noise_px: f64 = 0.3, "px", range(0.0 <= x <= 1e4);
        /// Ideal sensor: standard deviation of the body-axis heading noise. The default
        /// \[assume\] is the second-moment orientation of a 87 × 36 px blob with 0.3 px edge
        /// noise.
        pub heading_noise_rad: f64 = 0.01, "rad", range(0.0 <= x <= 10.0);
        /// Latency: the frame delivered now shows the state this many frames ago.
        pub latency_frames: u32 = 1, "frames", range(0 <= x <= 100);
        /// Rendered frames: standard deviation of the Gaussian pixel noise, fraction of full
        /// scale.
        pub pixel_noise: f64 = 0.02, "fraction", range(0.0 <= x <= 1.0);
        /// Rendered frames: Gaussian optical blur σ. The default \[phys\] is a 4× objective at
        /// NA 0.1, σ ≈ 0.21·λ/NA ≈ 1.2 µm at λ = 0.55 µm.
        pub blur_sigma_px: f64 = 1.2, "px", range(0.0 <= x <= 50.0);
        /// Rendered frames: background (bright-field) level, fraction of full scale.
        pub background_level: f64 = 0.85, "fraction", range(0.0 <= x <= 1.0);
        /// Rendered frames: level inside the robot, fraction of full scale.
        pub robot_level: f64 = 0.2, "fraction", range(0.0 <= x <= 1.0);
        /// Rendered frames: level inside an obstacle, fraction of full scale.
        pub obstacle_level: f64 = 0.3, "fraction", range(0.0 <= x <= 1.0);
        /// Rendered frames: sub-scanlines per pixel row for anti-aliasing (coverage is exact
        /// along each sub-scanline).
        pub supersample: u32 = 16, "sub-rows/px", range(1 <= x <= 256);
        /// Probability that a frame is lost (delivered as `FrameContent::Lost`).
        pub frame_drop_prob: f64 = 0.0, "probability", range(0.0 <= x <= 1.0);
    }
}

impl CameraParams {
    /// Checks every value against its declared range, naming the first bad key
    /// (`camera.KEY`).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        Ok(())
    }

    /// The camera's field of view, µm: `[width_px·pixel_um, height_px·pixel_um]`
    /// (default 1761.28 × 1320.96 µm, the default workspace).
    pub fn field_of_view_um(&self) -> [f64; 2] {
        [
            self.width_px as f64 * self.pixel_um,
            self.height_px as f64 * self.pixel_um,
        ]
    }

    /// Camera period 1/fps, s.
    pub fn period_s(&self) -> f64 {
        1.0 / self.fps
    }

    /// The calibration of this camera with the image's lower-left corner at world (0, 0).
    pub fn calibration(&self) -> crate::Calibration {
        crate::Calibration::new(self.pixel_um, self.height_px)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_physics_md() {
        let c = CameraParams::default();
        c.validate().unwrap();
        let fov = c.field_of_view_um();
        assert!((fov[0] - 1761.28).abs() < 1e-9 && (fov[1] - 1320.96).abs() < 1e-9);
    }

    #[test]
    fn keys_parse_and_bad_values_are_named() {
        let c: CameraParams = toml::from_str("sensor = \"ideal\"\nfps = 60.0").unwrap();
        assert_eq!(c.sensor, SensorKind::Ideal);
        assert_eq!(c.fps, 60.0);
        assert!(toml::from_str::<CameraParams>("sensor = \"radar\"").is_err());
        assert!(toml::from_str::<CameraParams>("fsp = 3.0").is_err());
        let bad = CameraParams {
            pixel_um: f64::INFINITY,
            ..c
        };
        assert_eq!(bad.validate().unwrap_err().key, "camera.pixel_um");
    }
}
