//! `doublet export FILE --format json|npz|mat [--out DIR] [--reduce ..]`.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use doublet::export::{Export, Format, parse_reduction};
use doublet::scenario;

pub fn command(
    file: &Path,
    format: &str,
    out: Option<PathBuf>,
    reduce: Option<&str>,
    order: Option<i64>,
    band: Option<f64>,
) -> anyhow::Result<()> {
    // The options are checked before the (slower) model build.
    let format = Format::parse(format).map_err(anyhow::Error::msg)?;
    let method = parse_reduction(reduce, order, band).map_err(anyhow::Error::msg)?;
    let scenario = scenario::load(file)?;
    let export = Export::build(&scenario, method, true)?;
    super::warn(&export.fit.warnings);
    let dir = super::output_dir(out, &scenario.name);
    let path = export.write(&dir, &scenario, format)?;
    // A closed stdout (e.g. piped into `head`) is not an error: the file is written.
    let _ = std::io::stdout().write_all(export.summary(&scenario, &path).as_bytes());
    Ok(())
}
