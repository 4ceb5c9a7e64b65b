//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod care_analytic;
mod care_props;
mod lqr_reference;
mod margins;
mod nelder_mead;
mod pid;
