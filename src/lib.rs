//! # s2c
//!
//! From plain-language requirements to certified H∞ state-feedback controllers.
//!
//! This root crate is the thin facade and orchestration layer of the workspace: it
//! re-exports the member crates so that a downstream project depends on one crate.
#![warn(missing_docs)]

pub use s2c_lti as lti;
