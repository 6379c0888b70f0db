//! Coil dynamics for the twin: the chain from a current set-point to the effective current
//! that multiplies the actuation matrix.
//!
//! For each coil, per step of at most [`MAX_SUBSTEP_S`]:
//! 1. the supply clips the set-point to ±I_max;
//! 2. the coil current I follows it with a first-order lag of time constant τ = L/R, discretised
//!    exactly for a set-point held over the step: ΔI = (I_set − I)(1 − e^{−h/τ});
//! 3. |ΔI| is limited to slew·h (the supply's voltage headroom);
//! 4. core saturation I_s = a·erf(b·I) ([`crate::saturation`]; identity when switched off);
//! 5. play-operator hysteresis of width `hysteresis_frac`·I_max on I_s
//!    ([`crate::hysteresis`]), giving the effective current I_eff.
//!
//! A failed coil (open circuit) carries I = I_eff = 0 whatever its set-point.

use crate::COIL_COUNT;
use crate::error::ActuationError;
use crate::hysteresis::PlayOperator;
use crate::params::ActuationParams;
use crate::saturation::Saturation;

/// Longest internal integration step, s (1 ms, the twin's physics rate). Longer calls to
/// [`CoilBank::step`] are split into equal sub-steps no longer than this.
pub const MAX_SUBSTEP_S: f64 = 1e-3;

/// The eight coils' current dynamics (lag, slew, saturation, hysteresis).
#[derive(Debug, Clone, PartialEq)]
pub struct CoilBank {
    max_current_a: f64,
    tau_s: f64,
    slew_a_per_s: f64,
    saturation: Option<Saturation>,
    failed: [bool; COIL_COUNT],
    current_a: [f64; COIL_COUNT],
    effective_a: [f64; COIL_COUNT],
    play: [PlayOperator; COIL_COUNT],
    time_s: f64,
}

impl CoilBank {
    /// A bank at rest (all currents 0, cores demagnetised) with `params`' dynamics and failed
    /// coils. Fails on invalid parameters.
    pub fn new(params: &ActuationParams) -> Result<CoilBank, ActuationError> {
        params.validate()?;
        let enabled = params.enabled_mask();
        Ok(CoilBank {
            max_current_a: params.max_current_a,
            tau_s: params.coil_tau_ms * 1e-3,
            slew_a_per_s: params.slew_a_per_ms * 1e3,
            saturation: params
                .saturation
                .then(|| Saturation::for_max_current(params.max_current_a)),
            failed: enabled.map(|e| !e),
            current_a: [0.0; COIL_COUNT],
            effective_a: [0.0; COIL_COUNT],
            play: [PlayOperator::new(params.hysteresis_frac * params.max_current_a); COIL_COUNT],
            time_s: 0.0,
        })
    }

    /// Advances by `dt_s` (> 0; split into sub-steps ≤ 1 ms) with the set-points
    /// `setpoints_a` (A, held constant over the step) and returns the effective currents, A.
    /// Errors on a non-finite set-point or a non-positive / non-finite step; the state is
    /// then unchanged.
    pub fn step(
        &mut self,
        setpoints_a: &[f64; COIL_COUNT],
        dt_s: f64,
    ) -> Result<[f64; COIL_COUNT], ActuationError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ActuationError::BadTimeStep { dt_s });
        }
        if !setpoints_a.iter().all(|v| v.is_finite()) {
            return Err(ActuationError::NonFinite {
                what: "coil set-point",
            });
        }
        let n = (dt_s / MAX_SUBSTEP_S).ceil().max(1.0) as usize;
        let h = dt_s / n as f64;
        let gain = if self.tau_s > 0.0 {
            -(-h / self.tau_s).exp_m1()
        } else {
            1.0
        };
        let max_delta = self.slew_a_per_s * h;
        for _ in 0..n {
            for (k, &setpoint) in setpoints_a.iter().enumerate() {
                if self.failed[k] {
                    self.current_a[k] = 0.0;
                    self.effective_a[k] = 0.0;
                    continue;
                }
                let target = setpoint.clamp(-self.max_current_a, self.max_current_a);
                let delta = ((target - self.current_a[k]) * gain).clamp(-max_delta, max_delta);
                self.current_a[k] += delta;
                let s = match &self.saturation {
                    Some(sat) => sat.apply(self.current_a[k]),
                    None => self.current_a[k],
                };
                self.effective_a[k] = self.play[k].update(s);
            }
        }
        self.time_s += dt_s;
        Ok(self.effective_a)
    }

    /// The coil currents I (after lag and slew, before saturation and hysteresis), A.
    pub fn currents_a(&self) -> [f64; COIL_COUNT] {
        self.current_a
    }

    /// The effective currents I_eff (what multiplies the actuation matrix), A.
    pub fn effective_currents_a(&self) -> [f64; COIL_COUNT] {
        self.effective_a
    }

    /// Time advanced since construction or [`Self::reset`], s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Marks coil `number` (1–8) failed (`true`) or repaired (`false`) from now on; a failed
    /// coil's current drops to 0 at the next step. Errors (key `failed_coils`) on a number
    /// outside 1–8.
    pub fn set_failed(&mut self, number: usize, failed: bool) -> Result<(), ActuationError> {
        if !(1..=COIL_COUNT).contains(&number) {
            return Err(ActuationError::InvalidParam {
                key: "failed_coils",
                reason: format!("coil {number} does not exist (coils are numbered 1–{COIL_COUNT})"),
            });
        }
        self.failed[number - 1] = failed;
        Ok(())
    }

    /// Which coils are failed (index k = coil k + 1).
    pub fn failed(&self) -> [bool; COIL_COUNT] {
        self.failed
    }

    /// Back to rest: currents 0, cores demagnetised, time 0 (failed coils stay failed).
    pub fn reset(&mut self) {
        self.current_a = [0.0; COIL_COUNT];
        self.effective_a = [0.0; COIL_COUNT];
        for p in &mut self.play {
            p.reset();
        }
        self.time_s = 0.0;
    }
}
