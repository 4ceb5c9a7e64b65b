//! The crate's integration tests, one binary.

mod experiment;
mod search;
