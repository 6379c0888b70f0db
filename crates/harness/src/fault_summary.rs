//! The fault and safety figures of a batch of runs (`helinav montecarlo` `faults_and_safety`):
//! faults injected and reactions summed over the runs, the safety invariants' violations, and
//! how every failed run ended (a safe stop with its reason, or not).

use helinav_core::rig_spec::FaultCounts;
use helinav_supervisor::metrics::Metrics;
use serde::Serialize;
use std::collections::BTreeMap;

/// Summed over a batch.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct FaultBatchSummary {
    /// Runs with at least one fault injected.
    pub runs_with_faults: u64,
    /// Faults injected, summed.
    pub faults: FaultCounts,
    /// Coil faults the supervisor declared, summed.
    pub coil_faults_detected: u64,
    /// Allocations re-planned without a faulty coil, summed.
    pub reallocations: u64,
    /// Runs ended by a safe stop.
    pub safe_stops: u64,
    /// Physics steps with a commanded current beyond the limit, summed.
    pub limit_violations: u64,
    /// Non-finite commands, summed.
    pub nan_commands: u64,
    /// Steps with current past the watchdog deadline, summed.
    pub watchdog_violations: u64,
    /// Steps with the robot outside the workspace, summed.
    pub workspace_violations: u64,
    /// Successful runs with a collision frame.
    pub collisions_in_successful_runs: u64,
    /// Runs whose safety verdict failed.
    pub safety_failed_runs: u64,
    /// Failed runs that ended in a safe stop with a reason.
    pub failures_safe_stop: u64,
    /// Failed runs that did not (time up, collision without a stop, …).
    pub failures_other: u64,
    /// Failed runs by the first words of their reason.
    pub failure_reasons: BTreeMap<String, u64>,
}

fn add(a: &mut FaultCounts, b: &FaultCounts) {
    a.dropped_frames += b.dropped_frames;
    a.corrupted_frames += b.corrupted_frames;
    a.outliers_injected += b.outliers_injected;
    a.latency_spikes += b.latency_spikes;
    a.late_frames += b.late_frames;
    a.camera_stopped_frames += b.camera_stopped_frames;
    a.coil_failures_injected += b.coil_failures_injected;
    a.coil_sticks_injected += b.coil_sticks_injected;
    a.obstacles_on_robot += b.obstacles_on_robot;
    a.goals_enclosed += b.goals_enclosed;
}

/// The reason's kind: its words up to the first digit, bracket or colon after the mode.
pub fn reason_kind(reason: &str) -> String {
    let r = reason
        .strip_prefix("safe-stop: ")
        .or_else(|| reason.strip_prefix("safe stop: "))
        .map(|r| format!("safe stop: {r}"))
        .unwrap_or_else(|| reason.to_string());
    let cut = r
        .char_indices()
        .skip(11)
        .find(|(_, c)| c.is_ascii_digit() || matches!(c, '(' | '[' | ';'))
        .map_or(r.len(), |(i, _)| i);
    r[..cut].trim_end().trim_end_matches(':').to_string()
}

/// Sums the fault, reaction and safety figures of `runs`.
pub fn summarise_faults(runs: &[(u64, Metrics)]) -> FaultBatchSummary {
    let mut s = FaultBatchSummary::default();
    for (_, m) in runs {
        if let Some(f) = &m.faults
            && *f != FaultCounts::default()
        {
            s.runs_with_faults += 1;
            add(&mut s.faults, f);
        }
        let stopped = m.reactions.as_ref().is_some_and(|r| r.safe_stops > 0);
        if let Some(r) = &m.reactions {
            s.coil_faults_detected += r.coil_faults_detected;
            s.reallocations += r.reallocations;
            s.safe_stops += r.safe_stops;
        }
        if let Some(sf) = &m.safety {
            s.limit_violations += sf.counts.limit_violations;
            s.nan_commands += sf.counts.nan_commands;
            s.watchdog_violations += sf.counts.watchdog_violations;
            s.workspace_violations += sf.counts.workspace_violations;
            s.collisions_in_successful_runs += sf.collision_in_success;
            s.safety_failed_runs += u64::from(!sf.passed);
        }
        if let Some(f) = &m.failure {
            if stopped {
                s.failures_safe_stop += 1;
            } else {
                s.failures_other += 1;
            }
            *s.failure_reasons.entry(reason_kind(f)).or_default() += 1;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reason_kinds_drop_the_numbers() {
        assert_eq!(
            reason_kind(
                "safe-stop: camera: no valid pose for 2.53 s (watchdog 0.50 s + 2 s) (12.0 µm from the goal)"
            ),
            "safe stop: camera: no valid pose for"
        );
        assert_eq!(
            reason_kind("safe stop: coil 3 failed open: the remaining coils cannot make the field"),
            "safe stop: coil"
        );
        assert_eq!(reason_kind("collision in 3 frames"), "collision in");
    }
}
