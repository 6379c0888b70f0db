//! The per-frame local planner (docs/design.md §3.4, §3.9): the supervisor calls
//! [`LocalPlanner::plan`] once per camera frame from the measured pose. The stuck detector,
//! the chosen rotation side and the attempt count persist across calls (they see the measured
//! poses); each call's look-ahead runs on a copy of them.

use super::params::{IapfError, IapfParams, LocalPlannerKind};
use super::rollout::{World, check_moving, check_point, steps_for};
use super::stuck::StuckDetector;
use super::{LocalPlan, MovingObstacle, StaticQuery};

/// A stateful IAPF / APF local planner.
#[derive(Debug, Clone)]
pub struct LocalPlanner {
    params: IapfParams,
    detector: StuckDetector,
}

impl LocalPlanner {
    /// A planner with validated `params` (every value finite and in range, the rotation angle
    /// in (0, 90°]); the error names the first bad key.
    pub fn new(params: IapfParams) -> Result<Self, IapfError> {
        params.validate()?;
        Ok(LocalPlanner {
            params,
            detector: StuckDetector::new(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &IapfParams {
        &self.params
    }

    /// Which planner (`params.kind`).
    pub fn kind(&self) -> LocalPlannerKind {
        self.params.kind
    }

    /// Forgets the stuck history, the chosen side and the attempt count (call when entering a
    /// new emergency).
    pub fn reset(&mut self) {
        self.detector.reset();
    }

    /// The persistent detector state (for logging and tests).
    pub fn detector(&self) -> &StuckDetector {
        &self.detector
    }

    /// Plans from the measured position `q_um`, velocity `v_um_s` at frame time `t_s` toward the
    /// local target `q_t_um` over `params.horizon_s`. `moving` obstacles' centres refer to `t_s`.
    /// The measured sample updates the persistent detector (a stuck point engages the rotating
    /// force on the freer side and holds it across frames until escaped); the look-ahead runs
    /// on a copy. Frames not later than the previous one do not update the detector. Keep
    /// `q_t_um` fixed during one emergency (the progress and escape tests measure the distance
    /// to it) and call [`Self::reset`] when choosing a new one.
    ///
    /// Errors name the bad argument (non-finite position, velocity, time or target, a bad
    /// moving obstacle, a non-finite query answer).
    pub fn plan(
        &mut self,
        q_um: [f64; 2],
        v_um_s: [f64; 2],
        t_s: f64,
        q_t_um: [f64; 2],
        static_query: StaticQuery<'_>,
        moving: &[MovingObstacle],
    ) -> Result<LocalPlan, IapfError> {
        check_point("q_um", q_um)?;
        check_point("v_um_s", v_um_s)?;
        check_point("q_t_um", q_t_um)?;
        if !t_s.is_finite() {
            return Err(IapfError::input(
                "t_s",
                format!("must be finite, got {t_s}"),
            ));
        }
        check_moving(moving)?;
        let p = &self.params;
        let world = World {
            p,
            kind: p.kind,
            q_t: q_t_um,
            static_query,
            moving,
            t_ref: t_s,
        };
        let n = steps_for(p.horizon_s, p.step_s);
        let first = world.decide(&mut self.detector, q_um, v_um_s, t_s, false)?;
        let mut look_ahead = self.detector.clone();
        world.run(&mut look_ahead, q_um, v_um_s, t_s, n, Some(first))
    }
}
