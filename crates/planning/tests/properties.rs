//! Property tests on random grids: A*, JPS and block-JPS agree with an independent Dijkstra
//! (plain, no heuristic, no pruning) on the optimal cost and on reachability; every path is
//! connected, collision-free and obeys the corner rule; errors name the endpoint at fault.

use helinav_planning::{
    Endpoint, GridPath, OccupancyGrid, PlanError, SearchContext, astar, jps, jps_block,
};
use proptest::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

const SQ2: f64 = std::f64::consts::SQRT_2;

/// Reference: Dijkstra with an explicit neighbour list and the Moving AI corner rule.
fn dijkstra(g: &OccupancyGrid, s: (u32, u32), t: (u32, u32)) -> Option<f64> {
    #[derive(PartialEq)]
    struct E(f64, (i64, i64));
    impl Eq for E {}
    impl PartialOrd for E {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for E {
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let (w, h) = (g.width as i64, g.height as i64);
    let free =
        |c: i64, r: i64| c >= 0 && r >= 0 && c < w && r < h && !g.is_blocked(c as u32, r as u32);
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let mut heap = BinaryHeap::new();
    dist[(s.1 as i64 * w + s.0 as i64) as usize] = 0.0;
    heap.push(E(0.0, (s.0 as i64, s.1 as i64)));
    while let Some(E(d, (c, r))) = heap.pop() {
        if d > dist[(r * w + c) as usize] {
            continue;
        }
        if (c, r) == (t.0 as i64, t.1 as i64) {
            return Some(d);
        }
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                if (dx, dy) == (0, 0) || !free(c + dx, r + dy) {
                    continue;
                }
                let diag = dx != 0 && dy != 0;
                if diag && (!free(c + dx, r) || !free(c, r + dy)) {
                    continue;
                }
                let nd = d + if diag { SQ2 } else { 1.0 };
                let k = ((r + dy) * w + c + dx) as usize;
                if nd < dist[k] - 1e-12 {
                    dist[k] = nd;
                    heap.push(E(nd, (c + dx, r + dy)));
                }
            }
        }
    }
    None
}

fn check_path(
    grid: &OccupancyGrid,
    p: &GridPath,
    start: (u32, u32),
    goal: (u32, u32),
) -> Result<(), TestCaseError> {
    prop_assert_eq!(p.cells.first(), Some(&start));
    prop_assert_eq!(p.cells.last(), Some(&goal));
    prop_assert_eq!(p.waypoints.first(), Some(&start));
    prop_assert_eq!(p.waypoints.last(), Some(&goal));
    let mut cost = 0.0;
    for w in p.cells.windows(2) {
        let (a, b) = (w[0], w[1]);
        prop_assert!(!grid.is_blocked(b.0, b.1), "blocked cell {:?}", b);
        let dx = b.0 as i64 - a.0 as i64;
        let dy = b.1 as i64 - a.1 as i64;
        prop_assert!(
            dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0),
            "gap {:?} {:?}",
            a,
            b
        );
        if dx != 0 && dy != 0 {
            prop_assert!(
                !grid.is_blocked(b.0, a.1) && !grid.is_blocked(a.0, b.1),
                "corner cut {:?} {:?}",
                a,
                b
            );
            cost += SQ2;
        } else {
            cost += 1.0;
        }
    }
    prop_assert!((cost - p.cost).abs() <= 1e-9 * cost.max(1.0));
    // Waypoints: an ordered subsequence of the cells containing every direction change.
    let mut k = 0;
    for (i, c) in p.cells.iter().enumerate() {
        let turn = i > 0 && i + 1 < p.cells.len() && {
            let d =
                |a: (u32, u32), b: (u32, u32)| (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
            d(p.cells[i - 1], *c) != d(*c, p.cells[i + 1])
        };
        if k < p.waypoints.len() && *c == p.waypoints[k] {
            k += 1;
        } else {
            prop_assert!(!turn, "turn at {:?} missing from waypoints", c);
        }
    }
    prop_assert_eq!(k, p.waypoints.len());
    Ok(())
}

