//! `helinav montecarlo SCENARIO.toml --runs N [--json]` (docs/design.md §5): the same scenario with
//! seeds 1..N, in parallel (rayon), with a progress bar on stderr (indicatif).
//!
//! Each run is an independent `helinav simulate` without the per-frame log; the summary is
//! `{ "scenario", "runs", "reached", "collision_runs", "failures": [ { "seed", "reason" } ],
//! "mean_error_um": { "mean", "p50", "p95", "max" }, "emergencies", "replans",
//! "frame_compute_p99_ms" }` with counts summed over runs. `frame_compute_p99_ms` is the largest
//! per-run p99 (the worst run's tail). Exit 1 when any run failed (collision, path end not
//! reached), 2 on bad input (checked once, before any run starts).
//!
//! `--set KEY=V1,V2,...` runs a grid of scenario overrides (one summary per grid point:
//! `{ "scenario", "grid": [ { "set": { KEY: VALUE, ... }, "summary": SUMMARY } ] }`);
//! `--shard K/N --out DIR` runs one share of the (grid point, seed) units and writes partial
//! results for `helinav merge` instead of a summary (exit 0 once written; docs/cluster.md).

use crate::cmd::batch::{self, Batch, BatchFlags, Partial, Row};
use crate::cmd::common::run_err;
use crate::cmd::flags::{ControllerFlag, RunFlags};
use crate::error::CliError;
use helinav_harness::apply_options;
use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::overrides::GridPoint;
use helinav_supervisor::metrics::Metrics;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `helinav montecarlo`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The scenario file (TOML, docs/design.md §4).
    pub scenario: PathBuf,
    /// Number of runs: seeds 1..=N.
    #[arg(long)]
    pub runs: u64,
    /// `--controller`.
    #[command(flatten)]
    pub controller: ControllerFlag,
    /// Sensor and disturbance overrides.
    #[command(flatten)]
    pub flags: RunFlags,
    /// Print the summary as one JSON document on stdout (nothing else there).
    #[arg(long)]
    pub json: bool,
    /// `--set`, `--shard`, `--out`.
    #[command(flatten)]
    pub batch: BatchFlags,
}

/// One failed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// The run's seed.
    pub seed: u64,
    /// Why it failed.
    pub reason: String,
}

/// Distribution of one metric over the runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spread {
    /// Mean over runs.
    pub mean: f64,
    /// Median (nearest rank).
    pub p50: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

/// The summary of docs/design.md §5.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of runs.
    pub runs: u64,
    /// Runs that reached the end of the path (or the goal).
    pub reached: u64,
    /// Runs with at least one collision frame.
    pub collision_runs: u64,
    /// Failed runs, by seed.
    pub failures: Vec<Failure>,
    /// mean_error_um over the runs.
    pub mean_error_um: Spread,
    /// Emergencies, summed over runs.
    pub emergencies: u64,
    /// Replans, summed over runs.
    pub replans: u64,
    /// The largest per-run frame_compute_p99_ms.
    pub frame_compute_p99_ms: f64,
    /// Faults injected, reactions, safety invariants, how the failures ended.
    pub faults_and_safety: helinav_harness::fault_summary::FaultBatchSummary,
}

