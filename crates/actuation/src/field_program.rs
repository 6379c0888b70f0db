//! The field program (docs/design.md §1, §3.6): a heading/frequency command → the rotating
//! field of eq. 23 → coil currents, as a program a waveform generator plays until the next
//! camera frame. The loop makes it, the digital twin plays it, and a lab's DAQ would take the
//! same data.
//!
//! Between two camera frames the field must keep rotating (8 Hz against 30 fps: 96° per
//! frame), so one constant current vector per frame cannot drive the robot. Over one frame the
//! propulsion axis A, the amplitude and the frequency are constant, and with B_ini ⟂ A,
//! eq. 23 reduces to B(φ) = |B|·(cos φ·B_ini + sin φ·A × B_ini). Allocation is linear, so the
//! currents are I(t) = I_c·cos φ(t) + I_s·sin φ(t), φ(t) = φ₀ + 2πf·(t − t₀), with
//! I_c = P(p)·|B|·B_ini and I_s = P(p)·|B|·(A × B_ini), P(p) the allocation matrix
//! ([`crate::allocation::allocation_matrix`]) at the robot's estimated position. That pair of
//! current vectors plus (t₀, φ₀, f) is a [`FieldProgram`].
//!
//! Coil lag: a coil with current time constant τ passes a sinusoid at ω = 2πf with gain
//! 1/sqrt(1 + (ωτ)²) and phase lag atan(ωτ) (at 8 Hz and τ = 10 ms: 0.89 and 27°, which would
//! drop a 10 mT field to 8.9 mT and its step-out frequency below 8 Hz). A driver that knows its
//! coils pre-compensates: amplitude × sqrt(1 + (ωτ)²) and phase lead atan(ωτ), i.e.
//! I_c' = k·(I_c·cos δ + I_s·sin δ), I_s' = k·(I_s·cos δ − I_c·sin δ), k = sqrt(1 + (ωτ)²),
//! δ = atan(ωτ). `lag_tau_s` = 0 disables it. Core saturation and hysteresis are not
//! compensated (≈ 1 % at 2.2 A with the defaults).
//!
//! Saturation: the peak current of coil k over a revolution is sqrt(I_c,k² + I_s,k²); when
//! any exceeds the limit, both vectors are scaled once by the same factor (the field keeps its
//! direction, its amplitude drops), and the frame counts as saturated (docs/design.md §3.6).

use crate::COIL_COUNT;
use crate::allocation::allocation_matrix;
use crate::error::ActuationError;
use crate::rotating::{initial_field_direction, propulsion_axis};
use crate::system::CoilSystem;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Coil currents over one frame: I(t) = I_c·cos φ(t) + I_s·sin φ(t), φ(t) = φ₀ + 2πf·(t − t₀).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldProgram {
    /// Start of the program t₀, s (plant clock).
    pub t0_s: f64,
    /// Field phase φ₀ at `t0_s`, rad.
    pub phase0_rad: f64,
    /// Rotation frequency f, Hz (0: a static field, I(t) = I_c).
    pub frequency_hz: f64,
    /// Cosine currents I_c, A.
    pub cos_a: [f64; COIL_COUNT],
    /// Sine currents I_s, A.
    pub sin_a: [f64; COIL_COUNT],
    /// Constant currents I_0 added to the sinusoid, A (0 but where the coils must cancel the
    /// field of a coil stuck at a current, [`crate::fixed_coils`]).
    pub offset_a: [f64; COIL_COUNT],
}

impl FieldProgram {
    /// All coils off from `t0_s` (s).
    pub fn off(t0_s: f64) -> Self {
        FieldProgram {
            t0_s,
            phase0_rad: 0.0,
            frequency_hz: 0.0,
            cos_a: [0.0; COIL_COUNT],
            sin_a: [0.0; COIL_COUNT],
            offset_a: [0.0; COIL_COUNT],
        }
    }

    /// Field phase φ(t) at `t_s` (s), rad.
    pub fn phase_at(&self, t_s: f64) -> f64 {
        self.phase0_rad + TAU * self.frequency_hz * (t_s - self.t0_s)
    }

    /// Currents I(t) = I_0 + I_c·cos φ(t) + I_s·sin φ(t) at `t_s` (s), A.
    pub fn currents_at(&self, t_s: f64) -> [f64; COIL_COUNT] {
        let (s, c) = self.phase_at(t_s).sin_cos();
        std::array::from_fn(|k| self.offset_a[k] + self.cos_a[k] * c + self.sin_a[k] * s)
    }

