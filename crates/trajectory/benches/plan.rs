//! JPS + corridors + QP (+ verification) on a 512 × 512 Moving AI map, for a path of 20–60
//! segments. Prints the segment count, the time breakdown (solver share) and every solve's rows,
//! iterations and time once, then lets criterion time the whole plan — with the default banded
//! interior-point solver and, as the peer in the same run, with Clarabel (`qp_solver =
//! Clarabel`, everything else equal).
//!
//! Knobs (environment): `TRAJ_BENCH_MAP`, `TRAJ_BENCH_CELL_UM`; `TRAJ_BENCH_LAZY=0` for the
//! previous constraint strategy (fixed grid of points, gap 1e-8, 0.1 nm margins) to A/B in the
//! same session; `TRAJ_BENCH_POINTS`, `TRAJ_BENCH_BRACKET=0`, `TRAJ_BENCH_HULL=1`.

use criterion::{Criterion, criterion_group, criterion_main};
use helinav_planning::benchmark_data::movingai_dir_or_skip;
use helinav_planning::{inflate, read_movingai_map, read_movingai_scen};
use helinav_trajectory::{
    QpSolver, State, TrajectoryPlanner, TrajectorySettings, global_path_with,
};
use std::hint::black_box;
use std::time::Instant;

fn bench(c: &mut Criterion) {
    let map = std::env::var("TRAJ_BENCH_MAP").unwrap_or_else(|_| "maze512-32-0".into());
    let cell: f64 = std::env::var("TRAJ_BENCH_CELL_UM")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10.0);
    let Some(data) = movingai_dir_or_skip("the trajectory bench") else {
        return;
    };
    let grid = read_movingai_map(data.join(format!("{map}.map")), cell).unwrap();
    let scen = read_movingai_scen(data.join(format!("{map}.map.scen"))).unwrap();
    let mut settings = TrajectorySettings::default();
    if let Some(k) = std::env::var("TRAJ_BENCH_POINTS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        settings.constraint_points = k;
    }
    if std::env::var("TRAJ_BENCH_BRACKET").as_deref() == Ok("0") {
        settings.refine_bracket = false;
    }
    if std::env::var("TRAJ_BENCH_LAZY").as_deref() == Ok("0") {
        // The previous pipeline: a fixed grid of constraint points refined by verification,
        // Clarabel's default gap 1e-8, 0.1 nm / 1e-4 margins.
        settings.lazy_constraints = false;
        settings.qp_tol_gap = 1e-8;
        settings.qp_box_margin_um = 1e-4;
        settings.qp_limit_margin_rel = 1e-4;
    }
    if std::env::var("TRAJ_BENCH_HULL").as_deref() == Ok("1") {
        settings.hull_boxes = true;
    }
    let t_inf = Instant::now();
    let inflated = inflate(&grid, settings.inflation_radius_um);
    let inflate_ms = t_inf.elapsed().as_secs_f64() * 1e3;
    let t_idx = Instant::now();
    let planner = TrajectoryPlanner::new(&grid, &[], settings.clone()).unwrap();
    let index_ms = t_idx.elapsed().as_secs_f64() * 1e3;
    let peer = TrajectoryPlanner::new(
        &grid,
        &[],
        TrajectorySettings {
            qp_solver: QpSolver::Clarabel,
            ..settings
        },
    )
    .unwrap();
    // The first scenario (longest first) whose plan has 20–60 segments.
    let mut chosen = None;
    for sc in scen.iter().rev() {
        let (s, g) = (sc.start, sc.goal);
        if inflated.is_blocked(s.0, s.1) || inflated.is_blocked(g.0, g.1) {
            continue;
        }
        let (a, b) = (
            inflated.cell_center_world(s.0, s.1),
            inflated.cell_center_world(g.0, g.1),
        );
        if let Ok(p) = planner.plan_on(&inflated, State::rest(a), b)
            && (20..=60).contains(&p.boxes.len())
        {
            chosen = Some((sc.index, a, b, p));
            break;
        }
    }
    let (index, a, b, plan) = chosen.expect("no scenario with 20–60 segments");
    eprintln!(
        "{map} @ {cell} µm/cell, scenario {index}: {} segments, {:.0} µm path; per map: \
         inflation {inflate_ms:.1} ms, obstacle index {index_ms:.1} ms",
        plan.boxes.len(),
        plan.waypoints_um
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum::<f64>(),
    );
    let mut ctx = helinav_planning::SearchContext::new();
    global_path_with(&mut ctx, &inflated, a, b).unwrap();
    for (name, pl) in [("banded", &planner), ("clarabel", &peer)] {
        // One instrumented run for the breakdown.
        let t0 = Instant::now();
        let path = global_path_with(&mut ctx, &inflated, a, b).unwrap();
        let jps_ms = t0.elapsed().as_secs_f64() * 1e3;
        let t1 = Instant::now();
        let p = pl.plan_path(&path).unwrap();
        let rest_ms = t1.elapsed().as_secs_f64() * 1e3;
        let r = &p.report;
        let total = jps_ms + rest_ms;
        eprintln!(
            "[{name}] {:.1} s trajectory; {} QP variables, {} rows, {} solves, {} refinements, \
             {} time retries, {} lazy fallbacks",
            p.duration(),
            r.variables,
            r.constraints,
            r.solves,
            r.refinements,
            r.time_retries,
            r.lazy_fallbacks
        );
        eprintln!(
            "[{name}] one plan: {total:.2} ms = JPS {jps_ms:.2} + corridors {:.2} + QP assembly {:.2} + solver {:.2} ({:.0} % of the plan) + verification {:.2} ms",
            r.corridor_s * 1e3,
            r.assembly_s * 1e3,
            r.solver_s * 1e3,
            100.0 * r.solver_s * 1e3 / total,
            r.verify_s * 1e3
        );
        for (i, (rows, it, t)) in r.solve_log.iter().enumerate() {
            eprintln!(
                "[{name}]   solve {}: {rows} rows, {it} iterations, {:.2} ms",
                i + 1,
                t * 1e3
            );
        }
    }
    for (name, pl) in [("banded", &planner), ("clarabel", &peer)] {
        c.bench_function(
            &format!("plan_{map}_{}seg_{name}", plan.boxes.len()),
            |bch| {
                bch.iter(|| {
                    black_box(
                        pl.plan_on(&inflated, State::rest(black_box(a)), black_box(b))
                            .unwrap(),
                    )
                })
            },
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
