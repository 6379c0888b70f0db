//! Cross-check against OpenCV: `tools/opencv_moments.py` ran `cv2.moments` on the committed
//! frames of `tests/fixtures` (binary masks of 8-connected components and the intensity-
//! weighted images of helinav's weighting rule) and wrote `opencv_moments.json`. With the same
//! levels, helinav-vision must find the same blobs, with centroids within 0.05 px and axes
//! within 1 mrad.

use std::path::Path;

use helinav_core::ImageFrame;
use helinav_vision::{Levels, VisionParams, detect, load_image};
use serde_json::Value;

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures"))
}

fn axis_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

#[test]
fn moments_match_opencv() {
    let text = std::fs::read_to_string(fixtures().join("opencv_moments.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let p = VisionParams::default();
    assert_eq!(
        doc["min_area_px"].as_u64().unwrap() as usize,
        p.min_blob_area_px
    );
    assert_eq!(doc["ring_px"].as_u64().unwrap() as u32, p.ring_px);
    let frames = doc["frames"].as_array().unwrap();
    assert!(frames.len() >= 3);
    let mut compared = 0;
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for f in frames {
        let file = f["file"].as_str().unwrap();
        let img = load_image(&fixtures().join(file)).unwrap();
        let levels = Levels {
            threshold: Some(f["threshold"].as_u64().unwrap() as u8),
            background: f["background"].as_f64().unwrap(),
            foreground: f["foreground"].as_f64().unwrap(),
            noise_sigma: 0.0,
            dark_fraction: 0.0,
        };
        let d = detect(&ImageFrame::full(img), None, Some(levels), &p).unwrap();
        let cv_blobs = f["blobs"].as_array().unwrap();
        assert_eq!(d.blobs.len(), cv_blobs.len(), "{file}: blob count");
        for cb in cv_blobs {
            let g = |k: &str| cb[k].as_f64().unwrap();
            let b = d
                .blobs
                .iter()
                .min_by(|a, b| {
                    let da = (a.u - g("weighted_u")).hypot(a.v - g("weighted_v"));
                    let db = (b.u - g("weighted_u")).hypot(b.v - g("weighted_v"));
                    da.total_cmp(&db)
                })
                .unwrap();
            assert_eq!(
                b.pixel_count as u64,
                cb["pixel_count"].as_u64().unwrap(),
                "{file}"
            );
            let (bu, bv) = b.binary_moments.centroid().unwrap();
            let e_bin = (bu - g("binary_u")).hypot(bv - g("binary_v"));
            let e_w = (b.u - g("weighted_u")).hypot(b.v - g("weighted_v"));
            let e_ax = axis_diff(b.axis_rad, g("weighted_axis_rad")).max(axis_diff(
                b.binary_moments.axis_angle().unwrap(),
                g("binary_axis_rad"),
            ));
            worst = (worst.0.max(e_bin), worst.1.max(e_w), worst.2.max(e_ax));
            compared += 1;
        }
    }
    eprintln!(
        "{compared} blobs: worst binary centroid {:.2e} px, weighted {:.2e} px, axis {:.2e} rad",
        worst.0, worst.1, worst.2
    );
    assert!(compared >= 5, "compared {compared} blobs");
    assert!(worst.0 <= 0.05, "binary centroid differs by {} px", worst.0);
    assert!(
        worst.1 <= 0.05,
        "weighted centroid differs by {} px",
        worst.1
    );
    assert!(worst.2 <= 1e-3, "axis differs by {} rad", worst.2);
}
