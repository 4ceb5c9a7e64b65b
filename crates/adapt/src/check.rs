//! Measurements of one design and the violations they show against the requirements.
//!
//! For each requirement with target `t`, slack `s` and measured value `m`, the relative
//! excess is (docs/method.md §4)
//!
//! ```text
//!   upper bound (H∞, settling time, overshoot):  r = (m − (t + s)) / t
//!   lower bound (decay rate):                    r = ((t − s) − m) / t
//! ```
//!
//! `r ≤ 0` is met. Otherwise the severity is low for `r ≤ 0.1`, medium for `r ≤ 0.5`, high
//! for `r ≤ 2` and critical for `r > 2`. An unstable loop, a failed synthesis and a Monte
//! Carlo trial that never settles are critical whatever `r` says.
//!
//! Which measured value each requirement is checked against:
//! - `h_infinity_norm` ↔ [`Measurements::hinf_tzw`], ‖T_zw‖∞ of the closed loop
//!   (A + B K, B1, C1 + D12 K, D11): the channel the LMI certifies and the one a user means
//!   by "H∞ norm" (docs/method.md §5a). The paper's ‖H_cl‖∞ with H_cl(s) = C1 (sI − A_cl)⁻¹
//!   B1 (paper eq. 3) leaves out D12 K and D11; it is [`Measurements::hinf_disturbance`],
//!   used only by [`Basis::Paper`], the reading that reproduces the paper's counts.
//! - `settling_time` ↔ [`Measurements::settling_time_worst`] (worst trial, docs/method.md §4
//!   "Aggregation"), or ∞ when any trial did not settle.
//! - `overshoot` ↔ [`Measurements::overshoot_worst`].
//! - `decay_rate` ↔ `−`[`Measurements::max_re_eig`]. For a discrete loop the
//!   orchestrator stores `ln ρ / T` in `max_re_eig`, so the decay rate is `−ln ρ / T`
//!   (docs/method.md §3).
//!
//! The check is always made against the user's **original** requirements (docs/method.md §5);
//! relaxations are reported, not checked ([`crate::Requirements::relaxed`]).
//!
//! A violation is found on measurements. Whether a met requirement is also *certified*
//! for the gain is the [`judge`]ment: given the certified bounds of the delivered K (the
//! analysis level γ_a, a Lyapunov decay certificate, the envelope bounds on settling and
//! overshoot, docs/method.md §5a), each requirement is `met (certified)`, `met
//! (measured)` or `not met`.
//!
//! # References
//! - docs/method.md §4 (verification, severity) and §5 (two layers).
//! - S2C paper (`s2c-paper.tex`), §"TesterAgent" and Algorithm "S2C Iterative Design
//!   Pipeline" (violations computed from Monte Carlo and frequency data).

use serde::{Deserialize, Serialize};

use crate::requirements::{Priority, RequirementKind, Requirements};

/// Outcome of the synthesis step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SynthesisStatus {
    /// The solver reported an optimal point; a gain exists.
    Optimal,
    /// The solver stopped with reduced accuracy but returned a usable point; a gain
    /// exists (the certificate check decides whether it is certified).
    Inaccurate,
    /// The LMI was reported (primal) infeasible for the current design targets.
    Infeasible,
    /// The solve failed for another reason (numerical trouble, iteration limit, ...).
    Failed,
}

impl SynthesisStatus {
    /// True when the synthesis produced a gain K that was measured.
    pub fn has_design(self) -> bool {
        matches!(self, SynthesisStatus::Optimal | SynthesisStatus::Inaccurate)
    }
}

