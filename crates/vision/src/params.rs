//! Vision parameters (the `[vision]` table of a scenario file), with defaults from
//! docs/physics.md "Camera and vision" and validation that names the offending key.

use crate::error::VisionError;
use crate::obstacle_tracks::ObstacleTrackParams;
use helinav_core::Calibration;
use helinav_core::capture::MAX_BINNING;
use helinav_core::param_table::OutOfRange;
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

helinav_core::param_table! {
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
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct CapturePolicy in "vision.capture" {
        /// Every this many requests one is a binned full-frame scan (1 = always scan; 0 =
        /// never: obstacles are then only seen in the robot's window).
        pub scan_every_frames: u32 = 6, "frames", range(x <= 10_000);
        /// Binning factor of the scans (1 = full resolution scans).
        pub scan_binning: u32 = 4, "px/px", range(1 <= x <= MAX_BINNING);
        /// Margin of the robot's window beyond its half-length and the outlier gate: it covers
        /// the prediction's error over the frame latency (the gate `max_speed_um_s`·Δt +
        /// `gate_um` is added on top, Δt from the last measurement to the capture).
        pub roi_margin_um: f64 = 40.0, "µm", range(x >= 0.0);
        /// Confirmed moving obstacles whose predicted box comes within this distance of the
        /// robot's window are included in it (the window is stretched to their predicted box
        /// plus `roi_margin_um`); 0 = never.
        pub moving_reach_um: f64 = 300.0, "µm", range(x >= 0.0);
    }
}

impl CapturePolicy {
    /// Checks every field; the error names the key (`capture.KEY`).
    pub fn validate(&self) -> Result<(), VisionError> {
        self.check_ranges().map_err(invalid)
    }
}

