//! Controller settings as a scenario file writes them (section `[controller]`), their defaults,
//! validation, and the factory [`make_controller`].
//!
//! Every key is optional; the defaults are the values below (and in the controller table of
//! docs/path-following.md). Gains are in the units their names carry: cross-track errors in µm, headings in rad.

use crate::blend::PlosPid;
use crate::eso::Discretisation;
use crate::follower::{EsoInput, Follower, FollowerSettings, HeadingSource, PathFollower};
use crate::guidance::PidLaw;
use crate::ilos::Ilos;
use crate::lowpass::LowPass;
use crate::pid::PidGains;
use crate::plos::Plos;
use crate::speed::SpeedMap;
use helinav_core::params::ParamError;
use helinav_core::robot::{RobotParams, min_turn_radius_um};

helinav_core::named_kinds! {
    /// The controllers by name (scenario `controller.kind`, CLI `--controller`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum ControllerKind for "controller.kind", "controller" {
        /// Pure pursuit with line of sight alone (eq. 18).
        Plos = "plos",
        /// PID on the look-ahead error alone (eq. 19).
        Pid = "pid",
        /// The PLOS-PID blend with low-pass (eq. 20), no observer: the ESO ablation.
        PlosPid = "plos-pid",
        /// The ESO ablation's middle row: `plos-pid-eso` with the observer (eq. 15) running for
        /// its heading source (E_θ from g + D̂) and its prediction through lost frames, but no
        /// compensation (eq. 21 with D̂ = 0). The difference to `plos-pid-eso` is the
        /// compensation alone.
        PlosPidEsoh = "plos-pid-esoh",
        /// The paper's controller: PLOS-PID with the ESO (eq. 15) and compensation (eq. 21).
        #[default]
        PlosPidEso = "plos-pid-eso",
        /// Outside baseline: integral line of sight (Børhaug, Pavlov & Pettersen 2008).
        Ilos = "ilos",
    }
}

impl ControllerKind {
    /// True for the controllers that run the ESO.
    pub fn has_eso(&self) -> bool {
        matches!(
            self,
            ControllerKind::PlosPidEso | ControllerKind::PlosPidEsoh
        )
    }

    /// True for the controllers that compensate the ESO's disturbance estimate (eq. 21).
    pub fn compensates(&self) -> bool {
        matches!(self, ControllerKind::PlosPidEso)
    }
}

