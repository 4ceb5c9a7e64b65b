//! The deterministic advisor: `s2c-adapt`'s [`HeuristicAdapter`] behind the
//! [`DesignAdvisor`] trait.
//!
//! ```text
//!   P_i = HeuristicAdapter::propose(R, T_i, V_i, memory, i)
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (the strategy the heuristic
//!   encodes).
//! - docs/method.md §5.

use s2c_adapt::HeuristicAdapter;

use crate::error::AgentError;
use crate::traits::{AdviceRequest, DesignAdvisor};
use crate::types::{Advice, Provenance, Usage};

/// The deterministic advisor (the default).
///
/// ```
/// use s2c_adapt::*;
/// use s2c_agent::{AdviceRequest, DesignAdvisor, HeuristicAdvisor, PlantSummary};
/// let req = Requirements::from_json(r#"{"overshoot": {"target": 0.1}}"#)?;
/// let targets = DesignTargets::from_requirements(&req);
/// let memory = DesignMemory::new();
/// let plant = PlantSummary::default();
/// let advice = HeuristicAdvisor::default().advise(&AdviceRequest {
///     requirements: &req, targets: &targets, violations: &[], memory: &memory,
///     iteration: 1, plant: &plant }).unwrap();
/// assert_eq!(advice.proposal.stop, Some(StopReason::RequirementsMet));
/// # Ok::<(), AdaptError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeuristicAdvisor {
    /// The adapter (its options are public).
    pub adapter: HeuristicAdapter,
}

impl DesignAdvisor for HeuristicAdvisor {
    fn advise(&self, r: &AdviceRequest<'_>) -> Result<Advice, AgentError> {
        let proposal = self.adapter.propose(
            r.requirements,
            r.targets,
            r.violations,
            r.memory,
            r.iteration,
        )?;
        Ok(Advice {
            proposal,
            proposer: Provenance::RuleBased,
            raw_reply: None,
            fallback: None,
            usage: Usage::default(),
            probes: Vec::new(),
        })
    }

    fn name(&self) -> String {
        "heuristic".to_string()
    }
}
