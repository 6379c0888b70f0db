//! Navigation (docs/design.md §3.9, §3.10): the supervisor that plans a verified global
//! trajectory from the map the camera has shown, tracks it, switches to the IAPF local planner
//! when a new obstacle blocks the path near ahead, replans globally (beside the loop) when it
//! blocks the path further ahead, rejoins, and ends at the goal or in a safe stop with a
//! reason.
//!
//! - [`mode`]: the state machine, a pure function of what each frame established;
//! - [`blockage`]: the blockage policy of the plan ahead (which clearance and horizon apply);
//! - [`local_path`]: the emergency's IAPF local path and its status;
//! - [`replan`]: global replans on a worker thread;
//! - [`global_plan`]: a trajectory as the follower's reference (path and speed profile);
//! - [`nav_loop`]: the loop itself, over the [`crate::rig::Rig`] boundary;
//! - [`record`]: plans, local paths, tracks and timings for figures and metrics;
//! - [`report`]: the loop's state each frame, for a rig that publishes it;

pub mod blockage;
pub mod global_plan;
pub mod local_path;
pub mod mode;
pub mod nav_loop;
pub mod record;
pub mod replan;
pub mod report;

pub use helinav_scenario::NavigationSpec;
pub use mode::{ModeMachine, NavMode};
pub use nav_loop::{NavError, NavOutcome, NavSettings, run_navigation};
pub use record::NavRecord;
pub use report::NavReport;
