//! What can stop a stage of the pipeline. Every message begins with the case's file.

use std::path::PathBuf;

use crate::rfa::RfaError;

#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// The case lacks what the stage needs, or holds what it cannot take (a key of the
    /// scenario file).
    #[error("{}: `{key}`: {message}", file.display())]
    Input {
        file: PathBuf,
        key: String,
        message: String,
    },
    /// Roger's fit (of the GAF or of the element pressures) failed.
    #[error("{}: {error}", file.display())]
    Fit { file: PathBuf, error: Box<RfaError> },
    /// The state space cannot be assembled at the flight condition.
    #[error("{}: {error}", file.display())]
    Model {
        file: PathBuf,
        error: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The model reduction of `doublet export` failed.
    #[error("{}: {error}", file.display())]
    Reduction {
        file: PathBuf,
        error: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The feedback gains do not fit the model.
    #[error("{}: `feedback.gain_file`: {error}", file.display())]
    Feedback {
        file: PathBuf,
        error: crate::statespace::feedback::FeedbackError,
    },
}
