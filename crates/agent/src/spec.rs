//! Configuration by one spec string.
//!
//! ```text
//!   spec     = "none" | "replay:" FILE | provider ":" MODEL [ "@" URL ]
//!   provider = openai | deepseek | together | vllm | ollama | anthropic
//! ```
//!
//! | provider  | default base URL                | API key variable   |
//! |-----------|---------------------------------|--------------------|
//! | openai    | `https://api.openai.com/v1`     | `OPENAI_API_KEY`   |
//! | deepseek  | `https://api.deepseek.com/v1`   | `DEEPSEEK_API_KEY` |
//! | together  | `https://api.together.xyz/v1`   | `TOGETHER_API_KEY` |
//! | vllm      | `http://127.0.0.1:8000/v1`      | `VLLM_API_KEY`, only if set |
//! | ollama    | `http://127.0.0.1:11434/v1`     | none               |
//! | anthropic | `https://api.anthropic.com`     | `ANTHROPIC_API_KEY`|
//!
//! The model is everything between the first `:` and the first `@`, so
//! `ollama:qwen2.5:72b@http://127.0.0.1:11434` is model `qwen2.5:72b`. A URL without a
//! path gets `/v1` appended for the OpenAI-compatible providers. When the environment
//! variable `S2C_LLM_CACHE` names a directory, replies are cached there.
//!
//! # References
//! - The issue "Agents with pluggable LLM backends" (spec strings); the providers'
//!   OpenAI-compatible endpoints (DeepSeek, Together AI, vLLM, Ollama under `/v1`).

use crate::backend::{Anthropic, AnthropicConfig, OpenAiCompatible, OpenAiConfig};
use crate::error::AgentError;
use crate::heuristic::HeuristicAdvisor;
use crate::llm::{LlmAdvisor, LlmInterpreter};
use crate::replay::Replay;
use crate::rules::RuleBasedInterpreter;
use crate::traits::{ChatBackend, DesignAdvisor, SpecInterpreter};

const PROVIDERS: &str = "none, openai, deepseek, together, vllm, ollama, anthropic, replay";

fn with_v1(url: &str) -> String {
    let u = url.trim().trim_end_matches('/');
    let after_scheme = u.split_once("://").map_or(u, |(_, r)| r);
    if after_scheme.contains('/') {
        u.to_string()
    } else {
        format!("{u}/v1")
    }
}

fn cache_dir() -> Option<std::path::PathBuf> {
    std::env::var_os("S2C_LLM_CACHE")
        .filter(|v| !v.is_empty())
        .map(Into::into)
}

/// Builds a chat backend from a spec string; `"none"` gives `Ok(None)`.
///
/// ```
/// assert!(s2c_agent::backend_from_spec("none")?.is_none());
/// let b = s2c_agent::backend_from_spec("ollama:qwen2.5:72b@http://127.0.0.1:11434")?.unwrap();
/// assert_eq!(b.model(), "qwen2.5:72b");
/// assert!(s2c_agent::backend_from_spec("gpt5").is_err());
/// # Ok::<(), s2c_agent::AgentError>(())
/// ```
///
/// # Errors
/// [`AgentError::Config`] naming the spec for an unknown provider, an empty model, a bad
/// URL or a missing API key variable; [`AgentError::Io`] for an unreadable replay file.
pub fn backend_from_spec(spec: &str) -> Result<Option<Box<dyn ChatBackend>>, AgentError> {
    let spec = spec.trim();
    if spec.is_empty() || spec == "none" {
        return Ok(None);
    }
    let Some((provider, rest)) = spec.split_once(':') else {
        return Err(AgentError::config(
            spec,
            format!("expected PROVIDER:MODEL[@URL], replay:FILE or none (providers: {PROVIDERS})"),
        ));
    };
    let provider = provider.trim().to_ascii_lowercase();
    if provider == "replay" {
        if rest.trim().is_empty() {
            return Err(AgentError::config(spec, "replay needs a file: replay:FILE"));
        }
        return Ok(Some(Box::new(Replay::open(rest.trim())?)));
    }
    let (model, url) = match rest.split_once('@') {
        Some((m, u)) => (m.trim(), Some(u.trim())),
        None => (rest.trim(), None),
    };
    if model.is_empty() {
        return Err(AgentError::config(spec, "the model name is empty"));
    }
    if url.is_some_and(str::is_empty) {
        return Err(AgentError::config(spec, "the URL after @ is empty"));
    }
    let openai = |base: &str, key_env: Option<&str>, label: &str| {
        let mut c = OpenAiConfig::for_model(model);
        c.base_url = url.map_or_else(|| base.to_string(), with_v1);
        c.api_key_env = key_env.map(str::to_string);
        c.provider = label.to_string();
        if label != "openai" {
            c.reasoning_model = false;
        }
        c.http.cache_dir = cache_dir();
        OpenAiCompatible::new(c).map(|b| Some(Box::new(b) as Box<dyn ChatBackend>))
    };
    match provider.as_str() {
        "openai" => openai(
            "https://api.openai.com/v1",
            Some("OPENAI_API_KEY"),
            "openai",
        ),
        "deepseek" => openai(
            "https://api.deepseek.com/v1",
            Some("DEEPSEEK_API_KEY"),
            "deepseek",
        ),
        "together" => openai(
            "https://api.together.xyz/v1",
            Some("TOGETHER_API_KEY"),
            "together",
        ),
        "vllm" => {
            let key = std::env::var_os("VLLM_API_KEY").map(|_| "VLLM_API_KEY");
            openai("http://127.0.0.1:8000/v1", key, "vllm")
        }
        "ollama" => openai("http://127.0.0.1:11434/v1", None, "ollama"),
        "anthropic" => {
            let mut c = AnthropicConfig {
                model: model.to_string(),
                ..AnthropicConfig::default()
            };
            c.http.cache_dir = cache_dir();
            if let Some(u) = url {
                c.base_url = u.to_string();
            }
            Ok(Some(Box::new(Anthropic::new(c)?)))
        }
        other => Err(AgentError::config(
            spec,
            format!("unknown provider {other:?} (known: {PROVIDERS})"),
        )),
    }
}

/// The interpreter for a spec string: `"none"` gives the [`RuleBasedInterpreter`],
/// anything else an [`LlmInterpreter`] over that backend.
///
/// # Errors
/// Those of [`backend_from_spec`].
pub fn interpreter_from_spec(spec: &str) -> Result<Box<dyn SpecInterpreter>, AgentError> {
    Ok(match backend_from_spec(spec)? {
        None => Box::new(RuleBasedInterpreter),
        Some(b) => Box::new(LlmInterpreter::new(b)),
    })
}

/// The advisor for a spec string: `"none"` gives the [`HeuristicAdvisor`], anything
/// else an [`LlmAdvisor`] over that backend.
///
/// # Errors
/// Those of [`backend_from_spec`].
pub fn advisor_from_spec(spec: &str) -> Result<Box<dyn DesignAdvisor>, AgentError> {
    Ok(match backend_from_spec(spec)? {
        None => Box::new(HeuristicAdvisor::default()),
        Some(b) => Box::new(LlmAdvisor::new(b)),
    })
}
