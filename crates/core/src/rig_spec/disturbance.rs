//! The twin's `[disturbance]` section (docs/physics.md "Disturbances"): the disturbance D of
//! eq. 1 as plain data. Every key is optional in a scenario file; missing
//! keys take the docs/physics.md defaults, unknown keys are an error; `validate()` names the
//! first bad key.

use crate::params::ParamError;

/// Boltzmann constant times the reference temperature 25 °C (298.15 K), J. Used with the
/// Einstein relation to turn the Brownian diffusivity into a drag mobility.
pub const KT_J: f64 = 1.380_649e-23 * 298.15;

crate::param_table! {
    /// Disturbances D in eq. 1 (docs/physics.md "Disturbances"). Every magnitude is multiplied
    /// by `scale`; each term can be switched off (a boolean, or a zero magnitude).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct DisturbanceParams in "disturbance" {
        /// Overall scale multiplying every magnitude below (0 = no disturbance).
        pub scale: f64 = 1.0, "×", range(0.0 <= x <= 1e3);
        /// Brownian motion on/off.
        pub brownian: bool = true, "";
        /// Free translational diffusivity D_t from Stokes–Einstein. The default is that of
        /// η = 0.89 mPa·s at 25 °C and a hydrodynamic radius ≈ 15 µm.
        pub brownian_d_um2_s: f64 = 0.016, "µm²/s", range(0.0 <= x <= 1e6);
        /// Near-wall reduction of the diffusivity (and, by the Einstein relation, of the drag
        /// mobility): the robot swims on the dish bottom.
        pub near_wall_factor: f64 = 0.5, "×", range(0.0 <= x <= 1.0);
        /// Stationary standard deviation σ of the Ornstein–Uhlenbeck drift flow, per axis. It
        /// models evaporation / thermal convection; 0 switches it off.
        pub drift_sigma_um_s: f64 = 0.5, "µm/s", range(0.0 <= x <= 1e6);
        /// Correlation time τ of the drift flow.
        pub drift_tau_s: f64 = 10.0, "s", range(x > 0.0);
        /// Wall-induced lateral drift as a fraction of the forward speed, perpendicular to the
        /// body axis, to the right of the direction of travel (clockwise normal) for a positive
        /// rotation; a negative value drifts to the left (Zhang et al. 2009).
        pub wall_drift_ratio: f64 = 0.1, "fraction of speed", range(-10.0 <= x <= 10.0);
        /// Amplitude of the centroid wobble at the body's rotation phase, lateral to the body
        /// axis as seen from below.
        pub wobble_um: f64 = 0.5, "µm", range(0.0 <= x <= 1e4);
        /// Field-gradient drift F = ∇(m·B) from the coil model on/off.
        pub gradient_drift: bool = true, "";
        /// Magnetic moment |m| of the robot for the gradient force.
        pub moment_a_m2: f64 = 1.3e-12, "A·m²", range(0.0 <= x <= 1.0);
        /// Gaussian white velocity noise (docs/design.md §3.8) on top of the Brownian motion:
        /// the standard deviation, per axis, of the noise velocity averaged over 1 s; over a
        /// time T the displacement it causes has standard deviation `white_noise_um_s`·sqrt(T·1
        /// s) per axis, i.e. a random walk with diffusivity σ²/2. Default 0 (off):
        /// docs/physics.md gives this term no magnitude, and the white velocity noise it does
        /// fix is the Brownian motion above (Stokes–Einstein; the overdamped Langevin
        /// equation's noise *is* a white velocity). A non-zero value is a stress case, e.g. 0.5
        /// (≈ 2.5 % of 20 µm/s over 1 s, a diffusivity of 0.125 µm²/s, 16× the near-wall
        /// Brownian one), which has no measured source.
        pub white_noise_um_s: f64 = 0.0, "µm/s", range(0.0 <= x <= 1e6);
    }
}

impl DisturbanceParams {
    /// All disturbances off (scale 0).
    pub fn none() -> Self {
        DisturbanceParams {
            scale: 0.0,
            ..DisturbanceParams::default()
        }
    }

    /// Checks every value against its declared range, naming the first bad key
    /// (`disturbance.KEY`).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        Ok(())
    }

    /// Effective diffusivity scale² · D_t · near-wall factor, µm²/s (0 when Brownian is off).
    /// The scale multiplies the displacement magnitude, so the diffusivity goes with scale².
    pub fn brownian_effective_d_um2_s(&self) -> f64 {
        if self.brownian {
            self.scale * self.scale * self.brownian_d_um2_s * self.near_wall_factor
        } else {
            0.0
        }
    }

    /// The magnitudes the twin applies, with `scale` applied once here (docs/physics.md
    /// "Disturbances"): every velocity and length × scale, the Brownian diffusivity × scale².
    pub fn scaled(&self) -> ScaledDisturbances {
        let s = self.scale;
        ScaledDisturbances {
            on: s > 0.0,
            brownian_d_um2_s: self.brownian_effective_d_um2_s(),
            drift_sigma_um_s: s * self.drift_sigma_um_s,
            drift_tau_s: self.drift_tau_s,
            wall_drift_ratio: s * self.wall_drift_ratio,
            wobble_um: s * self.wobble_um,
            gradient_drift: self.gradient_drift && s > 0.0,
            gradient_mobility_um_s_per_pn: self.mobility_um_s_per_pn() * s,
            moment_a_m2: self.moment_a_m2,
            white_noise_um_s: s * self.white_noise_um_s,
        }
    }

    /// Drag mobility of the robot on the dish bottom by the Einstein relation,
    /// μ = D_t·near_wall_factor / kT, in (µm/s) per pN. Turns the gradient force into a drift
    /// velocity (independent of `brownian` and `scale`).
    pub fn mobility_um_s_per_pn(&self) -> f64 {
        // D in m²/s / kT in J = m/(N·s); ×1e6 µm/m ×1e-12 N/pN.
        (self.brownian_d_um2_s * 1e-12 * self.near_wall_factor / KT_J) * 1e-6
    }
}

