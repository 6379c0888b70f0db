//! Where frames come from: the [`FrameSource`] trait (image files, the twin through its
//! [`Plant`], a camera driver later behind a cargo feature) and image-file decoding (PNG of
//! any bit depth or colour type, converted to 8-bit gray; binary or ASCII PGM).

use std::path::{Path, PathBuf};

use helinav_core::{Frame, FrameContent, ImageFrame, Plant};
use image::GrayImage;

use crate::error::VisionError;

/// Largest accepted image side, px.
pub const MAX_SIDE_PX: u32 = 16384;

/// A stream of camera frames.
pub trait FrameSource {
    /// The next frame; `Ok(None)` at the end of the stream.
    fn next_frame(&mut self) -> Result<Option<Frame>, VisionError>;
}

/// Frames from a plant (the digital twin or a hardware driver), one per call.
#[derive(Debug)]
pub struct PlantFrames<P: Plant> {
    /// The plant.
    pub plant: P,
}

impl<P: Plant> FrameSource for PlantFrames<P> {
    fn next_frame(&mut self) -> Result<Option<Frame>, VisionError> {
        match self.plant.next_frame() {
            Ok(f) => Ok(Some(f)),
            Err(helinav_core::PlantError::Stopped(_)) => Ok(None),
            Err(e) => Err(VisionError::Corrupt(e.to_string())),
        }
    }
}

/// Frames read from image files, in order, time-stamped at `fps`.
#[derive(Debug, Clone)]
pub struct ImageFiles {
    paths: Vec<PathBuf>,
    next: usize,
    fps: f64,
    lossy: bool,
}

impl ImageFiles {
    /// A source over `paths` at `fps` frames per second (> 0). With `lossy`, a file that
    /// cannot be read becomes a [`FrameContent::Lost`] frame instead of an error.
    pub fn new(paths: Vec<PathBuf>, fps: f64, lossy: bool) -> Result<Self, VisionError> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(VisionError::InvalidParam {
                key: "fps",
                reason: format!("must be a finite number > 0, got {fps}"),
            });
        }
        Ok(ImageFiles {
            paths,
            next: 0,
            fps,
            lossy,
        })
    }

    /// Every `.png` and `.pgm` file of a directory, sorted by name.
    pub fn from_dir(dir: &Path, fps: f64, lossy: bool) -> Result<Self, VisionError> {
        let err = |e: std::io::Error| VisionError::Image {
            path: dir.to_path_buf(),
            reason: e.to_string(),
        };
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(err)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("pgm"))
            })
            .collect();
        paths.sort();
        ImageFiles::new(paths, fps, lossy)
    }
}

impl FrameSource for ImageFiles {
    fn next_frame(&mut self) -> Result<Option<Frame>, VisionError> {
        let Some(path) = self.paths.get(self.next) else {
            return Ok(None);
        };
        let index = self.next as u64;
        self.next += 1;
        let t_s = index as f64 / self.fps;
        let content = match load_image(path) {
            Ok(img) => FrameContent::Image(ImageFrame::full(img)),
            Err(_) if self.lossy => FrameContent::Lost,
            Err(e) => return Err(e),
        };
        Ok(Some(Frame {
            index,
            t_s,
            content,
        }))
    }
}

/// Reads a PNG or PGM file as 8-bit gray; the error names the file.
pub fn load_image(path: &Path) -> Result<GrayImage, VisionError> {
    let bytes = helinav_core::regular_file::read_regular(path).map_err(|e| VisionError::Image {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    decode_image(&bytes).map_err(|e| match e {
        VisionError::Decode(reason) => VisionError::Image {
            path: path.to_path_buf(),
            reason,
        },
        other => other,
    })
}

/// Decodes PNG or PGM bytes (recognised by their signature) to 8-bit gray, through
/// `helinav_core::gray_image` (the `image` crate's decoders): a declared size beyond
/// [`MAX_SIDE_PX`] a side is refused before any pixel is decoded.
pub fn decode_image(bytes: &[u8]) -> Result<GrayImage, VisionError> {
    let limits = helinav_core::gray_image::GrayLimits {
        max_side_px: MAX_SIDE_PX,
        max_pixels: MAX_SIDE_PX as u64 * MAX_SIDE_PX as u64,
    };
    helinav_core::gray_image::decode_gray8(bytes, limits).map_err(VisionError::Decode)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pgm_binary_ascii_and_16_bit() {
        let mut b = b"P5\n# comment\n3 2\n255\n".to_vec();
        b.extend_from_slice(&[0, 128, 255, 10, 20, 30]);
        let img = decode_image(&b).unwrap();
        assert_eq!(img.dimensions(), (3, 2));
        assert_eq!(img.as_raw(), &vec![0, 128, 255, 10, 20, 30]);
        let img = decode_image(b"P2 2 1 4\n0 4").unwrap();
        assert_eq!(img.as_raw(), &vec![0, 255]);
        let mut b = b"P5 1 1 65535\n".to_vec();
        b.extend_from_slice(&[0x80, 0x00]);
        assert_eq!(decode_image(&b).unwrap().as_raw(), &vec![128]);
        assert!(decode_image(b"P5 3 2 255\n\x00").is_err());
        assert!(decode_image(b"P2 2 1 255\n0 256").is_err());
        assert!(decode_image(b"P5 20000 10 255\n").is_err());
        assert!(decode_image(b"GIF89a").is_err());
    }

    #[test]
    fn png_round_trip_and_error_names_the_file() {
        let img = GrayImage::from_fn(5, 4, |x, y| image::Luma([(x * 40 + y) as u8]));
        let mut buf = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut buf), image::ImageFormat::Png)
            .unwrap();
        assert_eq!(decode_image(&buf).unwrap(), img);
        let e = load_image(Path::new("/nonexistent/frame.png")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/frame.png"), "{e}");
    }
}
