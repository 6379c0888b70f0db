//! The robot's true footprint (an ellipse, length × width along the body axis) and its exact
//! geometry against obstacle shapes: overlap tests and clearance (docs/design.md §3.8: collisions are
//! checked on the true footprint against the true, not inflated, obstacles).
//!
//! Exactness: the point–ellipse distance is Eberly's robust bisection ("Distance from a Point to
//! an Ellipse", Geometric Tools 2013) to machine precision; ellipse–segment distances are closed
//! form (segment end points, and the ellipse's support points whose tangent is parallel to the
//! segment); overlap of a polygon is tested exactly in the frame where the ellipse is a unit
//! disc. Only the depth of an overlap is approximate (sampled boundary).

use helinav_core::shape::distance_point_segment;
use helinav_core::{Shape, Vec2};

/// An ellipse in the world frame: centre, heading of the major axis, semi-axes (µm, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Centre, µm.
    pub center: Vec2,
    /// Heading of the major axis from +x, counter-clockwise, rad.
    pub heading_rad: f64,
    /// Semi-major axis (half the body length), µm.
    pub semi_major_um: f64,
    /// Semi-minor axis (half the body width), µm.
    pub semi_minor_um: f64,
    /// (cos, sin) of the heading, cached.
    cs: [f64; 2],
}

/// Number of boundary samples used for overlap depths.
const DEPTH_SAMPLES: usize = 64;

impl Footprint {
    /// The footprint of a body `length_um` × `width_um` at `center` pointing along `heading_rad`.
    pub fn new(center: Vec2, heading_rad: f64, length_um: f64, width_um: f64) -> Self {
        let (s, c) = heading_rad.sin_cos();
        Footprint {
            center,
            heading_rad,
            semi_major_um: 0.5 * length_um,
            semi_minor_um: 0.5 * width_um,
            cs: [c, s],
        }
    }

    /// World point → ellipse frame (x along the major axis), µm.
    pub fn to_local(&self, p: Vec2) -> Vec2 {
        let [c, s] = self.cs;
        let (dx, dy) = (p[0] - self.center[0], p[1] - self.center[1]);
        [c * dx + s * dy, -s * dx + c * dy]
    }

    /// Ellipse frame → world point, µm.
    pub fn to_world(&self, q: Vec2) -> Vec2 {
        let [c, s] = self.cs;
        [
            self.center[0] + c * q[0] - s * q[1],
            self.center[1] + s * q[0] + c * q[1],
        ]
    }

    /// The boundary point at parameter `t` (rad), world µm.
    pub fn boundary_point(&self, t: f64) -> Vec2 {
        let (s, c) = t.sin_cos();
        self.to_world([self.semi_major_um * c, self.semi_minor_um * s])
    }

    /// True when `p` is inside or on the ellipse.
    pub fn contains(&self, p: Vec2) -> bool {
        let q = self.to_local(p);
        let (x, y) = (q[0] / self.semi_major_um, q[1] / self.semi_minor_um);
        x * x + y * y <= 1.0
    }

    /// Half-extents of the axis-aligned bounding box, µm.
    pub fn half_extents(&self) -> Vec2 {
        let [c, s] = self.cs;
        let (a, b) = (self.semi_major_um, self.semi_minor_um);
        [
            (a * a * c * c + b * b * s * s).sqrt(),
            (a * a * s * s + b * b * c * c).sqrt(),
        ]
    }

    /// Axis-aligned bounding box `[x_min, y_min, x_max, y_max]`, µm.
    pub fn bbox(&self) -> [f64; 4] {
        let h = self.half_extents();
        [
            self.center[0] - h[0],
            self.center[1] - h[1],
            self.center[0] + h[0],
            self.center[1] + h[1],
        ]
    }

    /// Signed distance from `p` to the ellipse's boundary curve, µm: negative inside.
    pub fn signed_distance(&self, p: Vec2) -> f64 {
        let q = self.to_local(p);
        let d = point_ellipse_distance(self.semi_major_um, self.semi_minor_um, q[0], q[1]);
        if self.contains(p) { -d } else { d }
    }

