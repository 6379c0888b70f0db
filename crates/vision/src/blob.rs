//! Measuring one blob: intensity-weighted moments over its pixels and a ring of
//! sub-threshold pixels around it (so that anti-aliased and blurred edges count), excluding
//! any pixel that lies within the ring of another blob; then centroid, body axis, axis
//! lengths, convex hull and solidity.

use crate::components::Run;
use crate::hull::{polygon_area, runs_hull};
use crate::moments::Moments;
use crate::region::{PixelRect, View};
use crate::threshold::Levels;

/// A measured dark blob (image frame, px).
#[derive(Debug, Clone, PartialEq)]
pub struct Blob {
    /// Intensity-weighted area Σ w, px² (the covered area for an anti-aliased rendering).
    pub area_px: f64,
    /// Number of dark (≤ threshold) pixels.
    pub pixel_count: usize,
    /// Intensity-weighted centroid u, px.
    pub u: f64,
    /// Intensity-weighted centroid v, px.
    pub v: f64,
    /// Major-axis direction, rad, from +u toward −v, in (−π/2, π/2].
    pub axis_rad: f64,
    /// Major axis length 4√λ1 (blur removed), px.
    pub length_px: f64,
    /// Minor axis length 4√λ2 (blur removed), px.
    pub width_px: f64,
    /// The intensity-weighted moments.
    pub moments: Moments,
    /// The binary moments of the dark pixels alone (what `cv2.moments` of the mask gives).
    pub binary_moments: Moments,
    /// Bounding box of the dark pixels.
    pub bbox: PixelRect,
    /// Convex hull of the dark pixels' squares, px, (u, v) vertices.
    pub hull_px: Vec<[f64; 2]>,
    /// Area of the dark pixels / area of their convex hull (1 for a convex blob).
    pub solidity: f64,
    /// The blob reaches the edge of the processed region (it may be clipped).
    pub touches_border: bool,
    /// The blob is one part of a larger dark region split at a neck.
    pub separated: bool,
    /// The dark pixels.
    pub runs: Vec<Run>,
}

/// Marks runs into a local byte mask (`bit`) over `area`.
fn paint(mask: &mut [u8], area: &PixelRect, runs: &[Run], bit: u8) {
    let w = area.width as usize;
    for r in runs {
        if r.y < area.y0 || r.y >= area.y1() {
            continue;
        }
        let x0 = r.x0.max(area.x0);
        let x1 = r.x1.min(area.x1());
        if x1 <= x0 {
            continue;
        }
        let row = (r.y - area.y0) as usize * w;
        for m in &mut mask[row + (x0 - area.x0) as usize..row + (x1 - area.x0) as usize] {
            *m |= bit;
        }
    }
}

/// Square (Chebyshev) dilation by `r` of the pixels having `bit`, written as `out_bit`:
/// a horizontal then a vertical running-count pass, both row-major.
fn dilate(mask: &mut [u8], w: usize, h: usize, r: usize, bit: u8, out_bit: u8) {
    // Horizontal: tmp[x] = 1 when some pixel of [x − r, x + r] in the row has `bit`.
    let mut tmp = vec![0u8; w * h];
    for y in 0..h {
        let row = &mask[y * w..(y + 1) * w];
        let out = &mut tmp[y * w..(y + 1) * w];
        let mut count = 0usize;
        for &m in row.iter().take(r.min(w)) {
            count += (m & bit != 0) as usize;
        }
        for x in 0..w {
            if x + r < w {
                count += (row[x + r] & bit != 0) as usize;
            }
            if x > r {
                count -= (row[x - r - 1] & bit != 0) as usize;
            }
            out[x] = (count > 0) as u8;
        }
    }
    // Vertical: a running count per column over rows [y − r, y + r].
    let mut count = vec![0u16; w];
    for y in 0..r.min(h) {
        for (c, &t) in count.iter_mut().zip(&tmp[y * w..(y + 1) * w]) {
            *c += t as u16;
        }
    }
    for y in 0..h {
        if y + r < h {
            for (c, &t) in count.iter_mut().zip(&tmp[(y + r) * w..(y + r + 1) * w]) {
                *c += t as u16;
            }
        }
        if y > r {
            for (c, &t) in count.iter_mut().zip(&tmp[(y - r - 1) * w..(y - r) * w]) {
                *c -= t as u16;
            }
        }
        for (m, &c) in mask[y * w..(y + 1) * w].iter_mut().zip(&count) {
            if c > 0 {
                *m |= out_bit;
            }
        }
    }
}

