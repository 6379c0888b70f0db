//! Coil-current waveforms: what a lab's DAQ or function generator streams to the supplies
//! between two camera frames.
//!
//! `Plant::command` holds one set of currents for a whole camera period (33 ms at 30 fps):
//! fine for a static field, but a field rotating at 8–10 Hz would then jump 90–120° per frame.
//! Because eq. 23 is linear in B and the allocation is linear in B, the currents of a rotating
//! field are exactly a sinusoid per coil:
//!
//! ```text
//! B(φ) = |B|·(cos φ·B_ini + sin φ·(A × B_ini))  ⇒  I(φ) = I₀ + cos φ·I_c + sin φ·I_s,
//! I_c = alloc(|B|·B_ini), I_s = alloc(|B|·A × B_ini), φ(t) = φ₀ + 2πf·(t − t₀)
//! ```
//!
//! which a DAQ plays at its sample rate (here: every physics step, ≤ 1 ms). A
//! [`CoilWaveform`] is that description; [`crate::Twin::command_waveform`] accepts it, and a
//! hardware driver would accept the same data.

use helinav_actuation::allocation::allocation_matrix;
use helinav_actuation::{
    ActuationError, COIL_COUNT, CoilSystem, initial_field_direction, propulsion_axis,
};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Per-coil currents I(t) = offset + cos φ(t)·cos_a + sin φ(t)·sin_a, A, with
/// φ(t) = `phase_rad` + 2π·`frequency_hz`·(t − t_cmd), t_cmd the time of the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoilWaveform {
    /// Constant part, A (e.g. a static bias field's currents).
    pub offset_a: [f64; COIL_COUNT],
    /// Amplitude of the cos φ part, A (the currents of |B|·B_ini).
    pub cos_a: [f64; COIL_COUNT],
    /// Amplitude of the sin φ part, A (the currents of |B|·A × B_ini).
    pub sin_a: [f64; COIL_COUNT],
    /// Rotation frequency f, Hz.
    pub frequency_hz: f64,
    /// Phase φ at the moment of the command, rad (pass the caller's continuous phase so that
    /// consecutive commands join without a jump).
    pub phase_rad: f64,
}

impl CoilWaveform {
    /// Constant currents (what `Plant::command` sets).
    pub fn constant(currents_a: [f64; COIL_COUNT]) -> Self {
        CoilWaveform {
            offset_a: currents_a,
            cos_a: [0.0; COIL_COUNT],
            sin_a: [0.0; COIL_COUNT],
            frequency_hz: 0.0,
            phase_rad: 0.0,
        }
    }

    /// Currents `elapsed_s` after the command, A.
    pub fn currents_at(&self, elapsed_s: f64) -> [f64; COIL_COUNT] {
        let (s, c) = (self.phase_rad + TAU * self.frequency_hz * elapsed_s).sin_cos();
        std::array::from_fn(|k| self.offset_a[k] + c * self.cos_a[k] + s * self.sin_a[k])
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.offset_a
            .iter()
            .chain(&self.cos_a)
            .chain(&self.sin_a)
            .all(|v| v.is_finite())
            && self.frequency_hz.is_finite()
            && self.phase_rad.is_finite()
    }

    /// The largest |I(t)| any coil reaches over a period, A (|offset| + sqrt(c² + s²)).
    pub fn peak_current_a(&self) -> f64 {
        (0..COIL_COUNT)
            .map(|k| self.offset_a[k].abs() + self.cos_a[k].hypot(self.sin_a[k]))
            .fold(0.0, f64::max)
    }
}

