//! `helinav gridbench MAP.map SCEN.map.scen [--planner jps|astar|jps-block|all] [--json]`
//! (docs/design.md §5): runs the grid planners on every problem of a Moving AI scenario file, checks
//! each length against the file's optimum and reports times.
//!
//! Exit codes: 0 when every planner found every path at the optimal length; 1 when a length
//! differs from the optimum (or a path is missing); 2 on bad input (map or scenario file
//! malformed, a scenario that does not fit the map, naming the line).

use crate::error::CliError;
use helinav_planning::{
    PlannerKind, Scenario, SearchContext, read_movingai_map, read_movingai_scen,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `helinav gridbench`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Moving AI `.map` file.
    pub map: PathBuf,
    /// Moving AI `.map.scen` file for that map.
    pub scen: PathBuf,
    /// Planner: `astar`, `jps`, `jps-block`, or `all` (the three, on the same queries).
    #[arg(long, default_value = "all")]
    pub planner: String,
    /// Print one JSON document on stdout (docs/design.md §5).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct ResultOut {
    index: usize,
    planner: &'static str,
    length: Option<f64>,
    expanded: usize,
    time_us: f64,
}

#[derive(Serialize, Default, Clone, Copy)]
struct Total {
    time_us: f64,
    expanded: usize,
}

#[derive(Serialize)]
struct Report {
    map: String,
    scenarios: usize,
    results: Vec<ResultOut>,
    totals: BTreeMap<&'static str, Total>,
}

/// Runs `helinav gridbench`.
pub fn run(args: Args) -> Result<(), CliError> {
    let planners: Vec<PlannerKind> = if args.planner == "all" {
        PlannerKind::ALL.to_vec()
    } else {
        vec![
            args.planner
                .parse()
                .map_err(|e: String| CliError::bad(format!("--planner: {e} (or all)")))?,
        ]
    };
    let grid = read_movingai_map(&args.map, 1.0).map_err(CliError::bad)?;
    let scen = read_movingai_scen(&args.scen).map_err(CliError::bad)?;
    check_scenarios(&args, &grid, &scen)?;

    let mut ctx = SearchContext::new();
    let mut results = Vec::with_capacity(scen.len() * planners.len());
    let mut totals: BTreeMap<&'static str, Total> = BTreeMap::new();
    let mut wrong: BTreeMap<&'static str, Vec<usize>> = BTreeMap::new();
    for &kind in &planners {
        let name = kind.name();
        let total = totals.entry(name).or_default();
        for s in &scen {
            let t0 = Instant::now();
            let r = match kind {
                PlannerKind::AStar => ctx.astar(&grid, s.start, s.goal),
                PlannerKind::Jps => ctx.jps(&grid, s.start, s.goal),
                PlannerKind::JpsBlock => ctx.jps_block(&grid, s.start, s.goal),
            };
            let time_us = t0.elapsed().as_secs_f64() * 1e6;
            let (length, expanded) = match &r {
                Ok(p) => (Some(p.cost), p.expanded),
                Err(_) => (None, 0),
            };
            if !length.is_some_and(|l| s.is_optimal(l)) {
                wrong.entry(name).or_default().push(s.index);
            }
            total.time_us += time_us;
            total.expanded += expanded;
            results.push(ResultOut {
                index: s.index,
                planner: name,
                length,
                expanded,
                time_us,
            });
        }
    }

    if args.json {
        let report = Report {
            map: args.map.display().to_string(),
            scenarios: scen.len(),
            results,
            totals: totals.clone(),
        };
        outln!(
            "{}",
            serde_json::to_string(&report).map_err(|e| CliError::failed(format!("JSON: {e}")))?
        );
    } else {
        outln!(
            "{}: {} × {} cells, {} scenarios from {}",
            args.map.display(),
            grid.width,
            grid.height,
            scen.len(),
            args.scen.display()
        );
        outln!(
            "{:<10} {:>9} {:>12} {:>11} {:>12} {:>10}",
            "planner",
            "optimal",
            "total ms",
            "µs/query",
            "expanded",
            "vs astar"
        );
        let astar_t = totals.get("astar").map(|t| t.time_us);
        for &kind in &planners {
            let t = totals[kind.name()];
            let bad = wrong.get(kind.name()).map_or(0, Vec::len);
            outln!(
                "{:<10} {:>9} {:>12.1} {:>11.1} {:>12} {:>10}",
                kind.name(),
                format!("{}/{}", scen.len() - bad, scen.len()),
                t.time_us / 1e3,
                t.time_us / scen.len().max(1) as f64,
                t.expanded,
                astar_t.map_or("-".to_string(), |a| format!("{:.1}×", a / t.time_us))
            );
        }
    }
    if !wrong.is_empty() {
        let detail: Vec<String> = wrong
            .iter()
            .map(|(p, v)| {
                let shown: Vec<String> = v.iter().take(5).map(|i| i.to_string()).collect();
                format!("{p}: {} (indices {}…)", v.len(), shown.join(", "))
            })
            .collect();
        return Err(CliError::failed(format!(
            "lengths differ from the optimum of {}: {}",
            args.scen.display(),
            detail.join("; ")
        )));
    }
    Ok(())
}

/// Every scenario must fit the map: same size, start and goal free (exit 2 naming the line).
fn check_scenarios(
    args: &Args,
    grid: &helinav_planning::OccupancyGrid,
    scen: &[Scenario],
) -> Result<(), CliError> {
    if scen.is_empty() {
        return Err(CliError::bad(format!(
            "{}: holds no scenario (only the version line)",
            args.scen.display()
        )));
    }
    let map_name = args.map.file_name().and_then(|n| n.to_str()).unwrap_or("");
    for s in scen {
        // The file names its map (a path in the benchmark's own tree): its last component
        // must be the map given.
        let named = s.map.rsplit(['/', '\\']).next().unwrap_or("");
        if named != map_name {
            return Err(CliError::bad(format!(
                "{}:{}: scenario {} is for the map `{}`, not {}",
                args.scen.display(),
                s.index + 2,
                s.index,
                s.map,
                args.map.display()
            )));
        }
        let at = format!(
            "{}:{}: scenario {}",
            args.scen.display(),
            s.index + 2,
            s.index
        );
        if (s.width, s.height) != (grid.width, grid.height) {
            return Err(CliError::bad(format!(
                "{at}: states a {} × {} map but {} is {} × {}",
                s.width,
                s.height,
                args.map.display(),
                grid.width,
                grid.height
            )));
        }
        for (name, p) in [("start", s.start), ("goal", s.goal)] {
            if grid.is_blocked(p.0, p.1) {
                return Err(CliError::bad(format!(
                    "{at}: {name} ({}, {}) is a blocked cell of {}",
                    p.0,
                    p.1,
                    args.map.display()
                )));
            }
        }
    }
    Ok(())
}
