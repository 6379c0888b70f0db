//! `helinav locate` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav locate`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav locate`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav locate` is not built yet"))
}
