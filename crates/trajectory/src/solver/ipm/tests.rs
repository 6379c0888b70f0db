//! The solver against closed forms, brute force, Clarabel and its own KKT conditions.

use super::*;
use crate::qp::csc_from_triplets;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn upper(n: usize, dense: &[Vec<f64>]) -> CscMatrix<f64> {
    let (mut ri, mut ci, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        for j in i..n {
            if dense[i][j] != 0.0 {
                ri.push(i);
                ci.push(j);
                v.push(dense[i][j]);
            }
        }
    }
    csc_from_triplets(n, n, &ri, &ci, &v)
}

fn sparse(m: usize, n: usize, dense: &[Vec<f64>]) -> CscMatrix<f64> {
    let (mut ri, mut ci, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..m {
        for j in 0..n {
            if dense[i][j] != 0.0 {
                ri.push(i);
                ci.push(j);
                v.push(dense[i][j]);
            }
        }
    }
    csc_from_triplets(m, n, &ri, &ci, &v)
}

#[test]
fn band_cholesky_solves_a_banded_spd_system() {
    let mut rng = Pcg64::seed_from_u64(3);
    for (n, w) in [(1usize, 0usize), (7, 2), (40, 5), (60, 15)] {
        // H = B Bᵀ + I with B lower banded of half-width w/2: banded of half-width ≤ w.
        let half = w / 2;
        let mut b = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in i.saturating_sub(half)..=i {
                b[i][j] = rng.random_range(-1.0..1.0);
            }
        }
        let mut h = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                h[i][j] = (0..n).map(|k| b[i][k] * b[j][k]).sum::<f64>();
            }
            h[i][i] += 1.0;
        }
        let first: Vec<usize> = (0..n).map(|i| i.saturating_sub(w)).collect();
        let mut band = Band::new(n, w, &first);
        for i in 0..n {
            for j in i.saturating_sub(w)..=i {
                band.add(i, j, h[i][j]);
            }
        }
        assert!(band.cholesky());
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut r: Vec<f64> = (0..n).map(|i| dot(&h[i], &x)).collect();
        band.solve(&mut r);
        for i in 0..n {
            assert!((r[i] - x[i]).abs() < 1e-10, "n {n} w {w} i {i}");
        }
    }
    // Not positive definite: refused.
    let mut band = Band::new(2, 1, &[0, 0]);
    band.add(0, 0, 1.0);
    band.add(1, 0, 2.0);
    band.add(1, 1, 1.0);
    assert!(!band.cholesky());
}

#[test]
fn soc_step_matches_bisection() {
    let mut rng = Pcg64::seed_from_u64(9);
    let inside = |v: &[f64]| v[0] >= (v[1] * v[1] + v[2] * v[2]).sqrt();
    for _ in 0..2000 {
        let u: [f64; 2] = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let t = (u[0] * u[0] + u[1] * u[1]).sqrt() + rng.random_range(0.01..1.0);
        let x = [t, u[0], u[1]];
        let d = [
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        ];
        let a = soc_max_step(&x, &d);
        let at = |al: f64| [x[0] + al * d[0], x[1] + al * d[1], x[2] + al * d[2]];
        if a.is_infinite() {
            assert!(inside(&at(1e6)), "x {x:?} d {d:?}");
            continue;
        }
        assert!(inside(&at(a * (1.0 - 1e-9))), "x {x:?} d {d:?} α {a}");
        assert!(
            !inside(&at(a * (1.0 + 1e-6) + 1e-12)),
            "x {x:?} d {d:?} α {a}"
        );
    }
}

