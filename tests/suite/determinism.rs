//! The same scenario run twice gives byte-identical model.json and timeseries.csv (the
//! parallel GAF sweep and the Clarabel fits must not depend on thread scheduling), also
//! under seeded turbulence.

use std::path::PathBuf;
use std::process::Command;

use crate::common::Scenario;

fn run(scenario: &str, tag: &str) -> PathBuf {
    let out =
        std::env::temp_dir().join(format!("doublet-determinism-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args(["run", scenario, "--out"])
        .arg(&out)
        .output()
        .expect("doublet runs");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    out
}

fn same_files(scenario: &str, name: &str) {
    let (a, b) = (
        run(scenario, &format!("{name}-a")),
        run(scenario, &format!("{name}-b")),
    );
    for file in ["model.json", "timeseries.csv"] {
        let (x, y) = (
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
        );
        assert!(!x.is_empty());
        assert!(x == y, "{scenario}: {file} differs between two runs");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_gust_run_is_reproducible() {
    same_files("scenarios/bact_section_gust.toml", "gust");
}

#[test]
fn a_turbulence_run_is_reproducible() {
    let dir = std::env::temp_dir().join(format!("doublet-determinism-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = Scenario::bundled("bact_section_gust")
        .remove("gust")
        .add_table("gust", "kind = \"dryden\"\nintensity = 1.5\nseed = 7")
        .named("turbulent")
        .write(&dir);
    same_files(path.to_str().unwrap(), "turbulence");
}