fn grid_strategy() -> impl Strategy<Value = (OccupancyGrid, (u32, u32), (u32, u32))> {
    (1u32..48, 1u32..48, 0u32..55, any::<u64>()).prop_map(|(w, h, density, seed)| {
        let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
        let mut s = seed | 1;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        // Mix of scattered cells and short walls, so forced neighbours occur often.
        for r in 0..h {
            for c in 0..w {
                if next() % 100 < density as u64 / 2 {
                    g.set_blocked(c, r, true);
                }
            }
        }
        for _ in 0..(w * h * density / 400) {
            let (c, r) = ((next() % w as u64) as u32, (next() % h as u64) as u32);
            let len = (next() % 8) as u32;
            let vertical = next() % 2 == 0;
            for k in 0..len {
                if vertical {
                    g.set_blocked(c, r + k, true);
                } else {
                    g.set_blocked(c + k, r, true);
                }
            }
        }
        let start = ((next() % w as u64) as u32, (next() % h as u64) as u32);
        let goal = ((next() % w as u64) as u32, (next() % h as u64) as u32);
        g.set_blocked(start.0, start.1, false);
        g.set_blocked(goal.0, goal.1, false);
        (g, start, goal)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn planners_are_optimal_and_agree((grid, s, t) in grid_strategy()) {
        let want = dijkstra(&grid, s, t);
        let mut ctx = SearchContext::new();
        let results = [
            ("astar", ctx.astar(&grid, s, t)),
            ("jps", ctx.jps(&grid, s, t)),
            ("jps-block", ctx.jps_block(&grid, s, t)),
        ];
        for (name, r) in results {
            match (want, r) {
                (Some(c), Ok(p)) => {
                    prop_assert!((p.cost - c).abs() <= 1e-9 * c.max(1.0), "{}: {} vs dijkstra {}", name, p.cost, c);
                    check_path(&grid, &p, s, t)?;
                }
                (None, Err(PlanError::NoPath { .. })) => {}
                (w, r) => prop_assert!(false, "{}: dijkstra {:?} vs {:?}", name, w, r.map(|p| p.cost)),
            }
        }
    }

    /// The free functions and a reused context give identical answers (generation counters
    /// leave no stale state between queries).
    #[test]
    fn reused_context_matches_fresh((grid, s, t) in grid_strategy(), (grid2, s2, t2) in grid_strategy()) {
        let mut ctx = SearchContext::new();
        let _ = ctx.jps_block(&grid2, s2, t2);
        let _ = ctx.astar(&grid2, s2, t2);
        prop_assert_eq!(ctx.astar(&grid, s, t), astar(&grid, s, t));
        prop_assert_eq!(ctx.jps(&grid, s, t), jps(&grid, s, t));
        prop_assert_eq!(ctx.jps_block(&grid, s, t), jps_block(&grid, s, t));
    }
}

#[test]
fn errors_name_the_endpoint() {
    let mut g = OccupancyGrid::new(5, 4, 1.0).unwrap();
    g.set_blocked(2, 0, true);
    g.set_blocked(2, 1, true);
    g.set_blocked(2, 2, true);
    g.set_blocked(2, 3, true);
    for f in [astar, jps, jps_block] {
        assert!(matches!(
            f(&g, (5, 0), (0, 0)),
            Err(PlanError::OutOfBounds {
                which: Endpoint::Start,
                ..
            })
        ));
        assert!(matches!(
            f(&g, (0, 0), (0, 4)),
            Err(PlanError::OutOfBounds {
                which: Endpoint::Goal,
                ..
            })
        ));
        assert!(matches!(
            f(&g, (2, 1), (0, 0)),
            Err(PlanError::Blocked {
                which: Endpoint::Start,
                cell: (2, 1)
            })
        ));
        assert!(matches!(
            f(&g, (0, 0), (2, 3)),
            Err(PlanError::Blocked {
                which: Endpoint::Goal,
                ..
            })
        ));
        assert!(matches!(
            f(&g, (0, 0), (4, 3)),
            Err(PlanError::NoPath { .. })
        ));
        let p = f(&g, (1, 1), (1, 1)).unwrap();
        assert_eq!(p.cost, 0.0);
        assert_eq!(p.cells, vec![(1, 1)]);
        assert_eq!(p.waypoints, vec![(1, 1)]);
    }
}

#[test]
fn open_grid_paths_have_closed_form_cost() {
    // On an empty grid the optimum is the octile distance, with at most one turn.
    let g = OccupancyGrid::new(300, 200, 1.0).unwrap();
    for &(s, t) in &[
        ((0, 0), (299, 199)),
        ((10, 150), (250, 3)),
        ((299, 0), (0, 0)),
        ((5, 5), (6, 199)),
    ] {
        let (dx, dy) = (
            (s.0 as f64 - t.0 as f64).abs(),
            (s.1 as f64 - t.1 as f64).abs(),
        );
        let want = dx.max(dy) - dx.min(dy) + SQ2 * dx.min(dy);
        for (k, f) in [astar, jps, jps_block].into_iter().enumerate() {
            let p = f(&g, s, t).unwrap();
            assert!((p.cost - want).abs() < 1e-9, "{} vs {want}", p.cost);
            if k > 0 {
                // JPS: one diagonal run, then one straight run.
                assert!(p.waypoints.len() <= 3, "{:?}", p.waypoints);
            }
        }
    }
    // A wall with a single gap: the path must pass through the gap.
    let mut g = OccupancyGrid::new(50, 50, 1.0).unwrap();
    for r in 0..50 {
        if r != 40 {
            g.set_blocked(25, r, true);
        }
    }
    let p = jps_block(&g, (0, 0), (49, 0)).unwrap();
    assert!(p.cells.contains(&(25, 40)));
    // Through the gap: (0,0)→(24,40)... octile((0,0),(24,40)) + 2 + octile((26,40),(49,0)).
    let want = (40.0 - 24.0 + SQ2 * 24.0) + 2.0 + (40.0 - 23.0 + SQ2 * 23.0);
    assert!((p.cost - want).abs() < 1e-9, "{} vs {want}", p.cost);
}
