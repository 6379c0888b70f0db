//! The helical robot's propulsion model (paper eq. 1, docs/physics.md "Robot and propulsion").
//!
//! Pure functions over plain data, shared by the digital twin (which integrates the model) and
//! the controller (which inverts it). Nothing here is random or stateful.
//!
//! The model, for a field of magnitude |B| (mT) rotating at f (Hz) about the body's axis:
//!
//! ```text
//! f_so   = f_so_ref · (|B| / B_ref)^n                       step-out frequency
//! Ω(f)   = f                        for |f| ≤ f_so          mean body rotation rate
//!        = f − sign(f)·sqrt(f² − f_so²)   for |f| > f_so    (overdamped step-out law)
//! ψ(f)   = min(ψ_max, ψ_2·(2 Hz/|f|) + ψ_2·(|f|/f_so)^4)    wobble angle
//! F(f,α) = κ · Ω(f) · cos ψ(f)                               speed along the body axis
//! g      = F(f,α) · cos α                                    in-plane speed (eq. 1)
//! ```
//!
//! The step-out law is the mean rate of the lag equation dφ/dt = ω − ω_so·sin φ (φ the lag of
//! the magnetisation behind the field, ω = 2πf, ω_so = 2πf_so): below step-out the lag locks at
//! sin φ = ω/ω_so and the body turns with the field; above it φ slips, its mean rate is
//! sqrt(ω² − ω_so²), and the body turns on average at ω − sqrt(ω² − ω_so²).
//!
//! The wobble angle ψ: in the wobbling regime at low frequency the helix axis precesses about
//! the rotation axis with ψ ∝ 1/f (Man & Lauga, Phys. Fluids 2013); near step-out the growing
//! phase lag lets the body tilt again. The 1/f term is calibrated by `wobble_deg_at_2hz`
//! (ψ_2); the step-out term is ψ_2·(f/f_so)^4 (an assumption, docs/physics.md \[assume\]: it adds
//! ψ_2 at step-out and is negligible below ½·f_so); the sum is capped at `wobble_max_deg`.
//! With the defaults F rises monotonically from 0 to its maximum at f_so (≈ 23.8 µm/s at
//! 10 mT), and at the nominal 8 Hz F ≈ 19.7 µm/s.

use crate::params::ParamError;
use std::f64::consts::PI;

/// Field magnitude the defaults assume, mT: the `[actuation] field_mt` default (docs/physics.md
/// defaults; docs/physics.md), at which the default robot steps out at 10 Hz.
pub const DEFAULT_FIELD_MT: f64 = 10.0;

/// Largest accepted `robot.max_yaw_rate_rad_s`, rad/s. Bounded so that the planner's limits
/// (a = v·ω_max) stay ones its verifier can sample (docs/design.md §6); a helical microrobot
/// turns at a few rad/s.
pub const MAX_YAW_RATE_RAD_S: f64 = 1000.0;

crate::param_table! {
    /// The robot's geometry and propulsion parameters (scenario section `[robot]`,
    /// docs/physics.md).
    ///
    /// Every key is optional in a scenario file; missing keys take the docs/physics.md defaults.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct RobotParams in "robot" {
        /// Body length (paper: 75 µm).
        pub length_um: f64 = 75.0, "µm", range(x > 0.0);
        /// Body width (paper: 31 µm).
        pub width_um: f64 = 31.0, "µm", range(x > 0.0);
        /// Advance per body revolution κ \[assume\].
        pub advance_per_rev_um: f64 = 2.5, "µm", range(x > 0.0);
        /// Step-out frequency f_so_ref at the reference field `step_out_field_mt`.
        pub step_out_hz: f64 = 10.0, "Hz", range(x > 0.0);
        /// Reference field B_ref for `step_out_hz`.
        pub step_out_field_mt: f64 = 10.0, "mT", range(x > 0.0);
        /// Exponent n of f_so ∝ |B|^n (2: nanoparticle composite, torque ∝ B²).
        pub step_out_exponent: f64 = 2.0, "", range(0.0 <= x <= 10.0);
        /// Wobble angle ψ_2 at 2 Hz.
        pub wobble_deg_at_2hz: f64 = 15.0, "deg", range(0.0 <= x <= 89.0);
        /// Cap on the wobble angle ψ_max.
        pub wobble_max_deg: f64 = 30.0, "deg", range(0.0 <= x <= 89.0);
        /// Pitch angle α of the propulsion axis out of the dish plane.
        pub pitch_deg: f64 = 0.0, "deg", range(-89.0 <= x <= 89.0);
        /// Time constant of the body axis turning toward the field's rotation axis.
        pub heading_tau_s: f64 = 0.1, "s", range(0.0 <= x <= 1e6);
        /// Maximum yaw rate of the body axis ω_max; sets R_min (eq. 17).
        pub max_yaw_rate_rad_s: f64 = 1.0, "rad/s", range(0.0 < x <= MAX_YAW_RATE_RAD_S);
    }
}

