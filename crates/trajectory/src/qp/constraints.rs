//! The inequality rows (eq. 7 and the limits): box sides at constraint points or on the
//! Bernstein control points, speed and acceleration discs (second-order cones) or polygons,
//! each row keyed for warm starts across lazy rounds.

use super::model::{Entry, QpModel};
use super::{ACCEL, BOX, BOX_X_MAX, BOX_X_MIN, BOX_Y_MAX, BOX_Y_MIN, QpInput, SPEED};
use crate::poly::{basis_row, row_times};

/// Row `r` with `r·c = b_i`, the i-th Bernstein control point of the degree-`degree`
/// polynomial with monomial coefficients `c` on τ ∈ [0, 1]:
/// `b_i = Σ_{j ≤ i} C(i, j)/C(N, j) · c_j`.
pub fn bernstein_row(degree: usize, i: usize) -> Vec<f64> {
    let binom = |n: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, t| acc * (n - t) as f64 / (t + 1) as f64)
    };
    (0..=degree)
        .map(|j| {
            if j <= i {
                binom(i, j) / binom(degree, j)
            } else {
                0.0
            }
        })
        .collect()
}

/// The identity of one inequality row: which segment, which constraint point τ (its bits),
/// which kind ([`BOX_X_MIN`] … [`ACCEL`], or a hull row), and which row of the kind (polygon
/// side, cone row, Bernstein index). Rows keep their keys from one lazy round to the next, so
/// a solve can start from the previous round's slacks and duals ([`QpWarmStart`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct RowKey {
    pub(super) segment: u32,
    pub(super) tau_bits: u64,
    pub(super) kind: u8,
    pub(super) sub: u8,
}

impl RowKey {
    pub(super) fn with_sub(mut self, sub: u8) -> Self {
        self.sub = sub;
        self
    }
}

/// What a solve leaves for the next one on the same durations: the scaled decision variables
/// and, per row key, the slack and the dual of the interior-point iterate.
#[derive(Debug, Clone, Default)]
pub struct QpWarmStart {
    /// Decision variables (scaled units of [`solve`]).
    pub x: Vec<f64>,
    /// (row key, slack s, dual y), sorted by key.
    pub rows: Vec<(RowKey, f64, f64)>,
}

/// Accumulates inequality rows `Σ coef·z ≤ rhs − const`, or cone rows `s = b − A·z`.
pub(super) struct Rows {
    pub(super) ri: Vec<usize>,
    pub(super) ci: Vec<usize>,
    pub(super) v: Vec<f64>,
    pub(super) b: Vec<f64>,
    pub(super) scratch: Vec<(usize, f64)>,
    /// The identity of each row (for warm starts across rounds).
    pub(super) keys: Vec<RowKey>,
    /// The key the next pushed row gets (its last field is set per row).
    pub(super) key: RowKey,
}

impl Rows {
    pub(super) fn push(&mut self, terms: &[(&[Entry], &[f64], f64)], rhs: f64) {
        self.scratch.clear();
        let mut cst = 0.0;
        for (ents, coefs, mult) in terms {
            for (e, c) in ents.iter().zip(coefs.iter()) {
                let c = c * mult;
                if c == 0.0 {
                    continue;
                }
                match *e {
                    Entry::Var(i, s) => self.scratch.push((i, c * s)),
                    Entry::Const(v) => cst += c * v,
                }
            }
        }
        if self.scratch.is_empty() {
            // A row on fixed states only (start or goal): nothing to optimise. Start and goal
            // lie in their boxes by construction (possibly on an edge, inside the margin δ) and
            // their speed and acceleration are validated by the planner; verification checks
            // them again.
            return;
        }
        let row = self.b.len();
        for &(i, c) in &self.scratch {
            self.ri.push(row);
            self.ci.push(i);
            self.v.push(c);
        }
        self.b.push(rhs - cst);
        self.keys.push(self.key);
    }

    /// Pushes a second-order cone `‖(v_x, v_y)‖ ≤ 1` with `v_x`, `v_y` given as terms; skipped
    /// (returns false) when both are constant.
    pub(super) fn push_cone(
        &mut self,
        vx: (&[Entry], &[f64], f64),
        vy: (&[Entry], &[f64], f64),
    ) -> bool {
        let has_var = |(ents, coefs, _): &(&[Entry], &[f64], f64)| {
            ents.iter()
                .zip(coefs.iter())
                .any(|(e, c)| *c != 0.0 && matches!(e, Entry::Var(..)))
        };
        if !has_var(&vx) && !has_var(&vy) {
            return false;
        }
        self.b.push(1.0);
        self.keys.push(self.key.with_sub(0));
        for (sub, (ents, coefs, mult)) in [vx, vy].into_iter().enumerate() {
            let row = self.b.len();
            let mut cst = 0.0;
            for (e, c) in ents.iter().zip(coefs.iter()) {
                let c = c * mult;
                if c == 0.0 {
                    continue;
                }
                match *e {
                    Entry::Var(i, s) => {
                        self.ri.push(row);
                        self.ci.push(i);
                        self.v.push(-c * s);
                    }
                    Entry::Const(v) => cst += c * v,
                }
            }
            self.b.push(cst);
            self.keys.push(self.key.with_sub(sub as u8 + 1));
        }
        true
    }
}

/// The inequality rows of one solve: the ℝ₊ rows first, then the second-order cones' rows.
pub(super) struct ConstraintRows {
    /// All rows, in that order.
    pub(super) rows: Rows,
    /// Number of ℝ₊ rows.
    pub(super) m_lin: usize,
    /// Number of 3-D second-order cones.
    pub(super) n_cones: usize,
}

