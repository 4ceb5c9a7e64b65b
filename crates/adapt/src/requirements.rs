//! Requirements: what the user asked for, fixed for the whole run.
//!
//! A requirement is a bound on one closed-loop metric `m` with a target `t`, a slack
//! `s ≥ 0` and a priority:
//!
//! ```text
//!   upper bound (h_infinity_norm, settling_time, overshoot):  m ≤ t + s
//!   lower bound (decay_rate):                                  m ≥ t − s
//! ```
//!
//! The JSON shape is the one the paper's SpecInt agent produces (Appendix "NN1
//! Showcase"), so that a language model's answer deserialises directly:
//!
//! ```json
//! { "settling_time":   {"target": 16.0, "priority": "medium", "slack": 2.0},
//!   "overshoot":       {"target": 0.1,  "priority": "high",   "slack": 0.05},
//!   "h_infinity_norm": {"target": 20.0, "priority": "high",   "slack": 2.0},
//!   "decay_rate":      {"target": 0.25, "priority": "medium"} }
//! ```
//!
//! Serialising writes this shape with every default filled in; deserialising (serde, or
//! [`Requirements::from_json`]) runs the validation below, so invalid JSON is an error
//! naming the field, never an invalid value. A single [`Requirement`] serialises on its
//! own as `{"kind": "settling_time", "target": .., "priority": .., "slack": ..}`, read
//! through [`Requirement::new`].
//!
//! Every requirement is optional, but at least one must be present. Inside one, only
//! `target` is required; a missing (or `null`) `priority` or `slack` takes the defaults of
//! docs/method.md §7:
//!
//! | requirement       | unit               | default priority | default slack      |
//! |-------------------|--------------------|------------------|--------------------|
//! | `h_infinity_norm` | (norm)             | high             | 10 % of the target |
//! | `settling_time`   | s, 2 % criterion   | medium           | 0                  |
//! | `overshoot`       | fraction (0.1=10 %)| high             | 0.05               |
//! | `decay_rate`      | 1/s                | medium           | 0                  |
//!
//! Validation (each error names the field): targets are positive and finite; slacks are
//! finite and non-negative; an overshoot target or slack of 1 or more is refused with a
//! hint, since "10" for 10 % would mean 1000 %; a decay-rate slack must be smaller than its
//! target, or the bound would be vacuous. Unknown keys and values of the wrong JSON type
//! are errors naming the field. Priorities are the lowercase strings `"critical"`,
//! `"high"`, `"medium"`, `"low"`.
//!
//! # Example
//! ```
//! use s2c_adapt::{Priority, RequirementKind, Requirements};
//! let r = Requirements::from_json(r#"{"settling_time": {"target": 16.0, "slack": 2.0}}"#)?;
//! let ts = r.get(RequirementKind::SettlingTime).unwrap();
//! assert_eq!(ts.priority(), Priority::Medium); // docs/method.md §7 default
//! assert!(Requirements::from_json(r#"{"overshoot": {"target": 10}}"#).is_err());
//! # Ok::<(), s2c_adapt::AdaptError>(())
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "Agent Prompts" (SpecIntAgent output format)
//!   and Appendix "NN1 Showcase" (SpecIntAgent output).
//! - docs/method.md §4 (severity, slack as tolerance), §5 (two layers: requirements are
//!   fixed) and §7 (SpecInt defaults).

use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};
use serde_json::Value;

use crate::error::{AdaptError, Result};
use crate::targets::Relaxation;

/// How much a requirement matters to the user.
///
/// Ordered `Low < Medium < High < Critical`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Priority {
    /// Nice to have.
    Low,
    /// Wanted.
    Medium,
    /// Important.
    High,
    /// Must hold; never relaxed.
    Critical,
}

impl Priority {
    /// The largest total relaxation of a requirement of this priority, relative to the
    /// user's original target: low 50 %, medium 25 %, high 10 %, critical 0 (never).
    ///
    /// This is s2c's policy for "relax only where its priority allows it" (docs/method.md §5);
    /// the paper sets no limit.
    pub fn max_relaxation(self) -> f64 {
        match self {
            Priority::Low => 0.50,
            Priority::Medium => 0.25,
            Priority::High => 0.10,
            Priority::Critical => 0.0,
        }
    }

