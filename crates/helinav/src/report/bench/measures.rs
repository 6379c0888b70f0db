//! What `helinav bench` measures in one world's run, from the twin's truth and the navigation
//! record (docs/navigation.md, "Benchmark"):
//!
//! - the outcome: reached (the goal within tolerance, no collision frame), collided, a safe stop
//!   with its reason, time up, or failed with its reason;
//! - time to goal over the oracle's optimal time and the true track's length over the oracle's
//!   optimal length (reached worlds only);
//! - emergency time: the time spent in the emergency mode, from the record's mode changes;
//! - heading reversals ([`heading_reversals`]);
//! - per-frame compute, mean and 95th percentile;
//! - each pop-up's realised lead: where the robot really was when it appeared.

use helinav_core::Vec2;
use helinav_harness::RunResult;
use helinav_supervisor::log::LogRow;
use helinav_supervisor::navigate::{NavMode, NavRecord};
use helinav_worlds::GeneratedWorld;
use serde::Serialize;

/// A heading swing smaller than this is not a reversal, rad.
pub const REVERSAL_SWING_RAD: f64 = 0.5;

/// How a world's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OutcomeClass {
    /// At the goal, no collision frame.
    Reached,
    /// At the goal, with collision frames.
    Collided,
    /// A safe stop (coils off) with a reason.
    SafeStop,
    /// The scenario's duration ran out.
    TimeUp,
    /// Any other end (a failed start, stopped short of the goal, the run erred).
    Failed,
}

impl OutcomeClass {
    /// The class's name, as in bench.json.
    pub fn as_str(self) -> &'static str {
        match self {
            OutcomeClass::Reached => "reached",
            OutcomeClass::Collided => "collided",
            OutcomeClass::SafeStop => "safe-stop",
            OutcomeClass::TimeUp => "time-up",
            OutcomeClass::Failed => "failed",
        }
    }
}

/// A pop-up's appearance as the run saw it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PopupSeen {
    /// Index into `world.events`.
    pub event: usize,
    /// First or second.
    pub kind: helinav_worlds::world::PopupKind,
    /// Appearance, s (absent: it never appeared, its trigger never fired).
    pub at_s: Option<f64>,
    /// The nominal schedule's appearance time, s.
    pub nominal_at_s: f64,
    /// The generator's nominal lead, s.
    pub nominal_lead_s: f64,
    /// Realised lead: the straight distance from the robot's nose (true centre + half the body
    /// length) to the pop-up's edge when it appeared, over the cruise speed, s; negative when
    /// it appeared over the robot; absent when the run ended before it appeared.
    pub realised_lead_s: Option<f64>,
}

/// One world's run, measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorldMeasures {
    /// How it ended.
    pub class: OutcomeClass,
    /// Why, unless reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Simulated time of the run, s.
    pub time_s: f64,
    /// True track length, µm.
    pub path_length_um: f64,
    /// Collision frames (footprint overlap with an obstacle, as the metrics count them).
    pub collision_frames: u64,
    /// What the first contact touched, when there was one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_contact: Option<String>,
    /// Where the robot's true centre was at the first contact, µm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_contact_at_um: Option<Vec2>,
    /// When each of the world's events appeared, s (`null`: a triggered one that never did).
    pub event_appeared_s: Vec<Option<f64>>,
    /// Smallest true clearance, µm.
    pub min_clearance_um: Option<f64>,
    /// Time to goal over the oracle's optimal time (reached only).
    pub time_ratio: Option<f64>,
    /// True track length over the oracle's optimal length (reached only).
    pub path_ratio: Option<f64>,
    /// Time in the emergency mode, s.
    pub emergency_s: f64,
    /// Emergencies entered.
    pub emergencies: u64,
    /// Global replans.
    pub replans: u64,
    /// Heading reversals ([`heading_reversals`]).
    pub heading_reversals: u64,
    /// Mean per-frame compute, ms.
    pub compute_mean_ms: f64,
    /// 95th percentile of the per-frame compute, ms.
    pub compute_p95_ms: f64,
    /// Replans not finished by their adoption frame.
    pub replan_overruns: u64,
    /// Each pop-up's appearance.
    pub popups: Vec<PopupSeen>,
}

/// Heading reversals of a heading series (rad): the number of times the unwrapped heading
/// turns back by at least [`REVERSAL_SWING_RAD`] from its last extreme after having moved at
/// least as far the other way, i.e. the number of swings of at least 0.5 rad less one. A turn
/// around an obstacle and back onto the path is one reversal; a zig-zag of n swings is n − 1;
/// smaller wobbles and a steady circling count none.
pub fn heading_reversals(headings: impl IntoIterator<Item = f64>) -> u64 {
    let mut it = headings.into_iter().filter(|h| h.is_finite());
    let Some(first) = it.next() else {
        return 0;
    };
    let (mut prev, mut unwrapped) = (first, first);
    let (mut dir, mut ext, mut swings) = (0i8, first, 0u64);
    for h in it {
        unwrapped += helinav_core::wrap_angle(h - prev);
        prev = h;
        let x = unwrapped;
        match dir {
            0 => {
                if (x - ext).abs() >= REVERSAL_SWING_RAD {
                    dir = if x > ext { 1 } else { -1 };
                    ext = x;
                    swings = 1;
                }
            }
            1 => {
                if x > ext {
                    ext = x;
                } else if ext - x >= REVERSAL_SWING_RAD {
                    dir = -1;
                    ext = x;
                    swings += 1;
                }
            }
            _ => {
                if x < ext {
                    ext = x;
                } else if x - ext >= REVERSAL_SWING_RAD {
                    dir = 1;
                    ext = x;
                    swings += 1;
                }
            }
        }
    }
    swings.saturating_sub(1)
}

