//! The binary's error type: every failure maps to an exit code of docs/design.md §5.

use std::fmt;

/// A command's failure.
#[derive(Debug)]
pub enum CliError {
    /// The task failed (no path, goal not reached, collision): exit 1.
    Failed(String),
    /// Bad input (unreadable or invalid file, bad argument), naming the file, key or line: exit 2.
    BadInput(String),
}

impl CliError {
    /// The process exit code.
    pub fn code(&self) -> u8 {
        match self {
            CliError::Failed(_) => 1,
            CliError::BadInput(_) => 2,
        }
    }

    /// Bad input.
    pub fn bad(msg: impl fmt::Display) -> Self {
        CliError::BadInput(msg.to_string())
    }

    /// Task failure.
    pub fn failed(msg: impl fmt::Display) -> Self {
        CliError::Failed(msg.to_string())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Failed(m) | CliError::BadInput(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CliError {}

/// Output files could not be written: that is the environment, reported as a task failure.
impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Failed(format!("I/O error: {e}"))
    }
}
