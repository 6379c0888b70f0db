//! Where the tests, benches and examples find the Moving AI grid benchmarks: one setting.
//!
//! The directory is the environment variable [`MOVINGAI_DIR_VAR`] (`HELINAV_MOVINGAI_DIR`)
//! if set, else [`DEFAULT_MOVINGAI_DIR`] (`../shared/data/movingai`); a relative path is
//! resolved against the workspace root (the directory holding the workspace `Cargo.toml`),
//! whatever the current directory of the test binary.
//!
//! Where the directory is absent, [`movingai_dir_or_skip`] prints a loud message naming the
//! path it tried and the variable, and returns `None` so that the caller skips; under CI
//! (`CI=true` or `CI=1`), missing data fail the run instead: the function panics with the same
//! message. The library itself never reads this setting: map and scenario files reach it as
//! paths ([`crate::read_movingai_map`], [`crate::read_movingai_scen`]).

use std::path::{Path, PathBuf};

/// Name of the environment variable that points at the Moving AI benchmark directory.
pub const MOVINGAI_DIR_VAR: &str = "HELINAV_MOVINGAI_DIR";

/// Default benchmark directory, relative to the workspace root: `../shared/data/movingai`,
/// i.e. a `shared/` directory beside the checkout.
pub const DEFAULT_MOVINGAI_DIR: &str = "../shared/data/movingai";

/// The workspace root of this source tree (two levels above this crate's manifest, fixed at
/// compile time), canonicalised when it exists.
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// The benchmark directory the setting names, resolved against [`workspace_root`] when
/// relative. `setting` is the variable's value (`None` when unset or empty: the default).
/// Does not look at the file system.
pub fn resolve_movingai_dir(setting: Option<&str>) -> PathBuf {
    let value = match setting {
        Some(v) if !v.trim().is_empty() => v,
        _ => DEFAULT_MOVINGAI_DIR,
    };
    let path = Path::new(value);
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        workspace_root().join(path)
    }
}

/// The benchmark directory named by the environment (see the module docs), resolved but not
/// checked for existence.
pub fn movingai_dir() -> PathBuf {
    resolve_movingai_dir(std::env::var(MOVINGAI_DIR_VAR).ok().as_deref())
}

/// Whether the environment says this is a CI run (`CI` is `true` or `1`, any case).
pub fn is_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// The message printed (or panicked with) when the benchmark directory `dir` is missing;
/// `what` names the test or bench that needs it.
pub fn missing_data_message(what: &str, dir: &Path) -> String {
    format!(
        "MOVING AI BENCHMARKS NOT FOUND: {what} needs {} (set {MOVINGAI_DIR_VAR} to the \
         directory holding the .map and .map.scen files; default {DEFAULT_MOVINGAI_DIR} \
         relative to the workspace root)",
        dir.display()
    )
}

/// The benchmark directory for the test or bench `what`, or `None` (after a loud message on
/// stderr, so the caller skips) when it does not exist.
///
/// # Panics
/// Under CI ([`is_ci`]) a missing directory panics with [`missing_data_message`]: there the
/// data must be present, and a skipped test would hide it.
pub fn movingai_dir_or_skip(what: &str) -> Option<PathBuf> {
    let dir = movingai_dir();
    if dir.is_dir() {
        return Some(dir);
    }
    let message = missing_data_message(what, &dir);
    if is_ci() {
        panic!("{message}; CI=true, so missing data fail the run");
    }
    eprintln!("\n==== SKIPPED ==== {message}\n");
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_settings_resolve_against_the_workspace_root() {
        let root = workspace_root();
        assert!(root.join("Cargo.toml").is_file(), "{}", root.display());
        assert!(root.join("crates/planning/Cargo.toml").is_file());
        assert_eq!(
            resolve_movingai_dir(None),
            root.join("../shared/data/movingai")
        );
        assert_eq!(
            resolve_movingai_dir(Some("  ")),
            root.join(DEFAULT_MOVINGAI_DIR)
        );
        assert_eq!(resolve_movingai_dir(Some("data/x")), root.join("data/x"));
        assert_eq!(
            resolve_movingai_dir(Some("/srv/movingai")),
            PathBuf::from("/srv/movingai")
        );
    }

    #[test]
    fn the_message_names_the_path_and_the_variable() {
        let m = missing_data_message("den520d test", Path::new("/nowhere/movingai"));
        assert!(m.contains("/nowhere/movingai"), "{m}");
        assert!(m.contains(MOVINGAI_DIR_VAR), "{m}");
        assert!(m.contains("den520d test"), "{m}");
    }
}
