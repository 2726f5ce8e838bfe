//! Closed loop: a gain matrix from outputs (or states) to command inputs, read from a JSON
//! file named by `[feedback] gain_file`:
//!
//! ```json
//! {"inputs": ["command.flap"], "outputs": ["pitch_rate"], "K": [[-0.05]]}
//! ```
//!
//! (or `"states": [...]` instead of `"outputs"`). The loop is a sampled controller at the
//! simulation step: at each t_k the fed command is u_c = r(t_k) + K y(t_k) (or K x(t_k)), held
//! over the step like every input. The outputs it reads must not depend on the commands
//! directly (D = 0 on the command columns), so there is no algebraic loop; the logged
//! command inputs are the values fed, so the open-loop model.json still reproduces the log.
//! The continuous closed loop A + B_c K C_s (C_s the rows read) gives the stability margin.

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use serde::Deserialize;

use super::StateSpace;

/// The gain file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainFile {
    pub inputs: Vec<String>,
    pub outputs: Option<Vec<String>>,
    pub states: Option<Vec<String>>,
    #[serde(rename = "K")]
    pub k: Vec<Vec<f64>>,
}

impl GainFile {
    /// Reads and shape-checks a gain file; the error names the file.
    pub fn read(path: &Path) -> Result<GainFile, FeedbackError> {
        let file = || path.to_path_buf();
        let text = std::fs::read_to_string(path).map_err(|e| FeedbackError::Read {
            file: file(),
            error: e.to_string(),
        })?;
        let g: GainFile = serde_json::from_str(&text).map_err(|e| FeedbackError::Json {
            file: file(),
            error: e.to_string(),
        })?;
        let sources = match (&g.outputs, &g.states) {
            (Some(o), None) => o.len(),
            (None, Some(s)) => s.len(),
            _ => return Err(FeedbackError::Sources { file: file() }),
        };
        if g.k.len() != g.inputs.len() || g.k.iter().any(|r| r.len() != sources) {
            return Err(FeedbackError::Shape {
                file: file(),
                rows: g.inputs.len(),
                columns: sources,
                of: if g.outputs.is_some() {
                    "outputs"
                } else {
                    "states"
                },
            });
        }
        if let Some(bad) = g.k.iter().flatten().find(|v| !v.is_finite()) {
            return Err(FeedbackError::NotFinite {
                file: file(),
                value: *bad,
            });
        }
        Ok(g)
    }
}

/// What is wrong with a gain file, alone or against the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeedbackError {
    #[error("{}: cannot read the gain file: {error}", file.display())]
    Read { file: PathBuf, error: String },
    #[error(
        "{}: {error}; expected {{\"inputs\": [..], \"outputs\": [..] or \"states\": [..], \"K\": [[..], ..]}}",
        file.display()
    )]
    Json { file: PathBuf, error: String },
    #[error(
        "{}: give either \"outputs\" or \"states\" (the signals K multiplies)",
        file.display()
    )]
    Sources { file: PathBuf },
    #[error("{}: \"K\" must be {rows} x {columns} (inputs x {of}), one row per input", file.display())]
    Shape {
        file: PathBuf,
        rows: usize,
        columns: usize,
        of: &'static str,
    },
    #[error("{}: \"K\" entries must be finite, got {value}", file.display())]
    NotFinite { file: PathBuf, value: f64 },
    #[error("gain file input `{name}` is not a command input; allowed: {allowed}")]
    NotACommand { name: String, allowed: String },
    #[error("gain file: no \"outputs\" nor \"states\"")]
    NoSources,
    #[error("gain file signal `{name}` is not in the model; allowed: {allowed}")]
    UnknownSignal { name: String, allowed: String },
    #[error(
        "gain file output `{name}` depends directly on a command (D != 0): an algebraic loop; \
         feed back outputs without feedthrough (e.g. rates, deflections) or states"
    )]
    AlgebraicLoop { name: String },
}

/// A gain file resolved against a model.
#[derive(Debug, Clone)]
pub struct Feedback {
    /// Index of each command input in the model's inputs.
    pub inputs: Vec<usize>,
    /// Rows of [C D] (outputs) or of the identity (states) that K multiplies, as a form on
    /// z = [x; u].
    pub read: DMatrix<f64>,
    pub gain: DMatrix<f64>,
}

impl Feedback {
    /// Checks the names against the model (commands only, outputs free of command
    /// feedthrough).
    pub fn resolve(g: &GainFile, model: &StateSpace) -> Result<Feedback, FeedbackError> {
        let (nx, nu) = (model.states.len(), model.inputs.len());
        let mut inputs = Vec::new();
        for name in &g.inputs {
            let Some(i) = model
                .inputs
                .iter()
                .position(|s| &s.name == name && s.name.starts_with("command."))
            else {
                let allowed: Vec<&str> = model
                    .inputs
                    .iter()
                    .filter(|s| s.name.starts_with("command."))
                    .map(|s| s.name.as_str())
                    .collect();
                return Err(FeedbackError::NotACommand {
                    name: name.clone(),
                    allowed: allowed.join(", "),
                });
            };
            inputs.push(i);
        }
        let (names, list): (&[String], Vec<&str>) = match (&g.outputs, &g.states) {
            (Some(o), _) => (o, model.outputs.iter().map(|s| s.name.as_str()).collect()),
            (_, Some(s)) => (s, model.states.iter().map(|s| s.name.as_str()).collect()),
            _ => return Err(FeedbackError::NoSources),
        };
        let mut read = DMatrix::zeros(names.len(), nx + nu);
        for (r, name) in names.iter().enumerate() {
            let Some(i) = list.iter().position(|n| n == name) else {
                return Err(FeedbackError::UnknownSignal {
                    name: name.clone(),
                    allowed: list.join(", "),
                });
            };
            if g.outputs.is_some() {
                if inputs.iter().any(|&c| model.d[(i, c)] != 0.0) {
                    return Err(FeedbackError::AlgebraicLoop { name: name.clone() });
                }
                read.view_mut((r, 0), (1, nx)).copy_from(&model.c.row(i));
                read.view_mut((r, nx), (1, nu)).copy_from(&model.d.row(i));
            } else {
                read[(r, i)] = 1.0;
            }
        }
        let gain = DMatrix::from_fn(g.k.len(), names.len(), |i, j| g.k[i][j]);
        Ok(Feedback { inputs, read, gain })
    }

    /// Adds K y(x, u) to the command entries of `u` (u holds the open-loop commands).
    pub fn apply(&self, x: &DVector<f64>, u: &mut DVector<f64>) {
        let z = DVector::from_iterator(x.len() + u.len(), x.iter().chain(u.iter()).copied());
        let v = &self.gain * (&self.read * z);
        for (k, &i) in self.inputs.iter().enumerate() {
            u[i] += v[k];
        }
    }

    /// The continuous closed-loop state matrix A + B_c K C_read (the commands' own
    /// feedthrough is zero by construction).
    pub fn closed_loop_a(&self, model: &StateSpace) -> DMatrix<f64> {
        let nx = model.states.len();
        let mut bc = DMatrix::zeros(nx, self.inputs.len());
        for (k, &i) in self.inputs.iter().enumerate() {
            bc.column_mut(k).copy_from(&model.b.column(i));
        }
        &model.a + bc * &self.gain * self.read.columns(0, nx)
    }
}
