//! Navigation on the twin, end to end: the shipped navigation scenarios reach their goals (or,
//! for plain APF in the trap, stop safely with the reason), the runs are repeatable, and no
//! decision depends on the twin's truth.

use helinav_harness::twin_rig::{TwinRig, TwinTruth, twin_config};
use helinav_harness::{RunOptions, RunResult, run_scenario};
use helinav_scenario::scenario::Scenario;
use helinav_supervisor::LoopParts;
use helinav_supervisor::navigate::NavMode;
use helinav_supervisor::navigate::NavSettings;
use helinav_supervisor::navigate::nav_loop::run_navigation;
use helinav_supervisor::{TruthProbe, TruthSample};
use helinav_twin::Twin;
use std::path::{Path, PathBuf};

fn scenario(name: &str) -> Scenario {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "..", "scenarios", name]
        .iter()
        .collect();
    Scenario::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn run(sc: &Scenario) -> RunResult {
    run_scenario(
        sc,
        &RunOptions {
            keep_log: true,
            ..Default::default()
        },
    )
    .unwrap()
}

fn summary(r: &RunResult) -> String {
    let m = &r.outcome.metrics;
    let nav = r.nav.as_ref().unwrap();
    format!(
        "{}: reached {} collisions {} mean {:.2} µm emergencies {} replans {} failure {:?} modes {:?}",
        m.scenario,
        m.reached_goal,
        m.collisions,
        m.mean_error_um,
        m.emergencies,
        m.replans,
        m.failure,
        nav.mode_changes
            .iter()
            .map(|(t, m, w)| format!("{t:.1} {} ({w})", m.as_str()))
            .collect::<Vec<_>>()
    )
}

#[test]
fn static_map_is_planned_from_the_camera_and_reached() {
    let r = run(&scenario("static-map.toml"));
    eprintln!("{}", summary(&r));
    let m = &r.outcome.metrics;
    assert!(m.reached_goal, "{}", summary(&r));
    assert_eq!(m.collisions, 0);
    // Every static obstacle of the scenario is in the map the camera built.
    let nav = r.nav.as_ref().unwrap();
    let (blocked, _) = nav.map.as_ref().unwrap();
    for s in &r.scenario.world.obstacles {
        let b = s.bbox();
        let c = [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])];
        let (cc, rr) = blocked.cell_of_world(c).unwrap();
        assert!(
            blocked.is_blocked(cc, rr),
            "obstacle at {c:?} missing from the map"
        );
    }
    assert!(m.mean_error_um <= 3.6, "mean {}", m.mean_error_um);
    assert_eq!(nav.plans.len(), 1 + m.replans as usize);
}

#[test]
fn popup_obstacle_is_seen_and_avoided_by_an_emergency() {
    let r = run(&scenario("popup.toml"));
    eprintln!("{}", summary(&r));
    let m = &r.outcome.metrics;
    assert!(m.reached_goal, "{}", summary(&r));
    assert_eq!(m.collisions, 0);
    assert!(m.emergencies >= 1);
    assert!(m.mean_error_um <= 6.1, "mean {}", m.mean_error_um);
    let nav = m.navigation.as_ref().unwrap();
    // The pop-up is in the world model within 15 frames (0.5 s) of appearing.
    let lat = nav.detection_latency_s.expect("the pop-up was detected");
    assert!(lat.max <= 0.5, "detection latency {:?}", lat);
    let modes: Vec<NavMode> = r
        .nav
        .as_ref()
        .unwrap()
        .mode_changes
        .iter()
        .map(|x| x.1)
        .collect();
    let e = modes.iter().position(|&m| m == NavMode::Emergency).unwrap();
    assert!(modes[e..].contains(&NavMode::Rejoin), "{modes:?}");
}

