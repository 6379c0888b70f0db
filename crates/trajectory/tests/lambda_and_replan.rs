//! Eq. 8's λ pulls the trajectory toward the JPS path; re-solving from a mid-course state.

mod common;
use helinav_trajectory::reference::Polyline;
use helinav_trajectory::{
    CorridorMode, OccupancyGrid, State, TrajectoryPlanner, TrajectorySettings,
};

fn mean_distance(plan: &helinav_trajectory::PlannedTrajectory, path: &Polyline) -> f64 {
    let s = plan.samples(0.1);
    s.iter().map(|r| path.distance([r[1], r[2]])).sum::<f64>() / s.len() as f64
}

#[test]
fn large_lambda_pulls_toward_the_jps_path() {
    // An L around a block: 100 × 100 cells of 10 µm, the block in the inner corner.
    let mut g = OccupancyGrid::new(100, 100, 10.0).unwrap();
    for r in 0..80 {
        for c in 0..70 {
            g.set_blocked(c, r, true);
        }
    }
    let path = [[100.0, 100.0], [800.0, 100.0], [800.0, 900.0]];
    let poly = Polyline::new(&path);
    for mode in [CorridorMode::Maximal, CorridorMode::Paper] {
        let mut prev = f64::INFINITY;
        let mut first = 0.0;
        let mut big = Vec::new();
        for (i, lambda) in [0.0, 1e-7, 1e-6, 1e-5, 1e-4, 1e-2, 1.0]
            .into_iter()
            .enumerate()
        {
            let s = TrajectorySettings {
                lambda,
                corridor: mode,
                ..Default::default()
            };
            let planner = TrajectoryPlanner::new(&g, &[], s.clone()).unwrap();
            let plan = planner.plan_path(&path).unwrap();
            common::check_plan_grid(&plan, &g, s.required_clearance_um());
            let d = mean_distance(&plan, &poly);
            eprintln!(
                "{mode:?} λ = {lambda:e}: mean distance to the JPS path {d:.3} µm, {} segments, \
                 {} solves, {} rows, time scale {}",
                plan.boxes.len(),
                plan.report.solves,
                plan.report.constraints,
                plan.report.time_scale
            );
            if i == 0 {
                first = d;
            }
            if lambda <= 1e-4 {
                // Up to where the limits start to bind, more λ means closer.
                assert!(
                    d <= prev + 1e-6,
                    "{mode:?}: λ = {lambda} moved away ({d} > {prev})"
                );
                prev = d;
            } else {
                // Beyond, f_d's instantaneous turns cannot be tracked within the acceleration
                // limit; the trajectory stays close but lags in time.
                big.push(d);
            }
        }
        assert!(
            prev < 0.5 * first,
            "{mode:?}: λ = 1e-4 only reached {prev} from {first}"
        );
        assert!(
            big.iter().all(|&d| d < 0.5 * first),
            "{mode:?}: {big:?} vs {first}"
        );
    }
}

#[test]
fn replans_from_a_moving_state() {
    let mut g = OccupancyGrid::new(80, 60, 10.0).unwrap();
    for r in 15..60 {
        g.set_blocked(40, r, true);
    }
    let s = TrajectorySettings::default();
    let planner = TrajectoryPlanner::new(&g, &[], s.clone()).unwrap();
    let path = [[100.0, 100.0], [400.0, 520.0], [700.0, 100.0]];
    let plan = planner.plan_path(&path).unwrap();
    common::check_plan_grid(&plan, &g, s.required_clearance_um());
    let t_mid = plan.duration() * 0.35;
    let mid = plan.eval(t_mid);
    assert!(mid.speed() > 1.0, "robot should be moving at t = {t_mid}");
    let rest_path = [mid.p, [400.0, 520.0], [700.0, 100.0]];
    let re = planner.plan_path_from(mid, &rest_path).unwrap();
    common::check_plan_grid(&re, &g, s.required_clearance_um());
    let st: State = re.eval(0.0);
    for (a, b) in [(st.p, mid.p), (st.v, mid.v), (st.a, mid.a)] {
        assert!(
            (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6,
            "{a:?} vs {b:?}"
        );
    }
    let end = re.eval(re.duration());
    assert!((end.p[0] - 700.0).abs() < 1e-6 && (end.p[1] - 100.0).abs() < 1e-6);
}
