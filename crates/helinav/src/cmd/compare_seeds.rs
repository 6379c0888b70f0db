//! `helinav compare --seeds A..=B [--sweep KEY=V1,V2,...]`: every controller over a range of
//! seeds (and, with `--sweep`, at every value of one scenario key), in parallel (rayon),
//! reduced to mean ± sd per controller (sample standard deviation over the seeds).
//!
//! Output: a plain-text table per sweep value on stdout (`--json`: one JSON document instead),
//! `compare.md` (the same tables in Markdown) and `compare.json` in the output folder. Besides
//! the table, the per-seed ESO ablation ratios tracking_error(plos-pid) ÷
//! tracking_error(plos-pid-eso) and the same for mean_error_um (min / mean / max over seeds).

use crate::error::CliError;
use helinav_control::ControllerKind;
use helinav_harness::apply_options;
use helinav_harness::{RunOptions, run_scenario};
use helinav_scenario::Scenario;
use helinav_scenario::overrides;
use helinav_supervisor::metrics::Metrics;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// Most seeds one `--seeds` may name.
pub const MAX_SEEDS: u64 = 10_000;

/// Parses `--seeds`: `A..=B`, `A..B` (B excluded), `A-B`, or a comma list without repeats; the
/// count is checked before anything is allocated.
pub fn parse_seeds(s: &str) -> Result<Vec<u64>, CliError> {
    let bad = |why: &str| CliError::bad(format!("--seeds: {why} (got `{s}`; e.g. 1..=10)"));
    let num = |t: &str| {
        t.trim()
            .parse::<u64>()
            .map_err(|_| bad("not a seed number"))
    };
    // A range is checked for its size before anything is allocated.
    let range = |a: u64, b_incl: Option<u64>| -> Result<Vec<u64>, CliError> {
        let Some(b) = b_incl.filter(|b| *b >= a) else {
            return Err(bad("no seed in the range"));
        };
        if b - a >= MAX_SEEDS {
            return Err(bad(&format!("at most {MAX_SEEDS} seeds")));
        }
        Ok((a..=b).collect())
    };
    let seeds: Vec<u64> = if let Some((a, b)) = s.split_once("..=") {
        range(num(a)?, Some(num(b)?))?
    } else if let Some((a, b)) = s.split_once("..") {
        range(num(a)?, num(b)?.checked_sub(1))?
    } else if let Some((a, b)) = s.split_once('-') {
        range(num(a)?, Some(num(b)?))?
    } else {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() as u64 > MAX_SEEDS {
            return Err(bad(&format!("at most {MAX_SEEDS} seeds")));
        }
        let v: Vec<u64> = parts.into_iter().map(num).collect::<Result<_, _>>()?;
        let mut sorted = v.clone();
        sorted.sort_unstable();
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(bad(&format!("seed {} is given twice", w[0])));
        }
        v
    };
    if seeds.is_empty() {
        return Err(bad("no seed in the range"));
    }
    Ok(seeds)
}

/// A parsed `--sweep KEY=V1,V2,...`: the grammar of `montecarlo --set`
/// ([`helinav_scenario::overrides::parse_set`]), numbers only.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// The scenario key (or `calibration`, see `helinav_scenario::sweep`).
    pub key: String,
    /// The values.
    pub values: Vec<f64>,
    /// The values as TOML (an integer stays an integer for integer keys).
    #[serde(skip)]
    pub toml: Vec<toml::Value>,
}

/// Parses `--sweep`.
pub fn parse_sweep(s: &str) -> Result<Sweep, CliError> {
    let bad = |why: String| {
        CliError::bad(format!(
            "--sweep: {why} (got `{s}`; e.g. disturbance.scale=0,0.5,1,2,4)"
        ))
    };
    let set = overrides::parse_set(s).map_err(|e| bad(e.message))?;
    let values = set
        .values
        .iter()
        .map(|v| match v {
            toml::Value::Float(x) if x.is_finite() => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        })
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| bad("every value must be a finite number".into()))?;
    if values.len() > 100 {
        return Err(bad("at most 100 values".into()));
    }
    Ok(Sweep {
        key: set.key,
        values,
        toml: set.values,
    })
}

