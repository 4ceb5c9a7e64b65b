//! The error type of `s2c-lmi`.

/// Errors from building or solving an LMI problem.
///
/// An infeasible problem or a solver that stops early is *not* an error: it is a
/// [`crate::SolveStatus`]. Errors are reserved for malformed input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LmiError {
    /// Two expressions that must have the same shape do not.
    #[error("{operation}: shape {}x{} does not match {}x{}", left.0, left.1, right.0, right.1)]
    Shape {
        /// The operation attempted.
        operation: &'static str,
        /// Shape of the left operand.
        left: (usize, usize),
        /// Shape of the right operand.
        right: (usize, usize),
    },
    /// An LMI constraint was given a matrix expression that is not symmetric.
    #[error(
        "constraint {name:?} is not symmetric: entry ({row}, {col}) differs from its transpose"
    )]
    NotSymmetric {
        /// Name of the constraint.
        name: String,
        /// Row of the first asymmetric entry.
        row: usize,
        /// Column of the first asymmetric entry.
        col: usize,
    },
    /// A number in the problem data or options is NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// What the number is.
        what: String,
        /// The value.
        value: f64,
    },
    /// An option is outside its valid range.
    #[error("invalid option {option}: {reason}")]
    InvalidOption {
        /// The option's name.
        option: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// A variable handle does not belong to this problem.
    #[error("variable index {index} out of range: the problem has {count} scalar variables")]
    UnknownVariable {
        /// The index.
        index: usize,
        /// Number of scalar variables.
        count: usize,
    },
    /// The conic solver refused the problem data.
    #[error("clarabel rejected the problem: {0}")]
    Solver(String),
    /// A matrix that must be square is not.
    #[error("{matrix} must be square, got {rows}x{cols}")]
    NotSquare {
        /// Which matrix.
        matrix: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// A function argument is outside its domain (a negative or NaN decay rate, a negative
    /// norm hint, ...).
    #[error("invalid argument {argument}: {reason}")]
    InvalidArgument {
        /// The argument's name.
        argument: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// The problem would need more memory than [`crate::SolverSettings::memory_limit`]
    /// allows, by the estimate of [`crate::problem::kkt_memory_estimate`]; refused before
    /// anything large is allocated.
    #[error("the LMI problem is too large: about {} GiB estimated ({largest}), above the memory_limit of {} GiB; reduce the plant's order (nx, nw, nz) or raise SolverSettings::memory_limit, {alternative}", gib(*estimate_bytes), gib(*limit_bytes))]
    TooLarge {
        /// The estimated peak memory in bytes.
        estimate_bytes: u64,
        /// The limit in bytes.
        limit_bytes: u64,
        /// What dominates the estimate (the largest LMI and its order).
        largest: String,
        /// The alternative that avoids the LMI (the Riccati path, or why it does not
        /// apply).
        alternative: String,
    },
    /// A forced Riccati path ([`crate::SynthesisMethod::Riccati`]) does not apply.
    #[error("the Riccati path does not apply: {0}")]
    RiccatiNotApplicable(#[from] crate::riccati::RiccatiNotApplicable),
    /// A plant could not be converted or a matrix could not be formed.
    #[error(transparent)]
    Lti(#[from] s2c_lti::LtiError),
}

/// Bytes as GiB with one decimal, for messages.
fn gib(bytes: u64) -> String {
    format!("{:.1}", bytes as f64 / (1u64 << 30) as f64)
}

/// Result alias for this crate.
pub type Result<T, E = LmiError> = std::result::Result<T, E>;
