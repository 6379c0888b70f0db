//! Validation of the problem and the settings, and the band layout: the half-bandwidth and
//! envelope of H, A by rows, P in band storage and by rows, the scatter map of `Aᵀ W⁻² A`.

use super::band::band_index;
use super::{BandedIpm, Cone, IpmError, IpmSettings, MAX_SOC};
use clarabel::algebra::CscMatrix;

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
        let bad = |s: String| Err(IpmError::Problem(s));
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
        let s = settings;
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
        )?;
        // P upper triangular; its band and envelope (first[j] ≤ i for every entry (i, j)).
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
        // A by rows.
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
        // The rows that W⁻² couples: each ℝ₊ row alone (weight index r), each SOC's rows
        // together (weights m + its d×d block): (first row, row count, first weight index).
        let blocks: Vec<(usize, usize, usize)> = cs
            .iter()
            .flat_map(|&(c, o, blk)| match c {
                Cone::Nonneg(d) => (o..o + d).map(|r| (r, 1, r)).collect::<Vec<_>>(),
                Cone::Soc(d) => vec![(o, d, m + blk)],
            })
            .collect();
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
        let ld = w + 1;
        let bidx = |i: usize, j: usize| band_index(w, i, j) as u32;
        // P, both triangles, by rows.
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
        let mut p_band = vec![0.0; n * ld];
        for j in 0..n {
            for k in p.colptr[j]..p.colptr[j + 1] {
                p_band[bidx(j, p.rowval[k]) as usize] += p.nzval[k];
            }
        }
        let mut gram = Vec::new();
        for &(r0, d, w0) in &blocks {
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