#[test]
fn closed_forms_box_and_disc() {
    // min ½‖x − c‖² s.t. x ≤ u (ℝ₊ rows) and ‖(x₂, x₃)‖ ≤ 1 (a SOC): x = (min(c₁, u),
    // projection of (c₂, c₃) onto the unit disc).
    for (c, u) in [
        ([2.0, 3.0, 4.0], 1.0),
        ([0.5, 0.3, -0.2], 1.0),
        ([-5.0, -1.2, 1.6], -2.0),
    ] {
        let (c, u): ([f64; 3], f64) = (c, u);
        let p = upper(
            3,
            &[
                vec![1.0, 0.0, 0.0],
                vec![0.0, 1.0, 0.0],
                vec![0.0, 0.0, 1.0],
            ],
        );
        let q = [-c[0], -c[1], -c[2]];
        // Rows: x₁ ≤ u; s = (1, x₂, x₃) ∈ SOC: b − A x = (1, x₂, x₃).
        let a = sparse(
            4,
            3,
            &[
                vec![1.0, 0.0, 0.0],
                vec![0.0, 0.0, 0.0],
                vec![0.0, -1.0, 0.0],
                vec![0.0, 0.0, -1.0],
            ],
        );
        let b = [u, 1.0, 0.0, 0.0];
        let cones = [Cone::Nonneg(1), Cone::Soc(3)];
        let ipm = BandedIpm::new(&p, &q, &a, &b, &cones, IpmSettings::default()).unwrap();
        let sol = ipm.solve();
        assert_eq!(sol.status, IpmStatus::Solved);
        let nrm = (c[1] * c[1] + c[2] * c[2]).sqrt().max(1.0);
        let want = [c[0].min(u), c[1] / nrm, c[2] / nrm];
        for i in 0..3 {
            assert!(
                (sol.x[i] - want[i]).abs() < 1e-6,
                "c {c:?}: {:?} vs {want:?}",
                sol.x
            );
        }
    }
}

/// (P, q, A, b, cones).
type Problem = (
    CscMatrix<f64>,
    Vec<f64>,
    CscMatrix<f64>,
    Vec<f64>,
    Vec<Cone>,
);

/// A random banded QP like the corridor QP: P banded SPD, ℝ₊ rows and 3-D SOCs each on a
/// window of consecutive variables, feasible by construction (b from a random interior x).
fn random_problem(rng: &mut Pcg64, n: usize) -> Problem {
    let w = 4usize;
    let mut pd = vec![vec![0.0f64; n]; n];
    for i in 0..n {
        for j in i..(i + w).min(n) {
            let v = if i == j {
                0.0
            } else {
                rng.random_range(-0.2..0.2)
            };
            pd[i][j] = v;
            pd[j][i] = v;
        }
    }
    for i in 0..n {
        pd[i][i] = 1.0 + rng.random_range(0.0..1.0);
        let off: f64 = (0..n).filter(|&j| j != i).map(|j| pd[i][j].abs()).sum();
        pd[i][i] += off; // diagonally dominant: SPD
    }
    let q: Vec<f64> = (0..n).map(|_| rng.random_range(-10.0..10.0)).collect();
    let x0: Vec<f64> = (0..n).map(|_| rng.random_range(-0.5..0.5)).collect();
    let (nl, nc) = (n, n / 3);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    for _ in 0..nl {
        let mut r = vec![0.0; n];
        let c0 = rng.random_range(0..n - w);
        for j in c0..c0 + w {
            r[j] = rng.random_range(-1.0..1.0);
        }
        b.push(dot(&r, &x0) + rng.random_range(0.05..1.0));
        rows.push(r);
    }
    for _ in 0..nc {
        // (t, u) = (1.5, A₂ x): ‖A₂ x‖ ≤ 1.5, with ‖A₂ x0‖ ≤ 1.
        let c0 = rng.random_range(0..n - w);
        let mut r1 = vec![0.0; n];
        let mut r2 = vec![0.0; n];
        for j in c0..c0 + w {
            r1[j] = rng.random_range(-1.0..1.0);
            r2[j] = rng.random_range(-1.0..1.0);
        }
        let (v1, v2) = (dot(&r1, &x0), dot(&r2, &x0));
        let sc = (v1 * v1 + v2 * v2).sqrt().max(1.0);
        r1.iter_mut().for_each(|v| *v /= sc);
        r2.iter_mut().for_each(|v| *v /= sc);
        rows.push(vec![0.0; n]);
        b.push(1.5);
        rows.push(r1.iter().map(|v| -v).collect());
        b.push(0.0);
        rows.push(r2.iter().map(|v| -v).collect());
        b.push(0.0);
    }
    let mut cones = vec![Cone::Nonneg(nl)];
    cones.extend((0..nc).map(|_| Cone::Soc(3)));
    (upper(n, &pd), q, sparse(rows.len(), n, &rows), b, cones)
}

