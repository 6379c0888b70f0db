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
