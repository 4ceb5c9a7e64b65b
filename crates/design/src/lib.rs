//! # s2c-design
//!
//! The S2C design loop (docs/method.md §5) over the member crates: requirements in, a
//! verified state-feedback gain out, with a report that says what was asked, what each
//! iteration did and what the delivered design certifies.
//!
//! - [`Designer`]: the loop (SpecInt → Solv → Tester → Adapt), built by
//!   [`Designer::builder`];
//! - [`verify_design`]: the independent check of one synthesised design (the glue of
//!   `s2c-lmi` and `s2c-verify`, docs/method.md §3–§4);
//! - [`DesignReport`]: the report as plain data (serde, both ways), rendered by
//!   [`DesignReport::to_markdown`];
//! - [`controller_artifact`] and [`artifact_from_design`]: the input of `s2c-codegen`,
//!   from a report or from a stand-alone synthesis.
//!
//! ```
//! let report = s2c_design::Designer::builder()
//!     .compleib("NN1")
//!     .requirements_text(s2c_design::NN1_REQUIREMENTS)
//!     .build()?
//!     .run()?;
//! assert!(report.certified);
//! println!("{}", report.to_markdown());
//! # Ok::<(), s2c_design::DesignError>(())
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`): "From Natural Language to Certified H-infinity
//!   Controllers: Integrating LLM Agents with LMI-Based Synthesis", Algorithm "S2C
//!   Iterative Design Pipeline".
//! - docs/method.md of this project: the precise definitions and the paper's errata.
#![warn(missing_docs)]

pub mod artifact;
pub mod designer;
pub mod diagnosis;
pub mod error;
mod html;
mod markdown;
pub mod output_feedback;
pub mod plots;
pub mod report;
pub mod search;
pub mod verification;

pub use artifact::{artifact_from_design, controller_artifact};
pub use designer::{Designer, DesignerBuilder, DesignerOptions, Observer};
pub use diagnosis::{diagnose, ConflictDiagnosis, Frontier, FrontierPoint};
pub use error::{DesignError, Result};
pub use output_feedback::{verify_output_feedback, ControllerMatrices, OutputFeedbackReport};
pub use plots::Figure;
pub use report::{DesignReport, IterationRecord, Outcome};
pub use search::{SearchAdvisor, SearchOptions};
pub use verification::{
    certify_gain, verify_design, DiscreteLoopReport, GainCertificates, VerificationReport,
    VerifyOptions,
};

/// The paper's NN1 requirement sentence (appendix "NN1 Showcase", "Natural Language
/// Requirements"), the reference input of the quick start.
pub const NN1_REQUIREMENTS: &str = "Design a robust H-infinity controller for the NN1 system with the following requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time (target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm less than 20); Ensure adequate stability margins with decay rate α ≥ 0.25.";
