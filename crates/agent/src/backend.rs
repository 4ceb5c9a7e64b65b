//! Chat backends over HTTP: OpenAI-compatible chat completions and the Anthropic
//! Messages API.
//!
//! Both map a [`ChatRequest`] to the provider's wire format, send it through the shared
//! HTTP core (timeouts, bounded retries on 429/5xx, a response-size limit, an optional
//! on-disk cache, all set by [`HttpOptions`]) and read the reply text and the token usage:
//!
//! ```text
//!   OpenAI:     POST {base_url}/chat/completions   → choices[0].message.content, usage.{prompt,completion}_tokens
//!   Anthropic:  POST {base_url}/v1/messages         → content[*].text,            usage.{input,output}_tokens
//! ```
//!
//! The OpenAI-compatible backend serves OpenAI, DeepSeek, Together AI, vLLM and Ollama
//! (whose servers speak the same protocol under `/v1`).
//!
//! # References
//! - OpenAI API reference, "Create chat completion" (request `messages`, `temperature`,
//!   `max_tokens`/`max_completion_tokens`, `response_format: {"type": "json_object"}`;
//!   response `choices[].message.content`, `usage`).
//! - Anthropic API reference, "Messages" (headers `x-api-key`, `anthropic-version:
//!   2023-06-01`; request `system`, `messages`, `max_tokens`; response `content[]`,
//!   `usage.input_tokens`, `usage.output_tokens`).

use std::time::Duration;

use serde_json::{json, Value};

use crate::digest::cache_key;
use crate::error::AgentError;
use crate::http::{redact_userinfo, userinfo_secrets, CachedCompletion, HttpCore, HttpOptions};
use crate::traits::ChatBackend;
use crate::types::{ChatRequest, Completion, Metered, Role, Usage};

/// Configuration of [`OpenAiCompatible`].
#[derive(Clone, PartialEq)]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub struct OpenAiConfig {
    /// Base URL up to and including `/v1` (default `https://api.openai.com/v1`).
    pub base_url: String,
    /// Model name (default `gpt-5-mini`).
    pub model: String,
    /// Environment variable holding the API key (default `OPENAI_API_KEY`); `None` for
    /// servers without authentication (local vLLM, Ollama).
    pub api_key_env: Option<String>,
    /// An API key given directly; wins over `api_key_env`. Never logged or cached.
    pub api_key: Option<String>,
    /// Timeout, retries, backoff, size limit and cache (default [`HttpOptions::default`]).
    pub http: HttpOptions,
    /// Send `max_completion_tokens` and no `temperature`, as OpenAI's reasoning models
    /// (gpt-5, o1, o3, o4) require. [`OpenAiConfig::for_model`] sets it from the name.
    pub reasoning_model: bool,
    /// Provider label for provenance and the cache key (default `openai`).
    pub provider: String,
}

impl std::fmt::Debug for OpenAiConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OpenAiConfig")
            .field("provider", &self.provider)
            .field("base_url", &redact_userinfo(&self.base_url))
            .field("model", &self.model)
            .field("api_key_env", &self.api_key_env)
            .field("api_key", &self.api_key.as_ref().map(|_| "<redacted>"))
            .field("http", &self.http)
            .field("reasoning_model", &self.reasoning_model)
            .finish()
    }
}

impl Default for OpenAiConfig {
    fn default() -> Self {
        Self::for_model("gpt-5-mini")
    }
}

/// True for OpenAI model families that reject `temperature` and `max_tokens`.
fn is_reasoning_model(model: &str) -> bool {
    let m = model
        .rsplit('/')
        .next()
        .unwrap_or(model)
        .to_ascii_lowercase();
    ["gpt-5", "o1", "o3", "o4"].iter().any(|p| m.starts_with(p))
}

impl OpenAiConfig {
    /// The OpenAI defaults for `model`.
    pub fn for_model(model: &str) -> Self {
        Self {
            base_url: "https://api.openai.com/v1".into(),
            model: model.into(),
            api_key_env: Some("OPENAI_API_KEY".into()),
            api_key: None,
            http: HttpOptions::default(),
            reasoning_model: is_reasoning_model(model),
            provider: "openai".into(),
        }
    }
}