/// The currents of the rotating field of eq. 23 as a [`CoilWaveform`], and the uniform scale
/// applied to keep every coil within its limit (1 when unsaturated).
///
/// Heading θ and pitch α give A and B_ini ([`helinav_actuation::rotating`]); the minimum-norm
/// currents of `amplitude_mt`·B_ini and `amplitude_mt`·A × B_ini at `p_m` (m, actuation
/// frame) are the cos and sin amplitudes. With `lag_tau_s` > 0 the first-order current lag of
/// the coils is pre-compensated exactly for this frequency (amplitude × sqrt(1 + (ωτ)²), phase
/// lead atan(ωτ)), as a driver that knows its coils would do; 0 disables it. When the peak
/// current of any coil would exceed the limit, both amplitudes are scaled by the same factor.
/// Core saturation and hysteresis are not compensated (≈ 1 % at 2.2 A with the defaults).
#[allow(clippy::too_many_arguments)]
pub fn rotating_field_waveform(
    system: &CoilSystem,
    p_m: &Vector3<f64>,
    heading_rad: f64,
    pitch_rad: f64,
    frequency_hz: f64,
    amplitude_mt: f64,
    phase_rad: f64,
    lag_tau_s: f64,
) -> Result<(CoilWaveform, f64), ActuationError> {
    let a = propulsion_axis(heading_rad, pitch_rad);
    let b0 = initial_field_direction(heading_rad, pitch_rad) * amplitude_mt;
    let b1 = a.cross(&b0);
    // One pseudo-inverse P(p) serves both fields (the allocation is linear in B).
    let pm = allocation_matrix(system, p_m, &system.enabled())?;
    let vc = pm * b0;
    let vs = pm * b1;
    let ic: [f64; COIL_COUNT] = std::array::from_fn(|k| vc[k]);
    let is: [f64; COIL_COUNT] = std::array::from_fn(|k| vs[k]);
    let (mut cos_a, mut sin_a) = (ic, is);
    if lag_tau_s > 0.0 && frequency_hz != 0.0 {
        let wt = TAU * frequency_hz * lag_tau_s;
        let gain = (1.0 + wt * wt).sqrt();
        let (sd, cd) = wt.atan().sin_cos();
        // cos(φ+δ)·I_c + sin(φ+δ)·I_s = cos φ·(cδ I_c + sδ I_s) + sin φ·(cδ I_s − sδ I_c).
        for k in 0..COIL_COUNT {
            cos_a[k] = gain * (cd * ic[k] + sd * is[k]);
            sin_a[k] = gain * (cd * is[k] - sd * ic[k]);
        }
    }
    let mut w = CoilWaveform {
        offset_a: [0.0; COIL_COUNT],
        cos_a,
        sin_a,
        frequency_hz,
        phase_rad,
    };
    let peak = w.peak_current_a();
    let limit = system.max_current_a();
    let mut scale = 1.0;
    if peak > limit {
        scale = limit / peak;
        for k in 0..COIL_COUNT {
            w.cos_a[k] *= scale;
            w.sin_a[k] *= scale;
        }
    }
    Ok((w, scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotating_waveform_makes_eq_23() {
        use helinav_actuation::{ActuationParams, rotating_field};
        let sys = CoilSystem::new(&ActuationParams::default()).unwrap();
        let p = Vector3::new(3e-4, -2e-4, 0.0);
        let (w, scale) = rotating_field_waveform(&sys, &p, 0.7, 0.1, 8.0, 10.0, 0.4, 0.0).unwrap();
        assert_eq!(scale, 1.0);
        let m = sys.actuation_matrix(&p);
        for k in 0..10 {
            let t = k as f64 * 0.013;
            let i = w.currents_at(t);
            let b = m * nalgebra::SVector::<f64, COIL_COUNT>::from_column_slice(&i);
            let want = rotating_field(0.7, 0.1, 0.4 + TAU * 8.0 * t, 10.0);
            assert!((b - want).norm() < 1e-9, "{t}: {b} vs {want}");
        }
        // A field beyond the limit is scaled uniformly: peak = 5 A exactly.
        let (w, scale) = rotating_field_waveform(&sys, &p, 0.7, 0.1, 8.0, 40.0, 0.4, 0.0).unwrap();
        assert!(scale < 1.0);
        assert!((w.peak_current_a() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn waveform_is_the_sinusoid() {
        let mut w = CoilWaveform::constant([1.0; COIL_COUNT]);
        w.cos_a[0] = 2.0;
        w.sin_a[0] = -1.0;
        w.frequency_hz = 5.0;
        w.phase_rad = 0.3;
        let t: f64 = 0.0123;
        let ph = 0.3 + TAU * 5.0 * t;
        let i = w.currents_at(t);
        assert!((i[0] - (1.0 + 2.0 * ph.cos() - ph.sin())).abs() < 1e-12);
        assert_eq!(i[1], 1.0);
        assert!((w.peak_current_a() - (1.0 + 5f64.sqrt())).abs() < 1e-12);
    }
}
