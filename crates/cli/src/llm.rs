//! The flags that limit model calls, shared by `s2c spec` and `s2c design`.
//!
//! ```text
//! [--llm-timeout SECONDS] [--llm-budget SECONDS]
//! ```
//!
//! A flag wins over its environment variable (`S2C_LLM_TIMEOUT`, `S2C_LLM_BUDGET`), which
//! wins over the default (120 s per call, all retries included; 600 s per run). A value
//! that is not a positive, finite number of seconds is refused naming the flag (or the
//! variable), exit code 2. See `s2c_agent::spec` and `s2c_agent::guard`.

use clap::Args;
use s2c::agent::spec::LlmSettings;

use crate::error::CliError;

/// `--llm-timeout` and `--llm-budget`.
#[derive(Debug, Args)]
pub struct LlmLimits {
    /// Seconds one model call may take, all retries and waits included (default 120;
    /// env S2C_LLM_TIMEOUT).
    #[arg(
        long = "llm-timeout",
        value_name = "SECONDS",
        allow_hyphen_values = true
    )]
    timeout: Option<String>,
    /// Seconds all model calls of the run may take together; when spent, or after 3
    /// consecutive model failures, the rest of the run is deterministic (default 600;
    /// env S2C_LLM_BUDGET).
    #[arg(
        long = "llm-budget",
        value_name = "SECONDS",
        allow_hyphen_values = true
    )]
    budget: Option<String>,
}

impl LlmLimits {
    /// The settings: environment first, then the flags over it.
    pub fn settings(&self) -> Result<LlmSettings, CliError> {
        let usage = |e: s2c::agent::AgentError| CliError::Usage(e.to_string());
        let mut s = LlmSettings::from_env().map_err(usage)?;
        if let Some(t) = &self.timeout {
            s = s.with_timeout_seconds("--llm-timeout", t).map_err(usage)?;
        }
        if let Some(b) = &self.budget {
            s = s.with_budget_seconds("--llm-budget", b).map_err(usage)?;
        }
        Ok(s)
    }
}
