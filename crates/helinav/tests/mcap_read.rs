//! `run.mcap` read back by an independent reader: a short navigation run (the pop-up scenario
//! cut to 40 s: the obstacle appears at 28 s and the IAPF local planner runs) and a short
//! follow run (the curve, 8 s), then `tests/py/check_mcap.py` (PyPI `mcap` +
//! `mcap-ros2-support`, set up by `.ci/setup-python.sh` in `target/pyenv`) decodes every
//! message of every channel and checks it against the run's `log.csv`. Without the Python
//! packages the test is skipped with a message, except under `CI=true`, where it fails.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The venv's Python with the readers, or `None` (after saying why) when it is missing.
fn python_or_skip() -> Option<PathBuf> {
    let py = repo().join("target/pyenv/bin/python");
    let ok = py.exists()
        && Command::new(&py)
            .args(["-c", "import mcap, mcap_ros2"])
            .status()
            .is_ok_and(|s| s.success());
    if ok {
        return Some(py);
    }
    let msg = format!(
        "the Python MCAP readers are missing ({}: `import mcap, mcap_ros2` failed); run \
         .ci/setup-python.sh",
        py.display()
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}");
    }
    eprintln!("SKIPPED mcap_read: {msg}");
    None
}

/// Runs `helinav simulate` on `scenario` with `duration_s` into a fresh folder; returns it.
fn simulate(name: &str, scenario: &str, duration_s: f64) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("helinav-mcap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(repo().join(scenario)).unwrap();
    let cut: String = text
        .lines()
        .map(|l| {
            if l.starts_with("duration_s") {
                format!("duration_s = {duration_s}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(cut, text, "{scenario}: no duration_s line to cut");
    let sc = dir.join("scenario.toml");
    std::fs::write(&sc, cut).unwrap();
    let out = dir.join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_helinav"))
        .arg("simulate")
        .arg(&sc)
        .arg("--out")
        .arg(&out)
        .current_dir(repo())
        .output()
        .expect("the helinav binary runs");
    // A cut run ends before the goal (exit 1) but writes every output.
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "simulate {scenario}: {:?}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// Runs the checker on `dir`; returns its JSON summary.
fn check(py: &Path, dir: &Path) -> serde_json::Value {
    let o = Command::new(py)
        .arg(repo().join("tests/py/check_mcap.py"))
        .arg(dir)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "check_mcap.py {}:\n{}",
        dir.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("the checker prints one JSON document")
}

fn count(v: &serde_json::Value, topic: &str) -> u64 {
    v["topics"][topic].as_u64().unwrap_or(0)
}

#[test]
fn navigation_run_mcap_decodes_and_matches_the_log() {
    let Some(py) = python_or_skip() else { return };
    let dir = simulate("popup", "scenarios/popup.toml", 40.0);
    let v = check(&py, &dir);
    let rows = v["rows"].as_u64().unwrap();
    // 30 frames/s for 40 s (the checker has matched every row's pose, currents, errors, mode).
    assert!((1150..=1210).contains(&rows), "{rows} log rows");
    assert_eq!(count(&v, "/helinav/pose"), rows);
    assert_eq!(count(&v, "/helinav/map"), 2);
    assert!(count(&v, "/helinav/plan") >= 1);
    // The pop-up obstacle at 28 s blocks the path: the IAPF ran and its paths are logged.
    assert!(count(&v, "/helinav/local_path") >= 1, "{v}");
    // Images: every 3rd frame (10 Hz) unless the byte budget doubled the stride.
    let images = count(&v, "/helinav/camera/image");
    assert!(
        images >= rows / 24 && images <= rows / 3 + 1,
        "{images} images"
    );
    assert_eq!(count(&v, "/helinav/camera/camera_info"), images);
    // The pop-up obstacle and the two static ones are scene entities.
    assert!(v["scene_entities"]["event"].as_u64() >= Some(1), "{v}");
    assert_eq!(v["scene_entities"]["obstacle"].as_u64(), Some(2), "{v}");
}

#[test]
fn follow_run_mcap_decodes_and_matches_the_log() {
    let Some(py) = python_or_skip() else { return };
    let dir = simulate("curve", "scenarios/curve.toml", 8.0);
    let v = check(&py, &dir);
    let rows = v["rows"].as_u64().unwrap();
    assert!((230..=250).contains(&rows), "{rows} log rows");
    // Follow mode: the reference path once, no world-model map.
    assert_eq!(count(&v, "/helinav/plan"), 1);
    assert_eq!(count(&v, "/helinav/map"), 0);
    assert!(count(&v, "/helinav/camera/image") >= 1);
}
