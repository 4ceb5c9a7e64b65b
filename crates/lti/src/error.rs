//! The error type of `s2c-lti`.

use num_complex::Complex64;

/// Everything that can go wrong when building, reading or converting an LTI model.
///
/// Every variant names the matrix or field at fault, so that a user can find the bad
/// entry in their own file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LtiError {
    /// A matrix has the wrong shape.
    #[error("matrix {matrix} has shape {}x{}, expected {}x{}", actual.0, actual.1, expected.0, expected.1)]
    Dimension {
        /// Name of the matrix (`"A"`, `"B1"`, ...).
        matrix: &'static str,
        /// Expected `(rows, cols)`.
        expected: (usize, usize),
        /// Actual `(rows, cols)`.
        actual: (usize, usize),
    },
    /// A matrix entry is NaN or infinite.
    #[error("matrix {matrix} has a non-finite entry {value} at ({row}, {col})")]
    NonFinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Row index (0-based).
        row: usize,
        /// Column index (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// The state matrix is empty (no states).
    #[error("matrix A is empty: a model needs at least one state")]
    EmptyState,
    /// A sample time is zero, negative, NaN or infinite.
    #[error("sample time {ts} is invalid: it must be positive and finite")]
    InvalidSampleTime {
        /// The offending sample time.
        ts: f64,
    },
    /// A discrete-time model has no sample time and none was supplied.
    #[error(
        "plant {name:?} is discrete-time but has no sample time (sample_time: null); supply one"
    )]
    MissingSampleTime {
        /// Name of the plant.
        name: String,
    },
    /// An operation needs a model in the other time domain.
    #[error("{operation} needs a {expected} model, got a {actual} one")]
    WrongTimeDomain {
        /// What was attempted.
        operation: &'static str,
        /// The time domain the operation needs.
        expected: &'static str,
        /// The time domain the model has.
        actual: &'static str,
    },
    /// A JSON document could not be read.
    #[error("invalid plant JSON{}: {message} (line {line}, column {column})", field.as_ref().map(|f| format!(" in field `{f}`")).unwrap_or_default())]
    Json {
        /// The field at fault, when known.
        field: Option<String>,
        /// What is wrong.
        message: String,
        /// Line of the error (1-based, 0 if unknown).
        line: usize,
        /// Column of the error (1-based, 0 if unknown).
        column: usize,
    },
    /// A matrix in a JSON document has rows of different lengths.
    #[error("matrix {matrix} has a ragged row {row}: {actual} entries, expected {expected}")]
    RaggedRow {
        /// Name of the matrix.
        matrix: String,
        /// Row index (0-based).
        row: usize,
        /// Entries expected (the first row's length or the declared dimension).
        expected: usize,
        /// Entries found.
        actual: usize,
    },
    /// A file could not be read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An input file is larger than the read limit (an endless file such as /dev/zero, or
    /// not a plant file at all).
    #[error("{path} is larger than the read limit of {} MiB; a plant, gain or controller file is far smaller", limit / (1 << 20))]
    TooLarge {
        /// The path.
        path: String,
        /// The limit in bytes ([`crate::json::MAX_INPUT_BYTES`] for plant files).
        limit: u64,
    },
    /// A catalogue name is unknown.
    #[error("unknown COMPleib problem {name:?}; valid names: {}", valid.join(", "))]
    UnknownPlant {
        /// The name asked for.
        name: String,
        /// The bundled names.
        valid: Vec<&'static str>,
    },
    /// The Tustin map needs `I + A_d` (or `I − (T/2) A_c`) to be invertible, and it is not.
    #[error("Tustin map is singular: eigenvalue {eigenvalue} of the state matrix is (near) {pole}, reciprocal condition number {rcond:.3e}")]
    SingularTustin {
        /// The eigenvalue nearest the forbidden point.
        eigenvalue: Complex64,
        /// The forbidden point: −1 for d2c, 2/T for c2d.
        pole: f64,
        /// Reciprocal condition number estimate of the matrix that must be inverted.
        rcond: f64,
    },
    /// A discrete-time matrix has no real logarithm (an eigenvalue on the closed negative
    /// real axis), so ZOH d2c does not exist.
    #[error("matrix {matrix} has eigenvalue {eigenvalue} on the closed negative real axis: no real logarithm, ZOH d2c does not exist")]
    NoRealLogarithm {
        /// Name of the matrix.
        matrix: &'static str,
        /// The offending eigenvalue.
        eigenvalue: Complex64,
    },
    /// A matrix that must be inverted is singular.
    #[error("matrix {matrix} is singular or too ill-conditioned to invert (rcond {rcond:.3e})")]
    Singular {
        /// Name (or formula) of the matrix.
        matrix: &'static str,
        /// Reciprocal condition number estimate.
        rcond: f64,
    },
    /// An iterative numerical method did not converge.
    #[error("{method} did not converge after {iterations} iterations")]
    NoConvergence {
        /// The method.
        method: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// A numerical result overflowed (an entry became infinite or NaN).
    #[error("{operation} overflowed: the result has non-finite entries")]
    Overflow {
        /// What was computed.
        operation: &'static str,
    },
    /// A Tustin prewarp frequency is not usable with this sample time: it must be
    /// positive, finite and below the Nyquist frequency π/T.
    #[error(
        "prewarp frequency {omega} rad/s is invalid for sample time {ts} s: need 0 < omega < pi/T"
    )]
    InvalidPrewarp {
        /// The prewarp frequency in rad/s.
        omega: f64,
        /// The sample time in seconds.
        ts: f64,
    },
}

/// Result alias for this crate.
pub type Result<T, E = LtiError> = std::result::Result<T, E>;
