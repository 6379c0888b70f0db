//! Validation of the problem and the settings, and the band layout: the half-bandwidth and
//! envelope of H, A by rows, P in band storage and by rows, the scatter map of `Aᵀ W⁻² A`.

use super::band::band_index;
use super::{BandedIpm, Cone, IpmError, IpmSettings, MAX_SOC};
use clarabel::algebra::CscMatrix;

/// A compressed-row copy of a matrix: (row pointers, column indices, values).
type Rows = (Vec<usize>, Vec<usize>, Vec<f64>);

impl<'a> BandedIpm<'a> {
    /// Validates the problem (P upper-triangular n×n, A m×n, b of m, cones covering the m rows
    /// in order, all values finite) and the settings, and computes the band layout.
    pub fn new(
        p: &'a CscMatrix<f64>,
        q: &'a [f64],
        a: &'a CscMatrix<f64>,
        b: &'a [f64],
        cones: &[Cone],
        settings: IpmSettings,
    ) -> Result<Self, IpmError> {
        let n = q.len();
        let m = b.len();
        check_data(p, q, a, b)?;
        let (cs, degree) = cone_layout(cones, m)?;
        check_settings(&settings)?;
        let (mut w, mut first) = p_band_envelope(p, n)?;
        let (a_rp, a_ci, a_v) = a_by_rows(a, m, n);
        let blocks = coupled_blocks(&cs, m);
        // The span of each block's columns widens the band and the envelope.
        for &(r0, d, _) in &blocks {
            let cols = &a_ci[a_rp[r0]..a_rp[r0 + d]];
            if let (Some(&lo), Some(&hi)) = (cols.iter().min(), cols.iter().max()) {
                w = w.max(hi - lo);
                for &c in cols {
                    first[c] = first[c].min(lo);
                }
            }
        }
        let (p_rp, p_ci, p_v) = p_by_rows(p, n);
        let p_band = p_band_storage(p, n, w);
        let gram = gram_scatter(&blocks, (&a_rp, &a_ci, &a_v), w);
        Ok(BandedIpm {
            q,
            a,
            b,
            cones: cs,
            settings,
            a_rp,
            a_ci,
            a_v,
            w,
            first,
            p_band,
            p_rp,
            p_ci,
            p_v,
            gram,
            degree,
        })
    }
}

fn bad<T>(s: String) -> Result<T, IpmError> {
    Err(IpmError::Problem(s))
}

/// P is n×n, A m×n for q of n and b of m entries, and every value is finite.
fn check_data(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
) -> Result<(), IpmError> {
    let (n, m) = (q.len(), b.len());
    if p.m != n || p.n != n {
        return bad(format!("P is {}×{}, q has {n} entries", p.m, p.n));
    }
    if a.m != m || a.n != n {
        return bad(format!("A is {}×{}, expected {m}×{n}", a.m, a.n));
    }
    if !q
        .iter()
        .chain(b)
        .chain(&p.nzval)
        .chain(&a.nzval)
        .all(|v| v.is_finite())
    {
        return bad("a value of P, q, A or b is not finite".into());
    }
    Ok(())
}

/// Each cone with its first row and the first index of its block in the SOC weights (the
/// d×d blocks of the second-order cones, in order), and the barrier degree (1 per ℝ₊ row, 1
/// per SOC); the cones must cover the `m` rows exactly.
#[allow(clippy::type_complexity)]
fn cone_layout(cones: &[Cone], m: usize) -> Result<(Vec<(Cone, usize, usize)>, f64), IpmError> {
    let mut off = 0;
    let mut cs = Vec::with_capacity(cones.len());
    let mut degree = 0.0;
    let mut blk = 0;
    for c in cones {
        match *c {
            Cone::Nonneg(0) => return bad("an empty nonnegative cone".into()),
            Cone::Soc(d) if !(2..=MAX_SOC).contains(&d) => {
                return bad(format!(
                    "a second-order cone of dimension {d} (2..={MAX_SOC} supported)"
                ));
            }
            Cone::Nonneg(d) => degree += d as f64,
            Cone::Soc(_) => degree += 1.0,
        }
        cs.push((*c, off, blk));
        if let Cone::Soc(d) = *c {
            blk += d * d;
        }
        off += c.dim();
    }
    if off != m {
        return bad(format!("the cones cover {off} rows, b has {m}"));
    }
    Ok((cs, degree))
}

/// Every setting in range; the error names the first that is not.
fn check_settings(s: &IpmSettings) -> Result<(), IpmError> {
    let check = |key: &'static str, ok: bool, v: f64| {
        if ok {
            Ok(())
        } else {
            Err(IpmError::Setting {
                key,
                why: format!("out of range: {v}"),
            })
        }
    };
    check("max_iter", s.max_iter >= 1, s.max_iter as f64)?;
    for (k, v) in [
        ("tol_gap_abs", s.tol_gap_abs),
        ("tol_gap_rel", s.tol_gap_rel),
        ("tol_feas", s.tol_feas),
        ("tol_infeas", s.tol_infeas),
    ] {
        check(k, v.is_finite() && v > 0.0, v)?;
    }
    check(
        "max_step_fraction",
        s.max_step_fraction > 0.0 && s.max_step_fraction < 1.0,
        s.max_step_fraction,
    )
}

