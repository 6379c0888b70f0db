//! helinav-supervisor: scenario files and the navigation supervisor that closes the loop through
//! a [`helinav_core::Plant`] (docs/design.md §1, §3.9, §4, §5).
#![warn(missing_docs)]

pub mod scenario;
pub mod toml_lines;

pub use scenario::{Scenario, ScenarioError};
pub mod contact;
pub mod follow;
pub mod frame_steps;
pub mod geometry;
pub mod log;
pub mod metrics;
pub mod navigate;
pub mod randomize;
pub mod run;
pub mod twin_rig;

pub use run::{RunError, RunOptions, RunResult, run_scenario};
