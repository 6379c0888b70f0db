//! Errors of the vision stage.

use std::path::PathBuf;

/// Why a vision operation could not be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VisionError {
    /// A parameter of [`crate::VisionParams`] is invalid; `key` names it as a scenario file
    /// spells it (`vision.KEY`; the supervisor adds the `vision.` prefix).
    #[error("invalid vision parameter `{key}`: {reason}")]
    InvalidParam {
        /// The parameter's name.
        key: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// An image file could not be read or decoded.
    #[error("{}: {reason}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Image bytes (not from a named file) could not be decoded.
    #[error("cannot decode image: {0}")]
    Decode(String),
    /// The frame is unusable (inconsistent window, no background, mostly dark, ...).
    #[error("corrupt frame: {0}")]
    Corrupt(String),
}
