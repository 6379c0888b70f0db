//! The cones of K = ℝ₊ˡ × SOC(d₁) × … × SOC(d_c) and their Jordan algebra: products,
//! inverses, the step to the boundary, and the per-cone operations of [`BandedIpm`] on
//! whole row vectors.

use super::{BandedIpm, dot};

/// A cone of the product K, in row order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cone {
    /// The nonnegative orthant ℝ₊ⁿ of this many rows.
    Nonneg(usize),
    /// A second-order cone `{(t, u) : ‖u‖ ≤ t}` of this dimension (t included), 2..=[`MAX_SOC`].
    Soc(usize),
}

impl Cone {
    pub(super) fn dim(&self) -> usize {
        match *self {
            Cone::Nonneg(d) | Cone::Soc(d) => d,
        }
    }
}

/// `out = v⁻¹` of one SOC block in its Jordan algebra: `J v / det v`.
#[inline]
pub(super) fn soc_inverse(v: &[f64], out: &mut [f64]) {
    let det = soc_det(v);
    out[0] = v[0] / det;
    for i in 1..v.len() {
        out[i] = -v[i] / det;
    }
}

/// `t² − ‖u‖²` of `(t, u)`.
#[inline]
pub(super) fn soc_det(v: &[f64]) -> f64 {
    let u2: f64 = v[1..].iter().map(|x| x * x).sum();
    (v[0] - u2.sqrt()) * (v[0] + u2.sqrt())
}

/// The NT scaling matrix `W = η [w₀ w̄ᵀ; w̄ I + w̄w̄ᵀ/(1 + w₀)]` (or its inverse, which flips
/// the sign of w̄ and divides by η), row-major d×d.
#[inline]
pub(super) fn soc_w_matrix(wb: &[f64], eta: f64, inv: bool, m: &mut [f64]) {
    let d = wb.len();
    let (f, sg) = if inv { (1.0 / eta, -1.0) } else { (eta, 1.0) };
    m[0] = f * wb[0];
    for i in 1..d {
        m[i] = f * sg * wb[i];
        m[i * d] = f * sg * wb[i];
        for j in 1..d {
            let id = if i == j { 1.0 } else { 0.0 };
            m[i * d + j] = f * (id + wb[i] * wb[j] / (1.0 + wb[0]));
        }
    }
}

/// Jordan product of the SOC algebra: `x∘y = (xᵀy, x₀ȳ + y₀x̄)`.
#[inline]
pub(super) fn jordan_prod(x: &[f64], y: &[f64], out: &mut [f64]) {
    let d = x.len();
    out[0] = dot(x, y);
    for i in 1..d {
        out[i] = x[0] * y[i] + y[0] * x[i];
    }
}

/// Solves `λ∘u = v` for u.
#[inline]
pub(super) fn jordan_div(l: &[f64], v: &[f64], u: &mut [f64]) {
    let d = l.len();
    let det = soc_det(l);
    let lv: f64 = (1..d).map(|i| l[i] * v[i]).sum();
    u[0] = (l[0] * v[0] - lv) / det;
    for i in 1..d {
        u[i] = (v[i] - u[0] * l[i]) / l[0];
    }
}

/// Largest α with `x + α d` in the SOC, x strictly inside.
#[inline]
pub(super) fn soc_max_step(x: &[f64], d: &[f64]) -> f64 {
    let xu: f64 = x[1..].iter().zip(&d[1..]).map(|(a, b)| a * b).sum();
    let a = d[0] * d[0] - d[1..].iter().map(|v| v * v).sum::<f64>();
    let b = 2.0 * (x[0] * d[0] - xu);
    let c = soc_det(x).max(0.0);
    // The feasible α form an interval [0, α*): α* is the first positive root of
    // aα² + bα + c (c > 0), computed in the cancellation-free form q = −(b + sgn(b)√Δ)/2,
    // roots q/a and c/q.
    let disc = b * b - 4.0 * a * c;
    let q = -0.5 * (b + b.signum() * disc.max(0.0).sqrt());
    let root = if a == 0.0 {
        if b < 0.0 { -c / b } else { f64::INFINITY }
    } else if a < 0.0 {
        // Roots of opposite signs.
        (q / a).max(c / q)
    } else if b >= 0.0 || disc < 0.0 {
        f64::INFINITY
    } else {
        // Both roots positive.
        (q / a).min(c / q)
    };
    let mut alpha = root;
    if d[0] < 0.0 {
        alpha = alpha.min(-x[0] / d[0]);
    }
    alpha.max(0.0)
}

impl BandedIpm<'_> {
    pub(super) fn identity_blocks(&self) -> Vec<f64> {
        let mut v = Vec::new();
        for &(c, _, _) in &self.cones {
            if let Cone::Soc(d) = c {
                for i in 0..d {
                    for j in 0..d {
                        v.push(if i == j { 1.0 } else { 0.0 });
                    }
                }
            }
        }
        v
    }

    /// `out = v⁻¹` per cone (`1/v` on ℝ₊, `J v / det v` on a SOC).
    pub(super) fn jordan_inverse(&self, v: &[f64], out: &mut [f64]) {
        for &(c, o, _) in &self.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        out[r] = 1.0 / v[r];
                    }
                }
                Cone::Soc(d) => soc_inverse(&v[o..o + d], &mut out[o..o + d]),
            }
        }
    }

    /// `out = −λ∘λ` per cone.
    pub(super) fn jordan_square_neg(&self, l: &[f64], out: &mut [f64]) {
        for &(c, o, _) in &self.cones {
            let d = c.dim();
            match c {
                Cone::Nonneg(_) => {
                    for r in o..o + d {
                        out[r] = -l[r] * l[r];
                    }
                }
                Cone::Soc(_) => {
                    jordan_prod(&l[o..o + d], &l[o..o + d], &mut out[o..o + d]);
                    out[o..o + d].iter_mut().for_each(|v| *v = -*v);
                }
            }
        }
    }

    /// `v ← v + (1 + α)e` where α = −(smallest eigenvalue) ≥ 0, per the whole product (so
    /// that v lies strictly inside K); unchanged if already at least 1e-8·… inside.
    pub(super) fn shift_into_cone(&self, v: &mut [f64]) {
        let mut min_eig = f64::INFINITY;
        for &(c, o, _) in &self.cones {
            let d = c.dim();
            match c {
                Cone::Nonneg(_) => {
                    for r in o..o + d {
                        min_eig = min_eig.min(v[r]);
                    }
                }
                Cone::Soc(_) => {
                    let nu = v[o + 1..o + d].iter().map(|x| x * x).sum::<f64>().sqrt();
                    min_eig = min_eig.min(v[o] - nu);
                }
            }
        }
        if min_eig >= 1e-8 {
            return;
        }
        let shift = 1.0 - min_eig;
        for &(c, o, _) in &self.cones {
            match c {
                Cone::Nonneg(d) => v[o..o + d].iter_mut().for_each(|x| *x += shift),
                Cone::Soc(_) => v[o] += shift,
            }
        }
    }

    /// Largest α ∈ (0, ∞] with `x + α d` in K (x strictly inside).
    pub(super) fn max_step(&self, x: &[f64], dx: &[f64]) -> f64 {
        let mut alpha = f64::INFINITY;
        for &(c, o, _) in &self.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        if dx[r] < 0.0 {
                            alpha = alpha.min(-x[r] / dx[r]);
                        }
                    }
                }
                Cone::Soc(d) => {
                    alpha = alpha.min(soc_max_step(&x[o..o + d], &dx[o..o + d]));
                }
            }
        }
        alpha
    }
}
