//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod broken_llm;
mod codegen;
mod designer;
mod docs_refs;
mod experiment;
mod overshoot_bound;
