//! The QP against closed-form minimum-jerk solutions.

use helinav_trajectory::qp::{self, BOX, QpInput};
use helinav_trajectory::{Limits, SafeBox, State};

fn min_jerk(tau: f64) -> f64 {
    10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5)
}

fn solve_line(degree: usize, durations: &[f64], dist: [f64; 2]) -> helinav_trajectory::Trajectory {
    let m = durations.len();
    let big = SafeBox {
        x_min: -1e4,
        y_min: -1e4,
        x_max: 1e4,
        y_max: 1e4,
    };
    let boxes = vec![big; m];
    let moments = vec![[vec![0.0; degree + 1], vec![0.0; degree + 1]]; m];
    let points: Vec<Vec<(f64, u8)>> = (0..m).map(|_| vec![(0.5, BOX)]).collect();
    let inp = QpInput {
        degree,
        boxes: &boxes,
        durations,
        start: State::rest([10.0, -20.0]),
        goal: State::rest([10.0 + dist[0], -20.0 + dist[1]]),
        lambda: 0.0,
        moments: &moments,
        origin: [10.0, -20.0],
        scale: dist[0].hypot(dist[1]),
        limits: Limits {
            speed_um_s: 1e6,
            accel_um_s2: 1e6,
        },
        polygon_sides: 16,
        points: &points,
        hull_boxes: &[],
        box_margin_um: 1e-4,
        limit_margin_rel: 1e-4,
        tol_gap: 1e-8,
        iterative_refinement: true,
        solver: helinav_trajectory::QpSolver::Banded,
        warm: None,
    };
    qp::solve(&inp).unwrap().trajectory
}

#[test]
fn single_segment_is_the_minimum_jerk_quintic() {
    for degree in [6, 7, 9] {
        let t = solve_line(degree, &[12.0], [300.0, 120.0]);
        for i in 0..=200 {
            let tau = i as f64 / 200.0;
            let s = t.eval(12.0 * tau);
            let want = min_jerk(tau);
            assert!(
                ((s.p[0] - 10.0) / 300.0 - want).abs() < 1e-6,
                "deg {degree} τ {tau}"
            );
            assert!(((s.p[1] + 20.0) / 120.0 - want).abs() < 1e-6);
        }
    }
}

#[test]
fn several_segments_on_a_line_still_give_the_quintic() {
    let durs = [3.0, 1.5, 4.0, 2.5];
    let total: f64 = durs.iter().sum();
    for degree in [5, 7] {
        let t = solve_line(degree, &durs, [-250.0, 40.0]);
        for i in 0..=300 {
            let tau = i as f64 / 300.0;
            let s = t.eval(total * tau);
            let want = min_jerk(tau);
            assert!(
                ((s.p[0] - 10.0) / -250.0 - want).abs() < 1e-6,
                "deg {degree} τ {tau}"
            );
            assert!(((s.p[1] + 20.0) / 40.0 - want).abs() < 1e-6);
        }
    }
}
