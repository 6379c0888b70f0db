//! Vision parameters (the `[vision]` table of a scenario file), with defaults from
//! docs/physics.md "Camera and vision" and validation that names the offending key.

use crate::error::VisionError;
use crate::obstacle_tracks::ObstacleTrackParams;
use helinav_core::Calibration;
use serde::{Deserialize, Serialize};

/// How the dark/bright threshold of a frame is chosen.
///
/// In TOML: `threshold = "background"`, `threshold = "otsu"` or `threshold = { fixed = 120 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ThresholdMode {
    /// Calibrated background: the background level is the histogram's bright mode, the noise
    /// its robust spread (MAD); the threshold is the midpoint between background and the dark
    /// level (the half-coverage edge), never closer to the background than
    /// `noise_sigmas`·σ or `min_contrast`. Robust when the blobs cover a tiny fraction of the
    /// frame, where Otsu's method may split the background noise instead.
    Background,
    /// Otsu's method (maximal between-class variance) on the frame's histogram, rejected
    /// (no foreground) when the two class means differ by less than `min_contrast`.
    Otsu,
    /// A fixed threshold: pixels ≤ this gray level (0–255) are dark.
    Fixed(u8),
}

/// What the tracker asks the camera to capture (`docs/design.md` §3.7, §3.10): the request
/// is commanded from above the Plant boundary, never chosen from the truth.
///
/// Policy of [`crate::Tracker::capture_request`]: a full frame while no robot track is held
/// (start, lost); otherwise a full-resolution window around the predicted robot position,
/// except every `scan_every_frames`-th request, which is a full frame binned
/// `scan_binning` × `scan_binning` (the scan for obstacles that appear anywhere in view).
/// With the defaults (every 6th frame binned ×4: 5 Hz at 30 fps, a 512 × 384 frame) an
/// obstacle appearing anywhere is captured by a scan within 6 frames and delivered one frame
/// of latency later: in the obstacle tracks within 7 frames (0.23 s), confirmed (two
/// detections) within 13 frames (0.43 s), sooner when it is also inside a window.
///
/// In TOML: `capture = { scan_every_frames = 6, scan_binning = 4, roi_margin_um = 40.0 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CapturePolicy {
    /// Every this many requests one is a binned full-frame scan (1 = always scan; 0 = never:
    /// obstacles are then only seen in the robot's window). Default 6.
    pub scan_every_frames: u32,
    /// Binning factor of the scans, 1–16 (1 = full resolution scans). Default 4.
    pub scan_binning: u32,
    /// Margin of the robot's window beyond its half-length and the outlier gate, µm: it
    /// covers the prediction's error over the frame latency (the gate
    /// `max_speed_um_s`·Δt + `gate_um` is added on top, Δt from the last measurement to the
    /// capture). Default 40.
    pub roi_margin_um: f64,
    /// Confirmed moving obstacles whose predicted box comes within this distance of the
    /// robot's window are included in it (the window is stretched to their predicted box plus
    /// `roi_margin_um`), µm; 0 = never. Default 300.
    pub moving_reach_um: f64,
}

impl Default for CapturePolicy {
    fn default() -> Self {
        CapturePolicy {
            scan_every_frames: 6,
            scan_binning: 4,
            roi_margin_um: 40.0,
            moving_reach_um: 300.0,
        }
    }
}

impl CapturePolicy {
    /// Checks every field; the error names the key (`capture.KEY`).
    pub fn validate(&self) -> Result<(), VisionError> {
        if self.scan_every_frames > 10_000 {
            return Err(VisionError::InvalidParam {
                key: "capture.scan_every_frames",
                reason: format!("must be in 0..=10000, got {}", self.scan_every_frames),
            });
        }
        if self.scan_binning == 0 || self.scan_binning > helinav_core::capture::MAX_BINNING {
            return Err(VisionError::InvalidParam {
                key: "capture.scan_binning",
                reason: format!("must be in 1..=16, got {}", self.scan_binning),
            });
        }
        non_negative("capture.roi_margin_um", self.roi_margin_um)?;
        non_negative("capture.moving_reach_um", self.moving_reach_um)?;
        Ok(())
    }
}

