//! The shipped Moving AI maps, at a cell larger than the robot (150 µm) and a small one (5 µm):
//! JPS on the inflated grid (helinav-planning) → corridors → QP; every plan passes the
//! independent verification of `common::check_plan_grid`.

mod common;
use helinav_planning::benchmark_data::movingai_dir_or_skip;
use helinav_planning::{inflate, read_movingai_map, read_movingai_scen};
use helinav_trajectory::{TrajectoryError, TrajectoryPlanner, TrajectorySettings};

/// Plans up to `count` scenarios of `name` whose optimal length lies in `len` cells, at
/// `cell_um`; returns (planned, tried, segments seen).
fn run(
    data: &std::path::Path,
    name: &str,
    cell_um: f64,
    len: (f64, f64),
    count: usize,
) -> (usize, usize, usize) {
    let grid = read_movingai_map(data.join(format!("{name}.map")), cell_um).unwrap();
    let scen = read_movingai_scen(data.join(format!("{name}.map.scen"))).unwrap();
    let settings = TrajectorySettings::default();
    let planner = TrajectoryPlanner::new(&grid, &[], settings.clone()).unwrap();
    // The planner's own inflated map (by the settings' radius), the same as inflating here.
    let inflated = planner.inflated();
    assert_eq!(*inflated, inflate(&grid, settings.inflation_radius_um));
    let required = settings.required_clearance_um();
    let (mut ok, mut tried, mut segs) = (0, 0, 0);
    for sc in scen
        .iter()
        .filter(|s| s.optimal_length >= len.0 && s.optimal_length <= len.1)
    {
        if tried == count {
            break;
        }
        let (sc_, sr) = sc.start;
        let (gc, gr) = sc.goal;
        if inflated.is_blocked(sc_, sr) || inflated.is_blocked(gc, gr) {
            continue;
        }
        let start = inflated.cell_center_world(sc_, sr);
        let goal = inflated.cell_center_world(gc, gr);
        tried += 1;
        match planner.plan(helinav_trajectory::State::rest(start), goal) {
            Ok(plan) => {
                common::check_plan_grid(&plan, &grid, required);
                segs += plan.boxes.len();
                ok += 1;
            }
            Err(TrajectoryError::TooClose { clearance_um, .. }) => {
                eprintln!(
                    "{name} scenario {}: endpoint too close ({clearance_um:.2} µm)",
                    sc.index
                );
                // Centre-based inflation: a free cell centre may lie within r − s/√2.
                assert!(clearance_um < required);
            }
            Err(TrajectoryError::CorridorBlocked {
                clearance_um, at, ..
            }) => {
                eprintln!(
                    "{name} scenario {}: corridor blocked at {at:?} ({clearance_um:.2} µm)",
                    sc.index
                );
                assert!(
                    clearance_um < settings.inflation_radius_um + cell_um,
                    "{name} blocked at {at:?}"
                );
            }
            Err(TrajectoryError::Global(_)) => tried -= 1, // disconnected after inflation
            Err(e) => panic!("{name} scenario {}: {e}", sc.index),
        }
    }
    eprintln!("{name} @ {cell_um} µm: {ok}/{tried} planned and verified, {segs} segments");
    (ok, tried, segs)
}

#[test]
fn coarse_cells_150um() {
    let Some(data) = movingai_dir_or_skip("trajectory test coarse_cells_150um") else {
        return;
    };
    for (name, n) in [
        ("arena", 6),
        ("den520d", 4),
        ("32room_000", 3),
        ("random512-10-0", 3),
        ("maze512-32-0", 2),
    ] {
        let (ok, tried, _) = run(&data, name, 150.0, (10.0, 400.0), n);
        assert!(tried > 0 && ok == tried, "{name}: {ok}/{tried}");
    }
}

#[test]
fn small_cells_5um() {
    let Some(data) = movingai_dir_or_skip("trajectory test small_cells_5um") else {
        return;
    };
    for (name, n) in [
        ("den520d", 4),
        ("AR0011SR", 4),
        ("maze512-32-0", 3),
        ("Berlin_0_256", 3),
        ("Boston_0_512", 3),
    ] {
        let (ok, tried, _) = run(&data, name, 5.0, (20.0, 400.0), n);
        assert!(tried > 0 && ok * 4 >= tried * 3, "{name}: {ok}/{tried}");
    }
}

#[test]
fn a_reused_search_context_gives_the_same_paths() {
    let Some(data) =
        movingai_dir_or_skip("trajectory test a_reused_search_context_gives_the_same_paths")
    else {
        return;
    };
    // global_path_with keeps one JPS context across queries (generation stamps instead of a
    // cleared node table): every path equals the one from a fresh context.
    let grid = read_movingai_map(data.join("maze512-32-0.map"), 10.0).unwrap();
    let scen = read_movingai_scen(data.join("maze512-32-0.map.scen")).unwrap();
    let inflated = inflate(&grid, TrajectorySettings::default().inflation_radius_um);
    let mut ctx = helinav_planning::SearchContext::new();
    let mut n = 0;
    for sc in scen.iter().step_by(211) {
        let (s, g) = (sc.start, sc.goal);
        if inflated.is_blocked(s.0, s.1) || inflated.is_blocked(g.0, g.1) {
            continue;
        }
        let (a, b) = (
            inflated.cell_center_world(s.0, s.1),
            inflated.cell_center_world(g.0, g.1),
        );
        let fresh = helinav_trajectory::global_path(&inflated, a, b).unwrap();
        let reused = helinav_trajectory::global_path_with(&mut ctx, &inflated, a, b).unwrap();
        assert_eq!(fresh, reused, "scenario {}", sc.index);
        n += 1;
    }
    assert!(n >= 10, "only {n} scenarios");
}
