//! Local-minimum and oscillation detection, and the rotating-mode state machine that holds the
//! chosen side until the robot escapes (docs/design.md §3.4, the paper's eq. 12 condition).
//!
//! Three tests, each over recent samples of the path (or of the measured poses):
//! - **force balance** (eq. 12): |F_a + ΣF_r| < `balance_fraction`·|F_a| with ΣF_r ≠ 0, while
//!   the speed is below `stuck_progress_fraction`·v_max;
//! - **no progress**: over `stuck_window_s` the distance to the target fell by less than
//!   `stuck_progress_fraction`·v_max·window;
//! - **oscillation**: at least `oscillation_reversals` reversals (consecutive displacements at
//!   more than 90°) within the window.
//!
//! When one fires, the IAPF engages the rotating force on a side chosen once (the caller probes
//! for the freer side) and holds it until the distance to the target is `escape_margin_um`
//! below its value at the stuck point (escaped), or until `attempt_timeout_s` (the attempt
//! failed: the side flips). Each engagement or failed attempt counts; a new stuck point at
//! least `escape_margin_um` closer to the target than the previous one restarts the count.
//! More than `max_attempts` → give up.

use std::collections::VecDeque;

use super::forces::{Side, dot, norm, sub};
use super::params::IapfParams;

/// Which test found the robot stuck.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StuckReason {
    /// Eq. 12's condition: attraction and repulsion cancel.
    ForceBalance,
    /// Too little progress toward the target over the window.
    NoProgress,
    /// The path keeps reversing (only a reason for engaging the IAPF's rotating force; the APF
    /// reports it as [`super::LocalOutcome::Oscillating`]).
    Oscillation,
    /// The IAPF used up its rotating-force attempts without progress.
    AttemptsExhausted,
}

impl StuckReason {
    /// A short name for logs (`force-balance`, `no-progress`, `oscillation`,
    /// `attempts-exhausted`).
    pub fn as_str(self) -> &'static str {
        match self {
            StuckReason::ForceBalance => "force-balance",
            StuckReason::NoProgress => "no-progress",
            StuckReason::Oscillation => "oscillation",
            StuckReason::AttemptsExhausted => "attempts-exhausted",
        }
    }
}

/// One observed sample.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    t_s: f64,
    q: [f64; 2],
    d_um: f64,
}

/// The rotating mode while engaged.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Engaged {
    side: Side,
    since_s: f64,
    d_stuck_um: f64,
}

/// What an observation led to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StuckEvent {
    /// Nothing changed.
    None,
    /// A test fired while not engaged: the caller engages (IAPF) or stops (APF).
    Triggered(StuckReason),
    /// The rotating mode ended with progress.
    Escaped,
    /// An attempt timed out; the side was flipped and a new attempt started.
    Retried,
    /// Too many attempts: give up.
    GaveUp,
}

/// The detector's state, carried across calls of the per-frame planner.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StuckDetector {
    history: VecDeque<Sample>,
    engaged: Option<Engaged>,
    attempts: u32,
    last_stuck_d_um: Option<f64>,
}

/// True when the distance to the target fell by less than `fraction`·v_max·Δt between the
/// oldest and newest of `(t_s, d_um)`, and those span at least `window_s`.
pub fn no_progress(
    oldest: (f64, f64),
    newest: (f64, f64),
    window_s: f64,
    v_max: f64,
    fraction: f64,
) -> bool {
    let span = newest.0 - oldest.0;
    span >= window_s * (1.0 - 1e-9) && oldest.1 - newest.1 < fraction * v_max * span
}

/// Eq. 12's stuck condition: |F_a + F_r| < `fraction`·|F_a| with F_a ≠ 0 and F_r ≠ 0.
pub fn force_balance(f_att: [f64; 2], f_rep: [f64; 2], fraction: f64) -> bool {
    let a = norm(f_att);
    a > 0.0 && norm(f_rep) > 0.0 && norm([f_att[0] + f_rep[0], f_att[1] + f_rep[1]]) < fraction * a
}

