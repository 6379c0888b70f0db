//! One instrumented plan on a Moving AI map (the benchmark's case), for profiling:
//! `cargo run --release -p helinav-trajectory --example plan_profile [MAP] [CELL_UM] [REPEATS]`.

use helinav_planning::benchmark_data::movingai_dir_or_skip;
use helinav_planning::{inflate, read_movingai_map, read_movingai_scen};
use helinav_trajectory::{State, TrajectoryPlanner, TrajectorySettings, global_path_with};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let map = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "maze512-32-0".into());
    let cell: f64 = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(10.0);
    let repeats: usize = args.get(3).and_then(|v| v.parse().ok()).unwrap_or(5);
    let Some(data) = movingai_dir_or_skip("the plan_profile example") else {
        return;
    };
    let grid = read_movingai_map(data.join(format!("{map}.map")), cell).unwrap();
    let scen = read_movingai_scen(data.join(format!("{map}.map.scen"))).unwrap();
    let mut settings = TrajectorySettings::default();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if std::env::var("TRAJ_LAZY").as_deref() == Ok("0") {
        // The previous pipeline: a fixed grid of points, Clarabel's default gap, 0.1 nm margins.
        settings.lazy_constraints = false;
        settings.qp_tol_gap = 1e-8;
        settings.qp_box_margin_um = 1e-4;
        settings.qp_limit_margin_rel = 1e-4;
    }
    if let Some(v) = env("TRAJ_SCREEN_N") {
        settings.screen_samples = v as usize;
    }
    if let Some(v) = env("TRAJ_BAND_UM") {
        settings.screen_band_um = v;
    }
    if let Some(v) = env("TRAJ_BAND_REL") {
        settings.screen_band_rel = v;
    }
    if let Some(v) = env("TRAJ_BOXM") {
        settings.qp_box_margin_um = v;
    }
    if let Some(v) = env("TRAJ_LIMM") {
        settings.qp_limit_margin_rel = v;
    }
    if let Some(v) = env("TRAJ_EXPLORE") {
        settings.qp_explore_tol_gap = v;
    }
    if let Some(v) = env("TRAJ_TOL") {
        settings.qp_tol_gap = v;
    }
    if let Some(v) = env("TRAJ_DEGREE") {
        settings.degree = v as usize;
    }
    if std::env::var("TRAJ_CLARABEL").is_ok() {
        settings.qp_solver = helinav_trajectory::QpSolver::Clarabel;
    }
    if std::env::var("TRAJ_NOIR").is_ok() {
        settings.qp_iterative_refinement = false;
    }
    if let Some(v) = env("TRAJ_DEDUP") {
        settings.screen_dedup_tau = v;
    }
    let inflated = inflate(&grid, settings.inflation_radius_um);
    let planner = TrajectoryPlanner::new(&grid, &[], settings).unwrap();
    if let Some(nsweep) = env("TRAJ_SWEEP") {
        // Robustness sweep: the `nsweep` longest scenarios with free endpoints.
        let (mut ok, mut fail, mut solves, mut secs, mut fallbacks) = (0, 0, 0, 0.0, 0);
        let mut retries = 0;
        let mut clarabel = 0;
        for sc in scen
            .iter()
            .rev()
            .filter(|sc| {
                !inflated.is_blocked(sc.start.0, sc.start.1)
                    && !inflated.is_blocked(sc.goal.0, sc.goal.1)
            })
            .take(nsweep as usize)
        {
            let a = inflated.cell_center_world(sc.start.0, sc.start.1);
            let b = inflated.cell_center_world(sc.goal.0, sc.goal.1);
            let t = Instant::now();
            match planner.plan_on(&inflated, State::rest(a), b) {
                Ok(p) => {
                    ok += 1;
                    solves += p.report.solves;
                    fallbacks += p.report.lazy_fallbacks;
                    retries += p.report.time_retries;
                    clarabel += p.report.clarabel_fallbacks;
                    if p.report.lazy_fallbacks > 0 {
                        eprintln!("scenario {}: fallback", sc.index);
                    }
                }
                Err(e) => {
                    fail += 1;
                    eprintln!("scenario {}: {e}", sc.index);
                }
            }
            secs += t.elapsed().as_secs_f64();
        }
        eprintln!(
            "sweep: {ok} ok, {fail} failed, {solves} solves, {fallbacks} lazy fallbacks, \
             {retries} time lengthenings, {clarabel} solves handed to Clarabel, {:.1} ms",
            secs * 1e3
        );
        return;
    }
    let mut chosen = None;
    let only: Option<usize> = std::env::var("TRAJ_SCEN").ok().and_then(|v| v.parse().ok());
    for sc in scen.iter().rev() {
        if only.is_some_and(|i| i != sc.index) {
            continue;
        }
        let (s, g) = (sc.start, sc.goal);
        if inflated.is_blocked(s.0, s.1) || inflated.is_blocked(g.0, g.1) {
            continue;
        }
        let (a, b) = (
            inflated.cell_center_world(s.0, s.1),
            inflated.cell_center_world(g.0, g.1),
        );
        let res = planner.plan_on(&inflated, State::rest(a), b);
        if only.is_some()
            && let Err(e) = &res
        {
            eprintln!("scenario {}: {e}", sc.index);
        }
        if let Ok(p) = res
            && (20..=60).contains(&p.boxes.len())
        {
            chosen = Some((sc.index, a, b));
            break;
        }
    }
    let (index, a, b) = chosen.expect("no scenario with 20–60 segments");
    let mut ctx = helinav_planning::SearchContext::new();
    for _ in 0..repeats {
        let t0 = Instant::now();
        let path = global_path_with(&mut ctx, &inflated, a, b).unwrap();
        let jps = t0.elapsed().as_secs_f64() * 1e3;
        let p = planner.plan_path(&path).unwrap();
        let all = t0.elapsed().as_secs_f64() * 1e3;
        let r = &p.report;
        eprintln!(
            "scenario {index}: {} segments, {:.1} s; {all:.2} ms = JPS {jps:.2} + corridors {:.2} + assembly {:.2} + solver {:.2} + verify {:.2}; solves {} rows {} vars {}",
            p.boxes.len(),
            p.duration(),
            r.corridor_s * 1e3,
            r.assembly_s * 1e3,
            r.solver_s * 1e3,
            r.verify_s * 1e3,
            r.solves,
            r.constraints,
            r.variables
        );
        if std::env::var("TRAJ_DEBUG").is_ok() {
            for (i, (rows, it, t)) in r.solve_log.iter().enumerate() {
                eprintln!(
                    "  solve {}: {rows} rows, {it} iterations, {:.2} ms",
                    i + 1,
                    t * 1e3
                );
            }
        }
    }
}
