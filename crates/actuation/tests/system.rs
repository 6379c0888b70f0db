//! The Table I coil system: layout, calibration, B = M(p)·I, gradient and force.

use helinav_actuation::{ActuationParams, CoilSystem, world_um_to_m};
use nalgebra::Vector3;

fn sys() -> CoilSystem {
    CoilSystem::new(&ActuationParams::default()).unwrap()
}

#[test]
fn layout_reproduces_table_i() {
    let s = sys();
    let c = s.coils();
    let mm = |v: Vector3<f64>| v * 1e3;
    // a = 147 mm between opposite in-plane faces, R = 73.5 mm.
    assert!(((mm(c[0].face_m) - mm(c[2].face_m)).norm() - 147.0).abs() < 1e-9);
    assert!(((mm(c[1].face_m) - mm(c[3].face_m)).norm() - 147.0).abs() < 1e-9);
    assert!((mm(c[0].face_m) - Vector3::new(73.5, 0.0, 0.0)).norm() < 1e-9);
    assert!((mm(c[1].face_m) - Vector3::new(0.0, 73.5, 0.0)).norm() < 1e-9);
    // c = 104 mm ≈ 2R cos 45° between adjacent in-plane faces (Table I prints 104).
    let adj = (mm(c[0].face_m) - mm(c[1].face_m)).norm();
    assert!((adj - 104.0).abs() < 0.5, "adjacent faces {adj} mm");
    // Tilted coils: b = 52.5 mm horizontal radius, x = y = ±r = ±37.1 mm.
    for (k, (sx, sy)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .iter()
        .enumerate()
    {
        let f = mm(c[4 + k].face_m);
        assert!((f.x.hypot(f.y) - 52.5).abs() < 1e-9);
        assert!((f.x - sx * 37.1).abs() < 0.05 && (f.y - sy * 37.1).abs() < 0.05);
        assert!(f.z > 0.0, "coils 5–8 are above the dish");
        // Axis through the centre, 45° below horizontal.
        let a = c[4 + k].axis;
        assert!((a.z + std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!(a.cross(&f).norm() < 1e-9 * f.norm());
    }
    // Every dipole sits 20 mm behind its face.
    for coil in c {
        assert!(((coil.face_m - coil.dipole_m).norm() - 0.020).abs() < 1e-12);
        assert!((coil.face_m - coil.dipole_m).normalize().dot(&coil.axis) > 1.0 - 1e-12);
    }
    assert_eq!(
        c.iter().map(|c| c.number).collect::<Vec<_>>(),
        (1..=8).collect::<Vec<_>>()
    );
}

#[test]
fn each_coil_gives_1_5_mt_per_a_at_the_centre_along_its_axis() {
    let s = sys();
    let m = s.actuation_matrix(&Vector3::zeros());
    for (k, coil) in s.coils().iter().enumerate() {
        let col = m.column(k).into_owned();
        assert!(
            (col.norm() - 1.5).abs() < 1e-12,
            "coil {}: {}",
            k + 1,
            col.norm()
        );
        assert!((col.normalize() - coil.axis).norm() < 1e-12);
        // Same through field() with one ampere in that coil only.
        let mut i = [0.0; 8];
        i[k] = 1.0;
        assert!((s.field(&Vector3::zeros(), &i) - col).norm() < 1e-14);
    }
    // Another calibration scales linearly.
    let p = ActuationParams {
        mt_per_a: 2.07,
        ..Default::default()
    };
    let s2 = CoilSystem::new(&p).unwrap();
    assert!((s2.actuation_matrix(&Vector3::zeros()).column(6).norm() - 2.07).abs() < 1e-12);
}

#[test]
fn field_is_m_times_i_everywhere() {
    let s = sys();
    let i = [0.3, -1.2, 2.0, 0.0, -0.7, 1.1, 4.9, -5.0];
    for p in [
        Vector3::new(1e-3, -2e-3, 0.0),
        Vector3::new(-5e-3, 7e-3, 1e-3),
        Vector3::zeros(),
    ] {
        let b = s.field(&p, &i);
        let mb = s.actuation_matrix(&p) * nalgebra::SVector::<f64, 8>::from_row_slice(&i);
        assert!((b - mb).norm() < 1e-12 * b.norm());
        let g = s.field_gradient(&p, &i);
        let gs = s
            .gradient_matrices(&p)
            .iter()
            .zip(&i)
            .fold(nalgebra::Matrix3::zeros(), |a, (g, &c)| a + g * c);
        assert!((g - gs).amax() < 1e-12 * g.amax());
        assert!(g.trace().abs() < 1e-10 * g.amax());
    }
}

#[test]
fn force_is_the_gradient_of_the_energy() {
    // F = ∇(m·B): compare with central differences of m·B (mT → T).
    let s = sys();
    let i = [2.2, -0.4, -2.2, 0.4, 1.0, -1.0, 0.5, 0.3];
    let m = Vector3::new(1.3e-12, -0.4e-12, 0.2e-12);
    let p = Vector3::new(4e-3, -3e-3, 0.0);
    let f = s.force_n(&p, &i, &m);
    let h = 1e-6;
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = h;
        let u = |q: Vector3<f64>| m.dot(&s.field(&q, &i)) * 1e-3;
        let fd = (u(p + e) - u(p - e)) / (2.0 * h);
        assert!(
            (f[j] - fd).abs() < 1e-6 * f.norm(),
            "axis {j}: {} vs {fd}",
            f[j]
        );
    }
}

#[test]
fn field_is_uniform_to_one_percent_over_the_field_of_view() {
    // docs/physics.md: uniform to about 1 % over a 1–2 mm field of view. Measured (example
    // `figures`): at most 1.24 % at the corners of the 1761 × 1321 µm view (1.1 mm from the
    // centre) for currents allocated at the centre; the bound below is 1.5 %, and within
    // 0.5 mm of the centre it is about half (≈ 0.56 %: it grows linearly with distance, the
    // first-order gradient of the minimum-norm currents).
    let s = sys();
    for b in [
        Vector3::new(10.0, 0.0, 0.0),
        Vector3::new(0.0, 0.0, 10.0),
        Vector3::new(6.0, 6.0, 5.0),
    ] {
        let i = s.allocate(&Vector3::zeros(), &b).unwrap().currents_a;
        for (x, y) in [
            (-0.88, -0.66),
            (0.88, 0.66),
            (0.88, -0.66),
            (0.0, 0.66),
            (-0.88, 0.0),
        ] {
            let p = world_um_to_m([x * 1e3, y * 1e3], [0.0, 0.0], 0.0);
            let d = (s.field(&p, &i) - b).norm() / b.norm();
            assert!(d < 0.015, "deviation {d} at ({x}, {y}) mm for {b}");
            let near = world_um_to_m([x * 500.0 / 0.88, y * 500.0 / 0.88], [0.0, 0.0], 0.0);
            let dn = (s.field(&near, &i) - b).norm() / b.norm();
            assert!(dn < 0.0075 && dn < d, "deviation {dn} at {near}");
        }
    }
}

#[test]
fn world_um_maps_onto_the_dish_frame() {
    let p = world_um_to_m([1880.5, 660.5], [880.5, 660.5], 12.0);
    assert!((p - Vector3::new(1e-3, 0.0, 12e-6)).norm() < 1e-15);
}
