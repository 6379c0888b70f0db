//! `helinav bench`'s tables: per local planner, per grade and overall, the worlds, how many
//! the oracle called feasible and how many of those were reached, the collisions, every
//! failure's reason grouped, the time and path ratios, emergency time, heading reversals and
//! per-frame compute; and the order of the worst worlds.

use super::measures::{OutcomeClass, WorldMeasures};
use helinav_core::Vec2;
use helinav_worlds::GeneratedWorld;
use serde::Serialize;
use std::collections::BTreeMap;

/// One (world, local planner) run of the benchmark.
#[derive(Debug, Clone)]
pub struct BenchRow {
    /// World number, 0-based.
    pub index: usize,
    /// Grade.
    pub grade: u8,
    /// Generator seed.
    pub seed: u64,
    /// Local planner name.
    pub local_planner: String,
    /// The world (`Err`: the generator found no feasible draw, why).
    pub world: Result<GeneratedWorld, String>,
    /// The run's measures (`Err`: the run could not be made, why).
    pub measures: Result<WorldMeasures, String>,
    /// Wall time of the run, s.
    pub wall_s: f64,
    /// The true track, every 10th frame, µm (figures).
    pub track: Vec<Vec2>,
    /// Per-frame compute, wall time, ms (pooled percentiles).
    pub compute_ms: Vec<f32>,
    /// Per-frame compute, the loop thread's CPU time, ms (pooled percentiles; empty where the
    /// platform has no thread clock).
    pub cpu_ms: Vec<f32>,
}

impl BenchRow {
    /// The world's name (`bench-gG-sS`).
    pub fn name(&self) -> String {
        format!("bench-g{}-s{}", self.grade, self.seed)
    }

    /// The oracle called the world feasible (it was generated).
    pub fn feasible(&self) -> bool {
        self.world.as_ref().is_ok_and(|w| w.oracle.feasible)
    }

    /// Reached: the goal, without a collision frame.
    pub fn reached(&self) -> bool {
        self.measures
            .as_ref()
            .is_ok_and(|m| m.class == OutcomeClass::Reached)
    }

    /// Collision frames (0 when not run).
    pub fn collisions(&self) -> u64 {
        self.measures.as_ref().map_or(0, |m| m.collision_frames)
    }

    /// A feasible world that was not reached, or any collision frame.
    pub fn is_failure(&self) -> bool {
        (self.feasible() && !self.reached()) || self.collisions() > 0
    }

    /// The outcome class and reason (`failed` with the error when the run could not be made).
    pub fn outcome(&self) -> (String, Option<String>) {
        match &self.measures {
            Ok(m) => (m.class.as_str().to_string(), m.reason.clone()),
            Err(e) => ("failed".into(), Some(e.clone())),
        }
    }
}

/// A failure reason with its numbers replaced by `#`, so that reasons of one kind group.
pub fn reason_kind(reason: &str) -> String {
    let mut out = String::new();
    let mut in_number = false;
    for c in reason.chars() {
        let numeric = c.is_ascii_digit() || (in_number && (c == '.' || c == 'e'));
        if numeric {
            if !in_number {
                out.push('#');
            }
            in_number = true;
        } else {
            // A sign belongs to the number that follows it.
            if c == '-' && out.ends_with(['[', '(', ' ', ',']) {
                continue;
            }
            in_number = false;
            out.push(c);
        }
    }
    out
}

/// Smallest, mean, median (nearest rank), 95th percentile and largest of a distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Smallest.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Median (nearest rank).
    pub p50: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// The spread of `v` (`None` when empty).
pub fn spread(v: &[f64]) -> Option<Spread> {
    if v.is_empty() {
        return None;
    }
    let mut w = v.to_vec();
    w.sort_by(f64::total_cmp);
    let rank = |q: f64| w[((q * w.len() as f64).ceil() as usize).clamp(1, w.len()) - 1];
    Some(Spread {
        min: w[0],
        mean: w.iter().sum::<f64>() / w.len() as f64,
        p50: rank(0.5),
        p95: rank(0.95),
        p99: rank(0.99),
        max: w[w.len() - 1],
    })
}

/// Failures of one kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReasonCount {
    /// Outcome class.
    pub class: String,
    /// The reason, numbers as `#`.
    pub reason: String,
    /// How many worlds.
    pub count: u64,
    /// One of them.
    pub example: String,
}

