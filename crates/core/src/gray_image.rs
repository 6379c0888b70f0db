//! Grayscale image files: PNG (any bit depth or colour type) and PGM (`P2` ASCII or `P5`
//! binary, maxval up to 65535), recognised by their signature and decoded to 8-bit gray by the
//! `image` crate's PNG and PNM decoders. The size a header declares is checked against the
//! caller's limits before any pixel buffer is allocated, so a few hundred bytes that declare a
//! huge image (a decompression bomb) are refused, never allocated.
//!
//! Samples are scaled to 0..=255 from the file's maxval (PGM) or bit depth (PNG). A PGM sample
//! above its maxval saturates to 255 (the `image` crate's behaviour).

use image::{GrayImage, ImageDecoder, ImageFormat, Limits};
use std::io::Cursor;

/// What an image file may declare before it is refused (checked before allocating).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GrayLimits {
    /// Largest accepted side (width or height), px.
    pub max_side_px: u32,
    /// Largest accepted pixel count (width × height).
    pub max_pixels: u64,
}

impl Default for GrayLimits {
    /// 16384 px a side and 2³¹ pixels, the largest map or frame helinav reads.
    fn default() -> Self {
        GrayLimits {
            max_side_px: 16384,
            max_pixels: 1 << 31,
        }
    }
}

/// The image formats [`decode_gray8`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GrayFormat {
    /// PNG.
    Png,
    /// Netpbm PGM (`P2` or `P5`).
    Pgm,
}

/// The format of `bytes` from its signature, or `None` when it is neither PNG nor PGM.
pub fn sniff_gray_format(bytes: &[u8]) -> Option<GrayFormat> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        Some(GrayFormat::Png)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        Some(GrayFormat::Pgm)
    } else {
        None
    }
}

/// Decodes PNG or PGM bytes to an 8-bit gray image. The error says what is wrong (unknown
/// signature, a declared size beyond `limits`, truncated or malformed data) without a file
/// name: callers add it.
pub fn decode_gray8(bytes: &[u8], limits: GrayLimits) -> Result<GrayImage, String> {
    let format = sniff_gray_format(bytes)
        .ok_or_else(|| "not a PNG or PGM (P2/P5) image (unknown signature)".to_string())?;
    let (name, image_format) = match format {
        GrayFormat::Png => ("PNG", ImageFormat::Png),
        GrayFormat::Pgm => ("PGM", ImageFormat::Pnm),
    };
    let fail = |e: image::ImageError| format!("invalid {name}: {e}");
    let reader = image::ImageReader::with_format(Cursor::new(bytes), image_format);
    let decoder = reader.into_decoder().map_err(fail)?;
    let (w, h) = decoder.dimensions();
    if w == 0 || h == 0 {
        return Err(format!(
            "invalid {name}: size {w} × {h} (each side must be ≥ 1)"
        ));
    }
    let n = w as u64 * h as u64;
    if w > limits.max_side_px || h > limits.max_side_px {
        return Err(format!(
            "{name} of {w} × {h} px is too large: a side exceeds the limit of {} px",
            limits.max_side_px
        ));
    }
    if n > limits.max_pixels {
        return Err(format!(
            "{name} of {w} × {h} = {n} px is too large: exceeds the limit of {} pixels",
            limits.max_pixels
        ));
    }
    if format == GrayFormat::Pgm {
        pgm_holds_its_pixels(bytes, n)?;
    }
    let mut decoder = decoder;
    let mut l = Limits::default();
    l.max_image_width = Some(limits.max_side_px);
    l.max_image_height = Some(limits.max_side_px);
    // Room for the decoded image at its own depth (up to 16-bit RGBA) and the 8-bit copy.
    l.max_alloc = Some(
        (decoder.total_bytes())
            .saturating_add(w as u64 * h as u64)
            .saturating_add(1 << 20),
    );
    decoder.set_limits(l).map_err(fail)?;
    let img = image::DynamicImage::from_decoder(decoder).map_err(fail)?;
    Ok(img.into_luma8())
}

