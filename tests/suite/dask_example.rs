//! The dask example (`examples/dask/run_cases.py`): the cases of the bundled gust-length sweep
//! (and of a `[sweep.grid]` of gradients and signs) mapped to 2 `dask.distributed` worker
//! processes (a LocalCluster) with the Python package,
//! their peaks gathered into `envelope.csv`, which must equal the CLI sweep's
//! `sweep_summary.csv` byte for byte (same cases, same library, same number format). Runs only
//! when `DOUBLET_PYTHON` names a python with numpy, dask[distributed] and the package
//! (`.ci/run` installs them); otherwise it says clearly that it was skipped.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::external::{run_checked, tool_or_skip};
use crate::common::{Scenario, doublet_ok};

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
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dask_example_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The script's envelope and the CLI sweep's summary of one scenario, in `dir/<tag>_*`.
    let envelope_and_summary = |scenario: &Path, tag: &str, says: &str| {
        let printed = run_checked(
            Command::new(&python)
                .arg(manifest.join("examples/dask/run_cases.py"))
                .arg(scenario)
                .args(["--workers", "2", "--out"])
                .arg(dir.join(format!("{tag}_dask"))),
            "examples/dask/run_cases.py",
            says,
        );
        assert!(printed.contains("wrote"), "{printed}");
        doublet_ok([
            "run".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            dir.join(format!("{tag}_cli")).as_os_str(),
        ]);
        let read = |p: PathBuf| std::fs::read_to_string(p).unwrap();
        (
            read(dir.join(format!("{tag}_dask/envelope.csv"))),
            read(dir.join(format!("{tag}_cli/sweep_summary.csv"))),
        )
    };

    let sweep = manifest.join("scenarios/section_gust_length_sweep.toml");
    let (dask, cli) = envelope_and_summary(
        &sweep,
        "sweep",
        "run_cases: 6 cases of gust.gradient on 2 worker(s)",
    );
    assert_eq!(dask.lines().count(), 7, "{dask}");
    assert_eq!(dask, cli, "envelope.csv differs from sweep_summary.csv");

    // A load-case matrix ([sweep.grid]: 2 gradients x 2 signs) the same way.
    let grid = Scenario::bundled("section_gust_length_sweep")
        .remove("sweep")
        .add_table(
            "sweep",
            "[grid]\n\"gust.gradient\" = [9, 60]\n\"gust.sign\" = [1, -1]",
        )
        .write(&dir);
    let (dask, cli) = envelope_and_summary(
        &grid,
        "grid",
        "run_cases: 4 cases of gust.gradient,gust.sign on 2 worker(s)",
    );
    assert_eq!(dask.lines().count(), 5, "{dask}");
    assert_eq!(
        dask, cli,
        "grid: envelope.csv differs from sweep_summary.csv"
    );
}