helinav_core::param_table! {
    /// The `[controller]` section. Units in the names: `_per_um` = per µm of cross-track error.
    #[derive(Debug, Clone, PartialEq)]
    pub struct ControllerParams in "controller" {
        /// Which controller (`plos-pid-eso` is the paper's).
        pub kind: ControllerKind = ControllerKind::PlosPidEso, "",
            choices(ControllerKind::NAMES);
        /// Nominal rotation frequency; the nominal speed is F at this frequency (eq. 1). The
        /// default is planner.nominal_hz of docs/physics.md: 0.8·f_so → ≈ 20 µm/s.
        pub nominal_hz: f64 = 8.0, "Hz", range(x > 0.0), default_from("planner.nominal_hz");
        /// Look-ahead factor: L = factor·R_min with R_min = v/ω_max (eq. 17: factor 2).
        pub lookahead_factor: f64 = 2.0, "× R_min", range(x > 0.0);
        /// K_LOS of eq. 18.
        pub k_los_per_um: f64 = 0.12, "rad/µm", range(0.0 <= x <= 1e3);
        /// PLOS aims from the robot at the look-ahead point instead of using −atan2(d, b).
        pub plos_pursuit: bool = false, "";
        /// K_p of eq. 19.
        pub kp_rad_per_um: f64 = 0.03, "rad/µm", range(0.0 <= x <= 1e3);
        /// K_i of eq. 19.
        pub ki_rad_per_um_s: f64 = 0.003, "rad/(µm·s)", range(0.0 <= x <= 1e3);
        /// K_d of eq. 19.
        pub kd_rad_s_per_um: f64 = 0.0, "rad·s/µm", range(0.0 <= x <= 1e3);
        /// Anti-windup: bound on |K_i ∫e_la|.
        pub integral_limit_rad: f64 = 0.3, "rad", range(0.0 <= x <= 10.0);
        /// Integral separation: the PID integrates only while |e_la| ≤ this.
        pub integral_band_um: f64 = 5.0, "µm";
        /// Time constant of the PID's derivative filter.
        pub derivative_tau_s: f64 = 0.2, "s", range(0.0 <= x <= 1e3);
        /// Bound on every law's deviation |ψ − γ| from the path direction.
        pub max_deviation_rad: f64 = 1.2, "rad", range(1e-6 <= x <= std::f64::consts::PI);
        /// μ of eq. 20: weight ratio of PLOS to PID.
        pub mu: f64 = 1.0, "ratio", range(0.0 <= x <= 1e6);
        /// Time constant of the low-pass LP(·) of eq. 20 (0 = none).
        pub lowpass_tau_s: f64 = 0.1, "s", range(0.0 <= x <= 1e3);
        /// ESO bandwidth ω_o (both observer poles at −ω_o).
        pub eso_bandwidth_rad_s: f64 = 3.0, "rad/s", range(x > 0.0);
        /// ESO discretisation (`exact`: pole-matched).
        pub eso_discretisation: Discretisation = Discretisation::Exact, "",
            choices(Discretisation::NAMES);
        /// Heading used for the ESO's expected velocity g.
        pub eso_input: EsoInput = EsoInput::Command, "", choices(EsoInput::NAMES);
        /// Steer from the ESO's latency-compensated position estimate instead of the
        /// measurement.
        pub eso_predict_position: bool = false, "";
        /// Measurement latency the controller assumes.
        pub latency_frames: u32 = 1, "frames", range(x <= 30),
            default_from("camera.latency_frames");
        /// Source of E_θ.
        pub heading_source: HeadingSource = HeadingSource::Auto, "",
            choices(HeadingSource::NAMES);
        /// Window of the position-based course (eq. 3 over several frames).
        pub course_window_frames: u32 = 8, "frames", range(1 <= x <= 300);
        /// ILOS integral weight σ (dimensionless).
        pub ilos_sigma: f64 = 0.25, "", range(0.0 <= x <= 1e3);
        /// ILOS anti-windup: bound on |σ·y_int|.
        pub ilos_integral_limit_um: f64 = 40.0, "µm", range(0.0 <= x <= 1e6);
        /// Optional cap on the commanded frequency below step-out.
        pub max_frequency_hz: Option<f64> = None, "Hz", range(x > 0.0);
        /// Step-out margin: the commanded frequency never exceeds this fraction of the
        /// step-out frequency at the nominal field (the real field may be weaker: core
        /// saturation, coil lag).
        pub step_out_fraction: f64 = 0.95, "fraction", range(0.05 <= x <= 1.0);
        /// Stop the robot (f = 0) once it has passed the end of the path.
        pub stop_at_end: bool = true, "";
        /// Slew limit of the commanded heading as a multiple of the robot's yaw-rate bound
        /// ω_max (robot.max_yaw_rate_rad_s); 0 = no limit. A helix asked to turn by more than
        /// 90° at once swims backwards instead of turning.
        pub turn_rate_factor: f64 = 1.5, "× ω_max";
    }
}

impl ControllerParams {
    /// Checks every value, naming the first bad key (`controller.KEY`): every key's declared
    /// range (the settings have no bounds between keys).
    pub fn validate(&self) -> Result<(), ParamError> {
        Ok(self.check_ranges()?)
    }

    /// The nominal speed v = F(nominal_hz) (eq. 1) in a field of `field_mt`, µm/s, capped at
    /// the top speed below step-out.
    pub fn nominal_speed_um_s(
        &self,
        robot: &RobotParams,
        field_mt: f64,
    ) -> Result<f64, ParamError> {
        let map = self.speed_map(robot, field_mt)?;
        Ok(map.speed_um_s(self.nominal_hz.min(map.max_frequency_hz())))
    }

    /// The speed ↔ frequency map the controller uses: capped at `step_out_fraction`·f_so and
    /// at `max_frequency_hz`.
    pub fn speed_map(&self, robot: &RobotParams, field_mt: f64) -> Result<SpeedMap, ParamError> {
        let f_so = helinav_core::robot::step_out_hz(robot, field_mt);
        let cap = self.step_out_fraction * f_so;
        let cap = self.max_frequency_hz.map_or(cap, |m| m.min(cap));
        SpeedMap::new(robot, field_mt, Some(cap).filter(|c| *c > 0.0))
    }

    /// The look-ahead distance L = lookahead_factor·R_min(v) (eq. 17), µm.
    pub fn lookahead_um(&self, robot: &RobotParams, field_mt: f64) -> Result<f64, ParamError> {
        let v = self.nominal_speed_um_s(robot, field_mt)?;
        Ok(self.lookahead_factor * min_turn_radius_um(robot, v))
    }
}