/// The scenario file at `path` at each sweep value (or as it is without a sweep), each
/// decoded and validated with the value applied as an override (exit 2 naming the key).
pub fn sweep_scenarios(path: &Path, sweep: Option<&Sweep>) -> Result<Vec<Scenario>, CliError> {
    let Some(sw) = sweep else {
        return Ok(vec![super::common::load(path)?]);
    };
    let text = helinav_core::regular_file::read_regular_to_string(path)
        .map_err(|e| CliError::bad(format!("{}: cannot read: {e}", path.display())))?;
    let base_dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| ".".into());
    let file = path.display().to_string();
    sw.toml
        .iter()
        .map(|v| {
            let point = helinav_scenario::sweep::point(&sw.key, v)
                .map_err(|e| CliError::bad(format!("--sweep: {e}")))?;
            overrides::scenario_with(&text, &file, &base_dir, &point)
                .map_err(|e| CliError::bad(format!("--sweep: {e}")))
        })
        .collect()
}

/// Mean, sample standard deviation, range and count of one metric over seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stat {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; 0 for one value).
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Values (runs where the metric exists).
    pub n: usize,
}

/// The [`Stat`] of `v` (`None` when empty).
pub fn stat(v: &[f64]) -> Option<Stat> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    Some(Stat {
        mean,
        sd,
        min: v.iter().copied().fold(f64::INFINITY, f64::min),
        max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        n: v.len(),
    })
}

/// One controller over the seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Controller kind.
    pub controller: String,
    /// Runs.
    pub runs: usize,
    /// Runs that reached the end.
    pub reached: usize,
    /// Runs with a collision.
    pub collision_runs: usize,
    /// Collision frames over all runs.
    pub collisions: u64,
    /// Runs that settled (have a tracking_error_um).
    pub settled: usize,
    /// mean_error_um.
    pub mean_error_um: Option<Stat>,
    /// tracking_error_um (settled runs only).
    pub tracking_error_um: Option<Stat>,
    /// steady_error_um.
    pub steady_error_um: Option<Stat>,
    /// steady_heading_error_rad (N-rotation window).
    pub steady_heading_error_rad: Option<Stat>,
    /// steady_heading_error_1rot_rad.
    pub steady_heading_error_1rot_rad: Option<Stat>,
    /// max_error_um.
    pub max_error_um: Option<Stat>,
    /// settling_time_s (settled runs only).
    pub settling_time_s: Option<Stat>,
}

/// Per-seed ratio of a metric between two controllers.
#[derive(Debug, Clone, Serialize)]
pub struct Ratio {
    /// Numerator controller.
    pub of: String,
    /// Denominator controller.
    pub to: String,
    /// Metric.
    pub metric: String,
    /// Per seed (seed, ratio), seeds where both exist.
    pub per_seed: Vec<(u64, f64)>,
    /// Over the seeds.
    pub stat: Option<Stat>,
}

/// Every controller at one sweep value.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// The sweep value (`None` without `--sweep`).
    pub value: Option<f64>,
    /// Per controller.
    pub rows: Vec<Row>,
    /// ESO ablation ratios.
    pub ratios: Vec<Ratio>,
}

fn row(kind: ControllerKind, runs: &[&Metrics]) -> Row {
    let col = |f: &dyn Fn(&Metrics) -> Option<f64>| {
        stat(&runs.iter().filter_map(|m| f(m)).collect::<Vec<f64>>())
    };
    Row {
        controller: kind.as_str().to_string(),
        runs: runs.len(),
        reached: runs.iter().filter(|m| m.reached_goal).count(),
        collision_runs: runs.iter().filter(|m| m.collisions > 0).count(),
        collisions: runs.iter().map(|m| m.collisions).sum(),
        settled: runs
            .iter()
            .filter(|m| m.tracking_error_um.is_some())
            .count(),
        mean_error_um: col(&|m| Some(m.mean_error_um)),
        tracking_error_um: col(&|m| m.tracking_error_um),
        steady_error_um: col(&|m| Some(m.steady_error_um)),
        steady_heading_error_rad: col(&|m| Some(m.steady_heading_error_rad)),
        steady_heading_error_1rot_rad: col(&|m| Some(m.steady_heading_error_1rot_rad)),
        max_error_um: col(&|m| Some(m.max_error_um)),
        settling_time_s: col(&|m| m.settling_time_s),
    }
}

