//! `helinav bench` end to end on the lowest grade: its outputs exist and agree with each other
//! (bench.json's worlds, its summaries, summary.md, the exit code, the saved worlds), and bad
//! arguments exit 2 naming the flag.

use helinav_scenario::Scenario;
use serde_json::Value;

mod common;
use common::{code, helinav, stderr};

#[test]
fn three_worlds_of_grade_zero_give_consistent_outputs() {
    let out = common::tmp("bench", "g0");
    let o = helinav(&[
        "bench",
        "--worlds",
        "3",
        "--seed",
        "4",
        "--grades",
        "0",
        "--threads",
        "2",
        "--worst",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let c = code(&o);
    assert!(c == 0 || c == 1, "exit {c}: {}", stderr(&o));
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).unwrap()).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    let seeds: Vec<u64> = runs.iter().map(|r| r["seed"].as_u64().unwrap()).collect();
    assert_eq!(seeds, [4_000_000, 4_000_001, 4_000_002]);
    let mut feasible = 0;
    let mut reached = 0;
    let mut failures = 0;
    for r in runs {
        assert_eq!(r["grade"], 0);
        let ok = r["oracle"]["feasible"].as_bool().unwrap();
        feasible += u64::from(ok);
        let m = &r["measures"];
        let hit = r["outcome"] == "reached";
        reached += u64::from(ok && hit);
        let collisions = m["collision_frames"].as_u64().unwrap();
        failures += u64::from((ok && !hit) || collisions > 0);
        if hit {
            // A reached world: no collision, and it took at least the oracle's optimal time
            // along a path at least as long as the optimum (less the grid's resolution).
            assert_eq!(collisions, 0);
            assert!(m["time_ratio"].as_f64().unwrap() >= 1.0);
            assert!(m["path_ratio"].as_f64().unwrap() > 0.98);
        } else {
            assert!(r["reason"].is_string(), "a failure says why: {r}");
        }
        assert!(m["heading_reversals"].is_u64() && m["emergency_s"].as_f64().unwrap() >= 0.0);
    }
    assert_eq!(c == 1, failures > 0, "exit code against the failures");
    // The summaries: grade 0 and all, both with these counts.
    let sums = doc["summaries"].as_array().unwrap();
    assert_eq!(sums.len(), 2);
    for s in sums {
        assert_eq!(s["worlds"], 3);
        assert_eq!(s["feasible"], feasible);
        assert_eq!(s["reached"], reached);
    }
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        md.contains(&format!("| iapf | 0 | 3 | {feasible} | {reached} |")),
        "{md}"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("| iapf | all | 3 |"));
    assert!(out.join("success-vs-grade.png").is_file());
    // The two worst worlds, saved so that they re-run: they load as the scenarios that ran.
    let saved: Vec<_> = std::fs::read_dir(out.join("worlds"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    assert_eq!(saved.len(), 2);
    for p in saved {
        let sc = Scenario::load(&p).unwrap();
        let name = p.file_stem().unwrap().to_str().unwrap();
        assert_eq!(sc.name, name);
        assert!(runs.iter().any(|r| r["name"] == name));
        assert!(p.with_extension("png").is_file());
    }
    // One of them re-run with `helinav simulate` is the same run, to the frame.
    let first = &saved_names(&out)[0];
    let sim = helinav(&[
        "simulate",
        out.join("worlds")
            .join(format!("{first}.toml"))
            .to_str()
            .unwrap(),
        "--out",
        out.join("rerun").to_str().unwrap(),
        "--json",
    ]);
    let m: Value = serde_json::from_slice(&sim.stdout).expect("simulate --json");
    let bench = &runs.iter().find(|r| &r["name"] == first).unwrap()["measures"];
    assert_eq!(m["time_s"], bench["time_s"]);
    assert_eq!(m["path_length_um"], bench["path_length_um"]);
    assert_eq!(m["collisions"], bench["collision_frames"]);
    assert_eq!(
        m["reached_goal"].as_bool().unwrap(),
        bench["class"] == "reached"
    );
}

fn saved_names(out: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out.join("worlds"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_str().unwrap().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn bad_arguments_exit_2_naming_the_flag() {
    let out = common::tmp("bench", "bad");
    let file = out.join("a-file");
    std::fs::write(&file, "x").unwrap();
    for (args, flag) in [
        (vec!["--worlds", "0"], "--worlds"),
        (vec!["--worlds", "2", "--grades", "7"], "--grades"),
        (vec!["--worlds", "2", "--grades", "0,x"], "--grades"),
        (
            vec!["--worlds", "2", "--local-planner", "dwa"],
            "--local-planner",
        ),
        (vec!["--worlds", "2", "--threads", "0"], "--threads"),
        (
            vec!["--worlds", "2", "--out", file.to_str().unwrap()],
            "--out",
        ),
        (vec!["--worlds", "many"], "--worlds"),
    ] {
        let o = helinav(&[&["bench"][..], &args].concat());
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(flag), "{args:?}: {}", stderr(&o));
    }
}
