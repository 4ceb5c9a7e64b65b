//! The crate's integration tests, one binary (one link per crate keeps the build small).

mod broken_llm;
mod certification;
mod certified_requirements;
mod codegen;
mod designer;
mod html_report;
mod output_feedback;
mod overshoot_bound;
mod serde_roundtrip;
mod soak;
mod unstabilisable;
