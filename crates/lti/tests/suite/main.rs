//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod analysis;
mod common;
mod compleib;
mod discretize;
mod expm;
mod fuzz;
mod json;
mod model;
mod serde_roundtrip;
mod stability;