const OWN: u8 = 1;
const OTHER: u8 = 2;
const OWN_NEAR: u8 = 4;
const OTHER_NEAR: u8 = 8;

/// Measures a blob given its dark pixels `runs`, the dark pixels of the other blobs near it
/// (`others`, any that may come within 2·`ring_px`), the frame's levels and the blur variance
/// to remove from the axis lengths (px²). Pixels are read from `view`; the ring is clipped to
/// it. Returns `None` when the weighted area is not positive.
pub fn measure(
    view: &View,
    runs: Vec<Run>,
    others: &[&[Run]],
    levels: &Levels,
    ring_px: u32,
    blur_var_px2: f64,
    touches_border: bool,
) -> Option<Blob> {
    let binary = Moments::of_runs(&runs);
    let pixel_count = binary.m00 as usize;
    if runs.is_empty() {
        return None;
    }
    let bbox = runs_bbox(&runs);
    // Work area: the blob's box grown by twice the ring (so that other blobs' rings are
    // known everywhere in ours), clipped to the view.
    let area = bbox.expand(2 * ring_px).intersect(&view.rect());
    let mask = ring_mask(&area, &runs, others, ring_px);
    let mut m = weighted_moments(view, &area, &mask, levels);
    normalise_to_own_level(&mut m, own_dark_level(view, &area, &runs, levels), levels);
    let (u, v) = m.centroid()?;
    let axis_rad = m.axis_angle()?;
    let (length_px, width_px) = m.axis_lengths(blur_var_px2)?;
    let hull_px = runs_hull(&runs);
    let hull_area = polygon_area(&hull_px);
    let solidity = if hull_area > 0.0 {
        (pixel_count as f64 / hull_area).min(1.0)
    } else {
        1.0
    };
    Some(Blob {
        area_px: m.m00,
        pixel_count,
        u,
        v,
        axis_rad,
        length_px,
        width_px,
        moments: m,
        binary_moments: binary,
        bbox,
        hull_px,
        solidity,
        touches_border,
        separated: false,
        runs,
    })
}

/// The bounding box of non-empty `runs`.
fn runs_bbox(runs: &[Run]) -> PixelRect {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for r in runs {
        x0 = x0.min(r.x0);
        x1 = x1.max(r.x1);
        y0 = y0.min(r.y);
        y1 = y1.max(r.y + 1);
    }
    PixelRect::new(x0, y0, x1 - x0, y1 - y0)
}

/// The mask of the work area `area` (row-major, its width × height): the blob's own pixels
/// ([`OWN`]), the other blobs' ([`OTHER`]), and each dilated by `ring_px` ([`OWN_NEAR`],
/// [`OTHER_NEAR`]; the others' ring only when one of them reaches the area).
fn ring_mask(area: &PixelRect, runs: &[Run], others: &[&[Run]], ring_px: u32) -> Vec<u8> {
    let (w, h) = (area.width as usize, area.height as usize);
    let mut mask = vec![0u8; w * h];
    paint(&mut mask, area, runs, OWN);
    let mut any_other = false;
    for o in others {
        paint(&mut mask, area, o, OTHER);
    }
    if !others.is_empty() {
        any_other = mask.iter().any(|&m| m & OTHER != 0);
    }
    let r = ring_px as usize;
    if r > 0 {
        dilate(&mut mask, w, h, r, OWN, OWN_NEAR);
        if any_other {
            dilate(&mut mask, w, h, r, OTHER, OTHER_NEAR);
        }
    }
    mask
}

