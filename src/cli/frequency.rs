//! `doublet frf FILE [--json] [--out DIR] [--no-files]` and `doublet psd ...`.

use std::path::{Path, PathBuf};

use doublet::input;
use doublet::output::frequency::{frf_json, frf_table, psd_json, psd_table, write_frf, write_psd};
use doublet::progress::{Progress, Silent};

pub fn frf(file: &Path, json: bool, out: Option<PathBuf>, no_files: bool) -> anyhow::Result<()> {
    let case = input::load(file)?;
    let bars = super::progress::Bars::default();
    let progress: &dyn Progress = if json { &Silent } else { &bars };
    let result = case.frequency_response(progress)?;
    super::warn(&result.warnings);
    if !no_files {
        let dir = super::output_dir(out, &case.name);
        super::warn(&write_frf(&dir, &case, &result)?);
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&frf_json(&case, &result))?);
    } else {
        print!("{}", frf_table(&result));
    }
    Ok(())
}

pub fn psd(file: &Path, json: bool, out: Option<PathBuf>, no_files: bool) -> anyhow::Result<()> {
    let case = input::load(file)?;
    let bars = super::progress::Bars::default();
    let progress: &dyn Progress = if json { &Silent } else { &bars };
    let result = case.turbulence_response(progress)?;
    super::warn(&result.warnings);
    if !no_files {
        let dir = super::output_dir(out, &case.name);
        super::warn(&write_psd(&dir, &case, &result)?);
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&psd_json(&case, &result))?);
    } else {
        print!("{}", psd_table(&case, &result));
    }
    Ok(())
}