/// The disturbance magnitudes the twin applies: [`DisturbanceParams`] with its `scale`
/// applied ([`DisturbanceParams::scaled`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledDisturbances {
    /// True when `scale` > 0: the deterministic drifts (wall, OU flow, gradient) are applied.
    pub on: bool,
    /// Effective Brownian diffusivity scale²·D_t·near-wall factor, µm²/s (0 when off).
    pub brownian_d_um2_s: f64,
    /// Stationary standard deviation of the OU drift flow per axis, µm/s.
    pub drift_sigma_um_s: f64,
    /// Correlation time of the drift flow, s (not scaled).
    pub drift_tau_s: f64,
    /// Wall-induced lateral drift as a fraction of the forward speed.
    pub wall_drift_ratio: f64,
    /// Amplitude of the centroid wobble, µm.
    pub wobble_um: f64,
    /// Field-gradient drift applied (on, and `scale` > 0).
    pub gradient_drift: bool,
    /// Drag mobility × scale, (µm/s) per pN: the gradient force's drift velocity per pN.
    pub gradient_mobility_um_s_per_pn: f64,
    /// Magnetic moment |m| for the gradient force, A·m² (not scaled).
    pub moment_a_m2: f64,
    /// White velocity noise per axis over 1 s, µm/s.
    pub white_noise_um_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_physics_md() {
        let d = DisturbanceParams::default();
        d.validate().unwrap();
        assert_eq!(d.drift_sigma_um_s, 0.5);
        assert_eq!(d.drift_tau_s, 10.0);
        assert!((d.brownian_effective_d_um2_s() - 0.008).abs() < 1e-15);
    }

    #[test]
    fn mobility_matches_stokes_drag() {
        // D = kT/(6πηa): with η = 0.89 mPa·s, D = 0.016 µm²/s gives a ≈ 15.3 µm; the free
        // mobility 1/(6πηa) in µm/s per pN must equal D/kT.
        let d = DisturbanceParams {
            near_wall_factor: 1.0,
            ..DisturbanceParams::default()
        };
        let a_m = KT_J / (6.0 * std::f64::consts::PI * 0.89e-3 * 0.016e-12);
        assert!(a_m > 14e-6 && a_m < 16e-6);
        let mu = 1.0 / (6.0 * std::f64::consts::PI * 0.89e-3 * a_m) * 1e6 * 1e-12;
        assert!((d.mobility_um_s_per_pn() - mu).abs() < 1e-12 * mu.max(1.0));
    }

    #[test]
    fn scaled_applies_the_scale_once() {
        let d = DisturbanceParams {
            scale: 2.0,
            white_noise_um_s: 0.25,
            ..DisturbanceParams::default()
        };
        let e = d.scaled();
        assert!(e.on && e.gradient_drift);
        // Velocities and lengths × 2, the diffusivity × 4, time constant and moment unscaled.
        assert_eq!(e.drift_sigma_um_s, 1.0);
        assert_eq!(e.wall_drift_ratio, 0.2);
        assert_eq!(e.wobble_um, 1.0);
        assert_eq!(e.white_noise_um_s, 0.5);
        assert!((e.brownian_d_um2_s - 4.0 * 0.016 * 0.5).abs() < 1e-15);
        assert_eq!(e.drift_tau_s, 10.0);
        assert_eq!(e.moment_a_m2, 1.3e-12);
        assert!((e.gradient_mobility_um_s_per_pn - 2.0 * d.mobility_um_s_per_pn()).abs() < 1e-15);
        // Scale 0: every magnitude 0 and the drifts off.
        let z = DisturbanceParams::none().scaled();
        assert!(!z.on && !z.gradient_drift);
        assert_eq!(
            [
                z.drift_sigma_um_s,
                z.wall_drift_ratio,
                z.wobble_um,
                z.brownian_d_um2_s
            ],
            [0.0; 4]
        );
        assert_eq!(z.gradient_mobility_um_s_per_pn, 0.0);
    }

    #[test]
    fn keys_parse_and_bad_values_are_named() {
        let d: DisturbanceParams = toml::from_str("scale = 2.0\nbrownian = false").unwrap();
        assert!(!d.brownian && d.scale == 2.0);
        let bad = DisturbanceParams {
            drift_tau_s: 0.0,
            ..d
        };
        assert_eq!(bad.validate().unwrap_err().key, "disturbance.drift_tau_s");
    }
}
