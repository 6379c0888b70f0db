//! The outside baseline: integral line-of-sight guidance (ILOS) of Børhaug, Pavlov & Pettersen,
//! "Integral LOS control for path following of underactuated marine surface vessels in the
//! presence of constant ocean currents" (IEEE CDC 2008), popularised by Fossen's Handbook of
//! Marine Craft Hydrodynamics and Motion Control. It was designed for exactly this problem: a
//! kinematic vehicle steered by its heading, pushed sideways by an unknown, slowly varying
//! current (here: wall drift and flow).
//!
//! ψ = γ − atan((y_e + σ·y_int)/Δ),  ẏ_int = U·y_e / sqrt(Δ² + (y_e + σ·y_int)²)
//!
//! with y_e = E_d, Δ the look-ahead distance L (eq. 17) and U the nominal speed. The integral
//! rate is scaled by U/√(·) so that y_int is a length (µm) and σ is dimensionless (Børhaug's
//! Δ·y_e/(…) form has the speed implicit in the units). Linearised on a straight path with a
//! constant lateral drift, ẏ_e = −a(y_e + σ y_int) + D_⊥, ẏ_int = a·y_e with a = U/Δ: the
//! characteristic polynomial s² + a s + σ a² is critically damped at σ = 1/4 (the default), and
//! the steady state has y_e = 0 for any constant D_⊥ < U.

use crate::guidance::{Geometry, GuidanceLaw};

/// The ILOS guidance law.
#[derive(Debug, Clone)]
pub struct Ilos {
    /// Integral weight σ (dimensionless, ≥ 0).
    pub sigma: f64,
    /// Bound on |ψ − γ|, rad.
    pub max_deviation_rad: f64,
    /// Bound on |σ·y_int|, µm (anti-windup).
    pub integral_limit_um: f64,
    y_int_um: f64,
}

impl Ilos {
    /// An ILOS law with weight `sigma`, deviation bound `max_deviation_rad` and integral bound
    /// `integral_limit_um` (on σ·y_int, µm).
    pub fn new(sigma: f64, max_deviation_rad: f64, integral_limit_um: f64) -> Self {
        Ilos {
            sigma,
            max_deviation_rad,
            integral_limit_um,
            y_int_um: 0.0,
        }
    }

    /// The integral state y_int, µm.
    pub fn integral_um(&self) -> f64 {
        self.y_int_um
    }
}

impl GuidanceLaw for Ilos {
    fn reset(&mut self) {
        self.y_int_um = 0.0;
    }

    fn deviation_rad(&mut self, g: &Geometry, dt_s: f64) -> f64 {
        let y = g.cross_track_um;
        let delta = g.lookahead_um.max(1e-9);
        let dev = -((y + self.sigma * self.y_int_um) / delta).atan();
        if dt_s > 0.0 && dt_s.is_finite() && self.sigma > 0.0 {
            let rate = g.speed_um_s * y
                / (delta * delta + (y + self.sigma * self.y_int_um).powi(2)).sqrt();
            let lim = self.integral_limit_um / self.sigma;
            self.y_int_um = (self.y_int_um + rate * dt_s).clamp(-lim, lim);
        }
        dev.clamp(-self.max_deviation_rad, self.max_deviation_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::straight_geometry;

    #[test]
    fn first_step_is_plain_los_and_integral_grows() {
        let mut ilos = Ilos::new(0.25, 1.5, 100.0);
        let g = straight_geometry(10.0, 0.0, 40.0);
        let dev = ilos.deviation_rad(&g, 0.1);
        assert!((dev + (10.0f64 / 40.0).atan()).abs() < 1e-12);
        // ẏ_int = 20·10/sqrt(1600 + 100) over 0.1 s.
        assert!((ilos.integral_um() - 0.1 * 200.0 / 1700f64.sqrt()).abs() < 1e-12);
        assert!(ilos.deviation_rad(&g, 0.1) < dev);
    }
}
