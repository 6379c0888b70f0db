//! Obstacle shapes in world coordinates (µm), as a scenario file writes them (docs/design.md §4):
//! `{ circle = { center = [x, y], radius = r } }`, `{ rect = { min = [..], max = [..] } }`,
//! `{ polygon = { vertices = [[x, y], ...] } }`.
//!
//! Every shape answers the same three questions: does it contain a point, what is the signed
//! distance from a point to its boundary (negative inside), and what is its bounding box.
//! These are the *true* obstacle geometry used for collision and clearance checks.

use crate::Vec2;
use serde::{Deserialize, Serialize};

/// An obstacle shape in the world frame. Lengths in µm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Shape {
    /// A disc.
    Circle {
        /// Centre, µm.
        center: Vec2,
        /// Radius, µm (> 0).
        radius: f64,
    },
    /// An axis-aligned rectangle.
    Rect {
        /// Lower-left corner, µm.
        min: Vec2,
        /// Upper-right corner, µm.
        max: Vec2,
    },
    /// A simple polygon (either orientation), at least three vertices, µm.
    Polygon {
        /// Vertices in order; the last connects back to the first.
        vertices: Vec<Vec2>,
    },
}

/// Why a shape is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A coordinate or size is NaN or infinite.
    #[error("non-finite number in {0}")]
    NonFinite(&'static str),
    /// A radius is not positive.
    #[error("circle radius must be > 0, got {0}")]
    BadRadius(f64),
    /// `min` is not below-left of `max`.
    #[error("rect needs min < max on both axes, got min {0:?} max {1:?}")]
    BadRect(Vec2, Vec2),
    /// Fewer than three vertices.
    #[error("polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
}

fn finite(p: &Vec2) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Distance from point `p` to the segment `a`–`b`, µm.
pub fn distance_point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    (cx * cx + cy * cy).sqrt()
}

impl Shape {
    /// Checks that every number is finite and every size positive.
    pub fn validate(&self) -> Result<(), ShapeError> {
        match self {
            Shape::Circle { center, radius } => {
                if !finite(center) || !radius.is_finite() {
                    return Err(ShapeError::NonFinite("circle"));
                }
                if *radius <= 0.0 {
                    return Err(ShapeError::BadRadius(*radius));
                }
            }
            Shape::Rect { min, max } => {
                if !finite(min) || !finite(max) {
                    return Err(ShapeError::NonFinite("rect"));
                }
                if min[0] >= max[0] || min[1] >= max[1] {
                    return Err(ShapeError::BadRect(*min, *max));
                }
            }
            Shape::Polygon { vertices } => {
                if vertices.iter().any(|v| !finite(v)) {
                    return Err(ShapeError::NonFinite("polygon"));
                }
                if vertices.len() < 3 {
                    return Err(ShapeError::TooFewVertices(vertices.len()));
                }
            }
        }
        Ok(())
    }

    /// True when `p` lies inside or on the boundary.
    pub fn contains(&self, p: Vec2) -> bool {
        self.signed_distance(p) <= 0.0
    }

