//! Collision onset: a follow run (no avoidance) along a line through an obstacle reports when and
//! where contact began and what was hit, checked against the geometry of the logged true poses.

use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_twin::Footprint;
use std::path::Path;

/// A 500 µm line through a circle (radius 40 µm at x = 450 µm); a decoy obstacle off the path
/// comes first in the list, so the one hit is `world.obstacles[1]`. Ideal sensor, no
/// disturbance.
const THROUGH: &str = r#"name = "through-an-obstacle"
seed = 3
duration_s = 30.0
mode = "follow"

[task]
start = [200.0, 660.0]
reference = { polyline = [[200.0, 660.0], [700.0, 660.0]] }

[world]
obstacles = [
  { circle = { center = [300.0, 1100.0], radius = 50.0 } },
  { circle = { center = [450.0, 660.0], radius = 40.0 } },
]

[disturbance]
scale = 0.0

[camera]
sensor = "ideal"
"#;

#[test]
fn first_contact_matches_the_geometry_of_the_logged_poses() {
    let sc = Scenario::parse(THROUGH, "through.toml", Path::new(".")).unwrap();
    let r = run_scenario(
        &sc,
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    assert!(m.collisions > 0, "the run was built to collide");
    let c = m.first_contact.as_ref().expect("first_contact present");
    // Independent truth: the first logged frame whose footprint overlaps an obstacle.
    let (l, w) = (sc.robot.length_um, sc.robot.width_um);
    let hits = |row: &helinav_supervisor::log::LogRow| {
        let fp = Footprint::new(row.true_um, row.true_heading_rad, l, w);
        sc.world.obstacles.iter().any(|s| fp.overlaps(s))
    };
    let k = r
        .outcome
        .log
        .iter()
        .position(hits)
        .expect("a logged contact");
    let row = &r.outcome.log[k];
    assert_eq!(c.t_s, row.t_s);
    assert_eq!([c.x_um, c.y_um], row.true_um);
    // Frames in contact = logged frames whose footprint overlaps (the same truth).
    let n = r.outcome.log.iter().filter(|x| hits(x)).count() as u64;
    assert_eq!(m.collisions, n);
    // The nose touches the circle at x = 450 − 40 − l/2; the first contact lies within one
    // frame's travel past that point (well under 10 µm at ≈ 20 µm/s).
    let touch = 450.0 - 40.0 - 0.5 * l;
    assert!(
        c.x_um >= touch - 1.0 && c.x_um < touch + 10.0,
        "x {} vs touch {touch}",
        c.x_um
    );
    let what = c.obstacle.as_deref().expect("obstacle named");
    assert!(what.starts_with("world.obstacles[1] (circle"), "{what}");
}

#[test]
fn a_clean_run_has_no_first_contact() {
    let text = THROUGH.replace(
        "[450.0, 660.0], radius = 40.0",
        "[450.0, 900.0], radius = 40.0",
    );
    let sc = Scenario::parse(&text, "clear.toml", Path::new(".")).unwrap();
    let r = run_scenario(&sc, &RunOptions::default()).unwrap();
    assert_eq!(r.outcome.metrics.collisions, 0);
    assert_eq!(r.outcome.metrics.first_contact, None);
}

/// A line that ends 11 µm short of the top wall (y ≈ 1321 µm): following it to its end pushes
/// the body (37.5 µm half-length) into the wall. No obstacle, ideal sensor, no disturbance.
const INTO_THE_WALL: &str = r#"name = "into-the-wall"
seed = 3
duration_s = 45.0
mode = "follow"

[task]
start = [400.0, 800.0]
reference = { polyline = [[400.0, 800.0], [400.0, 1310.0]] }

[disturbance]
scale = 0.0

[camera]
sensor = "ideal"
"#;

#[test]
fn a_run_pushed_into_the_wall_counts_wall_contact_frames_as_collisions() {
    let sc = Scenario::parse(INTO_THE_WALL, "wall.toml", Path::new(".")).unwrap();
    let h = sc.workspace_um()[1];
    assert!((h - 1321.0).abs() < 0.1, "the default dish: {h} µm");
    let r = run_scenario(
        &sc,
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap();
    let m = &r.outcome.metrics;
    assert!(
        m.wall_contact_frames > 0,
        "the run was built to reach the wall"
    );
    // No obstacle: every collision frame is a wall contact, and a run in contact has not
    // reached its goal cleanly.
    assert_eq!(m.collisions, m.wall_contact_frames);
    assert!(!m.reached_goal);
    let c = m.first_contact.as_ref().expect("first_contact present");
    assert_eq!(c.obstacle.as_deref(), Some("wall y = 1321 µm"));
    // Independent truth from the logged poses: a frame in contact has its footprint's top at
    // the wall (the twin held it there; no wobble without disturbance), and a frame whose
    // footprint keeps 0.1 µm from the wall is no contact.
    let (l, w) = (sc.robot.length_um, sc.robot.width_um);
    let gap = |row: &helinav_supervisor::log::LogRow| {
        h - Footprint::new(row.true_um, row.true_heading_rad, l, w).bbox()[3]
    };
    let log = &r.outcome.log;
    assert_eq!(
        log.iter().filter(|x| x.collision).count() as u64,
        m.collisions
    );
    for row in log {
        if row.collision {
            assert!(
                gap(row) < 1e-6,
                "t = {}: {} µm off the wall",
                row.t_s,
                gap(row)
            );
        } else {
            assert!(gap(row) > 0.1 || row.t_s > c.t_s, "t = {}", row.t_s);
        }
    }
    let first = log.iter().find(|x| x.collision).unwrap();
    assert_eq!((c.t_s, [c.x_um, c.y_um]), (first.t_s, first.true_um));
}
