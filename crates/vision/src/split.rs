//! Separating touching blobs: exact Euclidean distance transform inside the blob
//! (Felzenszwalb & Huttenlocher 2012), markers where the distance exceeds half the widest neck
//! that still separates, then a watershed flood of −distance from the markers (Meyer's
//! priority flooding). A robot touching an obstacle over a neck narrower than the robot is
//! split there instead of being merged with it.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::components::Run;
use helinav_core::grid8::NEIGHBOURS_8;

/// A blob's pixels as a 0/1 mask over its bounding box padded by one background pixel.
struct LocalMask {
    x0: i64,
    y0: i64,
    w: usize,
    h: usize,
    on: Vec<bool>,
}

impl LocalMask {
    fn of(runs: &[Run]) -> LocalMask {
        let x0 = runs.iter().map(|r| r.x0).min().unwrap_or(0) as i64 - 1;
        let x1 = runs.iter().map(|r| r.x1).max().unwrap_or(0) as i64 + 1;
        let y0 = runs.iter().map(|r| r.y).min().unwrap_or(0) as i64 - 1;
        let y1 = runs.iter().map(|r| r.y).max().unwrap_or(0) as i64 + 2;
        let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
        let mut on = vec![false; w * h];
        for r in runs {
            let row = (r.y as i64 - y0) as usize * w;
            for x in r.x0..r.x1 {
                on[row + (x as i64 - x0) as usize] = true;
            }
        }
        LocalMask { x0, y0, w, h, on }
    }
}

/// Exact squared Euclidean distance from each cell to the nearest cell where `zero` is true,
/// on a `w` × `h` grid (row-major), cell centres one unit apart; `f64::INFINITY` without any.
/// Computed by imageproc's `euclidean_squared_distance_transform`.
pub fn squared_edt(zero: &[bool], w: usize, h: usize) -> Vec<f64> {
    if !zero.iter().any(|&z| z) {
        return vec![f64::INFINITY; w * h];
    }
    let mask = image::GrayImage::from_fn(w as u32, h as u32, |x, y| {
        image::Luma([u8::from(zero[y as usize * w + x as usize]) * 255])
    });
    imageproc::distance_transform::euclidean_squared_distance_transform(&mask).into_raw()
}

/// The 8-neighbours of pixel `p` (row-major index) that lie inside the `w` × `h` grid.
#[inline]
fn neighbours(p: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (px, py) = ((p % w) as i64, (p / w) as i64);
    // Raster order: the flood's tie-break (first labelled neighbour of equal distance) uses it.
    NEIGHBOURS_8.into_iter().filter_map(move |(dx, dy, _)| {
        let (qx, qy) = (px + dx, py + dy);
        (qx >= 0 && qy >= 0 && qx < w as i64 && qy < h as i64)
            .then(|| qy as usize * w + qx as usize)
    })
}

