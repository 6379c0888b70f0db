//! Closed-loop tests with this file's own integrator of eq. 1 (kinematic: the body points where
//! it is commanded, speed F(f) from the commanded frequency) plus a known constant disturbance
//! D, and a measurement `LATENCY` frames late. Expectations are analytic.

use helinav_control::{
    Command, ControllerKind, ControllerParams, Observation, PathFollower, PathProgress,
    ReferencePath, make_controller,
};
use helinav_core::robot::RobotParams;

const T: f64 = 1.0 / 30.0;
const LATENCY: usize = 1;

struct Run {
    /// True signed cross-track error per frame (against the path, eq. 2), µm.
    e_d: Vec<f64>,
    commands: Vec<Command>,
}

/// Runs `c` along `path` from `start` for `frames` frames with constant disturbance `d` (µm/s);
/// frames whose index is in `lost` deliver no measurement.
fn simulate(
    c: &mut dyn PathFollower,
    path: &ReferencePath,
    start: [f64; 2],
    d: [f64; 2],
    frames: usize,
    lost: &dyn Fn(usize) -> bool,
) -> Run {
    let mut prog = PathProgress::new(path.clone());
    let mut truth = PathProgress::new(path.clone());
    let mut p = start;
    let mut past = [p; LATENCY + 1];
    let mut out = Run {
        e_d: vec![],
        commands: vec![],
    };
    for k in 0..frames {
        out.e_d.push(truth.update(p).cross_track_um);
        past.rotate_left(1);
        *past.last_mut().unwrap() = p;
        let seen = past[0];
        let cmd = if lost(k) {
            c.coast(&mut prog, T)
        } else {
            let obs = Observation {
                t_s: k as f64 * T,
                position_um: seen,
                heading_rad: None,
            };
            c.step(&mut prog, &obs, T)
        };
        out.commands.push(cmd);
        let g = cmd.velocity_um_s();
        // Constant velocity over the frame: exact integration of eq. 1.
        p = [p[0] + T * (g[0] + d[0]), p[1] + T * (g[1] + d[1])];
    }
    out
}

fn mean_abs_tail(v: &[f64], frac: f64) -> f64 {
    let n = ((v.len() as f64) * frac) as usize;
    let tail = &v[v.len() - n..];
    tail.iter().map(|x| x.abs()).sum::<f64>() / n as f64
}

fn line() -> ReferencePath {
    ReferencePath::polyline(&[[0.0, 0.0], [5000.0, 0.0]]).unwrap()
}

/// Steady cross-track offset of PLOS-PID without integral action under a constant lateral
/// disturbance D ⟂ the path: the course must be −asin(D/v) off the path, and the blend gives
/// that angle at the d solving μ(atan(d/L) + K_LOS d) + K_p d = (1+μ)·asin(D/v).
fn predicted_offset(p: &ControllerParams, v: f64, l: f64, d_perp: f64) -> f64 {
    let target = (1.0 + p.mu) * (d_perp / v).asin();
    let f = |d: f64| p.mu * ((d / l).atan() + p.k_los_per_um * d) + p.kp_rad_per_um * d - target;
    let (mut a, mut b) = (-100.0, 100.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 { b = m } else { a = m }
    }
    0.5 * (a + b)
}