    /// The lowercase name used in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            Priority::Low => "low",
            Priority::Medium => "medium",
            Priority::High => "high",
            Priority::Critical => "critical",
        }
    }

    fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "low" => Ok(Priority::Low),
            "medium" => Ok(Priority::Medium),
            "high" => Ok(Priority::High),
            "critical" => Ok(Priority::Critical),
            _ => Err(AdaptError::UnknownPriority {
                field: field.to_string(),
                found: s.to_string(),
            }),
        }
    }
}

/// Which metric a requirement bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RequirementKind {
    /// Disturbance rejection ‖H_cl‖∞ (upper bound); see [`mod@crate::check`].
    HInfinityNorm,
    /// Worst Monte Carlo settling time in seconds, 2 % criterion (upper bound).
    SettlingTime,
    /// Worst Monte Carlo overshoot as a fraction (upper bound).
    Overshoot,
    /// Decay rate −max Re λ(A_cl) in 1/s (lower bound).
    DecayRate,
}

impl RequirementKind {
    /// All four kinds, in the canonical order used for output.
    pub const ALL: [RequirementKind; 4] = [
        RequirementKind::HInfinityNorm,
        RequirementKind::SettlingTime,
        RequirementKind::Overshoot,
        RequirementKind::DecayRate,
    ];

    /// The JSON key (snake_case).
    pub fn name(self) -> &'static str {
        match self {
            RequirementKind::HInfinityNorm => "h_infinity_norm",
            RequirementKind::SettlingTime => "settling_time",
            RequirementKind::Overshoot => "overshoot",
            RequirementKind::DecayRate => "decay_rate",
        }
    }

    /// True for the decay rate, the only lower bound.
    pub fn is_lower_bound(self) -> bool {
        matches!(self, RequirementKind::DecayRate)
    }

    /// True for the transient metrics (settling time, overshoot), the ones that raise the
    /// gamma floor (docs/method.md §5).
    pub fn is_transient(self) -> bool {
        matches!(
            self,
            RequirementKind::SettlingTime | RequirementKind::Overshoot
        )
    }

    /// Default priority where the text gives none (docs/method.md §7).
    pub fn default_priority(self) -> Priority {
        match self {
            RequirementKind::HInfinityNorm | RequirementKind::Overshoot => Priority::High,
            RequirementKind::SettlingTime | RequirementKind::DecayRate => Priority::Medium,
        }
    }

    /// Default slack where the text gives none (docs/method.md §7): H∞ 10 % of the target,
    /// settling time 0, overshoot 0.05, decay rate 0.
    pub fn default_slack(self, target: f64) -> f64 {
        match self {
            RequirementKind::HInfinityNorm => 0.1 * target,
            RequirementKind::SettlingTime | RequirementKind::DecayRate => 0.0,
            RequirementKind::Overshoot => 0.05,
        }
    }

    fn from_name(s: &str) -> Option<Self> {
        RequirementKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

impl std::fmt::Display for RequirementKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One validated requirement: `{ target, priority, slack }` on one metric.
///
/// On its own it serialises with its `kind`; deserialising goes through
/// [`Requirement::new`] (a missing or `null` priority or slack takes the default), so an
/// invalid value is an error naming the field. Inside [`Requirements`] the kind is the key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawRequirement")]
pub struct Requirement {
    kind: RequirementKind,
    #[serde(with = "s2c_json::float")]
    target: f64,
    priority: Priority,
    #[serde(with = "s2c_json::float")]
    slack: f64,
}

/// The serde shape of a [`Requirement`] before validation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRequirement {
    kind: RequirementKind,
    #[serde(with = "s2c_json::float")]
    target: f64,
    #[serde(default)]
    priority: Option<Priority>,
    #[serde(default, with = "s2c_json::float_opt")]
    slack: Option<f64>,
}