/// Nearest-rank percentile of an ascending slice (`q` ∈ [0, 1]); 0 when empty.
fn nearest_rank(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

/// Summarises per-seed metrics (in seed order).
pub fn summarise(scenario: &str, runs: &[(u64, Metrics)]) -> Summary {
    let mut errs: Vec<f64> = runs.iter().map(|(_, m)| m.mean_error_um).collect();
    errs.sort_by(f64::total_cmp);
    let mean = if errs.is_empty() {
        0.0
    } else {
        errs.iter().sum::<f64>() / errs.len() as f64
    };
    Summary {
        scenario: scenario.to_string(),
        runs: runs.len() as u64,
        reached: runs.iter().filter(|(_, m)| m.reached_goal).count() as u64,
        collision_runs: runs.iter().filter(|(_, m)| m.collisions > 0).count() as u64,
        failures: runs
            .iter()
            .filter_map(|(seed, m)| {
                m.failure.as_ref().map(|r| Failure {
                    seed: *seed,
                    reason: r.clone(),
                })
            })
            .collect(),
        mean_error_um: Spread {
            mean,
            p50: nearest_rank(&errs, 0.5),
            p95: nearest_rank(&errs, 0.95),
            max: errs.last().copied().unwrap_or(0.0),
        },
        emergencies: runs.iter().map(|(_, m)| m.emergencies).sum(),
        replans: runs.iter().map(|(_, m)| m.replans).sum(),
        frame_compute_p99_ms: runs
            .iter()
            .map(|(_, m)| m.frame_compute_p99_ms)
            .fold(0.0, f64::max),
        faults_and_safety: helinav_harness::fault_summary::summarise_faults(runs),
    }
}

/// The batch's options as stored in a partial results file (compared by `helinav merge`).
fn parameters(args: &Args) -> serde_json::Value {
    serde_json::json!({
        "runs": args.runs,
        "controller": args.controller.controller,
        "sensor": args.flags.sensor,
        "disturbance_scale": args.flags.disturbance_scale,
        "local_planner": args.flags.local_planner,
    })
}

/// Most runs one `montecarlo` call does (each keeps its metrics in memory).
pub const MAX_RUNS: u64 = 100_000;

/// Runs `helinav montecarlo`.
pub fn run(args: Args) -> Result<(), CliError> {
    if args.runs == 0 || args.runs > MAX_RUNS {
        return Err(CliError::bad(format!(
            "--runs: must be in 1..={MAX_RUNS}, got {}",
            args.runs
        )));
    }
    let batch = Batch::load(&args.scenario, &args.batch.set, args.runs)?;
    let controller = args.controller.kind()?;
    let base = args.flags.options(controller, None, false)?;
    // Bad input is found once, before any run starts.
    for (_, sc) in &batch.points {
        apply_options(sc, &base).map_err(run_err)?;
    }
    let shard = match (&args.batch.shard, &args.batch.out) {
        (Some(s), Some(_)) => Some(batch::parse_shard(s, &|k| std::env::var(k).ok())?),
        (Some(_), None) => return Err(CliError::bad("--shard: needs --out DIR")),
        (None, Some(_)) => Some(batch::Shard { index: 1, count: 1 }),
        (None, None) => None,
    };
    let units = shard.map_or(0..batch.units(), |s| batch::share(batch.units(), s));

    let bar = ProgressBar::new(units.end - units.start);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} (eta {eta})")
            .map_err(CliError::failed)?
            .progress_chars("=> "),
    );
    bar.set_prefix(format!("helinav montecarlo: {}", batch.name));
    let results: Vec<Result<Row, CliError>> = units
        .clone()
        .into_par_iter()
        .map(|u| {
            let (point, seed) = batch.unit(u);
            let opts = RunOptions {
                seed: Some(seed),
                randomize: true,
                ..base.clone()
            };
            let r = run_scenario(&batch.points[point].1, &opts).map_err(run_err);
            bar.inc(1);
            r.map(|r| Row {
                point,
                seed,
                metrics: r.outcome.metrics,
            })
        })
        .collect();
    bar.finish_and_clear();
    let rows: Vec<Row> = results.into_iter().collect::<Result<_, _>>()?;
    if let (Some(shard), Some(dir)) = (shard, &args.batch.out) {
        let part = Partial {
            format: batch::FORMAT.to_string(),
            scenario: batch.name.clone(),
            scenario_file: args.scenario.display().to_string(),
            scenario_hash: batch.scenario_hash.clone(),
            parameters: parameters(&args),
            sets: batch::sets_text(&batch.sets),
            shard,
            runs: batch.runs,
            units: batch.units(),
            rows,
        };
        let path = dir.join(batch::partial_name(shard));
        let text = serde_json::to_string(&part).map_err(CliError::failed)?;
        batch::write_atomic(&path, text.as_bytes())?;
        eprintln!(
            "helinav montecarlo: shard {} of {}: units {}..{} of {}, wrote {}",
            shard.index,
            shard.count,
            units.start,
            units.end,
            batch.units(),
            path.display()
        );
        return Ok(());
    }
    report(&batch.name, &batch.labels(), &rows, args.json)
}

