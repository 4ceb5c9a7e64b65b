//! Proposals: what an adapter (the deterministic [`crate::HeuristicAdapter`] or a
//! language-model agent) suggests for the next iteration.
//!
//! A proposal is only a suggestion. [`crate::guard::apply`] decides what is applied:
//!
//! ```text
//!   Proposal { target_updates, requirement_relaxations, stop, rationale }
//!     ──apply──▶ DesignTargets′ + accepted relaxations + clamped/rejected updates
//! ```
//!
//! A proposal serialises to and from JSON (snake_case), so an agent crate can ask a model
//! for this shape directly:
//!
//! ```json
//! { "target_updates": [{"field": "alpha", "value": 0.23, "reason": "trade speed for damping"}],
//!   "requirement_relaxations": [{"requirement": "settling_time", "target": 17.0,
//!                                "reason": "allow more damping"}],
//!   "stop": null,
//!   "rationale": "overshoot dominates" }
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (prompt) and Appendix "NN1
//!   Showcase" (the model's `updates` and `final_decision` objects).
//! - docs/method.md §5.

use serde::{Deserialize, Serialize};

use crate::requirements::RequirementKind;
use crate::targets::TargetField;

/// A proposed new value of one design target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetUpdate {
    /// The knob.
    pub field: TargetField,
    /// Its proposed new value.
    #[serde(with = "s2c_json::float")]
    pub value: f64,
    /// Why.
    #[serde(default)]
    pub reason: String,
}

/// A proposed relaxation of one user requirement (a new, less demanding target).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelaxationRequest {
    /// The requirement.
    pub requirement: RequirementKind,
    /// Its proposed new target.
    #[serde(with = "s2c_json::float")]
    pub target: f64,
    /// Why.
    #[serde(default)]
    pub reason: String,
}

/// Why an adapter recommends ending the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StopReason {
    /// Every requirement is met: emit this design.
    RequirementsMet,
    /// The last designs brought no real improvement: accept the best design.
    NoImprovement,
    /// No knob can move in a useful direction any more: accept the best design.
    NothingToAdjust,
    /// The iteration budget N_max is used up: accept the best design.
    IterationLimit,
    /// The adapter judges the violation to be a limitation of the synthesis method (the
    /// paper's NN1 "accept current design"): accept the best design.
    LimitationIdentified,
}

impl StopReason {
    /// True for every reason but [`StopReason::RequirementsMet`]: the loop should
    /// return [`crate::DesignMemory::best`] with its violations.
    pub fn accepts_best_design(self) -> bool {
        !matches!(self, StopReason::RequirementsMet)
    }
}

/// An adapter's suggestion for the next iteration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Proposal {
    /// New values for design targets.
    #[serde(default)]
    pub target_updates: Vec<TargetUpdate>,
    /// Requirement relaxations (reported, never used to judge convergence).
    #[serde(default)]
    pub requirement_relaxations: Vec<RelaxationRequest>,
    /// A recommendation to stop, if any.
    #[serde(default)]
    pub stop: Option<StopReason>,
    /// The reasoning, in words.
    #[serde(default)]
    pub rationale: String,
}
