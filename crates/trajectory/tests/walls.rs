//! The workspace edge is an obstacle (docs/design.md §3.10): a plan on a dish's world model
//! never comes within the required clearance of the wall, even where the only way round an
//! obstacle runs along it; a corridor that cannot continue says what failed, at rounded
//! coordinates.

use helinav_core::Shape;
use helinav_planning::{WorldConfig, WorldModel};
use helinav_trajectory::{
    CorridorStall, ObstacleIndex, OccupancyGrid, State, TrajectoryError, TrajectoryPlanner,
    TrajectorySettings, build_corridor,
};

/// A 600 × 421 µm dish of 5 µm cells (85 rows: the top row [420, 425] µm holds the edge) with
/// a circle of radius 120 µm at (300, 200): below it 75 µm to the edge (too narrow for two
/// clearances of 45 µm), above it 101 µm, so the only way past runs along the top wall.
fn dish() -> WorldModel {
    let mut m = WorldModel::new(WorldConfig {
        width_um: 600.0,
        height_um: 421.0,
        cell_um: 5.0,
        inflation_radius_um: 45.0,
        distance_cap_um: 100.0,
    })
    .unwrap();
    m.add_obstacle(
        1,
        &Shape::Circle {
            center: [300.0, 200.0],
            radius: 120.0,
        },
    )
    .unwrap();
    m
}

#[test]
fn a_plan_along_the_wall_keeps_the_clearance_from_it() {
    let world = dish();
    let settings = TrajectorySettings::default();
    let required = settings.required_clearance_um();
    let planner =
        TrajectoryPlanner::new(world.blocked(), &world.shapes(), settings.clone()).unwrap();
    let plan = planner
        .plan_on(world.inflated(), State::rest([70.0, 210.0]), [530.0, 210.0])
        .unwrap();
    // The wall's inner side (the border ring of cells) is [5, 595] × [5, 420] µm; the true
    // edge is [0, 600] × [0, 421].
    let mut top = f64::NEG_INFINITY;
    for s in plan.samples(0.02) {
        let (x, y) = (s[1], s[2]);
        let gap = (x - 5.0).min(595.0 - x).min(y - 5.0).min(420.0 - y);
        assert!(
            gap >= required - 1e-9,
            "sample ({x:.2}, {y:.2}) is {gap:.3} µm from the wall, {required} µm required"
        );
        assert!(world.wall_gap_um([x, y]) >= required - 1e-9);
        top = top.max(y);
    }
    // It did go over the top (within 10 µm of the clearance), not through the circle.
    assert!(top > 420.0 - required - 10.0, "highest sample {top}");
    // Every box keeps the clearance from the wall's cells too.
    for b in &plan.boxes {
        assert!(b.y_max <= 420.0 - required + 1e-9, "{b:?}");
        assert!(b.x_min >= 5.0 + required - 1e-9, "{b:?}");
    }
}

#[test]
fn a_goal_by_the_wall_is_refused_not_planned_outside_the_dish() {
    // 10 µm from the top edge: inside the inflation of the wall.
    let world = dish();
    let planner = TrajectoryPlanner::new(
        world.blocked(),
        &world.shapes(),
        TrajectorySettings::default(),
    )
    .unwrap();
    let e = planner
        .plan_on(world.inflated(), State::rest([70.0, 210.0]), [530.0, 411.0])
        .unwrap_err();
    assert!(e.to_string().contains("goal"), "{e}");
}

#[test]
fn a_blocked_corridor_names_rounded_coordinates_and_what_failed() {
    // A wall across x ∈ [100, 105] µm with a gap y ∈ [50, 110] µm: 60 µm, narrower than two
    // clearances of 44 µm. The path runs straight through the gap's middle (y = 80.3 µm, 30.3 µm
    // from the gap's lower side).
    let mut rows = vec![".".repeat(40); 32];
    for (r, row) in rows.iter_mut().enumerate() {
        let y0 = (31 - r) as f64 * 5.0;
        if !(50.0..110.0).contains(&y0) {
            row.replace_range(20..21, "#");
        }
    }
    let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let g = OccupancyGrid::from_rows(&refs, 5.0).unwrap();
    let idx = ObstacleIndex::new(&g, &[]).unwrap();
    let s = TrajectorySettings::default();
    let path = [[30.123_456, 80.3], [180.987_654, 80.3]];
    let e = build_corridor(&idx, &path, &s).unwrap_err();
    let TrajectoryError::CorridorBlocked {
        at,
        clearance_um,
        required_um,
        stall,
    } = e.clone()
    else {
        panic!("{e}");
    };
    assert_eq!(stall, CorridorStall::PathTooClose);
    assert!(clearance_um < required_um);
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!(
            "no safe corridor near ({:.1}, {:.1}) µm",
            at[0], at[1]
        )),
        "{msg}"
    );
    assert!(
        msg.contains("passes") && msg.contains("44.00 µm is required"),
        "{msg}"
    );
    // No unrounded coordinate (more than one decimal) anywhere in it.
    assert!(
        !msg.split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .any(|t| t.split('.').nth(1).is_some_and(|d| d.len() > 2)),
        "{msg}"
    );
    // A stall where the path itself keeps the clearance reads as the box growth that failed.
    let other = TrajectoryError::CorridorBlocked {
        at: [604.166_666_666_666_6, 480.833_333_333_333_3],
        clearance_um: 46.022,
        required_um: 44.0,
        stall: CorridorStall::NoBoxFurther,
    };
    assert_eq!(
        other.to_string(),
        "no safe corridor near (604.2, 480.8) µm: no box keeping 44.00 µm from the obstacles \
         and the wall could be grown from the path there that reaches further along it (the \
         path itself keeps 46.02 µm there)"
    );
}
