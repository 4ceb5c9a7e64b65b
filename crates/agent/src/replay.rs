//! Recorded exchanges: the [`Replay`] backend answers from a JSON file, and a
//! [`Recorder`] wraps any backend to write such a file.
//!
//! A request is answered by the recorded exchange whose request is *identical*
//! (messages, JSON mode, temperature, token limit); there is no fuzzy matching, so a
//! replay reproduces a run exactly or says which request it has no answer for:
//!
//! ```text
//!   replay(q) = completion_k   where request_k = q,   else ReplayMiss(key(q))
//! ```
//!
//! The file format (`s2c-agent replay v1`):
//!
//! ```json
//! { "format": "s2c-agent replay v1",
//!   "exchanges": [ { "request": {"messages": [{"role": "system", "content": "..."}],
//!                                "json_response": true, "temperature": 0.0, "max_tokens": null},
//!                    "completion": {"text": "...", "model": "gpt-5",
//!                                   "usage": {"calls": 1, "cache_hits": 0, "prompt_tokens": 812,
//!                                             "completion_tokens": 96, "latency_seconds": 3.1}} } ] }
//! ```
//!
//! A replayed answer reports the usage that was recorded with it, so a reproduced run
//! shows the cost of the original one.
//!
//! # References
//! - The issue "Agents with pluggable LLM backends" (replay for tests and for
//!   reproducing a published run).

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::digest::cache_key;
use crate::error::AgentError;
use crate::traits::ChatBackend;
use crate::types::{ChatRequest, Completion, Metered, Usage};

/// The format tag of replay files.
pub const REPLAY_FORMAT: &str = "s2c-agent replay v1";

/// One recorded request and its answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exchange {
    /// The request as sent.
    pub request: ChatRequest,
    /// The answer received.
    pub completion: Completion,
}

/// The content of a replay file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayLog {
    /// Must be [`REPLAY_FORMAT`].
    pub format: String,
    /// Where the exchanges come from (free text).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// The exchanges, in recording order.
    pub exchanges: Vec<Exchange>,
}

impl Default for ReplayLog {
    fn default() -> Self {
        Self {
            format: REPLAY_FORMAT.into(),
            note: None,
            exchanges: Vec::new(),
        }
    }
}

impl ReplayLog {
    /// Reads and checks a replay file.
    ///
    /// # Errors
    /// [`AgentError::Io`] when unreadable; [`AgentError::Config`] naming the file when it
    /// is not a replay log.
    pub fn load(path: &Path) -> Result<Self, AgentError> {
        let text = std::fs::read_to_string(path).map_err(|source| AgentError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let log: ReplayLog = serde_json::from_str(&text).map_err(|e| {
            AgentError::config(
                path.display().to_string(),
                format!("not a replay file ({e})"),
            )
        })?;
        if log.format != REPLAY_FORMAT {
            return Err(AgentError::config(
                path.display().to_string(),
                format!("format {:?}, expected {REPLAY_FORMAT:?}", log.format),
            ));
        }
        Ok(log)
    }

    /// Writes the log as pretty JSON.
    ///
    /// # Errors
    /// [`AgentError::Io`].
    pub fn save(&self, path: &Path) -> Result<(), AgentError> {
        let text = serde_json::to_string_pretty(self).unwrap_or_default();
        std::fs::write(path, text + "\n").map_err(|source| AgentError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

fn request_key(r: &ChatRequest) -> String {
    cache_key(
        "replay",
        "",
        &serde_json::to_value(r).unwrap_or(serde_json::Value::Null),
    )
}

/// A backend that answers from recorded exchanges.
#[derive(Debug)]
pub struct Replay {
    path: PathBuf,
    log: ReplayLog,
    totals: Mutex<Usage>,
}

impl Replay {
    /// Loads the replay file at `path`.
    ///
    /// # Errors
    /// Those of [`ReplayLog::load`].
    pub fn open(path: impl Into<PathBuf>) -> Result<Self, AgentError> {
        let path = path.into();
        let log = ReplayLog::load(&path)?;
        Ok(Self {
            path,
            log,
            totals: Mutex::new(Usage::default()),
        })
    }

    /// A replay of an in-memory log (`path` is only used in messages).
    pub fn from_log(log: ReplayLog, path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            log,
            totals: Mutex::new(Usage::default()),
        }
    }

    /// The exchanges.
    pub fn log(&self) -> &ReplayLog {
        &self.log
    }
}

impl ChatBackend for Replay {
    fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError> {
        let found = self
            .log
            .exchanges
            .iter()
            .find(|e| e.request == *request)
            .map(|e| e.completion.clone());
        match found {
            Some(c) => {
                if let Ok(mut t) = self.totals.lock() {
                    *t += c.usage;
                }
                Ok(c)
            }
            None => Err(AgentError::ReplayMiss {
                path: self.path.display().to_string(),
                key: request_key(request),
            }),
        }
    }

    fn model(&self) -> String {
        self.log
            .exchanges
            .first()
            .map_or_else(|| "replay".to_string(), |e| e.completion.model.clone())
    }

    fn usage(&self) -> Usage {
        self.totals.lock().map(|u| *u).unwrap_or_default()
    }
}

/// Wraps a backend and records every successful exchange, to be saved as a replay file.
#[derive(Debug)]
pub struct Recorder<B> {
    inner: B,
    log: Mutex<ReplayLog>,
}

impl<B: ChatBackend> Recorder<B> {
    /// Records the exchanges of `inner`.
    pub fn new(inner: B) -> Self {
        Self {
            inner,
            log: Mutex::new(ReplayLog::default()),
        }
    }

    /// The exchanges so far.
    pub fn log(&self) -> ReplayLog {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// Writes the exchanges so far to `path`.
    ///
    /// # Errors
    /// [`AgentError::Io`].
    pub fn save(&self, path: &Path) -> Result<(), AgentError> {
        self.log().save(path)
    }
}

impl<B: ChatBackend> ChatBackend for Recorder<B> {
    fn complete(&self, request: &ChatRequest) -> Result<Completion, AgentError> {
        self.complete_metered(request).result
    }

    fn complete_metered(&self, request: &ChatRequest) -> Metered {
        self.record(request, self.inner.complete_metered(request))
    }

    fn complete_within(&self, request: &ChatRequest, limit: std::time::Duration) -> Metered {
        self.record(request, self.inner.complete_within(request, limit))
    }

    fn model(&self) -> String {
        self.inner.model()
    }

    fn usage(&self) -> Usage {
        self.inner.usage()
    }
}

impl<B> Recorder<B> {
    fn record(&self, request: &ChatRequest, m: Metered) -> Metered {
        if let (Ok(c), Ok(mut log)) = (&m.result, self.log.lock()) {
            log.exchanges.push(Exchange {
                request: request.clone(),
                completion: c.clone(),
            });
        }
        m
    }
}
