//! The workspace's own declarations against what cargo resolves, so that they cannot drift:
//! - the declared `rust-version` (the MSRV) is at least every locked package's `rust_version`;
//! - the crate graph in the README (the `crate-graph` block) equals the workspace-internal
//!   normal dependencies that `cargo metadata` reports.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `cargo metadata --format-version 1 --locked` of the workspace.
fn metadata() -> Value {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

/// "1.89" or "1.89.0" → (1, 89, 0); `None` for anything else.
fn parse_version(v: &str) -> Option<(u64, u64, u64)> {
    let mut it = v.split('.').map(|p| p.parse::<u64>().ok());
    let major = it.next()??;
    let minor = it.next().unwrap_or(Some(0))?;
    let patch = it.next().unwrap_or(Some(0))?;
    it.next().is_none().then_some((major, minor, patch))
}

fn str_of(v: &Value) -> &str {
    v.as_str().unwrap_or("?")
}

fn workspace_ids(m: &Value) -> BTreeSet<String> {
    m["workspace_members"]
        .as_array()
        .expect("workspace_members")
        .iter()
        .map(|id| id.as_str().expect("id").to_string())
        .collect()
}

#[test]
fn versions_parse() {
    assert_eq!(parse_version("1.89"), Some((1, 89, 0)));
    assert_eq!(parse_version("1.88.0"), Some((1, 88, 0)));
    assert_eq!(parse_version("1.70.1"), Some((1, 70, 1)));
    assert_eq!(parse_version("1.x"), None);
    assert_eq!(parse_version("1.2.3.4"), None);
    assert!(parse_version("1.9").unwrap() < parse_version("1.10").unwrap());
}

#[test]
fn declared_rust_version_covers_every_locked_dependency() {
    let m = metadata();
    let members = workspace_ids(&m);
    let packages = m["packages"].as_array().expect("packages");
    // Every workspace crate declares (inherits) one and the same rust-version.
    let declared: BTreeSet<&str> = packages
        .iter()
        .filter(|p| members.contains(p["id"].as_str().unwrap()))
        .map(|p| {
            p["rust_version"].as_str().unwrap_or_else(|| {
                panic!(
                    "{} declares no rust-version (add `rust-version.workspace = true`)",
                    p["name"]
                )
            })
        })
        .collect();
    assert_eq!(declared.len(), 1, "workspace crates disagree: {declared:?}");
    let declared = *declared.first().unwrap();
    let msrv = parse_version(declared).expect("declared rust-version parses");
    let mut needs_newer = Vec::new();
    let mut highest = ((0, 0, 0), String::new());
    for p in packages {
        if members.contains(p["id"].as_str().unwrap()) {
            continue;
        }
        let Some(rv) = p["rust_version"].as_str() else {
            continue;
        };
        let v = parse_version(rv)
            .unwrap_or_else(|| panic!("{}: rust_version {rv:?} does not parse", p["name"]));
        if v > highest.0 {
            highest = (
                v,
                format!("{} {} ({rv})", str_of(&p["name"]), str_of(&p["version"])),
            );
        }
        if v > msrv {
            needs_newer.push(format!(
                "{} {} needs {rv}",
                str_of(&p["name"]),
                str_of(&p["version"])
            ));
        }
    }
    assert!(
        needs_newer.is_empty(),
        "declared rust-version {declared} is too old: {needs_newer:?}"
    );
    eprintln!(
        "declared rust-version {declared}; the highest a locked package needs: {}",
        highest.1
    );
}

/// The README's crate graph: `crate → dep, dep` lines between the `crate-graph` markers, short
/// names (`core` for `helinav-core`, `helinav` for the CLI); `dep?` is an optional dependency
/// (behind a cargo feature), kept as `helinav-dep?`.
fn readme_graph() -> BTreeMap<String, BTreeSet<String>> {
    let text = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let begin = text
        .find("<!-- crate-graph: begin -->")
        .expect("README has a `<!-- crate-graph: begin -->` marker");
    let end = text[begin..]
        .find("<!-- crate-graph: end -->")
        .expect("README has a `<!-- crate-graph: end -->` marker")
        + begin;
    let full = |short: &str| {
        let (name, optional) = match short.strip_suffix('?') {
            Some(n) => (n, "?"),
            None => (short, ""),
        };
        if name == "helinav" {
            format!("{name}{optional}")
        } else {
            format!("helinav-{name}{optional}")
        }
    };
    let mut graph = BTreeMap::new();
    for line in text[begin..end].lines() {
        let Some((from, to)) = line.split_once('→') else {
            continue;
        };
        let deps: BTreeSet<String> = to
            .split(',')
            .map(str::trim)
            .filter(|d| !d.is_empty() && *d != "(none)")
            .map(full)
            .collect();
        let previous = graph.insert(full(from.trim()), deps);
        assert!(previous.is_none(), "README lists {} twice", from.trim());
    }
    graph
}

/// Each workspace crate's normal dependencies on other workspace crates, from `cargo metadata`
/// (an optional one named with a trailing `?`).
fn cargo_graph(m: &Value) -> BTreeMap<String, BTreeSet<String>> {
    let members = workspace_ids(m);
    let packages: Vec<&Value> = m["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .filter(|p| members.contains(p["id"].as_str().unwrap()))
        .collect();
    let names: BTreeSet<&str> = packages
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null()) // normal, not dev or build
                .filter(|d| names.contains(d["name"].as_str().unwrap()))
                .map(|d| {
                    let optional = if d["optional"].as_bool() == Some(true) {
                        "?"
                    } else {
                        ""
                    };
                    format!("{}{optional}", d["name"].as_str().unwrap())
                })
                .collect();
            (p["name"].as_str().unwrap().to_string(), deps)
        })
        .collect()
}

