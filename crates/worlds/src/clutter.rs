//! Single static obstacles: circles, axis-aligned rectangles (aspect 1:1 to 3:1) and
//! star-shaped polygons (3–7 vertices at sorted random angles, radii 55–100 % of the outer
//! radius, so some are concave), at uniform places where they fit the [`Layout`].

use crate::draw::Draws;
use crate::layout::Layout;
use helinav_core::Shape;

/// One obstacle of characteristic size `size_um` centred at a uniform point (not yet checked).
fn draw_shape(d: &mut Draws, lay: &Layout, size_um: f64) -> Shape {
    let [w, h] = lay.workspace_um;
    let c = [d.uniform([0.0, w]), d.uniform([0.0, h])];
    match d.index(3) {
        0 => Shape::Circle {
            center: c,
            radius: size_um,
        },
        1 => {
            let long = size_um;
            let short = size_um / d.uniform([1.0, 3.0]);
            let (hx, hy) = if d.chance(0.5) {
                (long, short)
            } else {
                (short, long)
            };
            Shape::Rect {
                min: [c[0] - hx, c[1] - hy],
                max: [c[0] + hx, c[1] + hy],
            }
        }
        _ => {
            let n = d.count([3, 7]) as usize;
            let mut angles: Vec<f64> = (0..n)
                .map(|_| d.uniform([0.0, std::f64::consts::TAU]))
                .collect();
            angles.sort_by(f64::total_cmp);
            let vertices = angles
                .iter()
                .map(|&a| {
                    let r = size_um * d.uniform([0.55, 1.0]);
                    [c[0] + r * a.cos(), c[1] + r * a.sin()]
                })
                .collect();
            Shape::Polygon { vertices }
        }
    }
}

/// True when a polygon's vertices are far enough apart in angle to make a proper region.
fn usable(s: &Shape) -> bool {
    match s {
        Shape::Polygon { vertices } => {
            let n = vertices.len();
            // Twice the signed area; a sliver (nearly collinear angles) is redrawn.
            let area2: f64 = (0..n)
                .map(|i| {
                    let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum();
            let [x0, y0, x1, y1] = s.bbox();
            area2.abs() * 0.5 > 0.25 * (x1 - x0) * (y1 - y0)
        }
        _ => true,
    }
}

/// Adds `count` obstacles of sizes drawn from `size_um` (up to 60 tries each); returns how
/// many fitted.
pub fn add_clutter(d: &mut Draws, lay: &mut Layout, count: u32, size_um: [f64; 2]) -> u32 {
    let mut placed = 0;
    for _ in 0..count {
        for _ in 0..60 {
            let size = d.uniform(size_um);
            let s = draw_shape(d, lay, size);
            if usable(&s) && lay.fits(&s) {
                lay.obstacles.push(s);
                placed += 1;
                break;
            }
        }
    }
    placed
}
