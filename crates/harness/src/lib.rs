//! helinav-harness: helinav on its digital twin (docs/design.md §1, §3.8, §5). Everything that
//! constructs a [`helinav_twin::Twin`], reads its truth or counts its contacts: a scenario run
//! end to end ([`run`]: the twin as the rig, the supervisor's loops, the truth-side metrics),
//! the twin as a [`helinav_supervisor::Rig`] ([`twin_rig`]), which obstacle a collision touched
//! ([`contact`]), random faults ([`random_faults`]) and their summaries ([`fault_summary`]).
#![warn(missing_docs)]

pub mod contact;
pub mod fault_summary;
pub mod random_faults;
pub mod run;
pub mod twin_nav;
pub mod twin_rig;

pub use helinav_supervisor::RunError;
pub use run::{RunOptions, RunResult, apply_options, run_scenario};
