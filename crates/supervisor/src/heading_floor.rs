//! The floor that near-wall Brownian motion puts under the course error E_θ of an N-rotation
//! window (docs/physics.md "Metrics use ground truth").
//!
//! Over a window T = N/f the robot advances v·T while Brownian motion moves it sideways by a
//! Gaussian of variance 2·D·T (D = D_t · near-wall factor, per axis). The course angle then
//! scatters by σ_θ = √(2DT)/(vT), and its mean absolute value is
//!
//! ```text
//! floor(T) = √(2/π) · √(2·D·T) / (v·T)
//! ```
//!
//! whatever a controller does (the displacement happens inside the window, faster than the
//! camera can see it). It falls as 1/√T: at the defaults (D = 0.008 µm²/s, v = F(8 Hz)
//! ≈ 19.7 µm/s) ≈ 0.0145 rad for one rotation (0.0141 with the window start interpolated
//! between frames, [`brownian_heading_floor_sampled_rad`]) and ≈ 0.0051 rad for eight.

use std::f64::consts::PI;

/// Mean |E_θ| from Brownian motion alone over a window of `window_s` (s) at speed
/// `speed_um_s` (µm/s) with diffusion coefficient `d_um2_s` (µm²/s, per axis), rad:
/// √(2/π)·√(2DT)/(vT). NaN for a non-positive window or speed.
pub fn brownian_heading_floor_rad(d_um2_s: f64, speed_um_s: f64, window_s: f64) -> f64 {
    if window_s.is_nan() || window_s <= 0.0 || speed_um_s.is_nan() || speed_um_s <= 0.0 {
        return f64::NAN;
    }
    (2.0 / PI).sqrt() * (2.0 * d_um2_s * window_s).sqrt() / (speed_um_s * window_s)
}

/// [`brownian_heading_floor_rad`] for the metrics' own window, whose start is interpolated
/// linearly between camera samples `frame_period_s` apart: a start a fraction `a` of a frame
/// after a sample lowers the lateral variance to 2·D·(T − a(1 − a)·h) (the interpolated point
/// is itself an average of two samples). Windows that are whole frames (a = 0) are unchanged.
pub fn brownian_heading_floor_sampled_rad(
    d_um2_s: f64,
    speed_um_s: f64,
    window_s: f64,
    frame_period_s: f64,
) -> f64 {
    let h = frame_period_s;
    let back = window_s / h;
    let frac = back - back.floor();
    let a = if frac.abs() < 1e-9 || (1.0 - frac).abs() < 1e-9 {
        0.0
    } else {
        1.0 - frac
    };
    let effective = window_s - a * (1.0 - a) * h;
    brownian_heading_floor_rad(d_um2_s, speed_um_s, effective) * effective / window_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_by_hand_and_its_scaling() {
        // D = 0.008, v = 20, T = 1: √(2/π)·√0.016/20.
        let f = brownian_heading_floor_rad(0.008, 20.0, 1.0);
        assert!((f - (2.0 / PI).sqrt() * 0.016f64.sqrt() / 20.0).abs() < 1e-15);
        // 1/√T: eight rotations are √8 lower than one.
        let one = brownian_heading_floor_rad(0.008, 20.0, 0.125);
        assert!((one / f - 8f64.sqrt()).abs() < 1e-12);
        assert!(brownian_heading_floor_rad(0.008, 0.0, 1.0).is_nan());
        // Whole-frame windows are not changed by the interpolation; 0.125 s at 30 fps starts a
        // quarter frame after a sample: variance × (T − 0.1875·h)/T.
        let h = 1.0 / 30.0;
        assert_eq!(brownian_heading_floor_sampled_rad(0.008, 20.0, 1.0, h), f);
        let s = brownian_heading_floor_sampled_rad(0.008, 20.0, 0.125, h);
        let want = one * ((0.125 - 0.1875 * h) / 0.125f64).sqrt();
        assert!((s - want).abs() < 1e-15, "{s} {want}");
    }
}
