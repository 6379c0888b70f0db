//! Gray-level histogram and the choice of background level, dark level and threshold
//! (Otsu's method, or a calibrated background from the histogram's bright mode and its
//! robust spread).

use crate::params::ThresholdMode;
use crate::region::View;

/// A 256-bin gray-level histogram.
pub type Histogram = [u64; 256];

/// Gray levels of a frame: which pixels are dark, and the two levels that turn a pixel's
/// value into a coverage weight w = (background − I) / (background − foreground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levels {
    /// A pixel is dark (foreground) when its value ≤ this; `None`: no pixel is dark (the
    /// frame has no contrast).
    pub threshold: Option<u8>,
    /// Background (bright) level, gray levels 0–255 (sub-level precision).
    pub background: f64,
    /// Dark (blob interior) level, gray levels.
    pub foreground: f64,
    /// Robust standard deviation of the background, gray levels.
    pub noise_sigma: f64,
    /// Fraction of the sampled pixels that are dark.
    pub dark_fraction: f64,
}

impl Levels {
    /// The coverage weight of a pixel of value `i`: 1 for the dark level, 0 for the
    /// background, linear between (unclamped, so that zero-mean noise stays zero-mean).
    #[inline]
    pub fn weight(&self, i: u8) -> f64 {
        (self.background - i as f64) / (self.background - self.foreground)
    }
}

/// Histogram of a view, sampling every `row_step`-th row and every `col_step`-th column.
pub fn histogram(view: &View, row_step: u32, col_step: u32) -> Histogram {
    let mut h = [0u64; 256];
    let r = view.rect();
    let row_step = row_step.max(1);
    let col_step = col_step.max(1) as usize;
    let mut y = r.y0;
    // Four partial histograms break the store-to-load dependency on repeated values.
    let mut parts = [[0u32; 256]; 4];
    while y < r.y1() {
        let row = view.row(y);
        if col_step == 1 {
            let mut chunks = row.chunks_exact(4);
            for c in &mut chunks {
                parts[0][c[0] as usize] += 1;
                parts[1][c[1] as usize] += 1;
                parts[2][c[2] as usize] += 1;
                parts[3][c[3] as usize] += 1;
            }
            for &b in chunks.remainder() {
                parts[0][b as usize] += 1;
            }
        } else {
            for &b in row.iter().step_by(col_step) {
                parts[0][b as usize] += 1;
            }
        }
        // Flush before a u32 could overflow (a row is < 2^16 px in practice; be safe).
        if parts[0].iter().any(|&c| c > u32::MAX / 2) {
            flush(&mut parts, &mut h);
        }
        y += row_step;
    }
    flush(&mut parts, &mut h);
    h
}

fn flush(parts: &mut [[u32; 256]; 4], h: &mut Histogram) {
    for p in parts.iter_mut() {
        for (dst, src) in h.iter_mut().zip(p.iter_mut()) {
            *dst += *src as u64;
            *src = 0;
        }
    }
}

/// Otsu's threshold: the level t maximising the between-class variance of {≤ t} and {> t}.
/// Returns (t, mean of the dark class, mean of the bright class); `None` for an empty or
/// single-valued histogram.
pub fn otsu(h: &Histogram) -> Option<(u8, f64, f64)> {
    let total: u64 = h.iter().sum();
    if total == 0 {
        return None;
    }
    let sum_all: f64 = h
        .iter()
        .enumerate()
        .map(|(i, &c)| i as f64 * c as f64)
        .sum();
    let (mut w0, mut sum0) = (0.0f64, 0.0f64);
    // Best variance, and the first and last level reaching it (a plateau over empty bins
    // between the modes: the threshold goes to its middle).
    let mut best: Option<(usize, usize, f64, f64, f64)> = None;
    for (t, &ht) in h.iter().enumerate().take(255) {
        w0 += ht as f64;
        sum0 += t as f64 * ht as f64;
        let w1 = total as f64 - w0;
        if w0 == 0.0 || w1 == 0.0 {
            continue;
        }
        let m0 = sum0 / w0;
        let m1 = (sum_all - sum0) / w1;
        let var = w0 * w1 * (m0 - m1) * (m0 - m1);
        match &mut best {
            Some(b) if var > b.4 * (1.0 + 1e-12) => *b = (t, t, m0, m1, var),
            Some(b) if var >= b.4 * (1.0 - 1e-12) && ht == 0 && b.1 + 1 == t => b.1 = t,
            None => best = Some((t, t, m0, m1, var)),
            _ => {}
        }
    }
    best.map(|(a, b, m0, m1, _)| (((a + b) / 2) as u8, m0, m1))
}

/// The histogram's mode in `lo ..= hi`, refined by a few mean-shift steps over a window of
/// ± `half_width` levels (sub-level estimate of a noisy peak's centre).
fn refined_mode(h: &Histogram, lo: usize, hi: usize, half_width: f64) -> f64 {
    let mut m = (lo..=hi).max_by_key(|&i| (h[i], i)).unwrap_or(lo) as f64;
    for _ in 0..8 {
        let a = (m - half_width).ceil().max(0.0) as usize;
        let b = (m + half_width).floor().min(255.0) as usize;
        let (mut s, mut n) = (0.0, 0.0);
        for (i, &c) in h.iter().enumerate().take(b + 1).skip(a) {
            s += i as f64 * c as f64;
            n += c as f64;
        }
        if n == 0.0 {
            break;
        }
        let next = s / n;
        if (next - m).abs() < 1e-3 {
            m = next;
            break;
        }
        m = next;
    }
    m
}