/// Builds the controller `params.kind` for `robot` driven by a rotating field of `field_mt`
/// (mT; actuation.field_mt), after validating both. Errors name the key.
pub fn make_controller(
    params: &ControllerParams,
    robot: &RobotParams,
    field_mt: f64,
) -> Result<Box<dyn PathFollower>, ParamError> {
    params.validate()?;
    let map = params.speed_map(robot, field_mt)?;
    let speed = params.nominal_speed_um_s(robot, field_mt)?;
    if speed.is_nan() || speed <= 0.0 {
        return Err(ParamError::new(
            "controller.nominal_hz",
            format!("gives no forward speed ({speed} µm/s) with this robot and field"),
        ));
    }
    let lookahead = params.lookahead_um(robot, field_mt)?;
    let p = params;
    let kind = p.kind;
    let settings = FollowerSettings {
        name: kind.as_str().to_string(),
        speed_map: map,
        speed_um_s: speed,
        lookahead_um: lookahead,
        eso: kind
            .has_eso()
            .then_some((p.eso_bandwidth_rad_s, p.eso_discretisation)),
        eso_compensate: kind.compensates(),
        eso_input: p.eso_input,
        eso_predict_position: p.eso_predict_position,
        latency_frames: p.latency_frames as usize,
        heading_source: p.heading_source,
        course_window_frames: p.course_window_frames as usize,
        stop_at_end: p.stop_at_end,
        max_turn_rate_rad_s: if p.turn_rate_factor > 0.0 {
            p.turn_rate_factor * robot.max_yaw_rate_rad_s
        } else {
            f64::INFINITY
        },
    };
    let plos = Plos {
        k_los_per_um: p.k_los_per_um,
        pursuit: p.plos_pursuit,
        max_deviation_rad: p.max_deviation_rad,
    };
    let pid = PidLaw::new(PidGains {
        kp: p.kp_rad_per_um,
        ki: p.ki_rad_per_um_s,
        kd: p.kd_rad_s_per_um,
        derivative_tau_s: p.derivative_tau_s,
        integral_limit: p.integral_limit_rad,
        output_limit: p.max_deviation_rad,
        integral_band: p.integral_band_um,
    });
    Ok(match kind {
        ControllerKind::Plos => Box::new(Follower::new(settings, plos)),
        ControllerKind::Pid => Box::new(Follower::new(settings, pid)),
        ControllerKind::PlosPid | ControllerKind::PlosPidEsoh | ControllerKind::PlosPidEso => {
            Box::new(Follower::new(
                settings,
                PlosPid {
                    plos,
                    pid,
                    mu: p.mu,
                    lowpass: LowPass::new(p.lowpass_tau_s),
                    max_deviation_rad: p.max_deviation_rad,
                },
            ))
        }
        ControllerKind::Ilos => Box::new(Follower::new(
            settings,
            Ilos::new(p.ilos_sigma, p.max_deviation_rad, p.ilos_integral_limit_um),
        )),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_build_every_kind() {
        let p = ControllerParams::default();
        p.validate().unwrap();
        let robot = RobotParams::default();
        for k in ControllerKind::ALL {
            let c = make_controller(
                &ControllerParams {
                    kind: k,
                    ..p.clone()
                },
                &robot,
                10.0,
            )
            .unwrap();
            assert_eq!(c.name(), k.as_str());
            assert_eq!(k.as_str().parse::<ControllerKind>().unwrap(), k);
        }
        // Eq. 17 at the defaults: v = F(8 Hz) ≈ 19.7 µm/s, R_min = v/1 rad/s, L = 2·R_min.
        let v = p.nominal_speed_um_s(&robot, 10.0).unwrap();
        assert!((v - helinav_core::robot::forward_speed_um_s(&robot, 8.0, 10.0)).abs() < 1e-12);
        assert!((p.lookahead_um(&robot, 10.0).unwrap() - 2.0 * v).abs() < 1e-12);
    }

    #[test]
    fn validation_names_the_key() {
        let bad = ControllerParams {
            kp_rad_per_um: f64::NAN,
            ..Default::default()
        };
        assert_eq!(bad.validate().unwrap_err().key, "controller.kp_rad_per_um");
        let bad = ControllerParams {
            eso_bandwidth_rad_s: -1.0,
            ..Default::default()
        };
        assert_eq!(
            bad.validate().unwrap_err().key,
            "controller.eso_bandwidth_rad_s"
        );
        let bad = ControllerParams {
            course_window_frames: 0,
            ..Default::default()
        };
        assert_eq!(
            bad.validate().unwrap_err().key,
            "controller.course_window_frames"
        );
        assert_eq!(
            "lqr".parse::<ControllerKind>().unwrap_err().key,
            "controller.kind"
        );
        let robot = RobotParams {
            max_yaw_rate_rad_s: 0.0,
            ..Default::default()
        };
        let err = make_controller(&ControllerParams::default(), &robot, 10.0)
            .err()
            .unwrap();
        assert_eq!(err.key, "robot.max_yaw_rate_rad_s");
    }
}