#[test]
fn an_emergency_next_to_the_obstacle_keeps_the_body_clear() {
    // The demo with its first pop-up at 46 s instead of 44 s (and without its second): seen
    // inside the emergency horizon, it is avoided by an emergency that passes close to it. A
    // local path used to clear only half the body length (no room for the tracking error),
    // and the robot's nose brushed the obstacle for 55 frames at 81 s.
    let mut sc = scenario("demo.toml");
    assert_eq!(
        (sc.world.events[0].at_s, sc.world.events[1].at_s),
        (44.0, 72.0),
        "the demo's pop-ups moved: update this test"
    );
    sc.world.events[0].at_s = 46.0;
    sc.world.events.remove(1);
    let r = run(&sc);
    eprintln!("{}", summary(&r));
    let m = &r.outcome.metrics;
    assert!(m.reached_goal, "{}", summary(&r));
    assert_eq!(m.collisions, 0, "{}", summary(&r));
    assert!(m.emergencies >= 1, "{}", summary(&r));
    let clear = m.min_clearance_um.expect("obstacles near the track");
    assert!(clear > 0.0, "min clearance {clear} µm");
}

#[test]
fn moving_obstacle_is_avoided() {
    let r = run(&scenario("moving.toml"));
    eprintln!("{}", summary(&r));
    let m = &r.outcome.metrics;
    assert!(m.reached_goal, "{}", summary(&r));
    assert_eq!(m.collisions, 0);
}

#[test]
fn iapf_escapes_the_trap_and_plain_apf_hands_over_to_a_global_replan() {
    let sc = scenario("trap.toml");
    let r = run(&sc);
    eprintln!("{}", summary(&r));
    assert!(r.outcome.metrics.reached_goal, "{}", summary(&r));
    assert_eq!(r.outcome.metrics.collisions, 0);
    assert_eq!(r.outcome.metrics.replans, 0, "IAPF alone gets through");
    // Plain APF is stuck in the trap's local minimum: the emergency hands over to a global
    // replan from where the robot stands (SPEC §3.10), which plans around the trap.
    let mut apf = sc.clone();
    apf.replanner.kind = helinav_planning::iapf::LocalPlannerKind::Apf;
    let a = run(&apf);
    eprintln!("{}", summary(&a));
    let m = &a.outcome.metrics;
    assert!(m.reached_goal, "{}", summary(&a));
    assert_eq!(m.collisions, 0);
    let nav = a.nav.as_ref().unwrap();
    let stuck = nav
        .local_paths
        .iter()
        .any(|(_, _, o)| !matches!(o, helinav_planning::iapf::LocalOutcome::Reached));
    assert!(
        stuck,
        "APF's local path must not reach its target in the trap"
    );
    let modes: Vec<(NavMode, &str)> = nav
        .mode_changes
        .iter()
        .map(|(_, m, w)| (*m, w.as_str()))
        .collect();
    let e = modes
        .iter()
        .position(|x| x.0 == NavMode::Emergency)
        .expect("an emergency");
    assert_eq!(
        modes.get(e + 1),
        Some(&(NavMode::Track, "replan adopted")),
        "{modes:?}"
    );
}

#[test]
fn same_seed_same_navigation_run() {
    let sc = scenario("popup.toml");
    let a = run(&sc);
    let b = run(&sc);
    assert_eq!(
        a.outcome.metrics.without_timing(),
        b.outcome.metrics.without_timing()
    );
    let cur = |r: &RunResult| -> Vec<Vec<f64>> {
        r.outcome.log.iter().map(|x| x.currents_a.clone()).collect()
    };
    assert_eq!(cur(&a), cur(&b));
}

/// A probe that lies: every truth it reports is displaced and flagged as a collision. If
/// anything above the Plant boundary read the probe, the commands would differ.
struct LyingProbe(TwinTruth);

impl TruthProbe<TwinRig> for LyingProbe {
    fn sample(&mut self, rig: &TwinRig) -> TruthSample {
        let mut s = self.0.sample(rig);
        s.position_um = [s.position_um[0] + 300.0, s.position_um[1] - 200.0];
        s.course_um_s = [-s.course_um_s[1], s.course_um_s[0]];
        s.collision = true;
        s.clearance_um = 0.0;
        s
    }
}