fn check_url(url: &str) -> Result<String, AgentError> {
    let u = url.trim().trim_end_matches('/');
    let rest = u
        .strip_prefix("http://")
        .or_else(|| u.strip_prefix("https://"));
    let bad =
        |why: String| AgentError::config("base_url", format!("{:?} {why}", redact_userinfo(url)));
    match rest {
        Some(r) if !r.is_empty() && !r.starts_with('/') => {
            // host[:port] after any user-info; a port must be 1..=65535 (a port of 99999
            // used to be accepted and fail only at the first call).
            let authority = r.split('/').next().unwrap_or_default();
            let host_port = authority.rsplit('@').next().unwrap_or_default();
            let port = if let Some(v6) = host_port.strip_prefix('[') {
                match v6.split_once(']') {
                    Some((_, tail)) => tail.strip_prefix(':'),
                    None => return Err(bad("has an unclosed [IPv6] host".into())),
                }
            } else {
                host_port.rsplit_once(':').map(|(_, p)| p)
            };
            let host_empty = host_port.is_empty() || host_port.starts_with(':');
            if host_empty {
                return Err(bad("has no host".into()));
            }
            if let Some(p) = port {
                if !matches!(p.parse::<u32>(), Ok(1..=65535)) {
                    return Err(bad(format!(
                        "has the port {p:?}: a port is a number from 1 to 65535"
                    )));
                }
            }
            Ok(u.to_string())
        }
        _ => Err(AgentError::config(
            "base_url",
            format!(
                "{:?} is not an http:// or https:// URL with a host",
                redact_userinfo(url)
            ),
        )),
    }
}

/// A resolved API key: its `Debug` never shows it, so the backends can derive theirs.
struct Secret(String);

impl std::fmt::Debug for Secret {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("<redacted>")
    }
}

fn resolve_key(key: &Option<String>, env: &Option<String>) -> Result<Option<Secret>, AgentError> {
    if let Some(k) = key {
        return Ok(Some(Secret(k.clone())));
    }
    let Some(var) = env else {
        return Ok(None);
    };
    match std::env::var(var) {
        Ok(v) if !v.trim().is_empty() => Ok(Some(Secret(v.trim().to_string()))),
        _ => Err(AgentError::config(
            "api_key_env",
            format!("the environment variable {var} holding the API key is not set (or empty); set it, or choose a local backend such as ollama:MODEL or vllm:MODEL@URL"),
        )),
    }
}

/// The HTTP core, told the secrets it must redact: the key and the URL's user-info.
fn core_with_secrets(
    http: &HttpOptions,
    base_url: &str,
    key: Option<&Secret>,
) -> Result<HttpCore, AgentError> {
    let mut core = HttpCore::new(http.clone())?;
    if let Some(Secret(k)) = key {
        core.add_secret(k);
    }
    for s in userinfo_secrets(base_url) {
        core.add_secret(&s);
    }
    Ok(core)
}

fn field<'a>(v: &'a Value, path: &[&str]) -> Option<&'a Value> {
    path.iter().try_fold(v, |v, k| v.get(k))
}

fn tokens(v: &Value, path: &[&str]) -> u64 {
    field(v, path).and_then(Value::as_u64).unwrap_or(0)
}

fn parse_json(context: &str, body: &str) -> Result<Value, AgentError> {
    serde_json::from_str(body).map_err(|e| AgentError::InvalidJson {
        context: context.to_string(),
        message: e.to_string(),
    })
}

/// Runs one request through cache and HTTP, for both providers, within `limit`. Every
/// string of the result (text, error) is redacted ([`HttpCore::redact`]) before it is
/// cached or returned.
fn run(
    core: &HttpCore,
    provider: &str,
    url: &str,
    headers: &[(&str, String)],
    body: &Value,
    limit: Duration,
    read: impl Fn(&Value) -> Result<CachedCompletion, AgentError>,
) -> Metered {
    let mut usage = Usage::default();
    let key = core
        .options
        .cache_dir
        .as_ref()
        .map(|_| cache_key(provider, url, body));
    if let Some(hit) = key.as_deref().and_then(|k| core.cache_get(k)) {
        usage.cache_hits = 1;
        core.record(usage);
        return Metered {
            result: Ok(Completion {
                text: hit.text,
                usage,
                model: hit.model,
            }),
            usage,
        };
    }
    let result = core
        .post(url, headers, body, &mut usage, limit)
        .and_then(|reply| {
            // Redacted before anything reads it: an echoing server's copy of the key must
            // reach neither the raw reply, nor the cache, nor a reason quoting the reply.
            let v = parse_json(&format!("{provider} response"), &core.redact(&reply.body))?;
            let c = read(&v)?;
            usage.prompt_tokens = usage.prompt_tokens.saturating_add(c.prompt_tokens);
            usage.completion_tokens = usage.completion_tokens.saturating_add(c.completion_tokens);
            if let Some(k) = &key {
                // The directory was checked when the backend was built; a later write
                // failure (disk full) must not cost the answer, it only loses the entry.
                let _ = core.cache_put(k, &c);
            }
            Ok(Completion {
                text: c.text,
                usage,
                model: c.model,
            })
        });
    let result = result
        .map(|mut c| {
            c.usage = usage;
            c
        })
        .map_err(|e| core.redact_error(e));
    core.record(usage);
    Metered { result, usage }
}