/// What the verifier measured on one design; filled by the orchestrator.
///
/// When [`Self::synthesis`] has no design, the numeric fields are ignored (use
/// [`Measurements::failed`]). Infinite values are allowed where they are meaningful (an
/// unstable loop has infinite norms); JSON carries them by the `s2c_json` convention
/// (`"inf"`, `"-inf"`, `"nan"`), so they read back as they were.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Synthesis outcome.
    pub synthesis: SynthesisStatus,
    /// Closed-loop stability as the verifier decided it.
    pub stable: bool,
    /// max Re λ(A_cl); for a discrete loop `ln ρ(A_cl) / T` (docs/method.md §3).
    #[serde(with = "s2c_json::float")]
    pub max_re_eig: f64,
    /// γ returned by synthesis (the certified level when the certificate check passed).
    #[serde(with = "s2c_json::float")]
    pub gamma: f64,
    /// ‖T_zw‖∞ of the closed loop, recomputed (docs/method.md §4).
    #[serde(with = "s2c_json::float")]
    pub hinf_tzw: f64,
    /// The paper's disturbance-rejection metric ‖H_cl‖∞, H_cl = C1 (sI − A_cl)⁻¹ B1.
    #[serde(with = "s2c_json::float")]
    pub hinf_disturbance: f64,
    /// Worst settling time over the trials that settled, seconds.
    #[serde(with = "s2c_json::float")]
    pub settling_time_worst: f64,
    /// Median settling time, seconds (∞ when more than half did not settle).
    #[serde(with = "s2c_json::float")]
    pub settling_time_median: f64,
    /// Worst overshoot over the trials, a fraction.
    #[serde(with = "s2c_json::float")]
    pub overshoot_worst: f64,
    /// Median overshoot, a fraction.
    #[serde(with = "s2c_json::float")]
    pub overshoot_median: f64,
    /// Number of Monte Carlo trials that never settled within the horizon.
    pub not_settled: usize,
}

impl Measurements {
    /// Measurements of a synthesis that produced no design: unstable, all norms and
    /// times infinite.
    pub fn failed(status: SynthesisStatus) -> Self {
        Self {
            synthesis: status,
            stable: false,
            max_re_eig: f64::INFINITY,
            gamma: f64::INFINITY,
            hinf_tzw: f64::INFINITY,
            hinf_disturbance: f64::INFINITY,
            settling_time_worst: f64::INFINITY,
            settling_time_median: f64::INFINITY,
            overshoot_worst: f64::INFINITY,
            overshoot_median: f64::INFINITY,
            not_settled: 0,
        }
    }

    /// The loop counts as unstable when the verifier says so or when max Re λ is not
    /// negative (NaN included).
    pub fn is_unstable(&self) -> bool {
        !self.stable || self.max_re_eig.is_nan() || self.max_re_eig >= 0.0
    }

    /// The measured value a requirement of this kind is checked against (module docs):
    /// ∞ for the settling time when any trial did not settle.
    ///
    /// ```
    /// # use s2c_adapt::*;
    /// let mut m = Measurements::failed(SynthesisStatus::Optimal);
    /// m.max_re_eig = -0.3;
    /// assert!((m.value_of(RequirementKind::DecayRate) - 0.3).abs() < 1e-15);
    /// ```
    pub fn value_of(&self, kind: RequirementKind) -> f64 {
        self.value_on(Basis::Certified, kind)
    }

    /// The measured value a requirement is checked against under `basis`: as
    /// [`Self::value_of`], except that [`Basis::Paper`] reads the H∞ requirement on the
    /// paper's ‖H_cl‖∞.
    ///
    /// ```
    /// # use s2c_adapt::*;
    /// let mut m = Measurements::failed(SynthesisStatus::Optimal);
    /// m.hinf_tzw = 0.819;
    /// m.hinf_disturbance = 1.758;
    /// assert_eq!(m.value_on(Basis::Certified, RequirementKind::HInfinityNorm), 0.819);
    /// assert_eq!(m.value_on(Basis::Paper, RequirementKind::HInfinityNorm), 1.758);
    /// ```
    pub fn value_on(&self, basis: Basis, kind: RequirementKind) -> f64 {
        match kind {
            RequirementKind::HInfinityNorm => match basis {
                Basis::Certified => self.hinf_tzw,
                Basis::Paper => self.hinf_disturbance,
            },
            RequirementKind::SettlingTime if self.not_settled > 0 => f64::INFINITY,
            RequirementKind::SettlingTime => self.settling_time_worst,
            RequirementKind::Overshoot => self.overshoot_worst,
            RequirementKind::DecayRate => -self.max_re_eig,
        }
    }
}

