//! Design targets: the knobs the adaptation loop may move.
//!
//! The synthesis LMI of docs/method.md §2 is solved with
//!
//! ```text
//!   minimise γ  s.t.  Ψ(X, Y, γ) ≺ 0,  X ⪰ x_min_eig I,
//!                     He(A X + B Y) + 2 α X ≺ 0          (only when α > 0),
//!                     X ⪯ κ · x_min_eig I                (only when κ is set)
//!                     γ_min ≤ γ ≤ γ_target               (each bound only when set)
//! ```
//!
//! Initial values derived from the [`Requirements`]:
//! - `gamma_target` = the H∞ requirement's target. **Without an H∞ requirement it is
//!   `None`**: no upper bound, synthesis minimises γ freely, and the gamma floor stays at
//!   0, because its cap 0.9 γ_target is undefined (an uncapped floor would grow
//!   geometrically with γ_last).
//! - `gamma_min` = 0 (no floor) until a transient violation raises it
//!   ([`crate::floor`]).
//! - `alpha` = max(3.9 / T_s, decay_rate target), each term present only when its
//!   requirement is; 0 (no decay region) when neither is. 3.9 ≈ ln 50 makes e^(−α T_s) ≈
//!   0.02, the 2 % settling criterion of a first-order mode (paper §"SolvAgent").
//! - `x_min_eig` = 0.1, the paper's p_min.
//! - `condition_bound` κ = `None` until an overshoot violation sets it. It bounds cond(X),
//!   and with it the transient peak: V = xᵀX⁻¹x never increases, so
//!   ‖x(t)‖ ≤ √κ · ‖x(0)‖, a state-norm overshoot of at most √κ − 1 (the shape constraint
//!   the paper's state-feedback LMI lacks).
//!
//! Invariants, kept by every constructor and by [`crate::guard::apply`]: every value is
//! finite; `gamma_target > 0` when set; `0 ≤ gamma_min ≤ 0.9 gamma_target`, and
//! `gamma_min = 0` when there is no `gamma_target`; `alpha ≥ 0`; `x_min_eig > 0`; `condition_bound ≥ 1` when set.
//!
//! Deserialising [`DesignTargets`] checks these invariants too (an error names the field);
//! the recorded history is taken as it is.
//!
//! Every change is recorded as a [`TargetChange`] with its reason and iteration, and every
//! accepted requirement relaxation as a [`Relaxation`], so that the report can show the
//! history. The fields are private and [`TargetField`] is `#[non_exhaustive]`, so later
//! knobs (pole regions, a transient bound on cond(X)) can be added without breaking
//! callers.
//!
//! # References
//! - docs/method.md §2 (synthesis LMI, α = 3.9/T_s), §5 (two layers, gamma floor).
//! - S2C paper (`s2c-paper.tex`), §"SolvAgent" and Appendix "Decay-Rate Constraint".

use serde::{Deserialize, Serialize};

use crate::error::{AdaptError, Result};
use crate::requirements::{Priority, RequirementKind, Requirements};

/// Default lower bound on the eigenvalues of X (the paper's p_min).
pub const X_MIN_EIG_DEFAULT: f64 = 0.1;
/// α = SETTLING_ALPHA_FACTOR / T_s for a settling-time target T_s (paper, docs/method.md §2).
pub const SETTLING_ALPHA_FACTOR: f64 = 3.9;
/// The gamma floor never exceeds this fraction of γ_target (docs/method.md §5).
pub const GAMMA_CAP_FRACTION: f64 = 0.9;

/// A knob of [`DesignTargets`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum TargetField {
    /// Upper bound γ_target on γ.
    GammaTarget,
    /// Lower bound γ_min on γ, the gamma floor.
    GammaMin,
    /// Decay rate α of the LMI region.
    Alpha,
    /// Lower bound on the eigenvalues of X.
    XMinEig,
    /// Bound κ on cond(X): X ⪯ κ · x_min_eig I.
    ConditionBound,
}

impl TargetField {
    /// All fields, in the order [`crate::guard::apply`] processes them (γ_target first,
    /// so that the floor's cap follows it).
    pub const ALL: [TargetField; 5] = [
        TargetField::GammaTarget,
        TargetField::GammaMin,
        TargetField::Alpha,
        TargetField::XMinEig,
        TargetField::ConditionBound,
    ];

    /// The snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            TargetField::GammaTarget => "gamma_target",
            TargetField::GammaMin => "gamma_min",
            TargetField::Alpha => "alpha",
            TargetField::XMinEig => "x_min_eig",
            TargetField::ConditionBound => "condition_bound",
        }
    }
}

