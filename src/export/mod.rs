//! The model for control-law design: the continuous state space x' = A x + B u,
//! y = C x + D u of a case with a plant ([`crate::pipeline::Case::build_model`]: GAF over k,
//! Roger fit, assembly; no time simulation), reduced by balanced or modal truncation when
//! asked ([`reduce`]). [`crate::output::export`] writes it (`doublet export`).

pub mod reduce;

use crate::pipeline::{Case, PipelineError};
use crate::progress::Progress;
use crate::rfa::Fit;
use crate::statespace::StateSpace;

pub use reduce::{ReducedModel, Truncation};

/// An exported model: the (possibly reduced) state space and its reduction.
pub struct Export {
    pub model: StateSpace,
    pub fit: Fit,
    pub reduction: Option<ReducedModel>,
}

impl Export {
    /// Builds the model of `case` (GAF over k, fit, state space) and reduces it if asked.
    pub fn build(
        case: &Case,
        method: Option<Truncation>,
        progress: &dyn Progress,
    ) -> Result<Export, PipelineError> {
        // The state space at the run's flight condition, with its time step.
        case.run_setup("export")?;
        let (model, fit) = case.build_model(progress)?;
        Export::from_model(case, model, fit, method)
    }

    /// [`Export::build`] from an already built model.
    pub fn from_model(
        case: &Case,
        model: StateSpace,
        fit: Fit,
        method: Option<Truncation>,
    ) -> Result<Export, PipelineError> {
        let reduction = match method {
            Some(m) => Some(
                reduce::reduce(&model, m).map_err(|e| PipelineError::Reduction {
                    file: case.file.clone(),
                    error: e.into(),
                })?,
            ),
            None => None,
        };
        let model = match &reduction {
            Some(r) => r.model.clone(),
            None => model,
        };
        Ok(Export {
            model,
            fit,
            reduction,
        })
    }
}
