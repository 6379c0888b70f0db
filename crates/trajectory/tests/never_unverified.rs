//! The planner never returns an unverified trajectory, whatever the inflation radius (0
//! included): on random maps with random start and goal cells and a random radius, every
//! trajectory it returns is re-checked here by brute force, densely sampled, against every
//! blocked cell's square (the true geometry): each sample keeps at least the required
//! clearance, and none touches an obstacle even when the required clearance is 0.

use helinav_trajectory::{OccupancyGrid, TrajectorySettings, plan_trajectory, verify};
use proptest::prelude::*;

/// Exact distance from `p` to the union of the blocked squares, µm (brute force).
fn clearance(g: &OccupancyGrid, p: [f64; 2]) -> f64 {
    g.blocked_cells()
        .map(|(c, r)| {
            let [x0, y0, x1, y1] = g.cell_bounds_world(c, r);
            let dx = (x0 - p[0]).max(p[0] - x1).max(0.0);
            let dy = (y0 - p[1]).max(p[1] - y1).max(0.0);
            dx.hypot(dy)
        })
        .fold(f64::INFINITY, f64::min)
}

fn map_strategy() -> impl Strategy<Value = (OccupancyGrid, [f64; 2], [f64; 2], f64)> {
    (
        6u32..16,
        6u32..16,
        0u32..30,
        any::<u64>(),
        prop_oneof![Just(0.0), 0.0..25.0f64],
    )
        .prop_map(|(w, h, density, seed, radius)| {
            let cell = 10.0;
            let mut g = OccupancyGrid::new(w, h, cell).unwrap();
            let mut s = seed | 1;
            let mut next = move || {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                s
            };
            for r in 0..h {
                for c in 0..w {
                    if next() % 100 < density as u64 {
                        g.set_blocked(c, r, true);
                    }
                }
            }
            let mut pick = || {
                let (c, r) = ((next() % w as u64) as u32, (next() % h as u64) as u32);
                (c, r)
            };
            let (a, b) = (pick(), pick());
            g.set_blocked(a.0, a.1, false);
            g.set_blocked(b.0, b.1, false);
            (
                g.clone(),
                g.cell_center_world(a.0, a.1),
                g.cell_center_world(b.0, b.1),
                radius,
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, rng_seed: proptest::test_runner::RngSeed::Fixed(13), ..ProptestConfig::default() })]

    #[test]
    fn every_returned_trajectory_keeps_the_required_clearance((g, start, goal, radius) in map_strategy()) {
        let settings = TrajectorySettings {
            inflation_radius_um: radius,
            clearance_tolerance_um: 0.0,
            ..TrajectorySettings::default()
        };
        let required = settings.required_clearance_um().max(verify::MIN_CLEARANCE_UM);
        if let Ok(plan) = plan_trajectory(&g, &[], start, goal, &settings) {
            let n = 4000;
            let d = plan.duration();
            for k in 0..=n {
                let p = plan.eval(d * k as f64 / n as f64).p;
                let cl = clearance(&g, p);
                // 10 nm: the verifier's bound on the curve between its own samples.
                prop_assert!(
                    cl >= required - 1e-2,
                    "sample {k} at {p:?}: clearance {cl} < required {required} (radius {radius})"
                );
                prop_assert!(cl > 0.0, "sample {k} at {p:?} touches an obstacle (radius {radius})");
            }
        }
    }
}