impl TryFrom<RawRequirement> for Requirement {
    type Error = AdaptError;
    fn try_from(r: RawRequirement) -> Result<Self> {
        Requirement::new(r.kind, r.target, r.priority, r.slack)
    }
}

/// A requirement inside [`Requirements`]: the kind is the key, so it is left out.
#[derive(Serialize)]
struct Spec {
    #[serde(with = "s2c_json::float")]
    target: f64,
    priority: Priority,
    #[serde(with = "s2c_json::float")]
    slack: f64,
}

impl Requirement {
    /// Builds a requirement; `None` priority or slack take the docs/method.md §7 defaults.
    ///
    /// # Errors
    /// [`AdaptError::InvalidValue`] naming `<kind>.target` or `<kind>.slack` when the
    /// target is not positive and finite, the slack is negative or not finite, an
    /// overshoot target or slack is ≥ 1 (it is a fraction), or a decay-rate slack is not
    /// below its target.
    pub fn new(
        kind: RequirementKind,
        target: f64,
        priority: Option<Priority>,
        slack: Option<f64>,
    ) -> Result<Self> {
        let name = kind.name();
        let bad = |what: &str, value: f64, reason: String| AdaptError::InvalidValue {
            field: format!("{name}.{what}"),
            value,
            reason,
        };
        if !(target.is_finite() && target > 0.0) {
            return Err(bad(
                "target",
                target,
                "a target must be positive and finite".into(),
            ));
        }
        if kind == RequirementKind::Overshoot && target >= 1.0 {
            return Err(bad(
                "target",
                target,
                format!(
                    "overshoot is a fraction: {target} means {} %; write 0.10 for 10 %",
                    target * 100.0
                ),
            ));
        }
        let slack = slack.unwrap_or_else(|| kind.default_slack(target));
        if !(slack.is_finite() && slack >= 0.0) {
            return Err(bad(
                "slack",
                slack,
                "a slack must be non-negative and finite".into(),
            ));
        }
        if kind == RequirementKind::Overshoot && slack >= 1.0 {
            return Err(bad(
                "slack",
                slack,
                format!(
                    "overshoot slack is a fraction: {slack} means {} points; write 0.05 for 5 points",
                    slack * 100.0
                ),
            ));
        }
        if kind == RequirementKind::DecayRate && slack >= target {
            return Err(bad(
                "slack",
                slack,
                format!("a decay-rate slack must be below its target {target}, or the bound target − slack ≤ 0 says nothing"),
            ));
        }
        Ok(Self {
            kind,
            target,
            priority: priority.unwrap_or_else(|| kind.default_priority()),
            slack,
        })
    }

    /// The metric bounded.
    pub fn kind(&self) -> RequirementKind {
        self.kind
    }

    /// The user's target value.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The priority.
    pub fn priority(&self) -> Priority {
        self.priority
    }

    /// The slack (tolerance), in the unit of the target.
    pub fn slack(&self) -> f64 {
        self.slack
    }

    /// The bound actually enforced: `target + slack` for an upper bound, `target − slack`
    /// for the decay rate.
    pub fn bound(&self) -> f64 {
        if self.kind.is_lower_bound() {
            self.target - self.slack
        } else {
            self.target + self.slack
        }
    }

    /// The relative excess `r` of docs/method.md §4; `r ≤ 0` means met:
    ///
    /// ```text
    ///   upper bound:  r = (measured − (target + slack)) / target
    ///   lower bound:  r = ((target − slack) − measured) / target
    /// ```
    ///
    /// A NaN measurement gives NaN, which [`crate::Severity::from_excess`] treats as
    /// critical.
    pub fn excess(&self, measured: f64) -> f64 {
        if self.kind.is_lower_bound() {
            (self.bound() - measured) / self.target
        } else {
            (measured - self.bound()) / self.target
        }
    }

    /// A copy with another target (used for relaxations), validated like [`Self::new`].
    pub(crate) fn with_target(&self, target: f64) -> Result<Self> {
        Requirement::new(self.kind, target, Some(self.priority), Some(self.slack))
    }
}

