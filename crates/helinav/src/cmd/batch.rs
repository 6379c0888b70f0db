//! Sharded and gridded Monte Carlo batches (docs/cluster.md): `helinav montecarlo ... --set
//! KEY=V1,V2,... --shard K/N --out DIR`.
//!
//! The *units* of a batch are (grid point, seed) pairs: with G grid points (the Cartesian
//! product of the `--set` lists, first key slowest; one point without `--set`) and `--runs R`,
//! unit `u` ∈ [0, G·R) is grid point `u / R` with seed `u % R + 1`. Shard K of N (K 1-based)
//! runs the contiguous range of units [⌊(K−1)·G·R/N⌋, ⌊K·G·R/N⌋), so the shares differ by at
//! most one unit and together cover every unit exactly once.
//!
//! A shard writes `DIR/shard-K-of-N.json` ([`Partial`]): the scenario's name, the FNV-1a 64 hash
//! of the scenario file's bytes, the batch's parameters, its share, and one row per unit with
//! the run's full metrics; written to a temporary file in `DIR` and renamed, so a reader never
//! sees half a file. `helinav merge` reads them back ([`read_partials`]).

use crate::cmd::common::load;
use crate::error::CliError;
use helinav_scenario::Scenario;
use helinav_scenario::overrides::{self, GridPoint, SetArg};
use helinav_supervisor::metrics::Metrics;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The `format` tag of a partial results file.
pub const FORMAT: &str = "helinav-montecarlo-shard/1";

/// `--set`, `--shard`, `--out` of `helinav montecarlo`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct BatchFlags {
    /// Grid over a scenario key, applied to the scenario TOML before it is validated:
    /// `--set disturbance.scale=0,0.5,1` (repeatable; the grid is the product of the lists).
    #[arg(long = "set", value_name = "KEY=V1,V2,...")]
    pub set: Vec<String>,
    /// Run only share K of N of the (grid point, seed) units: `K/N` (K from 1), `auto`
    /// (K and N from SLURM_ARRAY_TASK_ID / _MIN / _COUNT) or `auto/N` (K from
    /// SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX + 1). Needs `--out`.
    #[arg(long, value_name = "K/N|auto|auto/N")]
    pub shard: Option<String>,
    /// Write this shard's partial results, `DIR/shard-K-of-N.json`, instead of a summary
    /// (`--out` alone: the whole batch as shard 1 of 1).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Share K of N (K 1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, 1 ≤ K ≤ N.
    pub index: u64,
    /// N ≥ 1.
    pub count: u64,
}