/// The number of reversals along `points`: consecutive displacements, each longer than
/// `min_step_um`, at more than 90° to each other.
pub fn reversals(points: impl IntoIterator<Item = [f64; 2]>, min_step_um: f64) -> usize {
    let mut prev_point: Option<[f64; 2]> = None;
    let mut prev_step: Option<[f64; 2]> = None;
    let mut count = 0;
    for p in points {
        if let Some(a) = prev_point {
            let s = sub(p, a);
            if norm(s) <= min_step_um {
                continue;
            }
            if let Some(ps) = prev_step
                && dot(ps, s) < 0.0
            {
                count += 1;
            }
            prev_step = Some(s);
        }
        prev_point = Some(p);
    }
    count
}

impl StuckDetector {
    /// A fresh detector (no history, not engaged, no attempts).
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets everything.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// The side of the rotating force while engaged.
    pub fn engaged_side(&self) -> Option<Side> {
        self.engaged.map(|e| e.side)
    }

    /// Attempts counted since the last progress.
    pub fn attempts(&self) -> u32 {
        self.attempts
    }

    /// Records a sample at time `t_s` and position `q` (distance `d_um` to the target, speed
    /// `speed_um_s`, attraction and repulsion there) and runs the tests.
    #[allow(clippy::too_many_arguments)]
    pub fn observe(
        &mut self,
        p: &IapfParams,
        t_s: f64,
        q: [f64; 2],
        d_um: f64,
        speed_um_s: f64,
        f_att: [f64; 2],
        f_rep: [f64; 2],
    ) -> StuckEvent {
        // A sample not later than the last one (a repeated frame) replaces nothing.
        if self.history.back().is_some_and(|s| t_s <= s.t_s) {
            return StuckEvent::None;
        }
        self.history.push_back(Sample { t_s, q, d_um });
        while self
            .history
            .front()
            .is_some_and(|s| t_s - s.t_s > p.stuck_window_s * (1.0 + 1e-9))
        {
            self.history.pop_front();
        }
        if let Some(e) = self.engaged {
            if d_um < e.d_stuck_um - p.escape_margin_um {
                self.engaged = None;
                self.history.clear();
                self.history.push_back(Sample { t_s, q, d_um });
                return StuckEvent::Escaped;
            }
            if t_s - e.since_s > p.attempt_timeout_s {
                self.attempts += 1;
                if self.attempts > p.max_attempts {
                    self.engaged = None;
                    return StuckEvent::GaveUp;
                }
                self.engaged = Some(Engaged {
                    side: e.side.flipped(),
                    since_s: t_s,
                    ..e
                });
                return StuckEvent::Retried;
            }
            return StuckEvent::None;
        }
        let slow = speed_um_s < p.stuck_progress_fraction * p.speed_um_s;
        if slow && force_balance(f_att, f_rep, p.balance_fraction) {
            return StuckEvent::Triggered(StuckReason::ForceBalance);
        }
        let (first, last) = (self.history[0], self.history[self.history.len() - 1]);
        if no_progress(
            (first.t_s, first.d_um),
            (last.t_s, last.d_um),
            p.stuck_window_s,
            p.speed_um_s,
            p.stuck_progress_fraction,
        ) {
            return StuckEvent::Triggered(StuckReason::NoProgress);
        }
        let min_step = 0.05 * p.speed_um_s * p.step_s;
        if reversals(self.history.iter().map(|s| s.q), min_step) >= p.oscillation_reversals as usize
        {
            return StuckEvent::Triggered(StuckReason::Oscillation);
        }
        StuckEvent::None
    }

    /// Engages the rotating force on `side` at time `t_s`, distance `d_um` to the target.
    /// Returns false (and stays disengaged) when this exceeds `max_attempts`.
    pub fn engage(&mut self, p: &IapfParams, side: Side, t_s: f64, d_um: f64) -> bool {
        let progressed = self
            .last_stuck_d_um
            .is_some_and(|d0| d_um < d0 - p.escape_margin_um);
        if progressed {
            self.attempts = 0;
        }
        self.last_stuck_d_um = Some(match self.last_stuck_d_um {
            Some(d0) if !progressed => d0.min(d_um),
            _ => d_um,
        });
        self.attempts += 1;
        if self.attempts > p.max_attempts {
            return false;
        }
        self.engaged = Some(Engaged {
            side,
            since_s: t_s,
            d_stuck_um: d_um,
        });
        true
    }
}
