//! The dask example (`examples/dask/run_cases.py`): the cases of the bundled gust-length sweep
//! (and of a `[sweep.grid]` of gradients and signs) mapped to 2 `dask.distributed` worker
//! processes (a LocalCluster) with the Python package,
//! their peaks gathered into `envelope.csv`, which must equal the CLI sweep's
//! `sweep_summary.csv` byte for byte (same cases, same library, same number format). Runs only
//! when `DOUBLET_PYTHON` names a python with numpy, dask[distributed] and the package
//! (`.ci/run` installs them); otherwise it says clearly that it was skipped.

use std::path::PathBuf;
use std::process::Command;

use crate::common::external::{run_checked, tool_or_skip};

#[test]
fn dask_envelope_equals_the_cli_sweep_summary() {
    let Some(python) = tool_or_skip(
        "DOUBLET_PYTHON",
        "dask_example",
        "a python with numpy, dask[distributed] and the package (pip install ./python)",
    ) else {
        return;
    };
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scenario = manifest.join("scenarios/section_gust_length_sweep.toml");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dask_example_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let printed = run_checked(
        Command::new(&python)
            .arg(manifest.join("examples/dask/run_cases.py"))
            .arg(&scenario)
            .args(["--workers", "2", "--out"])
            .arg(dir.join("dask")),
        "examples/dask/run_cases.py",
        "run_cases: 6 cases of gust.gradient on 2 worker(s)",
    );
    assert!(printed.contains("wrote"), "{printed}");
    run_checked(
        Command::new(env!("CARGO_BIN_EXE_doublet"))
            .arg("run")
            .arg(&scenario)
            .arg("--out")
            .arg(dir.join("cli")),
        "doublet run (sweep)",
        "wrote",
    );
    let dask = std::fs::read_to_string(dir.join("dask/envelope.csv")).unwrap();
    let cli = std::fs::read_to_string(dir.join("cli/sweep_summary.csv")).unwrap();
    assert_eq!(dask.lines().count(), 7, "{dask}");
    assert_eq!(dask, cli, "envelope.csv differs from sweep_summary.csv");

    // A load-case matrix ([sweep.grid]: 2 gradients x 2 signs) the same way.
    let grid = crate::common::Scenario::bundled("section_gust_length_sweep")
        .remove("sweep")
        .add_table(
            "sweep",
            "[grid]\n\"gust.gradient\" = [9, 60]\n\"gust.sign\" = [1, -1]",
        )
        .write(&dir);
    run_checked(
        Command::new(&python)
            .arg(manifest.join("examples/dask/run_cases.py"))
            .arg(&grid)
            .args(["--workers", "2", "--out"])
            .arg(dir.join("dask_grid")),
        "examples/dask/run_cases.py (grid)",
        "run_cases: 4 cases of gust.gradient,gust.sign on 2 worker(s)",
    );
    run_checked(
        Command::new(env!("CARGO_BIN_EXE_doublet"))
            .arg("run")
            .arg(&grid)
            .arg("--out")
            .arg(dir.join("cli_grid")),
        "doublet run (grid)",
        "wrote",
    );
    let dask = std::fs::read_to_string(dir.join("dask_grid/envelope.csv")).unwrap();
    let cli = std::fs::read_to_string(dir.join("cli_grid/sweep_summary.csv")).unwrap();
    assert_eq!(dask.lines().count(), 5, "{dask}");
    assert_eq!(
        dask, cli,
        "grid: envelope.csv differs from sweep_summary.csv"
    );
}