helinav_core::param_table! {
    /// Parameters of segmentation, classification and tracking (the `[vision]` table).
    ///
    /// Lengths in µm unless the name says px; speeds in µm/s. Every field has a default
    /// (`VisionParams::default()`), and unknown keys are an error when deserialised.
    #[derive(Debug, Clone, PartialEq)]
    pub struct VisionParams in "vision" {
        /// Size of one (square) pixel in the dish plane.
        pub pixel_um: f64 = 0.86, "µm/px", range(x > 0.0), default_from("camera.pixel_um");
        /// World position of the image's lower-left corner (see [`Calibration`]).
        pub origin_um: [f64; 2] = [0.0, 0.0], "µm", range(finite);
        /// Robot body length (paper: 75 µm).
        pub robot_length_um: f64 = 75.0, "µm", range(x > 0.0),
            default_from("robot.length_um");
        /// Robot body width (paper: 31 µm).
        pub robot_width_um: f64 = 31.0, "µm", range(x > 0.0),
            default_from("robot.width_um");
        /// Relative tolerance on the robot's blob area: accepted when
        /// |ln(area / expected)| ≤ ln(1 + tol).
        pub robot_area_tol: f64 = 0.4, "fraction", range(x > 0.0);
        /// Relative tolerance on the robot's elongation (length / width), same form.
        pub robot_elongation_tol: f64 = 0.35, "fraction", range(x > 0.0);
        /// Threshold selection: "background", "otsu" or { fixed = 0–255 }.
        pub threshold: ThresholdMode = ThresholdMode::Background, "";
        /// Minimal background − dark contrast, as a fraction of full scale.
        pub min_contrast: f64 = 0.15, "fraction", range(0.0 < x <= 1.0);
        /// The threshold stays at least this many noise σ below the background level.
        pub noise_sigmas: f64 = 6.0, "σ", range(x >= 0.0);
        /// Blobs with fewer dark pixels than this are ignored (specks).
        pub min_blob_area_px: usize = 20, "px", range(x >= 1);
        /// Width of the ring of sub-threshold pixels around a blob that still counts in the
        /// intensity-weighted moments (captures anti-aliased and blurred edges); the default
        /// is > 3σ of the default blur.
        pub ring_px: u32 = 4, "px", range(x <= 16);
        /// Gaussian blur σ of the optics; subtracted (as a variance) from the second moments
        /// when reporting axis lengths. 0 = no correction. The default is the twin camera's
        /// `blur_sigma_px` (4× objective at NA 0.1).
        pub blur_sigma_px: f64 = 1.2, "px", range(x >= 0.0);
        /// Blobs are split at narrow necks (watershed on the distance transform) when the neck
        /// is narrower than this fraction of the robot's width.
        pub split_neck_frac: f64 = 0.8, "fraction", range(0.0 < x <= 1.0);
        /// A blob that cannot be split but whose solidity (area / convex-hull area) is below
        /// this is reported as ambiguous (possibly a robot touching an obstacle).
        pub ambiguous_solidity: f64 = 0.95, "fraction", range(0.0 < x <= 1.0);
        /// Frames more than this fraction dark are corrupt.
        pub max_dark_fraction: f64 = 0.6, "fraction", range(0.0 < x <= 1.0);
        /// Frames whose background noise σ exceeds this fraction of full scale are corrupt.
        pub max_noise: f64 = 0.15, "fraction", range(0.0 < x <= 1.0);
        /// Margin around the predicted robot footprint for region-of-interest processing.
        pub roi_margin_px: u32 = 24, "px";
        /// Process the full frame every this many frames even while tracking (refreshes the
        /// obstacles and the background calibration); 0 = only when the robot is lost.
        pub full_frame_every: u32 = 10, "frames";
        /// Largest speed the robot can reach: a measurement further from the prediction than
        /// `max_speed_um_s`·Δt + `gate_um` is an outlier.
        pub max_speed_um_s: f64 = 100.0, "µm/s", range(x > 0.0);
        /// Constant part of the outlier gate (centroid noise, wobble).
        pub gate_um: f64 = 4.0, "µm", range(x >= 0.0);
        /// After this many consecutive rejected or missing measurements the track is dropped
        /// and the robot searched for again in the full frame without a gate.
        pub max_missed: u32 = 5, "frames";
        /// Number of recent accepted positions used for the velocity estimate (least squares).
        pub velocity_window: usize = 10, "positions", range(2 <= x <= 1000);
        /// Below this speed the motion does not resolve the 180° heading ambiguity.
        pub min_resolve_speed_um_s: f64 = 3.0, "µm/s", range(x >= 0.0);
        /// Sensor height: places pose-only measurements (the twin's `ideal` sensor) in the
        /// image. Image frames carry their own size.
        pub sensor_height_px: u32 = 1536, "px", range(x >= 1), default_from("camera.height_px");
        /// What to ask the camera to capture (see [`CapturePolicy`]).
        pub capture: CapturePolicy = CapturePolicy::default(), table;
        /// Obstacle tracks (see [`ObstacleTrackParams`]).
        pub obstacle_tracks: ObstacleTrackParams = ObstacleTrackParams::default(), table;
        /// Threads for a large region (≥ 2¹⁸ px, i.e. full frames): the row scan and the blob
        /// measurements are shared among them. 1 = no extra thread: keep it so when runs are
        /// already parallel, e.g. Monte Carlo. Results do not depend on it.
        pub threads: usize = 1, "count", range(1 <= x <= 64);
    }
}

/// A key out of its declared range as a vision error (its key without the `vision.` prefix,
/// which the supervisor adds).
pub(crate) fn invalid(e: OutOfRange) -> VisionError {
    VisionError::InvalidParam {
        key: e.key_in(VisionParams::SECTION),
        reason: e.message,
    }
}

impl VisionParams {
    /// Checks every field; the error names the first bad key: each key's declared range
    /// (sub-tables included), then the bounds between keys.
    pub fn validate(&self) -> Result<(), VisionError> {
        self.check_ranges().map_err(invalid)?;
        if self.robot_width_um > self.robot_length_um {
            return Err(VisionError::InvalidParam {
                key: "robot_width_um",
                reason: format!(
                    "must not exceed robot_length_um ({} > {})",
                    self.robot_width_um, self.robot_length_um
                ),
            });
        }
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
