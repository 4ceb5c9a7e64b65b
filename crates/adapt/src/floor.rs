//! The gamma floor: a severity- and iteration-aware lower bound γ_min on γ.
//!
//! Minimising γ alone can give fast, badly damped loops. When a **transient** violation
//! (settling time or overshoot) is present, the floor is raised (docs/method.md §5, paper
//! Algorithm "Gamma-Floor Guardrail Update"). With `sev` the largest severity among the
//! transient violations, γ_last the γ of the last *feasible* design and `i ≥ 1` the
//! adaptation iteration:
//!
//! ```text
//!   γ_base = {low: 0.05, medium: 0.10, high: 0.20, critical: 0.20} · γ_target
//!   m      = {low: 1.2,  medium: 2.0,  high: 5.0,  critical: 10.0}
//!   γ_hist = γ_last · m · (1 + 0.1 · min(i − 1, 5))
//!   γ_min ← min(0.9 γ_target, max(γ_min, γ_base, γ_hist))
//! ```
//!
//! Without a feasible design yet, the γ_hist term is left out. Without a transient
//! violation the floor is unchanged. Without a γ_target (no H∞ requirement) the floor
//! stays 0: its cap is undefined (see [`crate::targets`]). When adaptation lowers
//! γ_target below γ_min / 0.9, [`crate::guard::apply`] lowers γ_min to 0.9 γ_target, so
//! the floor is non-decreasing only while γ_target is unchanged and never exceeds the cap.
//!
//! NN1 (paper Appendix "NN1 Showcase", iteration 1): γ_target = 20, γ_last = 14.64, high,
//! i = 1 gives γ_min = min(18, max(0, 4, 73.2)) = 18.
//!
//! ```
//! use s2c_adapt::{gamma_floor, Severity};
//! let f = gamma_floor(0.0, 20.0, Severity::High, Some(14.64), 1)?;
//! assert!((f.value - 18.0).abs() < 1e-12);
//! # Ok::<(), s2c_adapt::AdaptError>(())
//! ```
//!
//! # References
//! - docs/method.md §5 (gamma floor, cap follows γ_target).
//! - S2C paper (`s2c-paper.tex`), §"Gamma-Floor Guardrails" and Appendix "Gamma-Floor
//!   Guardrail Formulation" (equations for γ_base, γ_hist, m and the update rule).

use serde::{Deserialize, Serialize};

use crate::check::{Severity, Violation};
use crate::error::{AdaptError, Result};
use crate::targets::{DesignTargets, TargetField, GAMMA_CAP_FRACTION};

/// γ_base / γ_target by severity.
pub fn base_fraction(severity: Severity) -> f64 {
    match severity {
        Severity::Low => 0.05,
        Severity::Medium => 0.10,
        Severity::High | Severity::Critical => 0.20,
    }
}

/// The multiplier m of γ_hist by severity.
pub fn history_multiplier(severity: Severity) -> f64 {
    match severity {
        Severity::Low => 1.2,
        Severity::Medium => 2.0,
        Severity::High => 5.0,
        Severity::Critical => 10.0,
    }
}

/// The terms of one floor update, for tests and reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct GammaFloor {
    /// γ_base.
    #[serde(with = "s2c_json::float")]
    pub base: f64,
    /// The iteration factor 1 + 0.1 · min(i − 1, 5).
    #[serde(with = "s2c_json::float")]
    pub iteration_factor: f64,
    /// γ_hist (`None` without a feasible design).
    #[serde(with = "s2c_json::float_opt")]
    pub hist: Option<f64>,
    /// The cap 0.9 γ_target.
    #[serde(with = "s2c_json::float")]
    pub cap: f64,
    /// The new γ_min.
    #[serde(with = "s2c_json::float")]
    pub value: f64,
}

/// One gamma-floor update, exactly the formula of the module docs.
///
/// # Errors
/// [`AdaptError::InvalidValue`] naming `gamma_target` (not positive and finite),
/// `gamma_min` (negative or not finite) or `gamma_last` (not positive and finite);
/// [`AdaptError::InvalidIteration`] for `iteration = 0`.
pub fn gamma_floor(
    gamma_min: f64,
    gamma_target: f64,
    severity: Severity,
    gamma_last: Option<f64>,
    iteration: u32,
) -> Result<GammaFloor> {
    let bad = |field: &str, value: f64, reason: &str| AdaptError::InvalidValue {
        field: field.to_string(),
        value,
        reason: reason.to_string(),
    };
    if iteration == 0 {
        return Err(AdaptError::InvalidIteration { iteration });
    }
    if !(gamma_target.is_finite() && gamma_target > 0.0) {
        return Err(bad(
            "gamma_target",
            gamma_target,
            "must be positive and finite",
        ));
    }
    if !(gamma_min.is_finite() && gamma_min >= 0.0) {
        return Err(bad(
            "gamma_min",
            gamma_min,
            "must be non-negative and finite",
        ));
    }
    if let Some(g) = gamma_last {
        if !(g.is_finite() && g > 0.0) {
            return Err(bad(
                "gamma_last",
                g,
                "the γ of a feasible design must be positive and finite",
            ));
        }
    }
    let base = base_fraction(severity) * gamma_target;
    let iteration_factor = 1.0 + 0.1 * f64::from((iteration - 1).min(5));
    let hist = gamma_last.map(|g| g * history_multiplier(severity) * iteration_factor);
    let cap = GAMMA_CAP_FRACTION * gamma_target;
    let raised = gamma_min.max(base).max(hist.unwrap_or(0.0));
    Ok(GammaFloor {
        base,
        iteration_factor,
        hist,
        cap,
        value: cap.min(raised),
    })
}

/// The largest severity among the transient violations, if any.
pub fn transient_severity(violations: &[Violation]) -> Option<Severity> {
    violations
        .iter()
        .filter(|v| v.transient)
        .map(|v| v.severity)
        .max()
}

impl DesignTargets {
    /// Applies the gamma-floor rule for this iteration and records the change.
    ///
    /// `gamma_last` is the γ of the last feasible design
    /// ([`crate::DesignMemory::last_feasible_gamma`]). The targets are returned unchanged
    /// when no violation is transient or there is no γ_target.
    ///
    /// # Errors
    /// Those of [`gamma_floor`].
    pub fn raise_gamma_floor(
        &self,
        violations: &[Violation],
        gamma_last: Option<f64>,
        iteration: u32,
    ) -> Result<DesignTargets> {
        if iteration == 0 {
            return Err(AdaptError::InvalidIteration { iteration });
        }
        let (Some(sev), Some(gt)) = (transient_severity(violations), self.gamma_target()) else {
            return Ok(self.clone());
        };
        let f = gamma_floor(self.gamma_min(), gt, sev, gamma_last, iteration)?;
        let mut out = self.clone();
        if f.value > self.gamma_min() {
            let hist = f.hist.map_or_else(
                || "none (no feasible design yet)".to_string(),
                |h| h.to_string(),
            );
            let reason = format!(
                "gamma floor: {} transient violation at iteration {iteration}: \
                 γ_base = {}, γ_hist = {hist}, cap 0.9 γ_target = {} → γ_min = min(cap, max(γ_min, γ_base, γ_hist))",
                sev.as_str(),
                f.base,
                f.cap
            );
            out.set(TargetField::GammaMin, f.value, reason, iteration);
        }
        Ok(out)
    }
}
