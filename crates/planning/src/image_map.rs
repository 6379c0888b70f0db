//! Grayscale image maps (docs/design.md §3.1): PNG (any colour type; converted to 8-bit luma) and
//! PGM (`P2` ASCII or `P5` binary, maxval up to 65535, scaled to 8 bits), decoded by
//! `helinav_core::gray_image` (the `image` crate). A pixel darker than the
//! threshold (`value < threshold`) is an obstacle; each pixel becomes one cell of `cell_um` µm,
//! and the image's top pixel row is the grid's row 0 (the world's top edge).

use crate::error::GridError;
use crate::grid::OccupancyGrid;
use helinav_core::gray_image::GrayLimits;
use std::path::Path;

/// Largest map a file may declare, cells (`.map` header, PNG/PGM header): 2²⁶ = 67 108 864,
/// e.g. 8192 × 8192 (docs/design.md §6). Checked before anything of that size is allocated.
pub const MAX_MAP_CELLS: u64 = 1 << 26;

/// The largest image map accepted: [`MAX_MAP_CELLS`] pixels (any side up to 2²⁰ px), checked
/// against the header before any pixel is decoded.
pub const MAP_LIMITS: GrayLimits = GrayLimits {
    max_side_px: 1 << 20,
    max_pixels: MAX_MAP_CELLS,
};

/// Errors (the message) when a declared `width × height` exceeds [`MAX_MAP_CELLS`] or is empty.
pub fn check_map_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!(
            "map of {width} × {height} cells is empty (width and height must be ≥ 1)"
        ));
    }
    let n = width as u64 * height as u64;
    if n > MAX_MAP_CELLS {
        return Err(format!(
            "map of {width} × {height} = {n} cells exceeds the limit of {MAX_MAP_CELLS} cells"
        ));
    }
    Ok(())
}

/// Reads a PNG or PGM image (chosen by content, not by file name) into a grid: pixels with
/// value `< threshold` are blocked. `cell_um` is the side of one pixel, µm.
pub fn read_image_map(
    path: impl AsRef<Path>,
    threshold: u8,
    cell_um: f64,
) -> Result<OccupancyGrid, GridError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = helinav_core::regular_file::read_regular(path).map_err(|source| GridError::Io {
        file: file.clone(),
        source,
    })?;
    decode_image_map(&bytes, threshold, cell_um, &file)
}

/// Decodes PNG or PGM bytes into a grid (see [`read_image_map`]); `file` names the source in
/// errors.
pub fn decode_image_map(
    bytes: &[u8],
    threshold: u8,
    cell_um: f64,
    file: &str,
) -> Result<OccupancyGrid, GridError> {
    let img = helinav_core::gray_image::decode_gray8(bytes, MAP_LIMITS).map_err(|msg| {
        GridError::Image {
            file: file.to_string(),
            msg,
        }
    })?;
    let mut grid = OccupancyGrid::new(img.width(), img.height(), cell_um).map_err(|e| match e {
        GridError::BadArgument(m) => GridError::Image {
            file: file.to_string(),
            msg: m,
        },
        e => e,
    })?;
    for r in 0..img.height() {
        for c in 0..img.width() {
            if img.get_pixel(c, r).0[0] < threshold {
                grid.set_blocked(c, r, true);
            }
        }
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pgm_ascii_and_binary_agree() {
        let ascii = b"P2\n# comment\n3 2\n255\n0 255 10\n200 127 128\n";
        let g = decode_image_map(ascii, 128, 5.0, "a.pgm").unwrap();
        let blocked: Vec<_> = g.blocked_cells().collect();
        assert_eq!(blocked, vec![(0, 0), (2, 0), (1, 1)]);
        let mut bin = b"P5 3 2 255\n".to_vec();
        bin.extend_from_slice(&[0, 255, 10, 200, 127, 128]);
        let g2 = decode_image_map(&bin, 128, 5.0, "b.pgm").unwrap();
        assert_eq!(g, g2);
        assert_eq!(g.cell_um, 5.0);
    }

    #[test]
    fn png_dark_pixels_are_obstacles() {
        let mut img = image::GrayImage::from_pixel(4, 3, image::Luma([255]));
        img.put_pixel(1, 0, image::Luma([0]));
        img.put_pixel(3, 2, image::Luma([50]));
        let mut buf = std::io::Cursor::new(Vec::new());
        img.write_to(&mut buf, image::ImageFormat::Png).unwrap();
        let g = decode_image_map(buf.get_ref(), 128, 1.0, "m.png").unwrap();
        assert_eq!(g.blocked_cells().collect::<Vec<_>>(), vec![(1, 0), (3, 2)]);
    }

    #[test]
    fn bad_images_are_errors() {
        assert!(decode_image_map(b"GIF89a", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"P5 3 2 255\n\x00\x01", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"P2 2 1 255\n0 300", 128, 1.0, "x").is_err());
        let e = decode_image_map(b"P5 90000 90000 255\n", 128, 1.0, "big.pgm").unwrap_err();
        assert!(
            e.to_string().contains("big.pgm") && e.to_string().contains("too large"),
            "{e}"
        );
        assert!(decode_image_map(b"P2 0 1 255\n", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"\x89PNG\r\n\x1a\nbroken", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"P2 1 1 255\n0", 128, -1.0, "x").is_err());
    }
}