/// An OpenAI-compatible chat-completions backend (OpenAI, DeepSeek, Together, vLLM,
/// Ollama).
#[derive(Debug)]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub struct OpenAiCompatible {
    config: OpenAiConfig,
    key: Option<Secret>,
    core: HttpCore,
}

impl OpenAiCompatible {
    /// Builds the backend; reads the API key now.
    ///
    /// # Errors
    /// [`AgentError::Config`] for a bad URL, an empty model, a missing API key variable
    /// (naming it) or bad transport options (see [`HttpOptions::validate`]);
    /// [`AgentError::Io`] for a cache directory that cannot be created.
    pub fn new(config: OpenAiConfig) -> Result<Self, AgentError> {
        let base = check_url(&config.base_url)?;
        if config.model.trim().is_empty() {
            return Err(AgentError::config("model", "is empty"));
        }
        let key = resolve_key(&config.api_key, &config.api_key_env)?;
        let core = core_with_secrets(&config.http, &base, key.as_ref())?;
        let mut config = config;
        config.base_url = base;
        Ok(Self { config, key, core })
    }

    /// The configuration (the API key is not kept in it if it came from the environment).
    pub fn config(&self) -> &OpenAiConfig {
        &self.config
    }

    /// The wire body of a request (public for inspection and tests).
    pub fn request_body(&self, r: &ChatRequest) -> Value {
        let messages: Vec<Value> = r
            .messages
            .iter()
            .map(|m| json!({"role": m.role.as_str(), "content": m.content}))
            .collect();
        let mut body = json!({"model": self.config.model, "messages": messages});
        if self.config.reasoning_model {
            if let Some(n) = r.max_tokens {
                body["max_completion_tokens"] = json!(n);
            }
        } else {
            body["temperature"] = json!(r.temperature);
            if let Some(n) = r.max_tokens {
                body["max_tokens"] = json!(n);
            }
        }
        if r.json_response {
            body["response_format"] = json!({"type": "json_object"});
        }
        body
    }
}

fn read_openai(v: &Value, fallback_model: &str) -> Result<CachedCompletion, AgentError> {
    let schema = |m: &str| AgentError::Schema {
        context: "OpenAI chat completion".into(),
        message: m.into(),
    };
    let choice = field(v, &["choices"])
        .and_then(Value::as_array)
        .and_then(|a| a.first())
        .ok_or_else(|| schema("no `choices[0]`"))?;
    let text = field(choice, &["message", "content"])
        .and_then(Value::as_str)
        .ok_or_else(|| schema("no string `choices[0].message.content`"))?;
    Ok(CachedCompletion {
        model: field(v, &["model"])
            .and_then(Value::as_str)
            .unwrap_or(fallback_model)
            .to_string(),
        text: text.to_string(),
        prompt_tokens: tokens(v, &["usage", "prompt_tokens"]),
        completion_tokens: tokens(v, &["usage", "completion_tokens"]),
    })
}

impl ChatBackend for OpenAiCompatible {
    fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError> {
        self.complete_metered(request).result
    }

    fn complete_metered(&self, request: &ChatRequest) -> Metered {
        self.complete_within(request, Duration::MAX)
    }

    fn complete_within(&self, request: &ChatRequest, limit: Duration) -> Metered {
        let url = format!("{}/chat/completions", self.config.base_url);
        let mut headers = Vec::new();
        if let Some(Secret(k)) = &self.key {
            headers.push(("authorization", format!("Bearer {k}")));
        }
        let body = self.request_body(request);
        let model = self.config.model.clone();
        run(
            &self.core,
            &self.config.provider,
            &url,
            &headers,
            &body,
            limit,
            |v| read_openai(v, &model),
        )
    }

    fn model(&self) -> String {
        self.config.model.clone()
    }

    fn usage(&self) -> Usage {
        self.core.totals()
    }
}

/// Configuration of [`Anthropic`].
#[derive(Clone, PartialEq)]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub struct AnthropicConfig {
    /// Base URL without `/v1` (default `https://api.anthropic.com`).
    pub base_url: String,
    /// Model name (default `claude-sonnet-4-5`).
    pub model: String,
    /// Environment variable holding the API key (default `ANTHROPIC_API_KEY`).
    pub api_key_env: Option<String>,
    /// An API key given directly; wins over `api_key_env`.
    pub api_key: Option<String>,
    /// The `anthropic-version` header (default `2023-06-01`).
    pub api_version: String,
    /// `max_tokens` when the request sets none (the API requires it; default 4096).
    pub default_max_tokens: u32,
    /// Timeout, retries, backoff, size limit and cache (default [`HttpOptions::default`]).
    pub http: HttpOptions,
}

