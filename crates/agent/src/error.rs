//! The error type of `s2c-agent`.
//!
//! Two families of errors live here. *Input* errors ([`AgentError::Unreadable`],
//! [`AgentError::Config`], [`AgentError::FeatureDisabled`]) are the user's to fix and
//! always name the phrase or setting at fault. *Model* errors (transport, timeout, HTTP status, oversized, invalid or
//! schema-violating replies) come from a language model or its server; the LLM agents of
//! this crate never pass them on but fall back to the deterministic agents and record the
//! error's text as the fallback reason.
//!
//! # References
//! - The project guide (one `#[non_exhaustive]` error enum per crate, lower errors wrapped
//!   with `#[from]`).
//! - docs/method.md §7 ("text with no readable requirement is an error that quotes it").

/// Everything that can go wrong in `s2c-agent`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AgentError {
    /// The requirement text (or a phrase of it) cannot be read; nothing is guessed.
    #[error("cannot read requirement {phrase:?}: {reason}")]
    Unreadable {
        /// The unparsed phrase, quoted from the input.
        phrase: String,
        /// What is missing or wrong.
        reason: String,
    },
    /// A backend specification or configuration is invalid (unknown provider, missing API
    /// key variable, bad URL, unreadable replay file, ...).
    #[error("configuration error in `{setting}`: {message}")]
    Config {
        /// The setting at fault, e.g. `api_key_env` or the spec string.
        setting: String,
        /// What is wrong, with a hint where one helps.
        message: String,
    },
    /// A spec string names a backend that this build does not include: the HTTP backends
    /// (`openai`, `deepseek`, `together`, `vllm`, `ollama`, `anthropic`) need the `http`
    /// feature of s2c-agent (the `llm` feature of s2c).
    #[error("the `{provider}` backend of `{spec}` needs the `{feature}` feature of s2c-agent (the `llm` feature of s2c), and this build has it off; rebuild with it, or use `none` or `replay:FILE`")]
    FeatureDisabled {
        /// The spec string as given.
        spec: String,
        /// The provider it names, lowercase.
        provider: String,
        /// The cargo feature of s2c-agent that provides it (`http`).
        feature: &'static str,
    },
    /// The request could not be sent or the reply not received (connection refused, reset,
    /// DNS, TLS).
    #[error("transport error talking to {url}: {message}")]
    Transport {
        /// The endpoint.
        url: String,
        /// The underlying error.
        message: String,
    },
    /// The server did not answer within the configured time.
    #[error("timeout after {seconds} s waiting for {url}")]
    Timeout {
        /// The endpoint.
        url: String,
        /// The configured bound, seconds.
        seconds: f64,
    },
    /// The server answered with a non-success HTTP status (after any retries).
    #[error("HTTP {status} from {url} after {attempts} attempt(s): {body}")]
    Http {
        /// The status code.
        status: u16,
        /// The endpoint.
        url: String,
        /// Requests sent, retries included.
        attempts: u32,
        /// The start of the response body (truncated).
        body: String,
    },
    /// The response body exceeded the configured size limit.
    #[error("response from {url} exceeds the limit of {limit} bytes")]
    ResponseTooLarge {
        /// The endpoint.
        url: String,
        /// The limit, bytes.
        limit: u64,
    },
    /// A reply (of the server, or the model's text) is not the JSON expected.
    #[error("invalid JSON in {context}: {message}")]
    InvalidJson {
        /// What was being parsed, e.g. `model reply` or `OpenAI response`.
        context: String,
        /// The parser's message, with an excerpt where it helps.
        message: String,
    },
    /// The JSON is well formed but does not have the required shape or values.
    #[error("schema violation in {context}: {message}")]
    Schema {
        /// What was being validated.
        context: String,
        /// What is wrong.
        message: String,
    },
    /// The proposal of a model breaks a guardrail of `s2c-adapt`.
    #[error("proposal rejected by the guardrails: {0}")]
    Guardrail(String),
    /// A replay file has no exchange for this request.
    #[error("replay {path}: no recorded exchange matches this request (key {key})")]
    ReplayMiss {
        /// The replay file.
        path: String,
        /// The request's cache key (SHA-256 of its canonical JSON).
        key: String,
    },
    /// The run's circuit breaker is open: after this many consecutive model failures the
    /// rest of the run is deterministic and the model is not called again
    /// ([`crate::CallGuard`]).
    #[error("circuit breaker open after {failures} consecutive model failures: the model is not called again in this run")]
    CircuitOpen {
        /// The failures that opened it (the breaker threshold).
        failures: u32,
    },
    /// The run's wall-time budget for model calls is spent ([`crate::CallGuard`]).
    #[error("the LLM time budget of this run ({budget_seconds} s) is spent: the model is not called again in this run")]
    BudgetExhausted {
        /// The budget, seconds.
        budget_seconds: f64,
    },
    /// A value in a model's answer is outside the range s2c accepts for that field.
    #[error("implausible {field} = {value} in the model's answer: {reason}")]
    Implausible {
        /// The field, e.g. `h_infinity_norm.target`.
        field: String,
        /// The value the model gave.
        value: f64,
        /// The range it should be in, or what is wrong.
        reason: String,
    },
    /// A model's answer contradicts what the requirement text says.
    #[error("the model's {field} contradicts the text: {reason}")]
    TextMismatch {
        /// The field, e.g. `h_infinity_norm.target`.
        field: String,
        /// What the model said and what the text says.
        reason: String,
    },
    /// A model recommended stopping for a reason the measurements do not support.
    #[error("the model's stop claim `{claim}` is false: {reason}")]
    FalseStopClaim {
        /// The stop reason claimed, e.g. `requirements_met`.
        claim: String,
        /// What the measurements say.
        reason: String,
    },
    /// A file could not be read or written (cache, replay log).
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file or directory.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An error of `s2c-adapt` (bad requirements, targets or iteration number).
    #[error(transparent)]
    Adapt(#[from] s2c_adapt::AdaptError),
}

impl AgentError {
    /// True for errors caused by a model or its server, on which the LLM agents fall back
    /// to the deterministic ones.
    pub fn is_model_failure(&self) -> bool {
        matches!(
            self,
            AgentError::Transport { .. }
                | AgentError::Timeout { .. }
                | AgentError::Http { .. }
                | AgentError::ResponseTooLarge { .. }
                | AgentError::InvalidJson { .. }
                | AgentError::Schema { .. }
                | AgentError::Guardrail(_)
                | AgentError::ReplayMiss { .. }
                | AgentError::CircuitOpen { .. }
                | AgentError::BudgetExhausted { .. }
                | AgentError::Implausible { .. }
                | AgentError::TextMismatch { .. }
                | AgentError::FalseStopClaim { .. }
        )
    }

    pub(crate) fn config(setting: impl Into<String>, message: impl Into<String>) -> Self {
        AgentError::Config {
            setting: setting.into(),
            message: message.into(),
        }
    }

    pub(crate) fn unreadable(phrase: impl Into<String>, reason: impl Into<String>) -> Self {
        AgentError::Unreadable {
            phrase: phrase.into(),
            reason: reason.into(),
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, AgentError>;
