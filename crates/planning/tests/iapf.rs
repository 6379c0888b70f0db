//! IAPF / APF local replanning (eqs. 9–14): forces against closed forms and finite differences,
//! the symmetric local minimum (APF stuck, IAPF through), the freer side, a crossing moving
//! obstacle, the obstacle-free closed form, the give-up rule, bad input.

use helinav_core::Shape;
use helinav_planning::iapf::forces::{
    attraction, attraction_potential, is_ahead, repulsion, repulsion_potential,
};
use helinav_planning::iapf::stuck::{StuckEvent, force_balance, no_progress, reversals};
use helinav_planning::iapf::{
    IapfParams, LocalOutcome, LocalPlan, LocalPlanner, LocalPlannerKind, MovingObstacle, Nearest,
    Side, StuckDetector, StuckReason, rollout,
};
use helinav_planning::{DistanceField, rasterize_shapes};
use proptest::prelude::*;

/// The robot's inflation radius used by the scenes: the query measures to the true shapes.
const INFL: f64 = 45.0;

fn params(kind: LocalPlannerKind) -> IapfParams {
    IapfParams {
        kind,
        clearance_offset_um: INFL,
        ..IapfParams::default()
    }
}

/// The scene's query: each shape's nearest point (circles and axis-aligned rectangles, closed
/// form), one answer per shape (eq. 11 sums them).
fn nearest(shapes: &[Shape], q: [f64; 2]) -> Vec<Nearest> {
    let mut all = Vec::with_capacity(shapes.len());
    for s in shapes {
        let n = match s {
            Shape::Circle { center, radius } => {
                let e = [q[0] - center[0], q[1] - center[1]];
                let l = e[0].hypot(e[1]);
                Nearest {
                    distance_um: l - radius,
                    away: [e[0] / l, e[1] / l],
                }
            }
            Shape::Rect { min, max } => {
                let p = [q[0].clamp(min[0], max[0]), q[1].clamp(min[1], max[1])];
                let e = [q[0] - p[0], q[1] - p[1]];
                let l = e[0].hypot(e[1]);
                if l > 0.0 {
                    Nearest {
                        distance_um: l,
                        away: [e[0] / l, e[1] / l],
                    }
                } else {
                    // Inside: the nearest face.
                    let faces = [
                        (q[0] - min[0], [-1.0, 0.0]),
                        (max[0] - q[0], [1.0, 0.0]),
                        (q[1] - min[1], [0.0, -1.0]),
                        (max[1] - q[1], [0.0, 1.0]),
                    ];
                    let (d, a) = faces
                        .into_iter()
                        .min_by(|x, y| x.0.total_cmp(&y.0))
                        .unwrap();
                    Nearest {
                        distance_um: -d,
                        away: a,
                    }
                }
            }
            Shape::Polygon { .. } => unimplemented!("scenes use circles and rects"),
        };
        all.push(n);
    }
    all
}

/// Brute force: distance from `q` to the shapes' boundaries sampled every `H` µm, minus `H`/2
/// (a lower bound on the true distance), and −1 inside any shape.
const H: f64 = 0.5;
fn brute_clearance(shapes: &[Shape], q: [f64; 2]) -> f64 {
    let mut best = f64::INFINITY;
    for s in shapes {
        if s.contains(q) {
            return -1.0;
        }
        let mut visit = |p: [f64; 2]| best = best.min((q[0] - p[0]).hypot(q[1] - p[1]));
        match s {
            Shape::Circle { center, radius } => {
                let n = (2.0 * std::f64::consts::PI * radius / H).ceil() as usize;
                for i in 0..n {
                    let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                    visit([center[0] + radius * a.cos(), center[1] + radius * a.sin()]);
                }
            }
            Shape::Rect { min, max } => {
                let (w, h) = (max[0] - min[0], max[1] - min[1]);
                let (nx, ny) = ((w / H).ceil() as usize, (h / H).ceil() as usize);
                for i in 0..=nx {
                    let x = min[0] + w * i as f64 / nx as f64;
                    visit([x, min[1]]);
                    visit([x, max[1]]);
                }
                for j in 0..=ny {
                    let y = min[1] + h * j as f64 / ny as f64;
                    visit([min[0], y]);
                    visit([max[0], y]);
                }
            }
            Shape::Polygon { .. } => unimplemented!(),
        }
    }
    best - H / 2.0
}