fn env_u64(env: &dyn Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>, CliError> {
    env(name)
        .map(|v| {
            v.trim()
                .parse::<u64>()
                .map_err(|_| CliError::bad(format!("--shard auto: {name}={v} is not a count")))
        })
        .transpose()
}

/// Most shards of one batch (the largest batch, `montecarlo --runs 100000`, one run each).
pub const MAX_SHARDS: u64 = 100_000;

/// Parses `--shard`: `K/N`, `auto` or `auto/N`; `env` reads the environment (the scheduler's
/// variables: Slurm's SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT;
/// Kubernetes' 0-based JOB_COMPLETION_INDEX).
pub fn parse_shard(s: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, CliError> {
    let bad = |m: String| CliError::bad(format!("--shard {s}: {m}"));
    let (k, n) = s.split_once('/').map_or((s, None), |(k, n)| (k, Some(n)));
    let n = n
        .map(|n| {
            n.trim()
                .parse::<u64>()
                .map_err(|_| bad(format!("`{n}` is not a shard count")))
        })
        .transpose()?;
    let (index, count) = if k.trim() == "auto" {
        let slurm = env_u64(env, "SLURM_ARRAY_TASK_ID")?;
        let k8s = env_u64(env, "JOB_COMPLETION_INDEX")?;
        let index = match (slurm, k8s) {
            (Some(id), _) => {
                let min = env_u64(env, "SLURM_ARRAY_TASK_MIN")?.unwrap_or(1);
                id.checked_add(1)
                    .and_then(|i| i.checked_sub(min))
                    .ok_or_else(|| {
                        bad(format!(
                            "SLURM_ARRAY_TASK_ID {id} below SLURM_ARRAY_TASK_MIN {min}"
                        ))
                    })?
            }
            (None, Some(i)) => i
                .checked_add(1)
                .ok_or_else(|| bad(format!("JOB_COMPLETION_INDEX {i} is not a shard index")))?,
            (None, None) => {
                return Err(bad(
                    "neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set".into(),
                ));
            }
        };
        let count = match n {
            Some(n) => n,
            None => env_u64(env, "SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                bad("SLURM_ARRAY_TASK_COUNT is not set: give the count, `auto/N`".into())
            })?,
        };
        (index, count)
    } else {
        let k = k
            .trim()
            .parse::<u64>()
            .map_err(|_| bad(format!("`{k}` is not a shard number")))?;
        (
            k,
            n.ok_or_else(|| bad("expected K/N, auto or auto/N".into()))?,
        )
    };
    if count > MAX_SHARDS {
        return Err(bad(format!(
            "{count} shards: at most {MAX_SHARDS} (one run each at the largest batch)"
        )));
    }
    if count == 0 || index == 0 || index > count {
        return Err(bad(format!(
            "shard {index} of {count}: needs 1 ≤ K ≤ N (a Slurm array must be contiguous)"
        )));
    }
    Ok(Shard { index, count })
}

/// The contiguous range of units of `shard` among `units` units.
pub fn share(units: u64, shard: Shard) -> Range<u64> {
    let at = |k: u64| (k as u128 * units as u128 / shard.count as u128) as u64;
    at(shard.index - 1)..at(shard.index)
}

/// FNV-1a, 64 bit, as 16 hex digits.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{h:016x}")
}

/// A `--set` list as written back (values in TOML syntax), to store and compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetText {
    /// Dotted key.
    pub key: String,
    /// The values, TOML syntax.
    pub values: Vec<String>,
}

/// The batch: the scenario and its grid points.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The scenario's name (as written in the file).
    pub name: String,
    /// FNV-1a 64 of the scenario file's bytes.
    pub scenario_hash: String,
    /// The `--set` lists.
    pub sets: Vec<SetArg>,
    /// Each grid point with its scenario.
    pub points: Vec<(GridPoint, Scenario)>,
    /// Seeds per grid point.
    pub runs: u64,
}

/// Parses the `--set` arguments (exit 2 naming the key).
pub fn parse_sets(args: &[String]) -> Result<Vec<SetArg>, CliError> {
    args.iter()
        .map(|a| overrides::parse_set(a).map_err(CliError::bad))
        .collect()
}

/// The `--set` lists as text.
pub fn sets_text(sets: &[SetArg]) -> Vec<SetText> {
    sets.iter()
        .map(|s| SetText {
            key: s.key.clone(),
            values: s.values.iter().map(|v| v.to_string()).collect(),
        })
        .collect()
}

