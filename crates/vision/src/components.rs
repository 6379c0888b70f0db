//! Connected components of the dark pixels (8-connectivity, as OpenCV's default), found
//! run by run: each row is scanned for runs of pixels ≤ threshold (bright stretches skipped
//! 32 pixels at a time), and runs of consecutive rows that touch are merged by union–find.

use crate::region::{PixelRect, View};

/// A horizontal run of dark pixels: row `y`, columns `x0 .. x1` (exclusive), full frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Row.
    pub y: u32,
    /// First column.
    pub x0: u32,
    /// One past the last column.
    pub x1: u32,
}

impl Run {
    /// Number of pixels.
    pub fn len(&self) -> u32 {
        self.x1 - self.x0
    }

    /// True for a run without pixels (never produced by the labeller).
    pub fn is_empty(&self) -> bool {
        self.x1 == self.x0
    }
}

/// One 8-connected set of dark pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Its runs, ordered by row, then column.
    pub runs: Vec<Run>,
    /// Number of pixels.
    pub pixel_count: usize,
    /// Bounding box.
    pub bbox: PixelRect,
    /// True when it reaches the edge of the processed region (it may be clipped).
    pub touches_border: bool,
}

impl Component {
    /// Builds a component from runs (any order; they are sorted).
    pub fn from_runs(mut runs: Vec<Run>, region: &PixelRect) -> Component {
        runs.sort_by_key(|r| (r.y, r.x0));
        let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
        let mut n = 0usize;
        for r in &runs {
            x0 = x0.min(r.x0);
            x1 = x1.max(r.x1);
            y0 = y0.min(r.y);
            y1 = y1.max(r.y + 1);
            n += r.len() as usize;
        }
        let bbox = if runs.is_empty() {
            PixelRect::default()
        } else {
            PixelRect::new(x0, y0, x1 - x0, y1 - y0)
        };
        let touches_border = !runs.is_empty()
            && (bbox.x0 <= region.x0
                || bbox.y0 <= region.y0
                || bbox.x1() >= region.x1()
                || bbox.y1() >= region.y1());
        Component {
            runs,
            pixel_count: n,
            bbox,
            touches_border,
        }
    }
}

/// Appends the runs of pixels ≤ `t` of one row (`x_off` = column of `row[0]`).
#[inline]
fn row_runs(row: &[u8], t: u8, x_off: u32, y: u32, out: &mut Vec<Run>) {
    let n = row.len();
    let mut i = 0;
    while i < n {
        while i + 32 <= n && row[i..i + 32].iter().fold(u8::MAX, |m, &b| m.min(b)) > t {
            i += 32;
        }
        while i < n && row[i] > t {
            i += 1;
        }
        if i >= n {
            break;
        }
        let s = i;
        while i < n && row[i] <= t {
            i += 1;
        }
        out.push(Run {
            y,
            x0: x_off + s as u32,
            x1: x_off + i as u32,
        });
    }
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[i as usize];
        parent[i as usize] = parent[p as usize];
        i = p;
    }
    i
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// All runs of pixels ≤ `threshold` in the view, row by row.
pub fn dark_runs(view: &View, threshold: u8) -> Vec<Run> {
    let r = view.rect();
    let mut runs = Vec::new();
    for y in r.y0..r.y1() {
        row_runs(view.row(y), threshold, r.x0, y, &mut runs);
    }
    runs
}

/// Groups runs (ordered by row, then column, as [`dark_runs`] gives them) into 8-connected
/// components, keeping those with at least `min_pixels` pixels. `region` is the processed
/// rectangle (for [`Component::touches_border`]).
pub fn group_runs(runs: &[Run], region: &PixelRect, min_pixels: usize) -> Vec<Component> {
    let n = runs.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    // Start index of the previous row's runs, and of the current row's.
    let mut prev_start = 0usize;
    let mut prev_end = 0usize;
    let mut i = 0usize;
    while i < n {
        let y = runs[i].y;
        let cur_start = i;
        while i < n && runs[i].y == y {
            i += 1;
        }
        let cur_end = i;
        let has_prev = prev_end > prev_start && runs[prev_start].y + 1 == y;
        if has_prev {
            let mut j = prev_start;
            for c in cur_start..cur_end {
                let cur = runs[c];
                while j < prev_end && runs[j].x1 < cur.x0 {
                    j += 1;
                }
                let mut k = j;
                while k < prev_end && runs[k].x0 <= cur.x1 {
                    union(&mut parent, c as u32, k as u32);
                    k += 1;
                }
            }
        }
        prev_start = cur_start;
        prev_end = cur_end;
    }
    // Collect runs per root.
    let mut index_of_root = vec![u32::MAX; n];
    let mut groups: Vec<Vec<Run>> = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        let root = find(&mut parent, k as u32) as usize;
        if index_of_root[root] == u32::MAX {
            index_of_root[root] = groups.len() as u32;
            groups.push(Vec::new());
        }
        groups[index_of_root[root] as usize].push(*run);
    }
    groups
        .into_iter()
        .filter(|g| g.iter().map(|r| r.len() as usize).sum::<usize>() >= min_pixels)
        .map(|g| Component::from_runs(g, region))
        .collect()
}

/// The 8-connected components of pixels ≤ `threshold` in the view with at least
/// `min_pixels` pixels.
pub fn label(view: &View, threshold: u8, min_pixels: usize) -> Vec<Component> {
    group_runs(&dark_runs(view, threshold), &view.rect(), min_pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view_of(rows: &[&str]) -> (Vec<u8>, u32, u32) {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let data = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| if b == b'#' { 0u8 } else { 255u8 }))
            .collect();
        (data, w, h)
    }

    #[test]
    fn eight_connectivity_joins_diagonals_only() {
        let (d, w, h) = view_of(&[
            "#.......##", //
            ".#......##", //
            "..#.......", //
            "......#...", //
            ".....#.#..", //
        ]);
        let v = View::from_raw(&d, w, h).unwrap();
        let mut cs = label(&v, 128, 1);
        cs.sort_by_key(|c| c.bbox.x0);
        assert_eq!(cs.len(), 3);
        assert_eq!(cs[0].pixel_count, 3);
        assert_eq!(cs[1].pixel_count, 3); // the V at the bottom
        assert_eq!(cs[2].pixel_count, 4);
        assert_eq!(cs[2].bbox, PixelRect::new(8, 0, 2, 2));
        assert!(cs[2].touches_border);
    }

    #[test]
    fn u_shape_merges_and_long_rows_use_the_fast_skip() {
        let mut rows = vec![String::new(); 4];
        for (y, r) in rows.iter_mut().enumerate() {
            for x in 0..100 {
                let dark = (x == 40 || x == 90) || (y == 3 && (40..=90).contains(&x));
                r.push(if dark { '#' } else { '.' });
            }
        }
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        let (d, w, h) = view_of(&refs);
        let v = View::from_raw(&d, w, h).unwrap();
        let cs = label(&v, 128, 1);
        assert_eq!(cs.len(), 1);
        assert_eq!(cs[0].pixel_count, 3 + 3 + 51);
        assert_eq!(label(&v, 128, 58).len(), 0);
    }
}