    /// True when the footprint and the segment `a`–`b` share a point.
    pub fn overlaps_segment(&self, a: Vec2, b: Vec2) -> bool {
        let to_unit = |p: Vec2| {
            let q = self.to_local(p);
            [q[0] / self.semi_major_um, q[1] / self.semi_minor_um]
        };
        distance_point_segment([0.0, 0.0], to_unit(a), to_unit(b)) <= 1.0
    }

    /// Distance between the ellipse (as a closed region) and the segment `a`–`b`, µm; 0 when
    /// they overlap.
    pub fn distance_to_segment(&self, a: Vec2, b: Vec2) -> f64 {
        if self.overlaps_segment(a, b) {
            return 0.0;
        }
        let ends = self.signed_distance(a).min(self.signed_distance(b));
        ends.min(self.support_gap(self.to_local(a), self.to_local(b)))
    }

    /// Distance from the segment `la`–`lb` (local frame) to the ellipse's two support points
    /// whose tangent is parallel to it, ±(A²·n_x, B²·n_y)/sqrt(A²n_x² + B²n_y²) for the normal
    /// n = (−dy, dx): with the end points' distances, the exact gap of a non-overlapping segment.
    fn support_gap(&self, la: Vec2, lb: Vec2) -> f64 {
        let (aa, bb) = (self.semi_major_um, self.semi_minor_um);
        let (nx, ny) = (la[1] - lb[1], lb[0] - la[0]);
        let k = (aa * aa * nx * nx + bb * bb * ny * ny).sqrt();
        if k > 0.0 {
            let q = [aa * aa * nx / k, bb * bb * ny / k];
            distance_point_segment(q, la, lb).min(distance_point_segment([-q[0], -q[1]], la, lb))
        } else {
            f64::INFINITY
        }
    }

    /// True when the footprint overlaps `shape` (touching counts).
    pub fn overlaps(&self, shape: &Shape) -> bool {
        match shape {
            Shape::Circle { center, radius } => self.signed_distance(*center) <= *radius,
            Shape::Rect { min, max } => {
                let v = rect_vertices(min, max);
                self.overlaps_polygon(&v)
            }
            Shape::Polygon { vertices } => self.overlaps_polygon(vertices),
        }
    }

    fn overlaps_polygon(&self, v: &[Vec2]) -> bool {
        let n = v.len();
        (0..n).any(|i| self.overlaps_segment(v[i], v[(i + 1) % n]))
            || point_in_polygon(self.center, v)
    }

    /// Overlap and clearance together (cheaper than [`Footprint::overlaps`] then
    /// [`Footprint::clearance`]): `(overlaps, clearance_um)`.
    pub fn contact(&self, shape: &Shape) -> (bool, f64) {
        match shape {
            Shape::Circle { center, radius } => {
                let d = self.signed_distance(*center) - radius;
                (d <= 0.0, d)
            }
            Shape::Rect { min, max } => {
                let v = rect_vertices(min, max);
                if self.overlaps_polygon(&v) {
                    (true, self.overlap_depth(shape))
                } else {
                    (false, self.polygon_gap(&v))
                }
            }
            Shape::Polygon { vertices } => {
                if self.overlaps_polygon(vertices) {
                    (true, self.overlap_depth(shape))
                } else {
                    (false, self.polygon_gap(vertices))
                }
            }
        }
    }

    /// Gap to a polygon known not to overlap: each vertex's exact distance once, and each
    /// edge's interior through the support points with tangent parallel to it.
    fn polygon_gap(&self, v: &[Vec2]) -> f64 {
        let n = v.len();
        let local: Vec<Vec2> = v.iter().map(|p| self.to_local(*p)).collect();
        let (aa, bb) = (self.semi_major_um, self.semi_minor_um);
        let mut d = f64::INFINITY;
        for q in &local {
            d = d.min(point_ellipse_distance(aa, bb, q[0], q[1]));
        }
        for i in 0..n {
            d = d.min(self.support_gap(local[i], local[(i + 1) % n]));
        }
        d
    }

