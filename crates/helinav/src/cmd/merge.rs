//! `helinav merge DIR... [--json]` (docs/cluster.md): the partial results of the shards of one
//! `helinav montecarlo --shard K/N --out DIR` batch combined into the summary the same
//! `montecarlo` gives in one process (the same summary function over the same per-seed rows:
//! field for field equal, wall-clock timings aside).
//!
//! Exit 2 naming the file when the shards do not form one complete batch (a shard missing or
//! twice, a seed twice, another scenario hash or other parameters); exit 1 when any run failed,
//! as `montecarlo`.

use crate::cmd::batch::read_partials;
use crate::cmd::montecarlo::report;
use crate::error::CliError;
use std::path::PathBuf;

/// Arguments of `helinav merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folders holding `shard-K-of-N.json` files (or the files themselves).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Print the summary as one JSON document on stdout (as `montecarlo --json`).
    #[arg(long)]
    pub json: bool,
}

/// Runs `helinav merge`.
pub fn run(args: Args) -> Result<(), CliError> {
    let (scenario, points, rows) = read_partials(&args.dirs)?;
    report(&scenario, &points, &rows, args.json)
}
