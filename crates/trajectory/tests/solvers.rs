//! The banded interior-point solver (the default) against Clarabel on whole plans: on the
//! same constraint points (the fixed grid, so both solve the very same QPs) the trajectories
//! agree to a small fraction of a micrometre, and with lazy constraints (where the rounds may
//! choose different points) both plans verify and their durations agree.

mod common;
use helinav_planning::benchmark_data::movingai_dir_or_skip;
use helinav_planning::{inflate, read_movingai_map, read_movingai_scen};
use helinav_trajectory::{QpSolver, State, TrajectoryPlanner, TrajectorySettings};

#[test]
fn banded_and_clarabel_plans_agree() {
    let Some(data) = movingai_dir_or_skip("trajectory test banded_and_clarabel_plans_agree") else {
        return;
    };
    let grid = read_movingai_map(data.join("maze512-32-0.map"), 10.0).unwrap();
    let scen = read_movingai_scen(data.join("maze512-32-0.map.scen")).unwrap();
    let base = TrajectorySettings::default();
    let inflated = inflate(&grid, base.inflation_radius_um);
    let required = base.required_clearance_um();
    let planner = |solver: QpSolver, lazy: bool| {
        let s = TrajectorySettings {
            qp_solver: solver,
            lazy_constraints: lazy,
            ..base.clone()
        };
        TrajectoryPlanner::new(&grid, &[], s).unwrap()
    };
    let mut compared = 0;
    let mut worst = 0.0f64;
    for sc in scen.iter().rev().step_by(97).take(6) {
        let (a, b) = (sc.start, sc.goal);
        if inflated.is_blocked(a.0, a.1) || inflated.is_blocked(b.0, b.1) {
            continue;
        }
        let (a, b) = (
            inflated.cell_center_world(a.0, a.1),
            inflated.cell_center_world(b.0, b.1),
        );
        for lazy in [false, true] {
            let pb = planner(QpSolver::Banded, lazy).plan_on(&inflated, State::rest(a), b);
            let pc = planner(QpSolver::Clarabel, lazy).plan_on(&inflated, State::rest(a), b);
            let (Ok(pb), Ok(pc)) = (pb, pc) else {
                panic!("scenario {}: one solver failed (lazy {lazy})", sc.index);
            };
            common::check_plan_grid(&pb, &grid, required);
            common::check_plan_grid(&pc, &grid, required);
            let (tb, tc) = (pb.duration(), pc.duration());
            assert!(
                (tb - tc).abs() <= 1e-9 * tc,
                "scenario {} (lazy {lazy}): durations {tb} vs {tc}",
                sc.index
            );
            if !lazy && pb.report.time_retries == 0 && pc.report.time_retries == 0 {
                // The same QP: the same trajectory, sample by sample.
                let n = 400;
                for i in 0..=n {
                    let t = tb * i as f64 / n as f64;
                    let (x, y) = (pb.eval(t).p, pc.eval(t).p);
                    let d = (x[0] - y[0]).hypot(x[1] - y[1]);
                    worst = worst.max(d);
                    // Both stop at a relative gap of 1e-10; the objective is flat along the
                    // cruise, where that leaves a few hundredths of a µm (seen: 0.044 µm).
                    assert!(
                        d < 0.1,
                        "scenario {} t = {t:.1} s: {d:.4} µm apart",
                        sc.index
                    );
                }
                compared += 1;
            }
        }
    }
    assert!(compared >= 3, "only {compared} scenarios compared");
    eprintln!("largest distance between the two solvers' trajectories: {worst:.2e} µm");
}