/// The user's requirements: up to one [`Requirement`] per [`RequirementKind`], at least
/// one in all.
///
/// Deserialises (through `serde_json::Value`) from the paper's SpecInt JSON with the
/// validation of [`Requirements::from_value`]; serialises to the same shape with every
/// default filled in, the requirements in the order of [`RequirementKind::ALL`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "serde_json::Value")]
pub struct Requirements {
    h_infinity_norm: Option<Requirement>,
    settling_time: Option<Requirement>,
    overshoot: Option<Requirement>,
    decay_rate: Option<Requirement>,
}

impl Serialize for Requirements {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.iter().count()))?;
        for r in self.iter() {
            let spec = Spec {
                target: r.target,
                priority: r.priority,
                slack: r.slack,
            };
            map.serialize_entry(r.kind.name(), &spec)?;
        }
        map.end()
    }
}

const TOP_KEYS: &str = "h_infinity_norm, settling_time, overshoot, decay_rate";
const SPEC_KEYS: &str = "target, priority, slack";

fn describe(v: &Value) -> String {
    let mut s = match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("boolean {b}"),
        Value::Number(n) => format!("number {n}"),
        Value::String(s) => format!("string {s:?}"),
        Value::Array(_) => "an array".to_string(),
        Value::Object(_) => "an object".to_string(),
    };
    if s.len() > 60 {
        s.truncate(57);
        s.push_str("...");
    }
    s
}

fn number(field: String, v: &Value) -> Result<f64> {
    // serde_json numbers are always finite; as_f64 covers integers too.
    v.as_f64().ok_or_else(|| AdaptError::WrongType {
        field,
        expected: "a number",
        found: describe(v),
    })
}

fn parse_requirement(kind: RequirementKind, v: &Value) -> Result<Requirement> {
    let name = kind.name();
    let obj = v.as_object().ok_or_else(|| AdaptError::WrongType {
        field: name.to_string(),
        expected: "an object {\"target\": <number>, \"priority\": <string>, \"slack\": <number>}",
        found: describe(v),
    })?;
    let mut target = None;
    let mut priority = None;
    let mut slack = None;
    for (key, val) in obj {
        let field = format!("{name}.{key}");
        match key.as_str() {
            "target" => {
                if !val.is_null() {
                    target = Some(number(field, val)?);
                }
            }
            "priority" => match val {
                Value::Null => {}
                Value::String(s) => priority = Some(Priority::parse(&field, s)?),
                other => {
                    return Err(AdaptError::WrongType {
                        field,
                        expected:
                            "a priority string (\"critical\", \"high\", \"medium\" or \"low\")",
                        found: describe(other),
                    })
                }
            },
            "slack" => {
                if !val.is_null() {
                    slack = Some(number(field, val)?);
                }
            }
            _ => {
                return Err(AdaptError::UnknownField {
                    field,
                    expected: SPEC_KEYS,
                })
            }
        }
    }
    let target = target.ok_or_else(|| AdaptError::MissingField {
        field: format!("{name}.target"),
    })?;
    Requirement::new(kind, target, priority, slack)
}

impl Requirements {
    /// Collects requirements, one per kind.
    ///
    /// # Errors
    /// [`AdaptError::NoRequirement`] when empty; [`AdaptError::DuplicateRequirement`] when
    /// a kind appears twice.
    pub fn new(requirements: impl IntoIterator<Item = Requirement>) -> Result<Self> {
        let mut out = Requirements {
            h_infinity_norm: None,
            settling_time: None,
            overshoot: None,
            decay_rate: None,
        };
        for r in requirements {
            let slot = out.slot_mut(r.kind);
            if slot.is_some() {
                return Err(AdaptError::DuplicateRequirement {
                    field: r.kind.name(),
                });
            }
            *slot = Some(r);
        }
        if out.iter().next().is_none() {
            return Err(AdaptError::NoRequirement);
        }
        Ok(out)
    }

