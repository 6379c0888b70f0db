//! The PLOS-PID blend of eq. 20: LP(μ/(1+μ)·PLOS + 1/(1+μ)·PID), computed on deviations from
//! the path direction γ and then passed through a first-order low-pass filter.

use crate::guidance::{Geometry, GuidanceLaw, PidLaw};
use crate::lowpass::LowPass;
use crate::plos::Plos;

/// The blended PLOS-PID law (eq. 20).
#[derive(Debug, Clone)]
pub struct PlosPid {
    /// The PLOS part (eq. 18).
    pub plos: Plos,
    /// The PID part (eq. 19).
    pub pid: PidLaw,
    /// Weight ratio μ ≥ 0 of PLOS to PID.
    pub mu: f64,
    /// The low-pass LP(·).
    pub lowpass: LowPass,
    /// Bound on |ψ − γ|, rad.
    pub max_deviation_rad: f64,
}

/// The blend μ/(1+μ)·a + 1/(1+μ)·b of eq. 20.
pub fn blend(mu: f64, plos: f64, pid: f64) -> f64 {
    (mu * plos + pid) / (1.0 + mu)
}

impl GuidanceLaw for PlosPid {
    fn reset(&mut self) {
        self.plos.reset();
        self.pid.reset();
        self.lowpass.reset();
    }

    fn deviation_rad(&mut self, g: &Geometry, dt_s: f64) -> f64 {
        let a = self.plos.deviation_rad(g, dt_s);
        let b = self.pid.deviation_rad(g, dt_s);
        self.lowpass
            .filter(blend(self.mu, a, b), dt_s)
            .clamp(-self.max_deviation_rad, self.max_deviation_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights() {
        assert!((blend(1.0, 0.4, -0.2) - 0.1).abs() < 1e-15);
        assert!((blend(3.0, 1.0, 0.0) - 0.75).abs() < 1e-15);
        assert_eq!(blend(0.0, 5.0, 0.25), 0.25);
    }
}
