//! Errors of the grid readers and grid constructors.

/// Why a grid could not be built or read. Every file error names the file, and the line when
/// the content is malformed.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// Path of the file.
        file: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file's content is malformed at `line` (1-based; 0 when the whole file is at fault).
    #[error("{file}:{line}: {msg}")]
    Parse {
        /// Path of the file, or `<text>` for in-memory input.
        file: String,
        /// 1-based line number (0 = the file as a whole).
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// An image could not be decoded or has an unsupported format.
    #[error("{file}: {msg}")]
    Image {
        /// Path of the image.
        file: String,
        /// What is wrong.
        msg: String,
    },
    /// An argument (size, threshold, shape) is invalid.
    #[error("{0}")]
    BadArgument(String),
}

impl GridError {
    pub(crate) fn parse(file: &str, line: usize, msg: impl Into<String>) -> Self {
        GridError::Parse {
            file: file.to_string(),
            line,
            msg: msg.into(),
        }
    }
}