impl Batch {
    /// Loads the scenario file and every grid point's scenario (each validated; exit 2 naming
    /// the file and key).
    pub fn load(path: &Path, set_args: &[String], runs: u64) -> Result<Batch, CliError> {
        let base = load(path)?;
        let bytes = helinav_core::regular_file::read_regular(path)
            .map_err(|e| CliError::bad(format!("{}: cannot read: {e}", path.display())))?;
        let text = String::from_utf8_lossy(&bytes);
        let sets = parse_sets(set_args)?;
        let file = path.display().to_string();
        // Each key is checked alone (with its first value) before the grid is built.
        for s in &sets {
            if let Some(v) = s.values.first() {
                overrides::scenario_with(
                    &text,
                    &file,
                    &base.base_dir,
                    &vec![(s.key.clone(), v.clone())],
                )
                .map_err(CliError::bad)?;
            }
        }
        let grid = overrides::grid(&sets).map_err(CliError::bad)?;
        let points = grid
            .into_iter()
            .map(|p| {
                overrides::scenario_with(&text, &file, &base.base_dir, &p)
                    .map(|sc| (p, sc))
                    .map_err(CliError::bad)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Batch {
            name: base.name,
            scenario_hash: fnv1a_hex(&bytes),
            sets,
            points,
            runs,
        })
    }

    /// Number of units, G·R.
    pub fn units(&self) -> u64 {
        self.points.len() as u64 * self.runs
    }

    /// Unit `u` as (grid point index, seed).
    pub fn unit(&self, u: u64) -> (usize, u64) {
        ((u / self.runs) as usize, u % self.runs + 1)
    }

    /// The grid points without their scenarios.
    pub fn labels(&self) -> Vec<GridPoint> {
        self.points.iter().map(|(p, _)| p.clone()).collect()
    }
}

/// One unit's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Grid point index (0-based, in grid order).
    pub point: usize,
    /// Seed.
    pub seed: u64,
    /// The run's metrics.
    pub metrics: Metrics,
}

/// A partial results file, `shard-K-of-N.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Partial {
    /// [`FORMAT`].
    pub format: String,
    /// Scenario name.
    pub scenario: String,
    /// The scenario file as given (information only, not compared).
    pub scenario_file: String,
    /// FNV-1a 64 of the scenario file's bytes.
    pub scenario_hash: String,
    /// The batch's options (runs, controller, sensor, ...): equal in every shard.
    pub parameters: serde_json::Value,
    /// The grid.
    pub sets: Vec<SetText>,
    /// This shard.
    pub shard: Shard,
    /// Seeds per grid point, R.
    pub runs: u64,
    /// Units in the whole batch, G·R.
    pub units: u64,
    /// The rows, in unit order.
    pub rows: Vec<Row>,
}

/// The file name of shard K of N.
pub fn partial_name(s: Shard) -> String {
    format!("shard-{}-of-{}.json", s.index, s.count)
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, synced, then renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    use std::io::Write;
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.unwrap_or_default(),
        std::process::id()
    ));
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)?;
    Ok(())
}

/// Reads every `shard-*-of-*.json` of the given folders (or the given files), checks that they
/// form one complete batch, and returns the scenario name, the grid points and all rows
/// sorted by (point, seed). Exit 2 naming the file: unreadable, not a partial file, another
/// scenario (hash), other parameters or shard count, a shard twice or missing, a unit outside
/// the file's share, a unit twice, a share not complete.
pub fn read_partials(paths: &[PathBuf]) -> Result<(String, Vec<GridPoint>, Vec<Row>), CliError> {
    let files = partial_files(paths)?;
    let parts = files
        .into_iter()
        .map(|f| read_partial(&f).map(|p| (f, p)))
        .collect::<Result<Vec<_>, _>>()?;
    let (f0, p0) = &parts[0];
    let mut by_index: BTreeMap<u64, &PathBuf> = BTreeMap::new();
    let mut seen: BTreeMap<(usize, u64), &PathBuf> = BTreeMap::new();
    for (f, p) in &parts {
        check_same_batch(f, p, f0, p0)?;
        if let Some(other) = by_index.insert(p.shard.index, f) {
            return Err(CliError::bad(format!(
                "{}: shard {} of {} given twice (also {})",
                f.display(),
                p.shard.index,
                p.shard.count,
                other.display()
            )));
        }
        check_share(f, p, &mut seen)?;
    }
    let missing: Vec<String> = (1..=p0.shard.count)
        .filter(|k| !by_index.contains_key(k))
        .map(|k| {
            partial_name(Shard {
                index: k,
                count: p0.shard.count,
            })
        })
        .collect();
    if !missing.is_empty() {
        return Err(CliError::bad(format!(
            "merge: {} missing (have {} of {} shards beside {})",
            missing.join(", "),
            by_index.len(),
            p0.shard.count,
            f0.display()
        )));
    }
    let points = points_of(&p0.sets, f0)?;
    let scenario = p0.scenario.clone();
    let mut rows: Vec<Row> = parts.into_iter().flat_map(|(_, p)| p.rows).collect();
    rows.sort_by_key(|r| (r.point, r.seed));
    Ok((scenario, points, rows))
}

