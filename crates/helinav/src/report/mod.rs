//! What a scenario run leaves behind: the run folder ([`outputs`]), the plots ([`plots`]) and
//! the HTML replay ([`replay`]), the MCAP run log ([`mcap_log`]), shared by `simulate`, `compare` and `demo`.

pub mod bench;
pub mod legend;
pub mod mcap_log;
pub mod nav;
pub mod outputs;
pub mod pdf;
pub mod plots;
pub mod replay;
pub mod style;
pub mod summary;
pub mod ticks;

pub use nav::plot_navigation;
pub use outputs::{OutputDir, print_summary, write_run};
pub use plots::plot_runs;
