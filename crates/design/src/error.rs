//! The error type of the orchestration crate.

use thiserror::Error;

/// Errors of [`crate::Designer`] and [`crate::DesignReport`].
///
/// Only bad input is an error: a synthesis that fails or a design that misses the
/// requirements is part of the loop and ends up in the report.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DesignError {
    /// The builder was not given something it needs.
    #[error("designer is missing its {what}: {hint}")]
    Missing {
        /// What is missing (`plant`, `requirements`).
        what: &'static str,
        /// How to provide it.
        hint: &'static str,
    },
    /// An option of the designer is out of range.
    #[error("designer option {field} = {value} is invalid: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value, printed.
        value: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The discrete plant has no Tustin image (for example an eigenvalue at z = −1).
    #[error("plant {plant}: the discrete plant cannot be mapped to continuous time (Tustin D2C): {source}")]
    Discretisation {
        /// Plant name.
        plant: String,
        /// The underlying error.
        #[source]
        source: s2c_lmi::LmiError,
    },
    /// An error from the plant model (loading a catalogue plant, eigenvalues, ...).
    #[error(transparent)]
    Lti(#[from] s2c_lti::LtiError),
    /// Synthesis input that no adaptation can repair (for example a plant the LMI layer
    /// rejects).
    #[error(transparent)]
    Lmi(#[from] s2c_lmi::LmiError),
    /// Verification failed numerically.
    #[error(transparent)]
    Verify(#[from] s2c_verify::VerifyError),
    /// Requirements could not be read or are invalid.
    #[error(transparent)]
    Agent(#[from] s2c_agent::AgentError),
    /// Invalid requirements or targets.
    #[error(transparent)]
    Adapt(#[from] s2c_adapt::AdaptError),
    /// Code generation failed.
    #[error(transparent)]
    Codegen(#[from] s2c_codegen::CodegenError),
    /// A plot of the report could not be drawn.
    #[error("plot {plot}: {message}")]
    Plot {
        /// The plot (`poles`, `transients`, `sigma`, `history`, `frontier`).
        plot: &'static str,
        /// What failed.
        message: String,
    },
    /// The plant given to draw a report's plots is not the plant of the report.
    #[error("the plant {given} (hash {given_hash}) is not the report's plant {report} (hash {report_hash})")]
    PlantMismatch {
        /// Name of the plant given.
        given: String,
        /// SHA-256 of its JSON text.
        given_hash: String,
        /// Name of the report's plant.
        report: String,
        /// The hash the report holds.
        report_hash: String,
    },
    /// The report names no controller (the loop found no design at all).
    #[error("the report has no controller: {0}")]
    NoController(String),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, DesignError>;
