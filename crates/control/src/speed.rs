//! From a desired velocity to a field command (eq. 21 in velocity space, then eq. 1 inverted).
//!
//! SPEC.md §3.5: v_d = v·[cos ψ, sin ψ] − D̂; θ_C = atan2(v_d); the rotation frequency follows
//! from |v_d| through the inverse of F(f, α) ([`helinav_core::robot::frequency_for_speed_hz`]),
//! never above the step-out frequency.

use crate::follower::Command;
use helinav_core::robot::{
    ParamError, RobotParams, forward_speed_um_s, frequency_for_speed_hz, step_out_hz, top_speed,
};

/// The robot model the controller inverts: speed ↔ frequency at one field amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedMap {
    robot: RobotParams,
    field_mt: f64,
    max_hz: f64,
    top_speed_um_s: f64,
}

impl SpeedMap {
    /// The map for `robot` in a rotating field of `field_mt` (mT), with an optional extra cap
    /// `max_frequency_hz` below the step-out frequency. Errors name the key.
    pub fn new(
        robot: &RobotParams,
        field_mt: f64,
        max_frequency_hz: Option<f64>,
    ) -> Result<Self, ParamError> {
        robot.validate()?;
        helinav_core::robot::check_positive("actuation.field_mt", field_mt)?;
        let f_so = step_out_hz(robot, field_mt);
        let (f_top, _) = top_speed(robot, field_mt);
        let mut max_hz = f_top.min(f_so);
        if let Some(m) = max_frequency_hz {
            helinav_core::robot::check_positive("controller.max_frequency_hz", m)?;
            max_hz = max_hz.min(m);
        }
        let top = forward_speed_um_s(robot, max_hz, field_mt);
        Ok(SpeedMap {
            robot: *robot,
            field_mt,
            max_hz,
            top_speed_um_s: top,
        })
    }

    /// The highest frequency ever commanded, Hz (≤ the step-out frequency).
    pub fn max_frequency_hz(&self) -> f64 {
        self.max_hz
    }

    /// The in-plane speed at [`SpeedMap::max_frequency_hz`], µm/s.
    pub fn top_speed_um_s(&self) -> f64 {
        self.top_speed_um_s
    }

    /// The field amplitude assumed, mT.
    pub fn field_mt(&self) -> f64 {
        self.field_mt
    }

    /// In-plane speed g = F(f, α)·cos α at frequency `f_hz` (eq. 1), µm/s.
    pub fn speed_um_s(&self, f_hz: f64) -> f64 {
        forward_speed_um_s(&self.robot, f_hz, self.field_mt)
    }

    /// The lowest frequency giving `speed_um_s`, capped at [`SpeedMap::max_frequency_hz`]
    /// (so never above step-out), Hz; and whether the cap bit (the speed was not reachable).
    pub fn frequency_hz(&self, speed_um_s: f64) -> (f64, bool) {
        if speed_um_s.is_nan() || speed_um_s <= 0.0 {
            return (0.0, false);
        }
        if speed_um_s >= self.top_speed_um_s {
            return (self.max_hz, speed_um_s > self.top_speed_um_s * (1.0 + 1e-9));
        }
        let f = frequency_for_speed_hz(&self.robot, speed_um_s, self.field_mt);
        (f.min(self.max_hz), false)
    }

    /// The command for desired velocity `v_um_s` (µm/s, world frame): θ_C = atan2(v), f from |v|
    /// through the inverse of F, speed the one that f really gives. A zero velocity stops
    /// (f = 0) and keeps `fallback_heading_rad`. Returns the command and whether the speed
    /// saturated.
    pub fn command(&self, v_um_s: [f64; 2], fallback_heading_rad: f64) -> (Command, bool) {
        let mag = v_um_s[0].hypot(v_um_s[1]);
        if mag.is_nan() || mag <= 1e-12 || !mag.is_finite() {
            return (Command::stop(fallback_heading_rad), false);
        }
        let heading = v_um_s[1].atan2(v_um_s[0]);
        let (f, sat) = self.frequency_hz(mag);
        (
            Command {
                heading_rad: heading,
                speed_um_s: self.speed_um_s(f),
                frequency_hz: f,
            },
            sat,
        )
    }
}

/// The compensated velocity of eq. 21 in velocity space: v·[cos ψ, sin ψ] − D̂, µm/s.
pub fn compensate(speed_um_s: f64, psi_rad: f64, d_hat_um_s: [f64; 2]) -> [f64; 2] {
    [
        speed_um_s * psi_rad.cos() - d_hat_um_s[0],
        speed_um_s * psi_rad.sin() - d_hat_um_s[1],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compensation_cancels_the_disturbance() {
        // Desired course +x at 20 µm/s against a 3 µm/s push in +y: command points right of +x
        // so that command + disturbance = the desired velocity.
        let d = [0.0, 3.0];
        let v = compensate(20.0, 0.0, d);
        assert_eq!(v, [20.0, -3.0]);
        let map = SpeedMap::new(&RobotParams::default(), 10.0, None).unwrap();
        let (c, sat) = map.command(v, 0.0);
        assert!(!sat);
        assert!((c.heading_rad - (-3.0f64).atan2(20.0)).abs() < 1e-12);
        assert!((c.speed_um_s - 409f64.sqrt()).abs() < 1e-6);
        let net = [
            c.speed_um_s * c.heading_rad.cos() + d[0],
            c.speed_um_s * c.heading_rad.sin() + d[1],
        ];
        assert!((net[0] - 20.0).abs() < 1e-6 && net[1].abs() < 1e-6);
    }

    #[test]
    fn saturates_below_step_out() {
        let p = RobotParams::default();
        let map = SpeedMap::new(&p, 10.0, None).unwrap();
        let (c, sat) = map.command([1000.0, 0.0], 0.0);
        assert!(sat);
        assert!(c.frequency_hz <= step_out_hz(&p, 10.0));
        // A weaker field lowers step-out (f_so ∝ B²): 5 mT → 2.5 Hz.
        let map = SpeedMap::new(&p, 5.0, None).unwrap();
        assert!((map.max_frequency_hz() - 2.5).abs() < 1e-9);
        let (c, _) = map.command([0.0, 20.0], 0.0);
        assert!(c.frequency_hz <= 2.5 + 1e-12);
        // A zero velocity stops.
        let (c, _) = map.command([0.0, 0.0], 0.7);
        assert_eq!(c, Command::stop(0.7));
        // Bad field strength names the key.
        assert_eq!(
            SpeedMap::new(&p, f64::NAN, None).unwrap_err().key,
            "actuation.field_mt"
        );
    }
}