/// Margin δ per box and axis: `box_margin_um`, but never more than a quarter of the box's
/// width or of its overlap with a neighbour (so a thin overlap stays feasible).
fn box_margins(inp: &QpInput) -> Vec<[f64; 2]> {
    let m = inp.boxes.len();
    (0..m)
        .map(|k| {
            let b = &inp.boxes[k];
            let mut w = [b.width(), b.height()];
            for nb in [k.checked_sub(1), (k + 1 < m).then_some(k + 1)]
                .into_iter()
                .flatten()
            {
                if let Some(x) = b.intersection(&inp.boxes[nb]) {
                    w[0] = w[0].min(x.width());
                    w[1] = w[1].min(x.height());
                }
            }
            let d = inp.box_margin_um;
            [d.min(0.25 * w[0]), d.min(0.25 * w[1])]
        })
        .collect()
}

/// Assembles the rows of `inp` on the layout of `model`.
pub(super) fn constraint_rows(inp: &QpInput, model: &QpModel) -> ConstraintRows {
    let m = inp.boxes.len();
    let deg = inp.degree;
    let bmat = &model.bmat;
    let ents = &model.ents;
    let l = inp.scale;
    let new_rows = || Rows {
        ri: Vec::new(),
        ci: Vec::new(),
        v: Vec::new(),
        b: Vec::new(),
        scratch: Vec::new(),
        keys: Vec::new(),
        key: RowKey::default(),
    };
    let mut rows = new_rows();
    let mut soc = new_rows();
    let mut n_cones = 0usize;
    let ns = inp.polygon_sides;
    let h = (std::f64::consts::PI / ns.max(1) as f64).cos() * (1.0 - inp.limit_margin_rel);
    let dirs: Vec<(f64, f64)> = (0..ns)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / ns as f64;
            (a.cos(), a.sin())
        })
        .collect();
    let margins = box_margins(inp);
    for k in 0..m {
        let tk = inp.durations[k];
        let bx = &inp.boxes[k];
        let lo = [bx.x_min, bx.y_min];
        let hi = [bx.x_max, bx.y_max];
        let hull = inp.hull_boxes.get(k).copied().unwrap_or(false);
        if hull {
            for i in 0..=deg {
                let r = row_times(&bernstein_row(deg, i), bmat);
                for axis in 0..2 {
                    rows.key = RowKey {
                        segment: k as u32,
                        tau_bits: u64::MAX,
                        kind: 64 + axis as u8,
                        sub: i as u8,
                    };
                    let delta = margins[k][axis];
                    let up = (hi[axis] - delta - inp.origin[axis]) / l;
                    let dn = (lo[axis] + delta - inp.origin[axis]) / l;
                    rows.push(&[(&ents[k][axis], &r, 1.0)], up);
                    rows.key.kind += 2;
                    rows.push(&[(&ents[k][axis], &r, -1.0)], -dn);
                }
            }
        }
        for &(tau, mask) in &inp.points[k] {
            if mask & BOX != 0 && !hull {
                let r = row_times(&basis_row(deg, 0, tau), bmat);
                for axis in 0..2 {
                    let (bit_lo, bit_hi) = if axis == 0 {
                        (BOX_X_MIN, BOX_X_MAX)
                    } else {
                        (BOX_Y_MIN, BOX_Y_MAX)
                    };
                    let delta = margins[k][axis];
                    let key = |kind: u8| RowKey {
                        segment: k as u32,
                        tau_bits: tau.to_bits(),
                        kind,
                        sub: 0,
                    };
                    if mask & bit_hi != 0 {
                        let up = (hi[axis] - delta - inp.origin[axis]) / l;
                        rows.key = key(bit_hi);
                        rows.push(&[(&ents[k][axis], &r, 1.0)], up);
                    }
                    if mask & bit_lo != 0 {
                        let dn = (lo[axis] + delta - inp.origin[axis]) / l;
                        rows.key = key(bit_lo);
                        rows.push(&[(&ents[k][axis], &r, -1.0)], -dn);
                    }
                }
            }
            for (bit, deriv, limit) in [
                (SPEED, 1usize, inp.limits.speed_um_s),
                (ACCEL, 2usize, inp.limits.accel_um_s2),
            ] {
                if mask & bit == 0 {
                    continue;
                }
                let r = row_times(&basis_row(deg, deriv, tau), bmat);
                let f = l / (tk.powi(deriv as i32) * limit);
                let key = RowKey {
                    segment: k as u32,
                    tau_bits: tau.to_bits(),
                    kind: bit,
                    sub: 0,
                };
                soc.key = key;
                if ns == 0 {
                    // Exact disc, shrunk by `limit_margin_rel` so that the solver's tolerance and
                    // the curve between constraint points stay inside the limit.
                    let g = f / (1.0 - inp.limit_margin_rel);
                    if soc.push_cone((&ents[k][0], &r, g), (&ents[k][1], &r, g)) {
                        n_cones += 1;
                    }
                } else {
                    for (side, &(cx, cy)) in dirs.iter().enumerate() {
                        rows.key = key.with_sub(side as u8);
                        rows.push(&[(&ents[k][0], &r, f * cx), (&ents[k][1], &r, f * cy)], h);
                    }
                }
            }
        }
    }
    let m_lin = rows.b.len();
    rows.ri.extend(soc.ri.iter().map(|r| r + m_lin));
    rows.ci.extend(soc.ci);
    rows.v.extend(soc.v);
    rows.b.extend(soc.b);
    rows.keys.extend(soc.keys);

    ConstraintRows {
        rows,
        m_lin,
        n_cones,
    }
}
