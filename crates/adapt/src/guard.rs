//! Guardrails: every proposed update passes through [`apply`], whoever proposed it.
//!
//! With `ℓ` the band limit of the iteration ([`Band::max_change`]: 10 % in iterations
//! 1–3, 20 % in 4–7, 40 % from 8 on), an update of a knob from `old` to `v` is applied as
//!
//! ```text
//!   rejected  if v is NaN or ±∞                           (Rule::NotFinite)
//!   rejected  if v ≤ 0                                    (Rule::NonPositive)
//!   rejected  if the knob is inactive: no γ_target, α = 0  (Rule::Inactive)
//!   clamped   to [old (1 − ℓ), old (1 + ℓ)]               (Rule::ChangeLimit)
//! ```
//!
//! An advisor that solves and measures every step before proposing it may declare its own
//! ℓ ([`apply_within`]); that limit is symmetric on a log scale, `[old (1 − ℓ), old / (1 − ℓ)]`.
//!
//! γ_min is special, because the gamma floor wins over any proposal:
//!
//! ```text
//!   rejected  if v < γ_min              (Rule::GammaFloor: only the cap may lower it)
//!   clamped   to γ_min + ℓ γ_target     (Rule::ChangeLimit; γ_min may start at 0)
//!   clamped   to 0.9 γ_target           (Rule::GammaCap)
//! ```
//!
//! and after a γ_target change, γ_min ← min(γ_min, 0.9 γ_target) (docs/method.md §5).
//! Knobs are processed in the order γ_target, γ_min, α, x_min_eig; a second update of the
//! same knob in one proposal is rejected (Rule::Duplicate).
//!
//! A requirement relaxation from the current target `c` (original `t₀`) to `v` is
//! accepted only where the priority allows it ([`Priority::max_relaxation`]: low 50 %,
//! medium 25 %, high 10 % of `t₀` in total, critical never), moves in the relaxing
//! direction (up for upper bounds, down for the decay rate) and is clamped to the band
//! limit `ℓ c` per iteration. Each accepted one is recorded as a [`Relaxation`] with old
//! and new values.
//!
//! The choice of clamping over rejecting for magnitude limits is deliberate: a model that
//! proposes "relax γ by 25 %" in iteration 1 (the paper's own prompt says 20–30 % on
//! infeasibility) gets the 10 % the band allows instead of nothing. Every clamp and
//! rejection names its [`Rule`].
//!
//! Invariants of the result (tested by property tests): those of
//! [`crate::targets`], plus each knob's relative change within `ℓ` (γ_min: within
//! `ℓ γ_target` upward, and downward only through the cap), and no critical or
//! over-allowance relaxation.
//!
//! # References
//! - docs/method.md §5 (guardrails, gamma floor, relaxation only where the priority allows).
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (step sizes by band) and
//!   §"Gamma-Floor Guardrails".

use serde::{Deserialize, Serialize};

use crate::check::Violation;
use crate::error::Result;
use crate::proposal::{Proposal, RelaxationRequest, TargetUpdate};
use crate::requirements::{Priority, RequirementKind, Requirements};
use crate::targets::{Band, DesignTargets, Relaxation, TargetField, GAMMA_CAP_FRACTION};

/// Relative tolerance on the change limits, so that a step of exactly `ℓ` computed in
/// floating point (e.g. `old * 1.1`) is not clamped by rounding.
pub const CHANGE_TOLERANCE: f64 = 1e-9;

/// A guardrail rule that an update broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Rule {
    /// The value is NaN or infinite.
    NotFinite,
    /// The value is zero or negative.
    NonPositive,
    /// The knob is inactive and a proposal cannot switch it on (γ_target without an H∞
    /// requirement, γ_min without γ_target, α = 0 without a settling or decay
    /// requirement).
    Inactive,
    /// The change exceeds the band limit of the iteration.
    ChangeLimit,
    /// The proposal would lower the gamma floor.
    GammaFloor,
    /// γ_min above 0.9 γ_target.
    GammaCap,
    /// A second update of the same knob or requirement in one proposal.
    Duplicate,
    /// A relaxation of a requirement the user did not give.
    UnknownRequirement,
    /// A relaxation of a critical requirement.
    CriticalPriority,
    /// The total relaxation would exceed what the priority allows.
    RelaxationLimit,
    /// The "relaxation" tightens the requirement or leaves it unchanged.
    NotARelaxation,
    /// The relaxed requirement would be invalid (e.g. an overshoot of 1 or more).
    InvalidRequirement,
}

