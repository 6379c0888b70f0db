//! The 1-D squared distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of
//! Sampled Functions", 2012: the lower envelope of parabolas, O(n)). The whole-grid transform is
//! imageproc's ([`crate::distance::squared_edt`]); the world model's local inflation update
//! re-runs the row pass over a window of a map that is already transformed along its columns,
//! which needs the 1-D pass on its own, and imageproc does not expose it.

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force_with_infinite_samples() {
        let f: Vec<f64> = (0..17)
            .map(|i| match i % 5 {
                0 => (i % 3) as f64,
                3 => 7.0,
                _ => f64::INFINITY,
            })
            .collect();
        let n = f.len();
        let (mut d, mut v, mut z) = (vec![0.0; n], vec![0usize; n], vec![0.0; n + 1]);
        edt_1d(&f, &mut d, &mut v, &mut z);
        for (q, dq) in d.iter().enumerate() {
            let best = f
                .iter()
                .enumerate()
                .map(|(p, fp)| (q as f64 - p as f64).powi(2) + fp)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(*dq, best, "q = {q}");
        }
        let inf = vec![f64::INFINITY; 4];
        edt_1d(&inf, &mut d[..4], &mut v[..4], &mut z[..5]);
        assert!(d[..4].iter().all(|x| x.is_infinite()));
    }
}
