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
//! The limits of the model calls come from [`LlmSettings`] ([`LlmSettings::from_env`]
//! reads them from the environment; the CLI's flags win over it):
//!
//! | setting | environment | CLI flag | default |
//! |---------|-------------|----------|---------|
//! | per-call timeout (all retries included) | `S2C_LLM_TIMEOUT` (seconds) | `--llm-timeout` | 120 s |
//! | per-run budget of all model calls | `S2C_LLM_BUDGET` (seconds) | `--llm-budget` | 600 s |
//! | circuit breaker: consecutive failures | — | — | 3 |
//!
//! [`agents_from_spec`] builds the SpecInt and Adapt agents of one run over one backend
//! and one [`CallGuard`], so the budget and the breaker cover the whole run.
//!
//! The providers of the table need the `http` feature (on by default). Without it the
//! parser still reads their specs (an empty model or URL is still a configuration error)
//! and answers with [`AgentError::FeatureDisabled`] naming the feature; `none` and
//! `replay:FILE` always work.
//!
//! # References
//! - The issue "Agents with pluggable LLM backends" (spec strings); the providers'
//!   OpenAI-compatible endpoints (DeepSeek, Together AI, vLLM, Ollama under `/v1`).

#[cfg(feature = "http")]
use crate::backend::{Anthropic, AnthropicConfig, OpenAiCompatible, OpenAiConfig};
use std::sync::Arc;
use std::time::Duration;

use crate::error::AgentError;
use crate::guard::{CallGuard, CallLimits};
use crate::heuristic::HeuristicAdvisor;
use crate::llm::{LlmAdvisor, LlmInterpreter};
use crate::replay::Replay;
use crate::rules::RuleBasedInterpreter;
use crate::traits::{ChatBackend, DesignAdvisor, SpecInterpreter};

const PROVIDERS: &str = "none, openai, deepseek, together, vllm, ollama, anthropic, replay";

/// The providers served over HTTP (the `http` feature).
const HTTP_PROVIDERS: [&str; 6] = [
    "openai",
    "deepseek",
    "together",
    "vllm",
    "ollama",
    "anthropic",
];

#[cfg(feature = "http")]
fn with_v1(url: &str) -> String {
    let u = url.trim().trim_end_matches('/');
    let after_scheme = u.split_once("://").map_or(u, |(_, r)| r);
    if after_scheme.contains('/') {
        u.to_string()
    } else {
        format!("{u}/v1")
    }
}

#[cfg(feature = "http")]
fn cache_dir() -> Option<std::path::PathBuf> {
    std::env::var_os("S2C_LLM_CACHE")
        .filter(|v| !v.is_empty())
        .map(Into::into)
}

/// The environment variable of the per-call timeout, seconds.
pub const TIMEOUT_ENV: &str = "S2C_LLM_TIMEOUT";
/// The environment variable of the per-run budget of model calls, seconds.
pub const BUDGET_ENV: &str = "S2C_LLM_BUDGET";

/// Limits of the model calls of a run (module docs).
///
/// ```
/// use std::time::Duration;
/// use s2c_agent::spec::LlmSettings;
/// let s = LlmSettings::default().with_timeout_seconds("--llm-timeout", "30")?;
/// assert_eq!(s.timeout, Some(Duration::from_secs(30)));
/// let e = LlmSettings::default().with_timeout_seconds("--llm-timeout", "-1").unwrap_err();
/// assert!(e.to_string().contains("--llm-timeout"));
/// # Ok::<(), s2c_agent::AgentError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LlmSettings {
    /// Bound on one logical call, retries included (`None`: the backend's default,
    /// 120 s).
    pub timeout: Option<Duration>,
    /// The run's budget and circuit breaker.
    pub limits: CallLimits,
}

