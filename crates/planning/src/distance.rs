//! Exact Euclidean distance transform of an occupancy grid and inflation built on it
//! (docs/design.md §3.1; the paper's Section III-A-1 grows every obstacle point by a fixed volume).
//!
//! **What the distance is:** for every cell, the Euclidean distance in µm from the cell's
//! centre to the centre of the nearest blocked cell (0 on a blocked cell, +∞ when the grid has
//! no blocked cell). It is computed exactly (Felzenszwalb & Huttenlocher 2012, "Distance
//! Transforms of Sampled Functions": two passes of the 1-D lower envelope of parabolas, as
//! imageproc implements it), in O(width·height). Since a blocked cell's square reaches at most `cell_um/√2` from its centre,
//! the true distance from a cell centre to the blocked squares is at least
//! `distance_um − cell_um/√2` ([`DistanceField::clearance_lower_bound_um`]).

use crate::grid::OccupancyGrid;

/// Default inflation radius, µm: half the 75 µm robot length plus a 7.5 µm margin
/// (docs/design.md §3.1, docs/physics.md).
pub const DEFAULT_INFLATION_UM: f64 = 45.0;

/// Squared distance, in cells², from each cell centre of a `w` × `h` grid (row-major,
/// `y * w + x`, centres one unit apart) to the nearest cell where `is_zero(x, y)` holds;
/// `f64::INFINITY` everywhere when there is none. Exact (the values are integers): imageproc's
/// `euclidean_squared_distance_transform` (Felzenszwalb & Huttenlocher), which measured faster
/// than our own two-pass version on a 2048 × 1536 frame (docs/vision.md, "Why these steps are
/// our own").
pub fn squared_edt(w: u32, h: u32, is_zero: impl Fn(u32, u32) -> bool) -> Vec<f64> {
    let mut any = false;
    let mask = image::GrayImage::from_fn(w, h, |x, y| {
        let z = is_zero(x, y);
        any |= z;
        image::Luma([u8::from(z) * 255])
    });
    if !any {
        return vec![f64::INFINITY; w as usize * h as usize];
    }
    imageproc::distance_transform::euclidean_squared_distance_transform(&mask).into_raw()
}

/// Exact squared distances (in cells²) from each cell centre to the nearest blocked cell centre.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Cell side, µm.
    pub cell_um: f64,
    /// Squared distance in cells², row-major (`r * width + c`); `f64::INFINITY` without obstacles.
    pub dist2_cells: Vec<f64>,
}

impl DistanceField {
    /// The exact distance transform of `grid` (see the module docs for what it measures).
    pub fn compute(grid: &OccupancyGrid) -> Self {
        let out = squared_edt(grid.width, grid.height, |c, r| grid.bit(c as i64, r as i64));
        DistanceField {
            width: grid.width,
            height: grid.height,
            cell_um: grid.cell_um,
            dist2_cells: out,
        }
    }

    /// Distance in µm from the centre of cell (c, r) to the nearest blocked cell centre: 0 on a
    /// blocked cell and for a cell outside the grid (treated as blocked), +∞ when the grid has
    /// no blocked cell.
    pub fn distance_um(&self, c: u32, r: u32) -> f64 {
        if c >= self.width || r >= self.height {
            return 0.0;
        }
        self.dist2_cells[r as usize * self.width as usize + c as usize].sqrt() * self.cell_um
    }

    /// A lower bound, µm, on the distance from the centre of cell (c, r) to the union of the
    /// blocked cells' squares: `distance_um − cell_um/√2`, clamped at 0.
    pub fn clearance_lower_bound_um(&self, c: u32, r: u32) -> f64 {
        (self.distance_um(c, r) - self.cell_um * std::f64::consts::FRAC_1_SQRT_2).max(0.0)
    }

    /// Distance (µm, as [`Self::distance_um`]) at the cell containing world point `p`, or
    /// `None` outside the grid. Uses the same cell convention as
    /// [`OccupancyGrid::cell_of_world`].
    pub fn distance_at_world_um(&self, p: [f64; 2]) -> Option<f64> {
        let [x, y] = p;
        let (wu, hu) = (
            self.width as f64 * self.cell_um,
            self.height as f64 * self.cell_um,
        );
        if !(x.is_finite() && y.is_finite()) || x < 0.0 || y < 0.0 || x > wu || y > hu {
            return None;
        }
        let c = ((x / self.cell_um).floor() as u32).min(self.width - 1);
        let r = (((hu - y) / self.cell_um).floor() as u32).min(self.height - 1);
        Some(self.distance_um(c, r))
    }

