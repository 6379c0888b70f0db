//! A verified global trajectory as the follower's reference: its path (the trajectory sampled
//! densely) and its speed profile by arc length, so that the follower tracks both (the
//! minimum-jerk trajectory of eqs. 5–8, within its limits).

use helinav_control::{PathError, ReferencePath};
use helinav_core::Vec2;
use helinav_trajectory::{PlannedTrajectory, State};

/// Samples of the trajectory are taken every this many seconds (≤ 0.5 µm apart at 20 µm/s).
pub const SAMPLE_DT_S: f64 = 0.025;

/// The follower never asks for less than this fraction of the cruise speed (a rest-to-rest
/// trajectory starts and ends at 0 µm/s; the follower's arrival test ends the run).
pub const MIN_SPEED_FRACTION: f64 = 0.35;

/// The adopted global plan.
#[derive(Debug, Clone)]
pub struct GlobalPlan {
    /// The verified trajectory.
    pub planned: PlannedTrajectory,
    /// Its samples `(t_s, point_um, speed_um_s)`, `t_s` from the trajectory's start.
    pub samples: Vec<(f64, Vec2, f64)>,
    /// Arc length of each sample along the sampled path, µm.
    pub arclen_um: Vec<f64>,
    /// When the plan was adopted, s (plant clock).
    pub adopted_at_s: f64,
}

impl GlobalPlan {
    /// Samples `planned` (adopted at `adopted_at_s`).
    pub fn new(planned: PlannedTrajectory, adopted_at_s: f64) -> Self {
        let d = planned.duration();
        let n = (d / SAMPLE_DT_S).ceil().max(1.0) as usize;
        let mut samples = Vec::with_capacity(n + 1);
        let mut arclen_um = Vec::with_capacity(n + 1);
        let mut s = 0.0;
        for k in 0..=n {
            let t = (k as f64 * SAMPLE_DT_S).min(d);
            let st: State = planned.eval(t);
            if let Some(&(_, q, _)) = samples.last() {
                let q: Vec2 = q;
                s += (st.p[0] - q[0]).hypot(st.p[1] - q[1]);
            }
            samples.push((t, st.p, st.speed()));
            arclen_um.push(s);
        }
        GlobalPlan {
            planned,
            samples,
            arclen_um,
            adopted_at_s,
        }
    }

    /// The sampled path as a follower reference.
    pub fn reference(&self) -> Result<ReferencePath, PathError> {
        let pts: Vec<Vec2> = self.samples.iter().map(|s| s.1).collect();
        ReferencePath::polyline(&pts)
    }

    /// The goal (the trajectory's end), µm.
    pub fn goal_um(&self) -> Vec2 {
        self.samples.last().map(|s| s.1).unwrap_or([f64::NAN; 2])
    }

    /// Index of the sample at arc length `s_um` (the first at or beyond it).
    pub fn index_at(&self, s_um: f64) -> usize {
        self.arclen_um
            .partition_point(|&a| a < s_um)
            .min(self.samples.len().saturating_sub(1))
    }

    /// The trajectory's state at arc length `s_um` (for a replan from the moving state).
    pub fn state_at(&self, s_um: f64) -> State {
        let i = self.index_at(s_um);
        self.planned.eval(self.samples[i].0)
    }

    /// The speed the follower is asked for at arc length `s_um`, µm/s: the trajectory's speed
    /// there, at least `MIN_SPEED_FRACTION` of `cruise_um_s`.
    pub fn speed_at(&self, s_um: f64, cruise_um_s: f64) -> f64 {
        let i = self.index_at(s_um);
        self.samples[i].2.max(MIN_SPEED_FRACTION * cruise_um_s)
    }

    /// The remaining samples from arc length `s_um` as `(t_s, point)`, with times shifted so
    /// that the first is `now_s` and the later ones follow the trajectory's timing.
    pub fn remaining_from(&self, s_um: f64, now_s: f64) -> Vec<(f64, Vec2)> {
        let i = self.index_at(s_um);
        let t0 = self.samples[i].0;
        self.samples[i..]
            .iter()
            .map(|&(t, p, _)| (now_s + (t - t0), p))
            .collect()
    }

    /// The first point on the path beyond arc length `s_um` that is at least `ahead_um`
    /// further along and satisfies `free`; `None` when none is left.
    pub fn point_beyond(
        &self,
        s_um: f64,
        ahead_um: f64,
        free: impl Fn(Vec2) -> bool,
    ) -> Option<(f64, Vec2)> {
        let i = self.index_at(s_um + ahead_um);
        self.samples[i..]
            .iter()
            .zip(&self.arclen_um[i..])
            .find(|((_, p, _), _)| free(*p))
            .map(|((_, p, _), &a)| (a, *p))
    }

    /// Path length, µm.
    pub fn length_um(&self) -> f64 {
        self.arclen_um.last().copied().unwrap_or(0.0)
    }
}