/// Splits a blob at necks narrower than `neck_px` (px). Returns the parts' runs when the
/// blob has two or more cores whose distance to the background peaks at least
/// `neck_px / 2 + 1` px, each part holding at least `min_pixels` pixels; `None` otherwise.
pub fn split_at_necks(runs: &[Run], neck_px: f64, min_pixels: usize) -> Option<Vec<Vec<Run>>> {
    if runs.is_empty() || neck_px.is_nan() || neck_px <= 0.0 {
        return None;
    }
    let m = LocalMask::of(runs);
    let (w, h) = (m.w, m.h);
    let zero: Vec<bool> = m.on.iter().map(|&b| !b).collect();
    let d2 = squared_edt(&zero, w, h);
    let dist: Vec<f64> = d2.iter().map(|x| x.sqrt()).collect();
    let core = 0.5 * neck_px;
    let dynamic = 1.0;
    // Markers: 8-connected components of {d > core} whose peak is ≥ core + dynamic.
    let mut label = vec![0u32; w * h];
    let mut next = 1u32;
    let mut stack = Vec::new();
    let mut marker_pixels: Vec<Vec<usize>> = Vec::new();
    for start in 0..w * h {
        if !m.on[start] || dist[start] <= core || label[start] != 0 {
            continue;
        }
        let mut members = vec![start];
        label[start] = next;
        stack.push(start);
        let mut peak = dist[start];
        while let Some(p) = stack.pop() {
            for q in neighbours(p, w, h) {
                if m.on[q] && dist[q] > core && label[q] == 0 {
                    label[q] = next;
                    peak = peak.max(dist[q]);
                    members.push(q);
                    stack.push(q);
                }
            }
        }
        if peak >= core + dynamic {
            marker_pixels.push(members);
            next += 1;
        } else {
            for q in members {
                label[q] = 0;
            }
        }
    }
    if marker_pixels.len() < 2 {
        return None;
    }
    // Relabel markers 1..=k densely (rejected ones were reset and their numbers reused).
    for (k, members) in marker_pixels.iter().enumerate() {
        for &q in members {
            label[q] = k as u32 + 1;
        }
    }
    // Priority flood: highest distance first; ties by pixel order (deterministic).
    let mut heap: BinaryHeap<(u64, Reverse<usize>)> = BinaryHeap::new();
    let key = |d: f64| (d * 1024.0) as u64;
    let mut queued = vec![false; w * h];
    for members in &marker_pixels {
        for &p in members {
            queued[p] = true;
        }
    }
    for members in &marker_pixels {
        for &p in members {
            for q in neighbours(p, w, h) {
                if m.on[q] && !queued[q] {
                    queued[q] = true;
                    heap.push((key(dist[q]), Reverse(q)));
                }
            }
        }
    }
    while let Some((_, Reverse(p))) = heap.pop() {
        // Take the label of the labelled neighbour with the largest distance.
        let mut best: Option<(f64, u32)> = None;
        for q in neighbours(p, w, h) {
            if label[q] != 0 && best.is_none_or(|b| dist[q] > b.0) {
                best = Some((dist[q], label[q]));
            }
        }
        if let Some((_, l)) = best {
            label[p] = l;
        }
        for q in neighbours(p, w, h) {
            if m.on[q] && !queued[q] {
                queued[q] = true;
                heap.push((key(dist[q]), Reverse(q)));
            }
        }
    }
    // Back to runs per label.
    let k = marker_pixels.len();
    let mut parts: Vec<Vec<Run>> = vec![Vec::new(); k];
    for y in 0..h {
        let mut x = 0;
        while x < w {
            let l = label[y * w + x];
            if l == 0 || !m.on[y * w + x] {
                x += 1;
                continue;
            }
            let s = x;
            while x < w && label[y * w + x] == l && m.on[y * w + x] {
                x += 1;
            }
            parts[l as usize - 1].push(Run {
                y: (y as i64 + m.y0) as u32,
                x0: (s as i64 + m.x0) as u32,
                x1: (x as i64 + m.x0) as u32,
            });
        }
    }
    parts.retain(|p| p.iter().map(|r| r.len() as usize).sum::<usize>() >= min_pixels);
    if parts.len() < 2 { None } else { Some(parts) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc_runs(cu: f64, cv: f64, r: f64) -> Vec<Run> {
        let mut out = Vec::new();
        for y in (cv - r).floor() as i64..=(cv + r).ceil() as i64 {
            let dy = y as f64 - cv;
            if dy.abs() > r {
                continue;
            }
            let half = (r * r - dy * dy).sqrt();
            let x0 = (cu - half).ceil() as i64;
            let x1 = (cu + half).floor() as i64 + 1;
            if x1 > x0 {
                out.push(Run {
                    y: y as u32,
                    x0: x0 as u32,
                    x1: x1 as u32,
                });
            }
        }
        out
    }

    fn union_runs(a: &[Run], b: &[Run]) -> Vec<Run> {
        let mut px = std::collections::BTreeSet::new();
        for r in a.iter().chain(b) {
            for x in r.x0..r.x1 {
                px.insert((r.y, x));
            }
        }
        let mut out: Vec<Run> = Vec::new();
        for (y, x) in px {
            match out.last_mut() {
                Some(l) if l.y == y && l.x1 == x => l.x1 += 1,
                _ => out.push(Run {
                    y,
                    x0: x,
                    x1: x + 1,
                }),
            }
        }
        out
    }

    #[test]
    fn edt_matches_brute_force() {
        let (w, h) = (13usize, 9usize);
        let zero: Vec<bool> = (0..w * h).map(|i| (i * 7919) % 11 == 0).collect();
        let d = squared_edt(&zero, w, h);
        for y in 0..h {
            for x in 0..w {
                let mut best = f64::INFINITY;
                for yy in 0..h {
                    for xx in 0..w {
                        if zero[yy * w + xx] {
                            let dd = ((x as f64 - xx as f64).powi(2)
                                + (y as f64 - yy as f64).powi(2))
                            .min(best);
                            best = dd;
                        }
                    }
                }
                assert_eq!(d[y * w + x], best, "at ({x}, {y})");
            }
        }
    }

    #[test]
    fn two_overlapping_discs_split_at_the_neck() {
        // Radii 20 and 12, centres 30 apart: the neck is 2·√(12² − ((30²+12²−20²)/60)²) wide.
        let a = disc_runs(50.0, 50.0, 20.0);
        let b = disc_runs(80.0, 50.0, 12.0);
        let u = union_runs(&a, &b);
        let parts = split_at_necks(&u, 18.0, 10).expect("split");
        assert_eq!(parts.len(), 2);
        let mut centres: Vec<f64> = parts
            .iter()
            .map(|p| {
                let n: f64 = p.iter().map(|r| r.len() as f64).sum();
                p.iter()
                    .map(|r| (r.x0 + r.x1 - 1) as f64 * 0.5 * r.len() as f64)
                    .sum::<f64>()
                    / n
            })
            .collect();
        centres.sort_by(f64::total_cmp);
        assert!(
            (centres[0] - 50.0).abs() < 2.0 && (centres[1] - 80.0).abs() < 2.0,
            "{centres:?}"
        );
        // One disc alone is never split.
        assert!(split_at_necks(&a, 18.0, 10).is_none());
    }
}