fn run(
    kind: LocalPlannerKind,
    shapes: &[Shape],
    q0: [f64; 2],
    q_t: [f64; 2],
    horizon_s: f64,
) -> LocalPlan {
    let query = |q: [f64; 2]| nearest(shapes, q);
    rollout(
        &params(kind),
        kind,
        q0,
        [0.0, 0.0],
        0.0,
        q_t,
        &query,
        &[],
        horizon_s,
    )
    .unwrap()
}

/// Asserts every path point keeps the robot's inflation radius from every shape (brute force).
fn assert_clear(shapes: &[Shape], plan: &LocalPlan) {
    for (q, t) in &plan.path {
        let c = brute_clearance(shapes, *q);
        assert!(
            c >= INFL,
            "path point {q:?} at t = {t} s has clearance {c} µm < {INFL} µm"
        );
    }
}

fn wall() -> Shape {
    Shape::Rect {
        min: [480.0, -300.0],
        max: [520.0, 300.0],
    }
}

fn circle(c: [f64; 2], r: f64) -> Shape {
    Shape::Circle {
        center: c,
        radius: r,
    }
}

fn last(plan: &LocalPlan) -> [f64; 2] {
    plan.path.last().unwrap().0
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

// ---------------------------------------------------------------- forces

#[test]
fn attraction_is_minus_k_times_offset_inside_saturation_and_capped_beyond() {
    let (k, sat) = (3.0, 50.0);
    let q_t = [10.0, -20.0];
    for q in [[10.0, -20.0], [40.0, 0.0], [-20.0, -50.0], [10.0, 29.0]] {
        let f = attraction(q, q_t, k, sat);
        assert_eq!(f, [-k * (q[0] - q_t[0]), -k * (q[1] - q_t[1])], "q = {q:?}");
    }
    // Beyond: magnitude k·sat, direction toward the target.
    for q in [[300.0, 400.0], [-1000.0, 5.0]] {
        let f = attraction(q, q_t, k, sat);
        let d = dist(q, q_t);
        assert!((f[0].hypot(f[1]) - k * sat).abs() < 1e-9);
        let expect = [(q_t[0] - q[0]) / d * k * sat, (q_t[1] - q[1]) / d * k * sat];
        assert!((f[0] - expect[0]).abs() < 1e-9 && (f[1] - expect[1]).abs() < 1e-9);
    }
}

#[test]
fn repulsion_matches_eq_11_inside_the_range_and_vanishes_beyond() {
    let (k, lambda) = (2.0e6, 80.0);
    let away = [0.6, -0.8];
    for rho in [1.0, 7.5, 20.0, 55.0, 79.9] {
        let f = repulsion(rho, away, k, lambda);
        let m = k * (1.0 / rho - 1.0 / lambda) / (rho * rho);
        assert!((f[0] - 0.6 * m).abs() <= 1e-12 * m && (f[1] + 0.8 * m).abs() <= 1e-12 * m);
        assert!(m > 0.0);
    }
    for rho in [80.0, 80.1, 500.0] {
        assert_eq!(repulsion(rho, away, k, lambda), [0.0, 0.0]);
        assert_eq!(repulsion_potential(rho, k, lambda), 0.0);
    }
}

/// U = U_a + U_r(ρ(q)) for a circle ahead of the robot: F_a + F_r = −∇U by central differences,
/// inside and beyond the attraction's saturation.
#[test]
fn forces_are_the_negative_gradient_of_the_potential() {
    let p = IapfParams::default();
    let (c, r) = ([300.0, 40.0], 100.0);
    let q_t = [600.0, 0.0];
    let rho = |q: [f64; 2]| dist(q, c) - r;
    let u = |q: [f64; 2]| {
        attraction_potential(q, q_t, p.k_att, p.attract_saturation_um)
            + repulsion_potential(rho(q), p.k_rep, p.influence_um)
    };
    let h = 1e-4;
    let mut checked = 0;
    for q in [
        [170.0, 10.0],
        [185.0, 60.0],
        [150.0, -30.0],
        [590.0, 5.0],
        [585.0, -8.0],
    ] {
        let away = [(q[0] - c[0]) / dist(q, c), (q[1] - c[1]) / dist(q, c)];
        let fa = attraction(q, q_t, p.k_att, p.attract_saturation_um);
        let fr = repulsion(rho(q), away, p.k_rep, p.influence_um);
        let f = [fa[0] + fr[0], fa[1] + fr[1]];
        let g = [
            -(u([q[0] + h, q[1]]) - u([q[0] - h, q[1]])) / (2.0 * h),
            -(u([q[0], q[1] + h]) - u([q[0], q[1] - h])) / (2.0 * h),
        ];
        let scale = f[0].hypot(f[1]).max(1.0);
        assert!(
            (f[0] - g[0]).hypot(f[1] - g[1]) < 1e-5 * scale,
            "q = {q:?}: F = {f:?}, −∇U = {g:?}"
        );
        if rho(q) < p.influence_um {
            checked += 1;
        }
    }
    assert!(checked >= 3, "the repulsion must be active at most points");
}

#[test]
fn the_angle_condition_keeps_obstacles_behind_from_pushing() {
    // The obstacle at −x of the robot (away = +x), target at +x.
    let q = [0.0, 0.0];
    assert!(!is_ahead([1.0, 0.0], q, [100.0, 0.0], [5.0, 0.0]));
    // Ahead of the target direction, or of the motion only: active.
    assert!(is_ahead([1.0, 0.0], q, [-100.0, 0.0], [5.0, 0.0]));
    assert!(is_ahead([1.0, 0.0], q, [100.0, 0.0], [-5.0, 0.0]));

    // Through the rollout: a circle 20 µm behind the robot (clearance to the inflated
    // surface), moving and heading away: no repulsion; the same circle ahead: eq. 11.
    let p = params(LocalPlannerKind::Iapf);
    let shapes = [circle([-(20.0 + INFL + 100.0), 0.0], 100.0)];
    let query = |x: [f64; 2]| nearest(&shapes, x);
    let behind = rollout(
        &p,
        p.kind,
        q,
        [10.0, 0.0],
        0.0,
        [500.0, 0.0],
        &query,
        &[],
        1.0,
    )
    .unwrap();
    assert_eq!(behind.forces.repulsion, [0.0, 0.0]);
    let ahead = rollout(
        &p,
        p.kind,
        q,
        [-10.0, 0.0],
        0.0,
        [-500.0, 0.0],
        &query,
        &[],
        1.0,
    )
    .unwrap();
    let m = p.k_rep * (1.0 / 20.0 - 1.0 / p.influence_um) / 400.0;
    assert!((ahead.forces.repulsion[0] - m).abs() < 1e-9 * m);
    assert!(ahead.forces.repulsion[1].abs() < 1e-9 * m);
}

// ---------------------------------------------------------------- stuck detection

#[test]
fn reversal_count_matches_a_constructed_zigzag() {
    // Back and forth along x, k legs of 5 steps each: k − 1 reversals.
    for k in 1..6 {
        let mut pts = vec![[0.0, 0.0]];
        for leg in 0..k {
            let dir = if leg % 2 == 0 { 1.0 } else { -1.0 };
            for _ in 0..5 {
                let l = *pts.last().unwrap();
                pts.push([l[0] + dir, l[1] + 0.01]);
            }
        }
        assert_eq!(reversals(pts.iter().copied(), 0.1), k - 1, "k = {k}");
    }
    // A right-angle turn is not a reversal; sub-threshold jitter is ignored.
    assert_eq!(reversals([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.1), 0);
    assert_eq!(
        reversals([[0.0, 0.0], [1.0, 0.0], [0.99, 0.0], [2.0, 0.0]], 0.1),
        0
    );
}

#[test]
fn progress_and_balance_tests_match_their_definitions() {
    // 2 s window, v_max 20, fraction 0.2: stuck below 8 µm of progress.
    assert!(no_progress((0.0, 500.0), (2.0, 492.5), 2.0, 20.0, 0.2));
    assert!(!no_progress((0.0, 500.0), (2.0, 491.5), 2.0, 20.0, 0.2));
    // Not before the window is full.
    assert!(!no_progress((0.0, 500.0), (1.9, 500.0), 2.0, 20.0, 0.2));
    assert!(force_balance([200.0, 0.0], [-195.0, 3.0], 0.05));
    assert!(!force_balance([200.0, 0.0], [-185.0, 0.0], 0.05));
    assert!(!force_balance([200.0, 0.0], [0.0, 0.0], 0.05));
}

#[test]
fn a_parked_robot_is_found_stuck_when_the_window_fills() {
    let p = IapfParams::default();
    let mut det = StuckDetector::new();
    let mut fired = None;
    for i in 0..200 {
        let t = i as f64 * p.step_s;
        // No repulsion: only the no-progress test can fire.
        let ev = det.observe(&p, t, [0.0, 0.0], 300.0, 0.0, [200.0, 0.0], [0.0, 0.0]);
        if let StuckEvent::Triggered(r) = ev {
            fired = Some((t, r));
            break;
        }
    }
    let (t, r) = fired.expect("never fired");
    assert_eq!(r, StuckReason::NoProgress);
    assert!((t - p.stuck_window_s).abs() <= p.step_s, "fired at {t} s");
    // Engaging holds the side; escaping needs the margin.
    assert!(det.engage(&p, Side::Right, t, 300.0));
    let ev = det.observe(
        &p,
        t + 0.1,
        [0.0, 5.0],
        300.0 - p.escape_margin_um + 0.5,
        20.0,
        [200.0, 0.0],
        [0.0, 0.0],
    );
    assert_eq!(ev, StuckEvent::None);
    assert_eq!(det.engaged_side(), Some(Side::Right));
    let ev = det.observe(
        &p,
        t + 0.2,
        [0.0, 9.0],
        300.0 - p.escape_margin_um - 0.5,
        20.0,
        [200.0, 0.0],
        [0.0, 0.0],
    );
    assert_eq!(ev, StuckEvent::Escaped);
    assert_eq!(det.engaged_side(), None);
}

// ---------------------------------------------------------------- free space

#[test]
fn obstacle_free_path_is_straight_at_cruise_speed() {
    let p = IapfParams::default();
    let (q0, q_t) = ([100.0, 200.0], [700.0, 650.0]);
    let d = dist(q0, q_t);
    let dir = [(q_t[0] - q0[0]) / d, (q_t[1] - q0[1]) / d];
    let v0 = [dir[0] * p.speed_um_s, dir[1] * p.speed_um_s];
    let none = |_: [f64; 2]| Vec::new();
    let plan = rollout(&p, p.kind, q0, v0, 5.0, q_t, &none, &[], 100.0).unwrap();
    assert_eq!(plan.outcome, LocalOutcome::Reached);
    let (end, t_end) = *plan.path.last().unwrap();
    // Closed form: the path runs at v_max until within the tolerance.
    let expect = (d - p.target_tolerance_um) / p.speed_um_s;
    assert!(
        (t_end - 5.0 - expect).abs() <= p.step_s + 1e-9,
        "took {} s, closed form {expect} s",
        t_end - 5.0
    );
    assert!(dist(end, q_t) <= p.target_tolerance_um);
    for w in plan.path.windows(2) {
        let (a, b) = (w[0].0, w[1].0);
        let step = dist(a, b);
        assert!(
            (step - p.speed_um_s * p.step_s).abs() < 1e-9,
            "step {step} µm"
        );
        // On the line q0 → q_t.
        let cross = (b[0] - q0[0]) * dir[1] - (b[1] - q0[1]) * dir[0];
        assert!(cross.abs() < 1e-9);
    }
}

// ---------------------------------------------------------------- local minimum

#[test]
fn apf_is_stuck_in_the_symmetric_minimum_and_iapf_gets_through() {
    for (name, shapes) in [
        ("wall", vec![wall()]),
        ("circle", vec![circle([500.0, 0.0], 120.0)]),
    ] {
        let (q0, q_t) = ([0.0, 0.0], [1000.0, 0.0]);
        let apf = run(LocalPlannerKind::Apf, &shapes, q0, q_t, 300.0);
        assert!(
            matches!(
                apf.outcome,
                LocalOutcome::Stuck { .. } | LocalOutcome::Oscillating { .. }
            ),
            "{name}: APF ended {:?}",
            apf.outcome
        );
        assert!(dist(last(&apf), q_t) > 400.0, "{name}: APF passed");
        assert_clear(&shapes, &apf);

        let iapf = run(LocalPlannerKind::Iapf, &shapes, q0, q_t, 300.0);
        assert_eq!(iapf.outcome, LocalOutcome::Reached, "{name}");
        assert!(dist(last(&iapf), q_t) <= 10.0);
        assert_clear(&shapes, &iapf);
        eprintln!(
            "{name}: APF {:?} after {:.1} s; IAPF reached in {:.1} s",
            apf.outcome,
            apf.path.last().unwrap().1,
            iapf.path.last().unwrap().1
        );
    }
}

#[test]
fn iapf_escapes_around_the_freer_side() {
    let (q0, q_t) = ([0.0, 0.0], [1000.0, 0.0]);
    for (extra_y, expect_below) in [(230.0, true), (-230.0, false)] {
        let shapes = vec![wall(), circle([400.0, extra_y], 60.0)];
        let plan = run(LocalPlannerKind::Iapf, &shapes, q0, q_t, 300.0);
        assert_eq!(
            plan.outcome,
            LocalOutcome::Reached,
            "extra at y = {extra_y}"
        );
        assert_clear(&shapes, &plan);
        let ymin = plan
            .path
            .iter()
            .map(|p| p.0[1])
            .fold(f64::INFINITY, f64::min);
        let ymax = plan
            .path
            .iter()
            .map(|p| p.0[1])
            .fold(f64::NEG_INFINITY, f64::max);
        if expect_below {
            assert!(ymin < -300.0 && ymax < 20.0, "y in [{ymin}, {ymax}]");
        } else {
            assert!(ymax > 300.0 && ymin > -20.0, "y in [{ymin}, {ymax}]");
        }
    }
}

/// The caller's contract as the supervisor will meet it: the static query backed by the map's
/// distance field (4 µm cells, the away vector by central differences, distances to the true
/// obstacles' cells). IAPF gets past the wall, keeping the inflation radius from the true
/// shapes up to one cell; APF does not get past.
#[test]
fn iapf_through_a_distance_field_query() {
    let shapes = [
        Shape::Rect {
            min: [880.0, 360.0],
            max: [920.0, 960.0],
        },
        circle([1300.0, 400.0], 100.0),
    ];
    let grid = rasterize_shapes(1761.0, 1321.0, 4.0, &shapes).unwrap();
    let field = DistanceField::compute(&grid);
    let h = field.cell_um;
    let field_nearest = |q: [f64; 2]| -> Option<Nearest> {
        let d = field.distance_at_world_um(q)?;
        let gx = field.distance_at_world_um([q[0] + h, q[1]])?
            - field.distance_at_world_um([q[0] - h, q[1]])?;
        let gy = field.distance_at_world_um([q[0], q[1] + h])?
            - field.distance_at_world_um([q[0], q[1] - h])?;
        let n = gx.hypot(gy);
        Some(Nearest {
            distance_um: d,
            away: if n > 0.0 {
                [gx / n, gy / n]
            } else {
                [0.0, 0.0]
            },
        })
    };
    let query = |q: [f64; 2]| field_nearest(q).into_iter().collect::<Vec<_>>();
    let (q0, q_t) = ([600.0, 660.0], [1400.0, 660.0]);
    for kind in LocalPlannerKind::ALL {
        let p = params(kind);
        let plan = rollout(&p, kind, q0, [0.0; 2], 0.0, q_t, &query, &[], 300.0).unwrap();
        for (q, t) in &plan.path {
            let c = brute_clearance(&shapes, *q);
            assert!(
                c >= INFL - h,
                "{kind}: clearance {c} µm at {q:?}, t = {t} s"
            );
        }
        match kind {
            LocalPlannerKind::Iapf => assert_eq!(plan.outcome, LocalOutcome::Reached),
            LocalPlannerKind::Apf => {
                assert_ne!(plan.outcome, LocalOutcome::Reached);
                assert!(last(&plan)[0] < 880.0);
            }
        }
    }
}

// ---------------------------------------------------------------- moving obstacle

#[test]
fn a_crossing_moving_obstacle_is_avoided_at_its_predicted_positions() {
    let p = params(LocalPlannerKind::Iapf);
    let (q0, q_t) = ([0.0, 0.0], [800.0, 0.0]);
    // It crosses the line x = 300 at t = 15 s, when a straight run at cruise speed is there.
    let ob = MovingObstacle {
        center_um: [300.0, -150.0],
        radius_um: 60.0,
        velocity_um_s: [0.0, 10.0],
    };
    let at = |t: f64| [ob.center_um[0], ob.center_um[1] + ob.velocity_um_s[1] * t];
    let reach = ob.radius_um + p.moving_inflation_um;
    // The straight run would hit it.
    let straight_min = (0..=400)
        .map(|i| {
            let t = i as f64 * 0.1;
            dist([(p.speed_um_s * t).min(800.0), 0.0], at(t))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        straight_min < reach,
        "the scene must block the straight path"
    );
    let none = |_: [f64; 2]| Vec::new();
    for kind in LocalPlannerKind::ALL {
        let plan = rollout(&p, kind, q0, [0.0, 0.0], 0.0, q_t, &none, &[ob], 200.0).unwrap();
        for (q, t) in &plan.path {
            let c = dist(*q, at(*t)) - reach;
            assert!(c > 0.0, "{kind}: clearance {c} µm at t = {t} s, q = {q:?}");
        }
        if kind == LocalPlannerKind::Iapf {
            assert_eq!(plan.outcome, LocalOutcome::Reached);
        }
    }
}

// ---------------------------------------------------------------- give-up rule

#[test]
fn an_enclosed_target_ends_stuck_after_the_attempts_never_oscillating_on() {
    // The target sits inside a closed box: no path.
    let shapes = vec![
        Shape::Rect {
            min: [700.0, -300.0],
            max: [1300.0, -260.0],
        },
        Shape::Rect {
            min: [700.0, 260.0],
            max: [1300.0, 300.0],
        },
        Shape::Rect {
            min: [700.0, -300.0],
            max: [740.0, 300.0],
        },
        Shape::Rect {
            min: [1260.0, -300.0],
            max: [1300.0, 300.0],
        },
    ];
    let p = IapfParams {
        attempt_timeout_s: 15.0,
        ..params(LocalPlannerKind::Iapf)
    };
    let query = |q: [f64; 2]| nearest(&shapes, q);
    let plan = rollout(
        &p,
        p.kind,
        [0.0, 0.0],
        [0.0, 0.0],
        0.0,
        [1000.0, 0.0],
        &query,
        &[],
        2000.0,
    )
    .unwrap();
    let t_end = plan.path.last().unwrap().1;
    assert!(
        matches!(
            plan.outcome,
            LocalOutcome::Stuck {
                reason: StuckReason::AttemptsExhausted,
                ..
            }
        ),
        "ended {:?} at {t_end} s",
        plan.outcome
    );
    // Bounded: at most (max_attempts + 1) timeouts plus the approaches.
    assert!(
        t_end < (p.max_attempts as f64 + 2.0) * (p.attempt_timeout_s + 60.0),
        "gave up only at {t_end} s"
    );
    assert_clear(&shapes, &plan);
}

// ---------------------------------------------------------------- per-frame planner

/// Closed loop with perfect tracking: each frame the robot moves to the plan's next point.
fn closed_loop(
    kind: LocalPlannerKind,
    shapes: &[Shape],
    q_t: [f64; 2],
    frames: usize,
) -> (Vec<LocalPlan>, Vec<[f64; 2]>) {
    let mut planner = LocalPlanner::new(params(kind)).unwrap();
    let query = |q: [f64; 2]| nearest(shapes, q);
    let (mut q, mut v) = ([0.0, 0.0], [0.0, 0.0]);
    let dt = planner.params().step_s;
    let (mut plans, mut poses) = (Vec::new(), vec![q]);
    for i in 0..frames {
        let plan = planner.plan(q, v, i as f64 * dt, q_t, &query, &[]).unwrap();
        let next = plan.path.get(1).map(|p| p.0);
        let done = next.is_none();
        plans.push(plan);
        if done {
            break;
        }
        let n = next.unwrap();
        v = [(n[0] - q[0]) / dt, (n[1] - q[1]) / dt];
        q = n;
        poses.push(q);
    }
    (plans, poses)
}

#[test]
fn per_frame_planner_holds_its_side_and_gets_through_where_apf_stops() {
    let shapes = vec![wall()];
    let q_t = [1000.0, 0.0];
    let (plans, poses) = closed_loop(LocalPlannerKind::Iapf, &shapes, q_t, 20_000);
    let end = *poses.last().unwrap();
    assert!(dist(end, q_t) <= 10.0, "IAPF stopped at {end:?}");
    assert_eq!(plans.last().unwrap().outcome, LocalOutcome::Reached);
    for q in &poses {
        assert!(brute_clearance(&shapes, *q) >= INFL);
    }
    // Engaged at some frames, and never switching side while engaged (no chatter).
    let sides: Vec<Option<Side>> = plans.iter().map(|p| p.side).collect();
    assert!(sides.iter().any(|s| s.is_some()), "never engaged");
    let switches = sides
        .windows(2)
        .filter(|w| matches!((w[0], w[1]), (Some(a), Some(b)) if a != b))
        .count();
    assert_eq!(switches, 0);

    let (plans, poses) = closed_loop(LocalPlannerKind::Apf, &shapes, q_t, 20_000);
    let end = *poses.last().unwrap();
    assert!(
        matches!(
            plans.last().unwrap().outcome,
            LocalOutcome::Stuck { .. } | LocalOutcome::Oscillating { .. }
        ),
        "APF ended {:?} at {end:?}",
        plans.last().unwrap().outcome
    );
    assert!(end[0] < 480.0 - INFL);
}

#[test]
fn reset_forgets_the_engaged_side() {
    let shapes = vec![wall()];
    let query = |q: [f64; 2]| nearest(&shapes, q);
    let mut planner = LocalPlanner::new(params(LocalPlannerKind::Iapf)).unwrap();
    // Park the robot in the minimum: the same pose frame after frame until it engages.
    let stuck_at = [480.0 - INFL - 20.0, 0.0];
    let dt = planner.params().step_s;
    let mut engaged = false;
    for i in 0..200 {
        let plan = planner
            .plan(
                stuck_at,
                [0.0, 0.0],
                i as f64 * dt,
                [1000.0, 0.0],
                &query,
                &[],
            )
            .unwrap();
        if plan.stuck_active {
            engaged = true;
            assert_ne!(plan.forces.rotation, [0.0, 0.0]);
            break;
        }
    }
    assert!(engaged);
    assert!(planner.detector().engaged_side().is_some());
    planner.reset();
    assert!(planner.detector().engaged_side().is_none());
    assert_eq!(planner.detector().attempts(), 0);
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_params_are_rejected_naming_the_key() {
    type Edit = fn(&mut IapfParams);
    let cases: Vec<(&str, Edit)> = vec![
        ("speed_um_s", |p| p.speed_um_s = 0.0),
        ("k_att", |p| p.k_att = f64::NAN),
        ("attract_saturation_um", |p| p.attract_saturation_um = -1.0),
        ("k_rep", |p| p.k_rep = f64::INFINITY),
        ("influence_um", |p| p.influence_um = 0.0),
        ("k_rot", |p| p.k_rot = -3.0),
        ("rotation_deg", |p| p.rotation_deg = 0.0),
        ("rotation_deg", |p| p.rotation_deg = 90.5),
        ("damping", |p| p.damping = 0.0),
        ("step_s", |p| p.step_s = f64::NAN),
        ("horizon_s", |p| p.horizon_s = -1.0),
        ("target_tolerance_um", |p| p.target_tolerance_um = 0.0),
        ("stuck_window_s", |p| p.stuck_window_s = 0.01),
        ("stuck_progress_fraction", |p| {
            p.stuck_progress_fraction = 1.5
        }),
        ("balance_fraction", |p| p.balance_fraction = 0.0),
        ("oscillation_reversals", |p| p.oscillation_reversals = 0),
        ("max_attempts", |p| p.max_attempts = 0),
        ("attempt_timeout_s", |p| p.attempt_timeout_s = 0.0),
        ("escape_margin_um", |p| p.escape_margin_um = f64::NAN),
        ("probe_range_um", |p| p.probe_range_um = 0.0),
        ("clearance_offset_um", |p| p.clearance_offset_um = -5.0),
        ("moving_inflation_um", |p| p.moving_inflation_um = f64::NAN),
    ];
    for (key, set) in cases {
        let mut p = IapfParams::default();
        set(&mut p);
        let err = LocalPlanner::new(p).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.starts_with(&format!("replanner.{key}:")),
            "{key}: {msg}"
        );
        let none = |_: [f64; 2]| Vec::new();
        assert!(
            rollout(
                &p,
                p.kind,
                [0.0; 2],
                [0.0; 2],
                0.0,
                [1.0, 0.0],
                &none,
                &[],
                1.0
            )
            .is_err()
        );
    }
    // The edge of the angle range is allowed.
    let p = IapfParams {
        rotation_deg: 90.0,
        ..IapfParams::default()
    };
    assert!(LocalPlanner::new(p).is_ok());
    assert!(LocalPlanner::new(IapfParams::default()).is_ok());
}

#[test]
fn bad_inputs_are_errors_naming_the_argument() {
    let none = |_: [f64; 2]| Vec::new();
    let mut lp = LocalPlanner::new(IapfParams::default()).unwrap();
    let e = lp
        .plan([f64::NAN, 0.0], [0.0; 2], 0.0, [1.0, 0.0], &none, &[])
        .unwrap_err();
    assert!(e.to_string().starts_with("q_um:"), "{e}");
    let e = lp
        .plan([0.0; 2], [0.0; 2], f64::INFINITY, [1.0, 0.0], &none, &[])
        .unwrap_err();
    assert!(e.to_string().starts_with("t_s:"), "{e}");
    let bad = MovingObstacle {
        center_um: [0.0; 2],
        radius_um: -1.0,
        velocity_um_s: [0.0; 2],
    };
    let e = lp
        .plan([0.0; 2], [0.0; 2], 0.0, [1.0, 0.0], &none, &[bad])
        .unwrap_err();
    assert!(e.to_string().starts_with("moving[0].radius_um:"), "{e}");
    let nan_query = |_: [f64; 2]| {
        vec![Nearest {
            distance_um: f64::NAN,
            away: [1.0, 0.0],
        }]
    };
    let e = lp
        .plan([0.0; 2], [0.0; 2], 0.0, [100.0, 0.0], &nan_query, &[])
        .unwrap_err();
    assert!(e.to_string().starts_with("static_query:"), "{e}");
    let p = IapfParams::default();
    let e = rollout(
        &p,
        p.kind,
        [0.0; 2],
        [0.0; 2],
        0.0,
        [1.0, 0.0],
        &none,
        &[],
        f64::NAN,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("horizon_s:"), "{e}");
    // A start inside an obstacle is a collision, not a panic.
    let inside = |_: [f64; 2]| {
        vec![Nearest {
            distance_um: -3.0,
            away: [1.0, 0.0],
        }]
    };
    let plan = rollout(
        &p,
        p.kind,
        [0.0; 2],
        [0.0; 2],
        0.0,
        [100.0, 0.0],
        &inside,
        &[],
        1.0,
    )
    .unwrap();
    assert_eq!(plan.outcome, LocalOutcome::Collision { at_um: [0.0, 0.0] });
    assert_eq!(plan.path.len(), 1);
}

#[test]
fn replanner_section_reads_from_toml_and_kinds_parse_by_name() {
    let p: IapfParams =
        toml::from_str("kind = \"apf\"\nk_rot = 150.0\nrotation_deg = 60.0\n").unwrap();
    assert_eq!(p.kind, LocalPlannerKind::Apf);
    assert_eq!(p.k_rot, 150.0);
    assert_eq!(p.rotation_deg, 60.0);
    assert_eq!(p.speed_um_s, IapfParams::default().speed_um_s);
    let e = toml::from_str::<IapfParams>("k_attr = 1.0\n").unwrap_err();
    assert!(e.to_string().contains("k_attr"), "{e}");
    assert!(toml::from_str::<IapfParams>("kind = \"bug\"\n").is_err());
    for k in LocalPlannerKind::ALL {
        assert_eq!(k.as_str().parse::<LocalPlannerKind>().unwrap(), k);
    }
    let e = "bug2".parse::<LocalPlannerKind>().unwrap_err();
    assert_eq!(e.key, "replanner.kind");
    assert!(e.to_string().contains("bug2"), "{e}");
}

// ---------------------------------------------------------------- property

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    /// Random single-circle scenes: the IAPF path never comes within the inflation radius of
    /// the circle, and it does not end in a collision.
    #[test]
    fn iapf_never_penetrates_a_single_circle(
        cx in 300.0..700.0f64,
        cy in -150.0..150.0f64,
        r in 50.0..150.0f64,
        sy in -200.0..200.0f64,
        ty in -200.0..200.0f64,
        rotation_deg in 30.0..=90.0f64,
    ) {
        let shapes = vec![circle([cx, cy], r)];
        let (q0, q_t) = ([0.0, sy], [1000.0, ty]);
        prop_assume!(brute_clearance(&shapes, q0) > INFL + 1.0);
        prop_assume!(brute_clearance(&shapes, q_t) > INFL + 1.0);
        let p = IapfParams { rotation_deg, ..params(LocalPlannerKind::Iapf) };
        let query = |q: [f64; 2]| nearest(&shapes, q);
        let plan = rollout(&p, p.kind, q0, [0.0, 0.0], 0.0, q_t, &query, &[], 200.0).unwrap();
        prop_assert!(!matches!(plan.outcome, LocalOutcome::Collision { .. }), "{:?}", plan.outcome);
        for (q, _) in &plan.path {
            prop_assert!(dist(*q, [cx, cy]) - r >= INFL, "q = {:?}", q);
        }
        prop_assert_eq!(plan.outcome, LocalOutcome::Reached);
    }
}
