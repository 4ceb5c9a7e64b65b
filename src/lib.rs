//! # s2c
//!
//! From plain-language requirements to certified H∞ state-feedback controllers.
//!
//! This root crate is the thin orchestration layer and facade of the workspace. It runs
//! the S2C loop ([`Designer`]) over the member crates and re-exports them, so that a
//! downstream project depends on one crate:
//!
//! - [`lti`]: plants, discretisation, the COMPleib catalogue;
//! - [`lmi`]: LMI modelling and certified H∞ state-feedback synthesis (Solv);
//! - [`verify`]: norms, simulation and Monte Carlo metrics (Tester);
//! - [`adapt`]: requirements, design targets and guardrails (Adapt, deterministic core);
//! - [`agent`]: the SpecInt and Adapt roles behind traits, with optional LLM backends;
//! - [`codegen`]: Rust, Python and C controllers carrying their certificate (CodeGen);
//! - [`baselines`]: CARE, LQR–H2 and PID, the experiment's comparison methods.
//!
//! [`experiment`] reruns the paper's experiment (experiment.md) over six methods.
//!
//! ```
//! let report = s2c::Designer::builder()
//!     .compleib("NN1")
//!     .requirements_text(s2c::NN1_REQUIREMENTS)
//!     .build()?
//!     .run()?;
//! assert!(report.certified);
//! println!("{}", report.to_markdown());
//! # Ok::<(), s2c::DesignError>(())
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`): "From Natural Language to Certified H-infinity
//!   Controllers: Integrating LLM Agents with LMI-Based Synthesis".
//! - method.md of this project: the precise definitions and the paper's errata.
#![warn(missing_docs)]

pub mod artifact;
pub mod designer;
pub mod error;
pub mod experiment;
pub mod report;

pub use artifact::controller_artifact;
pub use designer::{Designer, DesignerBuilder, DesignerOptions, Observer};
pub use error::{DesignError, Result};
pub use report::{DesignReport, IterationRecord, Outcome};

pub use s2c_adapt as adapt;
pub use s2c_agent as agent;
pub use s2c_baselines as baselines;
pub use s2c_codegen as codegen;
pub use s2c_lmi as lmi;
pub use s2c_lti as lti;
pub use s2c_verify as verify;

/// The paper's NN1 requirement sentence (appendix "NN1 Showcase", "Natural Language
/// Requirements"), the reference input of the quick start.
pub const NN1_REQUIREMENTS: &str = "Design a robust H-infinity controller for the NN1 system with the following requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time (target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm less than 20); Ensure adequate stability margins with decay rate α ≥ 0.25.";
