//! TEMPORARY shim until s2c-lti's discretisation lands.
#![allow(missing_docs, dead_code)]
use faer::{Mat, MatRef};
use s2c_lti::{LtiError, Plant};
pub(crate) fn tustin_image(_p: &Plant) -> Result<Plant, LtiError> {
    Err(LtiError::WrongTimeDomain { operation: "tustin (not yet wired)", expected: "continuous", actual: "discrete" })
}
pub(crate) fn discrete_gain(_k: MatRef<'_, f64>, _b: MatRef<'_, f64>, _a: MatRef<'_, f64>) -> Result<Mat<f64>, LtiError> {
    Err(LtiError::WrongTimeDomain { operation: "discrete_gain (not yet wired)", expected: "continuous", actual: "discrete" })
}