    /// Clearance between the footprint and `shape`, µm: the gap when apart (exact), ≤ 0 when
    /// they overlap (minus the approximate depth of the deepest boundary point, or 0 when the
    /// shape lies inside the footprint).
    pub fn clearance(&self, shape: &Shape) -> f64 {
        match shape {
            Shape::Circle { center, radius } => self.signed_distance(*center) - radius,
            Shape::Rect { min, max } => self.polygon_clearance(&rect_vertices(min, max), shape),
            Shape::Polygon { vertices } => self.polygon_clearance(vertices, shape),
        }
    }

    fn polygon_clearance(&self, v: &[Vec2], shape: &Shape) -> f64 {
        if self.overlaps_polygon(v) {
            return self.overlap_depth(shape);
        }
        self.polygon_gap(v)
    }

    /// Minus the largest depth of a sampled boundary point inside `shape` (≤ 0).
    fn overlap_depth(&self, shape: &Shape) -> f64 {
        let mut d: f64 = 0.0;
        for i in 0..DEPTH_SAMPLES {
            let t = 2.0 * std::f64::consts::PI * i as f64 / DEPTH_SAMPLES as f64;
            d = d.min(shape.signed_distance(self.boundary_point(t)));
        }
        d.min(shape.signed_distance(self.center).min(0.0))
    }
}

/// The four corners of an axis-aligned rectangle, counter-clockwise.
pub fn rect_vertices(min: &Vec2, max: &Vec2) -> [Vec2; 4] {
    [
        [min[0], min[1]],
        [max[0], min[1]],
        [max[0], max[1]],
        [min[0], max[1]],
    ]
}

