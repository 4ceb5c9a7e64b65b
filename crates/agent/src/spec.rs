//! Configuration by one spec string.
//!
//! # References
//! - The issue "Agents with pluggable LLM backends" (spec strings).

use crate::error::AgentError;
use crate::heuristic::HeuristicAdvisor;
use crate::rules::RuleBasedInterpreter;
use crate::traits::{ChatBackend, DesignAdvisor, SpecInterpreter};

/// Builds a chat backend from a spec string; `"none"` gives `Ok(None)`.
///
/// # Errors
/// [`AgentError::Config`] naming the spec for an unknown provider or a bad spec.
pub fn backend_from_spec(spec: &str) -> Result<Option<Box<dyn ChatBackend>>, AgentError> {
    match spec.trim() {
        "none" | "" => Ok(None),
        other => Err(AgentError::config(
            other,
            "LLM backends are not built yet in this version",
        )),
    }
}

/// The interpreter for a spec string; `"none"` gives the [`RuleBasedInterpreter`].
///
/// # Errors
/// Those of [`backend_from_spec`].
pub fn interpreter_from_spec(spec: &str) -> Result<Box<dyn SpecInterpreter>, AgentError> {
    match backend_from_spec(spec)? {
        None => Ok(Box::new(RuleBasedInterpreter)),
        Some(_) => Err(AgentError::config(spec, "LLM agents are not built yet")),
    }
}

/// The advisor for a spec string; `"none"` gives the [`HeuristicAdvisor`].
///
/// # Errors
/// Those of [`backend_from_spec`].
pub fn advisor_from_spec(spec: &str) -> Result<Box<dyn DesignAdvisor>, AgentError> {
    match backend_from_spec(spec)? {
        None => Ok(Box::new(HeuristicAdvisor::default())),
        Some(_) => Err(AgentError::config(spec, "LLM agents are not built yet")),
    }
}
