//! Binned frames (`docs/design.md` §3.7): a frame whose pixels each average k × k sensor
//! pixels is processed as an unbinned image of its own — a virtual sensor the size of the
//! window, pixels k·`pixel_um` wide, its lower-left corner placed where the window's is — and
//! the results are mapped back to full-frame pixels: binned pixel (i, j) has its centre at
//! full-frame (ox + k·i + (k−1)/2, oy + k·j + (k−1)/2).

use helinav_core::ImageFrame;

use crate::classify::Obstacle;
use crate::params::VisionParams;

/// A binned frame re-expressed as an unbinned one, with the parameters that describe it.
#[derive(Debug, Clone)]
pub struct Unbinned {
    /// The window as a full frame of the virtual sensor (binning 1).
    pub frame: ImageFrame,
    /// The parameters at the virtual sensor's scale: `pixel_um`·k, `origin_um` at the
    /// window's lower-left corner, `blur_sigma_px`/k, `min_blob_area_px`/k², `ring_px`/k
    /// (rounded up, ≥ 1), `sensor_height_px` = the window's height.
    pub params: VisionParams,
    /// The binning factor k.
    pub k: u32,
    /// Full-frame pixel of the window's top-left (ox, oy).
    pub origin_px: (u32, u32),
}

impl Unbinned {
    /// Re-expresses `frame` (any binning; k = 1 gives the window itself) under `p`.
    pub fn of(frame: &ImageFrame, p: &VisionParams) -> Unbinned {
        let k = frame.bin();
        let kf = k as f64;
        let (ox, oy) = frame.origin_px;
        let (w, h) = (frame.window.width(), frame.window.height());
        let s = p.pixel_um;
        let mut q = p.clone();
        q.pixel_um = s * kf;
        q.origin_um = [
            p.origin_um[0] + ox as f64 * s,
            p.origin_um[1] + (frame.height_px as f64 - oy as f64 - (h * k) as f64) * s,
        ];
        q.blur_sigma_px = p.blur_sigma_px / kf;
        q.min_blob_area_px = p.min_blob_area_px.div_ceil((k * k) as usize).max(1);
        q.ring_px = p.ring_px.div_ceil(k).max(1);
        q.roi_margin_px = p.roi_margin_px.div_ceil(k);
        q.sensor_height_px = h;
        Unbinned {
            frame: ImageFrame {
                width_px: w,
                height_px: h,
                origin_px: (0, 0),
                window: frame.window.clone(),
                fill: frame.fill,
                binning: 1,
            },
            params: q,
            k,
            origin_px: (ox, oy),
        }
    }

    /// Full-frame image coordinates of virtual-sensor coordinates (u, v), px.
    pub fn to_full_px(&self, u: f64, v: f64) -> (f64, f64) {
        let kf = self.k as f64;
        let half = 0.5 * (kf - 1.0);
        (
            self.origin_px.0 as f64 + kf * u + half,
            self.origin_px.1 as f64 + kf * v + half,
        )
    }

    /// Points of the virtual sensor in full-frame pixels.
    fn points_to_full(&self, pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
        pts.iter()
            .map(|p| {
                let (a, b) = self.to_full_px(p[0], p[1]);
                [a, b]
            })
            .collect()
    }

    /// An obstacle measured on the virtual sensor, in full-frame pixels (lengths × k,
    /// area × k²).
    pub fn obstacle_to_full(&self, o: &Obstacle) -> Obstacle {
        let kf = self.k as f64;
        let (u, v) = self.to_full_px(o.u, o.v);
        Obstacle {
            u,
            v,
            radius_px: o.radius_px * kf,
            max_radius_px: o.max_radius_px * kf,
            area_px: o.area_px * kf * kf,
            hull_px: self.points_to_full(&o.hull_px),
            outline_px: self.points_to_full(&o.outline_px),
            ..o.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::GrayImage;

    #[test]
    fn virtual_sensor_places_binned_pixels_where_their_blocks_are() {
        let p = VisionParams::default();
        let f = ImageFrame {
            width_px: 2048,
            height_px: 1536,
            origin_px: (40, 80),
            window: GrayImage::new(100, 50),
            fill: 217,
            binning: 4,
        };
        let ub = Unbinned::of(&f, &p);
        let full = p.calibration(1536);
        let virt = ub.params.calibration(ub.frame.height_px);
        for (i, j) in [(0.0, 0.0), (99.0, 49.0), (12.3, 7.7)] {
            // The world point of a binned pixel centre is that of its block's centre.
            let (u, v) = ub.to_full_px(i, j);
            let a = virt.image_to_world(i, j);
            let b = full.image_to_world(u, v);
            assert!(
                (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
                "{a:?} {b:?}"
            );
        }
        // Block (0, 0) covers full pixels 40..44 × 80..84: centre (41.5, 81.5).
        assert_eq!(ub.to_full_px(0.0, 0.0), (41.5, 81.5));
        assert_eq!(ub.params.min_blob_area_px, 2);
        assert_eq!(ub.params.ring_px, 1);
    }
}