/// Parameters of segmentation, classification and tracking.
///
/// Lengths in µm unless the name says px; speeds in µm/s. Every field has a default
/// (`VisionParams::default()`), and unknown keys are an error when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VisionParams {
    /// Size of one (square) pixel in the dish plane, µm/px (docs/physics.md: 0.86).
    pub pixel_um: f64,
    /// World position of the image's lower-left corner, µm (see [`Calibration`]).
    pub origin_um: [f64; 2],
    /// Robot body length, µm (paper: 75).
    pub robot_length_um: f64,
    /// Robot body width, µm (paper: 31).
    pub robot_width_um: f64,
    /// Relative tolerance on the robot's blob area: accepted when
    /// |ln(area / expected)| ≤ ln(1 + tol).
    pub robot_area_tol: f64,
    /// Relative tolerance on the robot's elongation (length / width), same form.
    pub robot_elongation_tol: f64,
    /// Threshold selection.
    pub threshold: ThresholdMode,
    /// Minimal background − dark contrast, as a fraction of full scale (0–1).
    pub min_contrast: f64,
    /// The threshold stays at least this many noise σ below the background level.
    pub noise_sigmas: f64,
    /// Blobs with fewer dark pixels than this are ignored (specks), px.
    pub min_blob_area_px: usize,
    /// Width of the ring of sub-threshold pixels around a blob that still counts in the
    /// intensity-weighted moments (captures anti-aliased and blurred edges), px. Default 4
    /// (> 3σ of the default blur).
    pub ring_px: u32,
    /// Gaussian blur σ of the optics, px; subtracted (as a variance) from the second moments
    /// when reporting axis lengths. 0 = no correction. Default 1.2, the twin camera's
    /// `blur_sigma_px` (4× objective at NA 0.1).
    pub blur_sigma_px: f64,
    /// Blobs are split at narrow necks (watershed on the distance transform) when the neck is
    /// narrower than this fraction of the robot's width.
    pub split_neck_frac: f64,
    /// A blob that cannot be split but whose solidity (area / convex-hull area) is below this
    /// is reported as ambiguous (possibly a robot touching an obstacle).
    pub ambiguous_solidity: f64,
    /// Frames more than this fraction dark are corrupt (0–1).
    pub max_dark_fraction: f64,
    /// Frames whose background noise σ exceeds this fraction of full scale are corrupt.
    pub max_noise: f64,
    /// Margin around the predicted robot footprint for region-of-interest processing, px.
    pub roi_margin_px: u32,
    /// Process the full frame every this many frames even while tracking (refreshes the
    /// obstacles and the background calibration); 0 = only when the robot is lost.
    pub full_frame_every: u32,
    /// Largest speed the robot can reach, µm/s: a measurement further from the prediction
    /// than `max_speed_um_s`·Δt + `gate_um` is an outlier.
    pub max_speed_um_s: f64,
    /// Constant part of the outlier gate (centroid noise, wobble), µm.
    pub gate_um: f64,
    /// After this many consecutive rejected or missing measurements the track is dropped
    /// and the robot searched for again in the full frame without a gate.
    pub max_missed: u32,
    /// Number of recent accepted positions used for the velocity estimate (least squares).
    pub velocity_window: usize,
    /// Below this speed the motion does not resolve the 180° heading ambiguity, µm/s.
    pub min_resolve_speed_um_s: f64,
    /// Sensor height, px (docs/physics.md camera.height_px): places pose-only measurements (the
    /// twin's `ideal` sensor) in the image. Image frames carry their own size.
    pub sensor_height_px: u32,
    /// What to ask the camera to capture (see [`CapturePolicy`]).
    pub capture: CapturePolicy,
    /// Obstacle tracks (see [`ObstacleTrackParams`]).
    pub obstacle_tracks: ObstacleTrackParams,
    /// Threads for a large region (≥ 2¹⁸ px, i.e. full frames): the row scan and the blob
    /// measurements are shared among them. Default 1 (no extra thread: keep it so when runs
    /// are already parallel, e.g. Monte Carlo). Results do not depend on it.
    pub threads: usize,
}

