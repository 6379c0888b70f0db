//! Capture requests: which part of the sensor the coming frames hold (`docs/design.md` §3.8,
//! §3.10). As on an industrial camera, the region of interest and the binning are commanded
//! from above the `Plant` boundary; the plant honours the request exactly and captures
//! nothing else.

use crate::plant::PlantError;

/// Largest binning factor a request may ask for.
pub const MAX_BINNING: u32 = 16;

/// What the coming captures should hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CaptureRequest {
    /// The whole sensor at full resolution (the request in force before any other).
    #[default]
    Full,
    /// The whole sensor, `factor` × `factor` sensor pixels averaged into one. The frame holds
    /// ⌊width/factor⌋ × ⌊height/factor⌋ binned pixels from the top-left corner (a last
    /// partial block of columns or rows is not read out).
    Binned {
        /// Binning factor, 1–[`MAX_BINNING`] (1 is the same as `Full`).
        factor: u32,
    },
    /// A window at full resolution.
    Window {
        /// Full-frame pixel (column, row) of the window's top-left pixel.
        origin_px: (u32, u32),
        /// Width and height, px (clipped to the sensor).
        size_px: (u32, u32),
    },
}

impl CaptureRequest {
    /// Checks the request against a `width_px` × `height_px` sensor and returns it with the
    /// window clipped to the sensor. Errors name the bad value: a binning factor outside
    /// 1–[`MAX_BINNING`] or larger than the sensor, an empty window, or a window origin
    /// outside the sensor.
    pub fn clipped(self, width_px: u32, height_px: u32) -> Result<CaptureRequest, PlantError> {
        match self {
            CaptureRequest::Full => Ok(self),
            CaptureRequest::Binned { factor } => {
                if factor == 0 || factor > MAX_BINNING {
                    return Err(PlantError::BadCommand(format!(
                        "capture binning factor must be in 1..={MAX_BINNING}, got {factor}"
                    )));
                }
                if factor > width_px || factor > height_px {
                    return Err(PlantError::BadCommand(format!(
                        "capture binning factor {factor} exceeds the {width_px}×{height_px} sensor"
                    )));
                }
                Ok(self)
            }
            CaptureRequest::Window { origin_px, size_px } => {
                let (u0, v0) = origin_px;
                if size_px.0 == 0 || size_px.1 == 0 {
                    return Err(PlantError::BadCommand(format!(
                        "capture window size must be ≥ 1×1 px, got {}×{}",
                        size_px.0, size_px.1
                    )));
                }
                if u0 >= width_px || v0 >= height_px {
                    return Err(PlantError::BadCommand(format!(
                        "capture window origin ({u0}, {v0}) px is outside the \
                         {width_px}×{height_px} sensor"
                    )));
                }
                Ok(CaptureRequest::Window {
                    origin_px,
                    size_px: (size_px.0.min(width_px - u0), size_px.1.min(height_px - v0)),
                })
            }
        }
    }

    /// The binning factor (1 for a full frame or a window).
    pub fn binning(&self) -> u32 {
        match *self {
            CaptureRequest::Binned { factor } => factor,
            _ => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_clipped_and_bad_requests_named() {
        let w = CaptureRequest::Window {
            origin_px: (90, 40),
            size_px: (50, 50),
        };
        assert_eq!(
            w.clipped(100, 80).unwrap(),
            CaptureRequest::Window {
                origin_px: (90, 40),
                size_px: (10, 40)
            }
        );
        let e = CaptureRequest::Window {
            origin_px: (100, 0),
            size_px: (5, 5),
        }
        .clipped(100, 80)
        .unwrap_err();
        assert!(e.to_string().contains("(100, 0)"), "{e}");
        let e = CaptureRequest::Window {
            origin_px: (0, 0),
            size_px: (0, 5),
        }
        .clipped(100, 80)
        .unwrap_err();
        assert!(e.to_string().contains("0×5"), "{e}");
        for f in [0, 17] {
            let e = CaptureRequest::Binned { factor: f }
                .clipped(100, 80)
                .unwrap_err();
            assert!(e.to_string().contains(&format!("got {f}")), "{e}");
        }
        assert_eq!(
            CaptureRequest::Binned { factor: 4 }.clipped(100, 80),
            Ok(CaptureRequest::Binned { factor: 4 })
        );
        assert_eq!(CaptureRequest::Binned { factor: 4 }.binning(), 4);
        assert_eq!(CaptureRequest::default(), CaptureRequest::Full);
    }
}
