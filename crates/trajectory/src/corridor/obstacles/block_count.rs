//! A summed-area table of blocked cells: O(1) "is any cell of this rectangle blocked?" and
//! O(log d) "the first blocked line in this direction" queries, for the exact clearance
//! geometry of [`crate::corridor::obstacles`].
//!
//! Cells are indexed as in [`crate::corridor::obstacles`]: column `c` (along x) and bottom-based row `j`
//! (along y), both from 0.

/// Counts of blocked cells over every rectangle anchored at the origin.
#[derive(Debug, Clone)]
pub struct BlockCount {
    w: usize,
    h: usize,
    /// `sum[j*(w+1) + c]`: blocked cells with row < j and column < c (wrapping u32 arithmetic
    /// is exact for any rectangle of fewer than 2³² cells).
    sum: Vec<u32>,
}

impl BlockCount {
    /// Builds the table from a bottom-based, row-major occupancy (`occ[j*w + c]`).
    ///
    /// Panics when `occ.len() != w*h` (an internal invariant of the obstacle index).
    pub fn new(w: usize, h: usize, occ: &[bool]) -> Self {
        assert_eq!(occ.len(), w * h, "occupancy size");
        let stride = w + 1;
        let mut sum = vec![0u32; stride * (h + 1)];
        for j in 0..h {
            let mut row = 0u32;
            for c in 0..w {
                row = row.wrapping_add(occ[j * w + c] as u32);
                sum[(j + 1) * stride + c + 1] = sum[j * stride + c + 1].wrapping_add(row);
            }
        }
        BlockCount { w, h, sum }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.w
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.h
    }

    /// True when some cell with column in `c0..=c1` and row in `j0..=j1` is blocked. Empty
    /// ranges (`c0 > c1` or `j0 > j1`) hold none; indices must be < width / height.
    #[inline]
    pub fn any(&self, c0: usize, c1: usize, j0: usize, j1: usize) -> bool {
        if c0 > c1 || j0 > j1 {
            return false;
        }
        debug_assert!(c1 < self.w && j1 < self.h);
        let s = self.w + 1;
        let (a, b) = (j0 * s, (j1 + 1) * s);
        let n = self.sum[b + c1 + 1]
            .wrapping_sub(self.sum[b + c0])
            .wrapping_sub(self.sum[a + c1 + 1])
            .wrapping_add(self.sum[a + c0]);
        n != 0
    }

    /// [`Self::any`] with the roles of the axes given by `across_rows`: when true, `lines` are
    /// rows and `pos` columns; otherwise `lines` are columns and `pos` rows.
    #[inline]
    pub fn any_lines(&self, across_rows: bool, lines: [usize; 2], pos: [usize; 2]) -> bool {
        if across_rows {
            self.any(pos[0], pos[1], lines[0], lines[1])
        } else {
            self.any(lines[0], lines[1], pos[0], pos[1])
        }
    }
}

/// The smallest marked position in `from..=to`, where `hit(lo, hi)` tells whether any
/// position in `lo..=hi` is marked; `None` when none is. Galloping from `from`, then bisection:
/// O(log(p − from)) calls.
#[inline]
pub fn first_hit(from: usize, to: usize, hit: impl Fn(usize, usize) -> bool) -> Option<usize> {
    if from > to || !hit(from, to) {
        return None;
    }
    let (mut lo, mut step) = (from, 1usize);
    loop {
        let hi = lo.saturating_add(step - 1).min(to);
        if hit(lo, hi) {
            // The mark is in lo..=hi: the smallest m with a mark in lo..=m.
            let (mut l, mut r) = (lo, hi);
            while l < r {
                let m = l + (r - l) / 2;
                if hit(lo, m) {
                    r = m;
                } else {
                    l = m + 1;
                }
            }
            return Some(l);
        }
        lo = hi + 1;
        step = step.saturating_mul(2);
    }
}

/// The largest marked position in `from..=to` (`hit` as in [`first_hit`]); `None` when none
/// is. Galloping down from `to`, then bisection.
#[inline]
pub fn last_hit(from: usize, to: usize, hit: impl Fn(usize, usize) -> bool) -> Option<usize> {
    if from > to || !hit(from, to) {
        return None;
    }
    let (mut hi, mut step) = (to, 1usize);
    loop {
        let lo = hi.saturating_sub(step - 1).max(from);
        if hit(lo, hi) {
            // The mark is in lo..=hi: the largest m with a mark in m..=hi.
            let (mut l, mut r) = (lo, hi);
            while l < r {
                let m = r - (r - l) / 2;
                if hit(m, hi) {
                    l = m;
                } else {
                    r = m - 1;
                }
            }
            return Some(l);
        }
        hi = lo - 1;
        step = step.saturating_mul(2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(w: usize, h: usize, seed: u64) -> Vec<bool> {
        let mut x = seed;
        (0..w * h)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 60) < 3
            })
            .collect()
    }

    #[test]
    fn rectangle_counts_match_brute_force() {
        let (w, h) = (13, 9);
        let occ = grid(w, h, 7);
        let t = BlockCount::new(w, h, &occ);
        for c0 in 0..w {
            for c1 in c0..w {
                for j0 in 0..h {
                    for j1 in j0..h {
                        let want = (j0..=j1).any(|j| (c0..=c1).any(|c| occ[j * w + c]));
                        assert_eq!(t.any(c0, c1, j0, j1), want, "{c0} {c1} {j0} {j1}");
                        assert_eq!(t.any_lines(true, [j0, j1], [c0, c1]), want);
                        assert_eq!(t.any_lines(false, [c0, c1], [j0, j1]), want);
                    }
                }
            }
        }
        assert!(!t.any(3, 2, 0, 8));
        assert!(!t.any(0, 12, 5, 4));
    }

    #[test]
    fn galloping_searches_find_the_first_and_last_hit() {
        for seed in 0..20u64 {
            let n = 1 + (seed as usize * 7) % 90;
            let marks: Vec<bool> = grid(n, 1, seed + 100);
            let hit = |lo: usize, hi: usize| (lo..=hi).any(|i| marks[i]);
            for from in 0..n {
                for to in from..n {
                    let want_first = (from..=to).find(|&i| marks[i]);
                    let want_last = (from..=to).rev().find(|&i| marks[i]);
                    assert_eq!(first_hit(from, to, hit), want_first);
                    assert_eq!(last_hit(from, to, hit), want_last);
                }
            }
            assert_eq!(first_hit(5, 4, hit), None);
            assert_eq!(last_hit(5, 4, hit), None);
        }
    }
}
