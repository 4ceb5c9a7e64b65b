//! The facade's integration tests, one binary: the repository's documentation stands on
//! its own, and the facade re-exports what a user needs.

mod docs_refs;
mod facade;