/// The table row of one local planner at one grade (or over every grade).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GradeSummary {
    /// Local planner.
    pub local_planner: String,
    /// Grade (`None`: every grade).
    pub grade: Option<u8>,
    /// Worlds.
    pub worlds: u64,
    /// Worlds the oracle called feasible.
    pub feasible: u64,
    /// Feasible worlds reached (goal, no collision frame).
    pub reached: u64,
    /// `reached / feasible`.
    pub success_rate: Option<f64>,
    /// Worlds with at least one collision frame.
    pub collision_worlds: u64,
    /// Collision frames, summed.
    pub collision_frames: u64,
    /// Worlds per outcome class.
    pub outcomes: BTreeMap<String, u64>,
    /// Every failure's reason, grouped.
    pub reasons: Vec<ReasonCount>,
    /// Time to goal over the oracle's optimal time (reached worlds).
    pub time_ratio: Option<Spread>,
    /// True path length over the oracle's optimal length (reached worlds).
    pub path_ratio: Option<Spread>,
    /// Emergency time per world, s.
    pub emergency_s: Option<Spread>,
    /// Heading reversals per world.
    pub heading_reversals: Option<Spread>,
    /// Per-frame compute over every frame of these worlds, wall time, ms.
    pub compute_ms: Option<Spread>,
    /// Per-frame compute over every frame of these worlds, thread CPU time, ms.
    pub cpu_ms: Option<Spread>,
    /// Realised lead of the pop-ups, s.
    pub realised_lead_s: Option<Spread>,
    /// Pop-ups placed in the measured worlds, and how many of them appeared before the run
    /// ended.
    pub popups_placed: u64,
    /// Of [`Self::popups_placed`], those that appeared.
    pub popups_appeared: u64,
    /// Draws the generator rejected for these worlds.
    pub rejected_draws: u64,
    /// Wall time per run, s.
    pub wall_s: Option<Spread>,
}

/// The summary of `rows` (one planner; one grade or all).
pub fn summarise(local_planner: &str, grade: Option<u8>, rows: &[&BenchRow]) -> GradeSummary {
    let feasible: Vec<&&BenchRow> = rows.iter().filter(|r| r.feasible()).collect();
    let reached = feasible.iter().filter(|r| r.reached()).count() as u64;
    let mut outcomes = BTreeMap::new();
    let mut reasons: BTreeMap<(String, String), (u64, String)> = BTreeMap::new();
    for r in rows {
        let (class, reason) = match &r.world {
            Err(e) => ("not-generated".to_string(), Some(e.clone())),
            Ok(_) => r.outcome(),
        };
        *outcomes.entry(class.clone()).or_insert(0) += 1;
        if let Some(why) = reason {
            let e = reasons
                .entry((class, reason_kind(&why)))
                .or_insert((0, r.name()));
            e.0 += 1;
        }
    }
    let mut reasons: Vec<ReasonCount> = reasons
        .into_iter()
        .map(|((class, reason), (count, example))| ReasonCount {
            class,
            reason,
            count,
            example,
        })
        .collect();
    reasons.sort_by(|a, b| b.count.cmp(&a.count).then(a.reason.cmp(&b.reason)));
    let measured: Vec<&WorldMeasures> = rows
        .iter()
        .filter_map(|r| r.measures.as_ref().ok())
        .collect();
    let compute: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.compute_ms.iter().map(|&x| f64::from(x)))
        .collect();
    let cpu: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.cpu_ms.iter().map(|&x| f64::from(x)))
        .collect();
    GradeSummary {
        local_planner: local_planner.to_string(),
        grade,
        worlds: rows.len() as u64,
        feasible: feasible.len() as u64,
        reached,
        success_rate: (!feasible.is_empty()).then(|| reached as f64 / feasible.len() as f64),
        collision_worlds: rows.iter().filter(|r| r.collisions() > 0).count() as u64,
        collision_frames: rows.iter().map(|r| r.collisions()).sum(),
        outcomes,
        reasons,
        time_ratio: spread(
            &measured
                .iter()
                .filter_map(|m| m.time_ratio)
                .collect::<Vec<_>>(),
        ),
        path_ratio: spread(
            &measured
                .iter()
                .filter_map(|m| m.path_ratio)
                .collect::<Vec<_>>(),
        ),
        emergency_s: spread(&measured.iter().map(|m| m.emergency_s).collect::<Vec<_>>()),
        heading_reversals: spread(
            &measured
                .iter()
                .map(|m| m.heading_reversals as f64)
                .collect::<Vec<_>>(),
        ),
        compute_ms: spread(&compute),
        cpu_ms: spread(&cpu),
        realised_lead_s: spread(
            &measured
                .iter()
                .flat_map(|m| m.popups.iter().filter_map(|p| p.realised_lead_s))
                .collect::<Vec<_>>(),
        ),
        popups_placed: measured.iter().map(|m| m.popups.len() as u64).sum(),
        popups_appeared: measured
            .iter()
            .flat_map(|m| &m.popups)
            .filter(|p| p.at_s.is_some())
            .count() as u64,
        rejected_draws: rows
            .iter()
            .filter_map(|r| r.world.as_ref().ok())
            .map(|w| w.rejected.len() as u64)
            .sum(),
        wall_s: spread(&rows.iter().map(|r| r.wall_s).collect::<Vec<_>>()),
    }
}

/// Every summary: per planner (in `planners` order), each grade of `grades` then all of them.
pub fn summarise_all(rows: &[BenchRow], planners: &[String], grades: &[u8]) -> Vec<GradeSummary> {
    let mut out = Vec::new();
    for p in planners {
        let mine: Vec<&BenchRow> = rows.iter().filter(|r| &r.local_planner == p).collect();
        for &g in grades {
            let at: Vec<&BenchRow> = mine.iter().copied().filter(|r| r.grade == g).collect();
            out.push(summarise(p, Some(g), &at));
        }
        out.push(summarise(p, None, &mine));
    }
    out
}

