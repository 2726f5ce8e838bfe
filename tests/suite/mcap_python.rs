//! `tests/python/verify_mcap.py` (the official `mcap` Python package: CRCs, topics, schemas,
//! counts, log times, values against timeseries.csv and states.csv, the 3-D wing) on a
//! `doublet run` of the bundled scenario. Runs only when `DOUBLET_PYTHON` names a python with `mcap` installed (`.ci/run`
//! sets it); otherwise it says clearly that it was skipped.

use std::process::Command;
use std::sync::atomic::AtomicBool;

use doublet::input;
use doublet::output::run::write_files;
use doublet::progress::Silent;

use crate::common::external::{run_checked, tool_or_skip};

#[test]
fn python_mcap_reader_accepts_run_mcap() {
    let Some(python) = tool_or_skip(
        "DOUBLET_PYTHON",
        "mcap_python",
        "a python with `pip install mcap`: tests/python/verify_mcap.py",
    ) else {
        return;
    };
    let s = input::load(std::path::Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let dir = std::env::temp_dir().join(format!("doublet_mcap_python_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    write_files(&dir, &s, &result).unwrap();
    run_checked(
        Command::new(&python)
            .arg("tests/python/verify_mcap.py")
            .arg(dir.join("run.mcap"))
            .arg(dir.join("timeseries.csv"))
            .arg(dir.join("states.csv")),
        "verify_mcap.py",
        "verify_mcap: OK",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
