//! helinav-supervisor: scenario files and the navigation supervisor that closes the loop through
//! a [`helinav_core::Plant`] (docs/design.md §1, §3.9, §4, §5).
#![warn(missing_docs)]

pub mod array_lengths;
pub mod scenario;
pub mod suggest;
pub mod toml_lines;

pub use scenario::{Scenario, ScenarioError};
pub mod capture_log;
pub mod coil_monitor;
pub mod contact;
pub mod fault_summary;
pub mod follow;
pub mod frame_steps;
pub mod geometry;
pub mod heading_floor;
pub mod log;
pub mod metrics;
pub mod metrics_spec;
pub mod navigate;
pub mod overrides;
pub mod random_faults;
pub mod randomize;
pub mod reactions;
pub mod run;
pub mod sweep;
pub mod tracking;
pub mod twin_rig;

pub use run::{RunError, RunOptions, RunResult, run_scenario};
