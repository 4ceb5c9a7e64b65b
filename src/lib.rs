//! # s2c
//!
//! From plain-language requirements to certified H∞ state-feedback controllers.
//!
//! This root crate is a facade: it re-exports the member crates so that a downstream
//! project depends on one crate, and chooses the optional parts by feature.
//!
//! | re-export | crate | what |
//! |---|---|---|
//! | [`lti`] | `s2c-lti` | plants, discretisation, the COMPleib catalogue |
//! | [`lmi`] | `s2c-lmi` | LMI modelling and certified H∞ state-feedback synthesis (Solv) |
//! | [`verify`] | `s2c-verify` | norms, simulation and Monte Carlo metrics (Tester) |
//! | [`adapt`] | `s2c-adapt` | requirements, design targets and guardrails (Adapt) |
//! | [`agent`] | `s2c-agent` | the SpecInt and Adapt roles behind traits, LLM backends |
//! | [`codegen`] | `s2c-codegen` | Rust, Python and C controllers with their certificate |
//! | [`design`] | `s2c-design` | the design loop [`Designer`] and its [`DesignReport`] |
//! | [`json`] | `s2c-json` | the JSON conventions (non-finite floats, schema version) |
//! | `experiment` | `s2c-experiment` | the paper's experiment (feature `experiment`) |
//! | [`faer`] | `faer` | the linear-algebra crate whose `Mat` the API uses |
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `llm` | on | the HTTP backends of `s2c-agent` (OpenAI-compatible, Anthropic, Ollama) and their TLS stack; without it the rule-based agents and the replay backend remain |
//! | `experiment` | off | `s2c::experiment`, the paper's experiment and its baselines |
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
//! - docs/method.md of this project: the precise definitions and the paper's errata.
#![warn(missing_docs)]

pub use s2c_design::{
    artifact_from_design, controller_artifact, verify_design, DesignError, DesignReport, Designer,
    DesignerBuilder, DesignerOptions, IterationRecord, Observer, Outcome, Result, SearchAdvisor,
    SearchOptions, VerificationReport, VerifyOptions, NN1_REQUIREMENTS,
};
pub use s2c_design::{verify_output_feedback, ControllerMatrices, OutputFeedbackReport};

pub use faer;
pub use s2c_adapt as adapt;
pub use s2c_agent as agent;
pub use s2c_codegen as codegen;
pub use s2c_design as design;
#[cfg(feature = "experiment")]
pub use s2c_experiment as experiment;
pub use s2c_json as json;
pub use s2c_lmi as lmi;
pub use s2c_lti as lti;
pub use s2c_verify as verify;
