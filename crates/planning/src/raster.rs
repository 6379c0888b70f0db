//! Scenario shapes (circles, axis-aligned rectangles, polygons; docs/design.md §4) rasterised into a
//! grid. Conservative: a cell is blocked when the shape's interior overlaps the cell's open
//! square in a set of positive area (touching an edge or a corner is not overlap).

use crate::error::GridError;
use crate::grid::OccupancyGrid;
use helinav_core::Shape;

/// A grid of `ceil(width_um / cell_um)` × `ceil(height_um / cell_um)` cells with every cell
/// that `shapes` overlap blocked. Shapes may extend past the workspace; they are clipped.
///
/// Errors on non-finite or non-positive sizes and on invalid shapes (`Shape::validate`).
pub fn rasterize_shapes(
    width_um: f64,
    height_um: f64,
    cell_um: f64,
    shapes: &[Shape],
) -> Result<OccupancyGrid, GridError> {
    for (name, v) in [
        ("width_um", width_um),
        ("height_um", height_um),
        ("cell_um", cell_um),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(GridError::BadArgument(format!(
                "{name} must be a positive finite number, got {v}"
            )));
        }
    }
    let w = (width_um / cell_um - 1e-9).ceil().max(1.0);
    let h = (height_um / cell_um - 1e-9).ceil().max(1.0);
    if w * h > crate::grid::MAX_CELLS as f64 {
        return Err(GridError::BadArgument(format!(
            "{width_um} × {height_um} µm at {cell_um} µm per cell is too many cells"
        )));
    }
    let mut grid = OccupancyGrid::new(w as u32, h as u32, cell_um)?;
    add_shapes(&mut grid, shapes)?;
    Ok(grid)
}

/// ORs `shapes` into an existing grid: every cell a shape overlaps becomes blocked; no cell is
/// freed. Errors (before changing anything) when a shape is invalid.
pub fn add_shapes(grid: &mut OccupancyGrid, shapes: &[Shape]) -> Result<(), GridError> {
    for (i, s) in shapes.iter().enumerate() {
        s.validate()
            .map_err(|e| GridError::BadArgument(format!("shape {i}: {e}")))?;
    }
    for s in shapes {
        add_shape(grid, s);
    }
    Ok(())
}

/// ORs one (valid) shape into the grid.
pub fn add_shape(grid: &mut OccupancyGrid, shape: &Shape) {
    for (c, r) in shape_cells(grid, shape) {
        grid.set_blocked(c, r, true);
    }
}

/// The cells (column, row) of the grid that a (valid) shape overlaps, row by row, each row by
/// column: those of [`shape_cell_range`] that pass [`shape_overlaps_box`].
///
/// A polygon is decided row by row, at a cost that grows with its edges times its rows plus
/// its cells (not edges × cells): on a row, only the cells whose closed square an edge meets
/// (found from each edge's stretch across the row) take the exact box test; the boundary
/// misses every other cell's square, which therefore lies wholly inside or outside the
/// polygon, as the even–odd parity of its centre on the row's centre line says.
pub fn shape_cells(grid: &OccupancyGrid, shape: &Shape) -> Vec<(u32, u32)> {
    let Some([c0, c1, r0, r1]) = shape_cell_range(grid, shape) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let Shape::Polygon { vertices } = shape else {
        for r in r0..=r1 {
            for c in c0..=c1 {
                if shape_overlaps_box(shape, grid.cell_bounds_world(c, r)) {
                    out.push((c, r));
                }
            }
        }
        return out;
    };
    let s = grid.cell_um;
    let n = vertices.len();
    let mut candidate = vec![false; (c1 - c0 + 1) as usize];
    let mut xs: Vec<f64> = Vec::new();
    for r in r0..=r1 {
        let [_, y0, _, y1] = grid.cell_bounds_world(c0, r);
        let yc = 0.5 * (y0 + y1);
        candidate.fill(false);
        xs.clear();
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            if (a[1] > yc) != (b[1] > yc) {
                xs.push(a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
            }
            if a[1].max(b[1]) < y0 || a[1].min(b[1]) > y1 {
                continue;
            }
            // The edge's x-range within the closed row, widened by a column each side.
            let (xa, xb) = if a[1] == b[1] {
                (a[0].min(b[0]), a[0].max(b[0]))
            } else {
                let (ta, tb) = ((y0 - a[1]) / (b[1] - a[1]), (y1 - a[1]) / (b[1] - a[1]));
                let (t0, t1) = (ta.min(tb).max(0.0), ta.max(tb).min(1.0));
                let (p, q) = (a[0] + t0 * (b[0] - a[0]), a[0] + t1 * (b[0] - a[0]));
                (p.min(q), p.max(q))
            };
            let lo = ((xa / s).floor() - 1.0).max(c0 as f64);
            let hi = ((xb / s).floor() + 1.0).min(c1 as f64);
            if lo <= hi {
                for k in lo as u32..=hi as u32 {
                    candidate[(k - c0) as usize] = true;
                }
            }
        }
        xs.sort_by(f64::total_cmp);
        // Crossings at or left of the current cell's centre.
        let mut left = 0;
        for c in c0..=c1 {
            let b = grid.cell_bounds_world(c, r);
            let inside = if candidate[(c - c0) as usize] {
                shape_overlaps_box(shape, b)
            } else {
                let xc = 0.5 * (b[0] + b[2]);
                while left < xs.len() && xs[left] <= xc {
                    left += 1;
                }
                (xs.len() - left) % 2 == 1
            };
            if inside {
                out.push((c, r));
            }
        }
    }
    out
}