/// Which closed-loop norm the H∞ requirement is read on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// ‖T_zw‖∞, the channel the certificates are about (docs/method.md §5a). The loop and
    /// every verdict use it.
    #[default]
    Certified,
    /// The paper's ‖H_cl‖∞ = ‖C1 (sI − A_cl)⁻¹ B1‖∞, kept to compare with the paper's
    /// table (docs/method.md §1, §6).
    Paper,
}

/// How bad a violation is (docs/method.md §4). Ordered `Low < Medium < High < Critical`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// `0 < r ≤ 0.1`.
    Low,
    /// `0.1 < r ≤ 0.5`.
    Medium,
    /// `0.5 < r ≤ 2`.
    High,
    /// `r > 2`, unstable, failed synthesis or a never-settled trial.
    Critical,
}

impl Severity {
    /// Classifies a relative excess `r`: `None` when met (`r ≤ 0`); NaN is critical,
    /// since a NaN measurement cannot show the requirement met.
    ///
    /// ```
    /// use s2c_adapt::Severity;
    /// assert_eq!(Severity::from_excess(0.0), None);
    /// assert_eq!(Severity::from_excess(0.1), Some(Severity::Low));
    /// assert_eq!(Severity::from_excess(0.5), Some(Severity::Medium));
    /// assert_eq!(Severity::from_excess(2.0), Some(Severity::High));
    /// assert_eq!(Severity::from_excess(f64::NAN), Some(Severity::Critical));
    /// ```
    pub fn from_excess(r: f64) -> Option<Severity> {
        if r.is_nan() {
            Some(Severity::Critical)
        } else if r <= 0.0 {
            None
        } else if r <= 0.1 {
            Some(Severity::Low)
        } else if r <= 0.5 {
            Some(Severity::Medium)
        } else if r <= 2.0 {
            Some(Severity::High)
        } else {
            Some(Severity::Critical)
        }
    }

    /// The lowercase name.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Low => "low",
            Severity::Medium => "medium",
            Severity::High => "high",
            Severity::Critical => "critical",
        }
    }
}

/// The metric a violation is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Synthesis produced no design.
    Synthesis,
    /// The closed loop is unstable.
    Stability,
    /// The H∞ requirement, checked on ‖T_zw‖∞ (or ‖H_cl‖∞ under [`Basis::Paper`]).
    HInfinityNorm,
    /// The settling-time requirement.
    SettlingTime,
    /// The overshoot requirement.
    Overshoot,
    /// The decay-rate requirement.
    DecayRate,
}

impl Metric {
    /// The requirement this metric checks, if any.
    pub fn requirement(self) -> Option<RequirementKind> {
        match self {
            Metric::HInfinityNorm => Some(RequirementKind::HInfinityNorm),
            Metric::SettlingTime => Some(RequirementKind::SettlingTime),
            Metric::Overshoot => Some(RequirementKind::Overshoot),
            Metric::DecayRate => Some(RequirementKind::DecayRate),
            Metric::Synthesis | Metric::Stability => None,
        }
    }

    /// The lowercase name.
    pub fn as_str(self) -> &'static str {
        match self {
            Metric::Synthesis => "synthesis",
            Metric::Stability => "stability",
            Metric::HInfinityNorm => "h_infinity_norm",
            Metric::SettlingTime => "settling_time",
            Metric::Overshoot => "overshoot",
            Metric::DecayRate => "decay_rate",
        }
    }
}

impl From<RequirementKind> for Metric {
    fn from(k: RequirementKind) -> Self {
        match k {
            RequirementKind::HInfinityNorm => Metric::HInfinityNorm,
            RequirementKind::SettlingTime => Metric::SettlingTime,
            RequirementKind::Overshoot => Metric::Overshoot,
            RequirementKind::DecayRate => Metric::DecayRate,
        }
    }
}

impl Violation {
    /// The relative excess `r` for ordering designs: a NaN excess counts as +∞, so that it
    /// never looks better than a number.
    pub fn ordering_excess(&self) -> f64 {
        if self.excess.is_nan() {
            f64::INFINITY
        } else {
            self.excess
        }
    }
}

