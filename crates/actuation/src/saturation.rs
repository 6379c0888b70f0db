//! Core saturation of an electromagnet: I_eff = a·erf(b·I) (the form ETH's mag_manip uses for
//! eMNS cores), with a = 2·I_max and a·b = √π/2 so that the small-signal gain dI_eff/dI at 0
//! is 1 and I_eff → ±a for large |I|. At the current limit I_eff(I_max) = 2·erf(√π/4)·I_max
//! ≈ 0.938·I_max: a full-current coil gives 6 % less field than the linear model.

use crate::COIL_COUNT;
use crate::erf::{erf, erf_inv};

/// The saturation curve I_eff = a·erf(b·I).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// Limit a of the effective current, A.
    pub a: f64,
    /// Scale b, 1/A.
    pub b: f64,
}

impl Saturation {
    /// The curve for a coil whose current limit is `max_current_a`: a = 2·I_max,
    /// b = √π/(2a).
    pub fn for_max_current(max_current_a: f64) -> Self {
        let a = 2.0 * max_current_a;
        Saturation {
            a,
            b: std::f64::consts::PI.sqrt() / (2.0 * a),
        }
    }

    /// Effective (field-producing) current for the coil current `current_a`, A.
    pub fn apply(&self, current_a: f64) -> f64 {
        self.a * erf(self.b * current_a)
    }

    /// Slope dI_eff/dI at `current_a` (1 at 0).
    pub fn slope(&self, current_a: f64) -> f64 {
        let x = self.b * current_a;
        self.a * self.b * 2.0 / std::f64::consts::PI.sqrt() * (-x * x).exp()
    }

    /// The coil current that gives the effective current `effective_a` (|effective_a| < a);
    /// a controller can pre-compensate saturation with it. NaN when |effective_a| ≥ a.
    pub fn inverse(&self, effective_a: f64) -> f64 {
        let y = effective_a / self.a;
        if y.abs() >= 1.0 {
            return f64::NAN;
        }
        erf_inv(y) / self.b
    }

    /// Coil set-points that make the effective currents `effective_a` despite saturation
    /// (I = [`Self::inverse`] of each), clipped to ±`max_current_a`: an effective current
    /// beyond `apply(max_current_a)` (≈ 0.938·I_max) is out of reach and gets the limit.
    /// Lag and hysteresis are not compensated.
    pub fn precompensate(
        &self,
        effective_a: &[f64; COIL_COUNT],
        max_current_a: f64,
    ) -> [f64; COIL_COUNT] {
        effective_a.map(|e| {
            let reach = self.apply(max_current_a);
            if e.abs() >= reach {
                max_current_a.copysign(e)
            } else {
                self.inverse(e).clamp(-max_current_a, max_current_a)
            }
        })
    }
}
