//! # s2c-lti
//!
//! LTI models and generalised plants for s2c: checked constructors, JSON in the COMPleib
//! schema, the bundled COMPleib catalogue, eigenvalues, the matrix exponential and
//! discretisation (Tustin and zero-order hold, both directions).
//!
//! # References
//! - method.md §1 (plant) and §3 (Tustin map) of this project.
//! - F. Leibfritz, *COMPleib*, Universität Trier, 2004.
//! - N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//!   SIAM J. Matrix Anal. Appl. 26(4), 2005.
#![warn(missing_docs)]

pub mod analysis;
pub mod compleib;
pub mod discretize;
pub mod error;
pub mod expm;
pub mod json;
mod linalg;
pub mod logm;
pub mod model;

pub use analysis::{eigenvalues, spectral_abscissa, spectral_radius};
pub use discretize::{c2d, d2c, discrete_gain, Method, TUSTIN_MIN_RCOND};
pub use error::{LtiError, Result};
pub use expm::{expm, expm_into, ExpmWorkspace};
pub use json::PlantReadOptions;
pub use logm::logm;
pub use model::{Plant, PlantDims, PlantMatrices, StateSpace, TimeDomain};
pub use num_complex::Complex64;