#[test]
fn eso_removes_the_steady_offset_that_plos_pid_leaves() {
    let robot = RobotParams::default();
    let d = [0.0, 2.0]; // 10 % of the speed, across the path (like the wall drift)
    let base = ControllerParams {
        ki_rad_per_um_s: 0.0,
        ..Default::default()
    };
    let v = base.nominal_speed_um_s(&robot, 10.0).unwrap();
    let l = base.lookahead_um(&robot, 10.0).unwrap();
    let expect = predicted_offset(&base, v, l, d[1]);
    assert!(expect > 0.5, "the test needs a visible offset: {expect}");

    let frames = 60 * 30;
    let mut no_eso = make_controller(
        &ControllerParams {
            kind: ControllerKind::PlosPid,
            ..base.clone()
        },
        &robot,
        10.0,
    )
    .unwrap();
    let r = simulate(no_eso.as_mut(), &line(), [0.0, 0.0], d, frames, &|_| false);
    let steady = *r.e_d.last().unwrap();
    assert!(
        (steady - expect).abs() < 0.01 * expect,
        "plos-pid steady offset {steady} µm, predicted {expect} µm"
    );

    let mut eso = make_controller(
        &ControllerParams {
            kind: ControllerKind::PlosPidEso,
            ..base.clone()
        },
        &robot,
        10.0,
    )
    .unwrap();
    let r = simulate(eso.as_mut(), &line(), [0.0, 0.0], d, frames, &|_| false);
    let steady = mean_abs_tail(&r.e_d, 0.25);
    assert!(steady < 0.01, "plos-pid-eso steady offset {steady} µm");
    // It really estimated the disturbance.
    let dh = eso.info().disturbance_um_s;
    assert!(
        (dh[0] - d[0]).abs() < 1e-3 && (dh[1] - d[1]).abs() < 1e-3,
        "{dh:?}"
    );
}

#[test]
fn the_esoh_ablation_estimates_the_disturbance_but_keeps_the_plos_pid_offset() {
    // `plos-pid-esoh` runs the observer (its E_θ comes from g + D̂) without compensating:
    // in steady state the estimated course lies along the path (E_θ = 0, as the position-based
    // course of `plos-pid`), so it must keep exactly the closed-form offset of `plos-pid`,
    // while its D̂ converges to D. Only the compensation removes the offset.
    let robot = RobotParams::default();
    let d = [0.0, 2.0];
    let base = ControllerParams {
        ki_rad_per_um_s: 0.0,
        kind: ControllerKind::PlosPidEsoh,
        ..Default::default()
    };
    let v = base.nominal_speed_um_s(&robot, 10.0).unwrap();
    let l = base.lookahead_um(&robot, 10.0).unwrap();
    let expect = predicted_offset(&base, v, l, d[1]);
    let mut c = make_controller(&base, &robot, 10.0).unwrap();
    assert_eq!(c.name(), "plos-pid-esoh");
    let r = simulate(c.as_mut(), &line(), [0.0, 0.0], d, 60 * 30, &|_| false);
    let steady = *r.e_d.last().unwrap();
    assert!(
        (steady - expect).abs() < 0.01 * expect,
        "plos-pid-esoh steady offset {steady} µm, predicted {expect} µm"
    );
    let dh = c.info().disturbance_um_s;
    assert!(
        (dh[0] - d[0]).abs() < 1e-3 && (dh[1] - d[1]).abs() < 1e-3,
        "{dh:?}"
    );
}

#[test]
fn integral_action_also_removes_it_but_plos_alone_does_not() {
    let robot = RobotParams::default();
    let d = [0.0, -2.0];
    let frames = 120 * 30;
    // Explicit integral gain (the defaults keep it small: there the ESO rejects disturbances).
    let p = ControllerParams {
        ki_rad_per_um_s: 0.01,
        ..Default::default()
    };
    let v = p.nominal_speed_um_s(&robot, 10.0).unwrap();
    let l = p.lookahead_um(&robot, 10.0).unwrap();
    // PLOS: atan(d/L) + K d = asin(D/v).
    let plos_expect = {
        let target = (d[1] / v).asin();
        let (mut a, mut b) = (-100.0, 100.0);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if (m / l).atan() + p.k_los_per_um * m > target {
                b = m
            } else {
                a = m
            }
        }
        a
    };
    let mut c = make_controller(
        &ControllerParams {
            kind: ControllerKind::Plos,
            ..p.clone()
        },
        &robot,
        10.0,
    )
    .unwrap();
    let r = simulate(c.as_mut(), &line(), [0.0, 0.0], d, frames, &|_| false);
    let steady = *r.e_d.last().unwrap();
    assert!(
        (steady - plos_expect).abs() < 0.01 * plos_expect.abs(),
        "{steady} vs {plos_expect}"
    );
    for kind in [
        ControllerKind::PlosPid,
        ControllerKind::Ilos,
        ControllerKind::Pid,
    ] {
        let mut c = make_controller(&ControllerParams { kind, ..p.clone() }, &robot, 10.0).unwrap();
        let r = simulate(c.as_mut(), &line(), [0.0, 0.0], d, frames, &|_| false);
        let steady = mean_abs_tail(&r.e_d, 0.1);
        assert!(steady < 0.05, "{kind}: steady {steady} µm");
    }
}

