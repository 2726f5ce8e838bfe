//! `tests/python/verify_mcap.py` (the official `mcap` Python package: CRCs, topics, schemas,
//! counts, log times, values against timeseries.csv and states.csv, the 3-D wing) on a `doublet run` of the bundled
//! scenario. Runs only when `DOUBLET_PYTHON` names a python with `mcap` installed (`.ci/run`
//! sets it); otherwise it says clearly that it was skipped.

use std::io::Write as _;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use doublet::run::{simulate, write_files};
use doublet::scenario;

#[test]
fn python_mcap_reader_accepts_run_mcap() {
    let Some(python) = std::env::var_os("DOUBLET_PYTHON").filter(|p| !p.is_empty()) else {
        // Straight to the stderr handle: libtest captures print!/eprint! of passing tests, so
        // the skip is visible in a plain `cargo test` run.
        let _ = std::io::stderr().write_all(
            b"SKIPPED: mcap_python: DOUBLET_PYTHON is not set (a python with `pip install mcap`); \
              tests/python/verify_mcap.py was NOT run\n",
        );
        return;
    };
    let s = scenario::load(std::path::Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let result = simulate(&s, false, &AtomicBool::new(false)).unwrap();
    let dir = std::env::temp_dir().join(format!("doublet_mcap_python_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    write_files(&dir, &s, &result).unwrap();
    let out = Command::new(&python)
        .arg("tests/python/verify_mcap.py")
        .arg(dir.join("run.mcap"))
        .arg(dir.join("timeseries.csv"))
        .arg(dir.join("states.csv"))
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run DOUBLET_PYTHON={}: {e}",
                python.to_string_lossy()
            )
        });
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "verify_mcap.py failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    assert!(stdout.contains("verify_mcap: OK"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}
