//! The oracle against geometry whose shortest path is known in closed form.

use helinav_core::Shape;
use helinav_worlds::oracle::{ORACLE_CELL_UM, OracleQuery, solve};

const DISH: [f64; 2] = [1761.0, 1321.0];
const R: f64 = 45.0;

fn query(shapes: Vec<Shape>, start: [f64; 2], goal: [f64; 2]) -> OracleQuery {
    OracleQuery {
        workspace_um: DISH,
        shapes,
        start,
        goal,
        inflation_um: R,
        cruise_um_s: 20.0,
        cell_um: ORACLE_CELL_UM,
    }
}

#[test]
fn an_empty_dish_gives_the_straight_line() {
    let (s, g) = ([200.0, 300.0], [1500.0, 1030.0]);
    let o = solve(&query(vec![], s, g)).unwrap();
    assert!(o.feasible, "{:?}", o.why);
    let straight = (g[0] - s[0]).hypot(g[1] - s[1]);
    let len = o.length_um.unwrap();
    assert!(
        (len - straight).abs() <= ORACLE_CELL_UM,
        "{len} vs {straight}"
    );
    // The 8-connected optimum is longer off the 45° lines, by at most 8.3 %.
    let grid = o.grid_length_um.unwrap();
    assert!(grid >= len - ORACLE_CELL_UM && grid <= 1.083 * straight + 2.0 * ORACLE_CELL_UM);
    assert!((o.time_s.unwrap() - len / 20.0).abs() < 1e-9);
}

/// Length of the tangent from `p` to the circle (`c`, `R`) and the angle of its touching point,
/// the one on the side `side` (+1: counter-clockwise of the line from `p` to `c`).
fn tangent(p: [f64; 2], c: [f64; 2], side: f64) -> (f64, f64) {
    let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
    let d = dx.hypot(dy);
    let phi = dy.atan2(dx);
    ((d * d - R * R).sqrt(), phi + side * (R / d).acos())
}

#[test]
fn a_wall_with_one_gap_gives_the_analytic_detour() {
    // A 30 µm wall at x ∈ [850, 880] with a gap y ∈ [800, 1000]: the shortest path climbs to
    // the lower wall's top, rounds its two inflated corners (discs of radius R about (850, 800)
    // and (880, 800)) and descends to the goal.
    let wall = vec![
        Shape::Rect {
            min: [850.0, 0.0],
            max: [880.0, 800.0],
        },
        Shape::Rect {
            min: [850.0, 1000.0],
            max: [880.0, DISH[1]],
        },
    ];
    let (s, g) = ([400.0, 300.0], [1300.0, 300.0]);
    let (c1, c2) = ([850.0, 800.0], [880.0, 800.0]);
    // Start side: the touching point clockwise of start→c1 (upper left), then clockwise over
    // the top to π/2; goal side mirrored.
    let (t1, a1) = tangent(s, c1, -1.0);
    let a1 = a1.rem_euclid(std::f64::consts::TAU);
    let (t2, a2) = tangent(g, c2, 1.0);
    let arc1 = R * (a1 - std::f64::consts::FRAC_PI_2);
    let arc2 = R * (std::f64::consts::FRAC_PI_2 - a2);
    assert!(arc1 > 0.0 && arc2 > 0.0, "{a1} {a2}");
    let analytic = t1 + arc1 + (c2[0] - c1[0]) + arc2 + t2;
    let o = solve(&query(wall.clone(), s, g)).unwrap();
    assert!(o.feasible, "{:?}", o.why);
    let len = o.length_um.unwrap();
    eprintln!("oracle {len:.3} µm, analytic {analytic:.3} µm");
    assert!(
        (len - analytic).abs() <= 2.0 * ORACLE_CELL_UM,
        "oracle {len:.2} µm, analytic {analytic:.2} µm"
    );
    // The path goes through the gap and keeps the clearance (less the grid's half diagonal).
    let crossing: Vec<f64> = o
        .path_um
        .windows(2)
        .filter(|w| (w[0][0] - 865.0) * (w[1][0] - 865.0) <= 0.0 && w[0][0] != w[1][0])
        .map(|w| w[0][1] + (865.0 - w[0][0]) / (w[1][0] - w[0][0]) * (w[1][1] - w[0][1]))
        .collect();
    assert_eq!(crossing.len(), 1);
    assert!(
        crossing[0] >= 800.0 + R && crossing[0] <= 1000.0 - R,
        "{crossing:?}"
    );
    let c = o.min_clearance_um.unwrap();
    assert!(
        c >= R - ORACLE_CELL_UM * std::f64::consts::FRAC_1_SQRT_2 - 1e-9,
        "{c}"
    );
}

#[test]
fn a_sealed_dish_is_infeasible() {
    let wall = vec![Shape::Rect {
        min: [850.0, 0.0],
        max: [880.0, DISH[1]],
    }];
    let o = solve(&query(wall, [400.0, 300.0], [1300.0, 300.0])).unwrap();
    assert!(!o.feasible);
    assert!(o.why.as_deref().unwrap().contains("no path"), "{:?}", o.why);
    assert!(o.length_um.is_none() && o.time_s.is_none());
    // A gap narrower than twice the inflation radius seals it too.
    let narrow = vec![
        Shape::Rect {
            min: [850.0, 0.0],
            max: [880.0, 800.0],
        },
        Shape::Rect {
            min: [850.0, 800.0 + 2.0 * R - 4.0],
            max: [880.0, DISH[1]],
        },
    ];
    let o = solve(&query(narrow, [400.0, 300.0], [1300.0, 300.0])).unwrap();
    assert!(!o.feasible, "{:?}", o.length_um);
}

#[test]
fn the_wall_is_an_obstacle() {
    // A start 30 µm from the dish wall is inside the clearance.
    let o = solve(&query(vec![], [30.0, 600.0], [1300.0, 600.0])).unwrap();
    assert!(!o.feasible);
    assert!(o.why.unwrap().contains("the start"));
    // A path along the wall keeps R from it: start and goal 50 µm from the bottom wall.
    let o = solve(&query(vec![], [200.0, 50.0], [1500.0, 50.0])).unwrap();
    assert!(o.feasible);
    assert!(o.min_clearance_um.unwrap() >= R - 1e-9);
}