impl std::fmt::Display for TargetField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One recorded change of a design target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetChange {
    /// The knob.
    pub field: TargetField,
    /// Value before (`None`: unset, only for `gamma_target`).
    #[serde(with = "s2c_json::float_opt")]
    pub old: Option<f64>,
    /// Value after.
    #[serde(with = "s2c_json::float_opt")]
    pub new: Option<f64>,
    /// Why, in words (which rule or proposal, with the numbers).
    pub reason: String,
    /// Adaptation iteration (0 for the initial values).
    pub iteration: u32,
}

/// One accepted relaxation of a user requirement, for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Relaxation {
    /// The requirement relaxed.
    pub requirement: RequirementKind,
    /// Its priority (never critical).
    pub priority: Priority,
    /// The user's original target.
    #[serde(with = "s2c_json::float")]
    pub original: f64,
    /// The target before this relaxation.
    #[serde(with = "s2c_json::float")]
    pub old: f64,
    /// The target after it.
    #[serde(with = "s2c_json::float")]
    pub new: f64,
    /// Why.
    pub reason: String,
    /// Adaptation iteration.
    pub iteration: u32,
}

/// Iteration band of the AdaptAgent strategy (paper, Appendix "AdaptAgent"; docs/method.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Band {
    /// Iterations 1–3: steps of 5–10 %.
    Small,
    /// Iterations 4–7: steps of 10–20 %.
    Medium,
    /// Iterations 8 and later: steps of 20–40 %.
    Large,
}

impl Band {
    /// The band of adaptation iteration `i` (counted from 1).
    ///
    /// # Errors
    /// [`AdaptError::InvalidIteration`] for `i = 0`.
    pub fn of(iteration: u32) -> Result<Band> {
        match iteration {
            0 => Err(AdaptError::InvalidIteration { iteration }),
            1..=3 => Ok(Band::Small),
            4..=7 => Ok(Band::Medium),
            _ => Ok(Band::Large),
        }
    }

    /// The band's relative step range `(lo, hi)`.
    pub fn step_range(self) -> (f64, f64) {
        match self {
            Band::Small => (0.05, 0.10),
            Band::Medium => (0.10, 0.20),
            Band::Large => (0.20, 0.40),
        }
    }

    /// The largest relative change of one knob in one iteration the guardrails allow:
    /// the top of the band's range.
    pub fn max_change(self) -> f64 {
        self.step_range().1
    }
}

/// The knobs of the synthesis problem, with their change history.
///
/// Deserialising checks the invariants of the module docs (see [`DesignTargets::new`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawDesignTargets")]
pub struct DesignTargets {
    #[serde(with = "s2c_json::float_opt")]
    gamma_target: Option<f64>,
    #[serde(with = "s2c_json::float")]
    gamma_min: f64,
    #[serde(with = "s2c_json::float")]
    alpha: f64,
    #[serde(with = "s2c_json::float")]
    x_min_eig: f64,
    #[serde(with = "s2c_json::float_opt")]
    condition_bound: Option<f64>,
    history: Vec<TargetChange>,
    relaxations: Vec<Relaxation>,
}

/// The serde shape of [`DesignTargets`] before the invariants are checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesignTargets {
    #[serde(default, with = "s2c_json::float_opt")]
    gamma_target: Option<f64>,
    #[serde(with = "s2c_json::float")]
    gamma_min: f64,
    #[serde(with = "s2c_json::float")]
    alpha: f64,
    #[serde(with = "s2c_json::float")]
    x_min_eig: f64,
    #[serde(default, with = "s2c_json::float_opt")]
    condition_bound: Option<f64>,
    #[serde(default)]
    history: Vec<TargetChange>,
    #[serde(default)]
    relaxations: Vec<Relaxation>,
}

impl TryFrom<RawDesignTargets> for DesignTargets {
    type Error = AdaptError;
    fn try_from(r: RawDesignTargets) -> Result<Self> {
        check_values(
            r.gamma_target,
            r.gamma_min,
            r.alpha,
            r.x_min_eig,
            r.condition_bound,
        )?;
        Ok(Self {
            gamma_target: r.gamma_target,
            gamma_min: r.gamma_min,
            alpha: r.alpha,
            x_min_eig: r.x_min_eig,
            condition_bound: r.condition_bound,
            history: r.history,
            relaxations: r.relaxations,
        })
    }
}

fn invalid(field: &str, value: f64, reason: &str) -> AdaptError {
    AdaptError::InvalidValue {
        field: field.to_string(),
        value,
        reason: reason.to_string(),
    }
}