impl Rule {
    /// The snake_case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Rule::NotFinite => "not_finite",
            Rule::NonPositive => "non_positive",
            Rule::Inactive => "inactive",
            Rule::ChangeLimit => "change_limit",
            Rule::GammaFloor => "gamma_floor",
            Rule::GammaCap => "gamma_cap",
            Rule::Duplicate => "duplicate",
            Rule::UnknownRequirement => "unknown_requirement",
            Rule::CriticalPriority => "critical_priority",
            Rule::RelaxationLimit => "relaxation_limit",
            Rule::NotARelaxation => "not_a_relaxation",
            Rule::InvalidRequirement => "invalid_requirement",
        }
    }
}

impl std::fmt::Display for Rule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One item of a proposal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProposedUpdate {
    /// A design-target update.
    Target(TargetUpdate),
    /// A requirement relaxation.
    Relaxation(RelaxationRequest),
}

/// An update the guardrails refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rejected {
    /// The update as proposed.
    pub update: ProposedUpdate,
    /// The rule it broke.
    pub rule: Rule,
    /// Details with numbers.
    pub detail: String,
}

/// An update the guardrails applied with a smaller magnitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clamped {
    /// The update as proposed.
    pub update: ProposedUpdate,
    /// The value actually applied.
    #[serde(with = "s2c_json::float")]
    pub applied: f64,
    /// The limit that bound it.
    pub rule: Rule,
}

/// What [`apply`] did with a proposal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Applied {
    /// The new design targets (with history and relaxations recorded).
    pub targets: DesignTargets,
    /// The relaxations accepted in this call.
    pub relaxations: Vec<Relaxation>,
    /// Updates applied with a clamped magnitude.
    pub clamped: Vec<Clamped>,
    /// Updates refused.
    pub rejected: Vec<Rejected>,
}

/// The largest factor by which the condition bound κ may move in one iteration.
pub const CONDITION_STEP: f64 = 3.0;
/// The smallest condition bound κ: X ⪯ κ x_min I needs κ > 1 to leave X any room.
pub const CONDITION_MIN: f64 = 1.01;

fn within(old: f64, v: f64, limit: f64) -> bool {
    (v - old).abs() <= limit * old * (1.0 + CHANGE_TOLERANCE)
}

/// The change limit a knob update is held to: the band's `[old (1 − ℓ), old (1 + ℓ)]`,
/// or, for a limit an advisor declared, `[old (1 − ℓ), old / (1 − ℓ)]`, the same factor
/// both ways on a log scale (ℓ = 0.8: from 0.2× to 5×).
#[derive(Debug, Clone, Copy)]
struct Limit {
    l: f64,
    declared: bool,
}

impl Limit {
    fn lower(self, old: f64) -> f64 {
        old * (1.0 - self.l)
    }

    fn upper(self, old: f64) -> f64 {
        if self.declared {
            old / (1.0 - self.l)
        } else {
            old * (1.0 + self.l)
        }
    }

    fn admits(self, old: f64, v: f64) -> bool {
        let tol = 1.0 + CHANGE_TOLERANCE;
        v >= self.lower(old) / tol && v <= self.upper(old) * tol
    }
}