impl RobotParams {
    /// Checks every value, naming the first bad key (`robot.KEY`): each key's declared range,
    /// then the bounds between keys.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        if self.width_um > self.length_um {
            return Err(ParamError::new(
                "robot.width_um",
                format!(
                    "must not exceed robot.length_um ({}), got {}",
                    self.length_um, self.width_um
                ),
            ));
        }
        // Without slip a helix advances at most one pitch per turn, and its pitch is at most
        // its length (a body of at least one turn).
        if self.advance_per_rev_um > self.length_um {
            return Err(ParamError::new(
                "robot.advance_per_rev_um",
                format!(
                    "must not exceed robot.length_um ({}): a helix advances at most one pitch \
                     per turn, got {}",
                    self.length_um, self.advance_per_rev_um
                ),
            ));
        }
        Ok(())
    }

    /// Pitch angle α, rad.
    pub fn pitch_rad(&self) -> f64 {
        self.pitch_deg.to_radians()
    }
}

/// Mean body rotation rate Ω(f) under a field rotating at `f_hz`, for step-out frequency
/// `step_out_hz` (docs/physics.md step-out law), Hz.
///
/// Odd in f (a reversed field turns the body backwards). A non-positive step-out frequency
/// (no field) gives Ω = 0.
pub fn rotation_rate_hz(f_hz: f64, step_out_hz: f64) -> f64 {
    let fa = f_hz.abs();
    let fso = step_out_hz.max(0.0);
    if fa <= fso {
        f_hz
    } else {
        // f − sqrt(f² − f_so²), written as f_so² / (f + sqrt(f² − f_so²)) to avoid cancellation.
        let mag = fso * fso / (fa + (fa * fa - fso * fso).sqrt());
        mag.copysign(f_hz)
    }
}

/// Step-out frequency f_so = f_so_ref·(|B|/B_ref)^n at field magnitude `field_mt`, Hz.
/// A non-positive or non-finite field gives 0.
pub fn step_out_hz(p: &RobotParams, field_mt: f64) -> f64 {
    if !(field_mt.is_finite() && field_mt > 0.0) {
        return 0.0;
    }
    let x = field_mt / p.step_out_field_mt;
    // Integer exponents (the physical cases 1 and 2) without a pow call.
    let xn = if p.step_out_exponent == 2.0 {
        x * x
    } else if p.step_out_exponent == 1.0 {
        x
    } else {
        x.powf(p.step_out_exponent)
    };
    p.step_out_hz * xn
}

/// Wobble angle ψ(f) for step-out frequency `step_out_hz`, rad (see the module docs).
///
/// ψ = min(ψ_max, ψ_2·(2 Hz/|f|) + ψ_2·(|f|/f_so)^4); ψ_max at f = 0 or f_so ≤ 0.
pub fn wobble_angle_for_step_out_rad(p: &RobotParams, f_hz: f64, step_out_hz: f64) -> f64 {
    let psi_max = p.wobble_max_deg.to_radians();
    let psi2 = p.wobble_deg_at_2hz.to_radians();
    let fa = f_hz.abs();
    if fa <= 0.0 || step_out_hz <= 0.0 {
        return psi_max;
    }
    let low = psi2 * (2.0 / fa);
    let x = fa / step_out_hz;
    let high = psi2 * x * x * x * x;
    (low + high).min(psi_max)
}

/// Wobble angle ψ(f) at the reference field (`robot.step_out_field_mt`), rad.
pub fn wobble_angle_rad(p: &RobotParams, f_hz: f64) -> f64 {
    wobble_angle_for_step_out_rad(p, f_hz, p.step_out_hz)
}

/// Speed along the body axis F(f, α) = κ·Ω(f)·cos ψ(f) (eq. 1), µm/s, at field magnitude
/// `field_mt`. Signed like f.
pub fn axial_speed_um_s(p: &RobotParams, f_hz: f64, field_mt: f64) -> f64 {
    axial_speed_for_step_out_um_s(p, f_hz, step_out_hz(p, field_mt))
}

