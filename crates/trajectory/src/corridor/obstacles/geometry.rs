//! Exact distances between the primitive pieces of geometry: point to box, point to segment,
//! box to shape.

use crate::corridor::safe_box::SafeBox;
use helinav_core::{Shape, Vec2};

/// Distance (µm) from a point to a closed box (0 inside).
pub fn point_box_distance(p: Vec2, b: &SafeBox) -> f64 {
    let dx = (b.x_min - p[0]).max(p[0] - b.x_max).max(0.0);
    let dy = (b.y_min - p[1]).max(p[1] - b.y_max).max(0.0);
    dx.hypot(dy)
}

fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    helinav_core::shape::distance_point_segment(p, a, b)
}

/// True when segment a–b meets the closed box (Liang–Barsky clipping).
fn segment_meets_box(a: Vec2, b: Vec2, bx: &SafeBox) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let lims = [(bx.x_min, bx.x_max), (bx.y_min, bx.y_max)];
    for k in 0..2 {
        let (lo, hi) = lims[k];
        if d[k].abs() < 1e-300 {
            if a[k] < lo || a[k] > hi {
                return false;
            }
        } else {
            let (mut ta, mut tb) = ((lo - a[k]) / d[k], (hi - a[k]) / d[k]);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Distance between two boxes, µm (0 when they overlap): a lower bound of the distance from
/// `a` to any shape inside `b`.
pub fn box_box_distance(a: &SafeBox, b: &SafeBox) -> f64 {
    let dx = (b.x_min - a.x_max).max(a.x_min - b.x_max).max(0.0);
    let dy = (b.y_min - a.y_max).max(a.y_min - b.y_max).max(0.0);
    dx.hypot(dy)
}

/// Margin by which a bounding box must clear a threshold before its shape is passed over, µm
/// (against rounding in the exact distance).
pub const BOX_BOUND_MARGIN_UM: f64 = 1e-6;

/// Distance (µm) from a closed box to a shape (0 when they meet).
pub fn box_shape_distance(b: &SafeBox, shape: &Shape) -> f64 {
    match shape {
        Shape::Circle { center, radius } => (point_box_distance(*center, b) - radius).max(0.0),
        Shape::Rect { min, max } => {
            let dx = (min[0] - b.x_max).max(b.x_min - max[0]).max(0.0);
            let dy = (min[1] - b.y_max).max(b.y_min - max[1]).max(0.0);
            dx.hypot(dy)
        }
        Shape::Polygon { vertices } => {
            let corners = [
                [b.x_min, b.y_min],
                [b.x_max, b.y_min],
                [b.x_max, b.y_max],
                [b.x_min, b.y_max],
            ];
            if corners.iter().any(|&c| shape.contains(c)) {
                return 0.0;
            }
            let n = vertices.len();
            let mut d = f64::INFINITY;
            for i in 0..n {
                let (a, e) = (vertices[i], vertices[(i + 1) % n]);
                if segment_meets_box(a, e, b) {
                    return 0.0;
                }
                d = d.min(point_box_distance(a, b));
                for &c in &corners {
                    d = d.min(point_segment_distance(c, a, e));
                }
            }
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(x_min: f64, y_min: f64, x_max: f64, y_max: f64) -> SafeBox {
        SafeBox {
            x_min,
            y_min,
            x_max,
            y_max,
        }
    }

    #[test]
    fn boxes_in_and_around_a_concave_dock() {
        // A U: arms x ∈ [0, 1] and [5, 6], base y ∈ [0, 1], open towards +y up to y = 5.
        let u = Shape::Polygon {
            vertices: vec![
                [0.0, 0.0],
                [6.0, 0.0],
                [6.0, 5.0],
                [5.0, 5.0],
                [5.0, 1.0],
                [1.0, 1.0],
                [1.0, 5.0],
                [0.0, 5.0],
            ],
        };
        // In the dock (inside the convex hull): the gap to the nearest arm or the base.
        assert!((box_shape_distance(&b(2.0, 2.0, 3.5, 4.0), &u) - 1.0).abs() < 1e-12);
        assert!((box_shape_distance(&b(2.5, 3.0, 3.5, 4.0), &u) - 1.5).abs() < 1e-12);
        // Above the opening: to the arms' tips (the corners (1, 5) and (5, 5)).
        let d = box_shape_distance(&b(2.0, 6.0, 4.0, 7.0), &u);
        assert!((d - 2f64.sqrt()).abs() < 1e-12, "{d}");
        // Spanning the opening, or reaching into an arm or the base: they meet.
        assert_eq!(box_shape_distance(&b(0.5, 4.0, 5.5, 4.5), &u), 0.0);
        assert_eq!(box_shape_distance(&b(2.0, 0.5, 3.0, 2.0), &u), 0.0);
        // Entirely inside an arm.
        assert_eq!(box_shape_distance(&b(0.2, 2.0, 0.8, 3.0), &u), 0.0);
    }

    proptest::proptest! {
        /// The bounding box's distance is a lower bound of the exact distance (what lets the
        /// index pass a far shape over without changing any answer).
        #[test]
        fn the_bounding_box_distance_is_a_lower_bound(
            x in -200.0f64..200.0, y in -200.0f64..200.0, w in 0.0f64..80.0, h in 0.0f64..80.0,
            pts in proptest::collection::vec((-150.0f64..150.0, -150.0f64..150.0), 3..8),
            r in 1.0f64..60.0,
        ) {
            let q = b(x, y, x + w, y + h);
            let poly = Shape::Polygon { vertices: pts.iter().map(|&(a, c)| [a, c]).collect() };
            let circle = Shape::Circle { center: [pts[0].0, pts[0].1], radius: r };
            let rect = Shape::Rect {
                min: [pts[0].0.min(pts[1].0), pts[0].1.min(pts[1].1)],
                max: [pts[0].0.max(pts[1].0) + 1.0, pts[0].1.max(pts[1].1) + 1.0],
            };
            for sh in [poly, circle, rect] {
                let [x0, y0, x1, y1] = sh.bbox();
                let lower = box_box_distance(&q, &b(x0, y0, x1, y1));
                let exact = box_shape_distance(&q, &sh);
                proptest::prop_assert!(lower <= exact + BOX_BOUND_MARGIN_UM, "{lower} > {exact} for {sh:?}");
            }
        }
    }
}