/// A positive, finite number of seconds, or a configuration error naming `setting`.
fn seconds(setting: &str, value: &str) -> Result<Duration, AgentError> {
    let v: f64 = value.trim().parse().map_err(|_| {
        AgentError::config(setting, format!("{value:?} is not a number of seconds"))
    })?;
    if !(v.is_finite() && v > 0.0) {
        return Err(AgentError::config(
            setting,
            format!("{value:?} must be a positive, finite number of seconds"),
        ));
    }
    Duration::try_from_secs_f64(v).map_err(|_| {
        AgentError::config(
            setting,
            format!("{value:?} is too large a number of seconds"),
        )
    })
}

impl LlmSettings {
    /// The defaults, overridden by `S2C_LLM_TIMEOUT` and `S2C_LLM_BUDGET` where set.
    ///
    /// # Errors
    /// [`AgentError::Config`] naming the variable for a value that is not a positive,
    /// finite number of seconds.
    pub fn from_env() -> Result<Self, AgentError> {
        let mut s = Self::default();
        if let Some(v) = std::env::var_os(TIMEOUT_ENV).filter(|v| !v.is_empty()) {
            s = s.with_timeout_seconds(TIMEOUT_ENV, &v.to_string_lossy())?;
        }
        if let Some(v) = std::env::var_os(BUDGET_ENV).filter(|v| !v.is_empty()) {
            s = s.with_budget_seconds(BUDGET_ENV, &v.to_string_lossy())?;
        }
        Ok(s)
    }

    /// The per-call timeout set from `value` seconds; `setting` names the source in
    /// errors (a flag or a variable).
    ///
    /// # Errors
    /// [`AgentError::Config`] naming `setting` for a non-positive, non-finite or
    /// unreadable value.
    pub fn with_timeout_seconds(mut self, setting: &str, value: &str) -> Result<Self, AgentError> {
        self.timeout = Some(seconds(setting, value)?);
        Ok(self)
    }

    /// The per-run budget set from `value` seconds, as [`Self::with_timeout_seconds`].
    ///
    /// # Errors
    /// As [`Self::with_timeout_seconds`].
    pub fn with_budget_seconds(mut self, setting: &str, value: &str) -> Result<Self, AgentError> {
        self.limits.budget = seconds(setting, value)?;
        Ok(self)
    }
}

/// Builds a chat backend from a spec string; `"none"` gives `Ok(None)`.
///
/// ```
/// use s2c_agent::{backend_from_spec, AgentError};
/// assert!(backend_from_spec("none")?.is_none());
/// assert!(backend_from_spec("gpt5").is_err());
/// let ollama = backend_from_spec("ollama:qwen2.5:72b@http://127.0.0.1:11434");
/// if cfg!(feature = "http") {
///     assert_eq!(ollama?.unwrap().model(), "qwen2.5:72b");
/// } else {
///     assert!(matches!(ollama, Err(AgentError::FeatureDisabled { feature: "http", .. })));
/// }
/// # Ok::<(), AgentError>(())
/// ```
///
/// # Errors
/// [`AgentError::Config`] naming the spec for an unknown provider, an empty model, a bad
/// URL or a missing API key variable; [`AgentError::Io`] for an unreadable replay file;
/// [`AgentError::FeatureDisabled`] for an HTTP provider when the `http` feature is off;
/// [`AgentError::Config`] naming `S2C_LLM_TIMEOUT` or `S2C_LLM_BUDGET` when one is set to
/// something other than a positive, finite number of seconds ([`LlmSettings::from_env`]).
pub fn backend_from_spec(spec: &str) -> Result<Option<Box<dyn ChatBackend>>, AgentError> {
    backend_from_spec_with(spec, &LlmSettings::from_env()?)
}

/// [`backend_from_spec`] with explicit settings (the environment is not read).
///
/// # Errors
/// As [`backend_from_spec`].
pub fn backend_from_spec_with(
    spec: &str,
    settings: &LlmSettings,
) -> Result<Option<Box<dyn ChatBackend>>, AgentError> {
    // A key in the URL's user-info must not come back in an error quoting the spec.
    #[cfg(feature = "http")]
    let shown = crate::http::redact_userinfo(spec.trim());
    #[cfg(not(feature = "http"))]
    let shown = spec.trim().to_string();
    backend_inner(spec.trim(), settings).map_err(|e| match e {
        AgentError::Config { setting, message } if setting == spec.trim() => AgentError::Config {
            setting: shown.clone(),
            message,
        },
        AgentError::FeatureDisabled {
            provider, feature, ..
        } => AgentError::FeatureDisabled {
            spec: shown.clone(),
            provider,
            feature,
        },
        other => other,
    })
}

