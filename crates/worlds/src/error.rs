//! Why a world could not be generated or checked.

/// A generator or oracle error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// A grade outside `0..=MAX_GRADE`.
    #[error("grade {0} does not exist (grades are 0..={max})", max = crate::grade::MAX_GRADE)]
    BadGrade(u8),
    /// A setting is out of range (names it).
    #[error("{0}")]
    BadSetting(String),
    /// Every draw of the seed was infeasible or invalid.
    #[error("grade {grade}, seed {seed}: no feasible world in {draws} draws (last: {last})")]
    NoFeasibleWorld {
        /// The grade asked for.
        grade: u8,
        /// The seed asked for.
        seed: u64,
        /// Draws tried.
        draws: u32,
        /// Why the last draw was rejected.
        last: String,
    },
    /// The world could not be written as TOML.
    #[error("world TOML: {0}")]
    Toml(String),
}