fn ratio(
    runs: &[(u64, ControllerKind, &Metrics)],
    of: ControllerKind,
    to: ControllerKind,
    metric: &str,
    f: fn(&Metrics) -> Option<f64>,
) -> Ratio {
    let mut per_seed = Vec::new();
    for (seed, k, m) in runs {
        if *k != of {
            continue;
        }
        let den = runs
            .iter()
            .find(|(s, k2, _)| s == seed && *k2 == to)
            .and_then(|(_, _, m2)| f(m2));
        if let (Some(a), Some(b)) = (f(m), den)
            && b > 0.0
        {
            per_seed.push((*seed, a / b));
        }
    }
    let v: Vec<f64> = per_seed.iter().map(|x| x.1).collect();
    Ratio {
        of: of.as_str().into(),
        to: to.as_str().into(),
        metric: metric.into(),
        stat: stat(&v),
        per_seed,
    }
}

/// Reduces the runs of one sweep value (seed, controller, metrics) to a [`Group`].
pub fn group(value: Option<f64>, runs: &[(u64, ControllerKind, &Metrics)]) -> Group {
    let rows = ControllerKind::ALL
        .iter()
        .filter_map(|&k| {
            let mine: Vec<&Metrics> = runs
                .iter()
                .filter(|(_, k2, _)| *k2 == k)
                .map(|x| x.2)
                .collect();
            (!mine.is_empty()).then(|| row(k, &mine))
        })
        .collect();
    use ControllerKind::{PlosPid, PlosPidEso, PlosPidEsoh};
    let ratios = vec![
        ratio(runs, PlosPid, PlosPidEso, "tracking_error_um", |m| {
            m.tracking_error_um
        }),
        ratio(runs, PlosPidEsoh, PlosPidEso, "tracking_error_um", |m| {
            m.tracking_error_um
        }),
        ratio(runs, PlosPid, PlosPidEso, "mean_error_um", |m| {
            Some(m.mean_error_um)
        }),
    ];
    Group {
        value,
        rows,
        ratios,
    }
}

fn pm(s: &Option<Stat>, digits: usize) -> String {
    match s {
        Some(s) => format!("{:.*} ± {:.*}", digits, s.mean, digits, s.sd),
        None => "–".into(),
    }
}

const HEADERS: [&str; 9] = [
    "controller",
    "mean |E_d| µm",
    "tracking |E_d| µm",
    "steady |E_d| µm",
    "steady |E_θ| rad (N rot)",
    "steady |E_θ| rad (1 rot)",
    "max |E_d| µm",
    "collisions",
    "reached",
];

fn cells(r: &Row) -> Vec<String> {
    vec![
        r.controller.clone(),
        pm(&r.mean_error_um, 2),
        if r.settled < r.runs {
            format!(
                "{} ({}/{} settled)",
                pm(&r.tracking_error_um, 2),
                r.settled,
                r.runs
            )
        } else {
            pm(&r.tracking_error_um, 2)
        },
        pm(&r.steady_error_um, 2),
        pm(&r.steady_heading_error_rad, 4),
        pm(&r.steady_heading_error_1rot_rad, 4),
        pm(&r.max_error_um, 1),
        r.collisions.to_string(),
        format!("{}/{}", r.reached, r.runs),
    ]
}

fn ratio_lines(g: &Group) -> Vec<String> {
    g.ratios
        .iter()
        .filter_map(|r| {
            r.stat.map(|s| {
                format!(
                    "{} ÷ {} ({}): min {:.2}, mean {:.2}, max {:.2} over {} seeds",
                    r.of, r.to, r.metric, s.min, s.mean, s.max, s.n
                )
            })
        })
        .collect()
}

