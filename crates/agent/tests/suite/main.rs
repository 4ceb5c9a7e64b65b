//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk). The tests
//! of the HTTP backends need the `http` feature (on by default); the rest also runs with
//! `--no-default-features`.

#[cfg(feature = "http")]
mod backends;
mod common;
mod fuzz;
mod json;
#[cfg(feature = "http")]
mod llm_hardening;
mod replay;
mod rules;
mod spec;
mod specint_table;
