//! From a desired velocity to a field command (eq. 21 in velocity space, then eq. 1 inverted).
//!
//! docs/design.md §3.5: v_d = v·[cos ψ, sin ψ] − D̂; θ_C = atan2(v_d); the rotation frequency follows
//! from |v_d| through the inverse of F(f, α) ([`helinav_core::robot::frequency_for_speed_hz`]),
//! never above the step-out frequency.

use crate::follower::Command;
use helinav_core::params::ParamError;
use helinav_core::robot::{
    RobotParams, forward_speed_um_s, rotation_rate_hz, step_out_hz, top_speed,
    wobble_angle_for_step_out_rad,
};

/// Grid intervals of the inverse table on [0, max frequency].
const GRID: usize = 2048;

/// The robot model the controller inverts: speed ↔ frequency at one field amplitude.
///
/// The inverse of F is precomputed as a table of the running maximum of F on a grid of
/// [`GRID`] intervals over [0, f_max] (f_max ≤ step-out); a query finds the first grid interval
/// whose running maximum reaches the speed (binary search) and bisects F inside it to machine
/// precision. This is the lowest frequency giving the speed, like
/// [`helinav_core::robot::frequency_for_speed_hz`] (to which the tests compare it), at a cost of
/// ≈ 60 evaluations of F instead of a full scan per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedMap {
    robot: RobotParams,
    field_mt: f64,
    step_out_hz: f64,
    max_hz: f64,
    top_hz: f64,
    top_speed_um_s: f64,
    running_max_um_s: Vec<f64>,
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
        helinav_core::params::check_positive("actuation.field_mt", field_mt)?;
        let f_so = step_out_hz(robot, field_mt);
        let (f_top, _) = top_speed(robot, field_mt);
        let mut max_hz = f_top.min(f_so);
        if let Some(m) = max_frequency_hz {
            helinav_core::params::check_positive("controller.max_frequency_hz", m)?;
            max_hz = max_hz.min(m);
        }
        if max_hz.is_nan() || max_hz <= 0.0 {
            return Err(ParamError::new(
                "actuation.field_mt",
                format!("gives no step-out frequency ({f_so} Hz) for this robot"),
            ));
        }
        let mut running = Vec::with_capacity(GRID + 1);
        let mut best = (0.0, f64::NEG_INFINITY);
        for i in 0..=GRID {
            let f = max_hz * i as f64 / GRID as f64;
            let v = forward_speed_um_s(robot, f, field_mt);
            if v > best.1 {
                best = (f, v);
            }
            running.push(best.1);
        }
        Ok(SpeedMap {
            robot: *robot,
            field_mt,
            step_out_hz: f_so,
            max_hz,
            top_hz: best.0,
            top_speed_um_s: best.1,
            running_max_um_s: running,
        })
    }

    /// The highest frequency ever commanded, Hz (≤ the step-out frequency).
    pub fn max_frequency_hz(&self) -> f64 {
        self.max_hz
    }

    /// The robot's step-out frequency at [`SpeedMap::field_mt`], Hz.
    pub fn step_out_hz(&self) -> f64 {
        self.step_out_hz
    }

    /// The highest in-plane speed at or below [`SpeedMap::max_frequency_hz`], µm/s.
    pub fn top_speed_um_s(&self) -> f64 {
        self.top_speed_um_s
    }

    /// The field amplitude assumed, mT.
    pub fn field_mt(&self) -> f64 {
        self.field_mt
    }

    /// In-plane speed g = F(f, α)·cos α at frequency `f_hz` (eq. 1), µm/s: the same formula as
    /// [`helinav_core::robot::forward_speed_um_s`] with the step-out frequency computed once.
    pub fn speed_um_s(&self, f_hz: f64) -> f64 {
        let r = &self.robot;
        r.advance_per_rev_um
            * rotation_rate_hz(f_hz, self.step_out_hz)
            * wobble_angle_for_step_out_rad(r, f_hz, self.step_out_hz).cos()
            * r.pitch_rad().cos()
    }

    /// The lowest frequency giving `speed_um_s`, never above [`SpeedMap::max_frequency_hz`]
    /// (so never above step-out), Hz; and whether the speed was beyond reach (then the
    /// frequency of the top speed). Speeds ≤ 0 or NaN give 0 Hz.
    pub fn frequency_hz(&self, speed_um_s: f64) -> (f64, bool) {
        if speed_um_s.is_nan() || speed_um_s <= 0.0 {
            return (0.0, false);
        }
        if speed_um_s >= self.top_speed_um_s {
            return (self.top_hz, speed_um_s > self.top_speed_um_s * (1.0 + 1e-9));
        }
        // First grid index whose running maximum reaches the speed (index 0 has F(0) = 0).
        let i = self
            .running_max_um_s
            .partition_point(|&m| m < speed_um_s)
            .clamp(1, GRID);
        let step = self.max_hz / GRID as f64;
        let (mut a, mut b) = ((i - 1) as f64 * step, i as f64 * step);
        for _ in 0..64 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if self.speed_um_s(m) >= speed_um_s {
                b = m;
            } else {
                a = m;
            }
        }
        (b.min(self.max_hz), false)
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
    fn cached_speed_equals_the_model() {
        let robot = RobotParams {
            pitch_deg: 20.0,
            ..Default::default()
        };
        let map = SpeedMap::new(&robot, 7.0, None).unwrap();
        for i in 0..100 {
            let f = 0.1 * i as f64;
            assert_eq!(map.speed_um_s(f), forward_speed_um_s(&robot, f, 7.0));
        }
    }

    #[test]
    fn table_inverse_equals_the_model_inverse() {
        for robot in [
            RobotParams::default(),
            RobotParams {
                wobble_deg_at_2hz: 60.0,
                wobble_max_deg: 80.0,
                ..Default::default()
            },
        ] {
            let map = SpeedMap::new(&robot, 10.0, None).unwrap();
            for i in 1..200 {
                let v = map.top_speed_um_s() * i as f64 / 200.0;
                let (f, sat) = map.frequency_hz(v);
                assert!(!sat);
                let g = helinav_core::robot::frequency_for_speed_hz(&robot, v, 10.0);
                assert!((f - g).abs() < 1e-9, "{v}: {f} vs {g}");
                assert!((map.speed_um_s(f) - v).abs() < 1e-9);
            }
        }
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
