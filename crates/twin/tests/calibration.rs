//! The twin's true coils against the nominal model (docs/physics.md "Calibration is
//! imperfect"): zero error is the nominal system bit for bit (so the run is the nominal run),
//! a gain error shows at the centre as exactly the drawn gain, and the draw is a function of
//! the seed alone.

use helinav_actuation::{ActuationParams, COIL_COUNT, CoilSystem, rotating_field_program};
use helinav_core::Plant;
use helinav_twin::{CameraParams, SensorKind, Twin, TwinConfig, draw_calibration_error};
use nalgebra::Vector3;

fn config(seed: u64, gain: f64, pos_mm: f64) -> TwinConfig {
    TwinConfig {
        seed,
        actuation: ActuationParams {
            true_gain_error: gain,
            true_position_error_mm: pos_mm,
            ..ActuationParams::default()
        },
        camera: CameraParams {
            sensor: SensorKind::Ideal,
            ..CameraParams::default()
        },
        start: [300.0, 600.0],
        ..TwinConfig::default()
    }
}

/// Drives a twin 60 frames with one nominal 8 Hz program (as a controller would: allocated on
/// the nominal model) and returns its body-centre track.
fn track(twin: &mut Twin, nominal: &CoilSystem) -> Vec<[f64; 2]> {
    let p = helinav_actuation::world_um_to_m([300.0, 600.0], twin.config().world.center_um(), 0.0);
    let cmd = rotating_field_program(nominal, &p, 0.3, 0.0, 10.0, 8.0, 0.0, 0.0, 0.010).unwrap();
    twin.command_program(&cmd.program).unwrap();
    (0..60)
        .map(|_| {
            twin.next_frame().unwrap();
            twin.truth().body_center_um
        })
        .collect()
}

#[test]
fn zero_error_is_the_nominal_rig_and_the_default_is_not() {
    let nominal = CoilSystem::new(&ActuationParams::default()).unwrap();
    let zero = Twin::new(config(4, 0.0, 0.0)).unwrap();
    assert_eq!(zero.coil_system(), &nominal);
    // The default error (3 %, 0.5 mm) changes the rig and, through the field the robot
    // feels, its track; zero error leaves the track of the nominal coils.
    let mut a = Twin::new(config(4, 0.0, 0.0)).unwrap();
    let mut b = Twin::new(config(4, 0.0, 0.0)).unwrap();
    let mut c = Twin::new(TwinConfig {
        seed: 4,
        ..config(4, 0.03, 0.5)
    })
    .unwrap();
    assert_ne!(c.coil_system(), &nominal);
    let (ta, tb, tc) = (
        track(&mut a, &nominal),
        track(&mut b, &nominal),
        track(&mut c, &nominal),
    );
    assert_eq!(ta, tb);
    assert_ne!(ta, tc);
}

#[test]
fn gain_error_shows_at_the_centre_as_the_drawn_gain() {
    for seed in [1u64, 2, 3] {
        let twin = Twin::new(config(seed, 0.2, 0.0)).unwrap();
        let err = *twin.calibration_error();
        let nominal = CoilSystem::new(&twin.config().actuation).unwrap();
        let m_true = twin.coil_system().actuation_matrix(&Vector3::zeros());
        let m_nom = nominal.actuation_matrix(&Vector3::zeros());
        let mut max_abs = 0.0f64;
        for k in 0..COIL_COUNT {
            // Nominal: 1.5 mT/A along the coil's axis; true: (1 + g_k) times that.
            assert!((m_nom.column(k).norm() - 1.5).abs() < 1e-12);
            let want = m_nom.column(k) * (1.0 + err.gain[k]);
            assert!(
                (m_true.column(k) - want).norm() < 1e-12,
                "seed {seed} coil {k}"
            );
            assert!(err.gain[k].abs() <= 0.6 + 1e-12); // truncated at 3σ
            assert_eq!(err.offset_m[k], Vector3::zeros());
            max_abs = max_abs.max(err.gain[k].abs());
        }
        assert!(max_abs > 0.0);
    }
}

#[test]
fn the_draw_is_a_function_of_the_seed() {
    let p = ActuationParams::default();
    let a = draw_calibration_error(&p, 7);
    assert_eq!(a, draw_calibration_error(&p, 7));
    assert_eq!(
        &a,
        Twin::new(config(7, 0.03, 0.5)).unwrap().calibration_error()
    );
    assert_ne!(a, draw_calibration_error(&p, 8));
    // The same unit draws at every σ: doubling σ doubles the error.
    let p2 = ActuationParams {
        true_gain_error: 0.06,
        true_position_error_mm: 1.0,
        ..p.clone()
    };
    let b = draw_calibration_error(&p2, 7);
    for k in 0..COIL_COUNT {
        assert!((b.gain[k] - 2.0 * a.gain[k]).abs() < 1e-15);
        assert!((b.offset_m[k] - a.offset_m[k] * 2.0).norm() < 1e-18);
    }
    // 1σ per coil and axis: the 64 draws of several seeds have a sample s.d. near σ
    // (not a constant, not degenerate).
    let gains: Vec<f64> = (1..=50u64)
        .flat_map(|s| draw_calibration_error(&p, s).gain)
        .collect();
    let n = gains.len() as f64;
    let m = gains.iter().sum::<f64>() / n;
    let sd = (gains.iter().map(|g| (g - m) * (g - m)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(
        (sd - 0.03).abs() < 0.004 && m.abs() < 0.004,
        "sd {sd}, mean {m}"
    );
}

#[test]
fn bad_calibration_keys_are_named() {
    for (gain, pos, key) in [
        (-0.01, 0.5, "true_gain_error"),
        (f64::NAN, 0.5, "true_gain_error"),
        (0.5, 0.5, "true_gain_error"),
        (0.03, -1.0, "true_position_error_mm"),
        (0.03, f64::INFINITY, "true_position_error_mm"),
        (0.03, 50.0, "true_position_error_mm"),
    ] {
        let e = Twin::new(config(1, gain, pos)).unwrap_err().to_string();
        assert!(e.contains(key), "{gain} {pos}: {e}");
    }
}
