//! The 8-neighbourhood of a square grid cell, written once for every grid of helinav (the
//! planning grids, the camera's pixel masks).
//!
//! Offsets are `(dx, dy)` in cells: `dx` along the columns (x), `dy` along the rows, rows counted
//! from the top (row 0 is the top edge, docs/design.md §2), so `dy = −1` is the row above. The
//! order is raster order over the 3 × 3 block (top row left to right, then the middle row, then
//! the bottom row); code whose result depends on the visiting order (ties in the camera's
//! blob split) relies on it.

/// The eight neighbours `(dx, dy, diagonal)` of a cell, in raster order; `diagonal` is true
/// for the four corner moves (step length √2 cells, the others 1 cell).
pub const NEIGHBOURS_8: [(i64, i64, bool); 8] = [
    (-1, -1, true),
    (0, -1, false),
    (1, -1, true),
    (-1, 0, false),
    (1, 0, false),
    (-1, 1, true),
    (0, 1, false),
    (1, 1, true),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_the_3x3_block_without_its_centre_in_raster_order() {
        // Independent enumeration: every (dx, dy) ≠ (0, 0) of the 3 × 3 block, row by row.
        let mut want = Vec::new();
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                if (dx, dy) != (0, 0) {
                    want.push((dx, dy, dx != 0 && dy != 0));
                }
            }
        }
        assert_eq!(NEIGHBOURS_8.to_vec(), want);
    }
}
