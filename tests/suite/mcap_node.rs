//! `tests/js/verify_mcap.mjs` (npm's `@mcap/core` McapIndexedReader, zstd chunks through
//! `fzstd`: summary, statistics, CRCs, topics, schemas, counts, log times, every /structure
//! /loads /gust /control value exactly equal to timeseries.csv) on a `doublet run` of the
//! bundled scenario. Runs only when `DOUBLET_NODE_MODULES` names a node_modules folder made by
//! `npm ci` from tests/js/package-lock.json (`.ci/run` makes it when npm is on PATH); otherwise
//! it says clearly that it was skipped. The script loads the packages from that folder by
//! absolute path (ESM ignores NODE_PATH).

use std::path::Path;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use doublet::input;
use doublet::output::run::write_files;
use doublet::progress::Silent;

use crate::common::external::{run_checked, tool_or_skip};

#[test]
fn node_mcap_reader_accepts_run_mcap() {
    let Some(modules) = tool_or_skip(
        "DOUBLET_NODE_MODULES",
        "mcap_node",
        "a node_modules folder from `npm ci` in tests/js: tests/js/verify_mcap.mjs",
    ) else {
        return;
    };
    let modules = std::fs::canonicalize(&modules).unwrap_or_else(|e| {
        panic!(
            "DOUBLET_NODE_MODULES={}: {e}",
            Path::new(&modules).display()
        )
    });
    for package in ["@mcap/core", "fzstd"] {
        assert!(
            modules.join(package).join("package.json").is_file(),
            "DOUBLET_NODE_MODULES={} holds no {package} (npm ci from tests/js/package-lock.json)",
            modules.display()
        );
    }
    let s = input::load(Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let dir = std::env::temp_dir().join(format!("doublet_mcap_node_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    write_files(&dir, &s, &result).unwrap();
    run_checked(
        Command::new("node")
            .arg("tests/js/verify_mcap.mjs")
            .arg(dir.join("run.mcap"))
            .arg(dir.join("timeseries.csv"))
            .env("DOUBLET_NODE_MODULES", &modules),
        "verify_mcap.mjs",
        "verify_mcap.mjs: OK",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