/// The half-bandwidth of the upper-triangular P and its envelope (first[j] ≤ i for every
/// entry (i, j)); an entry below the diagonal is an error.
fn p_band_envelope(p: &CscMatrix<f64>, n: usize) -> Result<(usize, Vec<usize>), IpmError> {
    let mut w = 0usize;
    let mut first: Vec<usize> = (0..n).collect();
    for j in 0..n {
        for k in p.colptr[j]..p.colptr[j + 1] {
            let i = p.rowval[k];
            if i > j {
                return bad(format!("P has an entry below the diagonal at ({i}, {j})"));
            }
            w = w.max(j - i);
            first[j] = first[j].min(i);
        }
    }
    Ok((w, first))
}

/// The m×n matrix A by rows.
fn a_by_rows(a: &CscMatrix<f64>, m: usize, n: usize) -> Rows {
    let mut a_rp = vec![0usize; m + 1];
    for &r in &a.rowval {
        a_rp[r + 1] += 1;
    }
    for r in 0..m {
        a_rp[r + 1] += a_rp[r];
    }
    let mut next = a_rp.clone();
    let mut a_ci = vec![0usize; a.nzval.len()];
    let mut a_v = vec![0.0; a.nzval.len()];
    for j in 0..n {
        for k in a.colptr[j]..a.colptr[j + 1] {
            let r = a.rowval[k];
            a_ci[next[r]] = j;
            a_v[next[r]] = a.nzval[k];
            next[r] += 1;
        }
    }
    (a_rp, a_ci, a_v)
}

/// The rows that W⁻² couples: each ℝ₊ row alone (weight index r), each SOC's rows together
/// (weights m + its d×d block): (first row, row count, first weight index).
fn coupled_blocks(cs: &[(Cone, usize, usize)], m: usize) -> Vec<(usize, usize, usize)> {
    cs.iter()
        .flat_map(|&(c, o, blk)| match c {
            Cone::Nonneg(d) => (o..o + d).map(|r| (r, 1, r)).collect::<Vec<_>>(),
            Cone::Soc(d) => vec![(o, d, m + blk)],
        })
        .collect()
}

/// The symmetric P (given by its upper triangle), both triangles, by rows.
fn p_by_rows(p: &CscMatrix<f64>, n: usize) -> Rows {
    let mut p_rp = vec![0usize; n + 1];
    for j in 0..n {
        for k in p.colptr[j]..p.colptr[j + 1] {
            let i = p.rowval[k];
            p_rp[i + 1] += 1;
            if i != j {
                p_rp[j + 1] += 1;
            }
        }
    }
    for i in 0..n {
        p_rp[i + 1] += p_rp[i];
    }
    let mut fill = p_rp.clone();
    let mut p_ci = vec![0usize; p_rp[n]];
    let mut p_v = vec![0.0; p_rp[n]];
    for j in 0..n {
        for k in p.colptr[j]..p.colptr[j + 1] {
            let i = p.rowval[k];
            p_ci[fill[i]] = j;
            p_v[fill[i]] = p.nzval[k];
            fill[i] += 1;
            if i != j {
                p_ci[fill[j]] = i;
                p_v[fill[j]] = p.nzval[k];
                fill[j] += 1;
            }
        }
    }
    (p_rp, p_ci, p_v)
}

/// P in band storage of half-bandwidth `w` (n·(w + 1) values).
fn p_band_storage(p: &CscMatrix<f64>, n: usize, w: usize) -> Vec<f64> {
    let mut p_band = vec![0.0; n * (w + 1)];
    for j in 0..n {
        for k in p.colptr[j]..p.colptr[j + 1] {
            p_band[band_index(w, j, p.rowval[k])] += p.nzval[k];
        }
    }
    p_band
}

/// The scatter map of `Aᵀ W⁻² A` (A by rows): for every pair of entries of two rows of one
/// coupled block, (band index, weight index, a_i·a_j), lower triangle only.
fn gram_scatter(
    blocks: &[(usize, usize, usize)],
    (a_rp, a_ci, a_v): (&[usize], &[usize], &[f64]),
    w: usize,
) -> Vec<(u32, u32, f64)> {
    let bidx = |i: usize, j: usize| band_index(w, i, j) as u32;
    let mut gram = Vec::new();
    for &(r0, d, w0) in blocks {
        for ri in 0..d {
            for rj in 0..d {
                let (ra, rb) = (r0 + ri, r0 + rj);
                for ka in a_rp[ra]..a_rp[ra + 1] {
                    for kb in a_rp[rb]..a_rp[rb + 1] {
                        if a_ci[kb] <= a_ci[ka] {
                            gram.push((
                                bidx(a_ci[ka], a_ci[kb]),
                                (w0 + ri * d + rj) as u32,
                                a_v[ka] * a_v[kb],
                            ));
                        }
                    }
                }
            }
        }
    }
    gram
}
