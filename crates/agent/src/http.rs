//! The HTTP core shared by the backends: timeouts, bounded retries with backoff, a
//! response-size limit, an on-disk response cache and usage accounting.
//!
//! One logical request is sent at most `1 + max_retries` times. Attempt `k` (from 0)
//! that gets HTTP 429 or 5xx is followed by a sleep of
//!
//! ```text
//!   d_k = min(max_backoff, Retry-After if the server sent one, else backoff · 2^k)
//! ```
//!
//! (`max_backoff` is 5 s by default, so `Retry-After: 1e308` waits 5 s), and the whole
//! logical request, every attempt, sleep and body read together, ends by one deadline
//!
//! ```text
//!   deadline = start + min(timeout, what is left of the run's budget)
//! ```
//!
//! so a slow-trickle body or a server that always answers 503 costs at most `timeout`
//! per call, not `timeout` per attempt; a retry whose sleep would pass the deadline is
//! not made. Timeouts, transport errors, other 4xx and oversized bodies are not retried.
//!
//! Every string that leaves the core (reply bodies, error messages, URLs) has the API
//! key and a URL's user-info replaced by `[redacted]`, so an echoing server cannot put
//! the key in a raw reply, a fallback reason, the cache, a report or a progress line. With a
//! cache directory, a successful reply is stored under
//!
//! ```text
//!   key = hex(SHA-256("s2c-agent cache v1\n" ‖ provider ‖ "\n" ‖ url ‖ "\n" ‖ body JSON))
//! ```
//!
//! (the API key is never part of it), and an identical request is answered from disk
//! without any HTTP call. SHA-256 is used because the key must be stable across Rust
//! releases, which `std`'s `DefaultHasher` is not (the key lives in `digest.rs`, since a
//! replay miss reports it too).
//!
//! # References
//! - The S2C paper's §"Limitations" names the cost of uncached LLM calls.
//! - RFC 9110 §10.2.3 (`Retry-After`); RFC 6585 §4 (429 Too Many Requests).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::error::AgentError;
use crate::types::Usage;

/// Transport options shared by the HTTP backends ([`OpenAiConfig::http`] and
/// [`AnthropicConfig::http`]).
///
/// One logical request is sent at most `1 + max_retries` times; when attempt `k` (from
/// 0) gets HTTP 429 or 5xx, the client sleeps
/// `min(max_backoff, Retry-After if sent, else backoff · 2^k)` before retrying, and
/// `timeout` bounds the whole logical request (every attempt and sleep together).
/// Timeouts, transport errors, other 4xx and oversized bodies are not retried. With a `cache_dir`, a
/// successful reply is stored under the SHA-256 of provider, URL and request body (never
/// the API key) and an identical request is answered from disk without an HTTP call.
///
/// ```
/// use std::time::Duration;
/// use s2c_agent::{HttpOptions, OpenAiConfig};
///
/// let http = HttpOptions {
///     timeout: Duration::from_secs(30),
///     max_retries: 1,
///     ..HttpOptions::default()
/// };
/// assert!(http.validate().is_ok());
/// assert_eq!(http.max_response_bytes, 4 << 20); // the default, 4 MiB
/// let config = OpenAiConfig { http, ..OpenAiConfig::for_model("gpt-5-mini") };
/// assert_eq!(config.http.timeout, Duration::from_secs(30));
///
/// // A zero timeout is refused, naming the field.
/// let bad = HttpOptions { timeout: Duration::ZERO, ..HttpOptions::default() };
/// assert!(bad.validate().unwrap_err().to_string().contains("`timeout`"));
/// ```
///
/// [`OpenAiConfig::http`]: crate::OpenAiConfig::http
/// [`AnthropicConfig::http`]: crate::AnthropicConfig::http
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(docsrs, doc(cfg(feature = "http")))]
pub struct HttpOptions {
    /// Bound on one logical request: every attempt, backoff sleep and body read
    /// together (default 120 s; the CLI's `--llm-timeout`, the environment's
    /// `S2C_LLM_TIMEOUT`); must be positive.
    pub timeout: Duration,
    /// Retries after a 429 or 5xx reply (default 3; at most 20).
    pub max_retries: u32,
    /// First backoff, doubled per retry (default 1 s).
    pub backoff: Duration,
    /// Largest backoff, also the cap on a server's `Retry-After` (default 5 s).
    pub max_backoff: Duration,
    /// Largest accepted response body in bytes (default 4 MiB); must be positive.
    pub max_response_bytes: u64,
    /// Directory of the response cache, created when the backend is built; `None`
    /// disables the cache (default).
    pub cache_dir: Option<PathBuf>,
}

