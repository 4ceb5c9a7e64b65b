//! Per-run limits on model calls: a wall-time budget and a circuit breaker.
//!
//! One [`CallGuard`] is shared by the LLM agents of a run (SpecInt and Adapt). Before
//! each model call it is asked for admission; after it, told whether the call was
//! usable:
//!
//! ```text
//!   admit  = consecutive_failures < k  and  spent < budget      (else: no call, fallback)
//!   limit  = budget − spent                                     (caps the call's deadline)
//!   record(ok, t): spent += t;  consecutive_failures = ok ? 0 : consecutive_failures + 1
//! ```
//!
//! A failure is any reason the answer was not used: transport, timeout, HTTP status,
//! invalid or schema-violating JSON, a guardrail, a value that contradicts the text, a
//! false stop claim. After `k` (default [`DEFAULT_BREAKER_THRESHOLD`] = 3) consecutive
//! failures the breaker opens and stays open for the rest of the run: every later
//! request is answered by the deterministic agents without calling the server, and its
//! fallback reason says so ([`AgentError::CircuitOpen`]). Once the budget (default
//! [`DEFAULT_BUDGET`], 600 s) is spent, the same holds ([`AgentError::BudgetExhausted`]).
//!
//! ```
//! use std::time::Duration;
//! use s2c_agent::{CallGuard, CallLimits};
//!
//! let guard = CallGuard::new(CallLimits { breaker_threshold: 2, ..CallLimits::default() })?;
//! assert!(guard.admit().is_ok());
//! guard.record(false, Duration::from_millis(5));
//! guard.record(false, Duration::from_millis(5));
//! let refused = guard.admit().unwrap_err();
//! assert!(refused.to_string().contains("circuit breaker open after 2 consecutive"));
//! assert!(guard.status().open);
//! # Ok::<(), s2c_agent::AgentError>(())
//! ```
//!
//! # References
//! - The issue "hardening" (a design against an always-failing server took 20 minutes).
//! - M. Nygard, *Release It!*, 2007 (the circuit-breaker pattern).

use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::error::AgentError;

/// Consecutive model failures after which the rest of a run is deterministic.
pub const DEFAULT_BREAKER_THRESHOLD: u32 = 3;

/// Wall time a run may spend waiting for models, all calls and retries together.
pub const DEFAULT_BUDGET: Duration = Duration::from_secs(600);

/// The limits of a [`CallGuard`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CallLimits {
    /// Wall time all model calls of the run may take together (default 600 s); must be
    /// positive.
    pub budget: Duration,
    /// Consecutive failures that open the breaker (default 3); at least 1.
    pub breaker_threshold: u32,
}

impl Default for CallLimits {
    fn default() -> Self {
        Self {
            budget: DEFAULT_BUDGET,
            breaker_threshold: DEFAULT_BREAKER_THRESHOLD,
        }
    }
}

impl CallLimits {
    /// Checks the limits.
    ///
    /// # Errors
    /// [`AgentError::Config`] naming `budget` (zero) or `breaker_threshold` (zero).
    pub fn validate(&self) -> Result<(), AgentError> {
        if self.budget.is_zero() {
            return Err(AgentError::config("budget", "must be positive"));
        }
        if self.breaker_threshold == 0 {
            return Err(AgentError::config(
                "breaker_threshold",
                "must be at least 1",
            ));
        }
        Ok(())
    }
}

/// What a [`CallGuard`] has seen so far.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GuardStatus {
    /// Calls admitted.
    pub admitted: u32,
    /// Requests answered without a call because the breaker was open or the budget spent.
    pub refused: u32,
    /// Failures since the last success.
    pub consecutive_failures: u32,
    /// Wall time the admitted calls took, seconds.
    pub spent_seconds: f64,
    /// Whether the breaker is open (it stays open for the rest of the run).
    pub open: bool,
}

/// The shared budget and circuit breaker of a run's model calls (module docs).
///
/// Cloning shares the state, so the SpecInt and Adapt agents of one run can hold the
/// same guard. The default has the default limits.
#[derive(Debug, Clone, Default)]
pub struct CallGuard {
    limits: CallLimits,
    state: Arc<Mutex<GuardStatus>>,
}

impl CallGuard {
    /// A guard with these limits.
    ///
    /// # Errors
    /// Those of [`CallLimits::validate`].
    pub fn new(limits: CallLimits) -> Result<Self, AgentError> {
        limits.validate()?;
        Ok(Self {
            limits,
            state: Arc::default(),
        })
    }

    /// The limits.
    pub fn limits(&self) -> CallLimits {
        self.limits
    }

    /// The state so far.
    pub fn status(&self) -> GuardStatus {
        self.state.lock().map(|s| *s).unwrap_or_default()
    }

    /// Admits one call and returns the time it may take at most (what is left of the
    /// budget).
    ///
    /// # Errors
    /// [`AgentError::CircuitOpen`] or [`AgentError::BudgetExhausted`]; no call must be
    /// made then.
    pub fn admit(&self) -> Result<Duration, AgentError> {
        let Ok(mut s) = self.state.lock() else {
            // A poisoned lock means a panic elsewhere; calling a model is not worth it.
            return Err(AgentError::CircuitOpen { failures: 0 });
        };
        if s.open {
            s.refused += 1;
            return Err(AgentError::CircuitOpen {
                failures: self.limits.breaker_threshold,
            });
        }
        let budget = self.limits.budget.as_secs_f64();
        let left = budget - s.spent_seconds;
        if left <= 0.0 {
            s.refused += 1;
            return Err(AgentError::BudgetExhausted {
                budget_seconds: budget,
            });
        }
        s.admitted += 1;
        Ok(Duration::from_secs_f64(left))
    }

    /// Records the outcome of an admitted call: `ok` when its answer was used, and the
    /// wall time it took.
    pub fn record(&self, ok: bool, took: Duration) {
        if let Ok(mut s) = self.state.lock() {
            s.spent_seconds += took.as_secs_f64();
            if ok {
                s.consecutive_failures = 0;
            } else {
                s.consecutive_failures = s.consecutive_failures.saturating_add(1);
                if s.consecutive_failures >= self.limits.breaker_threshold {
                    s.open = true;
                }
            }
        }
    }
}