/// Applies a proposal under the guardrails of the module docs.
///
/// ```
/// use s2c_adapt::{apply, DesignTargets, Proposal, Requirements, Rule, TargetField, TargetUpdate};
/// let req = Requirements::from_json(r#"{"h_infinity_norm": {"target": 20.0},
///                                       "settling_time": {"target": 16.0}}"#)?;
/// let t = DesignTargets::from_requirements(&req);
/// let p = Proposal {
///     target_updates: vec![
///         TargetUpdate { field: TargetField::GammaTarget, value: 30.0, reason: "relax".into() },
///         TargetUpdate { field: TargetField::Alpha, value: f64::NAN, reason: "oops".into() },
///     ],
///     ..Proposal::default()
/// };
/// let a = apply(&t, &p, &req, 1)?;
/// assert!((a.targets.gamma_target().unwrap() - 22.0).abs() < 1e-12); // +10 % in band 1
/// assert_eq!(a.clamped[0].rule, Rule::ChangeLimit);
/// assert_eq!(a.rejected[0].rule, Rule::NotFinite);
/// # Ok::<(), s2c_adapt::AdaptError>(())
/// ```
///
/// # Errors
/// [`crate::AdaptError::InvalidIteration`] for `iteration = 0`. Bad proposals are never
/// errors; they are clamped or rejected.
pub fn apply(
    targets: &DesignTargets,
    proposal: &Proposal,
    requirements: &Requirements,
    iteration: u32,
) -> Result<Applied> {
    apply_within(targets, proposal, requirements, iteration, None)
}

/// [`apply`] with the change limit of the design targets set to `target_limit` instead of
/// the band's ℓ (requirement relaxations keep the band's limit). An advisor whose every
/// step has been solved and measured before it is proposed may declare a wider limit
/// (`s2c_agent::DesignAdvisor::change_limit`); every other rule still applies. A declared
/// limit is symmetric on a log scale: a knob moves within `[old (1 − ℓ), old / (1 − ℓ)]`
/// (ℓ = 0.8: 0.2× to 5×), where the band's limit is `[old (1 − ℓ), old (1 + ℓ)]`; γ_min
/// keeps its additive step `ℓ γ_target`.
///
/// # Errors
/// [`crate::AdaptError::InvalidIteration`] for `iteration = 0`,
/// [`crate::AdaptError::InvalidValue`] for a limit outside (0, 0.95] (a larger one could
/// step a knob to zero or below).
pub fn apply_within(
    targets: &DesignTargets,
    proposal: &Proposal,
    requirements: &Requirements,
    iteration: u32,
    target_limit: Option<f64>,
) -> Result<Applied> {
    let limit = Band::of(iteration)?.max_change();
    if let Some(l) = target_limit {
        if !(l > 0.0 && l <= 0.95) {
            return Err(crate::AdaptError::InvalidValue {
                field: "change_limit".into(),
                value: l,
                reason: "must be in (0, 0.95]".into(),
            });
        }
    }
    let target_limit = Limit {
        l: target_limit.unwrap_or(limit),
        declared: target_limit.is_some(),
    };
    let mut out = Applied {
        targets: targets.clone(),
        relaxations: Vec::new(),
        clamped: Vec::new(),
        rejected: Vec::new(),
    };
    for field in TargetField::ALL {
        let mut first = true;
        for u in proposal.target_updates.iter().filter(|u| u.field == field) {
            if !first {
                out.rejected.push(Rejected {
                    update: ProposedUpdate::Target(u.clone()),
                    rule: Rule::Duplicate,
                    detail: format!(
                        "{field} is already updated by an earlier item of this proposal"
                    ),
                });
                continue;
            }
            first = false;
            apply_target(&mut out, u, target_limit, iteration);
        }
    }
    let mut seen: Vec<RequirementKind> = Vec::new();
    for r in &proposal.requirement_relaxations {
        if seen.contains(&r.requirement) {
            out.rejected.push(Rejected {
                update: ProposedUpdate::Relaxation(r.clone()),
                rule: Rule::Duplicate,
                detail: format!(
                    "{} is already relaxed by an earlier item of this proposal",
                    r.requirement
                ),
            });
            continue;
        }
        seen.push(r.requirement);
        apply_relaxation(&mut out, r, requirements, limit, iteration);
    }
    Ok(out)
}

/// [`apply`], then the gamma-floor rule ([`DesignTargets::raise_gamma_floor`]) on the
/// result, the order of the paper's Algorithm "S2C Iterative Design Pipeline" (the agent
/// updates S, then `UpdateGammaFloor`). This is the call the orchestrator makes.
///
/// # Errors
/// Those of [`apply`] and [`crate::gamma_floor`].
pub fn apply_with_floor(
    targets: &DesignTargets,
    proposal: &Proposal,
    requirements: &Requirements,
    violations: &[Violation],
    gamma_last: Option<f64>,
    iteration: u32,
) -> Result<Applied> {
    apply_with_floor_within(
        targets,
        proposal,
        requirements,
        violations,
        gamma_last,
        iteration,
        None,
    )
}