impl Default for HttpOptions {
    fn default() -> Self {
        Self {
            timeout: Duration::from_secs(120),
            max_retries: 3,
            backoff: Duration::from_secs(1),
            // A few seconds: a `Retry-After: 1e308` (or 90) must not stall a run.
            max_backoff: Duration::from_secs(5),
            max_response_bytes: 4 << 20,
            cache_dir: None,
        }
    }
}

impl HttpOptions {
    /// Checks the options; the backends call it when they are built.
    ///
    /// # Errors
    /// [`AgentError::Config`] naming the field: `timeout` or `max_response_bytes` of
    /// zero, or `max_retries` above 20.
    pub fn validate(&self) -> Result<(), AgentError> {
        if self.timeout.is_zero() {
            return Err(AgentError::config("timeout", "must be positive"));
        }
        if self.max_response_bytes == 0 {
            return Err(AgentError::config("max_response_bytes", "must be positive"));
        }
        if self.max_retries > 20 {
            return Err(AgentError::config(
                "max_retries",
                format!("{} is too many (at most 20)", self.max_retries),
            ));
        }
        Ok(())
    }
}

/// A successful reply body, or where it came from.
pub(crate) struct Reply {
    pub body: String,
}

/// What a cache entry holds.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct CachedCompletion {
    pub model: String,
    pub text: String,
    pub prompt_tokens: u64,
    pub completion_tokens: u64,
}

pub(crate) struct HttpCore {
    agent: ureq::Agent,
    pub(crate) options: HttpOptions,
    totals: Arc<Mutex<Usage>>,
    /// Strings never to show: the API key, a URL's user-info.
    secrets: Vec<String>,
}

/// What replaces a secret in every string the core returns.
pub(crate) const REDACTED: &str = "[redacted]";

/// Secrets shorter than this are not redacted: replacing every "ab" in a reply would
/// garble it, and such a key protects nothing anyway.
const MIN_SECRET_LEN: usize = 4;

/// The user-info of an `http(s)://user:pass@host/...` URL: the whole `user:pass`, and
/// the password alone (or the user alone, as some APIs take a token as the user).
pub(crate) fn userinfo_secrets(url: &str) -> Vec<String> {
    let Some((_, rest)) = url.split_once("://") else {
        return Vec::new();
    };
    let authority = rest.split(['/', '?', '#']).next().unwrap_or("");
    let Some((info, _host)) = authority.rsplit_once('@') else {
        return Vec::new();
    };
    let mut out = vec![info.to_string()];
    match info.split_once(':') {
        Some((_, pass)) => out.push(pass.to_string()),
        None => out.push(info.to_string()),
    }
    out
}

/// `url` with its user-info replaced by [`REDACTED`].
pub(crate) fn redact_userinfo(url: &str) -> String {
    let mut out = url.to_string();
    for s in userinfo_secrets(url) {
        if !s.is_empty() {
            out = out.replace(&s, REDACTED);
        }
    }
    out
}

/// The delay before retry `attempt` (from 0): `min(max_backoff, retry_after or
/// backoff · 2^attempt)`.
pub(crate) fn retry_delay(
    o: &HttpOptions,
    attempt: u32,
    retry_after: Option<Duration>,
) -> Duration {
    let exp = o.backoff.saturating_mul(1u32 << attempt.min(16));
    retry_after.unwrap_or(exp).min(o.max_backoff)
}

impl std::fmt::Debug for HttpCore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HttpCore")
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

fn excerpt(s: &str, n: usize) -> String {
    let mut e: String = s.chars().take(n).collect();
    if s.chars().count() > n {
        e.push('…');
    }
    e
}

