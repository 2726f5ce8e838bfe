//! `doublet._doublet`: the native half of the Python package. Each long call runs the library
//! on a worker thread with the GIL released, while the calling thread waits in 50 ms slices and
//! checks for Ctrl-C between them (a run is told to stop; other work is left to finish on its
//! own and its result dropped), so other Python threads keep running and Ctrl-C interrupts.
//! A panic in the library becomes a Python exception, never a crash.
//!
//! Results cross as JSON text (the CLI's own `--json` objects, byte for byte) or as lists of
//! floats; `doublet/__init__.py` turns them into numpy arrays.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use doublet::export::Export;
use doublet::flutter::analyse;
use doublet::input;
use doublet::output::{aero::AeroReport, fit, flutter, run};
use doublet::progress::Silent;

create_exception!(
    _doublet,
    ScenarioError,
    PyValueError,
    "A scenario doublet cannot accept; the message (the CLI's) names the file, the key and what \
     is allowed."
);
create_exception!(
    _doublet,
    ComputationError,
    PyRuntimeError,
    "A computation that could not be made (a fit that does not settle, a model without the \
     tables a command needs, a failed write); the message says why."
);

fn scenario_error(e: impl std::fmt::Display) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

fn computation_error(e: impl std::fmt::Display) -> PyErr {
    ComputationError::new_err(e.to_string())
}

/// Runs `work` on a worker thread with the GIL released; Ctrl-C (a pending signal) sets
/// `stop` and raises KeyboardInterrupt at once.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send + 'static,
) -> PyResult<T> {
    let stop = Arc::new(AtomicBool::new(false));
    let (sender, mut receiver) = channel();
    let flag = Arc::clone(&stop);
    std::thread::spawn(move || {
        let _ = sender.send(work(&flag));
    });
    loop {
        // The receiver goes into the GIL-free closure and back (it is Send, not Sync).
        let (back, received) = py.detach(move || {
            let received = receiver.recv_timeout(Duration::from_millis(50));
            (receiver, received)
        });
        receiver = back;
        match received {
            Ok(value) => return Ok(value),
            Err(RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    stop.store(true, Ordering::SeqCst);
                    return Err(interrupt);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(computation_error(
                    "the computation panicked (a bug in doublet: please report it with the \
                     scenario)",
                ));
            }
        }
    }
}

/// A validated scenario (`doublet.load`).
#[pyclass(frozen, module = "doublet._doublet")]
struct Case {
    text: String,
    file: PathBuf,
    case: Arc<doublet::pipeline::Case>,
}

/// Reads and validates a scenario file.
#[pyfunction]
fn load(path: PathBuf) -> PyResult<Case> {
    let text = std::fs::read_to_string(&path)
        .map_err(|e| scenario_error(format!("{}: cannot read: {e}", path.display())))?;
    let case = input::parse(&text, &path).map_err(scenario_error)?;
    Ok(Case {
        text,
        file: path,
        case: Arc::new(case),
    })
}

/// A run's samples: time, input names and values per input, output names and values per
/// output, warnings.
type RunSamples = (
    Vec<f64>,
    Vec<String>,
    Vec<Vec<f64>>,
    Vec<String>,
    Vec<Vec<f64>>,
    Vec<String>,
);

impl Case {
    /// `work` on this case, interruptibly with the GIL released ([`interruptible`]); its error
    /// becomes a ComputationError.
    fn compute<T: Send + 'static>(
        &self,
        py: Python<'_>,
        work: impl FnOnce(&doublet::pipeline::Case, &AtomicBool) -> Result<T, String> + Send + 'static,
    ) -> PyResult<T> {
        let case = Arc::clone(&self.case);
        interruptible(py, move |stop| work(&case, stop))?.map_err(computation_error)
    }
}

#[pymethods]
impl Case {
    /// The scenario's name (its logs folder).
    #[getter]
    fn name(&self) -> String {
        self.case.name.clone()
    }

    /// The scenario file.
    #[getter]
    fn file(&self) -> PathBuf {
        self.file.clone()
    }

    /// The scenario text (after `with_values`, the case's own).
    #[getter]
    fn text(&self) -> String {
        self.text.clone()
    }

    /// The case with sweep parameters set, each checked as a `[sweep]` value is.
    fn with_values(&self, values: Vec<(String, f64)>) -> PyResult<Case> {
        let (text, case) =
            input::sweep::with_values(&self.text, &self.file, &values).map_err(scenario_error)?;
        Ok(Case {
            text,
            file: self.file.clone(),
            case: Arc::new(case),
        })
    }

    /// `doublet aero --json`.
    fn aero_json(&self, py: Python<'_>) -> PyResult<String> {
        self.compute(py, |case, _| {
            let results = case
                .model
                .solve_frequencies(&case.reduced_frequencies, &Silent);
            serde_json::to_string(&AeroReport::new(case, &results)).map_err(|e| e.to_string())
        })
    }

    /// `doublet fit --json`.
    fn fit_json(&self, py: Python<'_>) -> PyResult<String> {
        self.compute(py, |case, _| {
            case.check_row_names().map_err(|e| e.to_string())?;
            let fit = case
                .fit_gaf(&case.gaf(&Silent))
                .map_err(|e| e.to_string())?;
            Ok(fit::fit_json(&fit, fit::header(case)).to_string())
        })
    }

    /// `doublet export --format json` (model.json).
    fn state_space_json(&self, py: Python<'_>) -> PyResult<String> {
        self.compute(py, |case, _| {
            let export = Export::build(case, None, &Silent).map_err(|e| e.to_string())?;
            Ok(export.json(case).to_string())
        })
    }

    /// `doublet flutter --json`.
    fn flutter_json(&self, py: Python<'_>) -> PyResult<String> {
        self.compute(py, |case, _| {
            let settings = case.flutter_settings().map_err(|e| e.to_string())?;
            let flutter_case = case.flutter_case().map_err(|e| e.to_string())?;
            let result = analyse(&flutter_case, settings, &Silent)
                .map_err(|e| format!("{}: {e}", case.file.display()))?;
            Ok(flutter::to_json(case, &result).to_string())
        })
    }

    /// `doublet run`: the samples, and the run's files in `out` when given.
    #[pyo3(signature = (out=None))]
    fn run(&self, py: Python<'_>, out: Option<PathBuf>) -> PyResult<RunSamples> {
        self.compute(py, move |case, stop| {
            let result = case
                .simulate(None, &Silent, stop)
                .map_err(|e| e.to_string())?;
            let mut warnings: Vec<String> = result.warnings.iter().map(|w| w.to_string()).collect();
            if let Some(dir) = &out {
                warnings.extend(
                    run::write_files_to(dir, case, &result, false).map_err(|e| e.to_string())?,
                );
            }
            let names = |signals: &[doublet::statespace::Signal]| -> Vec<String> {
                signals.iter().map(|s| s.name.clone()).collect()
            };
            let columns = |rows: &[nalgebra::DVector<f64>], n: usize| -> Vec<Vec<f64>> {
                (0..n)
                    .map(|i| rows.iter().map(|r| r[i]).collect())
                    .collect()
            };
            let m = &result.model;
            Ok((
                result.times.clone(),
                names(&m.inputs),
                columns(&result.inputs, m.inputs.len()),
                names(&m.outputs),
                columns(&result.outputs, m.outputs.len()),
                warnings,
            ))
        })
    }

    fn __repr__(&self) -> String {
        format!("doublet.Case({:?}, file={:?})", self.case.name, self.file)
    }
}

#[pymodule]
fn _doublet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_class::<Case>()?;
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("ComputationError", m.py().get_type::<ComputationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
