//! The occupancy grid: a rectangle of square cells, each free or blocked (docs/design.md §2, §3.1).
//!
//! Cell (column `c`, row `r`) of an `H`-row grid with cell size `s` (µm) covers
//! x ∈ [c·s, (c+1)·s], y ∈ [(H−1−r)·s, (H−r)·s]: row 0 is the top row (largest y), as the first
//! text row of a Moving AI map or the top pixel row of an image.
//!
//! Storage is two padded bitsets (one per row, and a transposed one per column), so that the
//! block-based JPS can scan 64 cells per machine word in both directions; every cell outside the
//! grid reads as blocked (there is no implicit free border: moves off the grid are not allowed).

use crate::error::GridError;

/// Padding, in bits, on each side of a padded bit line: one whole word, all ones (blocked).
pub(crate) const PAD: usize = 64;

/// A 2-D occupancy grid. Plain data: `width` × `height` cells of `cell_um` µm, and which are
/// blocked. Do not change `width`/`height` after construction (the bit storage is sized by them).
#[derive(Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Number of columns (cells along x).
    pub width: u32,
    /// Number of rows (cells along y; row 0 is the top, largest y).
    pub height: u32,
    /// Side of one square cell, µm (> 0, finite).
    pub cell_um: f64,
    /// Row bits: line `r + 1` holds row `r`, bit `PAD + c` is column `c`; 1 = blocked.
    rows: Vec<u64>,
    /// Words per padded row line.
    row_stride: usize,
    /// Column bits (transposed): line `c + 1` holds column `c`, bit `PAD + r` is row `r`.
    cols: Vec<u64>,
    /// Words per padded column line.
    col_stride: usize,
}

impl std::fmt::Debug for OccupancyGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OccupancyGrid")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("cell_um", &self.cell_um)
            .field("blocked", &self.count_blocked())
            .finish()
    }
}

/// Largest number of cells a grid may hold (indices are `u32`).
pub const MAX_CELLS: u64 = 1 << 31;

/// The cell sizes a grid may have, µm: from 10 nm (far below any microscope's pixel) to 1 mm
/// (a dish a few cells wide). Outside it the geometry's arithmetic loses its meaning (1e-6 µm
/// cells overflow the planners' integer coordinates, 1e20 µm ones their lengths).
pub const CELL_UM_RANGE: [f64; 2] = [0.01, 1000.0];

fn all_ones_lines(lines: usize, stride: usize) -> Vec<u64> {
    vec![u64::MAX; lines * stride]
}

