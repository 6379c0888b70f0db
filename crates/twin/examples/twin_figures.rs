//! Figures of the twin at the docs/physics.md defaults, for docs/twin.md:
//! `cargo run --release -p helinav-twin --example twin_figures`.
//!
//! 1. The propulsion curve F(f) at 10 mT and the top speed.
//! 2. The real field and speed at the nominal 8 Hz through the default coils, with and without
//!    the lag pre-compensation of `rotating_field_program`.
//! 3. The field-gradient drift 5 mm off-centre (only that disturbance on).
//! 4. The per-frame disturbance displacements at scale 1 (no propulsion).

use helinav_actuation::{rotating_field_program, world_um_to_m};
use helinav_core::Plant;
use helinav_core::robot::{RobotParams, forward_speed_um_s, frequency_for_speed_hz, top_speed};
use helinav_twin::{CameraParams, DisturbanceParams, SensorKind, Twin, TwinConfig, World};
use std::f64::consts::TAU;

fn drive(twin: &mut Twin, heading: f64, f: f64, compensate: bool) {
    let c = twin.config().world.center_um();
    let p = world_um_to_m(twin.truth().body_center_um, c, 0.0);
    let tau = if compensate {
        twin.config().actuation.coil_tau_ms * 1e-3
    } else {
        0.0
    };
    let phase = (TAU * f * twin.time_s()).rem_euclid(TAU);
    let t0 = twin.time_s();
    let cmd = rotating_field_program(
        twin.coil_system(),
        &p,
        heading,
        0.0,
        10.0,
        f,
        t0,
        phase,
        tau,
    )
    .unwrap();
    twin.command_program(&cmd.program).unwrap();
}

fn config(dist: DisturbanceParams, start: [f64; 2], world: World) -> TwinConfig {
    TwinConfig {
        disturbance: dist,
        camera: CameraParams {
            sensor: SensorKind::Ideal,
            ..CameraParams::default()
        },
        world,
        start,
        ..TwinConfig::default()
    }
}

/// Mean |B| and mean speed over `secs` after a 0.5-s settle, re-commanding every frame.
fn run(compensate: bool, f: f64, secs: f64) -> (f64, f64) {
    let mut twin = Twin::new(config(
        DisturbanceParams::none(),
        [600.0, 660.0],
        World::default(),
    ))
    .unwrap();
    for _ in 0..15 {
        drive(&mut twin, 0.0, f, compensate);
        twin.advance_period();
    }
    let (x0, t0) = (twin.truth().position_um[0], twin.time_s());
    let n = (secs * 30.0) as usize;
    let mut b = 0.0;
    for _ in 0..n {
        drive(&mut twin, 0.0, f, compensate);
        twin.advance_period();
        let m = twin.truth().field_mt;
        b += (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
    }
    (
        b / n as f64,
        (twin.truth().position_um[0] - x0) / (twin.time_s() - t0),
    )
}

fn main() {
    let r = RobotParams::default();
    println!("1. F(f) at 10 mT (in-plane speed, µm/s):");
    for f in [1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0] {
        println!("   f = {f:5.1} Hz: {:6.2}", forward_speed_um_s(&r, f, 10.0));
    }
    let (ft, vt) = top_speed(&r, 10.0);
    println!(
        "   top speed {vt:.2} µm/s at {ft:.2} Hz; 20 µm/s needs {:.3} Hz",
        frequency_for_speed_hz(&r, 20.0, 10.0)
    );

    println!("2. 8 Hz, 10 mT commanded through the default coils (lag, saturation, hysteresis):");
    for comp in [false, true] {
        let (b, v) = run(comp, 8.0, 5.0);
        println!(
            "   lag pre-compensation {:5}: real |B| = {b:.3} mT, speed = {v:.2} µm/s (model at that |B|: {:.2})",
            comp,
            forward_speed_um_s(&r, 8.0, b)
        );
    }

    println!(
        "3. Gradient drift alone, robot 5 mm off-centre is outside the 1.76-mm view; the twin's"
    );
    println!("   world is widened to 12 mm for this figure:");
    let only_grad = DisturbanceParams {
        brownian: false,
        drift_sigma_um_s: 0.0,
        wall_drift_ratio: 0.0,
        wobble_um: 0.0,
        white_noise_um_s: 0.0,
        ..DisturbanceParams::default()
    };
    for (label, off) in [("centre", 0.0), ("5 mm off", 5000.0)] {
        let world = World::empty(12000.0, 12000.0);
        let start = [6000.0 + off, 6000.0];
        // Rotating field about +y (heading 90°): the robot swims along y; the drift is the
        // x component (perpendicular), measured against a run without the gradient term.
        let mut a = Twin::new(config(only_grad, start, world.clone())).unwrap();
        let mut b = Twin::new(config(DisturbanceParams::none(), start, world)).unwrap();
        let (mut pa0, mut pb0) = ([0.0; 2], [0.0; 2]);
        let frames = 150;
        for k in 0..frames + 15 {
            if k == 15 {
                pa0 = a.truth().position_um;
                pb0 = b.truth().position_um;
            }
            for t in [&mut a, &mut b] {
                // Heading 90°: coils are allocated at each robot's position.
                let c = t.config().world.center_um();
                let p = world_um_to_m(t.truth().body_center_um, c, 0.0);
                let tau = t.config().actuation.coil_tau_ms * 1e-3;
                let ph = (TAU * 8.0 * t.time_s()).rem_euclid(TAU);
                let cmd = rotating_field_program(
                    t.coil_system(),
                    &p,
                    std::f64::consts::FRAC_PI_2,
                    0.0,
                    10.0,
                    8.0,
                    t.time_s(),
                    ph,
                    tau,
                )
                .unwrap();
                t.command_program(&cmd.program).unwrap();
                t.advance_period();
            }
        }
        let secs = frames as f64 / 30.0;
        let (pa, pb) = (a.truth().position_um, b.truth().position_um);
        let vx = ((pa[0] - pa0[0]) - (pb[0] - pb0[0])) / secs;
        let vy = ((pa[1] - pa0[1]) - (pb[1] - pb0[1])) / secs;
        println!("   {label:9}: gradient drift ≈ ({vx:+.3}, {vy:+.3}) µm/s");
    }

    println!(
        "4. Disturbance displacement per 30-fps frame at scale 1, no field (rms per axis, µm):"
    );
    let mut twin = Twin::new(config(
        DisturbanceParams::default(),
        [880.0, 660.0],
        World::default(),
    ))
    .unwrap();
    let mut prev = twin.truth().position_um;
    let (mut sx, mut n) = (0.0, 0.0);
    for _ in 0..3000 {
        twin.advance_period();
        let p = twin.truth().position_um;
        sx += (p[0] - prev[0]).powi(2) + (p[1] - prev[1]).powi(2);
        n += 2.0;
        prev = p;
    }
    println!(
        "   all terms (drift + Brownian + white): {:.3}",
        (sx / n).sqrt()
    );
}
