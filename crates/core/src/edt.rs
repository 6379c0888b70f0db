//! Exact squared Euclidean distance transform on a grid (Felzenszwalb & Huttenlocher, "Distance
//! Transforms of Sampled Functions", 2012): two passes of the 1-D lower envelope of parabolas,
//! O(w·h). Shared by the planner's distance field and the vision's neck splitting.

/// 1-D squared distance transform of a sampled function `f` (Felzenszwalb & Huttenlocher):
/// `d[q] = min_p (q − p)² + f[p]` (samples one unit apart; infinite samples are skipped, all
/// infinite gives all infinite). `v`, `z` are scratch buffers of length n and n + 1.
pub fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    // Skip leading infinite samples: they never form part of the envelope.
    let Some(first) = f.iter().position(|x| x.is_finite()) else {
        d.iter_mut().for_each(|x| *x = f64::INFINITY);
        return;
    };
    let mut k = 0usize;
    v[0] = first;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in first + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        let fq = f[q] + (q * q) as f64;
        loop {
            let p = v[k];
            let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k] {
                if k == 0 {
                    // Replace the only parabola.
                    v[0] = q;
                    z[0] = f64::NEG_INFINITY;
                    z[1] = f64::INFINITY;
                    break;
                }
                k -= 1;
                continue;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    let mut k = 0usize;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f64 - p as f64;
        *out = dq * dq + f[p];
    }
}

/// Squared distance, in cells², from each cell centre of a `w` × `h` grid (row-major,
/// `y * w + x`, centres one unit apart) to the nearest cell where `is_zero(x, y)` holds;
/// `f64::INFINITY` everywhere when there is none. Exact: the values are integers.
pub fn squared_edt(w: usize, h: usize, is_zero: impl Fn(usize, usize) -> bool) -> Vec<f64> {
    let mut out = vec![f64::INFINITY; w * h];
    let n = w.max(h);
    let mut f = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0; n + 1];
    // Columns first (distance along y), then rows.
    for x in 0..w {
        for (y, fy) in f[..h].iter_mut().enumerate() {
            *fy = if is_zero(x, y) { 0.0 } else { f64::INFINITY };
        }
        edt_1d(&f[..h], &mut d[..h], &mut v[..h], &mut z[..h + 1]);
        for y in 0..h {
            out[y * w + x] = d[y];
        }
    }
    for y in 0..h {
        f[..w].copy_from_slice(&out[y * w..(y + 1) * w]);
        edt_1d(&f[..w], &mut d[..w], &mut v[..w], &mut z[..w + 1]);
        out[y * w..(y + 1) * w].copy_from_slice(&d[..w]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let (w, h) = (13usize, 9usize);
        let zero = |x: usize, y: usize| (x * 7 + y * 3).is_multiple_of(11) || (x == 12 && y == 8);
        let d = squared_edt(w, h, zero);
        for y in 0..h {
            for x in 0..w {
                let mut best = f64::INFINITY;
                for yy in 0..h {
                    for xx in 0..w {
                        if zero(xx, yy) {
                            let (dx, dy) = (x as f64 - xx as f64, y as f64 - yy as f64);
                            best = best.min(dx * dx + dy * dy);
                        }
                    }
                }
                assert_eq!(d[y * w + x], best, "({x}, {y})");
            }
        }
        assert!(
            squared_edt(4, 3, |_, _| false)
                .iter()
                .all(|v| v.is_infinite())
        );
    }
}
