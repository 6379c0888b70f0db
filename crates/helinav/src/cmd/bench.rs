//! `helinav bench --worlds N [--seed S] [--grades 0,1,2,3,4] [--local-planner iapf|apf|iapf,apf]
//! [--out DIR] [--threads K] [--worst W]`: the navigation benchmark (docs/design.md §3.11,
//! docs/navigation.md "Benchmark").
//!
//! World i (0-based) has grade `grades[i mod len]` and seed `S·1 000 000 + i`; the generator
//! (`helinav-worlds`) makes it and its oracle says whether it is feasible and how fast it could
//! be done. Every (world, local planner) pair runs on the twin through rayon
//! (`helinav_harness::run_scenario`, the per-frame log kept while it is measured), with a plain
//! progress line on stderr every 10 s. Outputs in DIR (default `runs/bench`):
//!
//! - `bench.json`: every world (grade, seed, the generator's record, the oracle, the outcome and
//!   its measures) and the summaries;
//! - `summary.md`: the tables per planner and grade (also printed on stdout) and every
//!   failure's reason, grouped;
//! - `success-vs-grade.{png,svg,pdf}`: the success rate per grade, one series per planner;
//! - `worlds/NAME.toml` and `worlds/NAME.{png,svg,pdf}` for the `--worst` worst runs (failures
//!   first, then by collision frames, then by time over optimal): `helinav simulate
//!   worlds/NAME.toml` re-runs one.
//!
//! Exit 0 when every feasible world was reached without a collision frame, 1 otherwise (after
//! writing everything), 2 on a bad argument. A run that panics is that world's failure
//! (`failed`, "the run could not be made: panicked: …"), not the end of the benchmark.

use crate::error::CliError;
use crate::report::bench::figures::{plot_success, plot_world};
use crate::report::bench::measures::{WorldMeasures, measure};
use crate::report::bench::summary::{BenchRow, GradeSummary, markdown, summarise_all, worst_first};
use crate::report::outputs::create_dir;
use helinav_harness::{RunOptions, run_scenario};
use helinav_planning::iapf::LocalPlannerKind;
use helinav_worlds::world::{ConcaveGroup, Mover, Passage};
use helinav_worlds::world_file::world_toml;
use helinav_worlds::{GeneratedWorld, MAX_GRADE, OracleResult, WorldError, generate};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Most worlds one call runs.
pub const MAX_WORLDS: usize = 100_000;

/// Arguments of `helinav bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of worlds, spread over the grades in turn.
    #[arg(long)]
    pub worlds: usize,
    /// Base seed: world i is generated from seed S·1 000 000 + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Grades, comma-separated (0 easiest … 4).
    #[arg(long, default_value = "0,1,2,3,4")]
    pub grades: String,
    /// Emergency local planner(s), comma-separated: iapf, apf (the plain-APF baseline), or both.
    #[arg(long, default_value = "iapf")]
    pub local_planner: String,
    /// Output folder.
    #[arg(long, default_value = "runs/bench")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// How many of the worst runs to save as scenario files and figures.
    #[arg(long, default_value_t = 5)]
    pub worst: usize,
}

/// The parsed grades (exit 2 on an unknown or repeated grade).
fn parse_grades(s: &str) -> Result<Vec<u8>, CliError> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim) {
        let g: u8 = part.parse().map_err(|_| {
            CliError::bad(format!(
                "--grades: `{part}` is not a grade (grades are 0..={MAX_GRADE}, comma-separated)"
            ))
        })?;
        if g > MAX_GRADE {
            return Err(CliError::bad(format!(
                "--grades: grade {g} does not exist (grades are 0..={MAX_GRADE})"
            )));
        }
        if out.contains(&g) {
            return Err(CliError::bad(format!("--grades: grade {g} is given twice")));
        }
        out.push(g);
    }
    Ok(out)
}

/// The parsed local planners (exit 2 on an unknown or repeated one).
fn parse_planners(s: &str) -> Result<Vec<LocalPlannerKind>, CliError> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim) {
        let k: LocalPlannerKind = part
            .parse()
            .map_err(|e| CliError::bad(format!("--local-planner: {e}")))?;
        if out.contains(&k) {
            return Err(CliError::bad(format!(
                "--local-planner: `{part}` is given twice"
            )));
        }
        out.push(k);
    }
    Ok(out)
}

/// The options checked, in the order the runs use them.
struct Plan {
    grades: Vec<u8>,
    planners: Vec<LocalPlannerKind>,
    pool: rayon::ThreadPool,
}

fn check(args: &Args) -> Result<Plan, CliError> {
    if args.worlds == 0 || args.worlds > MAX_WORLDS {
        return Err(CliError::bad(format!(
            "--worlds: must be in 1..={MAX_WORLDS}, got {}",
            args.worlds
        )));
    }
    if args.seed > u64::MAX / 1_000_000 - 1 {
        return Err(CliError::bad(format!(
            "--seed: must be at most {}, got {}",
            u64::MAX / 1_000_000 - 1,
            args.seed
        )));
    }
    let grades = parse_grades(&args.grades)?;
    let planners = parse_planners(&args.local_planner)?;
    if args.threads == Some(0) {
        return Err(CliError::bad("--threads: must be at least 1"));
    }
    if args.out.exists() && !args.out.is_dir() {
        return Err(CliError::bad(format!(
            "--out: {} exists and is not a folder",
            args.out.display()
        )));
    }
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(k) = args.threads {
        b = b.num_threads(k);
    }
    let pool = b.build().map_err(CliError::failed)?;
    Ok(Plan {
        grades,
        planners,
        pool,
    })
}