impl Default for VisionParams {
    fn default() -> Self {
        VisionParams {
            pixel_um: 0.86,
            origin_um: [0.0, 0.0],
            robot_length_um: 75.0,
            robot_width_um: 31.0,
            robot_area_tol: 0.4,
            robot_elongation_tol: 0.35,
            threshold: ThresholdMode::Background,
            min_contrast: 0.15,
            noise_sigmas: 6.0,
            min_blob_area_px: 20,
            ring_px: 4,
            blur_sigma_px: 1.2,
            split_neck_frac: 0.8,
            ambiguous_solidity: 0.95,
            max_dark_fraction: 0.6,
            max_noise: 0.15,
            roi_margin_px: 24,
            full_frame_every: 10,
            max_speed_um_s: 100.0,
            gate_um: 4.0,
            max_missed: 5,
            velocity_window: 10,
            min_resolve_speed_um_s: 3.0,
            sensor_height_px: 1536,
            capture: CapturePolicy::default(),
            obstacle_tracks: ObstacleTrackParams::default(),
            threads: 1,
        }
    }
}

pub(crate) fn positive(key: &'static str, v: f64) -> Result<(), VisionError> {
    if !v.is_finite() {
        return Err(VisionError::InvalidParam {
            key,
            reason: format!("must be a finite number, got {v}"),
        });
    }
    if v <= 0.0 {
        return Err(VisionError::InvalidParam {
            key,
            reason: format!("must be > 0, got {v}"),
        });
    }
    Ok(())
}

pub(crate) fn non_negative(key: &'static str, v: f64) -> Result<(), VisionError> {
    if !v.is_finite() || v < 0.0 {
        return Err(VisionError::InvalidParam {
            key,
            reason: format!("must be a finite number ≥ 0, got {v}"),
        });
    }
    Ok(())
}

fn fraction(key: &'static str, v: f64) -> Result<(), VisionError> {
    if !v.is_finite() || v <= 0.0 || v > 1.0 {
        return Err(VisionError::InvalidParam {
            key,
            reason: format!("must be in (0, 1], got {v}"),
        });
    }
    Ok(())
}

impl VisionParams {
    /// Checks every field; the error names the first bad key.
    pub fn validate(&self) -> Result<(), VisionError> {
        positive("pixel_um", self.pixel_um)?;
        if !self.origin_um.iter().all(|x| x.is_finite()) {
            return Err(VisionError::InvalidParam {
                key: "origin_um",
                reason: format!("must be finite, got {:?}", self.origin_um),
            });
        }
        positive("robot_length_um", self.robot_length_um)?;
        positive("robot_width_um", self.robot_width_um)?;
        if self.robot_width_um > self.robot_length_um {
            return Err(VisionError::InvalidParam {
                key: "robot_width_um",
                reason: format!(
                    "must not exceed robot_length_um ({} > {})",
                    self.robot_width_um, self.robot_length_um
                ),
            });
        }
        positive("robot_area_tol", self.robot_area_tol)?;
        positive("robot_elongation_tol", self.robot_elongation_tol)?;
        fraction("min_contrast", self.min_contrast)?;
        non_negative("noise_sigmas", self.noise_sigmas)?;
        if self.min_blob_area_px == 0 {
            return Err(VisionError::InvalidParam {
                key: "min_blob_area_px",
                reason: "must be ≥ 1".into(),
            });
        }
        if self.ring_px > 16 {
            return Err(VisionError::InvalidParam {
                key: "ring_px",
                reason: format!("must be ≤ 16, got {}", self.ring_px),
            });
        }
        non_negative("blur_sigma_px", self.blur_sigma_px)?;
        fraction("split_neck_frac", self.split_neck_frac)?;
        fraction("ambiguous_solidity", self.ambiguous_solidity)?;
        fraction("max_dark_fraction", self.max_dark_fraction)?;
        fraction("max_noise", self.max_noise)?;
        positive("max_speed_um_s", self.max_speed_um_s)?;
        non_negative("gate_um", self.gate_um)?;
        if self.velocity_window < 2 || self.velocity_window > 1000 {
            return Err(VisionError::InvalidParam {
                key: "velocity_window",
                reason: format!("must be in 2..=1000, got {}", self.velocity_window),
            });
        }
        non_negative("min_resolve_speed_um_s", self.min_resolve_speed_um_s)?;
        if self.threads == 0 || self.threads > 64 {
            return Err(VisionError::InvalidParam {
                key: "threads",
                reason: format!("must be in 1..=64, got {}", self.threads),
            });
        }
        if self.sensor_height_px == 0 {
            return Err(VisionError::InvalidParam {
                key: "sensor_height_px",
                reason: "must be ≥ 1".into(),
            });
        }
        self.capture.validate()?;
        self.obstacle_tracks.validate()?;
        let l = self.robot_length_px();
        if l < 4.0 {
            return Err(VisionError::InvalidParam {
                key: "pixel_um",
                reason: format!(
                    "the robot would be only {l:.2} px long at {} µm/px: too small to measure",
                    self.pixel_um
                ),
            });
        }
        Ok(())
    }

