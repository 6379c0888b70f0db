//! `helinav simulate` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav simulate`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav simulate` is not built yet"))
}
