//! Standard output that ends the program the conventional way when it cannot be written.

use std::io::{ErrorKind, Write};

/// Exit status of a program whose output pipe closed (128 + SIGPIPE).
pub const CLOSED_PIPE_STATUS: i32 = 141;

/// Writes `args` to standard output and flushes; on a closed pipe exits quietly with
/// [`CLOSED_PIPE_STATUS`], on another error exits 1 after saying so on standard error.
pub fn write_out(args: std::fmt::Arguments) {
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_fmt(args).and_then(|()| o.flush()) {
        if e.kind() == ErrorKind::BrokenPipe {
            std::process::exit(CLOSED_PIPE_STATUS);
        }
        let _ = writeln!(
            std::io::stderr(),
            "helinav: cannot write to standard output: {e}"
        );
        std::process::exit(1);
    }
}
