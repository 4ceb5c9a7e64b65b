//! # s2c-lti
//!
//! LTI models and generalised plants for s2c: checked constructors ([`model`]), JSON in
//! the COMPleib schema ([`json`]), the bundled COMPleib catalogue ([`compleib`]),
//! eigenvalues, stability and `G(s) = C (sI − A)⁻¹ B + D` ([`analysis`]), the matrix
//! exponential ([`mod@expm`]) and logarithm ([`mod@logm`]), the stable subspace of a
//! Hamiltonian and its Riccati solution by the matrix sign function ([`hamiltonian`]), and discretisation by Tustin
//! and zero-order hold in both directions, with the discrete gain of docs/method.md §3
//! ([`discretize`]). Every failure is an [`LtiError`] naming the matrix or field at fault.
//!
//! ```
//! use s2c_lti::{compleib, Method};
//! let dis5 = compleib::plant("DIS5").unwrap();          // discrete, T = 1 s
//! let image = dis5.d2c(Method::TUSTIN).unwrap();         // docs/method.md §3
//! let back = image.c2d(Method::TUSTIN, 1.0).unwrap();
//! assert!((back.a()[(0, 0)] - dis5.a()[(0, 0)]).abs() < 1e-12);
//! ```
//!
//! # References
//! - docs/method.md §1 (plant), §3 (Tustin map, discrete gain), §8 (ZOH round trip) of this
//!   project.
//! - F. Leibfritz, *COMPleib*, Universität Trier, 2004.
//! - N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//!   SIAM J. Matrix Anal. Appl. 26(4), 2005.
//! - N. J. Higham, *Functions of Matrices: Theory and Computation*, SIAM, 2008.
//! - A. H. Al-Mohy and N. J. Higham, "Improved inverse scaling and squaring algorithms for
//!   the matrix logarithm", SIAM J. Sci. Comput. 34(4), 2012.
//! - SciPy, `scipy.signal.cont2discrete`.
#![warn(missing_docs)]

pub mod analysis;
pub mod compleib;
pub mod discretize;
pub mod error;
pub mod expm;
pub mod hamiltonian;
pub mod json;
pub mod linalg;
pub mod logm;
pub mod model;

/// The faer version whose `Mat` and `MatRef` appear in this crate's API (and in the other
/// s2c crates'); use `s2c_lti::faer` to build matrices without a version mismatch.
pub use faer;

pub use analysis::{
    decay_rate, discrete_stability_tolerance, eigenvalues, spectral_abscissa, spectral_radius,
    stability_tolerance, uncontrollable_unstable_mode, UncontrollableMode,
};
pub use discretize::{c2d, d2c, discrete_gain, Method, TUSTIN_MIN_RCOND};
pub use error::{LtiError, Result};
pub use expm::{expm, expm_into, ExpmWorkspace};
pub use json::PlantReadOptions;
pub use logm::logm;
pub use model::{Plant, PlantDims, PlantMatrices, StateSpace, TimeDomain};
pub use num_complex::Complex64;
