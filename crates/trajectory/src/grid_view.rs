//! The narrow interface corridors and verification need from an occupancy grid.
//!
//! Cell (column `c`, row `r`) of an `H`-row grid with cell size `s` covers
//! x ∈ [c·s, (c+1)·s], y ∈ [(H−1−r)·s, (H−r)·s] (SPEC.md §2): row 0 is the top row.
//! `helinav_planning::OccupancyGrid` implements this trait; [`CellGrid`] is a minimal
//! stand-alone grid for tests and examples.

/// Read-only view of an occupancy grid.
pub trait GridView {
    /// Number of columns (cells along x).
    fn width(&self) -> u32;
    /// Number of rows (cells along y; row 0 is the top).
    fn height(&self) -> u32;
    /// Side of one square cell, µm.
    fn cell_um(&self) -> f64;
    /// True when cell (column `c`, row `r`) is an obstacle. Only called in bounds.
    fn is_blocked(&self, c: u32, r: u32) -> bool;
}

/// A minimal occupancy grid: `width × height` cells of `cell_um` µm, row-major from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct CellGrid {
    /// Number of columns.
    pub width: u32,
    /// Number of rows (row 0 at the top, largest y).
    pub height: u32,
    /// Cell side, µm.
    pub cell_um: f64,
    /// `blocked[r * width + c]`.
    pub blocked: Vec<bool>,
}

impl CellGrid {
    /// An all-free grid.
    pub fn new(width: u32, height: u32, cell_um: f64) -> Self {
        CellGrid {
            width,
            height,
            cell_um,
            blocked: vec![false; width as usize * height as usize],
        }
    }

    /// A grid from text rows (first row = top): `#`, `@`, `T`, `O`, `W` are blocked, anything
    /// else is free. All rows must have the same length.
    pub fn from_rows(rows: &[&str], cell_um: f64) -> Self {
        let h = rows.len() as u32;
        let w = rows.first().map_or(0, |r| r.chars().count()) as u32;
        let mut g = CellGrid::new(w, h, cell_um);
        for (r, line) in rows.iter().enumerate() {
            assert_eq!(line.chars().count() as u32, w, "ragged grid row {r}");
            for (c, ch) in line.chars().enumerate() {
                g.blocked[r * w as usize + c] = matches!(ch, '#' | '@' | 'T' | 'O' | 'W');
            }
        }
        g
    }

    /// Marks cell (c, r) blocked or free.
    pub fn set(&mut self, c: u32, r: u32, blocked: bool) {
        self.blocked[r as usize * self.width as usize + c as usize] = blocked;
    }
}

impl GridView for CellGrid {
    fn width(&self) -> u32 {
        self.width
    }
    fn height(&self) -> u32 {
        self.height
    }
    fn cell_um(&self) -> f64 {
        self.cell_um
    }
    fn is_blocked(&self, c: u32, r: u32) -> bool {
        self.blocked[r as usize * self.width as usize + c as usize]
    }
}