#[test]
fn no_decision_reads_the_truth() {
    let sc = scenario("popup.toml");
    let go = |probe: &mut dyn TruthProbe<TwinRig>| {
        let cfg = twin_config(&sc, sc.seed).unwrap();
        let mut twin = TwinRig(Twin::new(cfg).unwrap());
        let mut parts = LoopParts::from_scenario(&sc).unwrap();
        let mut s = NavSettings::from_scenario(&sc, true).unwrap();
        s.core.duration_s = 40.0;
        run_navigation(
            &mut twin,
            probe,
            &mut parts.tracker,
            parts.controller.as_mut(),
            &parts.coils,
            &s,
        )
        .unwrap()
    };
    let honest = go(&mut TwinTruth::new());
    let lied = go(&mut LyingProbe(TwinTruth::new()));
    assert!(
        !honest.record.local_paths.is_empty(),
        "the run must include the emergency"
    );
    assert_eq!(honest.log.len(), lied.log.len());
    for (a, b) in honest.log.iter().zip(&lied.log) {
        assert_eq!(a.mode, b.mode, "t = {}", a.t_s);
        assert_eq!(a.currents_a, b.currents_a, "t = {}", a.t_s);
        assert_eq!(a.est_um, b.est_um, "t = {}", a.t_s);
    }
    // The lie did reach the metrics (the probe is read), just nothing else.
    assert!(lied.metrics.collisions > 0 && honest.metrics.collisions == 0);
    let _ = Path::new(".");
}

#[test]
fn a_replan_from_the_moving_state_is_continuous_and_avoids_the_new_obstacle() {
    use helinav_core::Shape;
    use helinav_planning::world_model::{WorldConfig, WorldModel};
    use helinav_trajectory::{State, TrajectoryPlanner, TrajectorySettings};
    let settings = TrajectorySettings::default();
    let mut world = WorldModel::new(WorldConfig {
        width_um: 1200.0,
        height_um: 800.0,
        cell_um: 5.0,
        inflation_radius_um: settings.inflation_radius_um,
        distance_cap_um: 120.0,
    })
    .unwrap();
    world
        .add_obstacle(
            1,
            &Shape::Circle {
                center: [400.0, 250.0],
                radius: 80.0,
            },
        )
        .unwrap();
    let plan = |w: &WorldModel, start: State| {
        TrajectoryPlanner::new(w.blocked(), &w.shapes(), settings.clone())
            .unwrap()
            .plan_on(w.inflated(), start, [1100.0, 400.0])
            .unwrap()
    };
    let first = plan(&world, State::rest([100.0, 400.0]));
    let t_mid = 0.35 * first.duration();
    let mid = first.eval(t_mid);
    assert!(
        mid.speed() > 5.0,
        "moving at the replan: {} µm/s",
        mid.speed()
    );
    // An obstacle appears on the rest of the path.
    let ahead = first.eval(0.7 * first.duration()).p;
    let popup = Shape::Circle {
        center: ahead,
        radius: 60.0,
    };
    world.add_obstacle(2, &popup).unwrap();
    let re = plan(&world, mid);
    let st = re.eval(0.0);
    for (a, b, what) in [(st.p, mid.p, "p"), (st.v, mid.v, "v"), (st.a, mid.a, "a")] {
        assert!(
            (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6,
            "{what}: {a:?} vs {b:?}"
        );
    }
    // The replan keeps its clearance from both obstacles, sampled every 10 ms.
    let need = settings.required_clearance_um() - 1e-6;
    for [t, x, y, ..] in re.samples(0.01) {
        for s in world.shapes() {
            let d = s.signed_distance([x, y]);
            assert!(d >= need, "t = {t}: {d} µm from {s:?}");
        }
    }
}
