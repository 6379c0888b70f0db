//! A bounded, decimated record of the camera frames a run captured (the windows as the plant
//! delivered them), for the run logs (`run.mcap`'s camera topic). Full frames are hundreds of
//! kilobytes, so the record keeps every `stride`-th camera frame (by frame index) and stays
//! under a byte budget: when the kept pixels exceed it, every other kept frame is dropped and
//! the stride doubles, so the kept frames stay evenly spaced and the memory bounded by the
//! budget plus one frame.

use helinav_core::{Frame, FrameContent, ImageFrame};

/// Highest rate at which frames are kept by default, Hz.
pub const DEFAULT_RATE_HZ: f64 = 10.0;

/// Default budget for the kept pixels, bytes (32 MiB).
pub const DEFAULT_BUDGET_BYTES: usize = 32 << 20;

/// One kept capture.
#[derive(Debug, Clone)]
pub struct CapturedFrame {
    /// Frame counter of the plant, from 0.
    pub index: u64,
    /// Capture time, s (plant clock).
    pub t_s: f64,
    /// The captured window (origin, binning, pixels).
    pub image: ImageFrame,
}

/// The decimated capture record. `Default` keeps nothing (recording off).
#[derive(Debug, Clone, Default)]
pub struct CaptureLog {
    frames: Vec<CapturedFrame>,
    stride: u64,
    budget_bytes: usize,
    bytes: usize,
}

impl CaptureLog {
    /// Keeps camera frames whose index is a multiple of `stride` (0: none), within
    /// `budget_bytes` of pixels.
    pub fn new(stride: u64, budget_bytes: usize) -> Self {
        CaptureLog {
            frames: Vec::new(),
            stride,
            budget_bytes,
            bytes: 0,
        }
    }

    /// The default rule for a camera of period `frame_period_s` s: at most
    /// [`DEFAULT_RATE_HZ`] (stride ⌈1 / (period · rate)⌉, at least 1) within
    /// [`DEFAULT_BUDGET_BYTES`]. A non-positive or non-finite period keeps every frame.
    pub fn for_camera(frame_period_s: f64) -> Self {
        let stride = if frame_period_s.is_finite() && frame_period_s > 0.0 {
            (1.0 / (frame_period_s * DEFAULT_RATE_HZ) - 1e-9)
                .ceil()
                .max(1.0) as u64
        } else {
            1
        };
        CaptureLog::new(stride, DEFAULT_BUDGET_BYTES)
    }

    /// The current stride, frames (0: recording off).
    pub fn stride(&self) -> u64 {
        self.stride
    }

    /// The kept frames, in capture order.
    pub fn frames(&self) -> &[CapturedFrame] {
        &self.frames
    }

    /// Pixel bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Offers one frame from the plant: kept when it carries an image and its index is a
    /// multiple of the stride.
    pub fn push(&mut self, frame: &Frame) {
        if self.stride == 0 || !frame.index.is_multiple_of(self.stride) {
            return;
        }
        let FrameContent::Image(img) = &frame.content else {
            return;
        };
        self.bytes += img.window.as_raw().len();
        self.frames.push(CapturedFrame {
            index: frame.index,
            t_s: frame.t_s,
            image: img.clone(),
        });
        while self.bytes > self.budget_bytes && self.frames.len() > 1 {
            self.stride *= 2;
            let s = self.stride;
            self.frames.retain(|f| f.index.is_multiple_of(s));
            self.bytes = self
                .frames
                .iter()
                .map(|f| f.image.window.as_raw().len())
                .sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_core::PoseMeasurement;
    use image::GrayImage;

    fn frame(index: u64, side: u32) -> Frame {
        Frame {
            index,
            t_s: index as f64 * 0.1,
            content: FrameContent::Image(ImageFrame::full(GrayImage::new(side, side))),
        }
    }

    #[test]
    fn keeps_every_stride_th_image_frame() {
        let mut log = CaptureLog::new(3, 1 << 20);
        for i in 0..10 {
            log.push(&frame(i, 4));
        }
        log.push(&Frame {
            index: 12,
            t_s: 1.2,
            content: FrameContent::Lost,
        });
        log.push(&Frame {
            index: 15,
            t_s: 1.5,
            content: FrameContent::Pose(PoseMeasurement {
                x_um: 0.0,
                y_um: 0.0,
                heading_rad: 0.0,
            }),
        });
        let idx: Vec<u64> = log.frames().iter().map(|f| f.index).collect();
        assert_eq!(idx, vec![0, 3, 6, 9]);
        assert_eq!(log.bytes(), 4 * 16);
        assert!(CaptureLog::default().frames().is_empty());
        let mut off = CaptureLog::default();
        off.push(&frame(0, 4));
        assert!(off.frames().is_empty());
    }

    #[test]
    fn over_budget_halves_the_kept_frames_and_doubles_the_stride() {
        // 100 bytes per frame, budget 450: the 5th kept frame overflows.
        let mut log = CaptureLog::new(1, 450);
        for i in 0..5 {
            log.push(&frame(i, 10));
        }
        let idx: Vec<u64> = log.frames().iter().map(|f| f.index).collect();
        assert_eq!(idx, vec![0, 2, 4]);
        assert_eq!(log.stride(), 2);
        for i in 5..40 {
            log.push(&frame(i, 10));
            assert!(log.bytes() <= 450, "frame {i}: {} bytes", log.bytes());
        }
        let s = log.stride();
        assert_eq!(s, 16); // overflows at frames 4, 8, 16 and 32
        // Evenly spaced: every multiple of the stride below 40, nothing else.
        let idx: Vec<u64> = log.frames().iter().map(|f| f.index).collect();
        assert_eq!(idx, (0..40).step_by(s as usize).collect::<Vec<_>>());
    }

    #[test]
    fn default_rate() {
        assert_eq!(CaptureLog::for_camera(1.0 / 30.0).stride(), 3);
        assert_eq!(CaptureLog::for_camera(0.1).stride(), 1);
        assert_eq!(CaptureLog::for_camera(0.5).stride(), 1);
        assert_eq!(CaptureLog::for_camera(0.04).stride(), 3);
        assert_eq!(CaptureLog::for_camera(0.0).stride(), 1);
    }
}
