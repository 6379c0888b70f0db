//! Parameter checking shared by every crate: [`ParamError`] names the scenario key
//! (`section.key`) and the problem, and the `check_*` helpers test one value against its
//! allowed range (docs/design.md: bad input is an error naming the key, never a panic).

/// Why a parameter set is not valid: names the scenario key (`section.key`) and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct ParamError {
    /// The scenario key, e.g. `robot.length_um`.
    pub key: String,
    /// What is wrong with its value.
    pub message: String,
}

impl ParamError {
    /// A new error for `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Checks that `value` is finite and within `[lo, hi]` (use ±∞ for an open side), naming `key`.
pub fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::new(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value < lo || value > hi {
        return Err(ParamError::new(
            key,
            format!("must be in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(())
}

/// Checks that `value` is finite and strictly positive, naming `key`.
pub fn check_positive(key: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ParamError::new(
            key,
            format!("must be a finite number > 0, got {value}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_check_names_the_key_and_rejects_non_finite_and_outside() {
        assert!(check_range("a.b", 1.0, 0.0, 1.0).is_ok());
        assert!(check_range("a.b", 0.0, 0.0, f64::INFINITY).is_ok());
        for v in [f64::NAN, f64::INFINITY, -1e-12, 1.0 + 1e-12] {
            let e = check_range("a.b", v, 0.0, 1.0).unwrap_err();
            assert_eq!(e.key, "a.b");
            assert!(e.to_string().starts_with("a.b: "), "{e}");
        }
    }

    #[test]
    fn positive_check_rejects_zero_negative_and_non_finite() {
        assert!(check_positive("x.y", 1e-300).is_ok());
        for v in [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = check_positive("x.y", v).unwrap_err();
            assert_eq!(e.key, "x.y");
            assert!(e.message.contains("> 0"), "{e}");
        }
    }
}
