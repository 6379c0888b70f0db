//! The linear extended state observer of eq. 15, per axis, in discrete time at the camera rate.
//!
//! Per axis the extended state is a = [p, D] (position µm, lumped disturbance velocity µm/s)
//! with the motion model of eq. 1, ṗ = g + D, Ḋ ≈ 0, where g is the expected velocity from the
//! command. The continuous observer (eq. 15)
//!
//! ```text
//! dp̂/dt = D̂ + g + λ1 (p − p̂),   dD̂/dt = λ2 (p − p̂)
//! ```
//!
//! has the error dynamics ė = A e + B of eq. 16 with A = [[−λ1, 1], [−λ2, 0]]. Bandwidth
//! parameterisation (Gao 2003): both poles at −ω_o, λ1 = 2ω_o, λ2 = ω_o².
//!
//! In discrete time with sample period T (the camera period), the observer is the predictor
//!
//! ```text
//! r_k     = y_k − p̂_k
//! p̂_k+1  = p̂_k + T (D̂_k + g_k) + k1 r_k
//! D̂_k+1  = D̂_k + k2 r_k
//! ```
//!
//! whose error e = [p − p̂, D − D̂] obeys e_k+1 = M e_k with M = [[1 − k1, T], [−k2, 1]] for a
//! constant disturbance. Two discretisations are offered ([`Discretisation`]):
//! - `Exact` (pole-matched, the default): both eigenvalues of M at β = e^(−ω_o T), the poles of
//!   the continuous error dynamics sampled at T: k1 = 2(1 − β), k2 = (1 − β)²/T. Stable for
//!   every ω_o > 0 and T > 0 (spectral radius β < 1).
//! - `Euler` (forward Euler of eq. 15): k1 = λ1 T = 2ω_o T, k2 = λ2 T = ω_o² T, which places
//!   both eigenvalues at 1 − ω_o T: stable only for ω_o T < 2.
//!
//! For a constant disturbance D with exact g and p̂_0 = p_0, D̂_0 = 0, the estimation error of
//! D̂ after k samples is exactly D·β^k·(1 + k(1 − β)/β) (M has a double eigenvalue β, so
//! M^k = β^k I + kβ^(k−1)(M − βI)); for small ω_o T this is the continuous D·(1 + ω_o t)e^(−ω_o t).

helinav_core::named_kinds! {
    /// How the continuous observer (eq. 15) is turned into a discrete one.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum Discretisation for "controller.eso_discretisation", "ESO discretisation" {
        /// Pole-matched: discrete error poles at e^(−ω_o T) (stable for any T).
        #[default]
        Exact = "exact",
        /// Forward Euler of eq. 15: poles at 1 − ω_o T (stable for ω_o T < 2).
        Euler = "euler",
    }
}

/// Observer gains (k1 dimensionless, k2 in 1/s) for bandwidth `omega_rad_s` and sample period
/// `dt_s` (see the module docs).
pub fn eso_gains(omega_rad_s: f64, dt_s: f64, disc: Discretisation) -> (f64, f64) {
    match disc {
        Discretisation::Exact => {
            // 1 − β with β = e^(−ω_o T), without cancellation for small ω_o T.
            let one_minus = -(-omega_rad_s * dt_s).exp_m1();
            (2.0 * one_minus, one_minus * one_minus / dt_s)
        }
        Discretisation::Euler => (2.0 * omega_rad_s * dt_s, omega_rad_s * omega_rad_s * dt_s),
    }
}

/// The discrete error-dynamics matrix M = [[1 − k1, T], [−k2, 1]] of one axis (row-major).
pub fn error_matrix(omega_rad_s: f64, dt_s: f64, disc: Discretisation) -> [[f64; 2]; 2] {
    let (k1, k2) = eso_gains(omega_rad_s, dt_s, disc);
    [[1.0 - k1, dt_s], [-k2, 1.0]]
}

/// Spectral radius of a real 2×2 matrix (largest eigenvalue modulus).
pub fn spectral_radius_2x2(m: [[f64; 2]; 2]) -> f64 {
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        let r = disc.sqrt();
        (tr / 2.0 + r).abs().max((tr / 2.0 - r).abs())
    } else {
        // Complex pair: |λ|² = det.
        det.sqrt()
    }
}

/// One axis of the observer: estimates [p, D]. Units µm and µm/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoAxis {
    /// Position estimate p̂, µm (the prediction for the next measurement).
    pub p_um: f64,
    /// Disturbance estimate D̂, µm/s.
    pub d_um_s: f64,
}

/// The two-axis ESO of eq. 15 (axes x and y of the world frame).
#[derive(Debug, Clone)]
pub struct Eso {
    omega_rad_s: f64,
    disc: Discretisation,
    axes: Option<[EsoAxis; 2]>,
    gains_for: f64,
    gains: (f64, f64),
}