/// The partial results files `paths` name: each folder's `shard-*-of-*.json` files (sorted;
/// a folder without one is an error), each other path as given.
fn partial_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| CliError::bad(format!("{}: cannot read: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                        n.starts_with("shard-") && n.ends_with(".json") && n.contains("-of-")
                    })
                })
                .collect();
            if found.is_empty() {
                return Err(CliError::bad(format!(
                    "{}: no shard-K-of-N.json file in this folder",
                    p.display()
                )));
            }
            found.sort();
            files.extend(found);
        } else {
            files.push(p.clone());
        }
    }
    if files.is_empty() {
        return Err(CliError::bad("merge: no folder or file given"));
    }
    Ok(files)
}

/// One partial results file, of this [`FORMAT`].
fn read_partial(f: &Path) -> Result<Partial, CliError> {
    let text = helinav_core::regular_file::read_regular_to_string(f)
        .map_err(|e| CliError::bad(format!("{}: cannot read: {e}", f.display())))?;
    let part: Partial = serde_json::from_str(&text).map_err(|e| {
        CliError::bad(format!(
            "{}: not a helinav partial results file: {e}",
            f.display()
        ))
    })?;
    if part.format != FORMAT {
        return Err(CliError::bad(format!(
            "{}: format `{}`, expected `{FORMAT}`",
            f.display(),
            part.format
        )));
    }
    Ok(part)
}

/// `p` (file `f`) is a shard of the same batch as `p0` (file `f0`): the same scenario,
/// parameters, grid, runs and shard count; and its shard index is in range.
fn check_same_batch(f: &Path, p: &Partial, f0: &Path, p0: &Partial) -> Result<(), CliError> {
    let differs = |what: &str| {
        CliError::bad(format!(
            "{}: {what} differs from {}'s: not the same batch",
            f.display(),
            f0.display()
        ))
    };
    if p.scenario_hash != p0.scenario_hash || p.scenario != p0.scenario {
        return Err(differs("scenario (hash)"));
    }
    if p.parameters != p0.parameters {
        return Err(differs("parameters"));
    }
    if p.sets != p0.sets {
        return Err(differs("--set grid"));
    }
    if p.runs != p0.runs || p.units != p0.units {
        return Err(differs("number of runs"));
    }
    if p.shard.count != p0.shard.count {
        return Err(differs("shard count"));
    }
    if p.shard.index == 0 || p.shard.index > p.shard.count {
        return Err(CliError::bad(format!(
            "{}: shard {} of {} is out of range",
            f.display(),
            p.shard.index,
            p.shard.count
        )));
    }
    Ok(())
}

/// `p` (file `f`) holds exactly its shard's share of the units: its unit count is grid
/// points × runs, every row is a unit of its share not `seen` in another file (recorded
/// there), and no unit of the share is missing.
fn check_share<'a>(
    f: &'a PathBuf,
    p: &Partial,
    seen: &mut BTreeMap<(usize, u64), &'a PathBuf>,
) -> Result<(), CliError> {
    let range = share(p.units, p.shard);
    let runs = p.runs;
    if points_of(&p.sets, f)?.len() as u64 * runs != p.units {
        return Err(CliError::bad(format!(
            "{}: {} units is not grid points × {runs} runs",
            f.display(),
            p.units
        )));
    }
    for r in &p.rows {
        let u = r.point as u64 * runs + (r.seed.wrapping_sub(1));
        if r.seed == 0 || r.seed > runs || !range.contains(&u) {
            return Err(CliError::bad(format!(
                "{}: point {} seed {} is outside shard {}'s share",
                f.display(),
                r.point,
                r.seed,
                p.shard.index
            )));
        }
        if let Some(other) = seen.insert((r.point, r.seed), f) {
            return Err(CliError::bad(format!(
                "{}: point {} seed {} twice (also in {})",
                f.display(),
                r.point,
                r.seed,
                other.display()
            )));
        }
    }
    if p.rows.len() as u64 != range.end - range.start {
        return Err(CliError::bad(format!(
            "{}: {} rows, shard {} of {} has {} units",
            f.display(),
            p.rows.len(),
            p.shard.index,
            p.shard.count,
            range.end - range.start
        )));
    }
    Ok(())
}