impl OccupancyGrid {
    /// An all-free grid of `width` × `height` cells of `cell_um` µm.
    ///
    /// Errors when a size is zero, the grid would exceed [`MAX_CELLS`], or `cell_um` is outside
    /// [`CELL_UM_RANGE`].
    pub fn new(width: u32, height: u32, cell_um: f64) -> Result<Self, GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::BadArgument(format!(
                "grid size must be at least 1 × 1 cells, got {width} × {height}"
            )));
        }
        if (width as u64) * (height as u64) > MAX_CELLS {
            return Err(GridError::BadArgument(format!(
                "grid of {width} × {height} cells is too large (max {MAX_CELLS} cells)"
            )));
        }
        if !(CELL_UM_RANGE[0]..=CELL_UM_RANGE[1]).contains(&cell_um) {
            return Err(GridError::BadArgument(format!(
                "cell size must be {} to {} µm, got {cell_um}",
                CELL_UM_RANGE[0], CELL_UM_RANGE[1]
            )));
        }
        let (w, h) = (width as usize, height as usize);
        // One extra word so that an unaligned 64-bit load starting at the last column is in range.
        let row_stride = (PAD + w + PAD).div_ceil(64) + 1;
        let col_stride = (PAD + h + PAD).div_ceil(64) + 1;
        let mut g = OccupancyGrid {
            width,
            height,
            cell_um,
            rows: all_ones_lines(h + 2, row_stride),
            row_stride,
            cols: all_ones_lines(w + 2, col_stride),
            col_stride,
        };
        // Clear the interior bits (free cells).
        for r in 0..h {
            let line = &mut g.rows[(r + 1) * row_stride..(r + 2) * row_stride];
            for c in 0..w {
                let b = PAD + c;
                line[b / 64] &= !(1u64 << (b % 64));
            }
        }
        for c in 0..w {
            let line = &mut g.cols[(c + 1) * col_stride..(c + 2) * col_stride];
            for r in 0..h {
                let b = PAD + r;
                line[b / 64] &= !(1u64 << (b % 64));
            }
        }
        Ok(g)
    }

    /// A grid from text rows, the first row the top one (row 0): `#`, `@`, `T`, `O` and `W`
    /// are blocked, any other character is free. Errors when there is no row, a row is empty
    /// or the rows differ in length (as [`OccupancyGrid::new`] for the size and `cell_um`).
    pub fn from_rows(rows: &[&str], cell_um: f64) -> Result<Self, GridError> {
        let w = rows.first().map_or(0, |r| r.chars().count());
        if let Some((r, line)) = rows
            .iter()
            .enumerate()
            .find(|(_, l)| l.chars().count() != w)
        {
            return Err(GridError::BadArgument(format!(
                "grid row {r} has {} cells, row 0 has {w}",
                line.chars().count()
            )));
        }
        let mut g = OccupancyGrid::new(w as u32, rows.len() as u32, cell_um)?;
        for (r, line) in rows.iter().enumerate() {
            for (c, ch) in line.chars().enumerate() {
                if matches!(ch, '#' | '@' | 'T' | 'O' | 'W') {
                    g.set_blocked(c as u32, r as u32, true);
                }
            }
        }
        Ok(g)
    }

    /// Number of cells, `width · height`.
    pub fn len(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// True when (c, r) is a cell of the grid.
    #[inline]
    pub fn in_bounds(&self, c: i64, r: i64) -> bool {
        c >= 0 && r >= 0 && c < self.width as i64 && r < self.height as i64
    }

    /// True when cell (c, r) is blocked. Cells outside the grid are reported blocked.
    #[inline]
    pub fn is_blocked(&self, c: u32, r: u32) -> bool {
        if c >= self.width || r >= self.height {
            return true;
        }
        self.bit(c as i64, r as i64)
    }

    /// Blocked test on signed coordinates; anything off the grid is blocked.
    #[inline]
    pub fn is_blocked_i(&self, c: i64, r: i64) -> bool {
        if !self.in_bounds(c, r) {
            return true;
        }
        self.bit(c, r)
    }

    /// Reads the padded row bitset; valid for −1 ≤ r ≤ height and −64 ≤ c ≤ width + 63.
    #[inline]
    pub(crate) fn bit(&self, c: i64, r: i64) -> bool {
        let b = (PAD as i64 + c) as usize;
        let line = (r + 1) as usize * self.row_stride;
        (self.rows[line + b / 64] >> (b % 64)) & 1 == 1
    }

    /// Marks cell (c, r) blocked (`true`) or free. Out-of-range cells are ignored.
    pub fn set_blocked(&mut self, c: u32, r: u32, blocked: bool) {
        if c >= self.width || r >= self.height {
            return;
        }
        let (c, r) = (c as usize, r as usize);
        let b = PAD + c;
        let i = (r + 1) * self.row_stride + b / 64;
        let m = 1u64 << (b % 64);
        let b2 = PAD + r;
        let j = (c + 1) * self.col_stride + b2 / 64;
        let m2 = 1u64 << (b2 % 64);
        if blocked {
            self.rows[i] |= m;
            self.cols[j] |= m2;
        } else {
            self.rows[i] &= !m;
            self.cols[j] &= !m2;
        }
    }

    /// Number of blocked cells.
    pub fn count_blocked(&self) -> usize {
        let mut n = 0;
        for r in 0..self.height {
            for c in 0..self.width {
                n += self.bit(c as i64, r as i64) as usize;
            }
        }
        n
    }

    /// Every blocked cell as (c, r), row by row from the top.
    pub fn blocked_cells(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.height)
            .flat_map(move |r| (0..self.width).map(move |c| (c, r)))
            .filter(move |&(c, r)| self.bit(c as i64, r as i64))
    }

    /// Cell-wise OR with another grid of the same dimensions (cells blocked in either).
    pub fn union_with(&mut self, other: &OccupancyGrid) -> Result<(), GridError> {
        if other.width != self.width || other.height != self.height {
            return Err(GridError::BadArgument(format!(
                "cannot combine a {} × {} grid with a {} × {} grid",
                self.width, self.height, other.width, other.height
            )));
        }
        for (a, b) in self.rows.iter_mut().zip(&other.rows) {
            *a |= *b;
        }
        for (a, b) in self.cols.iter_mut().zip(&other.cols) {
            *a |= *b;
        }
        Ok(())
    }

    /// Width of the covered area, µm (`width · cell_um`).
    pub fn width_um(&self) -> f64 {
        self.width as f64 * self.cell_um
    }

    /// Height of the covered area, µm (`height · cell_um`).
    pub fn height_um(&self) -> f64 {
        self.height as f64 * self.cell_um
    }

    /// The cell containing world point `[x, y]` (µm), or `None` when it lies outside the grid
    /// or is not finite. A point on an edge between cells belongs to the cell right of / below
    /// it; the grid's own right and top edges belong to the last column / first row.
    pub fn cell_of_world(&self, p: [f64; 2]) -> Option<(u32, u32)> {
        let [x, y] = p;
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        if x < 0.0 || y < 0.0 || x > self.width_um() || y > self.height_um() {
            return None;
        }
        let c = ((x / self.cell_um).floor() as i64).min(self.width as i64 - 1);
        // Row counted from the top: y in [(H-1-r)s, (H-r)s].
        let from_top = ((self.height_um() - y) / self.cell_um).floor() as i64;
        let r = from_top.clamp(0, self.height as i64 - 1);
        Some((c as u32, r as u32))
    }

    /// Centre of cell (c, r) in world µm.
    pub fn cell_center_world(&self, c: u32, r: u32) -> [f64; 2] {
        let s = self.cell_um;
        [
            (c as f64 + 0.5) * s,
            (self.height as f64 - 1.0 - r as f64 + 0.5) * s,
        ]
    }

    /// World bounds of cell (c, r): `[x_min, y_min, x_max, y_max]`, µm.
    pub fn cell_bounds_world(&self, c: u32, r: u32) -> [f64; 4] {
        let s = self.cell_um;
        let x0 = c as f64 * s;
        let y0 = (self.height as f64 - 1.0 - r as f64) * s;
        [x0, y0, x0 + s, y0 + s]
    }

    /// 64 row bits of row `r` starting at column `c` (bit i = column c + i); padded area reads
    /// as blocked. Valid for −1 ≤ r ≤ height, −64 ≤ c ≤ width.
    #[inline]
    pub(crate) fn row_bits_fwd(&self, c: i64, r: i64) -> u64 {
        let b = (PAD as i64 + c) as usize;
        let base = (r + 1) as usize * self.row_stride + b / 64;
        load64(&self.rows, base, b % 64)
    }

    /// 64 row bits of row `r` ending at column `c` (bit 63 = column c, bit 63 − i = column c − i).
    /// Valid for −1 ≤ r ≤ height, 0 ≤ c + 1 and c ≤ width + 63.
    #[inline]
    pub(crate) fn row_bits_bwd(&self, c: i64, r: i64) -> u64 {
        let b = (PAD as i64 + c - 63) as usize;
        let base = (r + 1) as usize * self.row_stride + b / 64;
        load64(&self.rows, base, b % 64)
    }

    /// Like [`Self::row_bits_fwd`] on the transposed grid: 64 bits of column `c` from row `r`
    /// downward (bit i = row r + i).
    #[inline]
    pub(crate) fn col_bits_fwd(&self, r: i64, c: i64) -> u64 {
        let b = (PAD as i64 + r) as usize;
        let base = (c + 1) as usize * self.col_stride + b / 64;
        load64(&self.cols, base, b % 64)
    }

    /// Like [`Self::row_bits_bwd`] on the transposed grid: bit 63 = row r, bit 63 − i = row r − i.
    #[inline]
    pub(crate) fn col_bits_bwd(&self, r: i64, c: i64) -> u64 {
        let b = (PAD as i64 + r - 63) as usize;
        let base = (c + 1) as usize * self.col_stride + b / 64;
        load64(&self.cols, base, b % 64)
    }
}

