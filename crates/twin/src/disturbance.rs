//! Stochastic disturbance processes (D in eq. 1; docs/physics.md "Disturbances"), each a free
//! function or a small state over plain data, all driven by a caller-supplied seeded RNG.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// One draw of a standard normal variate.
pub fn normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    StandardNormal.sample(rng)
}

/// A 2-D Ornstein–Uhlenbeck velocity (drift flow): dv = −v/τ·dt + σ·sqrt(2/τ)·dW per axis,
/// stationary standard deviation σ, correlation time τ (autocorrelation e^{−|Δt|/τ}).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OuProcess {
    /// Current velocity, µm/s.
    pub velocity_um_s: [f64; 2],
    /// Stationary standard deviation per axis, µm/s.
    pub sigma_um_s: f64,
    /// Correlation time, s.
    pub tau_s: f64,
}

impl OuProcess {
    /// A process started from its stationary distribution (so statistics hold from t = 0).
    pub fn stationary<R: Rng + ?Sized>(sigma_um_s: f64, tau_s: f64, rng: &mut R) -> Self {
        OuProcess {
            velocity_um_s: [sigma_um_s * normal(rng), sigma_um_s * normal(rng)],
            sigma_um_s,
            tau_s,
        }
    }

    /// The exact discrete update over `dt_s` (no discretisation error for any step):
    /// v ← v·e^{−dt/τ} + σ·sqrt(1 − e^{−2dt/τ})·N(0, 1).
    pub fn step<R: Rng + ?Sized>(&mut self, dt_s: f64, rng: &mut R) -> [f64; 2] {
        let (a, b) = ou_coefficients(self.sigma_um_s, self.tau_s, dt_s);
        self.step_with(a, b, rng)
    }

    /// The update with precomputed [`ou_coefficients`] `(a, b)` for a fixed step.
    pub fn step_with<R: Rng + ?Sized>(&mut self, a: f64, b: f64, rng: &mut R) -> [f64; 2] {
        for v in &mut self.velocity_um_s {
            *v = *v * a + b * normal(rng);
        }
        self.velocity_um_s
    }
}

/// The exact OU step coefficients `(e^{−dt/τ}, σ·sqrt(1 − e^{−2dt/τ}))`.
pub fn ou_coefficients(sigma_um_s: f64, tau_s: f64, dt_s: f64) -> (f64, f64) {
    let a = (-dt_s / tau_s).exp();
    let b = sigma_um_s * (-(-2.0 * dt_s / tau_s).exp_m1()).max(0.0).sqrt();
    (a, b)
}

/// Standard deviation per axis of the random-walk displacement over `dt_s` from Brownian
/// motion of diffusivity `d_um2_s` (⟨Δx²⟩ = 2·D·dt per axis, so the 2-D mean squared
/// displacement is 4·D·t) plus white velocity noise of 1-s standard deviation
/// `white_um_s` (variance σ_w²·dt per axis), µm. The two are independent Gaussians, so their
/// variances add and one draw serves both.
pub fn random_walk_sigma_um(d_um2_s: f64, white_um_s: f64, dt_s: f64) -> f64 {
    (2.0 * d_um2_s * dt_s + white_um_s * white_um_s * dt_s).sqrt()
}

/// Wall-induced lateral drift (docs/physics.md; Zhang et al. 2009): `ratio`·|v| perpendicular to the
/// direction of travel `travel` (a unit vector), to its right (clockwise normal) for a positive
/// ratio, µm/s. `speed_um_s` is the propulsion speed (its sign is carried by `travel`).
pub fn wall_drift_um_s(ratio: f64, speed_um_s: f64, travel: [f64; 2]) -> [f64; 2] {
    let m = ratio * speed_um_s.abs();
    [m * travel[1], -m * travel[0]]
}

/// Centroid wobble at the body's rotation phase `phase_rad`: amplitude `amplitude_um` along the
/// body's lateral (left) normal `lateral` (unit), µm. The helix's off-axis centroid precesses
/// about the body axis; seen from below only the lateral component shows.
pub fn wobble_offset_um(amplitude_um: f64, phase_rad: f64, lateral: [f64; 2]) -> [f64; 2] {
    let s = amplitude_um * phase_rad.sin();
    [s * lateral[0], s * lateral[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    #[test]
    fn ou_coefficients_limits() {
        let (a, b) = ou_coefficients(2.0, 10.0, 0.0);
        assert_eq!(a, 1.0);
        assert_eq!(b, 0.0);
        let (a, b) = ou_coefficients(2.0, 10.0, 1e6);
        assert!(a < 1e-12 && (b - 2.0).abs() < 1e-12);
        // Stationarity of the update: a²σ² + b² = σ².
        let (a, b) = ou_coefficients(0.5, 10.0, 1e-3);
        assert!((a * a * 0.25 + b * b - 0.25).abs() < 1e-15);
    }

    #[test]
    fn wall_drift_is_to_the_right() {
        let d = wall_drift_um_s(0.1, 20.0, [1.0, 0.0]);
        assert!((d[0]).abs() < 1e-15 && (d[1] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut rng = Pcg64::seed_from_u64(3);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| normal(&mut rng)).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n as f64;
        assert!(m.abs() < 0.01 && (v - 1.0).abs() < 0.01);
    }
}