/// Time spent in `mode`, from the record's mode changes up to `end_s`, s.
pub fn time_in_mode(nav: &NavRecord, mode: NavMode, end_s: f64) -> f64 {
    let ch = &nav.mode_changes;
    (0..ch.len())
        .filter(|&i| ch[i].1 == mode)
        .map(|i| {
            let until = ch.get(i + 1).map_or(end_s, |c| c.0);
            (until - ch[i].0).max(0.0)
        })
        .sum()
}

/// Mean and nearest-rank 95th percentile, ms (0 for none).
pub fn mean_p95(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    let mut w = v.to_vec();
    w.sort_by(f64::total_cmp);
    let k = ((0.95 * w.len() as f64).ceil() as usize).clamp(1, w.len());
    (w.iter().sum::<f64>() / w.len() as f64, w[k - 1])
}

/// The robot's true centre at time `t_s` (the first track sample at or after it).
fn position_at(track: &[(f64, Vec2)], t_s: f64) -> Option<Vec2> {
    track.iter().find(|(t, _)| *t >= t_s).map(|(_, p)| *p)
}

fn classify(r: &RunResult, nav: &NavRecord) -> (OutcomeClass, Option<String>) {
    let m = &r.outcome.metrics;
    if m.reached_goal {
        return (OutcomeClass::Reached, None);
    }
    let reason = nav
        .reason
        .clone()
        .or_else(|| m.failure.clone())
        .unwrap_or_else(|| "stopped".into());
    let class = match nav.final_mode {
        Some(NavMode::Arrived) if m.collisions > 0 => OutcomeClass::Collided,
        Some(NavMode::SafeStop) => OutcomeClass::SafeStop,
        Some(NavMode::Failed) if reason.contains("time up") => OutcomeClass::TimeUp,
        _ => OutcomeClass::Failed,
    };
    let reason = match class {
        OutcomeClass::Collided => m.failure.clone().or(Some(reason)),
        _ => Some(reason),
    };
    (class, reason)
}

/// The rows of `log` with the coils on (the robot is being steered).
fn steered(log: &[LogRow]) -> impl Iterator<Item = &LogRow> {
    log.iter().filter(|row| !row.mode.coils_off())
}

/// Measures one world's run (`r` kept its log).
pub fn measure(w: &GeneratedWorld, r: &RunResult) -> WorldMeasures {
    let m = &r.outcome.metrics;
    let empty = NavRecord::default();
    let nav = r.nav.as_ref().unwrap_or(&empty);
    let (class, reason) = classify(r, nav);
    let reached = class == OutcomeClass::Reached;
    let ratio = |num: f64, den: Option<f64>| den.filter(|d| reached && *d > 0.0).map(|d| num / d);
    let compute: Vec<f64> = r.outcome.log.iter().map(|row| row.compute_ms).collect();
    let (compute_mean_ms, compute_p95_ms) = mean_p95(&compute);
    let half = 0.5 * w.scenario.robot.length_um;
    let popups = w
        .popups
        .iter()
        .map(|p| {
            let shape = w.scenario.world.events[p.event].shape();
            let at_s = r.event_appeared_s.get(p.event).copied().flatten();
            let realised_lead_s = at_s
                .filter(|&t| t <= m.time_s)
                .and_then(|t| position_at(&nav.true_track, t))
                .zip(shape)
                .map(|(q, s)| (s.signed_distance(q) - half) / w.oracle.cruise_um_s);
            PopupSeen {
                event: p.event,
                kind: p.kind,
                at_s,
                nominal_at_s: p.at_s,
                nominal_lead_s: p.lead_s,
                realised_lead_s,
            }
        })
        .collect();
    WorldMeasures {
        class,
        reason,
        time_s: m.time_s,
        path_length_um: m.path_length_um,
        collision_frames: m.collisions,
        first_contact: m.first_contact.as_ref().and_then(|c| c.obstacle.clone()),
        first_contact_at_um: m.first_contact.as_ref().map(|c| [c.x_um, c.y_um]),
        event_appeared_s: r.event_appeared_s.clone(),
        min_clearance_um: m.min_clearance_um,
        time_ratio: ratio(m.time_s, w.oracle.time_s),
        path_ratio: ratio(m.path_length_um, w.oracle.length_um),
        emergency_s: time_in_mode(nav, NavMode::Emergency, m.time_s),
        emergencies: m.emergencies,
        replans: m.replans,
        heading_reversals: heading_reversals(
            steered(&r.outcome.log).map(|row| row.true_heading_rad),
        ),
        compute_mean_ms,
        compute_p95_ms,
        replan_overruns: m.navigation.as_ref().map_or(0, |n| n.replan_overruns),
        popups,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reversals_count_swings_of_half_a_radian() {
        // Straight: none. One turn and back: one. A zig-zag of 4 swings: three.
        assert_eq!(heading_reversals([0.0; 50]), 0);
        let turn: Vec<f64> = (0..=10)
            .map(|i| 0.1 * i as f64)
            .chain((0..=10).map(|i| 1.0 - 0.1 * i as f64))
            .collect();
        assert_eq!(heading_reversals(turn), 1);
        let zig = [0.0, 0.6, 0.0, 0.6, 0.0];
        assert_eq!(heading_reversals(zig), 3);
        // Wobble below the swing: none; a steady circle (wrapping at ±π): none.
        assert_eq!(heading_reversals([0.0, 0.3, 0.0, 0.3, 0.0, 0.3]), 0);
        let circle: Vec<f64> = (0..200)
            .map(|i| helinav_core::wrap_angle(0.1 * i as f64))
            .collect();
        assert_eq!(heading_reversals(circle), 0);
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(mean_p95(&v), (10.5, 19.0));
        assert_eq!(mean_p95(&[]), (0.0, 0.0));
    }
}
