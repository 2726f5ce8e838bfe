//! `doublet flutter FILE [--json] [--out DIR] [--no-files]`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use doublet::flutter::analyse;
use doublet::output::flutter::{table, to_json, write_files};
use doublet::scenario;

pub fn command(
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let scenario = scenario::load(file)?;
    let settings = scenario.flutter_settings()?;
    let case = scenario.flutter_case()?;
    let result =
        analyse(&case, settings, !json).with_context(|| scenario.file.display().to_string())?;
    super::warn(&result.warnings);
    let value = to_json(&scenario, &result);
    if !no_files {
        let dir = super::output_dir(out, &scenario.name);
        super::warn(&write_files(&dir, &scenario, &result)?);
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&value)?);
    } else {
        print!("{}", table(&scenario, &result));
    }
    Ok(())
}