/// Refuses a PGM whose header declares more pixels than the file can hold (each sample takes
/// at least one byte in P5, two in 16-bit P5, and a digit and a separator in P2), before its
/// pixel buffer is allocated.
fn pgm_holds_its_pixels(bytes: &[u8], n: u64) -> Result<(), String> {
    let mut cursor = Cursor::new(bytes);
    let decoder = image::codecs::pnm::PnmDecoder::new(&mut cursor)
        .map_err(|e| format!("invalid PGM: {e}"))?;
    let header = decoder.header();
    let ascii = header.subtype().sample_encoding() == image::codecs::pnm::SampleEncoding::Ascii;
    let bytes_per_sample: u64 = if header.maximal_sample() > 255 { 2 } else { 1 };
    drop(decoder);
    let data = bytes.len() as u64 - cursor.position().min(bytes.len() as u64);
    let need = if ascii {
        2 * n - 1
    } else {
        bytes_per_sample * n
    };
    if data < need {
        return Err(format!(
            "invalid PGM: {n} pixels declared, but only {data} bytes of pixel data follow \
             (need at least {need})"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pgm_binary_ascii_16_bit_and_scaled_maxval() {
        let mut b = b"P5\n# comment\n3 2\n255\n".to_vec();
        b.extend_from_slice(&[0, 128, 255, 10, 20, 30]);
        let img = decode_gray8(&b, GrayLimits::default()).unwrap();
        assert_eq!(img.dimensions(), (3, 2));
        assert_eq!(img.as_raw(), &vec![0, 128, 255, 10, 20, 30]);
        let ascii = decode_gray8(
            b"P2\n3 2\n255\n0 128 255\n10 20 30\n",
            GrayLimits::default(),
        );
        assert_eq!(ascii.unwrap(), img);
        // maxval 4: 0 and 4 are black and white.
        let img = decode_gray8(b"P2 2 1 4\n0 4", GrayLimits::default()).unwrap();
        assert_eq!(img.as_raw(), &vec![0, 255]);
        // 16-bit big-endian: half scale is mid-gray.
        let mut b = b"P5 1 1 65535\n".to_vec();
        b.extend_from_slice(&[0x80, 0x00]);
        assert_eq!(
            decode_gray8(&b, GrayLimits::default()).unwrap().as_raw(),
            &vec![128]
        );
    }

    #[test]
    fn png_round_trip() {
        let img = GrayImage::from_fn(5, 4, |x, y| image::Luma([(x * 40 + y) as u8]));
        let mut buf = Vec::new();
        img.write_to(&mut Cursor::new(&mut buf), ImageFormat::Png)
            .unwrap();
        assert_eq!(decode_gray8(&buf, GrayLimits::default()).unwrap(), img);
    }

    #[test]
    fn malformed_truncated_and_oversized_images_are_refused() {
        let l = GrayLimits::default();
        for (bytes, want) in [
            (&b"GIF89a"[..], "unknown signature"),
            (b"P5 3 2 255\n\x00", "PGM"),
            (b"P2 2 1 255\n0 300", "PGM"),
            (b"P2 0 1 255\n", "PGM"),
            (b"P2 1 1 70000\n0", "PGM"),
            (b"\x89PNG\r\n\x1a\nbroken", "PNG"),
        ] {
            let e = decode_gray8(bytes, l).unwrap_err();
            assert!(e.contains(want), "{e}");
        }
        // A PGM header declaring 100000 × 100000 px: refused before allocating.
        let e = decode_gray8(b"P5 100000 100000 255\n\x00", l).unwrap_err();
        assert!(e.contains("too large"), "{e}");
        let small = GrayLimits {
            max_side_px: 100,
            max_pixels: 50,
        };
        let e = decode_gray8(b"P2 10 10 255\n", small).unwrap_err();
        assert!(e.contains("exceeds the limit of 50 pixels"), "{e}");
        // A header declaring more than the file holds.
        let e = decode_gray8(b"P2 4000 4000 255\n0 0 0\n", l).unwrap_err();
        assert!(e.contains("only"), "{e}");
        let e = decode_gray8(b"P5 40 30 255\n\x00\x00\x00", l).unwrap_err();
        assert!(e.contains("only 3 bytes"), "{e}");
    }

    #[test]
    fn a_png_header_declaring_a_huge_image_is_refused_before_decoding() {
        // A valid 1×1 PNG whose IHDR is rewritten to 60000 × 60000 (CRC fixed up).
        let img = GrayImage::from_pixel(1, 1, image::Luma([7]));
        let mut buf = Vec::new();
        img.write_to(&mut Cursor::new(&mut buf), ImageFormat::Png)
            .unwrap();
        // IHDR data starts at byte 16: width, height (big-endian u32).
        buf[16..20].copy_from_slice(&60000u32.to_be_bytes());
        buf[20..24].copy_from_slice(&60000u32.to_be_bytes());
        let crc = crc32fast::hash(&buf[12..29]);
        buf[29..33].copy_from_slice(&crc.to_be_bytes());
        let e = decode_gray8(&buf, GrayLimits::default()).unwrap_err();
        assert!(e.contains("too large"), "{e}");
    }
}
