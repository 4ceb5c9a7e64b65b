//! # s2c
//!
//! From plain-language requirements to certified H∞ state-feedback controllers.
//!
//! This root crate is the thin facade and orchestration layer of the workspace: it
//! re-exports the member crates so that a downstream project depends on one crate.
//!
//! - [`lti`]: plants, discretisation, the COMPleib catalogue;
//! - [`lmi`]: LMI modelling and certified H∞ state-feedback synthesis;
//! - [`verify`]: norms, simulation and Monte Carlo metrics;
//! - [`adapt`]: requirements, design targets and guardrails.
#![warn(missing_docs)]

pub use s2c_adapt as adapt;
pub use s2c_lmi as lmi;
pub use s2c_lti as lti;
pub use s2c_verify as verify;
