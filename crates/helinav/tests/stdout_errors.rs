//! Standard output that cannot be written never makes `helinav` panic: a closed pipe ends it
//! quietly with status 141 (as a tool killed by SIGPIPE), a full device with a message and
//! status 1 (docs/reliability.md).

use std::process::{Command, Stdio};

fn helinav() -> Command {
    Command::new(env!("CARGO_BIN_EXE_helinav"))
}

/// Commands that print on standard output, with and without `--json`.
const PRINTING: &[&[&str]] = &[
    &["scenarios"],
    &["scenarios", "--defaults"],
    &["scenarios", "--show", "curve"],
    &["plan", "--help"],
];

#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    for args in PRINTING {
        // The reading end is closed before the program starts: its first write fails.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = helinav()
            .args(*args)
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        // clap's own help printing ignores a closed pipe (exit 0); everything else is 141.
        let code = o.status.code();
        assert!(
            code == Some(141) || (args.contains(&"--help") && code == Some(0)),
            "{args:?}: status {:?}, stderr {err}",
            o.status
        );
        assert!(
            err.is_empty() || args.contains(&"--help"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_full_device_is_reported_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("no /dev/full on this system: test not run");
        return;
    };
    for args in &PRINTING[..3] {
        let o = helinav()
            .args(*args)
            .stdout(Stdio::from(full.try_clone().unwrap()))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("cannot write to standard output"),
            "{args:?}: {err}"
        );
    }
}
