//! Image ↔ world calibration, in one place (docs/design.md §2).
//!
//! Image frame O_i: pixel (u, v), u right, v down; the centre of pixel (column i, row j) is
//! (i, j), as OpenCV's moments report it. World frame O_b: x right, y up. The image's top pixel
//! row is the world's top edge: pixel (i, j) of an image `height_px` rows high covers
//! x ∈ [x0 + i·s, x0 + (i+1)·s], y ∈ [y0 + (H−1−j)·s, y0 + (H−j)·s], with s the pixel size and
//! (x0, y0) the world position of the image's lower-left corner (`origin_um`).
//! The axis flip makes a heading the same number in both frames: measured from +u toward −v in
//! the image, from +x toward +y in the world.

use crate::Vec2;

/// Pixel size and placement of the camera image in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Size of one (square) pixel, µm.
    pub pixel_um: f64,
    /// Image height, px (needed for the axis flip).
    pub height_px: u32,
    /// World position of the image's lower-left corner, µm.
    pub origin_um: Vec2,
}

impl Calibration {
    /// A calibration with the image's lower-left corner at the world origin.
    pub fn new(pixel_um: f64, height_px: u32) -> Self {
        Calibration {
            pixel_um,
            height_px,
            origin_um: [0.0, 0.0],
        }
    }

    /// World point (µm) → image coordinates (u, v), px.
    pub fn world_to_image(&self, p: Vec2) -> (f64, f64) {
        let s = self.pixel_um;
        let u = (p[0] - self.origin_um[0]) / s - 0.5;
        let v = self.height_px as f64 - (p[1] - self.origin_um[1]) / s - 0.5;
        (u, v)
    }

    /// Image coordinates (u, v), px → world point, µm.
    pub fn image_to_world(&self, u: f64, v: f64) -> Vec2 {
        let s = self.pixel_um;
        [
            self.origin_um[0] + (u + 0.5) * s,
            self.origin_um[1] + (self.height_px as f64 - v - 0.5) * s,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_centres_and_round_trip() {
        let c = Calibration::new(2.0, 10);
        // Pixel (0, 9) is the bottom-left pixel: it covers x ∈ [0, 2], y ∈ [0, 2].
        let w = c.image_to_world(0.0, 9.0);
        assert!((w[0] - 1.0).abs() < 1e-12 && (w[1] - 1.0).abs() < 1e-12);
        // Pixel (0, 0) is the top-left: y ∈ [18, 20].
        let w = c.image_to_world(0.0, 0.0);
        assert!((w[1] - 19.0).abs() < 1e-12);
        let (u, v) = c.world_to_image([7.3, 4.1]);
        let back = c.image_to_world(u, v);
        assert!((back[0] - 7.3).abs() < 1e-12 && (back[1] - 4.1).abs() < 1e-12);
    }
}
