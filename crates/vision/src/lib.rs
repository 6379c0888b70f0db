//! helinav-vision: the robot's pose and the obstacles from camera frames (SPEC.md §3.7,
//! the paper's Section V, where frames were processed with OpenCV at 30 fps).
//!
//! Pipeline per frame: gray-level [`threshold`] (calibrated background or Otsu) →
//! 8-connected [`components`] of dark pixels (run-length labelling) → [`split`] of merged
//! blobs at narrow necks (distance transform + watershed) → [`blob`] measurement with
//! intensity-weighted [`moments`] (centroid to sub-pixel precision, body axis and axis
//! lengths from second moments) → [`classify`] (robot by size and elongation, obstacles by
//! centre, radius and hull). [`locate()`] does this for one frame; the [`Tracker`] adds
//! prediction, a region of interest, outlier rejection, lost/corrupt frame handling,
//! velocity and the resolution of the heading's 180° ambiguity. Image ↔ world goes through
//! [`helinav_core::Calibration`] only. Frames come through a [`FrameSource`].
//!
//! Conventions (SPEC.md §2): pixel (column i, row j) has its centre at (u, v) = (i, j), as
//! OpenCV's moments report it; headings are measured from +u toward −v (counter-clockwise
//! as seen), the same number as the world heading from +x toward +y.
#![warn(missing_docs)]

pub mod binned;
pub mod blob;
pub mod classify;
pub mod components;
pub mod error;
pub mod hull;
pub mod locate;
pub mod moments;
pub mod obstacle_tracks;
pub mod params;
pub mod region;
pub mod source;
pub mod split;
pub mod threshold;
pub mod tracker;

pub use blob::Blob;
pub use classify::{Obstacle, robot_score};
pub use error::VisionError;
pub use locate::{Detections, Locate, RobotBlob, detect, locate};
pub use moments::Moments;
pub use obstacle_tracks::{
    ObstacleTrack, ObstacleTrackParams, ObstacleTracker, SeenObstacle, TrackEvents,
};
pub use params::{CapturePolicy, ThresholdMode, VisionParams};
pub use region::{PixelRect, View};
pub use source::{FrameSource, ImageFiles, PlantFrames, decode_image, load_image};
pub use threshold::Levels;
pub use tracker::{RobotEstimate, TrackResult, TrackStatus, Tracker, TrackerStats};
