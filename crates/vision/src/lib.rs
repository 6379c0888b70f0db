//! helinav-vision: Robot pose and obstacles from camera frames: segmentation, image moments, tracking, calibration.
#![warn(missing_docs)]