    /// The grid with every cell whose distance is `≤ radius_um` blocked (see [`inflate`]).
    pub fn inflated(&self, radius_um: f64) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(self.width, self.height, self.cell_um)
            .expect("a distance field has the valid dimensions of its grid");
        // Compare in squared cells with a tiny relative slack so that exact lattice distances
        // (e.g. radius 3 cells, a cell 3 cells away) count as within the radius.
        let rc = radius_um / self.cell_um;
        let lim = rc * rc * (1.0 + 1e-12);
        let w = self.width as usize;
        for (i, &d2) in self.dist2_cells.iter().enumerate() {
            if d2 <= lim {
                g.set_blocked((i % w) as u32, (i / w) as u32, true);
            }
        }
        g
    }
}

/// Inflates the obstacles of `grid` by `radius_um` µm: a cell becomes blocked when its centre is
/// within `radius_um` (inclusive) of the centre of a blocked cell, by the exact Euclidean
/// distance transform ([`DistanceField`]). Blocked cells stay blocked; `radius_um = 0` returns
/// the grid unchanged. A negative or non-finite radius is treated as 0 — validate user input
/// before calling (the CLI does).
pub fn inflate(grid: &OccupancyGrid, radius_um: f64) -> OccupancyGrid {
    let r = if radius_um.is_finite() && radius_um > 0.0 {
        radius_um
    } else {
        0.0
    };
    if r == 0.0 {
        return grid.clone();
    }
    DistanceField::compute(grid).inflated(r)
}

