//! Files of the tests: fresh temporary folders and the readers of what the runs write.

use std::path::{Path, PathBuf};

use serde_json::Value;

/// A fresh, empty folder `<temp>/doublet_<subject>_<tag>_<pid>` (distinct per test module and
/// test, as they run in one process).
pub fn temp_dir(subject: &str, tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("doublet_{subject}_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// A JSON file, panicking with its path on a read or parse error.
pub fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A numeric CSV (timeseries.csv, states.csv) as (header, rows); blank lines are skipped.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_else(|| panic!("{}: no header", path.display()))
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            l.split(',')
                .map(|v| {
                    v.parse::<f64>()
                        .unwrap_or_else(|e| panic!("{}: {v}: {e}", path.display()))
                })
                .collect()
        })
        .collect();
    (header, rows)
}