/// The intensity-weighted moments over the counted pixels of `area` (the blob's own, and its
/// ring where no other blob or other blob's ring is), about the area's corner, exactly: with
/// w = (b − I)/(b − f), Σw·x^p = (b·Σx^p − ΣI·x^p)/(b − f), and the integer sums over the
/// counted pixels of each row (branch-free, exact in u64) are folded in per row.
fn weighted_moments(view: &View, area: &PixelRect, mask: &[u8], levels: &Levels) -> Moments {
    let (w, h) = (area.width as usize, area.height as usize);
    let mut m = Moments::new(area.x0 as f64, area.y0 as f64);
    let (b, scale) = (
        levels.background,
        1.0 / (levels.background - levels.foreground),
    );
    let row_off = (area.x0 - view.rect().x0) as usize;
    let mut counted = vec![0u64; w];
    for yy in 0..h {
        let y = area.y0 + yy as u32;
        let row = &view.row(y)[row_off..row_off + w];
        let mrow = &mask[yy * w..(yy + 1) * w];
        for (c, &mk) in counted.iter_mut().zip(mrow) {
            let own = (mk & OWN != 0) as u64;
            let ring = (mk & OWN_NEAR != 0 && mk & (OTHER | OTHER_NEAR) == 0) as u64;
            *c = own | ring;
        }
        let (mut n, mut s1, mut s2, mut i0, mut i1, mut i2) = (0u64, 0u64, 0u64, 0u64, 0u64, 0u64);
        for (x, (&c, &i)) in counted.iter().zip(row).enumerate() {
            let x = x as u64;
            let ci = c * i as u64;
            n += c;
            s1 += c * x;
            s2 += c * x * x;
            i0 += ci;
            i1 += ci * x;
            i2 += ci * x * x;
        }
        if n == 0 {
            continue;
        }
        let r0 = (b * n as f64 - i0 as f64) * scale;
        let r1 = (b * s1 as f64 - i1 as f64) * scale;
        let r2 = (b * s2 as f64 - i2 as f64) * scale;
        let dv = yy as f64;
        m.m00 += r0;
        m.m10 += r1;
        m.m01 += r0 * dv;
        m.m20 += r2;
        m.m11 += r1 * dv;
        m.m02 += r0 * dv * dv;
    }
    m
}

/// The blob's own dark level, gray levels: the median of its dark pixels inside `area`
/// (`levels.foreground` when it has none there).
fn own_dark_level(view: &View, area: &PixelRect, runs: &[Run], levels: &Levels) -> f64 {
    let mut own_hist = [0u32; 256];
    for r in runs {
        if r.y < area.y0 || r.y >= area.y1() {
            continue;
        }
        let row = view.row(r.y);
        let (a, e) = (
            (r.x0.max(area.x0) - view.rect().x0) as usize,
            (r.x1.min(area.x1()) - view.rect().x0) as usize,
        );
        for &i in &row[a..e] {
            own_hist[i as usize] += 1;
        }
    }
    let n: u32 = own_hist.iter().sum();
    let mut acc = 0;
    let mut med = levels.foreground;
    for (i, &c) in own_hist.iter().enumerate() {
        acc += c;
        if 2 * acc >= n {
            med = i as f64;
            break;
        }
    }
    med
}

/// Normalises the weighted area to the blob's own dark level `own_level`, so that a blob
/// darker or lighter than the frame's typical dark level still reports its covered area. A
/// uniform factor on every moment: centroid and axes are unchanged. No change when the level
/// is within one gray level of the background.
fn normalise_to_own_level(m: &mut Moments, own_level: f64, levels: &Levels) {
    if levels.background - own_level >= 1.0 {
        let k = (levels.background - levels.foreground) / (levels.background - own_level);
        m.m00 *= k;
        m.m10 *= k;
        m.m01 *= k;
        m.m20 *= k;
        m.m11 *= k;
        m.m02 *= k;
    }
}

/// True when the pixel nearest to (u, v) is one of the blob's dark pixels.
pub fn contains_pixel(b: &Blob, u: f64, v: f64) -> bool {
    if !(u.is_finite() && v.is_finite()) || u < -0.5 || v < -0.5 {
        return false;
    }
    let (x, y) = ((u + 0.5).floor() as u32, (v + 0.5).floor() as u32);
    b.runs.iter().any(|r| r.y == y && r.x0 <= x && x < r.x1)
}
