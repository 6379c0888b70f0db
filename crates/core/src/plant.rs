//! The `Plant` boundary of docs/design.md §1: everything above it (vision, control, supervisor)
//! sees only coil-current commands going down and timestamped camera frames coming up.
//! The digital twin implements it; so will a driver for real hardware. Nothing above this
//! boundary may read simulator ground truth.

use crate::capture::CaptureRequest;
use image::GrayImage;

/// A grayscale camera frame, or the part of it that was captured.
///
/// A camera (or the twin's renderer) may deliver only a window of the full sensor: the
/// window's top-left pixel is `origin_px` in full-frame pixel coordinates, and every pixel
/// outside the window reads as `fill`. A full frame has `origin_px = (0, 0)` and
/// `window` the size of the sensor. Pixel (column i, row j) of the full frame has its centre
/// at image coordinates (i, j) (docs/design.md §2).
///
/// With `binning` k > 1 each window pixel is the average of k × k sensor pixels: window pixel
/// (i, j) covers the full-frame pixels [ox + k·i, ox + k·i + k) × [oy + k·j, oy + k·j + k)
/// (`origin_px` = (ox, oy) stays in full-frame pixels; the window's size is in binned pixels),
/// so its centre is at full-frame image coordinates (ox + k·i + (k−1)/2, oy + k·j + (k−1)/2).
#[derive(Debug, Clone)]
pub struct ImageFrame {
    /// Full sensor width, px.
    pub width_px: u32,
    /// Full sensor height, px.
    pub height_px: u32,
    /// Full-frame pixel coordinates (column, row) of the window's top-left pixel.
    pub origin_px: (u32, u32),
    /// The captured pixels (0 = black, 255 = white).
    pub window: GrayImage,
    /// Value of every pixel outside the window.
    pub fill: u8,
    /// Sensor pixels per window pixel along each axis (1 = no binning).
    pub binning: u32,
}

impl ImageFrame {
    /// A frame whose window is the whole sensor.
    pub fn full(image: GrayImage) -> Self {
        ImageFrame {
            width_px: image.width(),
            height_px: image.height(),
            origin_px: (0, 0),
            window: image,
            fill: 255,
            binning: 1,
        }
    }

    /// The binning factor, at least 1 (a frame built with `binning = 0` reads as unbinned).
    pub fn bin(&self) -> u32 {
        self.binning.max(1)
    }

    /// The full-frame pixels the window covers: (column, row, width, height), px.
    pub fn covered_px(&self) -> (u32, u32, u32, u32) {
        let k = self.bin();
        (
            self.origin_px.0,
            self.origin_px.1,
            self.window.width().saturating_mul(k),
            self.window.height().saturating_mul(k),
        )
    }

    /// True when the window covers the whole sensor at full resolution.
    pub fn is_full(&self) -> bool {
        self.bin() == 1
            && self.origin_px == (0, 0)
            && self.window.width() == self.width_px
            && self.window.height() == self.height_px
    }

    /// Pixel value at full-frame coordinates (column `u`, row `v`): with binning, the value of
    /// the binned pixel that contains that sensor pixel.
    pub fn get(&self, u: u32, v: u32) -> u8 {
        let (ox, oy) = self.origin_px;
        let k = self.bin();
        if u >= ox && v >= oy {
            let (i, j) = ((u - ox) / k, (v - oy) / k);
            if i < self.window.width() && j < self.window.height() {
                return self.window.get_pixel(i, j).0[0];
            }
        }
        self.fill
    }
}

/// A pose measured by an idealised sensor (no image): world frame, µm and rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseMeasurement {
    /// Centroid x, µm.
    pub x_um: f64,
    /// Centroid y, µm.
    pub y_um: f64,
    /// Body-axis heading, rad, (−π, π].
    pub heading_rad: f64,
}

/// What a frame carries.
#[derive(Debug, Clone)]
pub enum FrameContent {
    /// A camera image (or a window of it).
    Image(ImageFrame),
    /// A direct pose measurement (the twin's `ideal` sensor mode).
    Pose(PoseMeasurement),
    /// The frame was lost (dropped by the camera or the link).
    Lost,
}

