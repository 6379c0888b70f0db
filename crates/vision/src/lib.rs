//! helinav-vision: the robot's pose and the obstacles from camera frames (docs/design.md §3.7,
//! the paper's Section V, where frames were processed with OpenCV at 30 fps).
//!
//! Pipeline per frame: gray-level [`threshold`] (calibrated background or Otsu) →
//! 8-connected [`components`] of dark pixels (run-length labelling) → [`split`] of merged
//! blobs at narrow necks (distance transform + watershed) → [`blob`] measurement with
//! intensity-weighted [`moments`] (centroid to sub-pixel precision, body axis and axis
//! lengths from second moments) → [`classify`] (robot by size and elongation, obstacles by
//! centre, radius and, unless round, their [`outline`]: a simple polygon, concave where the
//! blob is). [`locate()`] does this for one frame; the [`Tracker`] adds
//! prediction, a region of interest, outlier rejection, lost/corrupt frame handling,
//! velocity and the resolution of the heading's 180° ambiguity. Image ↔ world goes through
//! [`helinav_core::Calibration`] only. Frames come through a [`FrameSource`].
//!
//! Conventions (docs/design.md §2): pixel (column i, row j) has its centre at (u, v) = (i, j), as
//! OpenCV's moments report it; headings are measured from +u toward −v (counter-clockwise
//! as seen), the same number as the world heading from +x toward +y.
//!
//! # Example
//!
//! [`locate()`] on a frame rendered by the twin's camera model (blur, pixel noise): a small
//! 240 × 180 px sensor at 0.86 µm/px, the robot at (100, 80) µm heading 0.5 rad.
//!
//! ```
//! use helinav_twin::{CameraParams, RobotPose, Scene, Region, render};
//! use helinav_vision::{VisionParams, locate};
//! use rand::SeedableRng;
//!
//! let cam = CameraParams { width_px: 240, height_px: 180, ..CameraParams::default() };
//! let robot = RobotPose { center_um: [100.0, 80.0], heading_rad: 0.5, length_um: 75.0, width_um: 31.0 };
//! let scene = Scene { robot: Some(robot), obstacles: &[], map: None };
//! let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
//! let frame = render(&cam, &cam.calibration(), &scene, Region::Full, &mut rng);
//!
//! let params = VisionParams { sensor_height_px: 180, ..VisionParams::default() };
//! let found = locate(&frame, &params)?;
//! let r = found.robot.expect("the robot is in view");
//! assert!((r.x_um - 100.0).abs() < 0.2 && (r.y_um - 80.0).abs() < 0.2);
//! assert!((r.axis_rad - 0.5).abs() < 0.01); // body axis, 180° ambiguous
//! assert!(found.obstacles.is_empty());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod binned;
pub mod blob;
pub mod box_index;
pub mod classify;
pub mod components;
pub mod error;
pub mod hull;
pub mod locate;
pub mod moments;
pub mod obstacle_tracks;
pub mod outline;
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