/// [`axial_speed_um_s`] for a known step-out frequency `step_out_hz` (Hz), µm/s.
pub fn axial_speed_for_step_out_um_s(p: &RobotParams, f_hz: f64, step_out_hz: f64) -> f64 {
    let omega = rotation_rate_hz(f_hz, step_out_hz);
    p.advance_per_rev_um * omega * wobble_angle_for_step_out_rad(p, f_hz, step_out_hz).cos()
}

/// In-plane forward speed g = F(f, α)·cos α (eq. 1), µm/s, for a field of `field_mt` rotating
/// at `f_hz`. Signed like f.
pub fn forward_speed_um_s(p: &RobotParams, f_hz: f64, field_mt: f64) -> f64 {
    axial_speed_um_s(p, f_hz, field_mt) * p.pitch_rad().cos()
}

/// Number of grid intervals used to bracket roots and the maximum of F on [0, f_so].
const SCAN: usize = 256;

/// The lowest frequency in [0, f_so] at which the forward speed is largest, and that speed:
/// `(f_hz, speed_um_s)`. With the defaults this is (f_so, F(f_so)).
pub fn top_speed(p: &RobotParams, field_mt: f64) -> (f64, f64) {
    let fso = step_out_hz(p, field_mt);
    if fso <= 0.0 {
        return (0.0, 0.0);
    }
    let g = |f: f64| forward_speed_um_s(p, f, field_mt);
    let mut best = (0.0, 0.0);
    let mut best_i = 0;
    for i in 1..=SCAN {
        let f = fso * i as f64 / SCAN as f64;
        let v = g(f);
        if v > best.1 {
            best = (f, v);
            best_i = i;
        }
    }
    if best_i == SCAN {
        return best;
    }
    // Golden-section refinement around the grid maximum.
    let (mut a, mut b) = (
        fso * (best_i.saturating_sub(1)) as f64 / SCAN as f64,
        fso * (best_i + 1) as f64 / SCAN as f64,
    );
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if g(c) >= g(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let f = 0.5 * (a + b);
    let v = g(f);
    if v > best.1 { (f, v) } else { best }
}

/// Inverse of [`forward_speed_um_s`]: the lowest rotation frequency f ∈ [0, f_so] whose
/// in-plane speed is `speed_um_s` in a field of `field_mt`, Hz.
///
/// Never above step-out: a speed beyond the top speed saturates at the frequency of the top
/// speed ([`top_speed`]). A speed ≤ 0, a NaN speed, or no field gives 0 Hz (stop).
pub fn frequency_for_speed_hz(p: &RobotParams, speed_um_s: f64, field_mt: f64) -> f64 {
    if speed_um_s.is_nan() || speed_um_s <= 0.0 {
        return 0.0;
    }
    let fso = step_out_hz(p, field_mt);
    if fso <= 0.0 {
        return 0.0;
    }
    let g = |f: f64| forward_speed_um_s(p, f, field_mt) - speed_um_s;
    let mut lo = 0.0;
    for i in 1..=SCAN {
        let f = fso * i as f64 / SCAN as f64;
        if g(f) >= 0.0 {
            // Root in [lo, f]: g(lo) < 0 ≤ g(f). Bisect to machine precision.
            let mut a = lo;
            let mut b = f;
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                if g(m) >= 0.0 {
                    b = m;
                } else {
                    a = m;
                }
            }
            return b;
        }
        lo = f;
    }
    top_speed(p, field_mt).0
}

/// Minimum turning radius R_min = v / ω_max (eq. 17), µm, at speed `speed_um_s`.
pub fn min_turn_radius_um(p: &RobotParams, speed_um_s: f64) -> f64 {
    speed_um_s.abs() / p.max_yaw_rate_rad_s
}

/// Body rotation period at field rotation rate `f_hz`, s (∞ at 0 Hz). Helper for metrics that
/// average over one field rotation.
pub fn rotation_period_s(f_hz: f64) -> f64 {
    if f_hz == 0.0 {
        f64::INFINITY
    } else {
        1.0 / f_hz.abs()
    }
}

