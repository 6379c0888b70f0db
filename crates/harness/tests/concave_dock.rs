//! A concave obstacle perceived as such, end to end on the twin: three touching bars form a U
//! with the goal 160 µm inside it. The camera sees one blob; its outline (not its convex hull)
//! goes into the map, so the dock stays open, the goal is planned to and reached.

use helinav_core::Shape;
use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::scenario::Scenario;
use std::path::Path;

const U_DOCK: &str = r#"
name = "u-dock"
seed = 1
duration_s = 200.0
mode = "navigate"

[world]
obstacles = [
  { rect = { min = [900.0, 300.0], max = [940.0, 900.0] } },
  { rect = { min = [900.0, 300.0], max = [1300.0, 340.0] } },
  { rect = { min = [1260.0, 300.0], max = [1300.0, 900.0] } },
]

[task]
start = [150.0, 660.0]
start_heading_rad = 0.0
goal = [1100.0, 600.0]

[controller]
kind = "plos-pid-eso"

[camera]
sensor = "vision"
"#;

#[test]
fn a_goal_inside_a_u_dock_is_planned_and_reached() {
    let sc = Scenario::parse(U_DOCK, "u-dock.toml", Path::new(".")).unwrap();
    let r = run_scenario(&sc, &RunOptions::default()).unwrap();
    let m = &r.outcome.metrics;
    let nav = r.nav.as_ref().unwrap();
    assert!(
        m.reached_goal,
        "{:?} {:?}",
        m.failure,
        nav.mode_changes.last()
    );
    assert_eq!(m.collisions, 0);
    // The camera's map: the three bars blocked, the dock free in the inflated map along its
    // axis, from beyond the base's inflation (340 + 45 µm) out to the arms' tips.
    let (blocked, inflated) = nav.map.as_ref().unwrap();
    for c in [[920.0, 600.0], [1100.0, 320.0], [1280.0, 600.0]] {
        let (cc, rr) = blocked.cell_of_world(c).unwrap();
        assert!(
            blocked.is_blocked(cc, rr),
            "bar at {c:?} missing from the map"
        );
    }
    for y in (400..=880).step_by(20) {
        let (cc, rr) = inflated.cell_of_world([1100.0, y as f64]).unwrap();
        assert!(!inflated.is_blocked(cc, rr), "dock closed at y = {y}");
    }
    // The U was seen as one concave polygon that leaves the goal outside.
    let u = nav
        .track_events
        .iter()
        .filter_map(|e| e.shape.as_ref())
        .find(|s| s.bbox()[2] - s.bbox()[0] > 300.0)
        .expect("a track of the whole U");
    assert!(matches!(u, Shape::Polygon { .. }), "{u:?}");
    assert!(!u.contains([1100.0, 600.0]));
    assert!((u.signed_distance([1100.0, 600.0]) - 160.0).abs() < 5.0);
}
