//! helinav-scenario: scenario files (docs/design.md §4). One TOML file describes one run; this
//! crate holds its schema (every section, its defaults and checks, with errors that name the
//! file, the line and the key), the `--set KEY=VALUE` grammar, the `[randomize]` draws and the
//! sweeps built from them. Both sides of the `Plant` boundary read it: the supervisor's loops
//! (`helinav-supervisor`) and the digital-twin harness (`helinav-harness`); it links neither.
#![warn(missing_docs)]

pub mod array_lengths;
pub mod metrics_spec;
pub mod navigation;
pub mod overrides;
pub mod randomize;
pub mod scenario;
pub mod suggest;
pub mod sweep;
pub mod toml_lines;

pub use navigation::NavigationSpec;
pub use scenario::{Scenario, ScenarioError};
