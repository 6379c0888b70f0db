//! The run folder: `metrics.json` and `log.csv` of one run, and the short human summary on
//! stdout (`simulate`, `compare`, `demo`).

use crate::error::CliError;
use helinav_supervisor::RunResult;
use helinav_supervisor::log::write_csv;
use std::path::Path;

/// A short human summary on stdout.
pub fn print_summary(r: &RunResult) {
    let m = &r.outcome.metrics;
    println!(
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
    println!(
        "  mean |E_d| {:.2} µm, steady |E_d| {:.2} µm, steady |E_θ| {:.4} rad, max |E_d| {:.1} µm",
        m.mean_error_um, m.steady_error_um, m.steady_heading_error_rad, m.max_error_um
    );
    println!(
        "  overshoot {:.2} µm, settling (|E_d| < 5 µm) {}, time {:.1} s, travelled {:.0} µm",
        m.overshoot_um,
        m.settling_time_s
            .map_or("never".to_string(), |t| format!("{t:.1} s")),
        m.time_s,
        m.path_length_um
    );
    println!(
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
        println!(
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
        println!(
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
            println!(
                "  final mode: {} ({w})",
                n.final_mode.as_deref().unwrap_or("?")
            );
        }
    }
    if let Some(f) = &m.failure {
        println!("  failure: {f}");
    }
}

/// Creates `dir` and its parents (exit 1 when it cannot).
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::failed(format!("{}: cannot create: {e}", dir.display())))
}

/// Writes `metrics.json` and `log.csv` of one run into `dir`.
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
    Ok(())
}