#[test]
fn agrees_with_clarabel_on_random_banded_problems() {
    let mut rng = Pcg64::seed_from_u64(17);
    let mut active = 0;
    let mut solved = 0;
    for case in 0..40 {
        let n = rng.random_range(6..60);
        let (p, q, a, b, cones) = random_problem(&mut rng, n);
        // The planner's tolerances (`qp_tol_gap` 1e-10), for both solvers.
        let tight = IpmSettings {
            tol_gap_abs: 1e-10,
            tol_gap_rel: 1e-10,
            ..IpmSettings::default()
        };
        let ipm = BandedIpm::new(&p, &q, &a, &b, &cones, tight).unwrap();
        let sol = ipm.solve();
        assert!(
            matches!(sol.status, IpmStatus::Solved | IpmStatus::AlmostSolved),
            "case {case}: {:?}",
            sol.status
        );
        solved += usize::from(sol.status == IpmStatus::Solved);
        let ccones: Vec<SupportedConeT<f64>> = cones
            .iter()
            .map(|c| match *c {
                Cone::Nonneg(d) => SupportedConeT::NonnegativeConeT(d),
                Cone::Soc(d) => SupportedConeT::SecondOrderConeT(d),
            })
            .collect();
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .build()
            .unwrap();
        let mut cl = DefaultSolver::new(&p, &q, &a, &b, &ccones, settings).unwrap();
        cl.solve();
        assert_eq!(cl.solution.status, SolverStatus::Solved);
        let x = &cl.solution.x;
        let scale = 1.0 + norm_inf(x);
        // A stalled solve (AlmostSolved) is as accurate as the reduced tolerances promise.
        let tol = if sol.status == IpmStatus::Solved {
            1e-5
        } else {
            1e-3
        };
        for j in 0..n {
            assert!(
                (sol.x[j] - x[j]).abs() < tol * scale,
                "case {case} x[{j}]: {} vs Clarabel {}",
                sol.x[j],
                x[j]
            );
        }
        assert!((sol.objective - cl.solution.obj_val).abs() < tol * (1.0 + sol.objective.abs()));
        // Feasible: s = b − A x in K.
        let mut ax = vec![0.0; b.len()];
        ipm.a_times(&sol.x, &mut ax);
        let s: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        for &(c, o, _) in &ipm.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        assert!(s[r] > -1e-7, "case {case} row {r}: {}", s[r]);
                        active += usize::from(s[r] < 1e-6);
                    }
                }
                Cone::Soc(d) => assert!(soc_det(&s[o..o + d]) > -1e-6 && s[o] > 0.0),
            }
        }
    }
    // Stalls at the normal equations' accuracy are the exception.
    assert!(solved >= 36, "only {solved} of 40 fully solved");
    // The problems do bind (the test is not about unconstrained minima).
    assert!(active > 40, "only {active} active rows");
}

#[test]
fn an_infeasible_problem_is_never_reported_solved() {
    // x ≤ −1 and −x ≤ −1 (x ≥ 1).
    let p = upper(1, &[vec![1.0]]);
    let a = sparse(2, 1, &[vec![1.0], vec![-1.0]]);
    let sol = BandedIpm::new(
        &p,
        &[0.0],
        &a,
        &[-1.0, -1.0],
        &[Cone::Nonneg(2)],
        IpmSettings::default(),
    )
    .unwrap()
    .solve();
    assert_eq!(sol.status, IpmStatus::Infeasible);
    // The certificate itself: y ∈ ℝ₊², bᵀy < 0, Aᵀy ≈ 0.
    assert!(sol.y.iter().all(|&v| v > 0.0));
    assert!(-sol.y[0] - sol.y[1] < 0.0);
    assert!((sol.y[0] - sol.y[1]).abs() <= 1e-8 * (sol.y[0] + sol.y[1]));
}