    /// Parses the paper's SpecInt JSON text.
    ///
    /// # Errors
    /// [`AdaptError::Json`] for a syntax error; otherwise those of [`Self::from_value`].
    pub fn from_json(text: &str) -> Result<Self> {
        let v: Value = serde_json::from_str(text)?;
        Self::from_value(&v)
    }

    /// Reads requirements from a JSON value. A key whose value is `null` counts as absent.
    ///
    /// # Errors
    /// [`AdaptError::UnknownField`], [`AdaptError::WrongType`],
    /// [`AdaptError::MissingField`], [`AdaptError::UnknownPriority`] and
    /// [`AdaptError::InvalidValue`], each naming the field (`overshoot.target`, ...), and
    /// [`AdaptError::NoRequirement`].
    pub fn from_value(v: &Value) -> Result<Self> {
        let obj = v.as_object().ok_or_else(|| AdaptError::WrongType {
            field: "(top level)".to_string(),
            expected: "an object with keys h_infinity_norm, settling_time, overshoot, decay_rate",
            found: describe(v),
        })?;
        let mut reqs = Vec::new();
        for (key, val) in obj {
            let kind = RequirementKind::from_name(key).ok_or_else(|| AdaptError::UnknownField {
                field: key.clone(),
                expected: TOP_KEYS,
            })?;
            if !val.is_null() {
                reqs.push(parse_requirement(kind, val)?);
            }
        }
        Self::new(reqs)
    }

    /// The requirement on one metric, if the user gave one.
    pub fn get(&self, kind: RequirementKind) -> Option<&Requirement> {
        match kind {
            RequirementKind::HInfinityNorm => self.h_infinity_norm.as_ref(),
            RequirementKind::SettlingTime => self.settling_time.as_ref(),
            RequirementKind::Overshoot => self.overshoot.as_ref(),
            RequirementKind::DecayRate => self.decay_rate.as_ref(),
        }
    }

    fn slot_mut(&mut self, kind: RequirementKind) -> &mut Option<Requirement> {
        match kind {
            RequirementKind::HInfinityNorm => &mut self.h_infinity_norm,
            RequirementKind::SettlingTime => &mut self.settling_time,
            RequirementKind::Overshoot => &mut self.overshoot,
            RequirementKind::DecayRate => &mut self.decay_rate,
        }
    }

    /// The H∞ (disturbance-rejection) requirement.
    pub fn h_infinity_norm(&self) -> Option<&Requirement> {
        self.h_infinity_norm.as_ref()
    }

    /// The settling-time requirement.
    pub fn settling_time(&self) -> Option<&Requirement> {
        self.settling_time.as_ref()
    }

    /// The overshoot requirement.
    pub fn overshoot(&self) -> Option<&Requirement> {
        self.overshoot.as_ref()
    }

    /// The decay-rate requirement.
    pub fn decay_rate(&self) -> Option<&Requirement> {
        self.decay_rate.as_ref()
    }

    /// The requirements present, in the order of [`RequirementKind::ALL`].
    pub fn iter(&self) -> impl Iterator<Item = &Requirement> {
        RequirementKind::ALL.into_iter().filter_map(|k| self.get(k))
    }

    /// The requirements with relaxations applied (for each kind the last relaxation in
    /// the slice wins). Use it to *report* whether a design meets the relaxed
    /// requirements; convergence is always judged against `self` (docs/method.md §5).
    ///
    /// # Errors
    /// [`AdaptError::InvalidValue`] when a relaxation's new target is invalid for its
    /// kind, or [`AdaptError::MissingField`] when it relaxes a requirement not given.
    pub fn relaxed(&self, relaxations: &[Relaxation]) -> Result<Self> {
        let mut out = self.clone();
        for r in relaxations {
            let slot = out.slot_mut(r.requirement);
            let cur = slot.as_ref().ok_or_else(|| AdaptError::MissingField {
                field: r.requirement.name().to_string(),
            })?;
            *slot = Some(cur.with_target(r.new)?);
        }
        Ok(out)
    }
}

impl TryFrom<Value> for Requirements {
    type Error = AdaptError;
    fn try_from(v: Value) -> Result<Self> {
        Self::from_value(&v)
    }
}