/// Σ r over `violations` ([`Violation::ordering_excess`]): the second key of the delivery
/// order of docs/method.md §5.
pub fn excess_sum(violations: &[Violation]) -> f64 {
    violations.iter().map(Violation::ordering_excess).sum()
}

/// One requirement (or stability, or synthesis) not met by a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// What is violated.
    pub metric: Metric,
    /// The measured value: the metric's value for requirements (∞ for a never-settled
    /// trial), max Re λ for [`Metric::Stability`], ∞ (no finite γ) for
    /// [`Metric::Synthesis`].
    #[serde(with = "s2c_json::float")]
    pub measured: f64,
    /// The requirement's target (0 for stability: max Re λ < 0; ∞ for synthesis).
    #[serde(with = "s2c_json::float")]
    pub target: f64,
    /// The requirement's slack (0 for stability and synthesis).
    #[serde(with = "s2c_json::float")]
    pub slack: f64,
    /// The relative excess `r` (∞ for stability and synthesis).
    #[serde(with = "s2c_json::float")]
    pub excess: f64,
    /// Severity class.
    pub severity: Severity,
    /// True for settling time and overshoot, the violations that raise the gamma floor.
    pub transient: bool,
    /// The requirement's priority (`None` for stability and synthesis).
    pub priority: Option<Priority>,
}

/// Checks one design against the user's original requirements (docs/method.md §4).
///
/// A synthesis without a design gives a single critical [`Metric::Synthesis`] violation.
/// Otherwise an unstable loop adds a critical [`Metric::Stability`] violation, and each
/// requirement is checked against its metric (see the module docs). Output order is
/// synthesis, stability, then [`RequirementKind::ALL`] order.
pub fn check(requirements: &Requirements, m: &Measurements) -> Vec<Violation> {
    check_on(Basis::Certified, requirements, m)
}

/// [`check`] with the H∞ requirement read on `basis`.
pub fn check_on(basis: Basis, requirements: &Requirements, m: &Measurements) -> Vec<Violation> {
    let mut out = Vec::new();
    if !m.synthesis.has_design() {
        out.push(Violation {
            metric: Metric::Synthesis,
            measured: f64::INFINITY,
            target: f64::INFINITY,
            slack: 0.0,
            excess: f64::INFINITY,
            severity: Severity::Critical,
            transient: false,
            priority: None,
        });
        return out;
    }
    if m.is_unstable() {
        out.push(Violation {
            metric: Metric::Stability,
            measured: m.max_re_eig,
            target: 0.0,
            slack: 0.0,
            excess: f64::INFINITY,
            severity: Severity::Critical,
            transient: false,
            priority: None,
        });
    }
    for req in requirements.iter() {
        let kind = req.kind();
        let measured = m.value_on(basis, kind);
        let r = req.excess(measured);
        // A never-settled trial gives measured = ∞, hence r = ∞ and a critical violation
        // whatever the target (docs/method.md §4).
        let Some(severity) = Severity::from_excess(r) else {
            continue;
        };
        out.push(Violation {
            metric: kind.into(),
            measured,
            target: req.target(),
            slack: req.slack(),
            excess: r,
            severity,
            transient: kind.is_transient(),
            priority: Some(req.priority()),
        });
    }
    out
}

/// Certified bounds for one gain K (docs/method.md §5a), each `None` when no certificate
/// passed its re-check. For a discrete loop, the bounds are on the discrete loop.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CertifiedBounds {
    /// γ_a: the analysis BRL certifies ‖T_zw‖∞ ≤ γ_a.
    #[serde(with = "s2c_json::float_opt")]
    pub hinf: Option<f64>,
    /// A Lyapunov certificate of the decay rate: every trajectory decays at least this fast.
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate: Option<f64>,
    /// The envelope bound on the 2 % settling time, seconds.
    #[serde(with = "s2c_json::float_opt")]
    pub settling_time: Option<f64>,
    /// The envelope bound on the overshoot (√κ − 1), a fraction.
    #[serde(with = "s2c_json::float_opt")]
    pub overshoot: Option<f64>,
}

