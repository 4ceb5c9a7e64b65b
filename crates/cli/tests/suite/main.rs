//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod cli;
mod common;
mod design;
mod exit_codes;
mod io;
mod norm;
mod outputs;
mod report;
mod synth;
