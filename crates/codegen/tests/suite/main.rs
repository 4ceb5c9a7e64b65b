//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod artifact;
mod common;
mod compile;
mod dynamic;
mod serde_roundtrip;
mod write;