/// [`apply_with_floor`] with the targets' change limit of [`apply_within`].
///
/// # Errors
/// Those of [`apply_within`] and [`crate::gamma_floor`].
pub fn apply_with_floor_within(
    targets: &DesignTargets,
    proposal: &Proposal,
    requirements: &Requirements,
    violations: &[Violation],
    gamma_last: Option<f64>,
    iteration: u32,
    target_limit: Option<f64>,
) -> Result<Applied> {
    let mut a = apply_within(targets, proposal, requirements, iteration, target_limit)?;
    a.targets = a
        .targets
        .raise_gamma_floor(violations, gamma_last, iteration)?;
    Ok(a)
}

fn reject_target(out: &mut Applied, u: &TargetUpdate, rule: Rule, detail: String) {
    out.rejected.push(Rejected {
        update: ProposedUpdate::Target(u.clone()),
        rule,
        detail,
    });
}

fn apply_target(out: &mut Applied, u: &TargetUpdate, limit: Limit, iteration: u32) {
    let field = u.field;
    let v = u.value;
    if !v.is_finite() {
        return reject_target(
            out,
            u,
            Rule::NotFinite,
            format!("{field} = {v} is not finite"),
        );
    }
    if v <= 0.0 {
        return reject_target(
            out,
            u,
            Rule::NonPositive,
            format!("{field} = {v} must be positive"),
        );
    }
    let t = &out.targets;
    let (new, bound_by) = match field {
        TargetField::GammaMin => {
            let Some(gt) = t.gamma_target() else {
                return reject_target(
                    out,
                    u,
                    Rule::Inactive,
                    "gamma_min needs a gamma_target (its cap is 0.9 gamma_target)".into(),
                );
            };
            let cur = t.gamma_min();
            if v < cur {
                return reject_target(
                    out,
                    u,
                    Rule::GammaFloor,
                    format!("gamma_min = {v} is below the guarded floor {cur}; only the cap may lower it"),
                );
            }
            let step_max = cur + limit.l * gt;
            let cap = GAMMA_CAP_FRACTION * gt;
            let mut new = v;
            let mut rule = None;
            if new > step_max * (1.0 + CHANGE_TOLERANCE) {
                new = step_max;
                rule = Some(Rule::ChangeLimit);
            }
            if new > cap {
                new = cap;
                rule = Some(Rule::GammaCap);
            }
            (new, rule)
        }
        TargetField::ConditionBound => {
            if v < CONDITION_MIN {
                return reject_target(
                    out,
                    u,
                    Rule::NonPositive,
                    format!(
                        "{field} = {v} must be at least {CONDITION_MIN} (cond(X) ≥ 1, and κ = 1 leaves X no room)"
                    ),
                );
            }
            // κ acts on a log scale (the overshoot bound is √κ − 1), so it moves by at
            // most a factor CONDITION_STEP per iteration; the first bound may be any κ ≥ 1.
            match t.condition_bound() {
                None => (v, None),
                Some(old) if v > old * CONDITION_STEP => {
                    (old * CONDITION_STEP, Some(Rule::ChangeLimit))
                }
                Some(old) if v < old / CONDITION_STEP => {
                    (old / CONDITION_STEP, Some(Rule::ChangeLimit))
                }
                Some(_) => (v, None),
            }
        }
        _ => {
            let Some(old) = t.get(field).filter(|o| *o > 0.0) else {
                let why = match field {
                    TargetField::GammaTarget => {
                        "there is no h_infinity_norm requirement, so γ is minimised freely"
                    }
                    _ => "alpha is 0: there is no settling-time or decay-rate requirement",
                };
                return reject_target(
                    out,
                    u,
                    Rule::Inactive,
                    format!("{field} is inactive: {why}"),
                );
            };
            if limit.admits(old, v) {
                (v, None)
            } else if v > old {
                (limit.upper(old), Some(Rule::ChangeLimit))
            } else {
                (limit.lower(old), Some(Rule::ChangeLimit))
            }
        }
    };
    let old = out.targets.get(field).unwrap_or(0.0);
    if let Some(rule) = bound_by {
        if new <= old && field == TargetField::GammaMin {
            // Already at the cap: the proposal cannot move anything.
            return reject_target(
                out,
                u,
                rule,
                format!("gamma_min is already at its cap {old}"),
            );
        }
        out.clamped.push(Clamped {
            update: ProposedUpdate::Target(u.clone()),
            applied: new,
            rule,
        });
    }
    if new.to_bits() != old.to_bits() {
        let mut reason = format!("proposal: {}", u.reason);
        if let Some(rule) = bound_by {
            reason.push_str(&format!(" (proposed {v}, clamped by {rule})"));
        }
        out.targets.set(field, new, reason, iteration);
        if field == TargetField::GammaTarget {
            out.targets.enforce_gamma_cap(iteration);
        }
    }
}

