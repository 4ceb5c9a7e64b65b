//! # s2c-lmi
//!
//! A small LMI modelling layer over clarabel, and certified H∞ state-feedback synthesis
//! (the Solv role of s2c) on top of it.
//!
//! - [`expr`]: decision variables and affine matrix expressions;
//! - [`problem`]: LMI problems, their lowering to clarabel's PSD-triangle cones, and
//!   the typed solve status;
//! - [`synthesis`]: the bounded-real-lemma synthesis of docs/method.md §2;
//! - [`riccati`]: its Riccati path (γ-iteration on the H∞ Riccati equation, docs/method.md
//!   §2a), certified by the same re-check;
//! - [`certificate`]: the independent re-check of a returned design;
//! - [`output_feedback`]: full-order dynamic output-feedback H∞ synthesis by the change
//!   of variables of Scherer, Gahinet & Chilali (docs/method.md §5c), certified on the
//!   closed loop it builds;
//! - [`analysis`]: certificates for a fixed gain (docs/method.md §5a): the analysis
//!   bounded-real lemma's level γ_a, the state envelope (κ, α) with its overshoot and
//!   settling bounds, and the decay rate.
//!
//! # BLAS/LAPACK
//!
//! By default (feature `pure-rust-lapack`) clarabel's dense linear algebra runs on
//! `s2c-lapack-faer`: pure Rust, no native library. A project that links a system
//! OpenBLAS anyway can switch:
//!
//! ```toml
//! s2c-lmi = { version = "0.1", default-features = false, features = ["system-openblas"] }
//! ```
//!
//! which needs the library installed (Debian: `libopenblas-dev`). The two features are
//! exclusive: both define `dgemm_` and friends.
//!
//! # References
//! - S. Boyd et al., *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994.
//! - docs/method.md §2 of this project (the synthesis LMI).
#![warn(missing_docs)]

#[cfg(all(feature = "pure-rust-lapack", feature = "system-openblas"))]
compile_error!("features `pure-rust-lapack` and `system-openblas` are exclusive: both define the BLAS/LAPACK symbols");

// Keep the system OpenBLAS linked when it provides the symbols.
#[cfg(feature = "system-openblas")]
extern crate openblas_src as _;

pub mod error;
pub mod expr;
pub mod problem;

pub use error::{LmiError, Result};
pub use expr::{FullVar, MatExpr, Scalar, SymmetricVar};
pub use problem::{
    kkt_memory_estimate, KktSolver, LmiProblem, Solution, SolveInfo, SolveStatus, SolverSettings,
    DEFAULT_MEMORY_LIMIT,
};
pub mod analysis;
pub mod certificate;
pub mod output_feedback;
pub mod riccati;
pub mod synthesis;

pub use analysis::{
    decay_certificate, envelope_curve, hinf_certificate, min_envelope, settling_envelope,
    AnalysisOptions, DecayCertificate, Envelope, HinfCertificate,
};
pub use certificate::{check_certificate, Certificate};
pub use output_feedback::{
    check_output_feedback, hinf_output_feedback, OutputFeedbackCertificate, OutputFeedbackDesign,
    OutputFeedbackOptions, OutputFeedbackSynthesis,
};
pub use riccati::{riccati_state_feedback, RiccatiNotApplicable, RiccatiOutcome};
pub use synthesis::{
    hinf_state_feedback, DiscreteGain, DiscreteMethod, HinfConstraints, HinfOptions, MarginScaling,
    StateFeedbackDesign, Synthesis, SynthesisMethod, SynthesisSettings,
};
