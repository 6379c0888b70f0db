//! Prints the actuation system's key figures at the docs/physics.md defaults:
//! `cargo run --release -p helinav-actuation --example coil_figures`.

use helinav_actuation::{ActuationParams, CoilSystem, rotating_field};
use nalgebra::Vector3;

fn main() -> Result<(), helinav_actuation::ActuationError> {
    let params = ActuationParams::default();
    let sys = CoilSystem::new(&params)?;
    let centre = Vector3::zeros();
    println!("coil  face (mm)                       dipole distance (mm)  moment (A·m²/A)");
    for c in sys.coils() {
        println!(
            "{:>4}  [{:>7.2}, {:>7.2}, {:>6.2}]        {:>7.2}              {:.4}",
            c.number,
            c.face_m.x * 1e3,
            c.face_m.y * 1e3,
            c.face_m.z * 1e3,
            c.dipole_m.norm() * 1e3,
            c.moment_am2_per_a
        );
    }
    for (name, b) in [
        ("10 mT along +x", Vector3::new(10.0, 0.0, 0.0)),
        ("10 mT along +z", Vector3::new(0.0, 0.0, 10.0)),
        (
            "10 mT along (1,1,0)/√2",
            Vector3::new(7.0710678, 7.0710678, 0.0),
        ),
    ] {
        let a = sys.allocate(&centre, &b)?;
        let peak = a.currents_a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!(
            "{name}: currents {:?} A, peak {peak:.3} A, scale {}",
            a.currents_a.map(|v| (v * 1000.0).round() / 1000.0),
            a.scale
        );
    }
    // Uniformity over the default field of view (1761 × 1321 µm), for rotating fields.
    let mut worst = 0.0f64;
    for step in 0..64 {
        let phi = step as f64 / 64.0 * std::f64::consts::TAU;
        for heading in [0.0, 0.5, 1.0, 2.0] {
            let b = rotating_field(heading, 0.0, phi, params.field_mt);
            let i = sys.allocate(&centre, &b)?.currents_a;
            for (x, y) in [
                (0.8805, 0.6605),
                (-0.8805, 0.6605),
                (0.8805, -0.6605),
                (-0.8805, -0.6605),
            ] {
                let p = Vector3::new(x * 1e-3, y * 1e-3, 0.0);
                worst = worst.max((sys.field(&p, &i) - b).norm() / b.norm());
            }
        }
    }
    println!(
        "largest field deviation at the FOV corners (currents allocated at the centre): {:.3} %",
        worst * 100.0
    );
    // Gradient force on the robot's moment (docs/physics.md: m ≈ 1.3e-12 A·m²) at 5 mm off-centre,
    // allocation done at the robot's position, moment aligned with the field (it follows it).
    let mut fmax = 0.0f64;
    let mut fmean_max = 0.0f64;
    let p = Vector3::new(5e-3, 0.0, 0.0);
    for heading in [0.0, std::f64::consts::FRAC_PI_2, 0.8] {
        let mut mean = Vector3::zeros();
        for step in 0..64 {
            let phi = step as f64 / 64.0 * std::f64::consts::TAU;
            let b = rotating_field(heading, 0.0, phi, params.field_mt);
            let i = sys.allocate(&p, &b)?.currents_a;
            let m = b.normalize() * 1.3e-12;
            let f = sys.force_n(&p, &i, &m);
            fmax = fmax.max(f.norm());
            mean += f / 64.0;
        }
        fmean_max = fmean_max.max(Vector3::new(mean.x, mean.y, 0.0).norm());
    }
    // Stokes drag of a sphere of hydrodynamic radius 15 µm in water (η = 0.89 mPa·s).
    let drag = 6.0 * std::f64::consts::PI * 0.89e-3 * 15e-6;
    println!(
        "largest gradient force at 5 mm off-centre: {fmax:.3e} N → drift {:.3} µm/s (6πηa, a = 15 µm)",
        fmax / drag * 1e6
    );
    println!(
        "largest in-plane gradient force averaged over one rotation there: {fmean_max:.3e} N → drift {:.3} µm/s",
        fmean_max / drag * 1e6
    );
    Ok(())
}