impl CertifiedBounds {
    /// The certified bound for a requirement of this kind.
    pub fn of(&self, kind: RequirementKind) -> Option<f64> {
        match kind {
            RequirementKind::HInfinityNorm => self.hinf,
            RequirementKind::DecayRate => self.decay_rate,
            RequirementKind::SettlingTime => self.settling_time,
            RequirementKind::Overshoot => self.overshoot,
        }
    }
}

/// The verdict on one requirement for one gain (docs/method.md §5a).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The certified bound meets the requirement (and so does the measurement).
    MetCertified,
    /// The measurement meets the requirement; no certified bound does.
    MetMeasured,
    /// The measurement does not meet the requirement.
    NotMet,
}

impl Verdict {
    /// True unless [`Verdict::NotMet`].
    pub fn is_met(self) -> bool {
        !matches!(self, Verdict::NotMet)
    }

    /// The text the reports print: `met (certified)`, `met (measured)`, `not met`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::MetCertified => "met (certified)",
            Verdict::MetMeasured => "met (measured)",
            Verdict::NotMet => "not met",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One requirement as judged on a gain: what was asked, measured and certified.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Judgement {
    /// The requirement.
    pub requirement: RequirementKind,
    /// The user's target.
    #[serde(with = "s2c_json::float")]
    pub target: f64,
    /// The user's slack.
    #[serde(with = "s2c_json::float")]
    pub slack: f64,
    /// The measured value ([`Measurements::value_of`]).
    #[serde(with = "s2c_json::float")]
    pub measured: f64,
    /// The certified bound, when a certificate passed its re-check.
    #[serde(with = "s2c_json::float_opt")]
    pub certified_bound: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

impl Judgement {
    /// True unless the verdict is [`Verdict::NotMet`].
    pub fn met(&self) -> bool {
        self.verdict.is_met()
    }
}

/// Judges every requirement on one gain: `not met` when the measurement violates it (as
/// [`check`] decides), `met (certified)` when, in addition, the certified bound lies
/// within target and slack, else `met (measured)`. An unstable or failed design meets
/// nothing.
///
/// ```
/// # use s2c_adapt::*;
/// let h = Requirement::new(RequirementKind::HInfinityNorm, 2.0, None, Some(0.0))?;
/// let r = Requirements::new([h])?;
/// let mut m = Measurements::failed(SynthesisStatus::Optimal);
/// m.stable = true;
/// m.max_re_eig = -1.0;
/// m.hinf_tzw = 1.9;
/// let bounds = CertifiedBounds { hinf: Some(1.9000001), ..Default::default() };
/// assert_eq!(judge(&r, &m, &bounds)[0].verdict, Verdict::MetCertified);
/// assert_eq!(judge(&r, &m, &CertifiedBounds::default())[0].verdict, Verdict::MetMeasured);
/// m.hinf_tzw = 2.5;
/// assert_eq!(judge(&r, &m, &bounds)[0].verdict, Verdict::NotMet);
/// # Ok::<(), s2c_adapt::AdaptError>(())
/// ```
pub fn judge(
    requirements: &Requirements,
    m: &Measurements,
    bounds: &CertifiedBounds,
) -> Vec<Judgement> {
    let usable = m.synthesis.has_design() && !m.is_unstable();
    requirements
        .iter()
        .map(|q| {
            let kind = q.kind();
            let measured = m.value_of(kind);
            let certified_bound = if usable { bounds.of(kind) } else { None };
            let verdict = if !usable || q.excess(measured) > 0.0 || q.excess(measured).is_nan() {
                Verdict::NotMet
            } else if certified_bound.is_some_and(|b| q.excess(b) <= 0.0) {
                Verdict::MetCertified
            } else {
                Verdict::MetMeasured
            };
            Judgement {
                requirement: kind,
                target: q.target(),
                slack: q.slack(),
                measured,
                certified_bound,
                verdict,
            }
        })
        .collect()
}
