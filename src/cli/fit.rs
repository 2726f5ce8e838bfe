//! `doublet fit FILE [--json] [--out DIR] [--no-files]`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use doublet::output::fit::{check_row_names, fit_json, header, table, write_files};
use doublet::rfa::Samples;
use doublet::scenario;

pub fn command(
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let scenario = scenario::load(file)?;
    check_row_names(&scenario, file)?;
    let ks = scenario.rfa.k_samples();
    let table_data = doublet::aero::gaf::sweep(&scenario.model, &ks, true);
    let samples = Samples::from_gaf(&table_data);
    let fit = doublet::rfa::fit(&samples, &scenario.rfa)
        .with_context(|| format!("{}", file.display()))?;
    super::warn(&fit.warnings);
    let report = fit_json(&fit, header(&scenario));
    if !no_files {
        let dir = super::output_dir(out, &scenario.name);
        write_files(&dir, &fit, &report)?;
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{}", table(&fit, &scenario.name));
    }
    Ok(())
}
