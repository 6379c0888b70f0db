//! `helinav compare` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav compare`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav compare`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav compare` is not built yet"))
}
