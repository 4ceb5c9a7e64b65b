//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod brl_reference;
mod conditioning;
mod fixed_gain;
mod gain_bound;
mod infeasible;
mod kkt_solver;
mod lowering;
mod memory;
mod misuse;
mod native_discrete;
mod output_feedback;
mod recentring;
mod retries;
mod riccati;