fn title(sweep: Option<&Sweep>, g: &Group) -> Option<String> {
    match (sweep, g.value) {
        (Some(s), Some(v)) => Some(format!("{} = {}", s.key, v)),
        _ => None,
    }
}

/// The tables as aligned plain text (for the terminal).
pub fn plain_text(sweep: Option<&Sweep>, seeds: &[u64], groups: &[Group]) -> String {
    let mut out = format!(
        "seeds {}–{} ({} runs per controller); mean ± sd over seeds\n",
        seeds.first().unwrap_or(&0),
        seeds.last().unwrap_or(&0),
        seeds.len()
    );
    for g in groups {
        if let Some(t) = title(sweep, g) {
            out.push_str(&format!("\n{t}\n"));
        } else {
            out.push('\n');
        }
        let mut rows: Vec<Vec<String>> = vec![HEADERS.iter().map(|h| h.to_string()).collect()];
        rows.extend(g.rows.iter().map(cells));
        let widths: Vec<usize> = (0..HEADERS.len())
            .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
            .collect();
        for (i, r) in rows.iter().enumerate() {
            let line: Vec<String> = r
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c}{}", " ".repeat(w - c.chars().count())))
                .collect();
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
            if i == 0 {
                let total: usize = widths.iter().sum::<usize>() + 2 * (widths.len() - 1);
                out.push_str(&"-".repeat(total));
                out.push('\n');
            }
        }
        for l in ratio_lines(g) {
            out.push_str(&format!("{l}\n"));
        }
    }
    out
}

/// The same tables in Markdown (`compare.md`).
pub fn markdown(scenario: &str, sweep: Option<&Sweep>, seeds: &[u64], groups: &[Group]) -> String {
    let esc = |s: &str| s.replace('|', "\\|");
    let mut out = format!(
        "# {scenario}: every controller over seeds {}–{} (mean ± sd)\n",
        seeds.first().unwrap_or(&0),
        seeds.last().unwrap_or(&0)
    );
    for g in groups {
        out.push('\n');
        if let Some(t) = title(sweep, g) {
            out.push_str(&format!("## {t}\n\n"));
        }
        out.push_str(&format!(
            "| {} |\n|{}\n",
            HEADERS.map(esc).join(" | "),
            "---|".repeat(HEADERS.len())
        ));
        for r in &g.rows {
            out.push_str(&format!(
                "| {} |\n",
                cells(r)
                    .iter()
                    .map(|c| esc(c))
                    .collect::<Vec<_>>()
                    .join(" | ")
            ));
        }
        out.push('\n');
        for l in ratio_lines(g) {
            out.push_str(&format!("- {l}\n"));
        }
    }
    out
}

