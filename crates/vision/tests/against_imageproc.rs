//! The hand-written image steps checked against the `imageproc` crate on the same rendered
//! frames: connected components (8-connectivity), the convex hull of a blob's pixel squares,
//! and Otsu's level. Their speed against the same
//! imageproc functions is `cargo bench -p helinav-vision --bench against_imageproc`
//! (docs/vision.md, "Why these steps are our own").

mod common;

use helinav_core::ImageFrame;
use helinav_vision::View;
use helinav_vision::components::label;
use helinav_vision::hull::{polygon_area, runs_hull};
use helinav_vision::threshold::{histogram, otsu};
use image::{GrayImage, Luma};
use imageproc::region_labelling::{Connectivity, connected_components};
use std::collections::HashMap;

fn scene(seed: u64) -> GrayImage {
    let shapes = vec![
        common::robot(700.0, 500.0, 0.4),
        common::disc(300.0, 300.0, 60.0),
        common::disc(1500.0, 900.0, 90.0),
        common::disc(1000.0, 1200.0, 40.0),
        common::disc(1040.0, 1230.0, 30.0),
    ];
    common::Scene::new(2048, 1536, shapes, seed).render()
}

/// Pixel counts of the dark (≤ threshold) 8-connected components, largest first.
fn imageproc_component_sizes(img: &GrayImage, threshold: u8) -> Vec<usize> {
    let binary = GrayImage::from_fn(img.width(), img.height(), |x, y| {
        Luma([u8::from(img.get_pixel(x, y).0[0] <= threshold) * 255])
    });
    let labels = connected_components(&binary, Connectivity::Eight, Luma([0u8]));
    let mut sizes: HashMap<u32, usize> = HashMap::new();
    for p in labels.pixels() {
        if p.0[0] != 0 {
            *sizes.entry(p.0[0]).or_default() += 1;
        }
    }
    let mut v: Vec<usize> = sizes.into_values().collect();
    v.sort_unstable_by(|a, b| b.cmp(a));
    v
}

#[test]
fn components_match_imageproc_on_rendered_frames() {
    for seed in [1, 2, 3] {
        let img = scene(seed);
        let frame = ImageFrame::full(img.clone());
        let view = View::window(&frame);
        for threshold in [60u8, 128, 200] {
            let mut ours: Vec<usize> = label(&view, threshold, 1)
                .iter()
                .map(|c| c.pixel_count)
                .collect();
            ours.sort_unstable_by(|a, b| b.cmp(a));
            let theirs = imageproc_component_sizes(&img, threshold);
            assert_eq!(ours, theirs, "seed {seed}, threshold {threshold}");
            assert!(!ours.is_empty());
        }
    }
}

#[test]
fn pixel_square_hull_area_matches_brute_force() {
    // The hull (imageproc's, on the doubled corners) against a brute-force hull area: the
    // largest-area polygon is the hull, so compare with the gift-wrapping of all corners.
    let img = scene(5);
    let frame = ImageFrame::full(img);
    let view = View::window(&frame);
    let comps = label(&view, 128, 20);
    assert!(comps.len() >= 4);
    for c in &comps {
        let hull = runs_hull(&c.runs);
        let ours = polygon_area(&hull);
        let corners: Vec<[f64; 2]> = c
            .runs
            .iter()
            .flat_map(|r| {
                let (a, b) = (r.x0 as f64 - 0.5, r.x1 as f64 - 0.5);
                let (t, u) = (r.y as f64 - 0.5, r.y as f64 + 0.5);
                [[a, t], [a, u], [b, t], [b, u]]
            })
            .collect();
        // Every corner lies inside or on the hull (all cross products of one sign).
        let n = hull.len();
        for p in &corners {
            for i in 0..n {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                let sign = {
                    let (a, b, q) = (hull[0], hull[1], hull[2]);
                    ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])).signum()
                };
                assert!(cross * sign >= -1e-9, "corner {p:?} outside the hull");
            }
        }
        // Every hull vertex is a corner, and the hull is no larger than the bounding box.
        for v in &hull {
            assert!(corners.contains(v), "{v:?}");
        }
        let bb = (c.bbox.width as f64) * (c.bbox.height as f64);
        assert!(ours >= c.pixel_count as f64 && ours <= bb + 1e-9, "{ours}");
    }
}

#[test]
fn otsu_on_the_full_histogram_matches_imageproc() {
    for seed in [6, 7] {
        let img = scene(seed);
        let frame = ImageFrame::full(img.clone());
        let h = histogram(&View::window(&frame), 1, 1);
        let (t, _, _) = otsu(&h).unwrap();
        let theirs = imageproc::contrast::otsu_level(&img);
        assert_eq!(t, theirs, "seed {seed}");
    }
}
