//! `[randomize]`: what `helinav montecarlo` draws for each seed, so that a batch of runs
//! covers obstacle positions, pop-up times and velocities rather than repeating one layout.
//!
//! The draws come from their own PCG-64 stream seeded by the run's seed (independent of the
//! twin's physics and camera streams): the same scenario and seed give the same layout.

use crate::scenario::Scenario;
use helinav_core::params::ParamError;
use rand::RngExt;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

/// Stream id of the layout draws (distinct from the twin's streams).
const STREAM: u64 = 0x6c61_796f_7574;

/// `[randomize]` in a scenario file. Every range is `[lo, hi]`, drawn uniformly; an absent key
/// leaves that part of the scenario as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomizeSpec {
    /// Each event's appearance time is drawn from this range, s.
    pub event_at_s: Option<[f64; 2]>,
    /// Each event's centre is shifted along the path direction (start → goal) by a draw
    /// from this range, µm.
    pub event_along_um: Option<[f64; 2]>,
    /// … and across it (to the left positive) by a draw from this range, µm.
    pub event_across_um: Option<[f64; 2]>,
    /// Each moving event's speed is drawn from this range (its direction kept), µm/s.
    pub event_speed_um_s: Option<[f64; 2]>,
    /// Each static obstacle is shifted in x and y by independent draws from this range, µm.
    pub obstacle_shift_um: Option<[f64; 2]>,
}

impl RandomizeSpec {
    /// True when nothing is drawn.
    pub fn is_empty(&self) -> bool {
        *self == RandomizeSpec::default()
    }

    /// Checks the ranges (names the key).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (k, r) in [
            ("event_at_s", self.event_at_s),
            ("event_along_um", self.event_along_um),
            ("event_across_um", self.event_across_um),
            ("event_speed_um_s", self.event_speed_um_s),
            ("obstacle_shift_um", self.obstacle_shift_um),
        ] {
            if let Some([lo, hi]) = r
                && !(lo.is_finite() && hi.is_finite() && lo <= hi && hi - lo <= 1e6)
            {
                return Err(ParamError::new(
                    format!("randomize.{k}"),
                    format!("needs a finite range [lo, hi] with lo ≤ hi, got [{lo}, {hi}]"),
                ));
            }
        }
        if let Some([lo, _]) = self.event_at_s
            && lo < 0.0
        {
            return Err(ParamError::new(
                "randomize.event_at_s",
                "must not be negative",
            ));
        }
        if let Some([lo, _]) = self.event_speed_um_s
            && lo < 0.0
        {
            return Err(ParamError::new(
                "randomize.event_speed_um_s",
                "must not be negative",
            ));
        }
        Ok(())
    }
}

fn draw(rng: &mut Pcg64, r: [f64; 2]) -> f64 {
    if r[1] > r[0] {
        r[0] + (r[1] - r[0]) * rng.random::<f64>()
    } else {
        r[0]
    }
}

/// The scenario with its `[randomize]` draws for `seed` applied (and `seed` set). A layout
/// whose start or goal ends up inside an obstacle is redrawn (up to 100 times); the layout
/// is otherwise taken as drawn.
pub fn randomized(sc: &Scenario, seed: u64) -> Result<Scenario, ParamError> {
    let mut out = sc.clone();
    out.seed = seed;
    let spec = &sc.randomize;
    if spec.is_empty() {
        return Ok(out);
    }
    let mut rng = Pcg64::new(
        seed as u128 ^ ((STREAM as u128) << 64),
        0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96,
    );
    let goal = sc.task.goal.unwrap_or(sc.task.start);
    let (dx, dy) = (goal[0] - sc.task.start[0], goal[1] - sc.task.start[1]);
    let n = dx.hypot(dy).max(1e-9);
    let (ux, uy) = (dx / n, dy / n);
    for _attempt in 0..100 {
        let mut cand = sc.clone();
        cand.seed = seed;
        for ob in cand.world.obstacles.iter_mut() {
            if let Some(r) = spec.obstacle_shift_um {
                let d = [draw(&mut rng, r), draw(&mut rng, r)];
                *ob = ob.translated(d);
            }
        }
        for ev in cand.world.events.iter_mut() {
            if let Some(r) = spec.event_at_s {
                ev.at_s = draw(&mut rng, r);
            }
            let a = spec.event_along_um.map_or(0.0, |r| draw(&mut rng, r));
            let c = spec.event_across_um.map_or(0.0, |r| draw(&mut rng, r));
            ev.translate([a * ux - c * uy, a * uy + c * ux]);
            if let Some(r) = spec.event_speed_um_s {
                let v = ev.velocity_um_s;
                let m = v[0].hypot(v[1]);
                if m > 0.0 {
                    let k = draw(&mut rng, r) / m;
                    ev.velocity_um_s = [v[0] * k, v[1] * k];
                }
            }
        }
        let clear = |p: [f64; 2]| {
            cand.world
                .obstacles
                .iter()
                .all(|s| s.signed_distance(p) > cand.navigation.inflation_radius_um)
        };
        if clear(cand.task.start) && clear(goal) {
            out = cand;
            return Ok(out);
        }
    }
    Err(ParamError::new(
        "randomize",
        "100 draws all put the start or the goal inside an obstacle: narrow the ranges",
    ))
}