/// Runs every controller × seed (× sweep value) and writes / prints the summary. Returns
/// the failures (controller, value, seed, reason).
pub fn run(
    scenarios: &[Scenario],
    base: &RunOptions,
    seeds: &[u64],
    sweep: Option<&Sweep>,
    out: &Path,
    json: bool,
) -> Result<Vec<String>, CliError> {
    // Every scenario is built and validated before any run (exit 2 on bad input).
    let values: Vec<Option<f64>> = match sweep {
        Some(s) => s.values.iter().map(|v| Some(*v)).collect(),
        None => vec![None],
    };
    assert_eq!(
        values.len(),
        scenarios.len(),
        "one scenario per sweep value"
    );
    let name = scenarios[0].name.clone();
    for s in scenarios {
        apply_options(s, base).map_err(super::common::run_err)?;
    }
    std::fs::create_dir_all(out)?;
    let jobs: Vec<(usize, ControllerKind, u64)> = (0..values.len())
        .flat_map(|i| {
            ControllerKind::ALL
                .into_iter()
                .flat_map(move |k| seeds.iter().map(move |&s| (i, k, s)))
        })
        .collect();
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} (eta {eta})")
            .map_err(CliError::failed)?
            .progress_chars("=> "),
    );
    bar.set_prefix(format!("helinav compare: {name}"));
    let results: Vec<Result<(usize, ControllerKind, u64, Metrics), CliError>> = jobs
        .par_iter()
        .map(|&(i, k, seed)| {
            let opts = RunOptions {
                controller: Some(k),
                seed: Some(seed),
                keep_log: false,
                ..base.clone()
            };
            let r = run_scenario(&scenarios[i], &opts).map_err(super::common::run_err);
            bar.inc(1);
            r.map(|r| (i, k, seed, r.outcome.metrics))
        })
        .collect();
    bar.finish_and_clear();
    let results: Vec<(usize, ControllerKind, u64, Metrics)> =
        results.into_iter().collect::<Result<_, _>>()?;
    let groups: Vec<Group> = values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let mine: Vec<(u64, ControllerKind, &Metrics)> = results
                .iter()
                .filter(|r| r.0 == i)
                .map(|r| (r.2, r.1, &r.3))
                .collect();
            group(*v, &mine)
        })
        .collect();
    let runs: Vec<&Metrics> = results.iter().map(|r| &r.3).collect();
    let doc = serde_json::json!({
        "scenario": name,
        "seeds": seeds,
        "sweep": sweep,
        "groups": groups,
        "runs": runs,
    });
    let text = serde_json::to_string_pretty(&doc).map_err(CliError::failed)?;
    std::fs::write(out.join("compare.json"), text.clone() + "\n")?;
    std::fs::write(
        out.join("compare.md"),
        markdown(&name, sweep, seeds, &groups),
    )?;
    if json {
        outln!("{text}");
    } else {
        out!("{}", plain_text(sweep, seeds, &groups));
        outln!("outputs in {}/", out.display());
    }
    Ok(results
        .iter()
        .filter_map(|(i, k, seed, m)| {
            m.failure.as_ref().map(|f| {
                let at = values[*i].map_or(String::new(), |v| format!(" at {v}"));
                format!("{k}{at} seed {seed}: {f}")
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_and_sweeps_parse() {
        assert_eq!(
            parse_seeds("1..=10").unwrap(),
            (1..=10).collect::<Vec<u64>>()
        );
        assert_eq!(parse_seeds("3..5").unwrap(), vec![3, 4]);
        assert_eq!(parse_seeds("2-4").unwrap(), vec![2, 3, 4]);
        assert_eq!(parse_seeds("7,1").unwrap(), vec![7, 1]);
        assert_eq!(parse_seeds("1..=10000").unwrap().len(), 10_000);
        assert_eq!(
            parse_seeds("18446744073709551610..=18446744073709551615")
                .unwrap()
                .len(),
            6
        );
        for bad in [
            "",
            "5..=1",
            "5..5",
            "0..0",
            "a..=3",
            "1..=x",
            "1,,2",
            "1..=10001",
            "1..=18446744073709551615",
            "0..18446744073709551615",
            "1..=4000000000",
            "1-4000000000",
            "1,1,1",
            "3,2,3",
        ] {
            assert!(parse_seeds(bad).is_err(), "{bad}");
        }
        let s = parse_sweep("disturbance.scale=0,0.5,1").unwrap();
        assert_eq!(s.key, "disturbance.scale");
        assert_eq!(s.values, vec![0.0, 0.5, 1.0]);
        assert_eq!(
            parse_sweep("metrics.course_rotations=1,8").unwrap().toml,
            vec![toml::Value::Integer(1), toml::Value::Integer(8)]
        );
        for bad in ["disturbance.scale", "=1", "k=1,nan", "k=", "k=1,x", "k=1,1"] {
            assert!(parse_sweep(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn stat_by_hand() {
        let s = stat(&[1.0, 2.0, 3.0, 6.0]).unwrap();
        assert_eq!((s.mean, s.min, s.max, s.n), (3.0, 1.0, 6.0, 4));
        // Σ(x − 3)² = 4 + 1 + 0 + 9 = 14; / 3.
        assert!((s.sd - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(stat(&[2.5]).unwrap().sd, 0.0);
        assert!(stat(&[]).is_none());
    }
}
