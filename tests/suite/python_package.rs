//! The Python package (`python/`, `import doublet`): `tests/python/test_package.py` under
//! pytest, in the python `DOUBLET_PYTHON` names with the package installed (`.ci/run` does
//! `pip install ./python` into its venv). It compares every call with the binary's output on
//! the same scenario (state space to 1e-12, run samples, fit, flutter, aero), the exceptions,
//! `to_control()` names, the GIL released during a run and Ctrl-C interrupting one. Without
//! `DOUBLET_PYTHON` it says clearly that it was skipped; with it but without the package it
//! fails, naming the install command.

use std::path::PathBuf;
use std::process::Command;

use crate::common::external::{run_checked, tool_or_skip};

#[test]
fn python_package_matches_the_cli() {
    let Some(python) = tool_or_skip(
        "DOUBLET_PYTHON",
        "python_package",
        "a python with pytest and the package: pip install ./python",
    ) else {
        return;
    };
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let import = Command::new(&python)
        .args(["-c", "import doublet, pytest"])
        .output()
        .expect("run DOUBLET_PYTHON");
    assert!(
        import.status.success(),
        "DOUBLET_PYTHON cannot import doublet and pytest ({}); install them with \
         `$DOUBLET_PYTHON -m pip install ./python pytest`",
        String::from_utf8_lossy(&import.stderr)
    );
    run_checked(
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(manifest.join("tests/python/test_package.py"))
            .env("DOUBLET", env!("CARGO_BIN_EXE_doublet"))
            .current_dir(&manifest),
        "pytest tests/python/test_package.py",
        " passed",
    );
}
