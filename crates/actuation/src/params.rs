//! `[actuation]` parameters of a scenario, with the defaults of docs/physics.md.

use crate::COIL_COUNT;
use crate::error::ActuationError;
use serde::{Deserialize, Serialize};

/// Parameters of the eight-coil actuation system (scenario section `[actuation]`).
///
/// `Default` gives the reference conditions of docs/physics.md ("Electromagnetic actuation").
/// Unknown keys are an error when deserialising; missing keys take their default.
/// Call [`ActuationParams::validate`] (done by every constructor of this crate) before use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActuationParams {
    /// Amplitude of the rotating field (eq. 23), mT. Default 10 \[assume\].
    pub field_mt: f64,
    /// Field per ampere of each coil at the workspace centre, mT/A. Default 1.5 \[assume\].
    pub mt_per_a: f64,
    /// Current limit of every coil's supply, A (set-points are clipped to ±this). Default 5.
    pub max_current_a: f64,
    /// Time constant τ = L/R of each coil's first-order current lag, ms. Default 10.
    /// 0 means the current follows its set-point instantly (the slew limit still applies).
    pub coil_tau_ms: f64,
    /// Maximum rate of change of a coil current, A/ms. Default 0.5 \[assume\]: a supply with
    /// 10 V of voltage headroom above the I·R drop on a coil of L = 20 mH (τ = L/R = 10 ms with
    /// R = 2 Ω) slews at V/L = 500 A/s. It never binds on the nominal rotating field
    /// (5 A at 10 Hz needs at most 2π·10·5 A/s = 0.31 A/ms) but limits large reversals.
    pub slew_a_per_ms: f64,
    /// Core saturation on (the erf form I_eff = a·erf(b·I), a = 2·I_max, a·b = √π/2, as in
    /// ETH's mag_manip) or off (I_eff = I). Default on.
    pub saturation: bool,
    /// Width of the play-operator hysteresis on each coil's effective current, as a fraction
    /// of `max_current_a` (the full width of the loop along the current axis). Default 0.03.
    pub hysteresis_frac: f64,
    /// Coils that are out of order, numbered 1–8 as in Table I (see [`crate::layout`]).
    /// They carry no current in the twin and are dropped from the allocation. Default none.
    pub failed_coils: Vec<usize>,
    /// Distance from the workspace centre to the pole faces of the in-plane coils 1–4, mm
    /// (Table I: R = a/2 = 73.5).
    pub in_plane_face_mm: f64,
    /// Horizontal distance from the workspace centre to the pole faces of the tilted coils
    /// 5–8, mm (Table I: b = 52.5).
    pub tilted_face_radius_mm: f64,
    /// Downward tilt of the axes of coils 5–8, deg (45).
    pub tilt_deg: f64,
    /// Distance δ from a pole face back to the coil's equivalent point dipole, mm (20) \[assume\].
    pub dipole_setback_mm: f64,
    /// 1σ of the seeded per-coil gain error of the twin's *true* coils (relative, 0.03 = 3 %;
    /// docs/physics.md "Calibration is imperfect") \[assume\]. The controller's model stays
    /// nominal; see [`crate::calibration`]. At most [`MAX_TRUE_GAIN_ERROR`].
    pub true_gain_error: f64,
    /// 1σ of the seeded per-coil position error of the twin's true coils, per axis, mm
    /// (default 0.5) \[assume\]. At most [`MAX_TRUE_POSITION_ERROR_MM`].
    pub true_position_error_mm: f64,
}

/// Largest accepted `true_gain_error` (1σ): with draws truncated at 3σ the true gain stays
/// ≥ 0.1 of nominal.
pub const MAX_TRUE_GAIN_ERROR: f64 = 0.3;

/// Largest accepted `true_position_error_mm` (1σ), mm: a 3σ displacement stays far from the
/// workspace (the dipoles are ≥ 93 mm from the centre).
pub const MAX_TRUE_POSITION_ERROR_MM: f64 = 10.0;

impl Default for ActuationParams {
    fn default() -> Self {
        ActuationParams {
            field_mt: helinav_core::robot::DEFAULT_FIELD_MT,
            mt_per_a: 1.5,
            max_current_a: 5.0,
            coil_tau_ms: 10.0,
            slew_a_per_ms: 0.5,
            saturation: true,
            hysteresis_frac: 0.03,
            failed_coils: Vec::new(),
            in_plane_face_mm: 73.5,
            tilted_face_radius_mm: 52.5,
            tilt_deg: 45.0,
            dipole_setback_mm: 20.0,
            true_gain_error: 0.03,
            true_position_error_mm: 0.5,
        }
    }
}

fn positive(key: &'static str, v: f64) -> Result<(), ActuationError> {
    if !v.is_finite() {
        return Err(ActuationError::InvalidParam {
            key,
            reason: format!("{v} is not a finite number"),
        });
    }
    if v <= 0.0 {
        return Err(ActuationError::InvalidParam {
            key,
            reason: format!("{v} must be > 0"),
        });
    }
    Ok(())
}

fn non_negative(key: &'static str, v: f64) -> Result<(), ActuationError> {
    if !v.is_finite() || v < 0.0 {
        return Err(ActuationError::InvalidParam {
            key,
            reason: format!("{v} must be a finite number ≥ 0"),
        });
    }
    Ok(())
}

fn bounded(key: &'static str, v: f64, max: f64) -> Result<(), ActuationError> {
    non_negative(key, v)?;
    if v > max {
        return Err(ActuationError::InvalidParam {
            key,
            reason: format!("{v} must be at most {max}"),
        });
    }
    Ok(())
}

impl ActuationParams {
    /// Checks every value; the error names the offending key.
    pub fn validate(&self) -> Result<(), ActuationError> {
        positive("field_mt", self.field_mt)?;
        positive("mt_per_a", self.mt_per_a)?;
        positive("max_current_a", self.max_current_a)?;
        non_negative("coil_tau_ms", self.coil_tau_ms)?;
        positive("slew_a_per_ms", self.slew_a_per_ms)?;
        non_negative("hysteresis_frac", self.hysteresis_frac)?;
        if self.hysteresis_frac >= 1.0 {
            return Err(ActuationError::InvalidParam {
                key: "hysteresis_frac",
                reason: format!("{} must be < 1", self.hysteresis_frac),
            });
        }
        positive("in_plane_face_mm", self.in_plane_face_mm)?;
        positive("tilted_face_radius_mm", self.tilted_face_radius_mm)?;
        positive("dipole_setback_mm", self.dipole_setback_mm)?;
        if !self.tilt_deg.is_finite() || self.tilt_deg <= 0.0 || self.tilt_deg >= 90.0 {
            return Err(ActuationError::InvalidParam {
                key: "tilt_deg",
                reason: format!("{} must be in (0, 90)", self.tilt_deg),
            });
        }
        bounded("true_gain_error", self.true_gain_error, MAX_TRUE_GAIN_ERROR)?;
        bounded(
            "true_position_error_mm",
            self.true_position_error_mm,
            MAX_TRUE_POSITION_ERROR_MM,
        )?;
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