fn reject_relax(out: &mut Applied, r: &RelaxationRequest, rule: Rule, detail: String) {
    out.rejected.push(Rejected {
        update: ProposedUpdate::Relaxation(r.clone()),
        rule,
        detail,
    });
}

fn apply_relaxation(
    out: &mut Applied,
    r: &RelaxationRequest,
    requirements: &Requirements,
    limit: f64,
    iteration: u32,
) {
    let kind = r.requirement;
    let v = r.target;
    let Some(req) = requirements.get(kind) else {
        return reject_relax(
            out,
            r,
            Rule::UnknownRequirement,
            format!("the user gave no {kind} requirement"),
        );
    };
    if !v.is_finite() {
        return reject_relax(
            out,
            r,
            Rule::NotFinite,
            format!("{kind} target {v} is not finite"),
        );
    }
    if v <= 0.0 {
        return reject_relax(
            out,
            r,
            Rule::NonPositive,
            format!("{kind} target {v} must be positive"),
        );
    }
    let priority = req.priority();
    if priority == Priority::Critical {
        return reject_relax(
            out,
            r,
            Rule::CriticalPriority,
            format!("{kind} has critical priority and is never relaxed"),
        );
    }
    let original = req.target();
    let cur = out
        .targets
        .relaxed_target(kind, requirements)
        .unwrap_or(original);
    let lower = kind.is_lower_bound();
    let relaxes = if lower { v < cur } else { v > cur };
    if !relaxes {
        return reject_relax(
            out,
            r,
            Rule::NotARelaxation,
            format!("{kind} target {v} is not less demanding than the current {cur}"),
        );
    }
    let allowance = priority.max_relaxation();
    let (total_bound, step_bound) = if lower {
        (original * (1.0 - allowance), cur * (1.0 - limit))
    } else {
        (original * (1.0 + allowance), cur * (1.0 + limit))
    };
    // The binding limit is the nearer of the two bounds to `cur`.
    let mut new = v;
    let mut rule = None;
    let beyond = |x: f64, b: f64| if lower { x < b } else { x > b };
    if !within(cur, new, limit) && beyond(new, step_bound) {
        new = step_bound;
        rule = Some(Rule::ChangeLimit);
    }
    if beyond(new, total_bound) {
        new = total_bound;
        rule = Some(Rule::RelaxationLimit);
    }
    let still_relaxes = if lower { new < cur } else { new > cur };
    if !still_relaxes {
        return reject_relax(
            out,
            r,
            Rule::RelaxationLimit,
            format!(
                "{kind} ({} priority) is already relaxed to {cur}, the most its priority allows ({} % of {original})",
                priority.as_str(),
                allowance * 100.0
            ),
        );
    }
    if let Err(e) = req.with_target(new) {
        return reject_relax(out, r, Rule::InvalidRequirement, e.to_string());
    }
    if let Some(rule) = rule {
        out.clamped.push(Clamped {
            update: ProposedUpdate::Relaxation(r.clone()),
            applied: new,
            rule,
        });
    }
    let mut reason = format!("proposal: {}", r.reason);
    if let Some(rule) = rule {
        reason.push_str(&format!(" (proposed {v}, clamped by {rule})"));
    }
    let rec = Relaxation {
        requirement: kind,
        priority,
        original,
        old: cur,
        new,
        reason,
        iteration,
    };
    out.targets.push_relaxation(rec.clone());
    out.relaxations.push(rec);
}
