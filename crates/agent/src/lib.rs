//! # s2c-agent
//!
//! The SpecInt and Adapt roles of s2c as small traits, deterministic by default and
//! pluggable with language-model backends:
//!
//! ```text
//!   text ──SpecInterpreter──▶ Requirements            (RuleBasedInterpreter | LlmInterpreter<B>)
//!   (R, T_i, V_i, memory, i) ──DesignAdvisor──▶ P_i    (HeuristicAdvisor | LlmAdvisor<B>)
//!   messages ──ChatBackend──▶ completion + usage       (OpenAiCompatible | Anthropic | Replay)
//! ```
//!
//! s2c works offline and reproducibly with no model at all ([`RuleBasedInterpreter`],
//! [`HeuristicAdvisor`]). An LLM agent only *proposes*: its answer is validated through
//! the `s2c-adapt` types and guardrails, and on any failure (transport, timeout, invalid
//! JSON, schema violation, guardrail rejection) it falls back to the deterministic agent
//! and records why, so the pipeline never fails because a model did.
//!
//! ```
//! use s2c_agent::{interpreter_from_spec, PlantSummary};
//! // "none": no model, the rule-based interpreter (an LLM spec such as
//! // "ollama:qwen2.5:72b" would ask the model first and fall back to it).
//! let specint = interpreter_from_spec("none")?;
//! let out = specint.interpret("settle within 3 s, overshoot below 5 %", &PlantSummary::default())?;
//! assert_eq!(out.provenance.to_string(), "rule-based");
//! assert_eq!(out.requirements.iter().count(), 2);
//! # Ok::<(), s2c_agent::AgentError>(())
//! ```
//!
//! - [`rules`]: the rule-based requirement parser.
//! - [`heuristic`]: the heuristic advisor.
//! - [`traits`] and [`types`]: the traits and the data they exchange.
//! - [`llm`]: the LLM agents, their prompts and the tolerant JSON extraction.
//! - [`backend`] (feature `http`) and [`replay`]: the chat backends (timeouts, bounded
//!   retries, a size limit, an on-disk cache — together [`HttpOptions`] — and usage
//!   accounting; no OpenSSL, rustls with *ring*).
//! - [`spec`]: configuration by one spec string (`none`, `openai:gpt-5-mini`,
//!   `ollama:qwen2.5:72b@http://127.0.0.1:11434`, `anthropic:...`, `replay:FILE`).
//!
//! # Features
//!
//! | feature | default | adds | pulls in |
//! |---------|---------|------|----------|
//! | `http`  | on      | the HTTP backends [`OpenAiCompatible`] (OpenAI, DeepSeek, Together, vLLM, Ollama) and [`Anthropic`] with [`OpenAiConfig`], [`AnthropicConfig`], [`HttpOptions`] and the on-disk response cache (module [`backend`]); the spec strings that build them | `ureq`, `rustls` (*ring*), `webpki-roots` |
//!
//! Always available, whatever the features: the traits ([`SpecInterpreter`],
//! [`DesignAdvisor`], [`ChatBackend`]), the [`RuleBasedInterpreter`] and the
//! [`HeuristicAdvisor`], the LLM agents [`LlmInterpreter`] and [`LlmAdvisor`] over any
//! backend, [`Replay`] and [`Recorder`], the prompts and reply parsers of [`llm`], and the
//! spec parser, which without `http` answers an HTTP spec such as `openai:gpt-5-mini`
//! with [`AgentError::FeatureDisabled`]. With `default-features = false` the crate has no
//! network stack at all; s2c forwards the feature as its own `llm` feature.
//!
//! # References
//! - S2C paper: "From Natural Language to Certified H-infinity Controllers: Integrating
//!   LLM Agents with LMI-Based Synthesis" (`s2c-paper.tex`), §"SpecIntAgent",
//!   §"AdaptAgent", Appendices "Agent Prompts" and "NN1 Showcase".
//! - docs/method.md (this project) §5 (adaptation) and §7 (SpecInt defaults).
// Without `http`, the links above to its items point to the feature table.
#![cfg_attr(
    not(feature = "http"),
    doc = "\n\n\
           [`backend`]: crate#features\n\
           [`HttpOptions`]: crate#features\n\
           [`OpenAiCompatible`]: crate#features\n\
           [`OpenAiConfig`]: crate#features\n\
           [`Anthropic`]: crate#features\n\
           [`AnthropicConfig`]: crate#features"
)]
#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "http")]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub mod backend;
mod digest;
pub mod error;
pub mod guard;
pub mod heuristic;
#[cfg(feature = "http")]
mod http;
pub mod llm;
pub mod replay;
pub mod rules;
pub mod spec;
pub mod structure;
pub mod traits;
pub mod types;

#[cfg(feature = "http")]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub use backend::{Anthropic, AnthropicConfig, OpenAiCompatible, OpenAiConfig};
#[cfg(feature = "http")]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub use http::HttpOptions;
pub use llm::{LlmAdvisor, LlmInterpreter};
pub use replay::{Exchange, Recorder, Replay, ReplayLog};

pub use error::{AgentError, Result};
pub use guard::{CallGuard, CallLimits, GuardStatus};
pub use heuristic::HeuristicAdvisor;
pub use rules::{experiment_sentence, format_significant, RuleBasedInterpreter};
pub use spec::{advisor_from_spec, backend_from_spec, interpreter_from_spec};
pub use traits::{AdviceRequest, ChatBackend, DesignAdvisor, SpecInterpreter};
pub use types::{
    Advice, ChatRequest, Completion, Interpretation, Message, Metered, PlantSummary, Probe,
    Provenance, Role, Usage,
};
