//! # s2c-lti
//!
//! LTI models and generalised plants for s2c: checked constructors, JSON in the COMPleib
//! schema, the bundled COMPleib catalogue, eigenvalues, the matrix exponential and
//! discretisation (Tustin and zero-order hold, both directions).
//!
//! # References
//! - method.md §1 (plant) and §3 (Tustin map) of this project.
//! - F. Leibfritz, *COMPleib*, Universität Trier, 2004.
#![warn(missing_docs)]

pub mod error;
pub mod model;

pub use error::{LtiError, Result};
pub use model::{Plant, PlantDims, PlantMatrices, StateSpace, TimeDomain};
pub use num_complex::Complex64;
