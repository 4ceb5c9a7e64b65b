//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod batch;
mod cli;
mod common;
mod design;
mod exit_codes;
mod io;
mod llm;
mod norm;
mod output_feedback;
mod outputs;
mod report;
mod synth;