/// Median of the histogram's values in `0 ..= hi`; `None` when that range is empty.
fn median_below(h: &Histogram, hi: usize) -> Option<f64> {
    let n: u64 = h[..=hi].iter().sum();
    if n == 0 {
        return None;
    }
    let half = n.div_ceil(2);
    let mut acc = 0;
    for (i, &c) in h[..=hi].iter().enumerate() {
        acc += c;
        if acc >= half {
            return Some(i as f64);
        }
    }
    None
}

/// Robust σ of the histogram about `center`: 1.4826 · median |I − center| (at least 0.5).
fn mad_sigma(h: &Histogram, center: f64) -> f64 {
    let mut dev = [0u64; 257];
    for (i, &c) in h.iter().enumerate() {
        let d = (i as f64 - center).abs().round() as usize;
        dev[d.min(256)] += c;
    }
    let n: u64 = h.iter().sum();
    let half = n.div_ceil(2);
    let mut acc = 0;
    for (d, &c) in dev.iter().enumerate() {
        acc += c;
        if acc >= half {
            return (1.4826 * d as f64).max(0.5);
        }
    }
    0.5
}

/// Chooses the levels of a frame from its histogram.
///
/// `min_contrast` is the minimal background − dark difference as a fraction of full scale,
/// `noise_sigmas` how many background σ the threshold keeps from the background.
pub fn estimate_levels(
    h: &Histogram,
    mode: ThresholdMode,
    min_contrast: f64,
    noise_sigmas: f64,
) -> Levels {
    let total: u64 = h.iter().sum();
    let min_contrast_levels = min_contrast * 255.0;
    let otsu_split = otsu(h);
    // Background: the bright class's mode when Otsu finds real contrast, else the global mode.
    let lo = match otsu_split {
        Some((t, m0, m1)) if m1 - m0 >= min_contrast_levels => t as usize + 1,
        _ => 0,
    };
    let rough = refined_mode(h, lo, 255, 3.0);
    let sigma = mad_sigma(h, rough);
    let background = refined_mode(h, lo, 255, (2.0 * sigma).max(3.0));
    let dark_cut = background - (noise_sigmas * sigma).max(min_contrast_levels);

    let (threshold, foreground) = match mode {
        ThresholdMode::Fixed(t) => {
            let fg = median_below(h, t as usize).unwrap_or(2.0 * t as f64 - background);
            (Some(t), fg)
        }
        ThresholdMode::Otsu => match otsu_split {
            Some((t, m0, m1)) if m1 - m0 >= min_contrast_levels => {
                (Some(t), median_below(h, t as usize).unwrap_or(m0))
            }
            _ => (None, background - min_contrast_levels),
        },
        ThresholdMode::Background => {
            if dark_cut < 0.0 {
                (None, 0.0)
            } else {
                let fg = median_below(h, dark_cut.floor() as usize);
                let t = match fg {
                    Some(fg) => (0.5 * (background + fg)).min(dark_cut),
                    None => dark_cut,
                };
                let fg = fg.unwrap_or(2.0 * t - background);
                (Some(t.floor() as u8), fg)
            }
        }
    };
    // Keep the weight's scale well defined.
    let foreground = if background - foreground < 1.0 {
        background - 1.0
    } else {
        foreground
    };
    let dark: u64 = match threshold {
        Some(t) => h[..=t as usize].iter().sum(),
        None => 0,
    };
    Levels {
        threshold,
        background,
        foreground,
        noise_sigma: sigma,
        dark_fraction: if total == 0 {
            0.0
        } else {
            dark as f64 / total as f64
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gaussianish(h: &mut Histogram, center: usize, n: u64) {
        // A discrete bump of σ ≈ 2 levels.
        for (d, f) in [(0i64, 20u64), (1, 18), (2, 12), (3, 6), (4, 2)] {
            for s in [-1i64, 1] {
                if d == 0 && s == 1 {
                    continue;
                }
                let i = (center as i64 + s * d) as usize;
                h[i] += n * f;
            }
        }
    }

    #[test]
    fn otsu_splits_two_modes_between_them() {
        let mut h = [0u64; 256];
        gaussianish(&mut h, 60, 10);
        gaussianish(&mut h, 200, 30);
        let (t, m0, m1) = otsu(&h).unwrap();
        assert!(t > 64 && t < 196, "t = {t}");
        assert!((m0 - 60.0).abs() < 0.5 && (m1 - 200.0).abs() < 0.5);
    }

    #[test]
    fn background_mode_finds_a_tiny_dark_class() {
        // 0.05 % dark pixels: the background threshold still lands at the midpoint.
        let mut h = [0u64; 256];
        gaussianish(&mut h, 220, 10_000);
        h[50] += 500;
        let l = estimate_levels(&h, ThresholdMode::Background, 0.15, 6.0);
        assert!((l.background - 220.0).abs() < 0.05, "{l:?}");
        assert_eq!(l.foreground, 50.0);
        assert_eq!(l.threshold, Some(135));
        assert!(l.noise_sigma > 1.0 && l.noise_sigma < 4.0);
    }

    #[test]
    fn no_contrast_means_no_dark_pixels_with_otsu() {
        let mut h = [0u64; 256];
        gaussianish(&mut h, 128, 100);
        let l = estimate_levels(&h, ThresholdMode::Otsu, 0.15, 6.0);
        assert_eq!(l.threshold, None);
        assert_eq!(l.dark_fraction, 0.0);
        let l = estimate_levels(&h, ThresholdMode::Background, 0.15, 6.0);
        assert_eq!(l.dark_fraction, 0.0, "{l:?}");
    }
}
