//! The frequency mapping never exceeds the step-out frequency, whatever the request.

use helinav_control::speed::SpeedMap;
use helinav_control::{
    ControllerKind, ControllerParams, Observation, PathProgress, ReferencePath, make_controller,
};
use helinav_core::robot::{RobotParams, step_out_hz};
use proptest::prelude::*;

proptest! {
    #[test]
    fn commanded_frequency_never_exceeds_step_out(
        vx in -500.0f64..500.0, vy in -500.0f64..500.0,
        field in 0.5f64..30.0, fso in 1.0f64..40.0, exponent in 0.5f64..3.0,
        wobble in 0.0f64..60.0,
    ) {
        let robot = RobotParams {
            step_out_hz: fso,
            step_out_exponent: exponent,
            wobble_deg_at_2hz: wobble,
            wobble_max_deg: 80.0,
            ..RobotParams::default()
        };
        let map = SpeedMap::new(&robot, field, None).unwrap();
        let (c, _) = map.command([vx, vy], 0.0);
        prop_assert!(c.frequency_hz >= 0.0);
        prop_assert!(c.frequency_hz <= step_out_hz(&robot, field) * (1.0 + 1e-12));
        prop_assert!(c.speed_um_s <= map.top_speed_um_s() + 1e-9);
    }

    #[test]
    fn every_controller_stays_below_step_out_far_off_the_path(
        x in -2000.0f64..2000.0, y in -2000.0f64..2000.0, field in 2.0f64..20.0,
    ) {
        let robot = RobotParams::default();
        let path = ReferencePath::sine([0.0, 0.0], [1000.0, 0.0], 150.0, 2.0).unwrap();
        for kind in ControllerKind::ALL {
            let params = ControllerParams { kind, nominal_hz: 9.9, ..Default::default() };
            let mut c = make_controller(&params, &robot, field).unwrap();
            let mut prog = PathProgress::new(path.clone());
            for k in 0..5 {
                let obs = Observation { t_s: k as f64 / 30.0, position_um: [x + k as f64, y], heading_rad: Some(0.3) };
                let cmd = c.step(&mut prog, &obs, 1.0 / 30.0);
                let f_so = step_out_hz(&robot, field);
                prop_assert!(cmd.frequency_hz <= params.step_out_fraction * f_so * (1.0 + 1e-12),
                    "{kind}: {cmd:?}");
                prop_assert!(cmd.heading_rad.is_finite() && cmd.speed_um_s.is_finite());
            }
        }
    }
}
