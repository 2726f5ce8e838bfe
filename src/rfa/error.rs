//! What can go wrong in a fit. Every message names the option key, or the matrix entry and the
//! k range of the failed solve.

use super::settings::SettingsError;

#[derive(Debug, thiserror::Error)]
pub enum RfaError {
    /// A bad `[rfa]` option (key and what is allowed).
    #[error("{0}")]
    Settings(#[from] SettingsError),
    /// The sampled Q cannot be fitted as given (shape, non-finite values).
    #[error("GAF samples: {0}")]
    Data(String),
    /// Clarabel did not solve the least-squares problem of one entry.
    #[error(
        "Clarabel could not fit entry (row `{row}`, column `{column}`) over k in [{k_min}, {k_max}] \
         with lags {lags:?}: {reason}; try fewer lags, other lags, or more k samples"
    )]
    Solver {
        row: String,
        column: String,
        k_min: f64,
        k_max: f64,
        lags: Vec<f64>,
        reason: String,
    },
    /// The minimum-state iterations did not settle within their budget.
    #[error(
        "the minimum-state fit did not settle: after {iterations} {solver} steps the objective \
         ({objective:e}) still fell by more than {tolerance:e} of itself per step, with lags \
         {lags:?}; close lags trade off without end: set `rfa.optimize_lags = true`, use fewer \
         `rfa.n_states`, spread `rfa.lags`, or raise `rfa.regularization` (now {regularization:e})"
    )]
    Stalled {
        solver: &'static str,
        iterations: usize,
        tolerance: f64,
        objective: f64,
        lags: Vec<f64>,
        regularization: f64,
    },
}