/// One grid point's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSummary {
    /// The overridden keys and their values.
    pub set: serde_json::Map<String, serde_json::Value>,
    /// The summary over this point's seeds.
    pub summary: Summary,
}

/// The summaries of a `--set` grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridSummary {
    /// Scenario name.
    pub scenario: String,
    /// One entry per grid point, in grid order.
    pub grid: Vec<PointSummary>,
}

/// The summaries of `rows` (sorted by grid point, then seed), one per grid point.
pub fn summarise_grid(scenario: &str, points: &[GridPoint], rows: &[Row]) -> GridSummary {
    let grid = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let runs: Vec<(u64, Metrics)> = rows
                .iter()
                .filter(|r| r.point == i)
                .map(|r| (r.seed, r.metrics.clone()))
                .collect();
            PointSummary {
                set: p
                    .iter()
                    .map(|(k, v)| {
                        (
                            k.clone(),
                            serde_json::to_value(v).unwrap_or(serde_json::Value::Null),
                        )
                    })
                    .collect(),
                summary: summarise(scenario, &runs),
            }
        })
        .collect();
    GridSummary {
        scenario: scenario.to_string(),
        grid,
    }
}

fn print_summary(s: &Summary) {
    outln!("scenario        {}", s.scenario);
    outln!("runs            {}", s.runs);
    outln!("reached         {} / {}", s.reached, s.runs);
    outln!("collision runs  {}", s.collision_runs);
    outln!(
        "mean_error_um   mean {:.3}  p50 {:.3}  p95 {:.3}  max {:.3}",
        s.mean_error_um.mean,
        s.mean_error_um.p50,
        s.mean_error_um.p95,
        s.mean_error_um.max
    );
    outln!("emergencies     {}   replans {}", s.emergencies, s.replans);
    outln!("frame p99 (max) {:.3} ms", s.frame_compute_p99_ms);
    let f = &s.faults_and_safety;
    outln!(
        "faults          {} runs with faults; {} coil faults detected, {} safe stops",
        f.runs_with_faults,
        f.coil_faults_detected,
        f.safe_stops
    );
    outln!(
        "safety          {} limit, {} NaN, {} watchdog, {} workspace violations; \
         {} collisions in successful runs",
        f.limit_violations,
        f.nan_commands,
        f.watchdog_violations,
        f.workspace_violations,
        f.collisions_in_successful_runs
    );
    outln!(
        "failures        {} safe stops with a reason, {} other",
        f.failures_safe_stop,
        f.failures_other
    );
    for f in &s.failures {
        outln!("failed: seed {}: {}", f.seed, f.reason);
    }
}

/// Prints the summary of `rows` (sorted by grid point, then seed) as `montecarlo` does: the
/// plain summary without a grid (`points` = one empty point), else one per grid point; exit 1
/// when any run failed. `helinav merge` ends here too.
pub fn report(
    scenario: &str,
    points: &[GridPoint],
    rows: &[Row],
    json: bool,
) -> Result<(), CliError> {
    let g = summarise_grid(scenario, points, rows);
    let plain = points.len() == 1 && points[0].is_empty();
    if json {
        let text = if plain {
            serde_json::to_string_pretty(&g.grid[0].summary)
        } else {
            serde_json::to_string_pretty(&g)
        };
        outln!("{}", text.map_err(CliError::failed)?);
    } else {
        for p in &g.grid {
            if !plain {
                let set: Vec<String> = p.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
                outln!("--set {}", set.join(" --set "));
            }
            print_summary(&p.summary);
        }
    }
    let failed: usize = g.grid.iter().map(|p| p.summary.failures.len()).sum();
    if failed == 0 {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{failed} of {} runs failed",
            rows.len()
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
        assert_eq!(nearest_rank(&v, 0.5), 5.0);
        assert_eq!(nearest_rank(&v, 0.95), 10.0);
        assert_eq!(nearest_rank(&v, 0.0), 1.0);
        assert_eq!(nearest_rank(&[], 0.5), 0.0);
    }
}