/// The invariants of the module docs, naming the first field that breaks one.
fn check_values(
    gamma_target: Option<f64>,
    gamma_min: f64,
    alpha: f64,
    x_min_eig: f64,
    condition_bound: Option<f64>,
) -> Result<()> {
    if let Some(g) = gamma_target {
        if !(g.is_finite() && g > 0.0) {
            return Err(invalid(
                "gamma_target",
                g,
                "must be positive and finite (None lets synthesis minimise γ freely)",
            ));
        }
    }
    if !(gamma_min.is_finite() && gamma_min >= 0.0) {
        return Err(invalid(
            "gamma_min",
            gamma_min,
            "must be non-negative and finite",
        ));
    }
    match gamma_target {
        Some(g) if gamma_min > GAMMA_CAP_FRACTION * g => {
            return Err(invalid(
                "gamma_min",
                gamma_min,
                "must not exceed 0.9 gamma_target (docs/method.md §5)",
            ))
        }
        None if gamma_min > 0.0 => {
            return Err(invalid(
                "gamma_min",
                gamma_min,
                "must be 0 without a gamma_target: the floor's cap 0.9 gamma_target is undefined",
            ))
        }
        _ => {}
    }
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(invalid(
            "alpha",
            alpha,
            "must be non-negative and finite (0 = no decay region)",
        ));
    }
    if !(x_min_eig.is_finite() && x_min_eig > 0.0) {
        return Err(invalid(
            "x_min_eig",
            x_min_eig,
            "must be positive and finite",
        ));
    }
    if let Some(k) = condition_bound {
        if !(k.is_finite() && k >= 1.0) {
            return Err(invalid(
                "condition_bound",
                k,
                "must be finite and at least 1 (cond(X) ≥ 1)",
            ));
        }
    }
    Ok(())
}

impl DesignTargets {
    /// Builds targets from explicit values (history: one "set by caller" entry each).
    ///
    /// # Errors
    /// [`AdaptError::InvalidValue`] naming the field when an invariant of the module docs
    /// fails.
    pub fn new(
        gamma_target: Option<f64>,
        gamma_min: f64,
        alpha: f64,
        x_min_eig: f64,
    ) -> Result<Self> {
        check_values(gamma_target, gamma_min, alpha, x_min_eig, None)?;
        let mut t = Self {
            gamma_target,
            gamma_min,
            alpha,
            x_min_eig,
            condition_bound: None,
            history: Vec::new(),
            relaxations: Vec::new(),
        };
        for f in TargetField::ALL {
            t.history.push(TargetChange {
                field: f,
                old: None,
                new: t.get(f),
                reason: "initial value set by caller".into(),
                iteration: 0,
            });
        }
        Ok(t)
    }

