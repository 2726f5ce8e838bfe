//! Running the official readers and design tools of the verification tests (Python's `mcap`,
//! rerun-sdk, numpy/scipy, python-control; node's @mcap/core), named by environment variables
//! that `.ci/run` sets.

use std::ffi::OsString;
use std::io::Write as _;
use std::process::Command;

/// The value of `var`, or `None` after saying on stderr that `test` was skipped and what the
/// variable should name. Straight to the stderr handle: libtest captures print!/eprint! of
/// passing tests, so the skip shows in a plain `cargo test` run.
pub fn tool_or_skip(var: &str, test: &str, needs: &str) -> Option<OsString> {
    let value = std::env::var_os(var).filter(|p| !p.is_empty());
    if value.is_none() {
        let _ = std::io::stderr().write_all(
            format!("SKIPPED: {test}: {var} is not set ({needs}); it was NOT run\n").as_bytes(),
        );
    }
    value
}

/// Runs `command`, prints its output and panics with both streams unless it succeeded and its
/// standard output holds `ok_marker`; returns stdout followed by stderr.
pub fn run_checked(command: &mut Command, what: &str, ok_marker: &str) -> String {
    let out = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {what} ({:?}): {e}", command.get_program()));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains(ok_marker) || stderr.contains(ok_marker),
        "{what}: no `{ok_marker}` in\n{stdout}\n{stderr}"
    );
    format!("{stdout}{stderr}")
}
