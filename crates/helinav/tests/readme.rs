//! The README's tutorial works as written: the scenario of "Writing a scenario" is copied out
//! of the README, run with `helinav simulate` like a new user would, and reaches its goal
//! without a collision.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The first ```toml block after the heading `heading` of the README.
fn toml_block_after(heading: &str) -> String {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let at = readme
        .find(heading)
        .unwrap_or_else(|| panic!("README has no heading {heading:?}"));
    let start = readme[at..].find("```toml\n").expect("a ```toml block") + at + 8;
    let end = readme[start..].find("```").expect("the block's end") + start;
    readme[start..end].to_string()
}

#[test]
fn the_tutorial_scenario_runs_and_reaches_its_goal() {
    let text = toml_block_after("## Writing a scenario");
    let dir = std::env::temp_dir().join(format!("helinav-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("my-dish.toml");
    std::fs::write(&file, &text).unwrap();
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_helinav"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .current_dir(root())
        .output()
        .expect("helinav runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        run.status.success(),
        "exit {:?}\n{stdout}\n{stderr}",
        run.status.code()
    );
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["reached_goal"], true, "{m}");
    assert_eq!(m["collisions"], 0, "{m}");
    // The pop-up on the path is met by an emergency (seen within the emergency horizon) or a
    // global replan (seen beyond it): which one depends on how far ahead it is seen.
    assert!(
        m["emergencies"].as_u64().unwrap() + m["replans"].as_u64().unwrap() >= 1,
        "the pop-up is avoided: {m}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