    /// The initial targets for a set of requirements (see the module docs).
    ///
    /// ```
    /// use s2c_adapt::{DesignTargets, Requirements};
    /// let r = Requirements::from_json(r#"{"settling_time": {"target": 16.0},
    ///                                     "decay_rate": {"target": 0.25}}"#)?;
    /// let t = DesignTargets::from_requirements(&r);
    /// assert_eq!(t.gamma_target(), None); // no H∞ requirement: minimise γ freely
    /// assert!((t.alpha() - 0.25).abs() < 1e-15); // max(3.9/16 = 0.24375, 0.25)
    /// # Ok::<(), s2c_adapt::AdaptError>(())
    /// ```
    pub fn from_requirements(requirements: &Requirements) -> Self {
        let gamma_target = requirements.h_infinity_norm().map(|r| r.target());
        let from_ts = requirements
            .settling_time()
            .map(|r| SETTLING_ALPHA_FACTOR / r.target());
        let from_decay = requirements.decay_rate().map(|r| r.target());
        let alpha = match (from_ts, from_decay) {
            (Some(a), Some(b)) => a.max(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => 0.0,
        };
        let alpha_reason = match (from_ts, from_decay) {
            (Some(a), Some(b)) => format!(
                "initial: max(3.9 / T_s = {a}, decay_rate target {b}) from the settling-time and decay-rate requirements"
            ),
            (Some(a), None) => format!("initial: 3.9 / T_s = {a} from the settling-time requirement"),
            (None, Some(b)) => format!("initial: decay_rate target {b}"),
            (None, None) => "initial: 0 (no settling-time or decay-rate requirement, no decay region)".into(),
        };
        let gamma_reason = match gamma_target {
            Some(g) => format!("initial: the h_infinity_norm target {g}"),
            None => "initial: none (no h_infinity_norm requirement; synthesis minimises γ freely)"
                .into(),
        };
        let history = vec![
            TargetChange {
                field: TargetField::GammaTarget,
                old: None,
                new: gamma_target,
                reason: gamma_reason,
                iteration: 0,
            },
            TargetChange {
                field: TargetField::GammaMin,
                old: None,
                new: Some(0.0),
                reason: "initial: 0 (no floor until a transient violation)".into(),
                iteration: 0,
            },
            TargetChange {
                field: TargetField::Alpha,
                old: None,
                new: Some(alpha),
                reason: alpha_reason,
                iteration: 0,
            },
            TargetChange {
                field: TargetField::XMinEig,
                old: None,
                new: Some(X_MIN_EIG_DEFAULT),
                reason: "initial: 0.1 (the paper's p_min)".into(),
                iteration: 0,
            },
        ];
        Self {
            gamma_target,
            gamma_min: 0.0,
            alpha,
            x_min_eig: X_MIN_EIG_DEFAULT,
            condition_bound: None,
            history,
            relaxations: Vec::new(),
        }
    }

    /// Upper bound on γ; `None` means no bound.
    pub fn gamma_target(&self) -> Option<f64> {
        self.gamma_target
    }

    /// The gamma floor γ_min (0 = none).
    pub fn gamma_min(&self) -> f64 {
        self.gamma_min
    }

    /// The floor's cap 0.9 γ_target, if there is a γ_target.
    pub fn gamma_cap(&self) -> Option<f64> {
        self.gamma_target.map(|g| GAMMA_CAP_FRACTION * g)
    }

    /// Decay rate of the LMI region (0 = no region).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Lower bound on the eigenvalues of X.
    pub fn x_min_eig(&self) -> f64 {
        self.x_min_eig
    }

    /// Bound κ on cond(X) (`None`: no bound).
    pub fn condition_bound(&self) -> Option<f64> {
        self.condition_bound
    }

    /// The value of one knob (`None` for an unset γ_target or condition bound).
    pub fn get(&self, field: TargetField) -> Option<f64> {
        match field {
            TargetField::GammaTarget => self.gamma_target,
            TargetField::GammaMin => Some(self.gamma_min),
            TargetField::Alpha => Some(self.alpha),
            TargetField::XMinEig => Some(self.x_min_eig),
            TargetField::ConditionBound => self.condition_bound,
        }
    }

    /// Every change so far, oldest first.
    pub fn history(&self) -> &[TargetChange] {
        &self.history
    }

    /// Every accepted requirement relaxation so far, oldest first.
    pub fn relaxations(&self) -> &[Relaxation] {
        &self.relaxations
    }

    /// The current (possibly relaxed) target of a requirement: the last relaxation's
    /// `new`, else the user's target; `None` when the user gave no such requirement.
    pub fn relaxed_target(
        &self,
        kind: RequirementKind,
        requirements: &Requirements,
    ) -> Option<f64> {
        let original = requirements.get(kind)?.target();
        Some(
            self.relaxations
                .iter()
                .rev()
                .find(|r| r.requirement == kind)
                .map_or(original, |r| r.new),
        )
    }

    /// Sets a knob and records the change. Callers keep the invariants.
    pub(crate) fn set(&mut self, field: TargetField, new: f64, reason: String, iteration: u32) {
        let old = self.get(field);
        match field {
            TargetField::GammaTarget => self.gamma_target = Some(new),
            TargetField::GammaMin => self.gamma_min = new,
            TargetField::Alpha => self.alpha = new,
            TargetField::XMinEig => self.x_min_eig = new,
            TargetField::ConditionBound => self.condition_bound = Some(new),
        }
        self.history.push(TargetChange {
            field,
            old,
            new: Some(new),
            reason,
            iteration,
        });
    }

    pub(crate) fn push_relaxation(&mut self, r: Relaxation) {
        self.relaxations.push(r);
    }

    /// Lowers γ_min to the cap 0.9 γ_target when γ_target has dropped below γ_min / 0.9
    /// (docs/method.md §5), recording the change.
    pub(crate) fn enforce_gamma_cap(&mut self, iteration: u32) {
        match self.gamma_cap() {
            Some(cap) if self.gamma_min > cap => {
                let reason = format!(
                    "gamma floor lowered to its cap 0.9 × gamma_target = {cap} because gamma_target dropped"
                );
                self.set(TargetField::GammaMin, cap, reason, iteration);
            }
            _ => {}
        }
    }
}
