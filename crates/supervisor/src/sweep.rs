//! One scenario key set to a number, for sweeps (`helinav compare --sweep KEY=V1,V2,...`).
//!
//! `KEY` is any numeric scenario key written as in a scenario file (`disturbance.scale`,
//! `actuation.true_gain_error`, `metrics.course_rotations`, ...), or the named sweep
//! `calibration`: the calibration error in per cent of gain (1σ), with the position error
//! scaled in proportion to the docs/physics.md defaults (3 % ↔ 0.5 mm: 20 % is 3.33 mm), so
//! that the whole rig is that many times worse calibrated. The scenario is re-validated; every
//! error names the key.

use crate::scenario::Scenario;
use helinav_core::params::ParamError;

/// The docs/physics.md calibration defaults the `calibration` sweep scales: 3 % of gain with
/// 0.5 mm of position.
pub const CALIBRATION_REFERENCE: (f64, f64) = (0.03, 0.5);

/// `sc` with `key` set to `value` (see the module docs), validated.
pub fn with_key(sc: &Scenario, key: &str, value: f64) -> Result<Scenario, ParamError> {
    if !value.is_finite() {
        return Err(ParamError::new(
            key,
            format!("{value} is not a finite number"),
        ));
    }
    if key == "calibration" {
        if value < 0.0 {
            return Err(ParamError::new(key, format!("{value} % must be ≥ 0")));
        }
        let mut s = sc.clone();
        let g = value / 100.0;
        s.actuation.true_gain_error = g;
        s.actuation.true_position_error_mm = CALIBRATION_REFERENCE.1 * g / CALIBRATION_REFERENCE.0;
        s.validate()?;
        return Ok(s);
    }
    let mut doc = toml::Value::try_from(sc).map_err(|e| ParamError::new(key, e.to_string()))?;
    let mut slot = &mut doc;
    for part in key.split('.') {
        slot = slot
            .as_table_mut()
            .and_then(|t| t.get_mut(part))
            .ok_or_else(|| ParamError::new(key, "no such numeric scenario key"))?;
    }
    *slot = match slot {
        toml::Value::Float(_) => toml::Value::Float(value),
        toml::Value::Integer(_) if value.fract() == 0.0 && value.abs() < 9.0e15 => {
            toml::Value::Integer(value as i64)
        }
        toml::Value::Integer(_) => {
            return Err(ParamError::new(
                key,
                format!("must be a whole number, got {value}"),
            ));
        }
        _ => return Err(ParamError::new(key, "is not a numeric key")),
    };
    let mut s: Scenario = doc
        .try_into()
        .map_err(|e: toml::de::Error| ParamError::new(key, e.message().trim().to_string()))?;
    s.base_dir = sc.base_dir.clone();
    s.validate()?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_keys_and_names_bad_ones() {
        let sc = Scenario {
            task: crate::scenario::TaskSpec {
                reference: Some(crate::scenario::ReferenceSpec::Polyline(vec![
                    [150.0, 150.0],
                    [600.0, 150.0],
                ])),
                ..Default::default()
            },
            ..Default::default()
        };
        sc.validate().unwrap();
        let s = with_key(&sc, "disturbance.scale", 2.0).unwrap();
        assert_eq!(s.disturbance.scale, 2.0);
        assert_eq!(
            Scenario {
                disturbance: sc.disturbance,
                ..s.clone()
            },
            sc
        );
        let s = with_key(&sc, "metrics.course_rotations", 4.0).unwrap();
        assert_eq!(s.metrics.course_rotations, 4);
        let s = with_key(&sc, "calibration", 20.0).unwrap();
        assert!((s.actuation.true_gain_error - 0.2).abs() < 1e-15);
        assert!((s.actuation.true_position_error_mm - 0.5 * 0.2 / 0.03).abs() < 1e-12);
        for (k, v) in [
            ("disturbance.nope", 1.0),
            ("disturbance.scale", f64::NAN),
            ("metrics.course_rotations", 1.5),
            ("metrics.course_rotations", 0.0),
            ("name", 1.0),
            ("calibration", -1.0),
            ("actuation.true_gain_error", 0.9),
        ] {
            let e = with_key(&sc, k, v).unwrap_err();
            assert!(
                e.key.contains(k.split('.').next_back().unwrap()),
                "{k}: {e}"
            );
        }
    }
}
