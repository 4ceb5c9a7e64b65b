//! # s2c-codegen
//!
//! The CodeGen role of s2c: from a designed static state feedback
//!
//! ```text
//!   u = K x,   K ∈ R^{nu × nx}     (K = K_d, the discrete gain, for a discrete plant)
//! ```
//!
//! and its certificate, emit a self-contained controller in Rust (a `no_std`-compatible
//! module), Python (the paper's `HInfController` class, no numpy) or C99 (header and
//! source, no allocation). K is written with exact float literals, so the emitted code
//! computes u_i = Σ_j K_ij x_j with bit-for-bit the same K. Every file states the sign
//! convention, the plant's name and SHA-256 hash, the generator version and date, γ,
//! γ_c, the recomputed ‖T_zw‖∞ and whether the design is certified, the decay rate and
//! the closed-loop poles. For a discrete plant designed through its Tustin image the text
//! says exactly what docs/method.md §3 allows: the image is LMI-certified, while the discrete
//! loop's spectral radius and H∞ norm are verified, not certified.
//!
//! A dynamic output-feedback controller (docs/method.md §5c) is emitted in discrete time,
//! `x_k[k+1] = A_d x_k[k] + B_d y[k]`, `u[k] = C_d x_k[k] + D_d y[k]`, by
//! [`emit_dynamic`] ([`dynamic`]).
//!
//! The crate depends on nothing numeric; the caller converts its design report into a
//! [`ControllerArtifact`]. Nothing here reads a clock, so output is reproducible.
//!
//! ```
//! use s2c_codegen::*;
//! let cert = CertificateSummary {
//!     gamma: 2.0, gamma_certified: 2.002, hinf_recomputed: 1.99, decay_rate: 0.0,
//!     max_re_eig: -1.0, psi_max_eig: -1e-7, x_min_eig: 0.1, certified: true,
//!     certified_image: true, discrete_spectral_radius: None, discrete_hinf: None,
//!     reason: None,
//! };
//! let plant_json = br#"{"name": "demo"}"#;
//! let a = ControllerArtifact::new("demo", &plant_hash(plant_json), vec![vec![-3.0, 0.5]],
//!     SampleTime::Continuous, cert, vec![Pole { re: -1.0, im: 0.0 }, Pole { re: -2.0, im: 0.0 }],
//!     "s2c 0.1.0", "2026-12-14")?;
//! let files = emit(&a, "python".parse()?)?;
//! assert_eq!(files[0].name, "demo_controller.py");
//! assert!(files[0].contents.contains("class HInfController"));
//! assert!(files[0].contents.contains("u = K x"));
//! # Ok::<(), CodegenError>(())
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), §"CodeGen" and Algorithm 1 (`CodeGen.generate(K, P, python)`).
//! - docs/method.md (this project) §3 (discrete plants: what is certified and what only
//!   verified) and §4 (the certificate check).
//! - Issue 7 of this project, "Build" item 3.
#![warn(missing_docs)]

pub mod artifact;
pub mod doc;
pub mod dynamic;
pub mod emit;
pub mod error;
pub mod hash;
pub mod text;
pub mod write;

pub use artifact::{CertificateSummary, ControllerArtifact, Pole, RequirementLine, SampleTime};
pub use doc::{
    certificate_text, DISCRETE_STATEMENT, DISCRETE_STATEMENT_NATIVE,
    DISCRETE_STATEMENT_UNCERTIFIED, NOT_CERTIFIED_BANNER,
};
pub use dynamic::{emit_dynamic, Discretisation, DynamicCertificate, DynamicControllerArtifact};
pub use emit::{emit, write_files, GeneratedFile, Language};
pub use error::CodegenError;
pub use hash::{plant_hash, sha256};
pub use text::float_literal;
pub use write::{write_all_atomic, write_atomic};