#[test]
fn every_controller_converges_from_30_um_off_and_stops_at_the_end() {
    let robot = RobotParams::default();
    let path = ReferencePath::polyline(&[[0.0, 0.0], [1200.0, 0.0]]).unwrap();
    for kind in ControllerKind::ALL {
        let mut c = make_controller(
            &ControllerParams {
                kind,
                ..Default::default()
            },
            &robot,
            10.0,
        )
        .unwrap();
        for start in [[0.0, 30.0], [0.0, -30.0]] {
            c.reset();
            let r = simulate(c.as_mut(), &path, start, [0.0, 0.0], 80 * 30, &|_| false);
            // Converged well before the end...
            let at_40s = r.e_d[40 * 30].abs();
            assert!(
                at_40s < 1.0,
                "{kind} from {start:?}: |E_d| = {at_40s} at 40 s"
            );
            // ...and the robot stopped after passing the end (1200 µm at ≈ 19.7 µm/s ≈ 61 s).
            let last = r.commands.last().unwrap();
            assert_eq!(last.frequency_hz, 0.0, "{kind}");
            assert!(c.info().at_end);
        }
    }
}

#[test]
fn the_eso_follower_coasts_through_lost_frames() {
    let robot = RobotParams::default();
    let d = [0.0, 2.0];
    // No integral action: the observer alone must hold the path through the gaps.
    let p = ControllerParams {
        ki_rad_per_um_s: 0.0,
        ..Default::default()
    };
    let mut c = make_controller(&p, &robot, 10.0).unwrap();
    // One frame in three lost after the first second.
    let r = simulate(c.as_mut(), &line(), [0.0, 10.0], d, 60 * 30, &|k| {
        k > 30 && k % 3 == 0
    });
    let steady = mean_abs_tail(&r.e_d, 0.25);
    assert!(steady < 0.05, "steady {steady} µm");
}

#[test]
fn follows_a_curve_without_disturbance() {
    // Sine of two periods, amplitude 150 µm over 1400 µm (min radius of curvature ≈ 83 µm,
    // four times R_min): every controller converges below 1 µm; the paper's to a quarter µm.
    let robot = RobotParams::default();
    let path = ReferencePath::sine([100.0, 600.0], [1500.0, 600.0], 150.0, 2.0).unwrap();
    for kind in ControllerKind::ALL {
        let mut c = make_controller(
            &ControllerParams {
                kind,
                ..Default::default()
            },
            &robot,
            10.0,
        )
        .unwrap();
        let r = simulate(
            c.as_mut(),
            &path,
            [100.0, 630.0],
            [0.0, 0.0],
            90 * 30,
            &|_| false,
        );
        let steady = mean_abs_tail(&r.e_d[..80 * 30], 0.5);
        eprintln!(
            "{kind}: steady {steady:.3} µm, max after 20 s {:.3}",
            r.e_d[20 * 30..80 * 30]
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()))
        );
        assert!(steady < 1.0, "{kind}: {steady}");
        if kind == ControllerKind::PlosPidEso {
            assert!(steady < 0.25, "{kind}: {steady}");
        }
    }
}
