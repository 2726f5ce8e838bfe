//! The files of `doublet export`: the model of [`crate::export::Export`] for control-law
//! design scripts:
//!
//! - `model.json` (`--format json`): exactly the `model.json` of `doublet run`
//!   ([`crate::output::run::model_value`]), plus a `reduction` object when reduced;
//! - `model.npz` (`--format npz`, [`npz`]): arrays `A`, `B`, `C`, `D` (float64, C order),
//!   `states`, `inputs`, `outputs`, `state_units`, `input_units`, `output_units` (numpy
//!   unicode arrays), `lags`, `gust_lags` (empty without gust lags), scalars `airspeed`,
//!   `density`, `altitude`, `dynamic_pressure`, `mach`, `semichord`, `time_step`, and the
//!   `reduction_*` variables when reduced;
//! - `model.mat` (`--format mat`, [`mat`]): the same variables in a MATLAB level-5 MAT-file
//!   (name lists as n x 1 cell arrays of char).
//!
//! `--reduce balanced --order N` or `--reduce modal --band RAD_PER_S` exports a reduced model
//! instead ([`crate::export::reduce`]); the method, the kept and original orders, the band it preserves, the
//! a-priori error bound and the measured max σ(G(iω) - G_r(iω)) are in the file and printed.
//! Files go to `--out DIR` (default `logs/<scenario name>`), each written atomically.
pub mod mat;
pub mod npz;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use serde_json::Value;

use crate::export::Export;
use crate::files::{OutputError, write_atomic};
use crate::pipeline::Case;
use crate::statespace::Signal;

/// The file form of the export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Json,
    Npz,
    Mat,
}

impl Format {
    /// The file name written for this format.
    pub fn file_name(self) -> &'static str {
        match self {
            Format::Json => "model.json",
            Format::Npz => "model.npz",
            Format::Mat => "model.mat",
        }
    }
}

/// One variable of the npz and mat forms.
#[derive(Debug, Clone)]
pub enum Data {
    Matrix(DMatrix<f64>),
    Vector(Vec<f64>),
    Scalar(f64),
    Int(i64),
    Strings(Vec<String>),
    Text(String),
}

#[derive(Debug, Clone)]
pub struct Variable {
    pub name: String,
    pub data: Data,
}

fn var(name: &str, data: Data) -> Variable {
    Variable {
        name: name.into(),
        data,
    }
}

impl Export {
    /// The model.json object: `doublet run`'s, plus `reduction` when reduced.
    pub fn json(&self, case: &Case) -> Value {
        let mut v = crate::output::run::model_value(case, &self.model, &self.fit);
        if let (Some(r), Some(map)) = (&self.reduction, v.as_object_mut()) {
            map.insert("reduction".into(), r.to_json());
        }
        v
    }

