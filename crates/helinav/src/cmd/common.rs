//! What the scenario subcommands share besides their flags: loading a scenario, mapping run
//! errors to exit codes, and the exit status of a finished run.

use crate::error::CliError;
use helinav_harness::{RunError, RunResult};
use helinav_scenario::Scenario;
use std::path::Path;

/// Loads a scenario file (exit 2 on any problem, naming file, line and key).
pub fn load(path: &Path) -> Result<Scenario, CliError> {
    Scenario::load(path).map_err(CliError::bad)
}

/// Maps a run error to the CLI's exit codes.
pub fn run_err(e: RunError) -> CliError {
    match e {
        RunError::BadInput(m) => CliError::bad(m),
        RunError::Failed(m) => CliError::failed(m),
    }
}

/// Exit 1 when the task failed (collision, end not reached).
pub fn finish(r: &RunResult) -> Result<(), CliError> {
    match &r.outcome.metrics.failure {
        Some(f) => Err(CliError::failed(format!(
            "{} with {}: task failed: {f}",
            r.scenario.name, r.outcome.metrics.controller
        ))),
        None => Ok(()),
    }
}
