//! The navigation's mode transitions on whole twin runs: the demo goes track → replan → track
//! (an obstacle seen far ahead) and track → emergency → rejoin → track (one that pops up inside
//! the emergency horizon); a second pop-up during an emergency is avoided; a crossing mover is
//! waited for; the robot never touches anything.

use helinav_harness::{RunOptions, RunResult, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_supervisor::navigate::NavMode;
use std::path::PathBuf;

fn scenario(name: &str) -> Scenario {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "..", "scenarios", name]
        .iter()
        .collect();
    Scenario::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn run(sc: &Scenario) -> RunResult {
    run_scenario(sc, &RunOptions::default()).unwrap()
}

/// The mode changes as (time, mode, reason).
fn modes(r: &RunResult) -> Vec<(f64, NavMode, String)> {
    r.nav.as_ref().unwrap().mode_changes.clone()
}

/// Index of the first change to `mode` at or after `from`.
fn find(m: &[(f64, NavMode, String)], mode: NavMode, from: usize) -> Option<usize> {
    (from..m.len()).find(|&k| m[k].1 == mode)
}

#[test]
fn the_demo_replans_for_the_far_obstacle_and_makes_an_emergency_for_the_near_one() {
    let sc = scenario("demo.toml");
    let r = run(&sc);
    let m = modes(&r);
    let metrics = &r.outcome.metrics;
    assert!(metrics.reached_goal, "{m:?}");
    assert_eq!(metrics.collisions, 0, "{m:?}");
    // The first pop-up (44 s) is seen beyond the emergency horizon: a global replan beside
    // the loop, then tracking again.
    let rp = find(&m, NavMode::Replan, 0).expect("a replan");
    assert!(m[rp].0 >= sc.world.events[0].at_s, "{m:?}");
    assert_eq!(m[rp + 1].1, NavMode::Track, "{m:?}");
    assert_eq!(m[rp + 1].2, "replan adopted", "{m:?}");
    // The second (72 s) pops up inside it: IAPF, past the obstacle, back on the path.
    let em = find(&m, NavMode::Emergency, rp).expect("an emergency");
    assert!(m[em].0 >= sc.world.events[1].at_s, "{m:?}");
    assert_eq!(
        m[em + 1..em + 3].iter().map(|x| x.1).collect::<Vec<_>>(),
        [NavMode::Rejoin, NavMode::Track],
        "{m:?}"
    );
    assert_eq!(m.last().unwrap().1, NavMode::Arrived);
    assert_eq!((metrics.emergencies, metrics.replans), (1, 1), "{m:?}");
}

#[test]
fn a_second_popup_on_the_local_path_is_avoided() {
    // popup.toml's pop-up at 28 s starts an emergency; a second one appears at 36 s on the
    // local path (the reproduction in shared/cases/navigation/popup-second.toml): the local
    // path is planned again around both, and nothing is touched.
    let mut sc = scenario("popup.toml");
    let mut second = sc.world.events[0].clone();
    second.at_s = 36.0;
    second.circle = Some(helinav_scenario::scenario::CircleSpec {
        center: [800.0, 545.0],
        radius: 35.0,
    });
    sc.world.events.push(second);
    let r = run(&sc);
    let m = modes(&r);
    let metrics = &r.outcome.metrics;
    assert!(metrics.reached_goal, "{m:?}");
    assert_eq!(metrics.collisions, 0, "{m:?}");
    let nav = r.nav.as_ref().unwrap();
    // The second pop-up entered the map during the emergency and the local path was planned
    // again after it.
    assert!(
        nav.local_paths.iter().any(|x| x.0 > 36.0),
        "no local path after the second pop-up: {m:?}"
    );
}

#[test]
fn a_crossing_mover_is_waited_for_without_an_emergency() {
    let r = run(&scenario("moving.toml"));
    let m = modes(&r);
    let metrics = &r.outcome.metrics;
    assert!(metrics.reached_goal, "{m:?}");
    assert_eq!(metrics.collisions, 0, "{m:?}");
    let y = find(&m, NavMode::Yield, 0).expect("the robot yields to the mover");
    assert_eq!(m[y + 1].1, NavMode::Track, "{m:?}");
    assert_eq!(m[y + 1].2, "the moving obstacle has passed", "{m:?}");
    let nav = metrics.navigation.as_ref().unwrap();
    assert!(nav.yield_s > 0.0 && nav.emergency_s == 0.0, "{nav:?}");
}