/// One camera frame and when it was captured.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Frame counter, from 0.
    pub index: u64,
    /// Capture time, s, on the plant's clock.
    pub t_s: f64,
    /// The frame's content.
    pub content: FrameContent,
}

/// Why a plant could not deliver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// The command had the wrong number of coils or a non-finite current.
    #[error("bad coil command: {0}")]
    BadCommand(String),
    /// The hardware (or simulation) stopped.
    #[error("plant stopped: {0}")]
    Stopped(String),
}

/// Checks a coil command as every plant must before it acts on it: one set-point per coil
/// (`coil_count`), each a finite current; the error names the coil.
pub fn check_command(currents_a: &[f64], coil_count: usize) -> Result<(), PlantError> {
    if currents_a.len() != coil_count {
        return Err(PlantError::BadCommand(format!(
            "expected {coil_count} currents, got {}",
            currents_a.len()
        )));
    }
    if let Some(k) = currents_a.iter().position(|v| !v.is_finite()) {
        return Err(PlantError::BadCommand(format!(
            "current of coil {} is {}",
            k + 1,
            currents_a[k]
        )));
    }
    Ok(())
}

/// The boundary between helinav's software and the rig (docs/design.md §1).
///
/// A control cycle is: `command` the coil currents, then `next_frame` to advance the rig by one
/// camera period and receive the frame captured meanwhile (it may show the world one or more
/// frames late: camera latency is the plant's business, not the caller's).
pub trait Plant {
    /// Number of coils this plant drives.
    fn coil_count(&self) -> usize;
    /// Sets the coil-current set-points, A, one per coil. They hold until the next command.
    fn command(&mut self, currents_a: &[f64]) -> Result<(), PlantError>;
    /// Advances by one camera period and returns the next frame.
    fn next_frame(&mut self) -> Result<Frame, PlantError>;
    /// The plant's clock, s.
    fn time_s(&self) -> f64;
    /// Sets what the captures taken after this call hold (`docs/design.md` §3.10): a full
    /// frame, a binned full frame or a window. Frames already captured (those still in the
    /// camera's latency pipeline) keep the request that was in force when they were taken.
    /// Before any call the request is [`CaptureRequest::Full`]. A plant without images (a pose
    /// sensor) accepts and ignores it. Errors name the bad value.
    fn request_capture(&mut self, req: CaptureRequest) -> Result<(), PlantError>;
    /// The coil currents the rig measured over the last frame period, A, one per coil (an amplifier's current
    /// monitor); `None` when the plant has no current monitor.
    fn measured_currents_a(&self) -> Option<Vec<f64>> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_needs_one_finite_current_per_coil() {
        assert!(check_command(&[0.0, 1.5, -2.0], 3).is_ok());
        let msg = |r: Result<(), PlantError>| r.unwrap_err().to_string();
        assert_eq!(
            msg(check_command(&[0.0; 7], 8)),
            "bad coil command: expected 8 currents, got 7"
        );
        assert_eq!(
            msg(check_command(&[0.0, f64::NAN, f64::INFINITY], 3)),
            "bad coil command: current of coil 2 is NaN"
        );
    }

    #[test]
    fn binned_get_reads_the_block_containing_the_pixel() {
        // A 3×2 binned window (k = 4) at (8, 4): pixel (i, j) holds 10·i + j.
        let img = GrayImage::from_fn(3, 2, |i, j| image::Luma([(10 * i + j) as u8]));
        let f = ImageFrame {
            width_px: 40,
            height_px: 20,
            origin_px: (8, 4),
            window: img,
            fill: 200,
            binning: 4,
        };
        for v in 0..20 {
            for u in 0..40 {
                let inside = (8..20).contains(&u) && (4..12).contains(&v);
                let want = if inside {
                    (10 * ((u - 8) / 4) + (v - 4) / 4) as u8
                } else {
                    200
                };
                assert_eq!(f.get(u, v), want, "({u}, {v})");
            }
        }
        assert_eq!(f.covered_px(), (8, 4, 12, 8));
        assert!(!f.is_full());
    }
}