    /// Robot length in pixels.
    pub fn robot_length_px(&self) -> f64 {
        self.robot_length_um / self.pixel_um
    }

    /// Robot width in pixels.
    pub fn robot_width_px(&self) -> f64 {
        self.robot_width_um / self.pixel_um
    }

    /// Expected robot blob area, px²: the ellipse π/4 · L · W.
    pub fn robot_area_px(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.robot_length_px() * self.robot_width_px()
    }

    /// The image ↔ world calibration for an image `height_px` rows high.
    pub fn calibration(&self, height_px: u32) -> Calibration {
        Calibration {
            pixel_um: self.pixel_um,
            height_px,
            origin_um: self.origin_um,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_parse_from_toml() {
        VisionParams::default().validate().unwrap();
        let p: VisionParams =
            toml::from_str("pixel_um = 1.5\nthreshold = { fixed = 100 }").unwrap();
        assert_eq!(p.pixel_um, 1.5);
        assert_eq!(p.threshold, ThresholdMode::Fixed(100));
        assert_eq!(p.robot_length_um, 75.0);
        let p: VisionParams = toml::from_str("threshold = \"otsu\"").unwrap();
        assert_eq!(p.threshold, ThresholdMode::Otsu);
        assert!(toml::from_str::<VisionParams>("pixel_size = 1.0").is_err());
        let p: VisionParams = toml::from_str("capture = { scan_every_frames = 3 }").unwrap();
        assert_eq!(p.capture.scan_every_frames, 3);
        assert_eq!(p.capture.scan_binning, 4);
        assert!(toml::from_str::<VisionParams>("capture = { scan_evry = 3 }").is_err());
    }

    #[test]
    fn validation_names_the_key() {
        let bad = |f: fn(&mut VisionParams), key: &str| {
            let mut p = VisionParams::default();
            f(&mut p);
            match p.validate() {
                Err(VisionError::InvalidParam { key: k, .. }) => assert_eq!(k, key),
                other => panic!("expected error on {key}, got {other:?}"),
            }
        };
        bad(|p| p.pixel_um = f64::NAN, "pixel_um");
        bad(|p| p.pixel_um = -1.0, "pixel_um");
        bad(|p| p.pixel_um = 100.0, "pixel_um");
        bad(|p| p.robot_width_um = 80.0, "robot_width_um");
        bad(|p| p.max_speed_um_s = f64::INFINITY, "max_speed_um_s");
        bad(|p| p.min_contrast = 0.0, "min_contrast");
        bad(|p| p.velocity_window = 1, "velocity_window");
        bad(|p| p.origin_um = [0.0, f64::NAN], "origin_um");
        bad(|p| p.min_blob_area_px = 0, "min_blob_area_px");
        bad(|p| p.capture.scan_binning = 0, "capture.scan_binning");
        bad(|p| p.capture.scan_binning = 17, "capture.scan_binning");
        bad(|p| p.capture.roi_margin_um = -1.0, "capture.roi_margin_um");
        bad(
            |p| p.obstacle_tracks.confirm_detections = 0,
            "obstacle_tracks.confirm_detections",
        );
        bad(
            |p| p.obstacle_tracks.drop_after_s = f64::NAN,
            "obstacle_tracks.drop_after_s",
        );
    }
}
