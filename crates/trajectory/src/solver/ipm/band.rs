//! Lower band storage of the symmetric Newton matrix H and its banded Cholesky factor
//! `H = L Lᵀ`: O(n·w²) work for n variables and half-bandwidth w.

/// A lower band matrix: row i holds columns `i − w ..= i`.
pub(super) struct Band {
    pub(super) n: usize,
    pub(super) w: usize,
    pub(super) v: Vec<f64>,
    /// First column of row i that may be nonzero (the envelope: Cholesky fills no entry
    /// left of it).
    pub(super) first: Vec<usize>,
    /// 1/L_ii after [`Band::cholesky`].
    pub(super) inv_diag: Vec<f64>,
}

/// Where entry (i, j) of a symmetric matrix (|i − j| ≤ w) lives in lower band storage of
/// half-width w: row max(i, j), column min(i, j).
pub(super) fn band_index(w: usize, i: usize, j: usize) -> usize {
    let (i, j) = if i >= j { (i, j) } else { (j, i) };
    i * (w + 1) + w + j - i
}

/// Dot product with four accumulators (lets the compiler vectorise it).
#[inline]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let chunks = n / 4;
    for c in 0..chunks {
        for l in 0..4 {
            acc[l] += a[4 * c + l] * b[4 * c + l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for i in 4 * chunks..n {
        s += a[i] * b[i];
    }
    s
}

impl Band {
    #[cfg(test)]
    pub(super) fn new(n: usize, w: usize, first: &[usize]) -> Self {
        Band {
            n,
            w,
            v: vec![0.0; n * (w + 1)],
            first: first.to_vec(),
            inv_diag: Vec::new(),
        }
    }
    #[cfg(test)]
    pub(super) fn add(&mut self, i: usize, j: usize, x: f64) {
        self.v[band_index(self.w, i, j)] += x;
    }

    /// In-place Cholesky `H = L Lᵀ` (row-oriented: each entry one contiguous dot product of
    /// two stored rows); false when a pivot is not positive.
    pub(super) fn cholesky(&mut self) -> bool {
        let (n, w) = (self.n, self.w);
        let ld = w + 1;
        self.inv_diag.resize(n, 0.0);
        for i in 0..n {
            let j0 = self.first[i];
            let (done, rest) = self.v.split_at_mut(i * ld);
            let row_i = &mut rest[..ld];
            for j in j0..=i {
                // Columns k0..j of rows i and j: row i stores column c at w + c − i.
                let k0 = self.first[j].max(j0);
                let len = j - k0;
                let li = &row_i[w + k0 - i..w + k0 - i + len];
                let s = if j < i {
                    let row_j = &done[j * ld..(j + 1) * ld];
                    let lj = &row_j[w + k0 - j..w + k0 - j + len];
                    // × 1/L_jj: a division here would sit on the critical path of every entry.
                    (row_i[w + j - i] - dot4(li, lj)) * self.inv_diag[j]
                } else {
                    let dot = dot4(li, li);
                    let d = row_i[w] - dot;
                    if d.is_nan() || d <= 0.0 || !d.is_finite() {
                        return false;
                    }
                    let l = d.sqrt();
                    self.inv_diag[i] = 1.0 / l;
                    l
                };
                row_i[w + j - i] = s;
            }
        }
        true
    }

    /// Solves `L Lᵀ x = r` in place with the factor from [`Band::cholesky`].
    pub(super) fn solve(&self, r: &mut [f64]) {
        let (n, w) = (self.n, self.w);
        let ld = w + 1;
        for i in 0..n {
            let k0 = self.first[i];
            let row = &self.v[i * ld..(i + 1) * ld];
            let dot = dot4(&row[w + k0 - i..w], &r[k0..i]);
            r[i] = (r[i] - dot) * self.inv_diag[i];
        }
        for i in (0..n).rev() {
            let k0 = self.first[i];
            let row = &self.v[i * ld..(i + 1) * ld];
            r[i] *= self.inv_diag[i];
            let xi = r[i];
            for (rk, l) in r[k0..i].iter_mut().zip(&row[w + k0 - i..w]) {
                *rk -= l * xi;
            }
        }
    }
}
