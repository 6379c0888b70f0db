//! The camera section `[camera]` (docs/physics.md "Camera and vision", docs/design.md §3.8):
//! frame rate, pixel size, frame size and latency (what a rig's camera is), and the twin's
//! imaging model (noise, blur, levels). Every key is optional in a scenario file; missing keys
//! take the docs/physics.md defaults, unknown keys are an error; `validate()` names the first
//! bad key.

use crate::params::{ParamError, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// Which sensor the twin's camera is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SensorKind {
    /// Render grayscale frames for the vision pipeline (the default).
    #[default]
    Vision,
    /// Return the true pose plus Gaussian noise, no image (large Monte Carlo runs).
    Ideal,
}

/// The camera (docs/physics.md "Camera and vision"; docs/design.md §3.8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraParams {
    /// `"vision"` (rendered frames, default) or `"ideal"` (true pose + noise).
    pub sensor: SensorKind,
    /// Frame rate, Hz (paper: 30).
    pub fps: f64,
    /// Pixel size in the object plane, µm/px (default 0.86: 3.45 µm pixels behind 4×).
    pub pixel_um: f64,
    /// Frame width, px (default 2048).
    pub width_px: u32,
    /// Frame height, px (default 1536).
    pub height_px: u32,
    /// Ideal sensor: standard deviation of the centroid noise, per axis, px (default 0.3).
    pub centroid_noise_px: f64,
    /// Ideal sensor: standard deviation of the body-axis heading noise, rad (default 0.01
    /// [assume]: second-moment orientation of a 87 × 36 px blob with 0.3 px edge noise).
    pub heading_noise_rad: f64,
    /// Latency, whole frames: the frame delivered now shows the state this many frames ago
    /// (default 1).
    pub latency_frames: u32,
    /// Rendered frames: standard deviation of the Gaussian pixel noise, fraction of full scale
    /// (default 0.02).
    pub pixel_noise: f64,
    /// Rendered frames: Gaussian optical blur σ, px (default 1.2 [phys]: a 4× objective at
    /// NA 0.1, σ ≈ 0.21·λ/NA ≈ 1.2 µm at λ = 0.55 µm).
    pub blur_sigma_px: f64,
    /// Rendered frames: background (bright-field) level, fraction of full scale (default 0.85).
    pub background_level: f64,
    /// Rendered frames: level inside the robot, fraction of full scale (default 0.2).
    pub robot_level: f64,
    /// Rendered frames: level inside an obstacle, fraction of full scale (default 0.3).
    pub obstacle_level: f64,
    /// Rendered frames: sub-scanlines per pixel row for anti-aliasing (coverage is exact along
    /// each sub-scanline), default 16.
    pub supersample: u32,
    /// Probability that a frame is lost (delivered as `FrameContent::Lost`), default 0.
    pub frame_drop_prob: f64,
}

impl Default for CameraParams {
    fn default() -> Self {
        CameraParams {
            sensor: SensorKind::Vision,
            fps: 30.0,
            pixel_um: 0.86,
            width_px: 2048,
            height_px: 1536,
            centroid_noise_px: 0.3,
            heading_noise_rad: 0.01,
            latency_frames: 1,
            pixel_noise: 0.02,
            blur_sigma_px: 1.2,
            background_level: 0.85,
            robot_level: 0.2,
            obstacle_level: 0.3,
            supersample: 16,
            frame_drop_prob: 0.0,
        }
    }
}

impl CameraParams {
    /// Checks every value, naming the first bad key (`camera.KEY`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("camera.fps", self.fps, 0.1, 1e4)?;
        check_positive("camera.pixel_um", self.pixel_um)?;
        if self.width_px == 0 || self.width_px > 16384 {
            return Err(ParamError::new(
                "camera.width_px",
                format!("must be in [1, 16384], got {}", self.width_px),
            ));
        }
        if self.height_px == 0 || self.height_px > 16384 {
            return Err(ParamError::new(
                "camera.height_px",
                format!("must be in [1, 16384], got {}", self.height_px),
            ));
        }
        check_range("camera.centroid_noise_px", self.centroid_noise_px, 0.0, 1e4)?;
        check_range(
            "camera.heading_noise_rad",
            self.heading_noise_rad,
            0.0,
            10.0,
        )?;
        if self.latency_frames > 100 {
            return Err(ParamError::new(
                "camera.latency_frames",
                format!("must be in [0, 100], got {}", self.latency_frames),
            ));
        }
        check_range("camera.pixel_noise", self.pixel_noise, 0.0, 1.0)?;
        check_range("camera.blur_sigma_px", self.blur_sigma_px, 0.0, 50.0)?;
        check_range("camera.background_level", self.background_level, 0.0, 1.0)?;
        check_range("camera.robot_level", self.robot_level, 0.0, 1.0)?;
        check_range("camera.obstacle_level", self.obstacle_level, 0.0, 1.0)?;
        if self.supersample == 0 || self.supersample > 256 {
            return Err(ParamError::new(
                "camera.supersample",
                format!("must be in [1, 256], got {}", self.supersample),
            ));
        }
        check_range("camera.frame_drop_prob", self.frame_drop_prob, 0.0, 1.0)?;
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
