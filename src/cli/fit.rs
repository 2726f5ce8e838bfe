//! `doublet fit FILE [--json] [--out DIR] [--no-files]`.

use std::path::{Path, PathBuf};

use doublet::input;
use doublet::output::fit::{fit_json, header, table, write_files};

pub fn command(
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let case = input::load(file)?;
    case.check_row_names()?;
    // Only the GAF fit: `doublet fit` draws no wing, so no element pressures.
    let fit = case.fit_gaf(&case.gaf(&super::progress::Bars::default()))?;
    super::warn(&fit.warnings);
    let report = fit_json(&fit, header(&case));
    if !no_files {
        let dir = super::output_dir(out, &case.name);
        write_files(&dir, &fit, &report)?;
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{}", table(&fit, &case.name));
    }
    Ok(())
}
