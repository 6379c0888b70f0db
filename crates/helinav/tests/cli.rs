//! End-to-end tests of the `helinav` binary: exit codes (docs/design.md §5: 0 done, 1 task failed,
//! 2 bad input naming the file/key/line), the JSON documents' shapes, and that each command
//! does its job on real inputs (the bundled map, a Moving AI scenario file, a rendered frame,
//! the shipped scenarios).

use helinav_planning::benchmark_data::movingai_dir_or_skip;
use serde_json::Value;
use std::path::PathBuf;

mod common;
use common::{code, helinav, json, repo, stderr};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli", name)
}

#[test]
fn plan_on_the_bundled_map_gives_a_verified_trajectory() {
    let out = tmp("plan");
    // `plan` on dish.map from (150, 150) to (1600, 1150), then `extra`.
    let plan = |extra: &[&str]| {
        let base = [
            "plan",
            "--map",
            "maps/dish.map",
            "--cell-um",
            "10",
            "--start",
            "150,150",
            "--goal",
            "1600,1150",
        ];
        helinav(&[&base[..], extra].concat())
    };
    let o = plan(&["--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    let wp = v["waypoints"].as_array().unwrap();
    assert_eq!(wp.first().unwrap(), &serde_json::json!([150.0, 150.0]));
    assert_eq!(wp.last().unwrap(), &serde_json::json!([1600.0, 1150.0]));
    let boxes = v["boxes"].as_array().unwrap();
    let segments = v["segments"].as_array().unwrap();
    assert!(!boxes.is_empty());
    assert_eq!(boxes.len(), segments.len(), "one segment per box");
    let vmax = v["limits"]["speed_um_s"].as_f64().unwrap();
    let samples = v["samples"].as_array().unwrap();
    assert!(samples.len() > 100);
    for s in samples {
        let s: Vec<f64> = s
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(s.len(), 7, "[t, x, y, vx, vy, ax, ay]");
        assert!(s[3].hypot(s[4]) <= vmax * (1.0 + 1e-6));
        // Inside the 1761 × 1321 µm workspace of the map.
        assert!((0.0..=1760.0).contains(&s[1]) && (0.0..=1320.0).contains(&s[2]));
    }
    assert!(out.join("plan.png").is_file() && out.join("plan.svg").is_file());
    // Clarabel alone (`--qp-solver clarabel`) plans the same durations and nearly the same
    // curve: the lazy rounds may pick other constraint points for the two solvers (seen:
    // 3.0 µm apart at most along a 2668 µm trajectory, both verified); an unknown solver is
    // refused by name.
    let run = |solver: &str| plan(&["--json", "--qp-solver", solver]);
    let c = run("clarabel");
    assert_eq!(code(&c), 0, "{}", stderr(&c));
    let vc = json(&c);
    let sc = vc["samples"].as_array().unwrap();
    assert_eq!(sc.len(), samples.len());
    for (a, b) in samples.iter().zip(sc) {
        let f = |s: &serde_json::Value, k: usize| s[k].as_f64().unwrap();
        assert_eq!(f(a, 0), f(b, 0), "sample times");
        let d = (f(a, 1) - f(b, 1)).hypot(f(a, 2) - f(b, 2));
        assert!(d < 5.0, "t = {}: banded and clarabel {d} µm apart", f(a, 0));
    }
    let bad = run("osqp");
    assert_eq!(code(&bad), 2);
    assert!(stderr(&bad).contains("--qp-solver"), "{}", stderr(&bad));
}

#[test]
fn plan_reports_bad_input_by_name() {
    // Start inside the disc obstacle of dish.map, near (500, 500).
    let o = helinav(&[
        "plan",
        "--map",
        "maps/dish.map",
        "--cell-um",
        "10",
        "--start",
        "500,500",
        "--goal",
        "1600,1150",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("start"), "{}", stderr(&o));
    // Off the map.
    let o = helinav(&[
        "plan",
        "--map",
        "maps/dish.map",
        "--cell-um",
        "10",
        "--start",
        "150,150",
        "--goal",
        "5000,1150",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("goal"), "{}", stderr(&o));
    // A malformed map names its line.
    let d = tmp("badmap");
    let bad = d.join("bad.map");
    std::fs::write(&bad, "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n").unwrap();
    let o = helinav(&[
        "plan",
        "--map",
        bad.to_str().unwrap(),
        "--start",
        "0.5,0.5",
        "--goal",
        "2.5,0.5",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("bad.map:6"), "{}", stderr(&o));
    // A missing file.
    let o = helinav(&[
        "plan",
        "--map",
        "maps/none.map",
        "--start",
        "1,1",
        "--goal",
        "2,2",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("maps/none.map"), "{}", stderr(&o));
}

#[test]
fn plan_without_a_path_exits_1() {
    let d = tmp("walled");
    let m = d.join("walled.map");
    // A full wall down the middle column.
    let mut text = String::from("type octile\nheight 20\nwidth 21\nmap\n");
    for _ in 0..20 {
        text.push_str(&format!("{}@{}\n", ".".repeat(10), ".".repeat(10)));
    }
    std::fs::write(&m, text).unwrap();
    let o = helinav(&[
        "plan",
        "--map",
        m.to_str().unwrap(),
        "--cell-um",
        "100",
        "--inflate-um",
        "20",
        "--start",
        "150,1000",
        "--goal",
        "1950,1000",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("no path"), "{}", stderr(&o));
}

#[test]
fn gridbench_matches_the_moving_ai_optima() {
    let Some(data) = movingai_dir_or_skip("cli test gridbench_matches_the_moving_ai_optima") else {
        return;
    };
    let map = data.join("arena.map");
    let scen = data.join("arena.map.scen");
    let o = helinav(&[
        "gridbench",
        map.to_str().unwrap(),
        scen.to_str().unwrap(),
        "--planner",
        "all",
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    // Independent truth: the optimal lengths of the scenario file itself.
    let text = std::fs::read_to_string(&scen).unwrap();
    let optimal: Vec<f64> = text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split('\t').nth(8).unwrap().trim().parse().unwrap())
        .collect();
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 3 * optimal.len());
    for r in results {
        let i = r["index"].as_u64().unwrap() as usize;
        let len = r["length"].as_f64().unwrap();
        let opt = optimal[i];
        assert!(
            (len - opt).abs() <= f64::max(1e-4, 5e-6 * opt),
            "{} on line {i}: {len} vs optimum {opt}",
            r["planner"]
        );
    }
    for p in ["astar", "jps", "jps-block"] {
        assert!(v["totals"][p]["expanded"].as_u64().is_some(), "totals.{p}");
    }
}

#[test]
fn locate_finds_the_rendered_robot() {
    let truth: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("crates/vision/tests/fixtures/truth.json")).unwrap(),
    )
    .unwrap();
    let t = &truth[0];
    let frame = repo()
        .join("crates/vision/tests/fixtures")
        .join(t["file"].as_str().unwrap());
    let o = helinav(&["locate", frame.to_str().unwrap(), "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    let r = &v["robot"];
    assert!((r["u"].as_f64().unwrap() - t["u"].as_f64().unwrap()).abs() < 0.1);
    assert!((r["v"].as_f64().unwrap() - t["v"].as_f64().unwrap()).abs() < 0.1);
    assert!(v["obstacles"].is_array());
    // Not an image.
    let o = helinav(&["locate", "README.md"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("README.md"), "{}", stderr(&o));
}

#[test]
fn simulate_names_the_bad_key_and_line() {
    let d = tmp("badscen");
    let f = d.join("bad.toml");
    std::fs::write(
        &f,
        "name = \"bad\"\nmode = \"follow\"\n\n[robot]\nlength_um = -3.0\n",
    )
    .unwrap();
    let o = helinav(&["simulate", f.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:5") && e.contains("robot.length_um"),
        "{e}"
    );
    std::fs::write(&f, "name = \"bad\"\n[robot]\nlenght_um = 75.0\n").unwrap();
    let o = helinav(&["simulate", f.to_str().unwrap()]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("lenght_um"), "{}", stderr(&o));
}

#[test]
fn simulate_and_montecarlo_follow_the_line() {
    let out = tmp("sim");
    let o = helinav(&[
        "simulate",
        "scenarios/line.toml",
        "--sensor",
        "ideal",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let m = json(&o);
    for key in [
        "mean_error_um",
        "steady_error_um",
        "steady_heading_error_rad",
        "max_error_um",
        "collisions",
        "min_clearance_um",
        "reached_goal",
        "time_s",
        "path_length_um",
        "emergencies",
        "replans",
        "saturation_frames",
        "frame_compute_p50_ms",
        "frame_compute_p99_ms",
    ] {
        assert!(m.get(key).is_some(), "metrics.{key}");
    }
    assert_eq!(m["reached_goal"], Value::Bool(true));
    assert_eq!(m["collisions"].as_u64(), Some(0));
    // The robot starts 30 µm off the line and must converge to a few µm.
    assert!(m["steady_error_um"].as_f64().unwrap() < 5.0, "{m}");
    for f in ["metrics.json", "log.csv", "trajectory.png", "errors.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }

    let o = helinav(&[
        "montecarlo",
        "scenarios/line.toml",
        "--runs",
        "3",
        "--sensor",
        "ideal",
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["runs"].as_u64(), Some(3));
    assert_eq!(s["reached"].as_u64(), Some(3));
    assert_eq!(s["collision_runs"].as_u64(), Some(0));
    let e = &s["mean_error_um"];
    let (mean, p50, max) = (
        e["mean"].as_f64().unwrap(),
        e["p50"].as_f64().unwrap(),
        e["max"].as_f64().unwrap(),
    );
    assert!(p50 <= max && mean <= max && mean > 0.0);
    let o = helinav(&["montecarlo", "scenarios/line.toml", "--runs", "0"]);
    assert_eq!(code(&o), 2);
}

#[test]
fn compare_runs_every_controller_and_exits_1_when_one_fails() {
    // A 300 µm line, start 10 µm off it, ideal sensor.
    let d = tmp("compare");
    let f = d.join("short.toml");
    let scenario = |duration: f64| {
        format!(
            "name = \"short\"\nseed = 3\nduration_s = {duration}\nmode = \"follow\"\n\n[task]\n\
             start = [200.0, 650.0]\nreference = {{ polyline = [[200.0, 660.0], [500.0, 660.0]] }}\n\n\
             [camera]\nsensor = \"ideal\"\n"
        )
    };
    // Writes the scenario with `duration` s, runs compare into `d/out`, with `--json`.
    let compare = |duration: f64, out: &str| {
        std::fs::write(&f, scenario(duration)).unwrap();
        let out = d.join(out);
        let o = helinav(&[
            "compare",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        (o, out)
    };
    let (o, out) = compare(40.0, "ok");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let doc = json(&o);
    let results = doc["results"].as_array().unwrap();
    let names: Vec<&str> = results
        .iter()
        .map(|m| m["controller"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "plos",
            "pid",
            "plos-pid",
            "plos-pid-esoh",
            "plos-pid-eso",
            "ilos"
        ]
    );
    for m in results {
        assert_eq!(m["reached_goal"], Value::Bool(true), "{m}");
    }
    for f in ["compare.json", "compare.md", "trajectory.png", "errors.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // 5 s cannot cover 300 µm at ≈ 20 µm/s: every controller fails, the outputs are still
    // written, and the exit code says so.
    let (o, out) = compare(5.0, "short");
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("task failed"), "{}", stderr(&o));
    assert!(out.join("compare.json").is_file());
}
