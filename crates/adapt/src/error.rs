//! The error type of `s2c-adapt`.
//!
//! Bad input (a malformed requirement, an iteration number of 0, inconsistent design
//! targets) is an [`AdaptError`] that names the field at fault. A *proposal* that breaks a
//! guardrail is not an error: [`crate::guard::apply`] rejects or clamps that update and
//! reports the rule (see [`crate::guard::Rule`]), because the loop must go on.
//!
//! # References
//! - The project guide (one `#[non_exhaustive]` error enum per crate, naming the field).
//! - docs/method.md §5 ("a synthesis failure goes to adaptation, not to an error").

/// Everything that can go wrong in `s2c-adapt`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AdaptError {
    /// The text is not JSON at all (a syntax error), so no field can be named.
    #[error("requirements are not valid JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A JSON object has a key this crate does not know.
    #[error("unknown field `{field}`; expected one of: {expected}")]
    UnknownField {
        /// Path of the unknown key, e.g. `settling_time.tolerance`.
        field: String,
        /// The keys allowed at that place.
        expected: &'static str,
    },
    /// A JSON value has the wrong type.
    #[error("field `{field}`: expected {expected}, found {found}")]
    WrongType {
        /// Path of the value, e.g. `overshoot.target`.
        field: String,
        /// What was expected there.
        expected: &'static str,
        /// What was found (the JSON type and a short rendering).
        found: String,
    },
    /// A required field is missing.
    #[error("field `{field}` is missing")]
    MissingField {
        /// Path of the missing field, e.g. `h_infinity_norm.target`.
        field: String,
    },
    /// A value has the right type but is out of range.
    #[error("field `{field}` = {value}: {reason}")]
    InvalidValue {
        /// Path or name of the field, e.g. `overshoot.target` or `gamma_min`.
        field: String,
        /// The offending value.
        value: f64,
        /// What is wrong, with a hint where one helps.
        reason: String,
    },
    /// A priority string is not one of the four levels.
    #[error("field `{field}`: unknown priority {found:?}; expected \"critical\", \"high\", \"medium\" or \"low\"")]
    UnknownPriority {
        /// Path of the priority, e.g. `settling_time.priority`.
        field: String,
        /// The string found.
        found: String,
    },
    /// No requirement at all was given.
    #[error("no requirement given: at least one of h_infinity_norm, settling_time, overshoot, decay_rate is needed")]
    NoRequirement,
    /// The same requirement was given twice.
    #[error("requirement `{field}` is given more than once")]
    DuplicateRequirement {
        /// The requirement's name, e.g. `settling_time`.
        field: &'static str,
    },
    /// An iteration number is out of range (iterations count from 1).
    #[error("iteration {iteration} is invalid: adaptation iterations count from 1")]
    InvalidIteration {
        /// The offending iteration number.
        iteration: u32,
    },
    /// A design was recorded out of order in the memory.
    #[error(
        "design of iteration {iteration} recorded after iteration {last}: iterations must increase"
    )]
    IterationOrder {
        /// The iteration of the rejected record.
        iteration: u32,
        /// The iteration of the last stored record.
        last: u32,
    },
    /// An option of the heuristic adapter is out of range.
    #[error("heuristic option `{option}` = {value}: {reason}")]
    InvalidOption {
        /// Name of the option.
        option: &'static str,
        /// The offending value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, AdaptError>;
