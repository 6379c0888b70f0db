//! Grayscale image maps (docs/design.md §3.1): PNG (any colour type; converted to 8-bit luma) and
//! PGM (`P2` ASCII or `P5` binary, maxval up to 65535, scaled to 8 bits). A pixel darker than the
//! threshold (`value < threshold`) is an obstacle; each pixel becomes one cell of `cell_um` µm,
//! and the image's top pixel row is the grid's row 0 (the world's top edge).

use crate::error::GridError;
use crate::grid::OccupancyGrid;
use std::path::Path;

/// An 8-bit grayscale raster, row-major from the top-left pixel.
struct Gray {
    width: u32,
    height: u32,
    pixels: Vec<u8>,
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
    let bytes = std::fs::read(path).map_err(|source| GridError::Io {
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
    let img = if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        decode_png(bytes, file)?
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        decode_pgm(bytes, file)?
    } else {
        return Err(GridError::Image {
            file: file.to_string(),
            msg: "not a PNG or PGM (P2/P5) image".into(),
        });
    };
    let mut grid = OccupancyGrid::new(img.width, img.height, cell_um).map_err(|e| match e {
        GridError::BadArgument(m) => GridError::Image {
            file: file.to_string(),
            msg: m,
        },
        e => e,
    })?;
    for r in 0..img.height {
        for c in 0..img.width {
            if img.pixels[(r * img.width + c) as usize] < threshold {
                grid.set_blocked(c, r, true);
            }
        }
    }
    Ok(grid)
}

fn decode_png(bytes: &[u8], file: &str) -> Result<Gray, GridError> {
    let err = |msg: String| GridError::Image {
        file: file.to_string(),
        msg,
    };
    let reader =
        || image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Png);
    // The header's dimensions first (no pixel data is decoded): a decompression bomb declares
    // anything there.
    let (w, h) = reader()
        .into_dimensions()
        .map_err(|e| err(format!("cannot decode PNG: {e}")))?;
    check_map_size(w, h).map_err(err)?;
    // Then the decode, with the allocation bounded by what those dimensions need (at most 8
    // bytes per pixel: 16-bit RGBA) plus the decoder's working memory.
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    limits.max_alloc = Some(8 * w as u64 * h as u64 + (64 << 20));
    let mut r = reader();
    r.limits(limits);
    let img = r
        .decode()
        .map_err(|e| err(format!("cannot decode PNG: {e}")))?;
    let g = img.to_luma8();
    Ok(Gray {
        width: g.width(),
        height: g.height(),
        pixels: g.into_raw(),
    })
}

/// Largest map a file may declare, cells (`.map` header, PNG/PGM header): 2²⁶ = 67 108 864,
/// e.g. 8192 × 8192 (docs/design.md §6). Checked before anything of that size is allocated.
pub const MAX_MAP_CELLS: u64 = 1 << 26;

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

fn decode_pgm(bytes: &[u8], file: &str) -> Result<Gray, GridError> {
    let err = |msg: String| GridError::Image {
        file: file.to_string(),
        msg: format!("PGM: {msg}"),
    };
    let binary = bytes[1] == b'5';
    let mut pos = 2;
    let next_token = |pos: &mut usize| -> Option<String> {
        loop {
            while *pos < bytes.len() && bytes[*pos].is_ascii_whitespace() {
                *pos += 1;
            }
            if *pos < bytes.len() && bytes[*pos] == b'#' {
                while *pos < bytes.len() && bytes[*pos] != b'\n' {
                    *pos += 1;
                }
                continue;
            }
            break;
        }
        let start = *pos;
        while *pos < bytes.len() && !bytes[*pos].is_ascii_whitespace() && bytes[*pos] != b'#' {
            *pos += 1;
        }
        (start < *pos).then(|| String::from_utf8_lossy(&bytes[start..*pos]).into_owned())
    };
    let mut header = [0u32; 3];
    for (i, name) in ["width", "height", "maxval"].iter().enumerate() {
        let t = next_token(&mut pos).ok_or_else(|| err(format!("missing {name}")))?;
        header[i] = t
            .parse()
            .map_err(|_| err(format!("{name} must be a positive integer, got `{t}`")))?;
        if header[i] == 0 {
            return Err(err(format!("{name} must be ≥ 1")));
        }
    }
    let [width, height, maxval] = header;
    if maxval > 65535 {
        return Err(err(format!("maxval {maxval} exceeds 65535")));
    }
    check_map_size(width, height).map_err(err)?;
    let n = width as usize * height as usize;
    // Each sample takes at least one byte (binary) or two (ASCII: a digit and a separator):
    // a header declaring more than the file holds is refused before allocating.
    let min_bytes = if binary { n } else { 2 * n - 1 };
    if bytes.len().saturating_sub(pos) < min_bytes {
        return Err(err(format!(
            "{width} × {height} pixels declared, but only {} bytes of pixel data follow",
            bytes.len().saturating_sub(pos)
        )));
    }
    let scale =
        |v: u32| -> u8 { ((v.min(maxval) as u64 * 255 + maxval as u64 / 2) / maxval as u64) as u8 };
    let mut pixels = Vec::with_capacity(n);
    if binary {
        // Exactly one whitespace byte after maxval.
        pos += 1;
        let bps = if maxval < 256 { 1 } else { 2 };
        let need = n * bps;
        if bytes.len() < pos + need {
            return Err(err(format!(
                "pixel data truncated: {} bytes, need {need}",
                bytes.len().saturating_sub(pos)
            )));
        }
        let data = &bytes[pos..pos + need];
        for i in 0..n {
            let v = if bps == 1 {
                data[i] as u32
            } else {
                ((data[2 * i] as u32) << 8) | data[2 * i + 1] as u32
            };
            pixels.push(scale(v));
        }
    } else {
        for i in 0..n {
            let t = next_token(&mut pos)
                .ok_or_else(|| err(format!("pixel data ends after {i} of {n} samples")))?;
            let v: u32 = t
                .parse()
                .map_err(|_| err(format!("sample {i} is not a number: `{t}`")))?;
            if v > maxval {
                return Err(err(format!("sample {i} = {v} exceeds maxval {maxval}")));
            }
            pixels.push(scale(v));
        }
    }
    Ok(Gray {
        width,
        height,
        pixels,
    })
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
        assert!(decode_image_map(b"P2 0 1 255\n", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"\x89PNG\r\n\x1a\nbroken", 128, 1.0, "x").is_err());
        assert!(decode_image_map(b"P2 1 1 255\n0", 128, -1.0, "x").is_err());
    }
}