#[test]
fn bad_problems_and_settings_are_refused() {
    let p = upper(2, &[vec![1.0, 0.0], vec![0.0, 1.0]]);
    let a = sparse(1, 2, &[vec![1.0, 1.0]]);
    let ok = IpmSettings::default();
    // The error message of a refused problem (b = [1], A as above).
    let refused = |p: &CscMatrix<f64>, q: &[f64], cones: &[Cone], st: IpmSettings| {
        BandedIpm::new(p, q, &a, &[1.0], cones, st)
            .err()
            .unwrap()
            .to_string()
    };
    let q0 = [0.0, 0.0];
    let nn1 = [Cone::Nonneg(1)];
    assert!(refused(&p, &[0.0], &nn1, ok).contains("P is 2×2"));
    assert!(refused(&p, &q0, &[Cone::Nonneg(2)], ok).contains("cover 2 rows"));
    assert!(refused(&p, &[f64::NAN, 0.0], &nn1, ok).contains("not finite"));
    assert!(refused(&p, &q0, &[Cone::Soc(1)], ok).contains("dimension 1"));
    let lower = csc_from_triplets(2, 2, &[1], &[0], &[1.0]);
    assert!(refused(&lower, &q0, &nn1, ok).contains("below the diagonal"));
    let bad = IpmSettings {
        max_step_fraction: 1.0,
        ..ok
    };
    assert!(refused(&p, &q0, &nn1, bad).contains("max_step_fraction"));
    let bad = IpmSettings {
        tol_feas: -1.0,
        ..ok
    };
    assert!(refused(&p, &q0, &nn1, bad).contains("tol_feas"));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Whatever the random banded problem, a `Solved` answer satisfies the KKT conditions
    /// it claims (independent of any other solver): s = b − A x in K, y in K, the dual
    /// residual P x + q + Aᵀy and the gap sᵀy within the tolerances.
    #[test]
    fn solved_answers_satisfy_kkt(seed in 0u64..1_000_000, n in 6usize..40) {
        let mut rng = Pcg64::seed_from_u64(seed);
        let (p, q, a, b, cones) = random_problem(&mut rng, n);
        let st = IpmSettings::default();
        let ipm = BandedIpm::new(&p, &q, &a, &b, &cones, st).unwrap();
        let sol = ipm.solve();
        proptest::prop_assume!(sol.status == IpmStatus::Solved);
        let m = b.len();
        let mut ax = vec![0.0; m];
        ipm.a_times(&sol.x, &mut ax);
        let mut px = vec![0.0; n];
        ipm.p_times(&sol.x, &mut px);
        let mut aty = vec![0.0; n];
        ipm.at_times(&sol.y, &mut aty);
        let s: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        for &(c, o, _) in &ipm.cones {
            match c {
                Cone::Nonneg(d) => {
                    for r in o..o + d {
                        proptest::prop_assert!(s[r] >= -1e-7 && sol.y[r] >= 0.0);
                    }
                }
                Cone::Soc(d) => {
                    for v in [&s[o..o + d], &sol.y[o..o + d]] {
                        let nu = v[1..].iter().map(|x| x * x).sum::<f64>().sqrt();
                        proptest::prop_assert!(v[0] >= nu - 1e-7);
                    }
                }
            }
        }
        let scale = 1.0 + norm_inf(&q).max(norm_inf(&px)).max(norm_inf(&aty));
        let rd: f64 = (0..n).map(|j| (px[j] + q[j] + aty[j]).abs()).fold(0.0, f64::max);
        proptest::prop_assert!(rd <= 1e-8 * scale, "dual residual {}", rd);
        let gap = dot(&s, &sol.y);
        proptest::prop_assert!(gap <= 1e-6 * (1.0 + sol.objective.abs()), "gap {}", gap);
    }
}
