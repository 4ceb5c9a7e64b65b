//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod common;
mod hinf_accuracy;
mod lyapunov;
mod lyapunov_schur;
mod montecarlo;
mod norms_analytic;
mod norms_props;
mod reference_ab13dd;
mod serde_roundtrip;
mod simulation;