    /// Signed distance from `p` to the boundary, µm: negative inside, positive outside.
    pub fn signed_distance(&self, p: Vec2) -> f64 {
        match self {
            Shape::Circle { center, radius } => {
                let (dx, dy) = (p[0] - center[0], p[1] - center[1]);
                (dx * dx + dy * dy).sqrt() - radius
            }
            Shape::Rect { min, max } => {
                // Standard box SDF about the centre.
                let c = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0];
                let h = [(max[0] - min[0]) / 2.0, (max[1] - min[1]) / 2.0];
                let q = [(p[0] - c[0]).abs() - h[0], (p[1] - c[1]).abs() - h[1]];
                let outside = (q[0].max(0.0).powi(2) + q[1].max(0.0).powi(2)).sqrt();
                outside + q[0].max(q[1]).min(0.0)
            }
            Shape::Polygon { vertices } => {
                let n = vertices.len();
                let mut d = f64::INFINITY;
                let mut inside = false;
                for i in 0..n {
                    let a = vertices[i];
                    let b = vertices[(i + 1) % n];
                    d = d.min(distance_point_segment(p, a, b));
                    // Even-odd crossing test.
                    if (a[1] > p[1]) != (b[1] > p[1]) {
                        let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                        if p[0] < x {
                            inside = !inside;
                        }
                    }
                }
                if inside { -d } else { d }
            }
        }
    }

    /// Axis-aligned bounding box `[x_min, y_min, x_max, y_max]`, µm.
    pub fn bbox(&self) -> [f64; 4] {
        match self {
            Shape::Circle { center, radius } => [
                center[0] - radius,
                center[1] - radius,
                center[0] + radius,
                center[1] + radius,
            ],
            Shape::Rect { min, max } => [min[0], min[1], max[0], max[1]],
            Shape::Polygon { vertices } => {
                let mut b = [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ];
                for v in vertices {
                    b[0] = b[0].min(v[0]);
                    b[1] = b[1].min(v[1]);
                    b[2] = b[2].max(v[0]);
                    b[3] = b[3].max(v[1]);
                }
                b
            }
        }
    }

    /// The centre of the bounding box, µm.
    pub fn bbox_centre(&self) -> Vec2 {
        let b = self.bbox();
        [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])]
    }

    /// The circle about [`Shape::bbox_centre`] that encloses the shape: (centre, radius =
    /// half the bounding box's diagonal), µm. The one "radius of a shape" helinav uses (moving
    /// obstacles as discs for the local planner, an obstacle matched to its track).
    pub fn bounding_circle(&self) -> (Vec2, f64) {
        let b = self.bbox();
        (self.bbox_centre(), 0.5 * (b[2] - b[0]).hypot(b[3] - b[1]))
    }

    /// The same shape moved by `d` µm.
    pub fn translated(&self, d: Vec2) -> Shape {
        let mv = |p: &Vec2| [p[0] + d[0], p[1] + d[1]];
        match self {
            Shape::Circle { center, radius } => Shape::Circle {
                center: mv(center),
                radius: *radius,
            },
            Shape::Rect { min, max } => Shape::Rect {
                min: mv(min),
                max: mv(max),
            },
            Shape::Polygon { vertices } => Shape::Polygon {
                vertices: vertices.iter().map(mv).collect(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bounding_circle_encloses_the_shape_and_is_tight_for_a_rect() {
        let shapes = [
            Shape::Circle {
                center: [3.0, -2.0],
                radius: 5.0,
            },
            Shape::Rect {
                min: [0.0, 0.0],
                max: [6.0, 8.0],
            },
            Shape::Polygon {
                vertices: vec![[0.0, 0.0], [10.0, 0.0], [2.0, 4.0]],
            },
        ];
        for sh in &shapes {
            let (c, r) = sh.bounding_circle();
            assert_eq!(c, sh.bbox_centre());
            // Every point of the shape (sampled on its bounding box) lies in the circle.
            let b = sh.bbox();
            for i in 0..=20 {
                for j in 0..=20 {
                    let p = [
                        b[0] + (b[2] - b[0]) * i as f64 / 20.0,
                        b[1] + (b[3] - b[1]) * j as f64 / 20.0,
                    ];
                    if sh.contains(p) {
                        assert!((p[0] - c[0]).hypot(p[1] - c[1]) <= r + 1e-9, "{sh:?} {p:?}");
                    }
                }
            }
        }
        // A 6 × 8 rectangle: centre (3, 4), radius half its diagonal, 5; a circle's radius is
        // √2 times its own (the circle's box).
        assert_eq!(shapes[1].bounding_circle(), ([3.0, 4.0], 5.0));
        assert!((shapes[0].bounding_circle().1 - 5.0 * 2f64.sqrt()).abs() < 1e-12);
    }

    /// An L (a 4 × 1 foot and a 1 × 3 stem) and a U (6 × 5, arms and base 1 thick, the dock
    /// 4 wide and 4 deep), both concave.
    fn l_and_u() -> (Shape, Shape) {
        (
            Shape::Polygon {
                vertices: vec![
                    [0.0, 0.0],
                    [4.0, 0.0],
                    [4.0, 1.0],
                    [1.0, 1.0],
                    [1.0, 3.0],
                    [0.0, 3.0],
                ],
            },
            Shape::Polygon {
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
            },
        )
    }

    #[test]
    fn concave_polygons_have_closed_form_distances_boxes_and_circles() {
        let (l, u) = l_and_u();
        let s2 = 2f64.sqrt();
        // (point, signed distance): inside the arms, in the notch (inside the convex hull but
        // outside the shape), at the reflex corner, beyond a convex corner.
        for (shape, cases) in [
            (
                &l,
                vec![
                    ([0.5, 2.0], -0.5),
                    ([2.0, 0.5], -0.5),
                    ([0.5, 0.5], -0.5),
                    ([2.5, 1.5], 0.5),
                    ([1.5, 1.5], 0.5),
                    ([3.0, 3.0], 2.0),
                    ([2.0, 2.0], 1.0),
                    ([1.0, 1.0], 0.0),
                    ([5.0, 2.0], s2),
                ],
            ),
            (
                &u,
                vec![
                    ([3.0, 3.0], 2.0),
                    ([1.5, 4.0], 0.5),
                    ([3.0, 6.0], 5f64.sqrt()),
                    ([0.5, 3.0], -0.5),
                    ([5.5, 4.5], -0.5),
                    ([3.0, 0.25], -0.25),
                    ([3.0, 1.0], 0.0),
                    ([-1.0, -1.0], s2),
                ],
            ),
        ] {
            for (p, want) in cases {
                let d = shape.signed_distance(p);
                assert!(
                    (d - want).abs() < 1e-12,
                    "{shape:?} at {p:?}: {d}, want {want}"
                );
                assert_eq!(shape.contains(p), want <= 0.0, "{p:?}");
            }
        }
        // The vertex order does not matter.
        let Shape::Polygon { vertices } = &u else {
            unreachable!()
        };
        let rev = Shape::Polygon {
            vertices: vertices.iter().rev().copied().collect(),
        };
        for p in [[3.0, 3.0], [0.5, 3.0], [3.0, 6.0]] {
            assert!((rev.signed_distance(p) - u.signed_distance(p)).abs() < 1e-12);
        }
        assert_eq!(l.bbox(), [0.0, 0.0, 4.0, 3.0]);
        assert_eq!(l.bounding_circle(), ([2.0, 1.5], 2.5));
        assert_eq!(u.bbox(), [0.0, 0.0, 6.0, 5.0]);
        assert_eq!(u.bounding_circle(), ([3.0, 2.5], 0.5 * 61f64.sqrt()));
        assert_eq!(
            u.translated([1.0, -2.0]).signed_distance([4.0, 1.0]),
            u.signed_distance([3.0, 3.0])
        );
    }
    use proptest::prelude::*;

    #[test]
    fn circle_distance_is_closed_form() {
        let c = Shape::Circle {
            center: [10.0, 20.0],
            radius: 5.0,
        };
        assert!((c.signed_distance([13.0, 24.0]) - 0.0).abs() < 1e-12);
        assert!((c.signed_distance([10.0, 20.0]) + 5.0).abs() < 1e-12);
        assert!((c.signed_distance([20.0, 20.0]) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn rect_distance_corner_edge_inside() {
        let r = Shape::Rect {
            min: [0.0, 0.0],
            max: [4.0, 2.0],
        };
        assert!((r.signed_distance([7.0, 6.0]) - 5.0).abs() < 1e-12);
        assert!((r.signed_distance([2.0, 5.0]) - 3.0).abs() < 1e-12);
        assert!((r.signed_distance([1.0, 1.0]) + 1.0).abs() < 1e-12);
        assert!(r.contains([4.0, 2.0]));
    }

    #[test]
    fn validation_rejects_bad_numbers() {
        assert!(
            Shape::Circle {
                center: [0.0, f64::NAN],
                radius: 1.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Shape::Circle {
                center: [0.0, 0.0],
                radius: -1.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Shape::Rect {
                min: [1.0, 0.0],
                max: [0.0, 1.0]
            }
            .validate()
            .is_err()
        );
        assert!(
            Shape::Polygon {
                vertices: vec![[0.0, 0.0], [1.0, 0.0]]
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn parses_the_scenario_spelling() {
        #[derive(Deserialize)]
        struct W {
            obstacles: Vec<Shape>,
        }
        let w: W = toml::from_str(
            "obstacles = [ { circle = { center = [600.0, 700.0], radius = 80.0 } },\n\
             { rect = { min = [1.0, 2.0], max = [3.0, 4.0] } },\n\
             { polygon = { vertices = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]] } } ]",
        )
        .unwrap();
        assert_eq!(w.obstacles.len(), 3);
        assert!(
            toml::from_str::<W>(
                "obstacles = [ { circle = { center = [0.0, 0.0], radius = 1.0, r = 2 } } ]"
            )
            .is_err()
        );
    }

    proptest! {
        /// A rectangle written as a polygon has the same signed distance everywhere.
        #[test]
        fn polygon_matches_rect(x in -10.0f64..20.0, y in -10.0f64..20.0) {
            let r = Shape::Rect { min: [0.0, 1.0], max: [5.0, 7.0] };
            let p = Shape::Polygon { vertices: vec![[0.0, 1.0], [5.0, 1.0], [5.0, 7.0], [0.0, 7.0]] };
            prop_assert!((r.signed_distance([x, y]) - p.signed_distance([x, y])).abs() < 1e-9);
        }
    }
}
