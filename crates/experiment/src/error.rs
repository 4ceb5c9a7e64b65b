//! The error type of the experiment crate.

use thiserror::Error;

/// Errors of the experiment: bad input (a problem or method name outside the tables, a
/// frozen sentence that no longer reads as frozen) and the errors of the crates it runs.
/// A method that fails on a problem is a *result* of the experiment, not an error.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// An option or name is out of range.
    #[error("experiment option {field} = {value} is invalid: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value, printed.
        value: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// An error of the design loop.
    #[error(transparent)]
    Design(#[from] s2c_design::DesignError),
    /// An error of a plant model.
    #[error(transparent)]
    Lti(#[from] s2c_lti::LtiError),
    /// An error of the LMI layer.
    #[error(transparent)]
    Lmi(#[from] s2c_lmi::LmiError),
    /// A verification routine failed.
    #[error(transparent)]
    Verify(#[from] s2c_verify::VerifyError),
    /// Requirements could not be read.
    #[error(transparent)]
    Agent(#[from] s2c_agent::AgentError),
    /// Invalid requirements or targets.
    #[error(transparent)]
    Adapt(#[from] s2c_adapt::AdaptError),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, ExperimentError>;
