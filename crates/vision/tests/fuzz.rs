//! No input makes the vision stage panic: arbitrary bytes as an image file, truncated or
//! mangled PNG/PGM files, arbitrary pixel contents through `locate` and the tracker.

use helinav_core::{Frame, FrameContent, ImageFrame};
use helinav_vision::{Tracker, VisionParams, decode_image, locate};
use image::GrayImage;
use proptest::prelude::*;

fn png_of(img: &GrayImage) -> Vec<u8> {
    let mut buf = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut buf), image::ImageFormat::Png)
        .unwrap();
    buf
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let _ = decode_image(&bytes);
    }

    #[test]
    fn headers_with_garbage_never_panic(
        kind in 0usize..3,
        tail in proptest::collection::vec(any::<u8>(), 0..512),
    ) {
        let mut b: Vec<u8> = match kind {
            0 => b"\x89PNG\r\n\x1a\n".to_vec(),
            1 => b"P5 ".to_vec(),
            _ => b"P2\n".to_vec(),
        };
        b.extend_from_slice(&tail);
        let _ = decode_image(&b);
    }

    #[test]
    fn mangled_png_never_panics(pos in 0usize..400, val in any::<u8>(), cut in 0usize..400) {
        let img = GrayImage::from_fn(40, 30, |x, y| image::Luma([(x * 5 + y * 3) as u8]));
        let mut b = png_of(&img);
        let n = b.len();
        b[pos % n] = val;
        b.truncate(n - cut.min(n));
        if let Ok(img) = decode_image(&b) {
            let _ = locate(&ImageFrame::full(img), &VisionParams::default());
        }
    }

    #[test]
    fn arbitrary_pixels_never_panic(
        w in 1u32..64,
        h in 1u32..64,
        seed in proptest::collection::vec(any::<u8>(), 1..64),
    ) {
        let img = GrayImage::from_fn(w, h, |x, y| {
            let i = (x * 31 + y * 17) as usize;
            image::Luma([seed[i % seed.len()]])
        });
        let frame = ImageFrame::full(img);
        // A tiny pixel size so that the robot could be small enough to appear in a tiny frame.
        let p = VisionParams { pixel_um: 8.0, ..VisionParams::default() };
        let _ = locate(&frame, &p);
        let mut tr = Tracker::new(p).unwrap();
        for k in 0..3u64 {
            let f = Frame { index: k, t_s: k as f64 / 30.0, content: FrameContent::Image(frame.clone()) };
            let _ = tr.update(&f);
        }
    }
}

#[test]
fn huge_declared_sizes_are_rejected_without_allocating() {
    assert!(decode_image(b"P5 100000 100000 255\n").is_err());
    assert!(decode_image(b"P5 16384 16384 255\n\x00\x00").is_err());
}
