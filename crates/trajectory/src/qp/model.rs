//! The part of the QP that depends on the durations only: the variable layout along the path,
//! each segment's local-parameter map (eq. 6's equalities eliminated) and the objective
//! (eqs. 5 and 8), scaled.

use super::QpInput;
use crate::poly::{congruence, gram, local_len, local_to_monomial, row_times};
use clarabel::algebra::CscMatrix;

#[derive(Debug, Clone, Copy)]
pub(super) enum Entry {
    Var(usize, f64),
    Const(f64),
}

/// Variable order along the path, so that every segment's variables are contiguous and the
/// Newton matrix is banded ([`crate::solver::ipm`]): for each segment k its bubbles (x then y), then the
/// joint k + 1 if interior (x: p, v, a; y: p, v, a).
pub(super) struct Layout {
    nb: usize,
}

impl Layout {
    fn stride(&self) -> usize {
        2 * self.nb + 6
    }
    fn len(&self, m: usize) -> usize {
        m * 2 * self.nb + 6 * (m - 1)
    }
    fn joint(&self, axis: usize, i: usize, what: usize) -> usize {
        (i - 1) * self.stride() + 2 * self.nb + 3 * axis + what
    }
    fn bubble(&self, axis: usize, k: usize, b: usize) -> usize {
        k * self.stride() + axis * self.nb + b
    }
}

pub(super) fn entries(inp: &QpInput, lay: &Layout, k: usize, axis: usize) -> Vec<Entry> {
    let t = inp.durations;
    let tk = t[k];
    let l = inp.scale;
    let o = inp.origin[axis];
    let mut e = Vec::with_capacity(6 + lay.nb);
    for (end, i) in [(0usize, k), (1usize, k + 1)] {
        let fixed = if end == 0 && i == 0 {
            Some(inp.start)
        } else if end == 1 && i == inp.boxes.len() {
            Some(inp.goal)
        } else {
            None
        };
        match fixed {
            Some(s) => {
                e.push(Entry::Const((s.p[axis] - o) / l));
                e.push(Entry::Const(tk * s.v[axis] / l));
                e.push(Entry::Const(tk * tk * s.a[axis] / l));
            }
            None => {
                let theta = 0.5 * (t[i - 1] + t[i]);
                let r = tk / theta;
                e.push(Entry::Var(lay.joint(axis, i, 0), 1.0));
                e.push(Entry::Var(lay.joint(axis, i, 1), r));
                e.push(Entry::Var(lay.joint(axis, i, 2), r * r));
            }
        }
    }
    for b in 0..lay.nb {
        e.push(Entry::Var(lay.bubble(axis, k, b), 1.0));
    }
    e
}

/// The part of the QP that depends on the durations, not on the constraint points: the
/// variable layout, each segment's local-parameter map and the objective (P upper-triangular
/// CSC and q, scaled). Built once per set of durations and reused by every lazy round.
#[derive(Debug, Clone)]
pub struct QpModel {
    pub(super) n: usize,
    pub(super) bmat: Vec<Vec<f64>>,
    pub(super) ents: Vec<[Vec<Entry>; 2]>,
    pub(super) p: CscMatrix<f64>,
    pub(super) q: Vec<f64>,
}

impl QpModel {
    /// Builds the model of `inp` (its points, boxes and limits are not read).
    pub fn new(inp: &QpInput) -> QpModel {
        let m = inp.boxes.len();
        assert!(m >= 1 && inp.durations.len() == m);
        let deg = inp.degree;
        let nl = local_len(deg);
        let lay = Layout { nb: deg - 5 };
        let n = lay.len(m);
        let bmat = local_to_monomial(deg);
        let bqb = congruence(&bmat, &gram(deg, 3));
        let bmb = congruence(&bmat, &gram(deg, 0));

        let ents: Vec<[Vec<Entry>; 2]> = (0..m)
            .map(|k| [entries(inp, &lay, k, 0), entries(inp, &lay, k, 1)])
            .collect();

        // Objective.
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        let mut q = vec![0.0; n];
        for k in 0..m {
            let tk = inp.durations[k];
            let wj = tk.powi(-5);
            let wl = inp.lambda * tk;
            for axis in 0..2 {
                let e = &ents[k][axis];
                let g: Vec<f64> = if wl > 0.0 {
                    row_times(&inp.moments[k][axis], &bmat)
                        .iter()
                        .map(|v| -2.0 * wl * v)
                        .collect()
                } else {
                    vec![0.0; nl]
                };
                for a in 0..nl {
                    let Entry::Var(ia, sa) = e[a] else { continue };
                    q[ia] += g[a] * sa;
                    for b in 0..nl {
                        let kab = wj * bqb[a][b] + wl * bmb[a][b];
                        match e[b] {
                            Entry::Var(ib, sb) => {
                                if ia <= ib {
                                    pi.push(ia);
                                    pj.push(ib);
                                    pv.push(2.0 * kab * sa * sb);
                                }
                            }
                            Entry::Const(cb) => q[ia] += 2.0 * kab * sa * cb,
                        }
                    }
                }
            }
        }
        // The objective divided by its largest Hessian diagonal.
        let mut diag = vec![0.0f64; n];
        for ((&i, &j), &v) in pi.iter().zip(&pj).zip(&pv) {
            if i == j {
                diag[i] += v;
            }
        }
        let dmax = diag.iter().fold(0.0f64, |a, &d| a.max(d.abs()));
        let norm = if dmax > 0.0 { 1.0 / dmax } else { 1.0 };
        pv.iter_mut().for_each(|v| *v *= norm);
        q.iter_mut().for_each(|v| *v *= norm);
        let p = csc_from_triplets(n, n, &pi, &pj, &pv);
        QpModel {
            n,
            bmat,
            ents,
            p,
            q,
        }
    }
}

/// The `m × n` compressed-sparse-column matrix of the triplets `(ri, ci, v)`, repeated
/// entries summed: a counting sort by column and an insertion sort of each (short) column
/// (what `CscMatrix::new_from_triplets` does with a general sort, ~10× the work here).
pub fn csc_from_triplets(
    m: usize,
    n: usize,
    ri: &[usize],
    ci: &[usize],
    v: &[f64],
) -> CscMatrix<f64> {
    let mut colptr = vec![0usize; n + 1];
    for &c in ci {
        colptr[c + 1] += 1;
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    let mut next = colptr.clone();
    let mut rows = vec![0usize; v.len()];
    let mut vals = vec![0.0f64; v.len()];
    for ((&r, &c), &x) in ri.iter().zip(ci).zip(v) {
        let k = next[c];
        rows[k] = r;
        vals[k] = x;
        next[c] += 1;
    }
    // Sort each column by row and merge repeats, compacting in place.
    let mut out_ptr = vec![0usize; n + 1];
    let mut w = 0usize;
    for c in 0..n {
        let (lo, hi) = (colptr[c], colptr[c + 1]);
        for i in lo + 1..hi {
            let (r, x) = (rows[i], vals[i]);
            let mut j = i;
            while j > lo && rows[j - 1] > r {
                rows[j] = rows[j - 1];
                vals[j] = vals[j - 1];
                j -= 1;
            }
            rows[j] = r;
            vals[j] = x;
        }
        let start = w;
        for i in lo..hi {
            if w > start && rows[w - 1] == rows[i] {
                vals[w - 1] += vals[i];
            } else {
                rows[w] = rows[i];
                vals[w] = vals[i];
                w += 1;
            }
        }
        out_ptr[c + 1] = w;
    }
    rows.truncate(w);
    vals.truncate(w);
    CscMatrix::new(m, n, out_ptr, rows, vals)
}
