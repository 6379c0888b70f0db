//! Scenario parsing: every error path names the key and the line; unknown keys are rejected;
//! the shipped scenarios load; relative map paths resolve against the scenario file.

use helinav_scenario::scenario::{ReferenceSpec, Scenario, ScenarioError};
use std::path::Path;

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::parse(text, "test.toml", Path::new("/base"))
}

const GOOD: &str = r#"name = "t"
mode = "follow"

[task]
start = [100.0, 100.0]
reference = { polyline = [[100.0, 110.0], [900.0, 110.0]] }
"#;

fn err(text: &str) -> ScenarioError {
    match parse(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn minimal_file_takes_defaults() {
    let s = parse(GOOD).unwrap();
    assert_eq!(s.seed, 1);
    assert_eq!(s.duration_s, 120.0);
    assert_eq!(s.robot.length_um, 75.0);
    assert_eq!(s.planner.nominal_hz, 8.0);
    assert!(matches!(s.task.reference, Some(ReferenceSpec::Polyline(_))));
}

#[test]
fn unknown_top_level_key_names_key_and_line() {
    let e = err(&format!("{GOOD}bogus = 3\n"));
    assert_eq!(e.line, Some(7), "{e}");
    assert!(e.message.contains("bogus"), "{e}");
    assert!(e.to_string().starts_with("test.toml:7:"), "{e}");
}

#[test]
fn unknown_key_in_a_section_names_key_and_line() {
    let e = err(&format!(
        "{GOOD}\n[robot]\nlength_um = 75.0\nlenght_um = 3.0\n"
    ));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(e.message.contains("lenght_um"), "{e}");
    let e = err(&format!("{GOOD}\n[supervisor]\nwatchdog = 1.0\n"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("watchdog"), "{e}");
}

#[test]
fn unknown_key_inside_an_inline_shape() {
    let e = err(&format!(
        "{GOOD}\n[world]\nobstacles = [\n  {{ circle = {{ center = [1.0, 2.0], radius = 3.0, colour = 1 }} }},\n]\n"
    ));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(e.message.contains("colour"), "{e}");
}

#[test]
fn wrong_type_names_key_and_line() {
    let e = err("name = \"t\"\nseed = \"one\"\n");
    assert_eq!(e.line, Some(2), "{e}");
    assert_eq!(e.key.as_deref(), Some("seed"), "{e}");
}

#[test]
fn syntax_error_names_line() {
    let e = err("name = \"t\"\n[task\nstart = [1.0, 2.0]\n");
    assert_eq!(e.line, Some(2), "{e}");
}

#[test]
fn nan_and_inf_are_rejected_with_key_and_line() {
    let e = err(&format!("{GOOD}\n[robot]\nlength_um = nan\n"));
    assert_eq!(e.key.as_deref(), Some("robot.length_um"), "{e}");
    assert_eq!(e.line, Some(9), "{e}");
    let e = err(&GOOD.replace("[100.0, 100.0]", "[100.0, inf]"));
    assert_eq!(e.key.as_deref(), Some("task.start[1]"), "{e}");
    assert_eq!(e.line, Some(5), "{e}");
}

#[test]
fn negative_sizes_are_rejected_with_key_and_line() {
    let e = err(&format!("{GOOD}\n[robot]\nwidth_um = -31.0\n"));
    assert_eq!(e.key.as_deref(), Some("robot.width_um"), "{e}");
    assert_eq!(e.line, Some(9), "{e}");
    let e = err(&format!("{GOOD}\n[world]\nwidth_um = -5.0\n"));
    assert_eq!(e.key.as_deref(), Some("world.width_um"), "{e}");
    assert_eq!(e.line, Some(9), "{e}");
    let e = err(&format!(
        "{GOOD}\n[world]\nobstacles = [\n  {{ circle = {{ center = [1.0, 2.0], radius = -3.0 }} }},\n]\n"
    ));
    assert_eq!(e.key.as_deref(), Some("world.obstacles[0]"), "{e}");
    assert_eq!(e.line, Some(10), "{e}");
    let e = err(
        "name = \"t\"\nduration_s = -1.0\n[task]\nreference = { polyline = [[1.0, 1.0], [2.0, 1.0]] }\n",
    );
    assert_eq!(e.key.as_deref(), Some("duration_s"), "{e}");
    assert_eq!(e.line, Some(2), "{e}");
}

#[test]
fn task_errors() {
    // Start outside the workspace.
    let e = err(&GOOD.replace("[100.0, 100.0]", "[100.0, 5000.0]"));
    assert_eq!(e.key.as_deref(), Some("task.start[1]"), "{e}");
    assert_eq!(e.line, Some(5), "{e}");
    // Follow mode without a reference.
    let e = err("name = \"t\"\n[task]\nstart = [1.0, 1.0]\n");
    assert_eq!(e.key.as_deref(), Some("task.reference"), "{e}");
    // A one-point polyline.
    let e = err(&GOOD.replace("[[100.0, 110.0], [900.0, 110.0]]", "[[100.0, 110.0]]"));
    assert_eq!(e.key.as_deref(), Some("task.reference.polyline"), "{e}");
    assert_eq!(e.line, Some(6), "{e}");
    // A sine that leaves the workspace.
    let e = err(
        "[task]\nreference = { sine = { from = [100.0, 50.0], to = [900.0, 50.0], amplitude_um = 100.0, periods = 2.0 } }\n",
    );
    assert_eq!(
        e.key.as_deref(),
        Some("task.reference.sine.amplitude_um"),
        "{e}"
    );
    assert_eq!(e.line, Some(2), "{e}");
    // Unknown reference kind.
    let e = err("[task]\nreference = { spiral = 3 }\n");
    assert_eq!(e.line, Some(2), "{e}");
    // Unknown mode.
    let e = err("mode = \"wander\"\n");
    assert_eq!(e.line, Some(1), "{e}");
    assert_eq!(e.key.as_deref(), Some("mode"), "{e}");
}

#[test]
fn event_needs_exactly_one_shape() {
    let e = err(&format!(
        "{GOOD}\n[world]\nevents = [\n  {{ at_s = 3.0, velocity_um_s = [1.0, 0.0] }},\n]\n"
    ));
    assert_eq!(e.key.as_deref(), Some("world.events[0]"), "{e}");
    assert_eq!(e.line, Some(10), "{e}");
}

#[test]
fn relative_map_path_resolves_against_the_scenario_file() {
    let s = parse(&format!(
        "{GOOD}\n[world]\nmap = {{ file = \"maps/dish.map\", cell_um = 10.0 }}\n"
    ))
    .unwrap();
    assert_eq!(s.map_path().unwrap(), Path::new("/base/maps/dish.map"));
    let e = err(&format!(
        "{GOOD}\n[world]\nmap = {{ file = \"maps/dish.map\", cell_um = 0.0 }}\n"
    ));
    assert_eq!(e.key.as_deref(), Some("world.map.cell_um"), "{e}");
    assert_eq!(e.line, Some(9), "{e}");
}

#[test]
fn sine_reference_samples_two_periods() {
    let s =
        Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/curve.toml"))
            .unwrap();
    let p = s.reference_polyline();
    let first = p[0];
    let last = *p.last().unwrap();
    assert!((first[0] - 200.0).abs() < 1e-9 && (first[1] - 660.0).abs() < 1e-9);
    assert!((last[0] - 1600.0).abs() < 1e-9 && (last[1] - 660.0).abs() < 1e-6);
    // Two periods: four lobes of alternating side (up, down, up, down).
    let mut lobes: Vec<f64> = Vec::new();
    for q in &p {
        let d = q[1] - 660.0;
        if d.abs() > 1.0 && lobes.last().is_none_or(|l| l.signum() != d.signum()) {
            lobes.push(d.signum());
        }
    }
    assert_eq!(lobes, vec![1.0, -1.0, 1.0, -1.0]);
    let top = p.iter().map(|q| q[1]).fold(f64::MIN, f64::max);
    assert!((top - 810.0).abs() < 0.01, "{top}");
}

#[test]
fn shipped_scenarios_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 2);
}

#[test]
fn the_printed_defaults_name_every_derived_key_and_its_source() {
    let derived = helinav_scenario::scenario::derived_keys();
    assert!(derived.contains(&("controller.latency_frames", "camera.latency_frames")));
    assert_eq!(derived.len(), 6, "{derived:?}");
    let text = Scenario::defaults_toml().unwrap();
    let header: String = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#'))
        .collect();
    for (key, source) in derived {
        assert!(header.contains(&format!("{key} to {source}")), "{header}");
    }
}

#[test]
fn a_derived_key_out_of_range_is_reported_under_the_key_it_came_from() {
    // controller.latency_frames is not written: it takes camera.latency_frames, so an
    // error on it names the camera key the file wrote.
    // camera.latency_frames accepts up to 100 frames, the controller up to 30.
    let e = err(&format!("{GOOD}[camera]\nlatency_frames = 50\n"));
    assert_eq!(e.key.as_deref(), Some("camera.latency_frames"), "{e}");
    assert!(e.message.contains("30"), "{e}");
}

#[test]
fn event_triggers_are_checked_and_named() {
    let ok = parse(&format!(
        "{GOOD}\n[world]\nevents = [\n  {{ at_s = 2.0, when_robot_within_um = 80.0, circle = {{ center = [500.0, 500.0], radius = 30.0 }} }},\n  {{ at_s = 2.0, when_robot_within_um = 60.0, after_event = 0, circle = {{ center = [700.0, 500.0], radius = 30.0 }} }},\n]\n"
    ))
    .unwrap();
    assert!(ok.world.events.iter().all(|e| e.is_triggered()));
    assert_eq!(ok.world.events[1].after_event, Some(0));
    for (bad, key) in [
        (
            "when_robot_within_um = 0.0, ",
            "world.events[0].when_robot_within_um",
        ),
        (
            "when_robot_within_um = -5.0, ",
            "world.events[0].when_robot_within_um",
        ),
        (
            "when_robot_within_um = nan, ",
            "world.events[0].when_robot_within_um",
        ),
        ("after_event = 0, ", "world.events[0].after_event"),
        ("after_event = 3, ", "world.events[0].after_event"),
    ] {
        let e = err(&format!(
            "{GOOD}\n[world]\nevents = [\n  {{ at_s = 2.0, {bad}circle = {{ center = [500.0, 500.0], radius = 30.0 }} }},\n]\n"
        ));
        assert_eq!(e.key.as_deref(), Some(key), "{bad}: {e}");
        assert_eq!(e.line, Some(10), "{bad}: {e}");
    }
}

#[test]
fn absurd_shapes_and_workspaces_are_refused_with_their_key() {
    for (world, key, what) in [
        (
            "obstacles = [ { polygon = { vertices = [[0.0, 0.0], [100.0, 100.0], [200.0, 200.0]] } } ]",
            "world.obstacles[0]",
            "no area",
        ),
        (
            "obstacles = [ { polygon = { vertices = [[10.0, 10.0], [10.0, 10.0], [10.0, 10.0]] } } ]",
            "world.obstacles[0]",
            "no area",
        ),
        (
            "obstacles = [ { circle = { center = [500.0, 500.0], radius = 1e300 } } ]",
            "world.obstacles[0]",
            "µm",
        ),
        (
            "obstacles = [ { rect = { min = [0.0, 0.0], max = [1e9, 10.0] } } ]",
            "world.obstacles[0]",
            "µm",
        ),
        (
            "events = [ { at_s = 1.0, circle = { center = [500.0, 500.0], radius = 1e300 } } ]",
            "world.events[0]",
            "µm",
        ),
        (
            "events = [ { at_s = 1.0, polygon = { vertices = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]] } } ]",
            "world.events[0]",
            "no area",
        ),
        ("width_um = 1e12", "world.width_um", "100000"),
        ("height_um = 1e12", "world.height_um", "100000"),
    ] {
        let e = err(&format!("{GOOD}\n[world]\n{world}\n"));
        assert_eq!(e.key.as_deref(), Some(key), "{world}: {e}");
        assert!(e.to_string().contains(what), "{world}: {e}");
    }
    // A concave polygon and a shape partly outside the dish are fine.
    parse(&format!(
        "{GOOD}\n[world]\nobstacles = [ {{ polygon = {{ vertices = [[0.0, 0.0], [200.0, 0.0], [100.0, 50.0], [200.0, 100.0], [0.0, 100.0]] }} }}, {{ circle = {{ center = [-50.0, 300.0], radius = 80.0 }} }} ]\n"
    ))
    .unwrap();
}
