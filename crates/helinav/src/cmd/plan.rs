//! `helinav plan` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav plan`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav plan`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav plan` is not built yet"))
}