#[test]
fn readme_crate_graph_matches_cargo_metadata() {
    let readme = readme_graph();
    let cargo = cargo_graph(&metadata());
    assert!(cargo.len() >= 9, "workspace crates: {:?}", cargo.keys());
    for (krate, deps) in &cargo {
        assert_eq!(
            readme.get(krate),
            Some(deps),
            "README crate graph, line of {krate}: Cargo.toml says {deps:?}"
        );
    }
    let extra: Vec<&String> = readme.keys().filter(|k| !cargo.contains_key(*k)).collect();
    assert!(
        extra.is_empty(),
        "README lists crates not in the workspace: {extra:?}"
    );
}

#[test]
fn the_graph_parser_reads_what_it_should() {
    // The parser against the block's format itself: a wrong line must change the result.
    let readme = readme_graph();
    assert_eq!(readme.get("helinav-core"), Some(&BTreeSet::new()));
    assert!(readme["helinav-twin"].contains("helinav-actuation"));
    assert!(readme["helinav"].contains("helinav-supervisor"));
    assert!(readme["helinav"].contains("helinav-ros?"));
}

/// Every crate `krate` depends on through normal dependencies, itself excluded (what
/// `cargo tree -p KRATE -e normal` lists of the workspace).
fn normal_closure(graph: &BTreeMap<String, BTreeSet<String>>, krate: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![krate.to_string()];
    while let Some(k) = todo.pop() {
        for d in graph.get(&k).into_iter().flatten() {
            let d = d.trim_end_matches('?').to_string();
            if seen.insert(d.clone()) {
                todo.push(d);
            }
        }
    }
    seen
}

#[test]
fn the_loops_and_the_scenario_schema_do_not_link_the_twin() {
    // docs/design.md §1: the supervisor's loops stand above the Plant boundary and see a rig
    // only through it; the scenario schema is read by both sides. Neither compiles the twin.
    let cargo = cargo_graph(&metadata());
    for krate in ["helinav-supervisor", "helinav-scenario", "helinav-core"] {
        let deps = normal_closure(&cargo, krate);
        assert!(
            !deps.contains("helinav-twin") && !deps.contains("helinav-harness"),
            "{krate} links {deps:?}"
        );
    }
    // The harness is where the twin meets the loops.
    let harness = normal_closure(&cargo, "helinav-harness");
    assert!(harness.contains("helinav-twin") && harness.contains("helinav-supervisor"));
}

#[test]
fn the_benchmark_worlds_do_not_link_the_navigation_they_judge() {
    let cargo = cargo_graph(&metadata());
    // The benchmark's oracle judges the navigation stack: it shares none of its code above the
    // planning crate, and no simulator (docs/navigation.md, "Benchmark").
    let worlds = normal_closure(&cargo, "helinav-worlds");
    for krate in [
        "helinav-supervisor",
        "helinav-trajectory",
        "helinav-twin",
        "helinav-harness",
    ] {
        assert!(!worlds.contains(krate), "helinav-worlds links {krate}");
    }
    assert!(worlds.contains("helinav-planning") && worlds.contains("helinav-scenario"));
}
