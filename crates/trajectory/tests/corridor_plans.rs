//! End-to-end on hand-built grids: corridors, QP, verification.

use helinav_trajectory::{CorridorMode, OccupancyGrid, TrajectoryPlanner, TrajectorySettings};

fn small_settings() -> TrajectorySettings {
    TrajectorySettings::default()
}

#[test]
fn wall_with_gap_plan_is_verified() {
    // 60 × 40 cells of 10 µm (600 × 400 µm); a vertical wall at column 30 with a 12-cell gap.
    let mut g = OccupancyGrid::new(60, 40, 10.0).unwrap();
    for r in 0..40 {
        if !(14..26).contains(&r) {
            g.set_blocked(30, r, true);
        }
    }
    let planner = TrajectoryPlanner::new(&g, &[], small_settings()).unwrap();
    let path = [[60.0, 60.0], [300.0, 200.0], [540.0, 340.0]];
    for (mode, sides) in [
        (CorridorMode::Maximal, 0),
        (CorridorMode::Paper, 0),
        (CorridorMode::Maximal, 16),
    ] {
        let mut s = small_settings();
        s.corridor = mode;
        s.polygon_sides = sides;
        let planner = TrajectoryPlanner::new(&g, &[], s).unwrap();
        let plan = planner.plan_path(&path).unwrap();
        let r = &plan.report;
        eprintln!(
            "{mode:?}: {} boxes, {:.1} s, solves {}, refinements {}, retries {}, vars {}, rows {}, min clearance {:.2}, vmax {:.2}, amax {:.2}, solver {:.2} ms, iters {}, corridor {:.2} ms, verify {:.2} ms, asm {:.2} ms",
            plan.boxes.len(),
            plan.duration(),
            r.solves,
            r.refinements,
            r.time_retries,
            r.variables,
            r.constraints,
            r.verification.min_clearance_um,
            r.verification.max_speed_um_s,
            r.verification.max_accel_um_s2,
            r.solver_s * 1e3,
            r.iterations,
            r.corridor_s * 1e3,
            r.verify_s * 1e3,
            r.assembly_s * 1e3
        );
        assert!(r.verification.passed());
        assert!(r.verification.max_speed_um_s <= 25.0 * (1.0 + 1e-6));
        if sides > 0 {
            // The inscribed 16-gon never allows more than 25 µm/s.
            assert!(r.verification.max_speed_um_s <= 25.0);
        }
        assert!(r.verification.min_clearance_um >= 44.0);
    }
    let _ = planner;
}