/// The inclusive range `[c0, c1, r0, r1]` of grid cells that a (valid) shape may overlap: its
/// bounding box widened by one cell, clipped to the grid; `None` when it misses the grid.
/// Only cells in this range can pass [`shape_overlaps_box`].
pub fn shape_cell_range(grid: &OccupancyGrid, shape: &Shape) -> Option<[u32; 4]> {
    let s = grid.cell_um;
    let hgt = grid.height as f64;
    let [bx0, by0, bx1, by1] = shape.bbox();
    // Columns whose x-range meets [bx0, bx1], rows whose y-range meets [by0, by1].
    let c0 = ((bx0 / s).floor() - 1.0).max(0.0);
    let c1 = ((bx1 / s).floor() + 1.0).min(grid.width as f64 - 1.0);
    let r0 = ((hgt - by1 / s).floor() - 1.0).max(0.0);
    let r1 = ((hgt - by0 / s).floor() + 1.0).min(hgt - 1.0);
    if c0 > c1 || r0 > r1 {
        return None;
    }
    Some([c0 as u32, c1 as u32, r0 as u32, r1 as u32])
}

/// True when the shape's interior and the open box `[x0, y0, x1, y1]` share positive area.
pub fn shape_overlaps_box(shape: &Shape, b: [f64; 4]) -> bool {
    let [x0, y0, x1, y1] = b;
    match shape {
        Shape::Circle { center, radius } => {
            let dx = (x0 - center[0]).max(0.0).max(center[0] - x1);
            let dy = (y0 - center[1]).max(0.0).max(center[1] - y1);
            dx * dx + dy * dy < radius * radius
        }
        Shape::Rect { min, max } => min[0] < x1 && max[0] > x0 && min[1] < y1 && max[1] > y0,
        Shape::Polygon { vertices } => {
            let n = vertices.len();
            // A polygon vertex strictly inside the box.
            if vertices
                .iter()
                .any(|v| v[0] > x0 && v[0] < x1 && v[1] > y0 && v[1] < y1)
            {
                return true;
            }
            // An edge through the box's interior.
            for i in 0..n {
                if segment_crosses_open_box(vertices[i], vertices[(i + 1) % n], b) {
                    return true;
                }
            }
            // Box entirely inside the polygon (no edge enters it): test its centre.
            shape.signed_distance([(x0 + x1) / 2.0, (y0 + y1) / 2.0]) < 0.0
        }
    }
}