impl Eso {
    /// An observer of bandwidth `omega_rad_s` (> 0, rad/s), not yet initialised.
    pub fn new(omega_rad_s: f64, disc: Discretisation) -> Self {
        Eso {
            omega_rad_s,
            disc,
            axes: None,
            gains_for: f64::NAN,
            gains: (0.0, 0.0),
        }
    }

    /// The bandwidth ω_o, rad/s.
    pub fn bandwidth_rad_s(&self) -> f64 {
        self.omega_rad_s
    }

    /// Forgets the state; the next measurement initialises p̂ to itself and D̂ to 0.
    pub fn reset(&mut self) {
        self.axes = None;
    }

    /// True once a measurement has initialised the state.
    pub fn is_initialised(&self) -> bool {
        self.axes.is_some()
    }

    /// Position estimate p̂, µm (`None` before the first measurement).
    pub fn position_um(&self) -> Option<[f64; 2]> {
        self.axes.map(|a| [a[0].p_um, a[1].p_um])
    }

    /// Disturbance estimate D̂, µm/s (zero before the first measurement).
    pub fn disturbance_um_s(&self) -> [f64; 2] {
        self.axes.map_or([0.0, 0.0], |a| [a[0].d_um_s, a[1].d_um_s])
    }

    /// The innovation r = y − p̂ for measurement `y_um` (µm). The first measurement initialises
    /// the state (p̂ = y, D̂ = 0) and gives r = 0.
    pub fn innovation(&mut self, y_um: [f64; 2]) -> [f64; 2] {
        match self.axes {
            None => {
                self.axes = Some([
                    EsoAxis {
                        p_um: y_um[0],
                        d_um_s: 0.0,
                    },
                    EsoAxis {
                        p_um: y_um[1],
                        d_um_s: 0.0,
                    },
                ]);
                [0.0, 0.0]
            }
            Some(a) => [y_um[0] - a[0].p_um, y_um[1] - a[1].p_um],
        }
    }

    /// One sample: with innovation `r_um` (from [`Eso::innovation`], or zero for a lost frame)
    /// and the expected velocity `g_um_s` over the next sample period `dt_s`, advances p̂ and D̂
    /// to the next measurement instant. No-op before initialisation or for dt ≤ 0.
    pub fn advance(&mut self, r_um: [f64; 2], g_um_s: [f64; 2], dt_s: f64) {
        if !(dt_s > 0.0 && dt_s.is_finite()) {
            return;
        }
        if self.gains_for != dt_s {
            self.gains = eso_gains(self.omega_rad_s, dt_s, self.disc);
            self.gains_for = dt_s;
        }
        let (k1, k2) = self.gains;
        if let Some(axes) = self.axes.as_mut() {
            for i in 0..2 {
                let a = &mut axes[i];
                let (r, g) = (r_um[i], g_um_s[i]);
                if !(r.is_finite() && g.is_finite()) {
                    continue;
                }
                a.p_um += dt_s * (a.d_um_s + g) + k1 * r;
                a.d_um_s += k2 * r;
            }
        }
    }

    /// Convenience: innovation then advance; returns the innovation.
    pub fn update(&mut self, y_um: [f64; 2], g_um_s: [f64; 2], dt_s: f64) -> [f64; 2] {
        let r = self.innovation(y_um);
        self.advance(r, g_um_s, dt_s);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poles_where_designed() {
        let t = 1.0 / 30.0;
        for &w in &[0.5, 2.0, 10.0, 50.0] {
            let m = error_matrix(w, t, Discretisation::Exact);
            let rho = spectral_radius_2x2(m);
            // A double eigenvalue is sensitive to rounding (error ~ sqrt(machine epsilon)).
            assert!((rho - (-w * t).exp()).abs() < 1e-6, "{w}: {rho}");
            let m = error_matrix(w, t, Discretisation::Euler);
            assert!((spectral_radius_2x2(m) - (1.0 - w * t).abs()).abs() < 1e-6);
        }
        // Euler goes unstable beyond ω_o T = 2; pole matching never does.
        assert!(spectral_radius_2x2(error_matrix(75.0, t, Discretisation::Euler)) > 1.0);
        assert!(spectral_radius_2x2(error_matrix(75.0, t, Discretisation::Exact)) < 1.0);
    }

    #[test]
    fn spectral_radius_of_known_matrices() {
        assert!((spectral_radius_2x2([[0.0, -1.0], [1.0, 0.0]]) - 1.0).abs() < 1e-15);
        assert!((spectral_radius_2x2([[0.5, 0.0], [0.0, -0.8]]) - 0.8).abs() < 1e-15);
        assert!((spectral_radius_2x2([[0.6, 0.8], [-0.8, 0.6]]) - 1.0).abs() < 1e-15);
    }
}
