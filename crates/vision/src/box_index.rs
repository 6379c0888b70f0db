//! A uniform-grid spatial hash of pixel rectangles: which rectangles overlap a query rectangle,
//! in near-linear time over a frame (docs/design.md §3.7). `detect` asks it, for each blob, for
//! the other blobs whose rings may reach its own; comparing every blob with every other was
//! quadratic in the blob count.

use crate::region::PixelRect;

/// Rectangles bucketed into square cells of `cell_px` pixels.
#[derive(Debug, Clone)]
pub struct BoxIndex {
    cell_px: u32,
    cols: u32,
    rows: u32,
    /// Per cell, the indices of the rectangles that overlap it (ascending).
    buckets: Vec<Vec<u32>>,
    boxes: Vec<PixelRect>,
}

impl BoxIndex {
    /// Indexes `boxes` (empty ones are never returned). The cell size is chosen from the
    /// rectangles' median size so that a rectangle covers few cells; the number of cells is at
    /// most four per rectangle (plus one), whatever the coordinates.
    pub fn new(boxes: &[PixelRect]) -> BoxIndex {
        let (mut xmax, mut ymax) = (1u64, 1u64);
        let mut sizes: Vec<u32> = Vec::with_capacity(boxes.len());
        for b in boxes.iter().filter(|b| !b.is_empty()) {
            xmax = xmax.max(b.x1() as u64);
            ymax = ymax.max(b.y1() as u64);
            sizes.push(b.width.max(b.height));
        }
        sizes.sort_unstable();
        let typical = sizes.get(sizes.len() / 2).copied().unwrap_or(1).max(1) as u64;
        // Grow the cell until the grid has at most 4·n + 1 cells.
        let budget = 4 * boxes.len() as u64 + 1;
        let mut cell = typical;
        while xmax.div_ceil(cell) * ymax.div_ceil(cell) > budget {
            cell *= 2;
        }
        let cols = xmax.div_ceil(cell) as u32;
        let rows = ymax.div_ceil(cell) as u32;
        let cell_px = cell.min(u32::MAX as u64) as u32;
        let mut buckets = vec![Vec::new(); cols as usize * rows as usize];
        let mut idx = BoxIndex {
            cell_px,
            cols,
            rows,
            buckets: Vec::new(),
            boxes: boxes.to_vec(),
        };
        for (i, b) in boxes.iter().enumerate() {
            if b.is_empty() {
                continue;
            }
            let (c0, r0, c1, r1) = idx.cell_span(b);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    buckets[(r * cols + c) as usize].push(i as u32);
                }
            }
        }
        idx.buckets = buckets;
        idx
    }

    /// Cells (first column, first row, last column, last row) a non-empty rectangle overlaps,
    /// clamped to the grid.
    fn cell_span(&self, b: &PixelRect) -> (u32, u32, u32, u32) {
        let c = self.cell_px;
        let last = |v: u32, n: u32| (v / c).min(n - 1);
        (
            last(b.x0, self.cols),
            last(b.y0, self.rows),
            last(b.x1().saturating_sub(1), self.cols),
            last(b.y1().saturating_sub(1), self.rows),
        )
    }

    /// Indices (ascending, each once) of the indexed rectangles that overlap `q`.
    pub fn overlapping(&self, q: &PixelRect) -> Vec<usize> {
        if q.is_empty() || self.boxes.is_empty() {
            return Vec::new();
        }
        let (c0, r0, c1, r1) = self.cell_span(q);
        let mut out: Vec<usize> = Vec::new();
        for r in r0..=r1 {
            for c in c0..=c1 {
                for &i in &self.buckets[(r * self.cols + c) as usize] {
                    let i = i as usize;
                    if !q.intersect(&self.boxes[i]).is_empty() {
                        out.push(i);
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small seeded generator (xorshift), so the test needs no random crate.
    fn next(s: &mut u64) -> u64 {
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        *s
    }

    fn random_boxes(n: usize, span: u64, max_size: u64, seed: u64) -> Vec<PixelRect> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                let x = (next(&mut s) % span) as u32;
                let y = (next(&mut s) % span) as u32;
                let w = (next(&mut s) % max_size) as u32;
                let h = (next(&mut s) % max_size) as u32;
                PixelRect::new(x, y, w, h)
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_on_random_boxes() {
        for (seed, n, span, size) in [(1, 300, 500, 20), (2, 200, 100, 60), (3, 50, 4000, 3)] {
            let boxes = random_boxes(n, span, size, seed);
            let idx = BoxIndex::new(&boxes);
            for q in random_boxes(100, span, 3 * size, seed + 100)
                .iter()
                .chain(&boxes)
            {
                let brute: Vec<usize> = (0..boxes.len())
                    .filter(|&j| !q.intersect(&boxes[j]).is_empty())
                    .collect();
                assert_eq!(idx.overlapping(q), brute, "query {q:?}");
            }
        }
    }

    #[test]
    fn huge_coordinates_make_few_cells() {
        let boxes = vec![
            PixelRect::new(0, 0, 2, 2),
            PixelRect::new(u32::MAX - 10, u32::MAX - 10, 5, 5),
        ];
        let idx = BoxIndex::new(&boxes);
        assert!(idx.buckets.len() <= 9, "{} cells", idx.buckets.len());
        assert_eq!(idx.overlapping(&PixelRect::new(0, 0, 1, 1)), vec![0]);
        assert_eq!(
            idx.overlapping(&PixelRect::new(u32::MAX - 8, u32::MAX - 8, 1, 1)),
            vec![1]
        );
    }
}