/// The grid points of a stored grid.
fn points_of(sets: &[SetText], file: &Path) -> Result<Vec<GridPoint>, CliError> {
    let parsed = sets
        .iter()
        .map(|s| {
            let values = s
                .values
                .iter()
                .map(|v| overrides::parse_value(&s.key, v))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(SetArg {
                key: s.key.clone(),
                values,
            })
        })
        .collect::<Result<Vec<_>, overrides::OverrideError>>()
        .and_then(|s| overrides::grid(&s))
        .map_err(|e| CliError::bad(format!("{}: {e}", file.display())))?;
    Ok(parsed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_of(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let v: Vec<(String, String)> = vars
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        move |k| v.iter().find(|(a, _)| a == k).map(|(_, b)| b.clone())
    }

    #[test]
    fn shard_specs() {
        let none = env_of(&[]);
        assert_eq!(
            parse_shard("2/4", &none).unwrap(),
            Shard { index: 2, count: 4 }
        );
        for bad in ["0/4", "5/4", "1/0", "x/4", "2", "auto", "auto/3", "1/x"] {
            assert!(parse_shard(bad, &none).is_err(), "{bad}");
        }
        let slurm = env_of(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            parse_shard("auto", &slurm).unwrap(),
            Shard { index: 3, count: 4 }
        );
        // A 0-based array (--array=0-3): task 0 is shard 1.
        let zero = env_of(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            parse_shard("auto", &zero).unwrap(),
            Shard { index: 1, count: 4 }
        );
        let k8s = env_of(&[("JOB_COMPLETION_INDEX", "3")]);
        assert_eq!(
            parse_shard("auto/4", &k8s).unwrap(),
            Shard { index: 4, count: 4 }
        );
        assert!(parse_shard("auto/3", &k8s).is_err());
        assert!(parse_shard("auto", &k8s).is_err());
        // Counts beyond the largest batch, and indices that would wrap, are refused.
        for bad in ["1/1000000000000", "1/100001", "1/18446744073709551615"] {
            assert!(parse_shard(bad, &none).is_err(), "{bad}");
        }
        assert!(parse_shard("1/100000", &none).is_ok());
        let wrap = env_of(&[("JOB_COMPLETION_INDEX", "18446744073709551615")]);
        assert!(parse_shard("auto/4", &wrap).is_err());
        let wrap = env_of(&[
            ("SLURM_ARRAY_TASK_ID", "18446744073709551615"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert!(parse_shard("auto", &wrap).is_err());
    }

    #[test]
    fn shares_partition_the_units() {
        for units in [0u64, 1, 7, 200, 201] {
            for count in 1..=9u64 {
                let mut next = 0;
                for index in 1..=count {
                    let r = share(units, Shard { index, count });
                    assert_eq!(r.start, next, "units {units} shard {index}/{count}");
                    let len = r.end - r.start;
                    assert!(len == units / count || len == units / count + 1);
                    next = r.end;
                }
                assert_eq!(next, units);
            }
        }
    }

    #[test]
    fn fnv1a_reference_values() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a_hex(b"foobar"), "85944171f73967e8");
    }
}
