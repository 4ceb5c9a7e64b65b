//! The three agent traits.
//!
//! ```text
//!   SpecInterpreter:  (text, plant)                                   → Requirements + provenance
//!   DesignAdvisor:    (R, T_i, V_i, memory, i, plant)                  → Proposal P_i
//!   ChatBackend:      messages                                        → completion + usage
//! ```
//!
//! All are `Send + Sync`, with blanket impls for `&T`, `Box<T>` and `Arc<T>` (also `T: ?Sized`, so
//! `Box<dyn SpecInterpreter>` is itself a `SpecInterpreter`).
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), §"SpecIntAgent", §"AdaptAgent" and Algorithm "S2C
//!   Iterative Design Pipeline" (`SpecInt.parse_requirements`, `AdaptAgent.refine_specs`).
//! - docs/method.md §5 and §7.

use std::time::Duration;

use s2c_adapt::{DesignMemory, DesignTargets, Requirements, Violation};

use crate::error::AgentError;
use crate::types::{Advice, ChatRequest, Completion, Interpretation, Metered, PlantSummary, Usage};

/// Reads plain-language requirements into [`Requirements`].
pub trait SpecInterpreter: Send + Sync {
    /// Interprets `text` for `plant`.
    ///
    /// # Errors
    /// [`AgentError::Unreadable`] quoting the phrase that cannot be read. LLM
    /// interpreters fall back to the rule-based one on model failures, so they fail only
    /// when that one does.
    fn interpret(&self, text: &str, plant: &PlantSummary) -> Result<Interpretation, AgentError>;

    /// A short name for reports.
    fn name(&self) -> String {
        "spec-interpreter".to_string()
    }

    /// Model usage summed over all calls so far (zero for deterministic interpreters).
    fn usage(&self) -> Usage {
        Usage::default()
    }
}

/// The inputs of one adaptation step (docs/method.md §5).
#[derive(Debug, Clone, Copy)]
pub struct AdviceRequest<'a> {
    /// The user's original requirements.
    pub requirements: &'a Requirements,
    /// The targets of the design just checked.
    pub targets: &'a DesignTargets,
    /// Its violations against the original requirements.
    pub violations: &'a [Violation],
    /// The design memory (already holding that design).
    pub memory: &'a DesignMemory,
    /// The adaptation iteration, from 1.
    pub iteration: u32,
    /// The plant.
    pub plant: &'a PlantSummary,
}

/// Proposes the next design targets.
pub trait DesignAdvisor: Send + Sync {
    /// Proposes for `request`. The proposal must still go through
    /// `s2c_adapt::apply_with_floor`.
    ///
    /// # Errors
    /// [`AgentError::Adapt`] for bad input (e.g. iteration 0). LLM advisors fall back to
    /// the heuristic one on model failures.
    fn advise(&self, request: &AdviceRequest<'_>) -> Result<Advice, AgentError>;

    /// A short name for reports.
    fn name(&self) -> String {
        "design-advisor".to_string()
    }

    /// The relative change limit ℓ the guardrails apply to this advisor's target updates
    /// at `iteration`; `None` (the default) is the band limit of docs/method.md §5 (10 %,
    /// 20 %, 40 %). Only an advisor that has solved and measured each step it proposes
    /// should claim more (`s2c_adapt::apply_within`).
    fn change_limit(&self, iteration: u32) -> Option<f64> {
        let _ = iteration;
        None
    }

    /// Model usage summed over all calls so far (zero for deterministic advisors).
    fn usage(&self) -> Usage {
        Usage::default()
    }
}

/// A chat-completion service.
pub trait ChatBackend: Send + Sync {
    /// Sends `request` and returns the reply.
    ///
    /// # Errors
    /// Transport, timeout, HTTP, size and JSON errors of the provider.
    fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError>;

    /// The model name.
    fn model(&self) -> String;

    /// Like [`Self::complete`], but also reports the usage of a failed attempt (requests
    /// sent, time waited). The default can only report usage on success.
    fn complete_metered(&self, request: &ChatRequest) -> Metered {
        let result = self.complete(request);
        let usage = result.as_ref().map(|c| c.usage).unwrap_or_default();
        Metered { result, usage }
    }

    /// Like [`Self::complete_metered`], within `limit` of wall time at most (all
    /// attempts, backoff sleeps and body reads together): what is left of the run's
    /// budget ([`crate::CallGuard`]). The default ignores the limit; the HTTP backends
    /// cap their per-call deadline by it.
    fn complete_within(&self, request: &ChatRequest, limit: Duration) -> Metered {
        let _ = limit;
        self.complete_metered(request)
    }

    /// Running totals of this backend since it was built (default: none kept).
    fn usage(&self) -> Usage {
        Usage::default()
    }
}

macro_rules! forward_impls {
    ($($ptr:ty),*) => {$(
        impl<T: SpecInterpreter + ?Sized> SpecInterpreter for $ptr {
            fn interpret(&self, text: &str, plant: &PlantSummary) -> Result<Interpretation, AgentError> {
                (**self).interpret(text, plant)
            }
            fn name(&self) -> String {
                (**self).name()
            }
            fn usage(&self) -> Usage {
                (**self).usage()
            }
        }
        impl<T: DesignAdvisor + ?Sized> DesignAdvisor for $ptr {
            fn advise(&self, request: &AdviceRequest<'_>) -> Result<Advice, AgentError> {
                (**self).advise(request)
            }
            fn name(&self) -> String {
                (**self).name()
            }
            fn change_limit(&self, iteration: u32) -> Option<f64> {
                (**self).change_limit(iteration)
            }
            fn usage(&self) -> Usage {
                (**self).usage()
            }
        }
        impl<T: ChatBackend + ?Sized> ChatBackend for $ptr {
            fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError> {
                (**self).complete(request)
            }
            fn model(&self) -> String {
                (**self).model()
            }
            fn complete_metered(&self, request: &ChatRequest) -> Metered {
                (**self).complete_metered(request)
            }
            fn complete_within(&self, request: &ChatRequest, limit: Duration) -> Metered {
                (**self).complete_within(request, limit)
            }
            fn usage(&self) -> Usage {
                (**self).usage()
            }
        }
    )*};
}

forward_impls!(&T, Box<T>, std::sync::Arc<T>);
