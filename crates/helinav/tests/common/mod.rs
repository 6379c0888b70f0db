//! What the `helinav` binary's integration tests share: the repository root, running the
//! binary there, and reading its exit code, stderr and JSON output.
#![allow(dead_code)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root (the tests run the binary there, so `scenarios/…` and `maps/…` resolve).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `helinav ARGS…` in the workspace root.
pub fn helinav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_helinav"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("the helinav binary runs")
}

/// The exit code (a run killed by a signal fails the test).
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exited with a code, not a signal")
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as one JSON document (the test fails, showing stdout and stderr, when it
/// is not).
pub fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is one JSON document ({e}): {}\n{}",
            String::from_utf8_lossy(&o.stdout),
            stderr(o)
        )
    })
}

/// A fresh (emptied) folder under the system's temporary folder, unique to this test process
/// and `name`.
pub fn tmp(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("helinav-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A results document without its wall-clock fields (`frame_compute_p99_ms`, `frame_cpu_*`), for comparing
/// runs field for field.
pub fn without_timing(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| {
                    k.as_str() != "frame_compute_p99_ms" && !k.starts_with("frame_cpu_")
                })
                .map(|(k, v)| (k.clone(), without_timing(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(without_timing).collect()),
        other => other.clone(),
    }
}