/// The worst runs first: failures (a feasible world not reached), then by collision frames,
/// then by time ratio; worlds the generator could not make are left out.
pub fn worst_first(rows: &[BenchRow]) -> Vec<&BenchRow> {
    let mut v: Vec<&BenchRow> = rows.iter().filter(|r| r.world.is_ok()).collect();
    let ratio = |r: &BenchRow| {
        r.measures
            .as_ref()
            .ok()
            .and_then(|m| m.time_ratio)
            .unwrap_or(0.0)
    };
    v.sort_by(|a, b| {
        b.is_failure()
            .cmp(&a.is_failure())
            .then(b.collisions().cmp(&a.collisions()))
            .then(ratio(b).total_cmp(&ratio(a)))
            .then(a.index.cmp(&b.index))
    });
    v
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{:.1} %", 100.0 * v))
}

fn med_p95(s: &Option<Spread>, digits: usize) -> String {
    s.map_or("–".into(), |s| {
        format!("{:.d$} / {:.d$}", s.p50, s.p95, d = digits)
    })
}

fn mean_max(s: &Option<Spread>, digits: usize) -> String {
    s.map_or("–".into(), |s| {
        format!("{:.d$} / {:.d$}", s.mean, s.max, d = digits)
    })
}

/// The tables as Markdown (summary.md, and stdout).
pub fn markdown(summaries: &[GradeSummary], command: &str) -> String {
    let mut s = format!("# helinav bench\n\n`{command}`\n\n");
    s.push_str(
        "| planner | grade | worlds | feasible | reached | success | collision worlds | \
         collision frames | time / optimal (p50 / p95) | path / optimal (p50 / p95) | \
         emergency s (mean / max) | heading reversals (mean / max) | frame compute wall ms \
         (mean / p99) | frame compute CPU ms (mean / p99) | pop-up lead realised s (min / p50) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for g in summaries {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            g.local_planner,
            g.grade.map_or("all".into(), |x| x.to_string()),
            g.worlds,
            g.feasible,
            g.reached,
            pct(g.success_rate),
            g.collision_worlds,
            g.collision_frames,
            med_p95(&g.time_ratio, 2),
            med_p95(&g.path_ratio, 2),
            mean_max(&g.emergency_s, 1),
            mean_max(&g.heading_reversals, 1),
            g.compute_ms
                .map_or("–".into(), |c| format!("{:.3} / {:.3}", c.mean, c.p99)),
            g.cpu_ms
                .map_or("–".into(), |c| format!("{:.3} / {:.3}", c.mean, c.p99)),
            g.realised_lead_s
                .map_or("–".into(), |l| format!("{:.1} / {:.1}", l.min, l.p50)),
        ));
    }
    for g in summaries.iter().filter(|g| g.grade.is_none()) {
        s.push_str(&format!("\n## Outcomes, {}\n\n", g.local_planner));
        for (class, n) in &g.outcomes {
            s.push_str(&format!("- {class}: {n}\n"));
        }
        if let Some(l) = g.realised_lead_s {
            s.push_str(&format!(
                "- pop-up lead as realised (s): min {:.2}, median {:.2}, max {:.2}\n",
                l.min, l.p50, l.max
            ));
        }
        s.push_str(&format!(
            "- pop-ups that appeared: {} of {} (a triggered one whose moment passed does not)\n",
            g.popups_appeared, g.popups_placed
        ));
        s.push_str(&format!(
            "- generator draws rejected: {}\n",
            g.rejected_draws
        ));
        if !g.reasons.is_empty() {
            s.push_str(
                "\n| outcome | reason | worlds | by grade | e.g. |\n|---|---|---|---|---|\n",
            );
            for r in &g.reasons {
                let by_grade: Vec<String> = summaries
                    .iter()
                    .filter(|x| x.local_planner == g.local_planner)
                    .filter_map(|x| {
                        let n = x
                            .reasons
                            .iter()
                            .find(|y| y.class == r.class && y.reason == r.reason)?
                            .count;
                        Some(format!("{}: {n}", x.grade?))
                    })
                    .collect();
                s.push_str(&format!(
                    "| {} | {} | {} | {} | {} |\n",
                    r.class,
                    r.reason.replace('|', "\\|"),
                    r.count,
                    by_grade.join(", "),
                    r.example
                ));
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_group_without_their_numbers() {
        assert_eq!(
            reason_kind("no safe corridor near [604.17, -480.8] µm: 46.022 µm from an obstacle"),
            "no safe corridor near [#, #] µm: # µm from an obstacle"
        );
        assert_eq!(
            reason_kind("start cell (12, 34) is blocked"),
            reason_kind("start cell (7, 9) is blocked")
        );
    }

    #[test]
    fn spreads_are_nearest_rank() {
        let s = spread(&[3.0, 1.0, 2.0, 4.0]).unwrap();
        assert_eq!(
            (s.min, s.mean, s.p50, s.p95, s.max),
            (1.0, 2.5, 2.0, 4.0, 4.0)
        );
        assert!(spread(&[]).is_none());
    }
}
