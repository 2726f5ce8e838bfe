//! `doublet frf FILE [--json] [--out DIR] [--no-files]` and `doublet psd ...`.

use std::path::{Path, PathBuf};

use doublet::files::OutputError;
use doublet::input;
use doublet::output::frequency::{frf_json, frf_table, psd_json, psd_table, write_frf, write_psd};
use doublet::pipeline::{Case, PipelineError};
use doublet::progress::{Progress, Silent};

/// What one report command does with a case: compute, write its files, print.
struct Report<R> {
    compute: fn(&Case, &dyn Progress) -> Result<R, PipelineError>,
    warnings: fn(&R) -> &[String],
    write: fn(&Path, &Case, &R) -> Result<Vec<String>, OutputError>,
    json: fn(&Case, &R) -> serde_json::Value,
    table: fn(&Case, &R) -> String,
}

fn run<R>(
    report: Report<R>,
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let case = input::load(file)?;
    let bars = super::progress::Bars::default();
    let progress: &dyn Progress = if json { &Silent } else { &bars };
    let result = (report.compute)(&case, progress)?;
    super::warn((report.warnings)(&result));
    if !no_files {
        let dir = super::output_dir(out, &case.name);
        super::warn(&(report.write)(&dir, &case, &result)?);
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&(report.json)(&case, &result))?);
    } else {
        print!("{}", (report.table)(&case, &result));
    }
    Ok(())
}

pub fn frf(file: &Path, json: bool, out: Option<PathBuf>, no_files: bool) -> anyhow::Result<()> {
    let report = Report {
        compute: |case, progress| case.frequency_response(progress),
        warnings: |r| &r.warnings,
        write: write_frf,
        json: frf_json,
        table: |_, r| frf_table(r),
    };
    run(report, file, json, out, no_files)
}

pub fn psd(file: &Path, json: bool, out: Option<PathBuf>, no_files: bool) -> anyhow::Result<()> {
    let report = Report {
        compute: |case, progress| case.turbulence_response(progress),
        warnings: |r| &r.warnings,
        write: write_psd,
        json: psd_json,
        table: psd_table,
    };
    run(report, file, json, out, no_files)
}
