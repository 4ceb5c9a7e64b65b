//! The error type of `s2c-verify`: one `#[non_exhaustive]` enum, [`VerifyError`], with
//! `s2c-lti`'s errors wrapped through `#[from]`.
//!
//! # References
//! - The project's developers' guide (typed errors naming the field at fault).

use s2c_lti::LtiError;

/// Everything that can go wrong in a verification routine.
///
/// Bad input (an option out of range, a NaN frequency, a wrongly shaped matrix) is reported
/// with the name of the field or matrix at fault; a numerical failure (an eigenvalue or
/// singular value iteration that does not converge, a singular Lyapunov operator) is an
/// error variant too, never a panic.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// An error from `s2c-lti` (building a model, the matrix exponential, ...).
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// An option is out of its valid range.
    #[error("option `{option}` = {value} is invalid: it must be {expected}")]
    InvalidOption {
        /// Name of the option field (e.g. `"rel_tol"`).
        option: &'static str,
        /// The offending value (integers are shown as floats).
        value: f64,
        /// What the option must be.
        expected: &'static str,
    },
    /// A frequency in a user-supplied grid is NaN (or infinite where that has no meaning).
    #[error("frequency #{index} = {value} is invalid: {reason}")]
    InvalidFrequency {
        /// Position in the grid (0-based).
        index: usize,
        /// The offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A matrix or vector argument has the wrong shape.
    #[error("{what} has shape {}x{}, expected {}x{}", actual.0, actual.1, expected.0, expected.1)]
    Dimension {
        /// Name of the argument.
        what: &'static str,
        /// Expected `(rows, cols)`.
        expected: (usize, usize),
        /// Actual `(rows, cols)`.
        actual: (usize, usize),
    },
    /// A matrix or vector argument has a NaN or infinite entry.
    #[error("{what} has a non-finite entry {value} at ({row}, {col})")]
    NonFinite {
        /// Name of the argument.
        what: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error(
        "{what} is not symmetric: max |Q_ij - Q_ji| = {asymmetry:.3e} exceeds {tolerance:.3e}"
    )]
    NotSymmetric {
        /// Name of the argument.
        what: &'static str,
        /// The largest asymmetry found.
        asymmetry: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// An input channel index is out of range.
    #[error("input channel {channel} does not exist: the system has {inputs} inputs")]
    InvalidChannel {
        /// The channel asked for.
        channel: usize,
        /// Number of inputs of the system.
        inputs: usize,
    },
    /// A problem is larger than a dense method supports.
    #[error("{what} needs n <= {max}, got n = {n}")]
    TooLarge {
        /// The method.
        what: &'static str,
        /// The size asked for.
        n: usize,
        /// The largest supported size.
        max: usize,
    },
    /// A Lyapunov equation has no unique solution (the operator is singular).
    #[error("{equation} Lyapunov equation is singular: eigenvalues {detail}")]
    SingularLyapunov {
        /// `"continuous"` or `"discrete"`.
        equation: &'static str,
        /// Which eigenvalue condition failed, with the numbers.
        detail: String,
    },
    /// An iterative method did not converge.
    #[error("{method} did not converge after {iterations} iterations")]
    NoConvergence {
        /// The method.
        method: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// A dense linear-algebra kernel failed.
    #[error("numerical failure in {operation}: {reason}")]
    Numerical {
        /// What was being computed.
        operation: &'static str,
        /// What went wrong.
        reason: String,
    },
}

/// Result alias for this crate.
pub type Result<T, E = VerifyError> = std::result::Result<T, E>;

/// Checks that every entry of `m` is finite.
pub(crate) fn check_finite(what: &'static str, m: faer::MatRef<'_, f64>) -> Result<()> {
    for row in 0..m.nrows() {
        for col in 0..m.ncols() {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(VerifyError::NonFinite {
                    what,
                    row,
                    col,
                    value,
                });
            }
        }
    }
    Ok(())
}
