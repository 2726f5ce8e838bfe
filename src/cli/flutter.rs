//! `doublet flutter FILE [--json] [--out DIR] [--no-files]`.

use std::path::{Path, PathBuf};

use doublet::flutter::analyse;
use doublet::input;
use doublet::output::flutter::{table, to_json, write_files};
use doublet::progress::{Progress, Silent};

pub fn command(
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let case = input::load(file)?;
    let settings = case.flutter_settings()?;
    let bars = super::progress::Bars::default();
    let progress: &dyn Progress = if json { &Silent } else { &bars };
    let result = analyse(&case.flutter_case()?, settings, progress)
        .map_err(|e| anyhow::anyhow!("{}: {e}", case.file.display()))?;
    super::warn(&result.warnings);
    let value = to_json(&case, &result);
    if !no_files {
        let dir = super::output_dir(out, &case.name);
        super::warn(&write_files(&dir, &case, &result)?);
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&value)?);
    } else {
        print!("{}", table(&case, &result));
    }
    Ok(())
}
