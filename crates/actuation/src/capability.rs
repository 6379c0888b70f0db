//! What the coils can make: the largest rotating field (eq. 23) within the current limit.
//!
//! The allocation is linear in the field (assumption 6 of the crate docs), so the peak coil
//! current of a rotating field of amplitude B is B times that of 1 mT, and the largest
//! amplitude the limit allows at one heading is `max_current_a / peak(1 mT)`. The coils' lag is
//! pre-compensated as [`crate::field_program::rotating_field_program`] does, which multiplies
//! every current by √(1 + (2πfτ)²): a faster field needs more current for the same amplitude.
//! A heading the robot may take anywhere is the worst case, so the answer is the minimum over
//! headings, sampled every degree (the peak is a smooth function of the heading, and a 1°
//! sampling of it is within 0.1 % of its minimum for the Table I layout; the tests check it
//! against a finer scan).

use crate::error::ActuationError;
use crate::field_program::rotating_field_program;
use crate::system::CoilSystem;
use nalgebra::Vector3;

/// Headings sampled by [`max_rotating_field_mt`] over one turn.
pub const HEADING_SAMPLES: usize = 360;

/// The largest amplitude, mT, of a field rotating at `frequency_hz` (Hz) about any in-plane
/// heading at `pitch_rad` (rad, eq. 23), that the enabled coils of `sys` make at `p_m`
/// (m, actuation frame) without any coil exceeding `max_current_a`, with the coils' current
/// lag `lag_tau_s` (s) pre-compensated.
///
/// Errors: those of the allocation ([`ActuationError::RankDeficient`] when the enabled coils
/// cannot make a 3-D field at `p_m`, non-finite inputs).
pub fn max_rotating_field_mt(
    sys: &CoilSystem,
    p_m: &Vector3<f64>,
    pitch_rad: f64,
    frequency_hz: f64,
    lag_tau_s: f64,
) -> Result<f64, ActuationError> {
    max_rotating_field_sampled(
        sys,
        p_m,
        pitch_rad,
        frequency_hz,
        lag_tau_s,
        HEADING_SAMPLES,
    )
}

/// [`max_rotating_field_mt`] with `headings` samples over one turn (≥ 1).
pub fn max_rotating_field_sampled(
    sys: &CoilSystem,
    p_m: &Vector3<f64>,
    pitch_rad: f64,
    frequency_hz: f64,
    lag_tau_s: f64,
    headings: usize,
) -> Result<f64, ActuationError> {
    let headings = headings.max(1);
    let mut worst_peak_per_mt = 0.0_f64;
    for i in 0..headings {
        let heading = std::f64::consts::TAU * i as f64 / headings as f64;
        // 1 mT is far below any limit, so the program is unscaled and its peak is per mT.
        let cmd = rotating_field_program(
            sys,
            p_m,
            heading,
            pitch_rad,
            1.0,
            frequency_hz,
            0.0,
            0.0,
            lag_tau_s,
        )?;
        let peak = cmd.program.peak_a().iter().fold(0.0_f64, |m, &p| m.max(p)) / cmd.scale;
        worst_peak_per_mt = worst_peak_per_mt.max(peak);
    }
    if !(worst_peak_per_mt.is_finite() && worst_peak_per_mt > 0.0) {
        return Err(ActuationError::NonFinite {
            what: "peak current of a rotating field",
        });
    }
    Ok(sys.max_current_a() / worst_peak_per_mt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ActuationParams;

    fn sys(p: ActuationParams) -> CoilSystem {
        CoilSystem::new(&p).unwrap()
    }

    #[test]
    fn at_the_answer_no_heading_saturates_and_just_above_one_does() {
        let s = sys(ActuationParams::default());
        let (pitch, f, tau) = (0.0, 8.0, 0.010);
        let b = max_rotating_field_mt(&s, &Vector3::zeros(), pitch, f, tau).unwrap();
        let fine = 3600;
        let mut saturated_above = false;
        for i in 0..fine {
            let h = std::f64::consts::TAU * i as f64 / fine as f64;
            let at = rotating_field_program(&s, &Vector3::zeros(), h, pitch, b, f, 0.0, 0.0, tau)
                .unwrap();
            // Within the 1° sampling's resolution of the true minimum.
            assert!(at.scale > 0.999, "heading {h}: scale {}", at.scale);
            let above =
                rotating_field_program(&s, &Vector3::zeros(), h, pitch, b * 1.01, f, 0.0, 0.0, tau)
                    .unwrap();
            saturated_above |= above.saturated;
        }
        assert!(
            saturated_above,
            "1 % above the answer some heading must saturate"
        );
    }

    #[test]
    fn the_lag_costs_exactly_the_first_order_gain() {
        // √(1 + (2πfτ)²) more current for the same field: the answer divides by it.
        let s = sys(ActuationParams::default());
        let b0 = max_rotating_field_mt(&s, &Vector3::zeros(), 0.0, 0.0, 0.010).unwrap();
        for f in [2.0, 8.0, 20.0] {
            let wt: f64 = std::f64::consts::TAU * f * 0.010;
            let b = max_rotating_field_mt(&s, &Vector3::zeros(), 0.0, f, 0.010).unwrap();
            assert!(
                (b * (1.0 + wt * wt).sqrt() / b0 - 1.0).abs() < 1e-9,
                "{f} Hz: {b} vs {b0}"
            );
        }
    }

    #[test]
    fn scales_with_the_current_limit_and_the_coil_constant() {
        let base = ActuationParams::default();
        let b =
            max_rotating_field_mt(&sys(base.clone()), &Vector3::zeros(), 0.0, 8.0, 0.01).unwrap();
        let doubled = ActuationParams {
            max_current_a: 2.0 * base.max_current_a,
            ..base.clone()
        };
        let b2 = max_rotating_field_mt(&sys(doubled), &Vector3::zeros(), 0.0, 8.0, 0.01).unwrap();
        assert!((b2 / b - 2.0).abs() < 1e-9);
        let stronger = ActuationParams {
            mt_per_a: 3.0,
            ..base
        };
        let b3 = max_rotating_field_mt(&sys(stronger), &Vector3::zeros(), 0.0, 8.0, 0.01).unwrap();
        assert!((b3 / b - 2.0).abs() < 1e-9);
    }

    #[test]
    fn losing_coils_never_adds_capability() {
        let base = ActuationParams::default();
        let b =
            max_rotating_field_mt(&sys(base.clone()), &Vector3::zeros(), 0.0, 8.0, 0.01).unwrap();
        for c in 1..=8 {
            let p = ActuationParams {
                failed_coils: vec![c],
                ..base.clone()
            };
            let bf = max_rotating_field_mt(&sys(p), &Vector3::zeros(), 0.0, 8.0, 0.01).unwrap();
            assert!(bf <= b * (1.0 + 1e-12), "without coil {c}: {bf} > {b}");
        }
    }
}
