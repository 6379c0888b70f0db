//! Pure pursuit with line of sight (PLOS), eqs. 17–18, as docs/design.md §3.5 writes it:
//! ψ_PLOS = γ − atan2(d, b) − K_LOS·d, with γ the path direction at the projection, d the signed
//! cross-track distance and b the distance from the projection to the look-ahead point L = 2·R_min
//! along the path. (The paper writes the same law relative to the current advance direction.)

use crate::guidance::{Geometry, GuidanceLaw};
use helinav_core::wrap_angle;

/// The PLOS deviation ψ − γ = −atan2(d, b) − K_LOS·d (eq. 18), rad, for cross-track `d_um`,
/// look-ahead chord `b_um` (µm) and gain `k_los_per_um` (rad/µm).
pub fn plos_deviation_rad(d_um: f64, b_um: f64, k_los_per_um: f64) -> f64 {
    -d_um.atan2(b_um) - k_los_per_um * d_um
}

/// The PLOS guidance law (eq. 18).
///
/// With `pursuit` the line-of-sight term aims from the robot straight at the look-ahead point,
/// atan2(P_la − p) − γ, instead of −atan2(d, b): identical on a straight path, and on a curve it
/// anticipates the bend (b is then the chord of the arc).
#[derive(Debug, Clone)]
pub struct Plos {
    /// K_LOS, rad/µm.
    pub k_los_per_um: f64,
    /// Aim at the look-ahead point from the robot (see the type docs).
    pub pursuit: bool,
    /// Bound on |ψ − γ|, rad.
    pub max_deviation_rad: f64,
}

impl Plos {
    /// The unclamped deviation for `g`, rad.
    pub fn raw_deviation_rad(&self, g: &Geometry) -> f64 {
        if self.pursuit {
            let (dx, dy) = (
                g.lookahead_point_um[0] - g.position_um[0],
                g.lookahead_point_um[1] - g.position_um[1],
            );
            wrap_angle(dy.atan2(dx) - g.gamma_rad) - self.k_los_per_um * g.cross_track_um
        } else {
            plos_deviation_rad(g.cross_track_um, g.chord_um, self.k_los_per_um)
        }
    }
}

impl GuidanceLaw for Plos {
    fn reset(&mut self) {}

    fn deviation_rad(&mut self, g: &Geometry, _dt_s: f64) -> f64 {
        self.raw_deviation_rad(g)
            .clamp(-self.max_deviation_rad, self.max_deviation_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::straight_geometry;

    #[test]
    fn hand_computed_heading() {
        // d = 40 left, b = 40, K = 0.01: −atan(1) − 0.4 = −π/4 − 0.4.
        let dev = plos_deviation_rad(40.0, 40.0, 0.01);
        assert!((dev + std::f64::consts::FRAC_PI_4 + 0.4).abs() < 1e-15);
        // Right of the path: mirror image.
        assert!(
            (plos_deviation_rad(-40.0, 40.0, 0.01) - std::f64::consts::FRAC_PI_4 - 0.4).abs()
                < 1e-15
        );
        assert_eq!(plos_deviation_rad(0.0, 40.0, 0.3), 0.0);
    }

    #[test]
    fn pursuit_equals_los_on_a_straight_path() {
        for &d in &[-30.0, -3.0, 0.0, 2.0, 25.0] {
            let g = straight_geometry(d, 0.2, 40.0);
            let los = Plos {
                k_los_per_um: 0.02,
                pursuit: false,
                max_deviation_rad: 3.0,
            };
            let pp = Plos {
                pursuit: true,
                ..los.clone()
            };
            assert!((los.raw_deviation_rad(&g) - pp.raw_deviation_rad(&g)).abs() < 1e-12);
        }
    }

    #[test]
    fn known_geometry_on_a_rotated_path() {
        // Path along +y (γ = π/2); robot 10 µm right of it (x = +10); look-ahead 40 µm ahead.
        // Desired heading γ − atan2(−10, 40) + 0.02·10 = π/2 + 0.245 + 0.2.
        let g = Geometry {
            position_um: [10.0, 0.0],
            cross_track_um: -10.0,
            heading_error_rad: 0.0,
            gamma_rad: std::f64::consts::FRAC_PI_2,
            lookahead_um: 40.0,
            lookahead_point_um: [0.0, 40.0],
            chord_um: 40.0,
            speed_um_s: 20.0,
        };
        let mut law = Plos {
            k_los_per_um: 0.02,
            pursuit: false,
            max_deviation_rad: 1.5,
        };
        let psi = g.gamma_rad + law.deviation_rad(&g, 0.03);
        let expect = std::f64::consts::FRAC_PI_2 + (10.0f64 / 40.0).atan() + 0.2;
        assert!((psi - expect).abs() < 1e-12);
        // The pursuit variant: the heading from (10, 0) to (0, 40), plus 0.2.
        law.pursuit = true;
        let psi = g.gamma_rad + law.deviation_rad(&g, 0.03);
        assert!((psi - ((40.0f64).atan2(-10.0) + 0.2)).abs() < 1e-12);
        // Far off the path the deviation is clamped.
        let far = straight_geometry(500.0, 0.0, 40.0);
        assert_eq!(law.deviation_rad(&far, 0.03), -1.5);
    }
}
