//! Core saturation of an electromagnet: I_eff = a·erf(b·I) (the form ETH's mag_manip uses for
//! eMNS cores), with a = 2·I_max and a·b = √π/2 so that the small-signal gain dI_eff/dI at 0
//! is 1 and I_eff → ±a for large |I|. At the current limit I_eff(I_max) = 2·erf(√π/4)·I_max
//! ≈ 0.938·I_max: a full-current coil gives 6 % less field than the linear model.
//!
//! erf is the `libm` crate's (a port of fdlibm/musl, < 1 ulp); its inverse, which `libm` does
//! not have, is [`erf_inv`]: a few Newton steps on `libm::erf`.

use crate::COIL_COUNT;
use libm::erf;
use std::f64::consts::PI;

/// The inverse of erf on (−1, 1): Newton's method on `libm::erf` from Winitzki's closed-form
/// start (relative error < 2·10⁻³), to the precision of erf (|erf(x) − y| ≲ 1e-16).
/// ±∞ at ±1, NaN for NaN or |y| > 1.
pub fn erf_inv(y: f64) -> f64 {
    if y.is_nan() || y.abs() > 1.0 {
        return f64::NAN;
    }
    if y.abs() == 1.0 {
        return f64::INFINITY.copysign(y);
    }
    if y == 0.0 {
        return y;
    }
    let ay = y.abs();
    let a = 0.147;
    let ln = (1.0 - ay * ay).ln();
    let t = 2.0 / (PI * a) + ln / 2.0;
    let mut x = ((t * t - ln / a).sqrt() - t).sqrt();
    for _ in 0..50 {
        // d erf/dx = (2/√π)·e^{−x²}.
        let step = (erf(x) - ay) / (2.0 / PI.sqrt() * (-x * x).exp());
        x -= step;
        if step.abs() <= 1e-16 * x.abs() {
            break;
        }
    }
    x.copysign(y)
}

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
            b: PI.sqrt() / (2.0 * a),
        }
    }

    /// Effective (field-producing) current for the coil current `current_a`, A.
    pub fn apply(&self, current_a: f64) -> f64 {
        self.a * erf(self.b * current_a)
    }

    /// Slope dI_eff/dI at `current_a` (1 at 0).
    pub fn slope(&self, current_a: f64) -> f64 {
        let x = self.b * current_a;
        self.a * self.b * 2.0 / PI.sqrt() * (-x * x).exp()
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
