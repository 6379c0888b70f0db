//! The run folder: `metrics.json` and `log.csv` of one run, and the short human summary on
//! stdout (`simulate`, `compare`, `demo`).
//!
//! Output folders are staged ([`OutputDir`], docs/design.md §6): checked before the run,
//! written into a temporary sibling folder, and renamed into place only when every file is
//! written. A failed run or write leaves nothing behind; an existing output folder is replaced
//! as a whole, never half overwritten, and only when helinav made it.

use crate::error::CliError;
use helinav_harness::RunResult;
use helinav_supervisor::log::write_csv;
use std::path::{Path, PathBuf};

/// The marker file every output folder holds: only a folder that has it (or an empty one) is
/// replaced by a later run.
pub const MARKER: &str = ".helinav-output";

/// An output folder being written: files go into [`OutputDir::path`], a temporary sibling of
/// the final folder, which [`OutputDir::commit`] renames into place. Dropped uncommitted, the
/// temporary folder is removed.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputDir {
    /// Checks `dir` before any work is done (exit 2 naming it): not a file, not the working
    /// directory or one of its ancestors, an existing folder only when empty or made by
    /// helinav; then creates its parents and the staging folder beside it (which proves the
    /// place writable).
    pub fn prepare(dir: &Path) -> Result<OutputDir, CliError> {
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| {
                CliError::bad(format!(
                    "{}: not usable as an output folder (it needs a final name such as runs/x)",
                    dir.display()
                ))
            })?;
        if let Ok(meta) = std::fs::symlink_metadata(dir) {
            if !meta.is_dir() {
                return Err(CliError::bad(format!(
                    "{}: exists and is not a folder (output folders are replaced as a whole)",
                    dir.display()
                )));
            }
            if let (Ok(cwd), Ok(abs)) = (std::env::current_dir(), dir.canonicalize())
                && cwd.starts_with(&abs)
            {
                return Err(CliError::bad(format!(
                    "{}: is the working directory or one of its parents; choose a new folder",
                    dir.display()
                )));
            }
            let empty = std::fs::read_dir(dir)
                .map(|mut d| d.next().is_none())
                .unwrap_or(false);
            if !empty && !dir.join(MARKER).is_file() {
                return Err(CliError::bad(format!(
                    "{}: exists and was not written by helinav (no {MARKER}); remove it or \
                     choose another --out",
                    dir.display()
                )));
            }
        }
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| {
            CliError::bad(format!(
                "{}: cannot create the output folder's parent {}: {e}",
                dir.display(),
                parent.display()
            ))
        })?;
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| {
            CliError::bad(format!(
                "{}: cannot write in {}: {e}",
                dir.display(),
                parent.display()
            ))
        })?;
        std::fs::write(staging.join(MARKER), "written by helinav\n")
            .map_err(|e| CliError::bad(format!("{}: cannot write: {e}", staging.display())))?;
        Ok(OutputDir {
            target: dir.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Where to write the outputs now (the staging folder).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Moves the finished outputs into place: an existing folder is first renamed aside, then
    /// the staging folder renamed to the target, then the old folder removed (exit 1 if a
    /// rename fails; the old folder is then restored).
    pub fn commit(mut self) -> Result<(), CliError> {
        let fail = |e: std::io::Error| {
            CliError::failed(format!("{}: cannot write: {e}", self.target.display()))
        };
        let old = {
            let n = self
                .staging
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("x");
            self.staging.with_file_name(n.replace(".partial-", ".old-"))
        };
        let had_old = self.target.exists();
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(&self.target, &old).map_err(fail)?;
        }
        if let Err(e) = std::fs::rename(&self.staging, &self.target) {
            if had_old {
                let _ = std::fs::rename(&old, &self.target);
            }
            return Err(fail(e));
        }
        self.committed = true;
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
        }
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// A short human summary on stdout.
pub fn print_summary(r: &RunResult) {
    let m = &r.outcome.metrics;
    outln!(
        "{} / {} / {} sensor / seed {}: {}",
        m.scenario,
        m.controller,
        m.sensor,
        m.seed,
        if m.reached_goal {
            if m.navigation.is_some() {
                "reached the goal"
            } else {
                "reached the end of the path"
            }
        } else {
            "FAILED"
        }
    );
    outln!(
        "  mean |E_d| {:.2} µm, steady |E_d| {:.2} µm, steady |E_θ| {:.4} rad, max |E_d| {:.1} µm",
        m.mean_error_um,
        m.steady_error_um,
        m.steady_heading_error_rad,
        m.max_error_um
    );
    outln!(
        "  overshoot {:.2} µm, settling (|E_d| < 5 µm) {}, time {:.1} s, travelled {:.0} µm",
        m.overshoot_um,
        m.settling_time_s
            .map_or("never".to_string(), |t| format!("{t:.1} s")),
        m.time_s,
        m.path_length_um
    );
    outln!(
        "  collisions {}, saturated frames {}, lost frames {}, outliers {}, watchdog trips {}, frame compute p50 {:.3} ms / p99 {:.3} ms",
        m.collisions,
        m.saturation_frames,
        m.lost_frames,
        m.outliers,
        m.watchdog_trips,
        m.frame_compute_p50_ms,
        m.frame_compute_p99_ms
    );
    if let Some(c) = &m.first_contact {
        outln!(
            "  collision at t = {:.1} s at ({:.0}, {:.0}) µm{}, {} frames in contact",
            c.t_s,
            c.x_um,
            c.y_um,
            c.obstacle
                .as_deref()
                .map_or(String::new(), |o| format!(" with {o}")),
            m.collisions
        );
    }
    if let Some(n) = &m.navigation {
        outln!(
            "  navigation: {} emergencies, {} replans, {} local paths, min time to collision {}, detection latency {}, replan {}",
            m.emergencies,
            m.replans,
            n.local_paths,
            n.min_time_to_collision_s
                .map_or("—".to_string(), |t| format!("{t:.1} s")),
            n.detection_latency_s.map_or("—".to_string(), |d| format!(
                "p50 {:.2} s / max {:.2} s",
                d.p50, d.max
            )),
            n.replan_ms.map_or("—".to_string(), |d| format!(
                "p50 {:.1} ms / p99 {:.1} ms",
                d.p50, d.p99
            )),
        );
        if let Some(w) = &n.reason {
            outln!(
                "  final mode: {} ({w})",
                n.final_mode.as_deref().unwrap_or("?")
            );
        }
    }
    if let Some(f) = &m.failure {
        outln!("  failure: {f}");
    }
}

/// Creates `dir` and its parents (exit 1 when it cannot).
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    // An existing file (or FIFO, device) where the folder should be is the user's input, bad.
    if let Ok(meta) = std::fs::metadata(dir)
        && !meta.is_dir()
    {
        return Err(CliError::bad(format!(
            "{}: exists and is not a folder (give --out a folder)",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::failed(format!("{}: cannot create: {e}", dir.display())))
}

/// Writes `metrics.json`, `log.csv` and `run.mcap` of one run into `dir`.
pub fn write_run(dir: &Path, r: &RunResult) -> Result<(), CliError> {
    create_dir(dir)?;
    let mpath = dir.join("metrics.json");
    let text = serde_json::to_string_pretty(&r.outcome.metrics).map_err(CliError::failed)?;
    std::fs::write(&mpath, text + "\n")
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", mpath.display())))?;
    let lpath = dir.join("log.csv");
    let f = std::fs::File::create(&lpath)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", lpath.display())))?;
    write_csv(&r.outcome.log, f)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", lpath.display())))?;
    super::mcap_log::write_mcap(dir, r)?;
    Ok(())
}