/// Unaligned 64-bit load: bits `off..off+64` counted from word `base`.
#[inline]
fn load64(v: &[u64], base: usize, off: usize) -> u64 {
    if off == 0 {
        v[base]
    } else {
        (v[base] >> off) | (v[base + 1] << (64 - off))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_cell_round_trip_follows_spec_frame() {
        let g = OccupancyGrid::new(4, 3, 10.0).unwrap();
        // Row 0 is the top: y in [20, 30].
        assert_eq!(g.cell_of_world([5.0, 25.0]), Some((0, 0)));
        assert_eq!(g.cell_of_world([35.0, 5.0]), Some((3, 2)));
        assert_eq!(g.cell_center_world(0, 0), [5.0, 25.0]);
        assert_eq!(g.cell_bounds_world(3, 2), [30.0, 0.0, 40.0, 10.0]);
        assert_eq!(g.cell_of_world([40.0, 30.0]), Some((3, 0)));
        assert_eq!(g.cell_of_world([40.1, 3.0]), None);
        assert_eq!(g.cell_of_world([-0.1, 3.0]), None);
        assert_eq!(g.cell_of_world([f64::NAN, 3.0]), None);
        for r in 0..3 {
            for c in 0..4 {
                assert_eq!(g.cell_of_world(g.cell_center_world(c, r)), Some((c, r)));
            }
        }
    }

    #[test]
    fn bits_agree_with_cells_in_both_layouts() {
        let mut g = OccupancyGrid::new(130, 70, 1.0).unwrap();
        let cells = [(0, 0), (63, 5), (64, 5), (129, 69), (100, 0), (7, 68)];
        for &(c, r) in &cells {
            g.set_blocked(c, r, true);
        }
        assert_eq!(g.count_blocked(), cells.len());
        for r in -1..=70i64 {
            for c in -1..=130i64 {
                let want = !g.in_bounds(c, r) || cells.contains(&(c as u32, r as u32));
                assert_eq!(g.is_blocked_i(c, r), want);
                let f = g.row_bits_fwd(c, r) & 1 == 1;
                let b = g.row_bits_bwd(c, r) >> 63 == 1;
                assert_eq!(f, want, "fwd {c},{r}");
                assert_eq!(b, want, "bwd {c},{r}");
                let cf = g.col_bits_fwd(r, c) & 1 == 1;
                let cb = g.col_bits_bwd(r, c) >> 63 == 1;
                assert_eq!(cf, want, "col fwd {c},{r}");
                assert_eq!(cb, want, "col bwd {c},{r}");
            }
        }
        // A whole forward word: bit i is column c + i.
        let w = g.row_bits_fwd(60, 5);
        assert_eq!(w & 0b1_1111, 0b1_1000);
        g.set_blocked(63, 5, false);
        assert!(!g.is_blocked(63, 5));
        assert_eq!(g.col_bits_fwd(5, 63) & 1, 0);
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(OccupancyGrid::new(0, 3, 1.0).is_err());
        assert!(OccupancyGrid::new(3, 3, 0.0).is_err());
        assert!(OccupancyGrid::new(3, 3, f64::NAN).is_err());
        assert!(OccupancyGrid::new(3, 3, -1.0).is_err());
        assert!(OccupancyGrid::new(1 << 16, 1 << 16, 1.0).is_err());
    }

    #[test]
    fn from_rows_reads_blocked_characters_and_refuses_ragged_rows() {
        let g = OccupancyGrid::from_rows(&["#.@", "TOW", ".G."], 4.0).unwrap();
        assert_eq!((g.width, g.height, g.cell_um), (3, 3, 4.0));
        let want = [(0, 0), (2, 0), (0, 1), (1, 1), (2, 1)];
        assert_eq!(g.blocked_cells().collect::<Vec<_>>(), want);
        let err = OccupancyGrid::from_rows(&["..", "..."], 1.0).unwrap_err();
        assert!(err.to_string().contains("row 1 has 3 cells"), "{err}");
        assert!(OccupancyGrid::from_rows(&[], 1.0).is_err());
        assert!(OccupancyGrid::from_rows(&["."], 0.0).is_err());
    }
}
