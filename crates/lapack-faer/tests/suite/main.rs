//! The crate's integration tests, one binary: each module was its own test target,
//! and one link per crate keeps the build small (66 binaries filled CI's disk).

mod blas_differential;
mod clarabel_sdp;
mod common;
mod lapack_differential;