/// Progress on stderr: a plain line at most every 10 s, and at the end.
struct Progress {
    total: usize,
    done: AtomicUsize,
    reached: AtomicUsize,
    start: Instant,
    last: Mutex<f64>,
}

impl Progress {
    fn tick(&self, reached: bool) {
        let done = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if reached {
            self.reached.fetch_add(1, Ordering::SeqCst);
        }
        let t = self.start.elapsed().as_secs_f64();
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if done == self.total || t - *last >= 10.0 {
            *last = t;
            eprintln!(
                "helinav bench: {done}/{} runs done, {} reached, {t:.0} s elapsed",
                self.total,
                self.reached.load(Ordering::SeqCst)
            );
        }
    }
}

/// Runs one world with one local planner and measures it.
fn run_world(
    index: usize,
    grade: u8,
    seed: u64,
    world: &Result<GeneratedWorld, String>,
    planner: LocalPlannerKind,
) -> BenchRow {
    let started = Instant::now();
    let mut row = BenchRow {
        index,
        grade,
        seed,
        local_planner: planner.as_str().to_string(),
        world: world.clone(),
        measures: Err("not run: the generator found no feasible world".into()),
        wall_s: 0.0,
        track: Vec::new(),
        compute_ms: Vec::new(),
        cpu_ms: Vec::new(),
    };
    let Ok(w) = world else {
        return row;
    };
    let mut sc = w.scenario.clone();
    sc.replanner.kind = planner;
    if let Ok(w) = row.world.as_mut() {
        w.scenario.replanner.kind = planner;
    }
    let opts = RunOptions {
        keep_log: true,
        ..RunOptions::default()
    };
    // A panic in the navigation stack is one world's failure, reported with its message, not
    // the end of the benchmark.
    let result =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_scenario(&sc, &opts)))
            .unwrap_or_else(|p| {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic".into());
                Err(helinav_harness::RunError::Failed(format!(
                    "panicked: {msg}"
                )))
            });
    match result {
        Ok(r) => {
            row.measures = Ok(measure(w, &r));
            if let Some(nav) = &r.nav {
                let n = nav.true_track.len();
                row.track = nav
                    .true_track
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| i % 10 == 0 || i + 1 == n)
                    .map(|(_, (_, p))| *p)
                    .collect();
            }
            row.compute_ms = r.outcome.log.iter().map(|x| x.compute_ms as f32).collect();
            row.cpu_ms = r
                .nav
                .as_ref()
                .map(|n| n.cpu_ms.iter().map(|&x| x as f32).collect())
                .unwrap_or_default();
        }
        Err(e) => row.measures = Err(format!("the run could not be made: {e}")),
    }
    row.wall_s = started.elapsed().as_secs_f64();
    row
}

/// One world in bench.json.
#[derive(Serialize)]
struct WorldJson<'a> {
    index: usize,
    grade: u8,
    seed: u64,
    name: String,
    local_planner: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    generation_error: Option<&'a str>,
    rejected_draws: usize,
    rejected_reasons: BTreeMap<String, usize>,
    oracle: Option<&'a OracleResult>,
    concave_groups: &'a [ConcaveGroup],
    passages: &'a [Passage],
    movers: &'a [Mover],
    outcome: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
    measures: Option<&'a WorldMeasures>,
    wall_s: f64,
}

fn world_json(r: &BenchRow) -> WorldJson<'_> {
    let w = r.world.as_ref().ok();
    let mut rejected_reasons = BTreeMap::new();
    for why in w.map_or(&[][..], |w| &w.rejected[..]) {
        *rejected_reasons
            .entry(crate::report::bench::summary::reason_kind(why))
            .or_insert(0) += 1;
    }
    let (outcome, reason) = match &r.world {
        Err(e) => ("not-generated".to_string(), Some(e.clone())),
        Ok(_) => r.outcome(),
    };
    WorldJson {
        index: r.index,
        grade: r.grade,
        seed: r.seed,
        name: r.name(),
        local_planner: &r.local_planner,
        generation_error: r.world.as_ref().err().map(String::as_str),
        rejected_draws: w.map_or(0, |w| w.rejected.len()),
        rejected_reasons,
        oracle: w.map(|w| &w.oracle),
        concave_groups: w.map_or(&[][..], |w| &w.concave_groups[..]),
        passages: w.map_or(&[][..], |w| &w.passages[..]),
        movers: w.map_or(&[][..], |w| &w.movers[..]),
        outcome,
        reason,
        measures: r.measures.as_ref().ok(),
        wall_s: r.wall_s,
    }
}

