//! The follower's command shaping: heading slew limit, first command, holding on lost frames.

use helinav_control::{
    ControllerKind, ControllerParams, Observation, PathProgress, ReferencePath, make_controller,
};
use helinav_core::robot::RobotParams;
use helinav_core::wrap_angle;

const T: f64 = 1.0 / 30.0;

#[test]
fn commanded_heading_slews_at_the_configured_rate() {
    let robot = RobotParams::default();
    // Path straight up (γ = π/2), robot 30 µm to its right and pointing along +x: the laws ask
    // for ≈ π/2 + 1.2 rad, far more than one frame's turn.
    let path = ReferencePath::polyline(&[[0.0, 0.0], [0.0, 1000.0]]).unwrap();
    for kind in ControllerKind::ALL {
        let params = ControllerParams {
            kind,
            ..Default::default()
        };
        let rate = params.turn_rate_factor * robot.max_yaw_rate_rad_s;
        let mut c = make_controller(&params, &robot, 10.0).unwrap();
        let mut prog = PathProgress::new(path.clone());
        let obs = Observation {
            t_s: 0.0,
            position_um: [30.0, 0.0],
            heading_rad: Some(0.0),
        };
        let first = c.step(&mut prog, &obs, T);
        assert!(
            (first.heading_rad - rate * T).abs() < 1e-12,
            "{kind}: {first:?}"
        );
        let mut prev = first.heading_rad;
        for k in 1..60 {
            let obs = Observation {
                t_s: k as f64 * T,
                position_um: [30.0, 0.0],
                heading_rad: None,
            };
            let c = c.step(&mut prog, &obs, T);
            assert!(
                wrap_angle(c.heading_rad - prev).abs() <= rate * T + 1e-12,
                "{kind} step {k}"
            );
            prev = c.heading_rad;
        }
        // Without a measured heading the first command starts from the path direction.
        c.reset();
        let mut prog = PathProgress::new(path.clone());
        let obs = Observation {
            t_s: 0.0,
            position_um: [30.0, 0.0],
            heading_rad: None,
        };
        let first = c.step(&mut prog, &obs, T);
        assert!(
            (first.heading_rad - (std::f64::consts::FRAC_PI_2 + rate * T)).abs() < 1e-12,
            "{kind}"
        );
    }
}

#[test]
fn followers_without_observer_hold_their_command_on_a_lost_frame() {
    let robot = RobotParams::default();
    let path = ReferencePath::polyline(&[[0.0, 0.0], [1000.0, 0.0]]).unwrap();
    let mut c = make_controller(
        &ControllerParams {
            kind: ControllerKind::Plos,
            ..Default::default()
        },
        &robot,
        10.0,
    )
    .unwrap();
    let mut prog = PathProgress::new(path);
    let obs = Observation {
        t_s: 0.0,
        position_um: [10.0, 5.0],
        heading_rad: Some(0.0),
    };
    let a = c.step(&mut prog, &obs, T);
    let b = c.coast(&mut prog, T);
    assert_eq!(a, b);
    assert!(!c.info().measured);
    // A non-finite measurement is treated as lost, never propagated.
    let bad = Observation {
        t_s: T,
        position_um: [f64::NAN, 5.0],
        heading_rad: None,
    };
    let c2 = c.step(&mut prog, &bad, T);
    assert_eq!(c2, a);
}
