//! Errors of the actuation crate.

/// Everything that can go wrong when configuring or driving the coils.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActuationError {
    /// A parameter of `[actuation]` is out of range; `key` is its scenario key.
    #[error("actuation.{key}: {reason}")]
    InvalidParam {
        /// The key, as written in a scenario file (without the `actuation.` prefix).
        key: &'static str,
        /// What is wrong with its value.
        reason: String,
    },
    /// The enabled coils cannot produce an arbitrary 3-D field at this position
    /// (their actuation matrix has rank < 3).
    #[error(
        "the enabled coils {enabled:?} cannot make a 3-D field (condition of M·Mᵀ: {ratio:.3e} \
         below {threshold:.1e})"
    )]
    RankDeficient {
        /// 1-based numbers of the coils still enabled.
        enabled: Vec<usize>,
        /// Smallest over largest eigenvalue of M·Mᵀ.
        ratio: f64,
        /// The threshold below which the field is declared not realisable.
        threshold: f64,
    },
    /// An input (position, field, current, time step) is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A time step is not strictly positive.
    #[error("time step {dt_s} s must be positive and finite")]
    BadTimeStep {
        /// The offending time step, s.
        dt_s: f64,
    },
}
