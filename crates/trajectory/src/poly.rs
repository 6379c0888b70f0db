//! Polynomial algebra on the normalised segment time τ ∈ [0, 1] (t = t₀ + τ·T).
//!
//! A segment of eq. 5 is `p(τ) = Σⱼ cⱼ τʲ`; with `t = t₀ + τT` the paper's coefficients are
//! `nⱼ = cⱼ / Tʲ` and `dⁿp/dtⁿ = T⁻ⁿ dⁿp/dτⁿ`. Everything here is closed form: the Gram
//! matrices of the cost (eqs. 7–8) are exact integrals of monomials, no quadrature.

/// Falling factorial `j·(j−1)·…·(j−n+1)` (the coefficient of τ^{j−n} in dⁿ/dτⁿ τʲ).
pub fn falling(j: usize, n: usize) -> f64 {
    if n > j {
        return 0.0;
    }
    (0..n).fold(1.0, |acc, i| acc * (j - i) as f64)
}

/// Row vector `dⁿ/dτⁿ [1, τ, …, τᴺ]` at `tau`, for degree `degree` (length `degree + 1`).
pub fn basis_row(degree: usize, deriv: usize, tau: f64) -> Vec<f64> {
    (0..=degree)
        .map(|j| {
            if j < deriv {
                0.0
            } else {
                falling(j, deriv) * tau.powi((j - deriv) as i32)
            }
        })
        .collect()
}

/// Gram matrix of the `n`-th derivative on τ ∈ [0, 1]:
/// `Q[i][j] = ∫₀¹ (dⁿτⁱ/dτⁿ)(dⁿτʲ/dτⁿ) dτ = i⁽ⁿ⁾ j⁽ⁿ⁾ / (i + j − 2n + 1)` (falling factorials).
///
/// With `n = 3` and the factor `T⁻⁵` this is the jerk cost ∫(d³p/dt³)² dt of eq. 7 in closed
/// form; with `n = 0` and the factor `T` it is the ∫p² dt part of the λ-term of eq. 8.
pub fn gram(degree: usize, n: usize) -> Vec<Vec<f64>> {
    let mut q = vec![vec![0.0; degree + 1]; degree + 1];
    for (i, row) in q.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            if i >= n && j >= n {
                *v = falling(i, n) * falling(j, n) / (i + j + 1 - 2 * n) as f64;
            }
        }
    }
    q
}

/// Number of local parameters of one segment of degree `degree` (≥ 5): the six endpoint
/// values `[p₀, p′₀, p″₀, p₁, p′₁, p″₁]` (τ-derivatives) and `degree − 5` interior "bubble"
/// coefficients.
pub fn local_len(degree: usize) -> usize {
    degree + 1
}

/// The `(degree+1) × (degree+1)` matrix `B` mapping a segment's local parameters to its
/// monomial coefficients, `c = B·ℓ`, column-major as `B[row][col]`.
///
/// Columns 0–5 are the quintic Hermite basis: the quintic with the given position and first two
/// τ-derivatives at τ = 0 and τ = 1. Columns 6.. are `τ³(1−τ)³·τᵐ`, m = 0, 1, …: they vanish
/// with their first two derivatives at both ends, so any choice of them keeps position,
/// velocity and acceleration continuous at the joints (N_φ = 3) by construction.
pub fn local_to_monomial(degree: usize) -> Vec<Vec<f64>> {
    assert!(degree >= 5, "segment degree must be at least 5");
    let n = degree + 1;
    let mut b = vec![vec![0.0; n]; n];
    // Quintic Hermite: columns p0, d0, e0, p1, d1, e1.
    let herm: [[f64; 6]; 6] = [
        // c0   c1   c2    c3     c4    c5
        [1.0, 0.0, 0.0, -10.0, 15.0, -6.0], // p0
        [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],   // d0
        [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],   // e0
        [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],  // p1
        [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],   // d1
        [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],    // e1
    ];
    for (col, h) in herm.iter().enumerate() {
        for (row, v) in h.iter().enumerate() {
            b[row][col] = *v;
        }
    }
    // Bubbles τ^{3+m}(1 − 3τ + 3τ² − τ³).
    for m in 0..degree.saturating_sub(5) {
        let col = 6 + m;
        for (k, v) in [1.0, -3.0, 3.0, -1.0].iter().enumerate() {
            let row = 3 + m + k;
            if row < n {
                b[row][col] = *v;
            }
        }
    }
    b
}

/// `Bᵀ·W·B` for square `W` (both `(degree+1)²`).
pub fn congruence(b: &[Vec<f64>], w: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = b.len();
    let mut wb = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            wb[i][j] = (0..n).map(|k| w[i][k] * b[k][j]).sum();
        }
    }
    let mut out = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            out[i][j] = (0..n).map(|k| b[k][i] * wb[k][j]).sum();
        }
    }
    out
}

/// `rᵀ·B`: a functional on monomial coefficients expressed on the local parameters.
pub fn row_times(r: &[f64], b: &[Vec<f64>]) -> Vec<f64> {
    let n = b.len();
    (0..n)
        .map(|j| (0..n).map(|k| r[k] * b[k][j]).sum())
        .collect()
}

/// Horner evaluation of `Σⱼ cⱼ xʲ`.
pub fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &v| acc * x + v)
}

/// Horner evaluation of the `n`-th derivative of `Σⱼ cⱼ xʲ`.
pub fn horner_deriv(c: &[f64], n: usize, x: f64) -> f64 {
    let mut acc = 0.0;
    for j in (n..c.len()).rev() {
        acc = acc * x + falling(j, n) * c[j];
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_columns_interpolate_their_end_values() {
        for degree in [5, 6, 7, 9] {
            let b = local_to_monomial(degree);
            for col in 0..local_len(degree) {
                let c: Vec<f64> = (0..=degree).map(|r| b[r][col]).collect();
                let ends = [
                    horner_deriv(&c, 0, 0.0),
                    horner_deriv(&c, 1, 0.0),
                    horner_deriv(&c, 2, 0.0),
                    horner_deriv(&c, 0, 1.0),
                    horner_deriv(&c, 1, 1.0),
                    horner_deriv(&c, 2, 1.0),
                ];
                for (k, v) in ends.iter().enumerate() {
                    let want = if k == col { 1.0 } else { 0.0 };
                    assert!(
                        (v - want).abs() < 1e-12,
                        "deg {degree} col {col} end {k}: {v}"
                    );
                }
            }
        }
    }

    #[test]
    fn gram_matches_direct_integration_of_a_known_polynomial() {
        // p(τ) = τ⁵ → p''' = 60τ², ∫ 3600 τ⁴ = 720.
        let q = gram(7, 3);
        assert!((q[5][5] - 720.0).abs() < 1e-9);
        // p = τ³ + τ⁴: p''' = 6 + 24τ; ∫(6+24τ)² = 36 + 144 + 192 = 372.
        let v = q[3][3] + 2.0 * q[3][4] + q[4][4];
        assert!((v - 372.0).abs() < 1e-9);
        // n = 0: Hilbert matrix.
        let h = gram(5, 0);
        assert!((h[2][3] - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn derivative_rows_agree_with_horner() {
        let c = [0.3, -1.0, 2.0, 0.5, -0.25, 0.125, 0.7];
        for n in 0..4 {
            let r = basis_row(6, n, 0.37);
            let v: f64 = r.iter().zip(&c).map(|(a, b)| a * b).sum();
            assert!((v - horner_deriv(&c, n, 0.37)).abs() < 1e-12);
        }
        assert!((horner(&c, 0.37) - horner_deriv(&c, 0, 0.37)).abs() < 1e-15);
    }
}