fn backend_inner(
    spec: &str,
    settings: &LlmSettings,
) -> Result<Option<Box<dyn ChatBackend>>, AgentError> {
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
    if !HTTP_PROVIDERS.contains(&provider.as_str()) {
        return Err(unknown_provider(spec, &provider));
    }
    #[cfg(feature = "http")]
    {
        http_backend(spec, &provider, model, url, settings).map(Some)
    }
    #[cfg(not(feature = "http"))]
    {
        let _ = settings;
        Err(AgentError::FeatureDisabled {
            spec: spec.to_string(),
            provider,
            feature: "http",
        })
    }
}

fn unknown_provider(spec: &str, provider: &str) -> AgentError {
    AgentError::config(
        spec,
        format!("unknown provider {provider:?} (known: {PROVIDERS})"),
    )
}

/// Builds one of [`HTTP_PROVIDERS`] (the spec's model and URL parts already checked).
#[cfg(feature = "http")]
fn http_backend(
    spec: &str,
    provider: &str,
    model: &str,
    url: Option<&str>,
    settings: &LlmSettings,
) -> Result<Box<dyn ChatBackend>, AgentError> {
    let http = || {
        let mut h = crate::http::HttpOptions {
            cache_dir: cache_dir(),
            ..crate::http::HttpOptions::default()
        };
        if let Some(t) = settings.timeout {
            h.timeout = t;
        }
        h
    };
    let openai = |base: &str, key_env: Option<&str>, label: &str| {
        let mut c = OpenAiConfig::for_model(model);
        c.base_url = url.map_or_else(|| base.to_string(), with_v1);
        c.api_key_env = key_env.map(str::to_string);
        c.provider = label.to_string();
        if label != "openai" {
            c.reasoning_model = false;
        }
        c.http = http();
        OpenAiCompatible::new(c).map(|b| Box::new(b) as Box<dyn ChatBackend>)
    };
    match provider {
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
            c.http = http();
            if let Some(u) = url {
                c.base_url = u.to_string();
            }
            Ok(Box::new(Anthropic::new(c)?))
        }
        other => Err(unknown_provider(spec, other)),
    }
}

/// The SpecInt and Adapt agents of one run ([`agents_from_spec`]).
pub type RunAgents = (Box<dyn SpecInterpreter>, Box<dyn DesignAdvisor>);

/// The SpecInt and Adapt agents of one run for a spec string, over one backend and one
/// [`CallGuard`] of `settings.limits`, so that the budget and the circuit breaker cover
/// the whole run: `"none"` gives the [`RuleBasedInterpreter`] and the
/// [`HeuristicAdvisor`].
///
/// ```
/// use s2c_agent::spec::{agents_from_spec, LlmSettings};
/// let (specint, advisor) = agents_from_spec("none", &LlmSettings::default())?;
/// assert_eq!(specint.name(), "rule-based");
/// assert_eq!(advisor.name(), "heuristic");
/// # Ok::<(), s2c_agent::AgentError>(())
/// ```
///
/// # Errors
/// Those of [`backend_from_spec`] and of [`CallLimits::validate`].
pub fn agents_from_spec(spec: &str, settings: &LlmSettings) -> Result<RunAgents, AgentError> {
    let guard = CallGuard::new(settings.limits)?;
    Ok(match backend_from_spec_with(spec, settings)? {
        None => (
            Box::new(RuleBasedInterpreter),
            Box::new(HeuristicAdvisor::default()),
        ),
        Some(b) => {
            let b: Arc<dyn ChatBackend> = Arc::from(b);
            (
                Box::new(LlmInterpreter::new(b.clone()).with_guard(guard.clone())),
                Box::new(LlmAdvisor::new(b).with_guard(guard)),
            )
        }
    })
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