/// Liang–Barsky clip of segment a–b to the closed box; the segment meets the open box iff the
/// clipped chord is non-degenerate and its midpoint is interior (a chord of a convex set either
/// lies in its boundary or has its relative interior inside).
fn segment_crosses_open_box(a: [f64; 2], b: [f64; 2], bx: [f64; 4]) -> bool {
    let [x0, y0, x1, y1] = bx;
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0] - x0),
        (d[0], x1 - a[0]),
        (-d[1], a[1] - y0),
        (d[1], y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 >= t1 {
        return false;
    }
    let tm = 0.5 * (t0 + t1);
    let m = [a[0] + tm * d[0], a[1] + tm * d[1]];
    m[0] > x0 && m[0] < x1 && m[1] > y0 && m[1] < y1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_on_cell_edges_blocks_exactly_its_cells() {
        let g = rasterize_shapes(
            100.0,
            50.0,
            10.0,
            &[Shape::Rect {
                min: [20.0, 10.0],
                max: [40.0, 30.0],
            }],
        )
        .unwrap();
        assert_eq!((g.width, g.height), (10, 5));
        // x in [20, 40] = columns 2, 3; y in [10, 30] = rows 2, 3 (row r covers [(4-r)10, (5-r)10]).
        let b: Vec<_> = g.blocked_cells().collect();
        assert_eq!(b, vec![(2, 2), (3, 2), (2, 3), (3, 3)]);
    }

    #[test]
    fn circle_blocks_cells_it_overlaps_and_no_others() {
        let c = Shape::Circle {
            center: [50.0, 50.0],
            radius: 17.0,
        };
        let g = rasterize_shapes(100.0, 100.0, 5.0, std::slice::from_ref(&c)).unwrap();
        for r in 0..g.height {
            for col in 0..g.width {
                let [x0, y0, x1, y1] = g.cell_bounds_world(col, r);
                // Brute-force: sample the open square densely.
                let mut hit = false;
                for i in 1..40 {
                    for j in 1..40 {
                        let p = [
                            x0 + (x1 - x0) * i as f64 / 40.0,
                            y0 + (y1 - y0) * j as f64 / 40.0,
                        ];
                        hit |= c.signed_distance(p) < 0.0;
                    }
                }
                assert_eq!(g.is_blocked(col, r), hit, "cell {col},{r}");
            }
        }
    }

    #[test]
    fn polygon_covering_and_inside_cells() {
        // A triangle; a cell fully inside must be blocked, a far cell free.
        let tri = Shape::Polygon {
            vertices: vec![[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]],
        };
        let g = rasterize_shapes(100.0, 100.0, 10.0, std::slice::from_ref(&tri)).unwrap();
        assert!(g.is_blocked(1, 8)); // x [10,20], y [10,20]: inside
        assert!(!g.is_blocked(9, 0)); // top-right corner: outside
        // Cells on the hypotenuse diagonal x + y = 100: cell (c, 9 - c)... with x0 + y0 = 90 are
        // crossed; cells with x0 + y0 = 100 only touch it at a corner.
        for c in 0..10u32 {
            let r_cross = c; // row r covers y in [(9-r)10, (10-r)10]; x0+y0 = 10c + 90 - 10r
            assert!(g.is_blocked(c, r_cross), "crossed cell {c}");
            if c + 1 < 10 {
                assert!(!g.is_blocked(c + 1, c), "corner-touching cell {}", c + 1);
            }
        }
        // A big polygon containing a whole cell without any vertex inside it.
        let big = Shape::Polygon {
            vertices: vec![[-5.0, -5.0], [105.0, -5.0], [105.0, 105.0], [-5.0, 105.0]],
        };
        let g2 = rasterize_shapes(100.0, 100.0, 10.0, &[big]).unwrap();
        assert_eq!(g2.count_blocked(), 100);
    }

    /// Area of the polygon `v` inside the box `[x0, y0, x1, y1]`: Sutherland–Hodgman clipping
    /// by the box's four half-planes (exact for any simple polygon, convex or not: a concave
    /// one may leave zero-width seams, which add no area), then the shoelace formula.
    fn clipped_area(v: &[[f64; 2]], b: [f64; 4]) -> f64 {
        let mut poly = v.to_vec();
        // (axis, bound, keep the side ≥ bound)
        for (k, bound, ge) in [
            (0, b[0], true),
            (0, b[2], false),
            (1, b[1], true),
            (1, b[3], false),
        ] {
            let inside = |p: &[f64; 2]| if ge { p[k] >= bound } else { p[k] <= bound };
            let mut out = Vec::new();
            for i in 0..poly.len() {
                let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                let cut = |p: [f64; 2], q: [f64; 2]| {
                    let t = (bound - p[k]) / (q[k] - p[k]);
                    [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
                };
                match (inside(&p), inside(&q)) {
                    (true, true) => out.push(q),
                    (true, false) => out.push(cut(p, q)),
                    (false, true) => {
                        out.push(cut(p, q));
                        out.push(q);
                    }
                    (false, false) => {}
                }
            }
            poly = out;
            if poly.is_empty() {
                return 0.0;
            }
        }
        let n = poly.len();
        0.5 * (0..n)
            .map(|i| poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1])
            .sum::<f64>()
            .abs()
    }

    #[test]
    fn concave_polygons_block_exactly_the_cells_they_overlap() {
        // A U (the dock 60 wide and 70 deep between 20-wide arms) and an L, turned by 0.3 rad
        // so that no edge lies on a cell edge; the truth is the exact clipped area per cell.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let turn = |v: &[[f64; 2]]| -> Vec<[f64; 2]> {
            v.iter()
                .map(|p| {
                    let (x, y) = (p[0] - 50.0, p[1] - 50.0);
                    [50.0 + c * x - s * y, 50.0 + s * x + c * y]
                })
                .collect()
        };
        let u = turn(&[
            [0.0, 0.0],
            [100.0, 0.0],
            [100.0, 90.0],
            [80.0, 90.0],
            [80.0, 20.0],
            [20.0, 20.0],
            [20.0, 90.0],
            [0.0, 90.0],
        ]);
        let l = turn(&[
            [10.0, 10.0],
            [90.0, 10.0],
            [90.0, 25.0],
            [25.0, 25.0],
            [25.0, 90.0],
            [10.0, 90.0],
        ]);
        for v in [u, l] {
            let shape = Shape::Polygon {
                vertices: v.clone(),
            };
            let g = rasterize_shapes(120.0, 120.0, 5.0, std::slice::from_ref(&shape)).unwrap();
            for r in 0..g.height {
                for col in 0..g.width {
                    let b = g.cell_bounds_world(col, r);
                    let a = clipped_area(&v, b);
                    // Areas below 1e-9 µm² are seams and rounding, not overlap.
                    assert_eq!(g.is_blocked(col, r), a > 1e-9, "cell {col},{r}: area {a}");
                }
            }
        }
        // The cell at the U's dock centre (30 µm from either arm) is free.
        let (cx, cy) = (50.0 + c * 0.0 - s * 5.0, 50.0 + s * 0.0 + c * 5.0);
        let u = Shape::Polygon {
            vertices: turn(&[
                [0.0, 0.0],
                [100.0, 0.0],
                [100.0, 90.0],
                [80.0, 90.0],
                [80.0, 20.0],
                [20.0, 20.0],
                [20.0, 90.0],
                [0.0, 90.0],
            ]),
        };
        let g = rasterize_shapes(120.0, 120.0, 5.0, &[u]).unwrap();
        let (col, row) = g.cell_of_world([cx, cy]).expect("in the grid");
        assert!(!g.is_blocked(col, row));
    }

    #[test]
    fn row_by_row_cells_equal_the_per_cell_test() {
        // Random simple polygons (star-shaped: sorted angles, random radii, so concave),
        // against every cell's own box test over the shape's cell range.
        let g = OccupancyGrid::new(60, 50, 5.0).unwrap();
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..200 {
            let n = 3 + k % 20;
            let (cx, cy) = (40.0 + 220.0 * next(), 40.0 + 170.0 * next());
            let mut angles: Vec<f64> = (0..n).map(|_| next() * std::f64::consts::TAU).collect();
            angles.sort_by(f64::total_cmp);
            let vertices = angles
                .iter()
                .map(|t| {
                    let rad = 5.0 + 60.0 * next();
                    // Every 7th polygon on the cell lattice (edges along cell edges).
                    let p = [cx + rad * t.cos(), cy + rad * t.sin()];
                    if k % 7 == 0 {
                        [p[0].round(), (p[1] / 5.0).round() * 5.0]
                    } else {
                        p
                    }
                })
                .collect();
            let shape = Shape::Polygon { vertices };
            let mut want = Vec::new();
            if let Some([c0, c1, r0, r1]) = shape_cell_range(&g, &shape) {
                for r in r0..=r1 {
                    for c in c0..=c1 {
                        if shape_overlaps_box(&shape, g.cell_bounds_world(c, r)) {
                            want.push((c, r));
                        }
                    }
                }
            }
            assert_eq!(shape_cells(&g, &shape), want, "{shape:?}");
        }
    }

    #[test]
    fn add_shapes_ors_and_validates() {
        let mut g = OccupancyGrid::new(10, 10, 1.0).unwrap();
        g.set_blocked(0, 0, true);
        add_shapes(
            &mut g,
            &[Shape::Rect {
                min: [5.0, 5.0],
                max: [6.0, 6.0],
            }],
        )
        .unwrap();
        assert!(g.is_blocked(0, 0) && g.is_blocked(5, 4));
        assert_eq!(g.count_blocked(), 2);
        assert!(
            add_shapes(
                &mut g,
                &[Shape::Circle {
                    center: [1.0, f64::NAN],
                    radius: 1.0
                }]
            )
            .is_err()
        );
        assert!(rasterize_shapes(f64::INFINITY, 1.0, 1.0, &[]).is_err());
        assert!(rasterize_shapes(10.0, -1.0, 1.0, &[]).is_err());
    }
}