/// Angular frequency ω = 2πf, rad/s.
pub fn angular_hz(f_hz: f64) -> f64 {
    2.0 * PI * f_hz
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_physics_md() {
        let p = RobotParams::default();
        p.validate().unwrap();
        assert_eq!(p.length_um, 75.0);
        assert_eq!(p.width_um, 31.0);
        // Nominal 8 Hz at 10 mT: κ·8·cos ψ(8) with ψ(8) = 15°·(2/8 + 0.8^4).
        let psi = 15f64.to_radians() * (0.25 + 0.8f64.powi(4));
        let v = forward_speed_um_s(&p, 8.0, 10.0);
        assert!((v - 20.0 * psi.cos()).abs() < 1e-12, "{v}");
    }

    #[test]
    fn step_out_law_closed_form() {
        assert_eq!(rotation_rate_hz(5.0, 10.0), 5.0);
        assert_eq!(rotation_rate_hz(10.0, 10.0), 10.0);
        let f: f64 = 20.0;
        let expect = f - (f * f - 100.0).sqrt();
        assert!((rotation_rate_hz(f, 10.0) - expect).abs() < 1e-12);
        assert!((rotation_rate_hz(-f, 10.0) + expect).abs() < 1e-12);
        assert_eq!(rotation_rate_hz(3.0, 0.0), 0.0);
    }

    #[test]
    fn step_out_scales_with_field() {
        let p = RobotParams::default();
        assert!((step_out_hz(&p, 10.0) - 10.0).abs() < 1e-12);
        assert!((step_out_hz(&p, 5.0) - 2.5).abs() < 1e-12);
        let hard = RobotParams {
            step_out_exponent: 1.0,
            ..p
        };
        assert!((step_out_hz(&hard, 5.0) - 5.0).abs() < 1e-12);
        let odd = RobotParams {
            step_out_exponent: 1.5,
            ..p
        };
        assert!((step_out_hz(&odd, 40.0) - 80.0).abs() < 1e-9);
        assert_eq!(step_out_hz(&p, 0.0), 0.0);
        assert_eq!(step_out_hz(&p, f64::NAN), 0.0);
    }

    #[test]
    fn inverse_round_trips_and_saturates() {
        let p = RobotParams::default();
        let (f_top, v_top) = top_speed(&p, 10.0);
        assert!((f_top - 10.0).abs() < 1e-9, "{f_top}");
        for &v in &[0.5, 5.0, 10.0, 19.0, 20.0, 23.0] {
            let f = frequency_for_speed_hz(&p, v, 10.0);
            assert!(f <= 10.0);
            assert!(
                (forward_speed_um_s(&p, f, 10.0) - v).abs() < 1e-9,
                "{v} {f}"
            );
        }
        assert!((frequency_for_speed_hz(&p, 1e3, 10.0) - f_top).abs() < 1e-9);
        assert!(v_top > 23.0 && v_top < 25.0);
        assert_eq!(frequency_for_speed_hz(&p, -1.0, 10.0), 0.0);
        assert_eq!(frequency_for_speed_hz(&p, f64::NAN, 10.0), 0.0);
        assert_eq!(frequency_for_speed_hz(&p, 5.0, 0.0), 0.0);
    }

    #[test]
    fn inverse_picks_lowest_root_of_a_non_monotone_curve() {
        // A wobble cap reached early near step-out makes F peak below f_so.
        let p = RobotParams {
            wobble_deg_at_2hz: 60.0,
            wobble_max_deg: 80.0,
            ..RobotParams::default()
        };
        let (f_top, v_top) = top_speed(&p, 10.0);
        assert!(f_top < 10.0);
        let v = 0.9 * v_top;
        let f = frequency_for_speed_hz(&p, v, 10.0);
        assert!(f < f_top);
        assert!((forward_speed_um_s(&p, f, 10.0) - v).abs() < 1e-9);
        // Every lower frequency is slower.
        for i in 0..100 {
            let g = f * i as f64 / 100.0;
            assert!(forward_speed_um_s(&p, g, 10.0) < v);
        }
    }

    #[test]
    fn pitch_and_turn_radius() {
        let p = RobotParams {
            pitch_deg: 60.0,
            ..RobotParams::default()
        };
        let a = axial_speed_um_s(&p, 5.0, 10.0);
        assert!((forward_speed_um_s(&p, 5.0, 10.0) - 0.5 * a).abs() < 1e-12);
        assert!((min_turn_radius_um(&p, 20.0) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn validation_names_the_key() {
        let p = RobotParams {
            heading_tau_s: f64::NAN,
            ..RobotParams::default()
        };
        assert_eq!(p.validate().unwrap_err().key, "robot.heading_tau_s");
        let p = RobotParams {
            length_um: -1.0,
            ..RobotParams::default()
        };
        assert_eq!(p.validate().unwrap_err().key, "robot.length_um");
    }

    #[test]
    fn toml_keys_and_unknown_keys() {
        let p: RobotParams = toml::from_str("length_um = 80.0\nmax_yaw_rate_rad_s = 0.5").unwrap();
        assert_eq!(p.length_um, 80.0);
        assert_eq!(p.width_um, 31.0);
        assert!(toml::from_str::<RobotParams>("lenght_um = 80.0").is_err());
    }
}