impl std::fmt::Debug for AnthropicConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AnthropicConfig")
            .field("base_url", &redact_userinfo(&self.base_url))
            .field("model", &self.model)
            .field("api_key_env", &self.api_key_env)
            .field("api_key", &self.api_key.as_ref().map(|_| "<redacted>"))
            .field("http", &self.http)
            .finish_non_exhaustive()
    }
}

impl Default for AnthropicConfig {
    fn default() -> Self {
        Self {
            base_url: "https://api.anthropic.com".into(),
            model: "claude-sonnet-4-5".into(),
            api_key_env: Some("ANTHROPIC_API_KEY".into()),
            api_key: None,
            api_version: "2023-06-01".into(),
            default_max_tokens: 4096,
            http: HttpOptions::default(),
        }
    }
}

/// The Anthropic Messages API backend.
#[derive(Debug)]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub struct Anthropic {
    config: AnthropicConfig,
    key: Option<Secret>,
    core: HttpCore,
}

impl Anthropic {
    /// Builds the backend; reads the API key now.
    ///
    /// # Errors
    /// As [`OpenAiCompatible::new`].
    pub fn new(config: AnthropicConfig) -> Result<Self, AgentError> {
        let base = check_url(&config.base_url)?;
        if config.model.trim().is_empty() {
            return Err(AgentError::config("model", "is empty"));
        }
        let key = resolve_key(&config.api_key, &config.api_key_env)?;
        let core = core_with_secrets(&config.http, &base, key.as_ref())?;
        let mut config = config;
        config.base_url = base;
        Ok(Self { config, key, core })
    }

    /// The wire body of a request: system messages go to `system`, the rest to
    /// `messages`.
    pub fn request_body(&self, r: &ChatRequest) -> Value {
        let system: Vec<&str> = r
            .messages
            .iter()
            .filter(|m| m.role == Role::System)
            .map(|m| m.content.as_str())
            .collect();
        let mut messages: Vec<Value> = r
            .messages
            .iter()
            .filter(|m| m.role != Role::System)
            .map(|m| json!({"role": m.role.as_str(), "content": m.content}))
            .collect();
        if r.json_response {
            // No JSON mode in the Messages API: ask in words.
            if let Some(last) = messages.last_mut() {
                if let Some(c) = last["content"].as_str() {
                    last["content"] = json!(format!("{c}\n\nAnswer with the JSON object only."));
                }
            }
        }
        let mut body = json!({
            "model": self.config.model,
            "max_tokens": r.max_tokens.unwrap_or(self.config.default_max_tokens),
            "temperature": r.temperature,
            "messages": messages,
        });
        if !system.is_empty() {
            body["system"] = json!(system.join("\n\n"));
        }
        body
    }
}

fn read_anthropic(v: &Value, fallback_model: &str) -> Result<CachedCompletion, AgentError> {
    let schema = |m: &str| AgentError::Schema {
        context: "Anthropic message".into(),
        message: m.into(),
    };
    let content = field(v, &["content"])
        .and_then(Value::as_array)
        .ok_or_else(|| schema("no `content` array"))?;
    let text: String = content
        .iter()
        .filter(|b| b.get("type").and_then(Value::as_str) == Some("text"))
        .filter_map(|b| b.get("text").and_then(Value::as_str))
        .collect::<Vec<_>>()
        .join("");
    if text.is_empty() {
        return Err(schema("no text block in `content`"));
    }
    Ok(CachedCompletion {
        model: field(v, &["model"])
            .and_then(Value::as_str)
            .unwrap_or(fallback_model)
            .to_string(),
        text,
        prompt_tokens: tokens(v, &["usage", "input_tokens"]),
        completion_tokens: tokens(v, &["usage", "output_tokens"]),
    })
}

impl ChatBackend for Anthropic {
    fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError> {
        self.complete_metered(request).result
    }

    fn complete_metered(&self, request: &ChatRequest) -> Metered {
        self.complete_within(request, Duration::MAX)
    }

    fn complete_within(&self, request: &ChatRequest, limit: Duration) -> Metered {
        let url = format!("{}/v1/messages", self.config.base_url);
        let mut headers = vec![("anthropic-version", self.config.api_version.clone())];
        if let Some(Secret(k)) = &self.key {
            headers.push(("x-api-key", k.clone()));
        }
        let body = self.request_body(request);
        let model = self.config.model.clone();
        run(&self.core, "anthropic", &url, &headers, &body, limit, |v| {
            read_anthropic(v, &model)
        })
    }

    fn model(&self) -> String {
        self.config.model.clone()
    }

    fn usage(&self) -> Usage {
        self.core.totals()
    }
}