    /// Peak current of each coil over a revolution, |I_0,k| + sqrt(I_c,k² + I_s,k²), A.
    pub fn peak_a(&self) -> [f64; COIL_COUNT] {
        std::array::from_fn(|k| self.offset_a[k].abs() + self.cos_a[k].hypot(self.sin_a[k]))
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.cos_a
            .iter()
            .chain(&self.sin_a)
            .chain(&self.offset_a)
            .all(|v| v.is_finite())
            && self.t0_s.is_finite()
            && self.frequency_hz.is_finite()
            && self.phase0_rad.is_finite()
    }
}

/// What [`rotating_field_program`] made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldCommand {
    /// The program.
    pub program: FieldProgram,
    /// Uniform scale applied to the field (1: unsaturated).
    pub scale: f64,
    /// True when the scale is below 1.
    pub saturated: bool,
}

/// The program for a field of `amplitude_mt` (mT) rotating at `frequency_hz` (Hz) about the
/// axis at `heading_rad`, `pitch_rad` (eq. 23), starting at `t0_s` (s) with phase `phase0_rad`
/// (rad), allocated at the position `p_m` (m, actuation frame) over the enabled coils, with the
/// coils' current lag `lag_tau_s` (s) pre-compensated and both current vectors scaled once,
/// uniformly, to the current limit (see the module docs).
///
/// Errors: a non-finite position or field; [`ActuationError::RankDeficient`] when the enabled
/// coils cannot make a 3-D field at `p_m`.
#[allow(clippy::too_many_arguments)]
pub fn rotating_field_program(
    sys: &CoilSystem,
    p_m: &Vector3<f64>,
    heading_rad: f64,
    pitch_rad: f64,
    amplitude_mt: f64,
    frequency_hz: f64,
    t0_s: f64,
    phase0_rad: f64,
    lag_tau_s: f64,
) -> Result<FieldCommand, ActuationError> {
    let a = propulsion_axis(heading_rad, pitch_rad);
    let b_ini = initial_field_direction(heading_rad, pitch_rad) * amplitude_mt;
    let b_quarter = a.cross(&b_ini);
    if !(b_ini.iter().chain(b_quarter.iter())).all(|v| v.is_finite()) {
        return Err(ActuationError::NonFinite {
            what: "desired field",
        });
    }
    // One pseudo-inverse P(p) serves both fields (the allocation is linear in B); the pair is
    // allocated unscaled and scaled together below.
    let pm = allocation_matrix(sys, p_m, &sys.enabled())?;
    let (vc, vs) = (pm * b_ini, pm * b_quarter);
    let ic0: [f64; COIL_COUNT] = std::array::from_fn(|k| vc[k]);
    let is0: [f64; COIL_COUNT] = std::array::from_fn(|k| vs[k]);
    let wt = TAU * frequency_hz.abs() * lag_tau_s.max(0.0);
    let (k, (sd, cd)) = ((1.0 + wt * wt).sqrt(), wt.atan().sin_cos());
    let sd = sd * frequency_hz.signum();
    let ic: [f64; COIL_COUNT] = std::array::from_fn(|j| k * (ic0[j] * cd + is0[j] * sd));
    let is: [f64; COIL_COUNT] = std::array::from_fn(|j| k * (is0[j] * cd - ic0[j] * sd));
    let limit = sys.max_current_a();
    let peak = (0..COIL_COUNT)
        .map(|k| ic[k].hypot(is[k]))
        .fold(0.0, f64::max);
    let scale = if peak > limit { limit / peak } else { 1.0 };
    Ok(FieldCommand {
        program: FieldProgram {
            t0_s,
            phase0_rad,
            frequency_hz,
            cos_a: ic.map(|i| i * scale),
            sin_a: is.map(|i| i * scale),
            offset_a: [0.0; COIL_COUNT],
        },
        scale,
        saturated: scale < 1.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ActuationParams;
    use crate::rotating::rotating_field;

    #[test]
    fn program_reproduces_eq_23_at_every_phase() {
        let params = ActuationParams::default();
        let sys = CoilSystem::new(&params).unwrap();
        let p = Vector3::new(2e-4, -3e-4, 0.0);
        let (h, f) = (0.7, 8.0);
        let cmd = rotating_field_program(&sys, &p, h, 0.0, 10.0, f, 1.0, 0.3, 0.0).unwrap();
        assert!(!cmd.saturated);
        for k in 0..20 {
            let t = 1.0 + k as f64 * 0.01;
            let b = sys.field(&p, &cmd.program.currents_at(t));
            let want = rotating_field(h, 0.0, 0.3 + TAU * f * (t - 1.0), 10.0);
            assert!((b - want).norm() < 1e-9, "{b} vs {want}");
        }
    }

    #[test]
    fn pitched_program_makes_eq_23_through_the_actuation_matrix() {
        let sys = CoilSystem::new(&ActuationParams::default()).unwrap();
        let p = Vector3::new(3e-4, -2e-4, 0.0);
        let cmd = rotating_field_program(&sys, &p, 0.7, 0.1, 10.0, 8.0, 0.0, 0.4, 0.0).unwrap();
        assert_eq!(cmd.scale, 1.0);
        let m = sys.actuation_matrix(&p);
        for k in 0..10 {
            let t = k as f64 * 0.013;
            let i = cmd.program.currents_at(t);
            let b = m * nalgebra::SVector::<f64, COIL_COUNT>::from_column_slice(&i);
            let want = rotating_field(0.7, 0.1, 0.4 + TAU * 8.0 * t, 10.0);
            assert!((b - want).norm() < 1e-9, "{t}: {b} vs {want}");
        }
        // A field beyond the limit is scaled uniformly: peak = 5 A exactly.
        let cmd = rotating_field_program(&sys, &p, 0.7, 0.1, 40.0, 8.0, 0.0, 0.4, 0.0).unwrap();
        assert!(cmd.scale < 1.0);
        let peak = cmd.program.peak_a().into_iter().fold(0.0, f64::max);
        assert!((peak - 5.0).abs() < 1e-12);
    }

    #[test]
    fn program_is_the_sinusoid() {
        let mut w = FieldProgram::off(1.0);
        w.cos_a[0] = 2.0;
        w.sin_a[0] = -1.0;
        w.frequency_hz = 5.0;
        w.phase0_rad = 0.3;
        let t: f64 = 1.0123;
        let ph = 0.3 + TAU * 5.0 * (t - 1.0);
        assert!((w.phase_at(t) - ph).abs() < 1e-12);
        let i = w.currents_at(t);
        assert!((i[0] - (2.0 * ph.cos() - ph.sin())).abs() < 1e-12);
        assert_eq!(i[1], 0.0);
        assert!((w.peak_a()[0] - 5f64.sqrt()).abs() < 1e-12);
        assert!(w.is_finite());
        w.sin_a[3] = f64::NAN;
        assert!(!w.is_finite());
    }

    #[test]
    fn lag_precompensation_through_a_first_order_coil() {
        // Drive a first-order lag τ with the pre-compensated program and integrate it: after
        // the transient the coil current equals the uncompensated program (gain 1, no lag).
        let params = ActuationParams::default();
        let sys = CoilSystem::new(&params).unwrap();
        let p = Vector3::zeros();
        let (tau, f) = (0.01, 8.0);
        let plain = rotating_field_program(&sys, &p, 0.4, 0.0, 10.0, f, 0.0, 0.0, 0.0).unwrap();
        let comp = rotating_field_program(&sys, &p, 0.4, 0.0, 10.0, f, 0.0, 0.0, tau).unwrap();
        let h = 1e-5;
        let mut i = comp.program.currents_at(0.0);
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        while t < 0.5 {
            let u = comp.program.currents_at(t);
            for k in 0..COIL_COUNT {
                // Exact zero-order-hold step of di/dt = (u − i)/τ.
                i[k] = u[k] + (i[k] - u[k]) * (-h / tau).exp();
            }
            t += h;
            if t > 0.2 {
                let want = plain.program.currents_at(t);
                for k in 0..COIL_COUNT {
                    worst = worst.max((i[k] - want[k]).abs());
                }
            }
        }
        // Tolerance: the zero-order hold lags by h/2 (ω·h/2·|I| ≈ 1e-3 A).
        assert!(worst < 2e-3, "{worst}");
    }

    #[test]
    fn saturation_scales_both_vectors_to_the_limit() {
        let params = ActuationParams::default();
        let sys = CoilSystem::new(&params).unwrap();
        let p = Vector3::zeros();
        let cmd = rotating_field_program(&sys, &p, 0.0, 0.0, 40.0, 8.0, 0.0, 0.0, 0.0).unwrap();
        assert!(cmd.saturated && cmd.scale < 1.0);
        let peak = cmd.program.peak_a().into_iter().fold(0.0, f64::max);
        assert!((peak - params.max_current_a).abs() < 1e-9);
        // The field keeps eq. 23's direction at the reduced amplitude.
        let b = sys.field(&p, &cmd.program.currents_at(0.0));
        let want = rotating_field(0.0, 0.0, 0.0, 40.0 * cmd.scale);
        assert!((b - want).norm() < 1e-9);
    }

    #[test]
    fn non_finite_field_is_an_error() {
        let sys = CoilSystem::new(&ActuationParams::default()).unwrap();
        let p = Vector3::zeros();
        let r = rotating_field_program(&sys, &p, f64::NAN, 0.0, 10.0, 8.0, 0.0, 0.0, 0.0);
        assert!(matches!(r, Err(ActuationError::NonFinite { .. })), "{r:?}");
    }
}