    /// The variables of the npz and mat forms (module documentation).
    pub fn variables(&self, case: &Case) -> Vec<Variable> {
        let m = &self.model;
        let names = |s: &[Signal]| Data::Strings(s.iter().map(|s| s.name.clone()).collect());
        let units = |s: &[Signal]| Data::Strings(s.iter().map(|s| s.unit.clone()).collect());
        let mut v = vec![
            var("A", Data::Matrix(m.a.clone())),
            var("B", Data::Matrix(m.b.clone())),
            var("C", Data::Matrix(m.c.clone())),
            var("D", Data::Matrix(m.d.clone())),
            var("states", names(&m.states)),
            var("inputs", names(&m.inputs)),
            var("outputs", names(&m.outputs)),
            var("state_units", units(&m.states)),
            var("input_units", units(&m.inputs)),
            var("output_units", units(&m.outputs)),
            var("lags", Data::Vector(self.fit.state_lags().to_vec())),
            var(
                "gust_lags",
                Data::Vector(self.fit.gust_lags.clone().unwrap_or_default()),
            ),
        ];
        if let Some(s) = &case.run {
            v.extend([
                var("airspeed", Data::Scalar(s.flight.airspeed)),
                var("density", Data::Scalar(s.flight.density)),
                var("altitude", Data::Scalar(s.flight.altitude)),
                var(
                    "dynamic_pressure",
                    Data::Scalar(s.flight.dynamic_pressure()),
                ),
            ]);
        }
        v.push(var("mach", Data::Scalar(case.model.mach)));
        v.push(var("semichord", Data::Scalar(case.semichord)));
        if let Some(s) = &case.run {
            v.push(var("time_step", Data::Scalar(s.time_step)));
        }
        if let Some(r) = &self.reduction {
            v.extend([
                var("reduction_method", Data::Text(r.method_name().into())),
                var(
                    "reduction_original_order",
                    Data::Int(r.original_order as i64),
                ),
                var("reduction_order", Data::Int(r.order as i64)),
                var("reduction_band", Data::Vector(r.band.to_vec())),
                var("reduction_band_rule", Data::Text(r.band_rule.clone())),
                var("reduction_error_bound", Data::Scalar(r.error_bound)),
                var(
                    "reduction_error_bound_formula",
                    Data::Text(r.error_bound_formula.into()),
                ),
                var(
                    "reduction_measured_error",
                    Data::Scalar(r.measured.max_error),
                ),
                var("reduction_measured_at", Data::Scalar(r.measured.at)),
                var(
                    "reduction_measured_dc_error",
                    Data::Scalar(r.measured.dc_error),
                ),
            ]);
            if let Some(h) = &r.hankel_singular_values {
                v.push(var(
                    "reduction_hankel_singular_values",
                    Data::Vector(h.clone()),
                ));
            }
        }
        v
    }

    /// The bytes of one file form.
    pub fn bytes(&self, case: &Case, format: Format) -> Result<Vec<u8>, OutputError> {
        Ok(match format {
            // The same serialisation as `doublet run`'s model.json.
            Format::Json => serde_json::to_string_pretty(&self.json(case))?.into_bytes(),
            Format::Npz => npz::npz_bytes(&self.variables(case))?,
            Format::Mat => mat::mat_bytes(&self.variables(case))?,
        })
    }

    /// Writes `dir/model.<ext>` atomically and returns its path.
    pub fn write(&self, dir: &Path, case: &Case, format: Format) -> Result<PathBuf, OutputError> {
        let path = dir.join(format.file_name());
        write_atomic(&path, &self.bytes(case, format)?)?;
        Ok(path)
    }

    /// The printed summary.
    pub fn summary(&self, case: &Case, path: &Path) -> String {
        let m = &self.model;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} states, {} inputs, {} outputs",
            case.name,
            m.states.len(),
            m.inputs.len(),
            m.outputs.len()
        );
        if let Some(r) = &self.reduction {
            let _ = writeln!(
                s,
                "reduction {}: {} of {} states, band [{:.4}, {:.4}] rad/s ({})",
                r.method_name(),
                r.order,
                r.original_order,
                r.band[0],
                r.band[1],
                r.band_rule
            );
            let _ = writeln!(
                s,
                "  error bound {:.6e} ({}); measured max σ(G - G_r) {:.6e} at {:.4} rad/s over \
                 {} frequencies in [{:.3e}, {:.3e}] rad/s; DC error {:.6e}; max σ(G) {:.6e}",
                r.error_bound,
                r.error_bound_formula,
                r.measured.max_error,
                r.measured.at,
                r.measured.points,
                r.measured.range[0],
                r.measured.range[1],
                r.measured.dc_error,
                r.measured.max_gain
            );
            if let Some([p, q]) = r.lyapunov_residuals {
                let _ = writeln!(
                    s,
                    "  Lyapunov relative residuals: controllability {p:.2e}, observability {q:.2e}"
                );
            }
        }
        let _ = writeln!(s, "wrote {}", path.display());
        s
    }
}
