//! Running the built `doublet` binary from the tests.

use std::ffi::OsStr;
use std::process::Command;

/// Runs `doublet ARGS`; panics with its stderr unless it succeeds; returns its stdout.
pub fn doublet_ok<I, S>(args: I) -> String
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut command = Command::new(env!("CARGO_BIN_EXE_doublet"));
    command.args(args);
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
    assert!(
        output.status.success(),
        "{command:?} failed ({}):\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("UTF-8 output")
}
