//! `doublet export FILE --format json|npz|mat [--out DIR] [--reduce balanced|modal ..]`.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::bail;
use doublet::export::{Export, Truncation};
use doublet::input;
use doublet::output::export::Format;

/// `--format`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum FormatArg {
    /// model.json, as `doublet run` writes it.
    Json,
    /// model.npz (numpy).
    Npz,
    /// model.mat (MATLAB level 5).
    Mat,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Format {
        match f {
            FormatArg::Json => Format::Json,
            FormatArg::Npz => Format::Npz,
            FormatArg::Mat => Format::Mat,
        }
    }
}

/// `--reduce`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReduceArg {
    /// Balanced truncation to `--order N` states (A must be stable).
    Balanced,
    /// Modal truncation: the eigenmodes with |λ| <= `--band` rad/s.
    Modal,
}

/// The reduction of `--reduce`, `--order` and `--band` (the order's upper limit, the model's
/// number of states, is checked by the reduction itself).
pub fn truncation(
    reduce: Option<ReduceArg>,
    order: Option<i64>,
    band: Option<f64>,
) -> anyhow::Result<Option<Truncation>> {
    match reduce {
        None => {
            if order.is_some() || band.is_some() {
                bail!(
                    "`--{}` needs `--reduce`; allowed: `--reduce balanced --order N` or \
                     `--reduce modal --band RAD_PER_S`",
                    if order.is_some() { "order" } else { "band" }
                );
            }
            Ok(None)
        }
        Some(ReduceArg::Balanced) => {
            if band.is_some() {
                bail!("`--band` is for `--reduce modal`; `--reduce balanced` takes `--order N`");
            }
            let Some(order) = order else {
                bail!(
                    "`--reduce balanced` needs `--order N` (the number of states to keep, \
                     1..=the model's states)"
                );
            };
            if order < 1 {
                bail!("`--order` must be at least 1 (the number of states to keep), got {order}");
            }
            Ok(Some(Truncation::Balanced {
                order: order as usize,
            }))
        }
        Some(ReduceArg::Modal) => {
            if order.is_some() {
                bail!(
                    "`--order` is for `--reduce balanced`; `--reduce modal` takes `--band \
                     RAD_PER_S`"
                );
            }
            let Some(band) = band else {
                bail!(
                    "`--reduce modal` needs `--band RAD_PER_S` (keep the eigenmodes with |λ| \
                     <= band)"
                );
            };
            if !(band.is_finite() && band > 0.0) {
                bail!("`--band` must be a positive, finite frequency in rad/s, got {band}");
            }
            Ok(Some(Truncation::Modal { band }))
        }
    }
}

pub fn command(
    file: &Path,
    format: FormatArg,
    out: Option<PathBuf>,
    reduce: Option<ReduceArg>,
    order: Option<i64>,
    band: Option<f64>,
) -> anyhow::Result<()> {
    // The options are checked before the (slower) model build.
    let method = truncation(reduce, order, band)?;
    let case = input::load(file)?;
    let export = Export::build(&case, method, &super::progress::Bars::default())?;
    super::warn(&export.fit.warnings);
    let dir = super::output_dir(out, &case.name);
    let path = export.write(&dir, &case, format.into())?;
    // A closed stdout (e.g. piped into `head`) is not an error: the file is written.
    let _ = std::io::stdout().write_all(export.summary(&case, &path).as_bytes());
    Ok(())
}