/// Conservative inflation: blocks every cell whose centre is within `radius_um` (inclusive) of
/// a blocked cell's *square* (the true obstacle geometry), not only of its centre as
/// [`inflate`] does. The distance from a centre to the square of a blocked cell `(Δc, Δr)`
/// cells away is exactly `cell·hypot(max(|Δc| − ½, 0), max(|Δr| − ½, 0))`; only blocked cells
/// with a free 4-neighbour can be nearest (the union's boundary is made of their edges), so
/// each of those stamps the disc of offsets within the radius. Every free cell of the result
/// therefore has its centre more than `radius_um` from every obstacle square. Blocked cells
/// stay blocked; a radius ≤ 0 or non-finite returns the grid unchanged.
pub fn inflate_true(grid: &OccupancyGrid, radius_um: f64) -> OccupancyGrid {
    let mut out = grid.clone();
    if !(radius_um.is_finite() && radius_um > 0.0) {
        return out;
    }
    let (w, h) = (grid.width as i64, grid.height as i64);
    let rc = radius_um / grid.cell_um;
    let lim = rc * rc * (1.0 + 1e-12);
    // Offsets beyond the map's size cannot land on it: the stencil is clipped to them, and kept
    // as one half-width per row (memory O(rows), whatever the radius).
    let reach = ((rc + 0.5).ceil().min((w.max(h)) as f64)) as i64;
    let inside = |dc: i64, dr: i64| {
        let gx = (dc.abs() as f64 - 0.5).max(0.0);
        let gy = (dr.abs() as f64 - 0.5).max(0.0);
        gx * gx + gy * gy <= lim
    };
    // half[dr + reach] = the largest |dc| ≤ w within the radius on row offset dr (−1: none).
    let half: Vec<i64> = (-reach..=reach)
        .map(|dr| {
            if !inside(0, dr) {
                return -1;
            }
            let gy = (dr.abs() as f64 - 0.5).max(0.0);
            let mut k = (((lim - gy * gy).max(0.0)).sqrt() + 0.5)
                .floor()
                .min(w as f64) as i64;
            while k < w && inside(k + 1, dr) {
                k += 1;
            }
            while k > 0 && !inside(k, dr) {
                k -= 1;
            }
            k
        })
        .collect();
    let blocked = |c: i64, r: i64| grid.is_blocked(c as u32, r as u32);
    for (bc, br) in grid.blocked_cells() {
        let (bc, br) = (bc as i64, br as i64);
        let boundary = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|&(dc, dr)| {
            let (c, r) = (bc + dc, br + dr);
            c >= 0 && r >= 0 && c < w && r < h && !blocked(c, r)
        });
        if !boundary {
            continue;
        }
        for (i, &k) in half.iter().enumerate() {
            let r = br + i as i64 - reach;
            if k < 0 || r < 0 || r >= h {
                continue;
            }
            for c in (bc - k).max(0)..=(bc + k).min(w - 1) {
                out.set_blocked(c as u32, r as u32, true);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflate_true_matches_brute_force_point_to_square_distances() {
        // A fixed pseudo-random pattern (xorshift64; the crate has no rand dependency).
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (w, h, cell) = (23u32, 17u32, 10.0);
        let mut g = OccupancyGrid::new(w, h, cell).unwrap();
        for r in 0..h {
            for c in 0..w {
                if next() < 0.15 {
                    g.set_blocked(c, r, true);
                }
            }
        }
        let blocked: Vec<_> = g.blocked_cells().collect();
        for radius in [0.0, 4.0, 5.0, 10.0, 14.9, 25.0, 45.0] {
            let inf = inflate_true(&g, radius);
            let plain = inflate(&g, radius);
            for r in 0..h {
                for c in 0..w {
                    // Exact distance from this centre to the nearest blocked square.
                    let mut best = f64::INFINITY;
                    for &(bc, br) in &blocked {
                        let gx = ((c as f64 - bc as f64).abs() - 0.5).max(0.0);
                        let gy = ((r as f64 - br as f64).abs() - 0.5).max(0.0);
                        best = best.min(cell * gx.hypot(gy));
                    }
                    let want = g.is_blocked(c, r) || (radius > 0.0 && best <= radius + 1e-9);
                    assert_eq!(
                        inf.is_blocked(c, r),
                        want,
                        "cell ({c}, {r}), radius {radius}"
                    );
                    // Never less conservative than the centre-based inflation.
                    if plain.is_blocked(c, r) {
                        assert!(inf.is_blocked(c, r));
                    }
                }
            }
        }
    }

    fn brute(grid: &OccupancyGrid) -> Vec<f64> {
        let blocked: Vec<_> = grid.blocked_cells().collect();
        let mut out = Vec::new();
        for r in 0..grid.height {
            for c in 0..grid.width {
                let mut best = f64::INFINITY;
                for &(bc, br) in &blocked {
                    let dx = c as f64 - bc as f64;
                    let dy = r as f64 - br as f64;
                    best = best.min(dx * dx + dy * dy);
                }
                out.push(best);
            }
        }
        out
    }

    #[test]
    fn edt_matches_brute_force_on_pseudo_random_grids() {
        let mut s = 12345u64;
        for trial in 0..20 {
            let (w, h) = (7 + trial % 13, 5 + (trial * 7) % 17);
            let mut g = OccupancyGrid::new(w, h, 2.5).unwrap();
            for r in 0..h {
                for c in 0..w {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    if (s >> 33) % 100 < (trial as u64 * 4) % 40 + 1 {
                        g.set_blocked(c, r, true);
                    }
                }
            }
            let df = DistanceField::compute(&g);
            let b = brute(&g);
            for (x, y) in df.dist2_cells.iter().zip(&b) {
                assert!(x == y || (x - y).abs() < 1e-9, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn matches_imageproc_edt() {
        use image::{GrayImage, Luma};
        let mut g = OccupancyGrid::new(40, 30, 1.0).unwrap();
        let mut img = GrayImage::new(40, 30);
        for &(c, r) in &[(3u32, 4u32), (20, 20), (39, 0), (10, 29), (25, 5)] {
            g.set_blocked(c, r, true);
            img.put_pixel(c, r, Luma([255]));
        }
        let ip = imageproc::distance_transform::euclidean_squared_distance_transform(&img);
        let df = DistanceField::compute(&g);
        for r in 0..30 {
            for c in 0..40 {
                let a = ip.get_pixel(c, r)[0];
                assert_eq!(df.dist2_cells[(r * 40 + c) as usize], a);
            }
        }
    }

    #[test]
    fn single_obstacle_gives_closed_form_distances_and_disc_inflation() {
        let mut g = OccupancyGrid::new(21, 21, 10.0).unwrap();
        g.set_blocked(10, 10, true);
        let df = DistanceField::compute(&g);
        assert_eq!(df.distance_um(10, 10), 0.0);
        assert!((df.distance_um(13, 14) - 50.0).abs() < 1e-12);
        let inf = df.inflated(50.0);
        for r in 0..21i64 {
            for c in 0..21i64 {
                let d2 = (c - 10).pow(2) + (r - 10).pow(2);
                assert_eq!(inf.is_blocked(c as u32, r as u32), d2 <= 25, "{c},{r}");
            }
        }
        assert_eq!(inflate(&g, 0.0), g);
        let empty = OccupancyGrid::new(3, 3, 1.0).unwrap();
        assert!(
            DistanceField::compute(&empty)
                .distance_um(1, 1)
                .is_infinite()
        );
        assert_eq!(inflate(&empty, 10.0).count_blocked(), 0);
    }
}
