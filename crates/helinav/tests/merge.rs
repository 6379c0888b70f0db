//! `helinav montecarlo --shard K/N --out DIR` and `helinav merge` (docs/cluster.md): the merged
//! shards give the single-process summary field for field (wall-clock timings aside), a `--set`
//! grid point gives what the same override by another route gives, and merge refuses shards
//! that do not form one batch (exit 2 naming the file).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{code, helinav, json, repo, stderr, without_timing};

fn tmp(name: &str) -> PathBuf {
    common::tmp("merge", name)
}

const BATCH: [&str; 8] = [
    "montecarlo",
    "scenarios/curve.toml",
    "--runs",
    "5",
    "--sensor",
    "ideal",
    "--set",
    "disturbance.scale=0,2.5",
];

fn run_shards(dir: &Path, n: u64) {
    for k in 1..=n {
        let shard = format!("{k}/{n}");
        let mut a: Vec<&str> = BATCH.to_vec();
        a.extend(["--shard", &shard, "--out", dir.to_str().unwrap()]);
        let o = helinav(&a);
        assert_eq!(code(&o), 0, "shard {shard}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "a shard prints no summary");
    }
}

#[test]
fn merged_shards_equal_the_single_run() {
    let mut a = BATCH.to_vec();
    a.push("--json");
    let single = helinav(&a);
    assert_eq!(code(&single), 0, "{}", stderr(&single));
    let single = json(&single);
    let grid = single["grid"].as_array().expect("a grid summary");
    assert_eq!(grid.len(), 2);
    assert_eq!(grid[1]["set"]["disturbance.scale"], 2.5);
    assert_eq!(grid[0]["summary"]["runs"], 5);

    // 10 units in 4 uneven shares (2, 3, 2, 3), and in 12 shares (some empty).
    for n in [4u64, 12] {
        let dir = tmp(&format!("shards{n}"));
        run_shards(&dir, n);
        let merged = helinav(&["merge", dir.to_str().unwrap(), "--json"]);
        assert_eq!(code(&merged), 0, "{}", stderr(&merged));
        let merged = json(&merged);
        assert_eq!(
            without_timing(&merged),
            without_timing(&single),
            "{n} shards"
        );
        let rows: usize = (1..=n)
            .map(|k| {
                let p: Value = serde_json::from_str(
                    &std::fs::read_to_string(dir.join(format!("shard-{k}-of-{n}.json"))).unwrap(),
                )
                .unwrap();
                p["rows"].as_array().unwrap().len()
            })
            .sum();
        assert_eq!(rows, 10);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_set_point_is_the_scenario_with_that_key_changed() {
    // --set disturbance.scale=2.5 (a TOML override) against --disturbance-scale 2.5 (a run
    // option), and --set controller.kind against --controller.
    let grid = json(&helinav(&[
        "montecarlo",
        "scenarios/curve.toml",
        "--runs",
        "3",
        "--sensor",
        "ideal",
        "--set",
        "disturbance.scale=2.5",
        "--set",
        "controller.kind=plos,pid",
        "--json",
    ]));
    for (i, kind) in ["plos", "pid"].iter().enumerate() {
        let flag = json(&helinav(&[
            "montecarlo",
            "scenarios/curve.toml",
            "--runs",
            "3",
            "--sensor",
            "ideal",
            "--disturbance-scale",
            "2.5",
            "--controller",
            kind,
            "--json",
        ]));
        assert_eq!(grid["grid"][i]["set"]["controller.kind"], *kind);
        assert_eq!(
            without_timing(&grid["grid"][i]["summary"]),
            without_timing(&flag),
            "{kind}"
        );
    }
    // Without --set the summary is the plain one.
    let plain = json(&helinav(&[
        "montecarlo",
        "scenarios/curve.toml",
        "--runs",
        "2",
        "--sensor",
        "ideal",
        "--json",
    ]));
    assert_eq!(plain["runs"], 2);
    assert!(plain.get("grid").is_none());
}

#[test]
fn merge_refuses_what_is_not_one_batch() {
    let dir = tmp("refuse");
    run_shards(&dir, 3);
    let d = dir.to_str().unwrap();
    let shard = |k: u64| dir.join(format!("shard-{k}-of-3.json"));
    let read = |k: u64| -> Value {
        serde_json::from_str(&std::fs::read_to_string(shard(k)).unwrap()).unwrap()
    };
    let expect_bad = |args: &[&str], names: &str, what: &str| {
        let o = helinav(args);
        assert_eq!(code(&o), 2, "{what}: {}", stderr(&o));
        assert!(stderr(&o).contains(names), "{what}: {}", stderr(&o));
    };

    // A shard missing.
    let other = tmp("refuse-other");
    let o = other.to_str().unwrap();
    std::fs::copy(shard(1), other.join("shard-1-of-3.json")).unwrap();
    std::fs::copy(shard(3), other.join("shard-3-of-3.json")).unwrap();
    expect_bad(&["merge", o], "shard-2-of-3.json missing", "missing shard");
    // The same shard twice (two folders).
    expect_bad(&["merge", d, o], "given twice", "shard twice");
    // A seed twice in one file, and a seed of shard 2's share in shard 3's file.
    std::fs::copy(shard(2), other.join("shard-2-of-3.json")).unwrap();
    let bad = other.join("shard-3-of-3.json");
    let mut p3 = read(3);
    p3["rows"][1] = p3["rows"][0].clone();
    std::fs::write(&bad, p3.to_string()).unwrap();
    expect_bad(
        &["merge", o],
        "shard-3-of-3.json: point 1 seed",
        "seed twice",
    );
    expect_bad(&["merge", o], "twice (also in", "seed twice");
    let mut p3 = read(3);
    let last2 = read(2)["rows"].as_array().unwrap().last().unwrap().clone();
    p3["rows"][0]["point"] = last2["point"].clone();
    p3["rows"][0]["seed"] = last2["seed"].clone();
    std::fs::write(&bad, p3.to_string()).unwrap();
    expect_bad(
        &["merge", o],
        "outside shard 3's share",
        "seed of another shard",
    );
    // The untouched copies merge.
    std::fs::copy(shard(3), &bad).unwrap();
    let ok = helinav(&["merge", o, "--json"]);
    assert_eq!(code(&ok), 0, "{}", stderr(&ok));
    // Another scenario file (hash) or other parameters.
    for (field, value) in [
        ("scenario_hash", Value::from("0000000000000000")),
        (
            "parameters",
            serde_json::json!({ "runs": 5, "sensor": "vision" }),
        ),
    ] {
        let mut p = read(3);
        p[field] = value;
        std::fs::write(&bad, p.to_string()).unwrap();
        expect_bad(&["merge", o], "shard-3-of-3.json", field);
    }
    // Not a partial file; an empty folder.
    std::fs::write(&bad, "{}").unwrap();
    expect_bad(&["merge", o], "shard-3-of-3.json", "not a partial");
    let empty = tmp("refuse-empty");
    expect_bad(
        &["merge", empty.to_str().unwrap()],
        "no shard-K-of-N.json",
        "empty",
    );
    for p in [&dir, &other, &empty] {
        let _ = std::fs::remove_dir_all(p);
    }
}

#[test]
fn bad_sweep_flags_exit_2_naming_the_key() {
    let out = tmp("badflags");
    let o = out.to_str().unwrap();
    for (args, names) in [
        (vec!["--set", "disturbance.scael=1"], "disturbance.scael"),
        (vec!["--set", "disturbance.scale=1,-2"], "disturbance.scale"),
        (
            vec!["--set", "controller.kind=plos,bogus"],
            "controller.kind",
        ),
        (vec!["--set", "disturbance.scale"], "disturbance.scale"),
        (vec!["--shard", "5/4", "--out", o], "--shard"),
        (vec!["--shard", "1/4"], "--out"),
        (vec!["--shard", "auto", "--out", o], "SLURM_ARRAY_TASK_ID"),
    ] {
        let mut a = vec!["montecarlo", "scenarios/curve.toml", "--runs", "2"];
        a.extend(args.iter());
        let r = Command::new(env!("CARGO_BIN_EXE_helinav"))
            .args(&a)
            .current_dir(repo())
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("JOB_COMPLETION_INDEX")
            .output()
            .unwrap();
        assert_eq!(code(&r), 2, "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(names), "{args:?}: {}", stderr(&r));
    }
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        0,
        "nothing written"
    );
    let _ = std::fs::remove_dir_all(&out);
}
