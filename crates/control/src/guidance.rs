//! The guidance-law boundary: what a law sees each frame ([`Geometry`]) and what it returns (a
//! desired course, as a deviation from the path direction γ).
//!
//! Working in deviations from γ (not absolute headings) keeps blends and filters free of
//! wrap-around errors (docs/design.md §3.5).

use crate::pid::{Pid, PidGains};
use helinav_core::Vec2;

/// The path-following geometry of one frame. Lengths µm, angles rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Robot position used for control, µm.
    pub position_um: Vec2,
    /// Signed cross-track error d = E_d (eq. 2), positive left of the path, µm.
    pub cross_track_um: f64,
    /// Signed yaw error E_θ (eq. 3): course minus γ, positive left, rad.
    pub heading_error_rad: f64,
    /// Path direction γ at the projection, rad.
    pub gamma_rad: f64,
    /// Look-ahead distance L (eq. 17), µm.
    pub lookahead_um: f64,
    /// The look-ahead point, L along the path beyond the projection, µm.
    pub lookahead_point_um: Vec2,
    /// b: distance from the projection D_K to the look-ahead point (eq. 18), µm (= L on a
    /// straight path, the chord on a curved one).
    pub chord_um: f64,
    /// Nominal speed v, µm/s.
    pub speed_um_s: f64,
}

/// A guidance law: a desired course relative to the path direction.
pub trait GuidanceLaw: Send + std::fmt::Debug {
    /// Back to rest (integrators and filters cleared).
    fn reset(&mut self);
    /// The desired course's deviation from γ, ψ − γ, rad, for this frame; `dt_s` is the time
    /// since the previous frame.
    fn deviation_rad(&mut self, g: &Geometry, dt_s: f64) -> f64;
}

/// The look-ahead error e_la = E_d + L·sin E_θ of eq. 19, µm: the cross-track error predicted
/// one look-ahead distance ahead along the current course.
pub fn lookahead_error_um(g: &Geometry) -> f64 {
    g.cross_track_um + g.lookahead_um * g.heading_error_rad.sin()
}

/// PID on e_la (eq. 19): ψ − γ = −(K_p e_la + K_i ∫e_la + K_d ė_la), clamped to the
/// deviation limit (steering right when the robot is, or heads, left of the path).
#[derive(Debug, Clone)]
pub struct PidLaw {
    pid: Pid,
}

impl PidLaw {
    /// A PID law with `gains` (K_p rad/µm, K_i rad/(µm·s), K_d rad·s/µm; limits in rad).
    pub fn new(gains: PidGains) -> Self {
        PidLaw {
            pid: Pid::new(gains),
        }
    }

    /// The underlying PID (for inspection).
    pub fn pid(&self) -> &Pid {
        &self.pid
    }
}

impl GuidanceLaw for PidLaw {
    fn reset(&mut self) {
        self.pid.reset();
    }

    fn deviation_rad(&mut self, g: &Geometry, dt_s: f64) -> f64 {
        -self.pid.step(lookahead_error_um(g), dt_s)
    }
}

#[cfg(test)]
pub(crate) fn straight_geometry(d: f64, e_theta: f64, l: f64) -> Geometry {
    Geometry {
        position_um: [0.0, d],
        cross_track_um: d,
        heading_error_rad: e_theta,
        gamma_rad: 0.0,
        lookahead_um: l,
        lookahead_point_um: [l, 0.0],
        chord_um: l,
        speed_um_s: 20.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pid_law_steers_toward_the_path() {
        let gains = PidGains {
            kp: 0.02,
            ki: 0.0,
            kd: 0.0,
            derivative_tau_s: 0.0,
            integral_limit: 0.0,
            output_limit: 1.0,
            integral_band: f64::INFINITY,
        };
        let mut law = PidLaw::new(gains);
        // Left of the path, heading along it: e_la = 10 → deviation −0.2 (turn right).
        let dev = law.deviation_rad(&straight_geometry(10.0, 0.0, 40.0), 0.1);
        assert!((dev + 0.2).abs() < 1e-12);
        // On the path but heading 30° left: e_la = 40·sin 30° = 20 → −0.4.
        law.reset();
        let dev = law.deviation_rad(
            &straight_geometry(0.0, std::f64::consts::FRAC_PI_6, 40.0),
            0.1,
        );
        assert!((dev + 0.4).abs() < 1e-12);
        // Right of the path: steer left.
        law.reset();
        assert!(law.deviation_rad(&straight_geometry(-5.0, 0.0, 40.0), 0.1) > 0.0);
    }
}
