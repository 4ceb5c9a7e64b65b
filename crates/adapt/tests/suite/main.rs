//! Integration tests of s2c-adapt (one binary, several modules, to keep linking cheap).

mod common;
mod floor;
mod guard;
mod heuristic;
mod json;
mod memory;
mod serde_roundtrip;
mod severity;
