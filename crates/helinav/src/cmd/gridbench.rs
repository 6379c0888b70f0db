//! `helinav gridbench` (SPEC.md §5). Not built yet: its issue replaces this module.

use crate::error::CliError;

/// Arguments of `helinav gridbench`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `helinav gridbench`.
pub fn run(_args: Args) -> Result<(), CliError> {
    Err(CliError::failed("`helinav gridbench` is not built yet"))
}
