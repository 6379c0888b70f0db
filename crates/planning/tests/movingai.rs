//! Every shipped Moving AI scenario file: A*, JPS and block-JPS return the file's optimal length
//! (within max(1e-4, 5e-6·length), docs/design.md §3.2) and the same cost as each
//! other (1e-9 relative); every path is connected, collision-free and obeys the corner rule.
//!
//! The full files hold 83 282 problems, too many for the CI budget with A* on 1024² maps, so each
//! file is tested on a documented even sample: A* on every k-th line with k = ⌊n/300⌋ (at least
//! 300 lines, all of `arena`), JPS and block-JPS on every k-th line with k = ⌊n/600⌋ (at least
//! 600 lines, or all). Lines 0 and every k-th after it, whatever the bucket.

use helinav_planning::benchmark_data::movingai_dir_or_skip;
use helinav_planning::{
    GridPath, OccupancyGrid, SearchContext, read_movingai_map, read_movingai_scen,
};

/// Checks connectivity, collision-freedom, the corner rule and the cost of a path.
pub fn check_path(grid: &OccupancyGrid, p: &GridPath, start: (u32, u32), goal: (u32, u32)) {
    assert_eq!(p.cells.first(), Some(&start));
    assert_eq!(p.cells.last(), Some(&goal));
    assert_eq!(p.waypoints.first(), Some(&start));
    assert_eq!(p.waypoints.last(), Some(&goal));
    let (mut s, mut d) = (0u64, 0u64);
    for w in p.cells.windows(2) {
        let (a, b) = (w[0], w[1]);
        assert!(!grid.is_blocked(b.0, b.1), "path enters blocked cell {b:?}");
        let dx = b.0 as i64 - a.0 as i64;
        let dy = b.1 as i64 - a.1 as i64;
        assert!(
            dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0),
            "not adjacent {a:?} {b:?}"
        );
        if dx != 0 && dy != 0 {
            assert!(
                !grid.is_blocked(b.0, a.1) && !grid.is_blocked(a.0, b.1),
                "corner cut between {a:?} and {b:?}"
            );
            d += 1;
        } else {
            s += 1;
        }
    }
    let cost = s as f64 + std::f64::consts::SQRT_2 * d as f64;
    assert!(
        (cost - p.cost).abs() <= 1e-9 * cost.max(1.0),
        "cost {} vs steps {}",
        p.cost,
        cost
    );
    // Waypoints are a subsequence of the cells, in order.
    let mut k = 0;
    for c in &p.cells {
        if k < p.waypoints.len() && *c == p.waypoints[k] {
            k += 1;
        }
    }
    assert_eq!(
        k,
        p.waypoints.len(),
        "waypoints are not a subsequence of the cells"
    );
}

/// Runs the planners on `name`'s scenario file; `None` when the benchmark data are absent
/// (skipped loudly, or a failure under CI: `helinav_planning::benchmark_data`).
fn run_file(name: &str) -> Option<(usize, usize)> {
    let dir = movingai_dir_or_skip(&format!("planning/tests/movingai.rs ({name})"))?;
    let grid = read_movingai_map(dir.join(format!("{name}.map")), 1.0).unwrap();
    let scen = read_movingai_scen(dir.join(format!("{name}.map.scen"))).unwrap();
    assert!(!scen.is_empty());
    let astar_every = (scen.len() / 300).max(1);
    let jps_every = (scen.len() / 600).max(1);
    let mut ctx = SearchContext::new();
    let (mut astar_runs, mut jps_runs) = (0, 0);
    for s in &scen {
        assert_eq!(
            (s.width, s.height),
            (grid.width, grid.height),
            "{name} line {}",
            s.index
        );
        let mut costs = Vec::new();
        if s.index % jps_every == 0 {
            let j = ctx.jps(&grid, s.start, s.goal).unwrap();
            let b = ctx.jps_block(&grid, s.start, s.goal).unwrap();
            check_path(&grid, &j, s.start, s.goal);
            check_path(&grid, &b, s.start, s.goal);
            costs.push(("jps", j.cost));
            costs.push(("jps-block", b.cost));
            jps_runs += 1;
        }
        if s.index % astar_every == 0 {
            let a = ctx.astar(&grid, s.start, s.goal).unwrap();
            check_path(&grid, &a, s.start, s.goal);
            costs.push(("astar", a.cost));
            astar_runs += 1;
        }
        for &(planner, c) in &costs {
            assert!(
                s.is_optimal(c),
                "{name} #{}: {planner} {c} vs optimal {}",
                s.index,
                s.optimal_length
            );
            let c0 = costs[0].1;
            assert!(
                (c - c0).abs() <= 1e-9 * c0.max(1.0),
                "{name} #{}: {planner} {c} vs {} {c0}",
                s.index,
                costs[0].0
            );
        }
    }
    assert!(
        jps_runs >= 600.min(scen.len()),
        "{name}: JPS sample {jps_runs}"
    );
    Some((scen.len(), astar_runs))
}

macro_rules! scen_tests {
    ($($t:ident => $name:expr),* $(,)?) => {
        $(
            #[test]
            fn $t() {
                let Some((n, a)) = run_file($name) else { return };
                assert!(a >= 300.min(n), "{}: A* sample {a} of {n}", $name);
            }
        )*
    };
}

scen_tests! {
    arena => "arena",
    den520d => "den520d",
    brc202d => "brc202d",
    ar0011sr => "AR0011SR",
    ar0603sr => "AR0603SR",
    aftershock => "Aftershock",
    cauldron => "Cauldron",
    thefrozensea => "TheFrozenSea",
    berlin_0_256 => "Berlin_0_256",
    berlin_0_1024 => "Berlin_0_1024",
    boston_0_512 => "Boston_0_512",
    maze512_1_0 => "maze512-1-0",
    maze512_4_0 => "maze512-4-0",
    maze512_8_0 => "maze512-8-0",
    maze512_32_0 => "maze512-32-0",
    random512_10_0 => "random512-10-0",
    random512_30_0 => "random512-30-0",
    random512_40_0 => "random512-40-0",
    room8 => "8room_000",
    room16 => "16room_000",
    room32 => "32room_000",
    room64 => "64room_000",
    lak303d => "lak303d",
    orz900d => "orz900d",
}