/// The delay a `Retry-After` value in seconds asks for, capped at `cap`; `None` for a
/// value that is not a non-negative finite number (an HTTP-date included, which then
/// falls back to the exponential backoff).
fn retry_after_secs(value: &str, cap: Duration) -> Option<Duration> {
    let secs: f64 = value.trim().parse().ok()?;
    if !secs.is_finite() {
        return None;
    }
    // `try_from` refuses negatives; a value too large for a `Duration` is capped, since
    // the server clearly meant "a long time".
    match Duration::try_from_secs_f64(secs) {
        Ok(d) => Some(d.min(cap)),
        Err(_) if secs > 0.0 => Some(cap),
        Err(_) => None,
    }
}

fn retry_after(resp: &ureq::http::Response<ureq::Body>, cap: Duration) -> Option<Duration> {
    let v = resp.headers().get("retry-after")?.to_str().ok()?;
    retry_after_secs(v, cap)
}

impl HttpCore {
    pub(crate) fn new(options: HttpOptions) -> Result<Self, AgentError> {
        options.validate()?;
        if let Some(dir) = &options.cache_dir {
            std::fs::create_dir_all(dir).map_err(|source| AgentError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        // rustls with the *ring* provider: no OpenSSL, no aws-lc (which needs cmake).
        // rustls 0.23.48 deprecates it only for lacking post-quantum key exchange, which
        // the model APIs do not require.
        #[allow(deprecated)]
        let provider = Arc::new(rustls::crypto::ring::default_provider());
        let tls = ureq::tls::TlsConfig::builder()
            .provider(ureq::tls::TlsProvider::Rustls)
            .unversioned_rustls_crypto_provider(provider)
            .build();
        let agent = ureq::Agent::config_builder()
            .timeout_global(Some(options.timeout))
            .http_status_as_error(false)
            .tls_config(tls)
            .build()
            .new_agent();
        Ok(Self {
            agent,
            options,
            totals: Arc::new(Mutex::new(Usage::default())),
            secrets: Vec::new(),
        })
    }

    /// Adds a string that must never appear in what the core returns.
    pub(crate) fn add_secret(&mut self, secret: &str) {
        let s = secret.trim();
        if s.chars().count() >= MIN_SECRET_LEN && !self.secrets.iter().any(|x| x == s) {
            self.secrets.push(s.to_string());
            // Longest first, so that `user:pass` goes before `pass`.
            self.secrets.sort_by_key(|x| std::cmp::Reverse(x.len()));
        }
    }

    /// `text` with every secret replaced by [`REDACTED`].
    pub(crate) fn redact(&self, text: &str) -> String {
        let mut out = text.to_string();
        for s in &self.secrets {
            if out.contains(s.as_str()) {
                out = out.replace(s.as_str(), REDACTED);
            }
        }
        out
    }

    /// `e` with every secret in its strings replaced by [`REDACTED`].
    pub(crate) fn redact_error(&self, e: AgentError) -> AgentError {
        let r = |s: String| self.redact(&s);
        match e {
            AgentError::Transport { url, message } => AgentError::Transport {
                url: r(url),
                message: r(message),
            },
            AgentError::Timeout { url, seconds } => AgentError::Timeout {
                url: r(url),
                seconds,
            },
            AgentError::Http {
                status,
                url,
                attempts,
                body,
            } => AgentError::Http {
                status,
                url: r(url),
                attempts,
                body: r(body),
            },
            AgentError::ResponseTooLarge { url, limit } => {
                AgentError::ResponseTooLarge { url: r(url), limit }
            }
            AgentError::InvalidJson { context, message } => AgentError::InvalidJson {
                context: r(context),
                message: r(message),
            },
            AgentError::Schema { context, message } => AgentError::Schema {
                context: r(context),
                message: r(message),
            },
            AgentError::Io { path, source } => AgentError::Io {
                path: r(path),
                source: std::io::Error::new(source.kind(), r(source.to_string())),
            },
            other => other,
        }
    }

    pub(crate) fn totals(&self) -> Usage {
        self.totals.lock().map(|u| *u).unwrap_or_default()
    }

    pub(crate) fn record(&self, u: Usage) {
        if let Ok(mut t) = self.totals.lock() {
            *t += u;
        }
    }

    fn cache_path(&self, key: &str) -> Option<PathBuf> {
        self.options
            .cache_dir
            .as_ref()
            .map(|d| d.join(format!("{key}.json")))
    }

    /// A cached completion for `key`, if the cache has one (unreadable entries are
    /// treated as absent).
    pub(crate) fn cache_get(&self, key: &str) -> Option<CachedCompletion> {
        let path = self.cache_path(key)?;
        let text = std::fs::read_to_string(path).ok()?;
        serde_json::from_str(&text).ok()
    }

    pub(crate) fn cache_put(&self, key: &str, c: &CachedCompletion) -> Result<(), AgentError> {
        let Some(path) = self.cache_path(key) else {
            return Ok(());
        };
        let dir = path.parent().unwrap_or(Path::new("."));
        let io = |source| AgentError::Io {
            path: path.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        // Write then rename, so a concurrent reader never sees half a file.
        let tmp = dir.join(format!("{key}.{}.tmp", std::process::id()));
        let text = serde_json::to_string_pretty(c).unwrap_or_default();
        std::fs::write(&tmp, text).map_err(io)?;
        std::fs::rename(&tmp, &path).map_err(io)
    }

    /// POSTs `body` to `url` with retries, all within `min(timeout, limit)`; returns
    /// the body of a 2xx reply. `usage` receives the requests sent and the time waited,
    /// success or not. Nothing returned is redacted yet (see [`Self::redact`]).
    pub(crate) fn post(
        &self,
        url: &str,
        headers: &[(&str, String)],
        body: &serde_json::Value,
        usage: &mut Usage,
        limit: Duration,
    ) -> Result<Reply, AgentError> {
        let payload = body.to_string();
        let o = &self.options;
        let started = Instant::now();
        let bound = o.timeout.min(limit);
        let deadline = started + bound;
        let result = (|| {
            let mut attempt: u32 = 0;
            loop {
                let Some(left) = deadline
                    .checked_duration_since(Instant::now())
                    .filter(|d| !d.is_zero())
                else {
                    return Err(self.timeout_after(url, bound));
                };
                let mut req = self
                    .agent
                    .post(url)
                    .config()
                    // The attempt gets what is left of the call's deadline, not a fresh
                    // `timeout`: a trickling body or repeated 503s stay within one.
                    .timeout_global(Some(left))
                    .build()
                    .header("content-type", "application/json");
                for (k, v) in headers {
                    req = req.header(*k, v.as_str());
                }
                usage.calls += 1;
                let sent = req.send(payload.as_str());
                let mut resp = match sent {
                    Ok(r) => r,
                    Err(e) => return Err(self.map_error(url, e, bound)),
                };
                let status = resp.status().as_u16();
                let retryable = status == 429 || (500..600).contains(&status);
                // Retry-After only means something on a reply that is retried.
                let wait = retryable
                    .then(|| retry_after(&resp, o.max_backoff))
                    .flatten();
                let text = self.read_body(url, &mut resp, bound)?;
                if (200..300).contains(&status) {
                    return Ok(Reply { body: text });
                }
                let delay = retry_delay(o, attempt, wait);
                // A retry whose sleep alone passes the deadline could only time out.
                let in_time = Instant::now() + delay < deadline;
                if !retryable || attempt >= o.max_retries || !in_time {
                    return Err(AgentError::Http {
                        status,
                        url: url.to_string(),
                        attempts: attempt + 1,
                        body: excerpt(&text, 300),
                    });
                }
                std::thread::sleep(delay);
                attempt += 1;
            }
        })();
        usage.latency_seconds += started.elapsed().as_secs_f64();
        result
    }

    fn read_body(
        &self,
        url: &str,
        resp: &mut ureq::http::Response<ureq::Body>,
        bound: Duration,
    ) -> Result<String, AgentError> {
        let limit = self.options.max_response_bytes;
        let too_large = || AgentError::ResponseTooLarge {
            url: url.to_string(),
            limit,
        };
        // A declared length over the limit is refused before reading.
        if resp.body().content_length().is_some_and(|n| n > limit) {
            return Err(too_large());
        }
        let mut buf = Vec::new();
        let reader = resp.body_mut().as_reader();
        match reader.take(limit + 1).read_to_end(&mut buf) {
            Ok(_) => {}
            Err(e) => return Err(self.map_io(url, e, bound)),
        }
        if buf.len() as u64 > limit {
            return Err(too_large());
        }
        String::from_utf8(buf).map_err(|e| AgentError::InvalidJson {
            context: format!("response of {url}"),
            message: format!("not UTF-8: {e}"),
        })
    }

    fn map_io(&self, url: &str, e: std::io::Error, bound: Duration) -> AgentError {
        use std::io::ErrorKind;
        // ureq reports its own errors through io::Error when reading a body.
        let inner = e
            .get_ref()
            .and_then(|i| i.downcast_ref::<ureq::Error>())
            .map(|u| format!("{u}"));
        match e.kind() {
            ErrorKind::TimedOut | ErrorKind::WouldBlock => self.timeout_after(url, bound),
            _ if inner.as_deref().is_some_and(|s| s.starts_with("timeout")) => {
                self.timeout_after(url, bound)
            }
            _ => AgentError::Transport {
                url: url.to_string(),
                message: inner.unwrap_or_else(|| e.to_string()),
            },
        }
    }

    fn timeout_after(&self, url: &str, bound: Duration) -> AgentError {
        AgentError::Timeout {
            url: url.to_string(),
            seconds: bound.as_secs_f64(),
        }
    }

    fn map_error(&self, url: &str, e: ureq::Error, bound: Duration) -> AgentError {
        match e {
            ureq::Error::Timeout(_) => self.timeout_after(url, bound),
            ureq::Error::BodyExceedsLimit(_) => AgentError::ResponseTooLarge {
                url: url.to_string(),
                limit: self.options.max_response_bytes,
            },
            ureq::Error::Io(io) => self.map_io(url, io, bound),
            other => AgentError::Transport {
                url: url.to_string(),
                message: other.to_string(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{redact_userinfo, retry_after_secs, retry_delay, HttpOptions};
    use std::time::Duration;

    #[test]
    fn default_retry_after_is_capped_at_five_seconds() {
        // Before: the default cap was 30 s, so `Retry-After: 1e308` on three retries
        // cost 90 s per call (issue "hardening").
        let o = HttpOptions::default();
        for v in ["1e308", "90", "1e20"] {
            let wait = retry_after_secs(v, o.max_backoff);
            for attempt in 0..4 {
                let d = retry_delay(&o, attempt, wait);
                assert!(d <= Duration::from_secs(5), "{v} at {attempt}: {d:?}");
            }
        }
        // The exponential backoff is capped the same way.
        assert_eq!(retry_delay(&o, 10, None), Duration::from_secs(5));
        assert_eq!(retry_delay(&o, 0, None), Duration::from_secs(1));
        assert_eq!(
            retry_delay(&o, 0, Some(Duration::from_millis(1500))),
            Duration::from_millis(1500)
        );
    }

    #[test]
    fn user_info_is_redacted_from_urls() {
        assert_eq!(
            redact_userinfo("http://bob:sk-secret-1@127.0.0.1:9/v1"),
            "http://[redacted]@127.0.0.1:9/v1"
        );
        assert_eq!(
            redact_userinfo("https://sk-token-2@api.example/v1/chat"),
            "https://[redacted]@api.example/v1/chat"
        );
        assert_eq!(
            redact_userinfo("http://127.0.0.1:9/v1"),
            "http://127.0.0.1:9/v1"
        );
        // An '@' in the path is not user-info.
        assert_eq!(redact_userinfo("http://h/v1/a@b"), "http://h/v1/a@b");
    }

    #[test]
    fn retry_after_values_are_checked_and_capped() {
        let cap = Duration::from_secs(30);
        assert_eq!(
            retry_after_secs(" 2.5 ", cap),
            Some(Duration::from_millis(2500))
        );
        assert_eq!(retry_after_secs("0", cap), Some(Duration::ZERO));
        assert_eq!(retry_after_secs("120", cap), Some(cap));
        // Larger than any Duration (this used to panic in Duration::from_secs_f64).
        assert_eq!(retry_after_secs("1e20", cap), Some(cap));
        assert_eq!(retry_after_secs("1e308", cap), Some(cap));
        for bad in ["-1", "-1e20", "NaN", "inf", "-inf", "", "soon"] {
            assert_eq!(retry_after_secs(bad, cap), None, "{bad:?}");
        }
        // An HTTP-date (RFC 9110 §10.2.3) is not a number of seconds: backoff instead.
        assert_eq!(retry_after_secs("Wed, 21 Oct 2015 07:28:00 GMT", cap), None);
    }
}
