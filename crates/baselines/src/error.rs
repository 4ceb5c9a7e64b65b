//! The error type of `s2c-baselines`: one `#[non_exhaustive]` enum, [`BaselineError`], with
//! the errors of `s2c-lti` and `s2c-verify` wrapped through `#[from]`.
//!
//! # References
//! - The project's developers' guide (typed errors naming the field at fault).

use s2c_lti::LtiError;
use s2c_verify::VerifyError;

/// Everything that can go wrong when designing a baseline controller.
///
/// Bad input names the matrix or option at fault; a numerical failure (no stabilising
/// Riccati solution, an iteration that does not converge) is a variant too, never a panic.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BaselineError {
    /// An error from `s2c-lti` (building a model, a Tustin map, eigenvalues, ...).
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// An error from `s2c-verify` (H∞ norm, Lyapunov equation, ...).
    #[error(transparent)]
    Verify(#[from] VerifyError),
    /// A matrix argument has the wrong shape.
    #[error("matrix {matrix} has shape {}x{}, expected {}x{}", actual.0, actual.1, expected.0, expected.1)]
    Dimension {
        /// Name of the matrix (`"A"`, `"R"`, ...).
        matrix: &'static str,
        /// Expected `(rows, cols)`.
        expected: (usize, usize),
        /// Actual `(rows, cols)`.
        actual: (usize, usize),
    },
    /// A matrix (or vector) argument has a NaN or infinite entry.
    #[error("matrix {matrix} has a non-finite entry {value} at ({row}, {col})")]
    NonFinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error("matrix {matrix} is not symmetric: max |M_ij - M_ji| = {asymmetry:.3e} exceeds {tolerance:.3e}")]
    NotSymmetric {
        /// Name of the matrix.
        matrix: &'static str,
        /// The largest asymmetry found.
        asymmetry: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A matrix that must be positive semidefinite has a clearly negative eigenvalue.
    #[error("matrix {matrix} is not positive semidefinite: smallest eigenvalue {min_eigenvalue:.6e} is below -{tolerance:.3e}")]
    NotPositiveSemidefinite {
        /// Name (or formula) of the matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A matrix that must be positive definite is not (to working precision).
    #[error("matrix {matrix} is not positive definite: smallest eigenvalue {min_eigenvalue:.6e}")]
    NotPositiveDefinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The Riccati equation has no stabilising solution (or none that can be computed
    /// reliably), for the reason given.
    #[error("no stabilising Riccati solution: {reason}")]
    NoStabilisingSolution {
        /// Why, with the numbers.
        reason: String,
    },
    /// A computed Riccati solution fails the residual check.
    #[error("Riccati residual {residual:.3e} exceeds the tolerance {tolerance:.3e}")]
    ResidualTooLarge {
        /// The relative Frobenius residual.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The initial gain of Newton–Kleinman does not stabilise `A + B K₀`.
    #[error("initial gain K0 does not stabilise A + B K0: spectral abscissa {abscissa:.6e}")]
    InitialGainNotStabilising {
        /// `max Re λ(A + B K₀)`.
        abscissa: f64,
    },
    /// An iterative method did not converge.
    #[error("{method} did not converge after {iterations} iterations")]
    NoConvergence {
        /// The method.
        method: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// An option is out of its valid range.
    #[error("option `{option}` = {value} is invalid: it must be {expected}")]
    InvalidOption {
        /// Name of the option field.
        option: &'static str,
        /// The offending value (integers shown as floats).
        value: f64,
        /// What the option must be.
        expected: &'static str,
    },
    /// The plant lacks a channel a design needs (e.g. the PID needs y₁, u₁ and w₁).
    #[error("plant {plant:?} has no {channel}: {what} needs it")]
    MissingChannel {
        /// Name of the plant.
        plant: String,
        /// The missing channel, e.g. `"measured output y1"`.
        channel: &'static str,
        /// The design that needs it.
        what: &'static str,
    },
    /// A feedback loop is not well posed: `1 + D_K D22` is (near) zero.
    #[error("feedback loop is ill-posed: 1 + D_K * D22[0,0] = {value:.3e}")]
    IllPosedLoop {
        /// The value of `1 + D_K D22₁₁`.
        value: f64,
    },
    /// The margin analysis needs a single-input single-output continuous-time loop.
    #[error("loop gain must be a continuous-time SISO model, got {inputs} inputs and {outputs} outputs ({time})")]
    NotSiso {
        /// Inputs of the model.
        inputs: usize,
        /// Outputs of the model.
        outputs: usize,
        /// Its time domain.
        time: &'static str,
    },
    /// The loop gain `L(jω)` cannot be evaluated (`jωI − A_L` singular to working
    /// precision) at most frequencies of the margin grid, so crossings cannot be located.
    #[error("loop gain L(jw) cannot be evaluated at {failed} of {points} grid frequencies in [{lo:.3e}, {hi:.3e}] rad/s (jwI - A_L singular to working precision): margins would be unreliable")]
    LoopNotEvaluable {
        /// Grid frequencies where the evaluation failed.
        failed: usize,
        /// Grid frequencies in all.
        points: usize,
        /// Lowest grid frequency (rad/s).
        lo: f64,
        /// Highest grid frequency (rad/s).
        hi: f64,
    },
}

/// Result alias for this crate.
pub type Result<T, E = BaselineError> = std::result::Result<T, E>;
