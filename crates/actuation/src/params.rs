//! `[actuation]` parameters of a scenario, with the defaults of docs/physics.md.

use crate::COIL_COUNT;
use crate::error::ActuationError;

/// Largest accepted `true_gain_error` (1σ): with draws truncated at 3σ the true gain stays
/// ≥ 0.1 of nominal.
pub const MAX_TRUE_GAIN_ERROR: f64 = 0.3;

/// Largest accepted `true_position_error_mm` (1σ), mm: a 3σ displacement stays far from the
/// workspace (the dipoles are ≥ 93 mm from the centre).
pub const MAX_TRUE_POSITION_ERROR_MM: f64 = 10.0;

helinav_core::param_table! {
    /// Parameters of the eight-coil actuation system (scenario section `[actuation]`).
    ///
    /// `Default` gives the reference conditions of docs/physics.md ("Electromagnetic actuation").
    /// Unknown keys are an error when deserialising; missing keys take their default.
    /// Call [`ActuationParams::validate`] (done by every constructor of this crate) before use.
    #[derive(Debug, Clone, PartialEq)]
    pub struct ActuationParams in "actuation" {
        /// Amplitude of the rotating field (eq. 23) \[assume\].
        pub field_mt: f64 = helinav_core::robot::DEFAULT_FIELD_MT, "mT", range(x > 0.0);
        /// Field per ampere of each coil at the workspace centre \[assume\].
        pub mt_per_a: f64 = 1.5, "mT/A", range(x > 0.0);
        /// Current limit of every coil's supply (set-points are clipped to ±this).
        pub max_current_a: f64 = 5.0, "A", range(x > 0.0);
        /// Time constant τ = L/R of each coil's first-order current lag. Zero means the current
        /// follows its set-point instantly (the slew limit still applies).
        pub coil_tau_ms: f64 = 10.0, "ms", range(x >= 0.0);
        /// Maximum rate of change of a coil current. The default \[assume\] is that of a
        /// supply with 10 V of voltage headroom above the I·R drop on a coil of L = 20 mH
        /// (τ = L/R = 10 ms with R = 2 Ω): V/L = 500 A/s. It never binds on the nominal
        /// rotating field (5 A at 10 Hz needs at most 2π·10·5 A/s = 0.31 A/ms) but limits
        /// large reversals.
        pub slew_a_per_ms: f64 = 0.5, "A/ms", range(x > 0.0);
        /// Core saturation on (the erf form I_eff = a·erf(b·I), a = 2·I_max, a·b = √π/2, as in
        /// ETH's mag_manip) or off (I_eff = I).
        pub saturation: bool = true, "";
        /// Width of the play-operator hysteresis on each coil's effective current, as a
        /// fraction of `max_current_a` (the full width of the loop along the current axis).
        pub hysteresis_frac: f64 = 0.03, "fraction", range(0.0 <= x < 1.0);
        /// Coils that are out of order, numbered 1–8 as in Table I (see [`crate::layout`]).
        /// They carry no current in the twin and are dropped from the allocation.
        pub failed_coils: Vec<usize> = Vec::new(), "";
        /// Distance from the workspace centre to the pole faces of the in-plane coils 1–4
        /// (Table I: R = a/2 = 73.5 mm).
        pub in_plane_face_mm: f64 = 73.5, "mm", range(x > 0.0);
        /// Horizontal distance from the workspace centre to the pole faces of the tilted coils
        /// 5–8 (Table I: b = 52.5 mm).
        pub tilted_face_radius_mm: f64 = 52.5, "mm", range(x > 0.0);
        /// Downward tilt of the axes of coils 5–8.
        pub tilt_deg: f64 = 45.0, "deg", range(0.0 < x < 90.0);
        /// Distance δ from a pole face back to the coil's equivalent point dipole \[assume\].
        pub dipole_setback_mm: f64 = 20.0, "mm", range(x > 0.0);
        /// The twin's true coils: 1σ of each coil's seeded gain error (relative, 0.03 = 3 %;
        /// docs/physics.md "Calibration is imperfect") \[assume\]. The controller's model
        /// stays nominal; see [`crate::calibration`]. At most [`MAX_TRUE_GAIN_ERROR`].
        pub true_gain_error: f64 = 0.03, "", range(0.0 <= x <= MAX_TRUE_GAIN_ERROR);
        /// The twin's true coils: 1σ of each coil's seeded position error, per axis
        /// \[assume\]. At most [`MAX_TRUE_POSITION_ERROR_MM`].
        pub true_position_error_mm: f64 = 0.5, "mm", range(0.0 <= x <= MAX_TRUE_POSITION_ERROR_MM);
    }
}

impl ActuationParams {
    /// Checks every value; the error names the offending key: each key's declared range, then
    /// the list of failed coils.
    pub fn validate(&self) -> Result<(), ActuationError> {
        self.check_ranges()
            .map_err(|e| ActuationError::InvalidParam {
                key: e.key_in(Self::SECTION),
                reason: e.message,
            })?;
        let mut seen = [false; COIL_COUNT];
        for &c in &self.failed_coils {
            if !(1..=COIL_COUNT).contains(&c) {
                return Err(ActuationError::InvalidParam {
                    key: "failed_coils",
                    reason: format!("coil {c} does not exist (coils are numbered 1–{COIL_COUNT})"),
                });
            }
            if seen[c - 1] {
                return Err(ActuationError::InvalidParam {
                    key: "failed_coils",
                    reason: format!("coil {c} is listed twice"),
                });
            }
            seen[c - 1] = true;
        }
        Ok(())
    }

    /// `true` for each coil (index 0–7 = coil 1–8) that is not in `failed_coils`.
    /// Numbers outside 1–8 are ignored here ([`Self::validate`] rejects them).
    pub fn enabled_mask(&self) -> [bool; COIL_COUNT] {
        let mut m = [true; COIL_COUNT];
        for &c in &self.failed_coils {
            if (1..=COIL_COUNT).contains(&c) {
                m[c - 1] = false;
            }
        }
        m
    }
}