/// Even–odd point-in-polygon test.
pub fn point_in_polygon(p: Vec2, v: &[Vec2]) -> bool {
    let n = v.len();
    let mut inside = false;
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Eberly's root of the secular equation G(s) = (r0·z0/(s + r0))² + (z1/(s + 1))² − 1 = 0 for
/// the point–ellipse distance. G is convex and decreasing on (−1, ∞), so Newton's method
/// started at the lower bracket s0 = z1 − 1 (where G ≥ 0) rises monotonically to the root
/// without overshooting; the upper bracket s1 caps each step. Converges to machine precision
/// in a handful of iterations (Eberly's reference bisection needs ≈ 60).
fn get_root(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
    let n0 = r0 * z0;
    let s1 = if g < 0.0 {
        0.0
    } else {
        (n0 * n0 + z1 * z1).sqrt() - 1.0
    };
    // G ≥ 0 wherever either term alone is ≥ 1: s ≤ z1 − 1 or s ≤ n0 − r0.
    let mut s = (z1 - 1.0).max(n0 - r0).min(s1);
    for _ in 0..100 {
        let a = n0 / (s + r0);
        let b = z1 / (s + 1.0);
        let gg = a * a + b * b - 1.0;
        if gg <= 0.0 {
            break;
        }
        let dg = -2.0 * (a * a / (s + r0) + b * b / (s + 1.0));
        let next = (s - gg / dg).min(s1);
        if next <= s {
            break;
        }
        s = next;
    }
    s
}

/// Distance from the local point (x, y) to the boundary curve of the axis-aligned ellipse with
/// semi-axes `a` (along x) and `b` (along y), inside or outside (unsigned), µm.
pub fn point_ellipse_distance(a: f64, b: f64, x: f64, y: f64) -> f64 {
    // Work in the first quadrant with e0 ≥ e1.
    let (e0, e1, y0, y1) = if a >= b {
        (a, b, x.abs(), y.abs())
    } else {
        (b, a, y.abs(), x.abs())
    };
    if y1 > 0.0 {
        if y0 > 0.0 {
            let z0 = y0 / e0;
            let z1 = y1 / e1;
            let g = z0 * z0 + z1 * z1 - 1.0;
            if g != 0.0 {
                let r0 = (e0 / e1) * (e0 / e1);
                let sbar = get_root(r0, z0, z1, g);
                let x0 = r0 * y0 / (sbar + r0);
                let x1 = y1 / (sbar + 1.0);
                ((x0 - y0) * (x0 - y0) + (x1 - y1) * (x1 - y1)).sqrt()
            } else {
                0.0
            }
        } else {
            (y1 - e1).abs()
        }
    } else {
        let numer0 = e0 * y0;
        let denom0 = e0 * e0 - e1 * e1;
        if numer0 < denom0 {
            let xde0 = numer0 / denom0;
            let x0 = e0 * xde0;
            let x1 = e1 * (1.0 - xde0 * xde0).max(0.0).sqrt();
            ((x0 - y0) * (x0 - y0) + x1 * x1).sqrt()
        } else {
            (y0 - e0).abs()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force distance from a point to a densely sampled ellipse boundary.
    fn brute(fp: &Footprint, p: Vec2) -> f64 {
        let n = 200_000;
        (0..n)
            .map(|i| {
                let q = fp.boundary_point(2.0 * std::f64::consts::PI * i as f64 / n as f64);
                (q[0] - p[0]).hypot(q[1] - p[1])
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn point_distance_matches_brute_force() {
        let fp = Footprint::new([100.0, 50.0], 0.7, 75.0, 31.0);
        for p in [
            [100.0, 50.0],
            [150.0, 90.0],
            [60.0, 20.0],
            [101.0, 52.0],
            [200.0, 50.0],
            [100.0 + 37.5 * 0.7f64.cos(), 50.0 + 37.5 * 0.7f64.sin()],
        ] {
            let d = fp.signed_distance(p).abs();
            let b = brute(&fp, p);
            assert!((d - b).abs() < 1e-5, "{p:?}: {d} vs {b}");
        }
        // Closed form on the axes of an axis-aligned ellipse.
        let fp = Footprint::new([0.0, 0.0], 0.0, 75.0, 31.0);
        assert!((fp.signed_distance([50.0, 0.0]) - 12.5).abs() < 1e-12);
        assert!((fp.signed_distance([0.0, 20.0]) - 4.5).abs() < 1e-12);
        assert!((fp.signed_distance([0.0, 0.0]) + 15.5).abs() < 1e-12);
    }

    #[test]
    fn known_geometry_clearances() {
        // Axis-aligned body at the origin; a wall x ≥ 40 is 2.5 µm away from the tip.
        let fp = Footprint::new([0.0, 0.0], 0.0, 75.0, 31.0);
        let wall = Shape::Rect {
            min: [40.0, -100.0],
            max: [60.0, 100.0],
        };
        assert!((fp.clearance(&wall) - 2.5).abs() < 1e-9);
        assert!(!fp.overlaps(&wall));
        // A disc above the body: centre (0, 30), radius 10 → gap 30 − 15.5 − 10 = 4.5.
        let disc = Shape::Circle {
            center: [0.0, 30.0],
            radius: 10.0,
        };
        assert!((fp.clearance(&disc) - 4.5).abs() < 1e-9);
        // Turned by 90°, the tip now reaches y = 37.5: overlap.
        let up = Footprint::new([0.0, 0.0], std::f64::consts::FRAC_PI_2, 75.0, 31.0);
        assert!(up.overlaps(&disc));
        assert!(up.clearance(&disc) < 0.0);
        // A rect corner diagonal from the body: distance by brute force to the corner.
        let corner = Shape::Rect {
            min: [30.0, 20.0],
            max: [80.0, 80.0],
        };
        let b = brute(&fp, [30.0, 20.0]);
        assert!((fp.clearance(&corner) - b).abs() < 1e-5);
        // A tiny obstacle entirely inside the body is a collision.
        let speck = Shape::Polygon {
            vertices: vec![[1.0, 1.0], [2.0, 1.0], [1.5, 2.0]],
        };
        assert!(fp.overlaps(&speck));
        assert!(fp.clearance(&speck) <= 0.0);
        // A body entirely inside a big obstacle is a collision.
        let big = Shape::Rect {
            min: [-100.0, -100.0],
            max: [100.0, 100.0],
        };
        assert!(fp.overlaps(&big));
        assert!(fp.clearance(&big) < -60.0);
    }

    #[test]
    fn a_body_in_a_u_dock_is_clear_of_it() {
        // The dock of `u-dock` as one concave polygon: arms x ∈ [900, 940] and [1260, 1300],
        // base y ∈ [300, 340], open towards +y.
        let u = Shape::Polygon {
            vertices: vec![
                [900.0, 300.0],
                [1300.0, 300.0],
                [1300.0, 900.0],
                [1260.0, 900.0],
                [1260.0, 340.0],
                [940.0, 340.0],
                [940.0, 900.0],
                [900.0, 900.0],
            ],
        };
        // At the dock's centre, along x: the tips are 160 − 37.5 from the arms, the flanks
        // 260 − 15.5 from the base.
        let along = Footprint::new([1100.0, 600.0], 0.0, 75.0, 31.0);
        assert!(!along.overlaps(&u));
        assert!((along.clearance(&u) - 122.5).abs() < 1e-9);
        assert_eq!(along.contact(&u), (false, along.clearance(&u)));
        // Along y: the flanks 160 − 15.5 from the arms.
        let up = Footprint::new([1100.0, 600.0], std::f64::consts::FRAC_PI_2, 75.0, 31.0);
        assert!((up.clearance(&u) - 144.5).abs() < 1e-9);
        // Against the base's inner edge, 2 µm deep: a collision about that deep.
        let pressed = Footprint::new([1100.0, 340.0 + 15.5 - 2.0], 0.0, 75.0, 31.0);
        let (hit, depth) = pressed.contact(&u);
        assert!(hit && pressed.overlaps(&u));
        assert!((depth + 2.0).abs() < 0.1, "{depth}");
        // In an arm: inside the polygon, far from every edge's end.
        let inside = Footprint::new([920.0, 600.0], std::f64::consts::FRAC_PI_2, 30.0, 10.0);
        assert!(inside.overlaps(&u) && inside.clearance(&u) < -15.0);
    }

    #[test]
    fn contact_agrees_with_overlaps_and_clearance() {
        let shapes = [
            Shape::Circle {
                center: [30.0, 25.0],
                radius: 8.0,
            },
            Shape::Rect {
                min: [20.0, -60.0],
                max: [35.0, -10.0],
            },
            Shape::Polygon {
                vertices: vec![[-60.0, 0.0], [-45.0, 5.0], [-50.0, 30.0]],
            },
        ];
        for i in 0..50 {
            let fp = Footprint::new(
                [i as f64 * 0.7 - 15.0, (i % 7) as f64 * 3.0 - 9.0],
                0.13 * i as f64,
                75.0,
                31.0,
            );
            for s in &shapes {
                let (hit, cl) = fp.contact(s);
                assert_eq!(hit, fp.overlaps(s));
                if hit {
                    assert!(cl <= 0.0);
                } else {
                    // Against a brute-force sampled boundary distance.
                    let n = 20_000;
                    let mut b = f64::INFINITY;
                    for k in 0..n {
                        let q = fp.boundary_point(2.0 * std::f64::consts::PI * k as f64 / n as f64);
                        b = b.min(s.signed_distance(q));
                    }
                    assert!(cl > 0.0 && (cl - b).abs() < 1e-3, "{cl} vs {b}");
                }
            }
        }
    }

    #[test]
    fn segment_distance_matches_sampling() {
        let fp = Footprint::new([10.0, -5.0], -0.4, 75.0, 31.0);
        let (a, b) = ([40.0, 30.0], [90.0, -10.0]);
        let n = 20_000;
        let mut brute_d = f64::INFINITY;
        for i in 0..n {
            let q = fp.boundary_point(2.0 * std::f64::consts::PI * i as f64 / n as f64);
            brute_d = brute_d.min(distance_point_segment(q, a, b));
        }
        assert!((fp.distance_to_segment(a, b) - brute_d).abs() < 1e-4);
    }
}