/// bench.json.
#[derive(Serialize)]
struct BenchJson<'a> {
    format: &'static str,
    command: &'a str,
    worlds: usize,
    seed: u64,
    grades: &'a [u8],
    local_planners: &'a [String],
    summaries: &'a [GradeSummary],
    runs: Vec<WorldJson<'a>>,
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
}

/// The command line as given (for the outputs' headers).
fn command_line(args: &Args, plan: &Plan) -> String {
    let mut s = format!(
        "helinav bench --worlds {} --seed {} --grades {} --local-planner {}",
        args.worlds,
        args.seed,
        plan.grades
            .iter()
            .map(u8::to_string)
            .collect::<Vec<_>>()
            .join(","),
        plan.planners
            .iter()
            .map(|k| k.as_str())
            .collect::<Vec<_>>()
            .join(",")
    );
    if let Some(k) = args.threads {
        s.push_str(&format!(" --threads {k}"));
    }
    s
}

/// Runs `helinav bench`.
pub fn run(args: Args) -> Result<(), CliError> {
    let plan = check(&args)?;
    let command = command_line(&args, &plan);
    let jobs: Vec<(usize, u8, u64)> = (0..args.worlds)
        .map(|i| {
            let g = plan.grades[i % plan.grades.len()];
            (i, g, args.seed * 1_000_000 + i as u64)
        })
        .collect();
    eprintln!(
        "helinav bench: generating {} worlds (grades {:?})",
        jobs.len(),
        plan.grades
    );
    let worlds: Vec<Result<GeneratedWorld, String>> = plan.pool.install(|| {
        jobs.par_iter()
            .map(|&(_, g, seed)| match generate(g, seed) {
                Ok(w) => Ok(Ok(w)),
                Err(e @ WorldError::NoFeasibleWorld { .. }) => Ok(Err(e.to_string())),
                Err(e) => Err(CliError::failed(e)),
            })
            .collect::<Result<Vec<_>, CliError>>()
    })?;
    let runs: Vec<(usize, LocalPlannerKind)> = (0..jobs.len())
        .flat_map(|i| plan.planners.iter().map(move |&k| (i, k)))
        .collect();
    let progress = Progress {
        total: runs.len(),
        done: AtomicUsize::new(0),
        reached: AtomicUsize::new(0),
        start: Instant::now(),
        last: Mutex::new(0.0),
    };
    let rows: Vec<BenchRow> = plan.pool.install(|| {
        runs.par_iter()
            .map(|&(i, k)| {
                let (index, grade, seed) = jobs[i];
                let row = run_world(index, grade, seed, &worlds[i], k);
                progress.tick(row.reached());
                row
            })
            .collect()
    });
    let planners: Vec<String> = plan
        .planners
        .iter()
        .map(|k| k.as_str().to_string())
        .collect();
    let summaries = summarise_all(&rows, &planners, &plan.grades);
    let out = &args.out;
    create_dir(&out.join("worlds"))?;
    let doc = BenchJson {
        format: "helinav-bench-1",
        command: &command,
        worlds: args.worlds,
        seed: args.seed,
        grades: &plan.grades,
        local_planners: &planners,
        summaries: &summaries,
        runs: rows.iter().map(world_json).collect(),
    };
    let text = serde_json::to_string_pretty(&doc).map_err(CliError::failed)?;
    write(&out.join("bench.json"), &(text + "\n"))?;
    let md = markdown(&summaries, &command);
    write(&out.join("summary.md"), &md)?;
    plot_success(out, &summaries, &planners)?;
    let several = planners.len() > 1;
    for r in worst_first(&rows).into_iter().take(args.worst) {
        let Ok(w) = &r.world else { continue };
        let stem = if several {
            format!("{}-{}", r.name(), r.local_planner)
        } else {
            r.name()
        };
        let toml = world_toml(w, &w.scenario).map_err(CliError::failed)?;
        write(&out.join("worlds").join(format!("{stem}.toml")), &toml)?;
        plot_world(&out.join("worlds"), &stem, r)?;
    }
    out!("{md}");
    eprintln!("helinav bench: wrote {}", out.display());
    let failed = rows.iter().filter(|r| r.is_failure()).count();
    if failed == 0 {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{failed} of {} runs failed (a feasible world not reached, or a collision): see {}",
            rows.len(),
            out.join("summary.md").display()
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grades_and_planners_parse_or_say_why() {
        assert_eq!(parse_grades("0,2, 4").unwrap(), vec![0, 2, 4]);
        for bad in ["", "5", "a", "1,1", "-1"] {
            let e = parse_grades(bad).unwrap_err();
            assert_eq!(e.code(), 2, "{bad}");
            assert!(e.to_string().starts_with("--grades"), "{e}");
        }
        assert_eq!(
            parse_planners("iapf,apf").unwrap(),
            vec![LocalPlannerKind::Iapf, LocalPlannerKind::Apf]
        );
        assert_eq!(parse_planners("dwa").unwrap_err().code(), 2);
        assert_eq!(parse_planners("apf,apf").unwrap_err().code(), 2);
    }
}
