//! `[actuation]` parameters: docs/physics.md defaults, TOML keys, validation naming the key.

use helinav_actuation::{ActuationError, ActuationParams, CoilBank, CoilSystem};

#[test]
fn defaults_are_physics_md() {
    let p = ActuationParams::default();
    assert_eq!(p.field_mt, 10.0);
    assert_eq!(p.mt_per_a, 1.5);
    assert_eq!(p.max_current_a, 5.0);
    assert_eq!(p.coil_tau_ms, 10.0);
    assert!(p.saturation);
    assert_eq!(p.hysteresis_frac, 0.03);
    assert!(p.failed_coils.is_empty());
    assert_eq!(
        (
            p.in_plane_face_mm,
            p.tilted_face_radius_mm,
            p.tilt_deg,
            p.dipole_setback_mm
        ),
        (73.5, 52.5, 45.0, 20.0)
    );
    p.validate().unwrap();
}

#[test]
fn toml_keys_parse_and_missing_ones_default() {
    let p: ActuationParams = toml::from_str(
        "field_mt = 8.0\nmax_current_a = 4.0\nsaturation = false\nfailed_coils = [3, 7]\n",
    )
    .unwrap();
    assert_eq!(p.field_mt, 8.0);
    assert_eq!(p.max_current_a, 4.0);
    assert!(!p.saturation);
    assert_eq!(p.failed_coils, vec![3, 7]);
    assert_eq!(p.mt_per_a, 1.5);
    assert_eq!(
        p.enabled_mask(),
        [true, true, false, true, true, true, false, true]
    );
    // Round trip.
    let back: ActuationParams = toml::from_str(&toml::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
    let empty: ActuationParams = toml::from_str("").unwrap();
    assert_eq!(empty, ActuationParams::default());
}

#[test]
fn unknown_keys_are_rejected_by_name() {
    let e = toml::from_str::<ActuationParams>("field_mT = 8.0\n").unwrap_err();
    assert!(e.to_string().contains("field_mT"), "{e}");
}

#[test]
fn every_bad_value_names_its_key() {
    let cases: Vec<(&str, ActuationParams)> = vec![
        (
            "field_mt",
            ActuationParams {
                field_mt: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "field_mt",
            ActuationParams {
                field_mt: 0.0,
                ..Default::default()
            },
        ),
        (
            "mt_per_a",
            ActuationParams {
                mt_per_a: -1.5,
                ..Default::default()
            },
        ),
        (
            "max_current_a",
            ActuationParams {
                max_current_a: f64::INFINITY,
                ..Default::default()
            },
        ),
        (
            "coil_tau_ms",
            ActuationParams {
                coil_tau_ms: -1.0,
                ..Default::default()
            },
        ),
        (
            "slew_a_per_ms",
            ActuationParams {
                slew_a_per_ms: 0.0,
                ..Default::default()
            },
        ),
        (
            "hysteresis_frac",
            ActuationParams {
                hysteresis_frac: -0.1,
                ..Default::default()
            },
        ),
        (
            "hysteresis_frac",
            ActuationParams {
                hysteresis_frac: 1.0,
                ..Default::default()
            },
        ),
        (
            "in_plane_face_mm",
            ActuationParams {
                in_plane_face_mm: 0.0,
                ..Default::default()
            },
        ),
        (
            "tilted_face_radius_mm",
            ActuationParams {
                tilted_face_radius_mm: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "tilt_deg",
            ActuationParams {
                tilt_deg: 90.0,
                ..Default::default()
            },
        ),
        (
            "dipole_setback_mm",
            ActuationParams {
                dipole_setback_mm: -20.0,
                ..Default::default()
            },
        ),
        (
            "failed_coils",
            ActuationParams {
                failed_coils: vec![0],
                ..Default::default()
            },
        ),
        (
            "failed_coils",
            ActuationParams {
                failed_coils: vec![9],
                ..Default::default()
            },
        ),
        (
            "failed_coils",
            ActuationParams {
                failed_coils: vec![2, 2],
                ..Default::default()
            },
        ),
    ];
    for (key, p) in cases {
        for err in [
            p.validate().unwrap_err(),
            CoilSystem::new(&p).unwrap_err(),
            CoilBank::new(&p).unwrap_err(),
        ] {
            match &err {
                ActuationError::InvalidParam { key: k, .. } => assert_eq!(*k, key, "{err}"),
                other => panic!("{key}: expected InvalidParam, got {other}"),
            }
            assert!(
                err.to_string().starts_with(&format!("actuation.{key}:")),
                "{err}"
            );
        }
    }
}

#[test]
fn zero_lag_is_allowed() {
    let p = ActuationParams {
        coil_tau_ms: 0.0,
        hysteresis_frac: 0.0,
        ..Default::default()
    };
    p.validate().unwrap();
    let mut bank = CoilBank::new(&p).unwrap();
    // Instant follow up to the slew limit of 0.5 A/ms.
    assert!((bank.step(&[0.4; 8], 1e-3).unwrap()[0] - 0.4).abs() < 0.01);
}
