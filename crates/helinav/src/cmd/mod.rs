//! One module per subcommand.

pub mod batch;
pub mod bench;
pub mod common;
pub mod compare;
pub mod compare_seeds;
pub mod demo;
pub mod figures;
pub mod flags;
pub mod gridbench;
pub mod locate;
pub mod merge;
pub mod montecarlo;
pub mod plan;
pub mod scenario_keys;
pub mod scenarios;
pub mod simulate;
