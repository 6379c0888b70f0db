//! One sweep value as scenario overrides (`helinav compare --sweep KEY=V1,V2,...`), applied
//! through [`crate::overrides`] exactly like `helinav montecarlo --set`: to the scenario file's
//! TOML before it is decoded and validated, so an unknown key gets the nearest valid key and a
//! bad value names the key.
//!
//! `KEY` is any scenario key written as in a scenario file (`disturbance.scale`,
//! `actuation.true_gain_error`, `metrics.course_rotations`, ...), or the named sweep
//! `calibration`: the calibration error in per cent of gain (1σ), with the position error
//! scaled in proportion to the docs/physics.md defaults (3 % ↔ 0.5 mm: 20 % is 3.33 mm), so
//! that the whole rig is that many times worse calibrated.

use crate::overrides::{GridPoint, OverrideError};
use toml::Value;

/// The docs/physics.md calibration defaults the `calibration` sweep scales: 3 % of gain with
/// 0.5 mm of position.
pub const CALIBRATION_REFERENCE: (f64, f64) = (0.03, 0.5);

/// The name of the calibration sweep.
pub const CALIBRATION: &str = "calibration";

/// The overrides that set `key` to `value` (see the module docs). A value is a TOML number as
/// `--set` parses it (an integer stays an integer, so integer keys take it).
pub fn point(key: &str, value: &Value) -> Result<GridPoint, OverrideError> {
    let bad = |message: String| OverrideError {
        key: key.to_string(),
        message,
    };
    if key != CALIBRATION {
        return Ok(vec![(key.to_string(), value.clone())]);
    }
    let pct = match value {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        other => return Err(bad(format!("{other} is not a number of per cent"))),
    };
    if !(pct.is_finite() && pct >= 0.0) {
        return Err(bad(format!("{pct} % must be a finite number ≥ 0")));
    }
    let g = pct / 100.0;
    Ok(vec![
        ("actuation.true_gain_error".to_string(), Value::Float(g)),
        (
            "actuation.true_position_error_mm".to_string(),
            Value::Float(CALIBRATION_REFERENCE.1 * g / CALIBRATION_REFERENCE.0),
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overrides::scenario_with;
    use std::path::Path;

    const TEXT: &str = "name = \"s\"\n[task]\nstart = [150.0, 150.0]\n\
                        reference = { polyline = [[150.0, 150.0], [600.0, 150.0]] }\n";

    fn with(key: &str, v: Value) -> Result<crate::Scenario, String> {
        let p = point(key, &v).map_err(|e| e.to_string())?;
        scenario_with(TEXT, "s.toml", Path::new("."), &p).map_err(|e| e.to_string())
    }

    #[test]
    fn sets_keys_and_names_bad_ones() {
        let s = with("disturbance.scale", Value::Float(2.0)).unwrap();
        assert_eq!(s.disturbance.scale, 2.0);
        let s = with("metrics.course_rotations", Value::Integer(4)).unwrap();
        assert_eq!(s.metrics.course_rotations, 4);
        let s = with(CALIBRATION, Value::Integer(20)).unwrap();
        assert!((s.actuation.true_gain_error - 0.2).abs() < 1e-15);
        assert!((s.actuation.true_position_error_mm - 0.5 * 0.2 / 0.03).abs() < 1e-12);
        for (k, v, names) in [
            ("disturbance.nope", Value::Float(1.0), "disturbance.nope"),
            (
                "disturbance.scale",
                Value::Float(f64::NAN),
                "disturbance.scale",
            ),
            (
                "metrics.course_rotations",
                Value::Float(1.5),
                "course_rotations",
            ),
            (
                "metrics.course_rotations",
                Value::Integer(0),
                "course_rotations",
            ),
            (CALIBRATION, Value::Float(-1.0), CALIBRATION),
            (
                "actuation.true_gain_error",
                Value::Float(0.9),
                "true_gain_error",
            ),
        ] {
            let e = with(k, v).unwrap_err();
            assert!(e.contains(names), "{k}: {e}");
        }
    }
}
