//! `helinav scenarios` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav scenarios`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav scenarios`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav scenarios` is not built yet"))
}
