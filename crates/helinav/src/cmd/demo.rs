//! `helinav demo` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav demo`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav demo`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav demo` is not built yet"))
}
