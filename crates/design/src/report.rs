//! The design report: what the loop was asked, what it did at each iteration, and what
//! it delivers (docs/method.md §4–§5; the paper's NN1 iteration table).
//!
//! A report is plain data (serde) and renders to Markdown with
//! [`DesignReport::to_markdown`]. Its numbers come from the verification crate, never
//! from the solver alone: `certified` is the verdict of the independent re-check.
//!
//! # References
//! - docs/method.md §3 (what a discrete design certifies), §4 (verification), §5 (the loop).
//! - S2C paper (`s2c-paper.tex`), Appendix "NN1 Showcase", table of iterations.

use s2c_adapt::{Clamped, Judgement, Metric, Rejected};
use s2c_adapt::{
    DesignTargets, Relaxation, RequirementKind, Requirements, StopReason, SynthesisStatus,
    TargetChange, Violation,
};
use s2c_agent::{Probe, Provenance, Usage};
use s2c_lmi::{SolveStatus, StateFeedbackDesign};
use serde::{Deserialize, Serialize};

use crate::diagnosis::ConflictDiagnosis;
use crate::verification::VerificationReport;

pub use s2c_codegen::Pole;

/// How the loop ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Outcome {
    /// A design met every original requirement and passed its certificate check.
    Met,
    /// A design exists but it misses a requirement or its certificate: the best one is
    /// delivered, with what it misses.
    BestEffort,
    /// No stabilising design was found.
    Failed,
}

impl Outcome {
    /// `met`, `best-effort` or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Met => "met",
            Outcome::BestEffort => "best-effort",
            Outcome::Failed => "failed",
        }
    }
}

/// The plant as the report names it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantInfo {
    /// Plant name.
    pub name: String,
    /// States.
    pub nx: usize,
    /// Control inputs.
    pub nu: usize,
    /// Disturbance inputs.
    pub nw: usize,
    /// Performance outputs.
    pub nz: usize,
    /// Measured outputs.
    pub ny: usize,
    /// Sample time of a discrete plant.
    #[serde(with = "s2c_json::float_opt")]
    pub sample_time: Option<f64>,
    /// Open-loop spectral abscissa (continuous) or `ln ρ / T` (discrete).
    #[serde(with = "s2c_json::float")]
    pub open_loop_abscissa: f64,
    /// SHA-256 of the plant's JSON text.
    pub hash: String,
}

/// Where the requirements came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementsInfo {
    /// The text the user gave, if any.
    pub text: Option<String>,
    /// Who read them: the rule-based interpreter, a language model, or
    /// [`Provenance::Given`] (passed as [`Requirements`]).
    pub provenance: Provenance,
    /// Why an LLM's reading was not used.
    pub fallback: Option<String>,
    /// The model's raw reply.
    pub raw_reply: Option<String>,
    /// The requirements, as read: the fixed reference of every check.
    pub requirements: Requirements,
}

/// The design targets used by one synthesis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetsUsed {
    /// γ upper bound (`None`: free).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_target: Option<f64>,
    /// γ floor (0: none).
    #[serde(with = "s2c_json::float")]
    pub gamma_min: f64,
    /// Decay rate of the LMI region (0: none).
    #[serde(with = "s2c_json::float")]
    pub alpha: f64,
    /// `X ⪰ x_min_eig I`.
    #[serde(with = "s2c_json::float")]
    pub x_min_eig: f64,
    /// Bound κ on cond(X) (`None`: none).
    #[serde(with = "s2c_json::float_opt")]
    pub condition_bound: Option<f64>,
}

impl TargetsUsed {
    /// The knobs of a [`DesignTargets`].
    pub fn of(t: &DesignTargets) -> Self {
        Self {
            gamma_target: t.gamma_target(),
            gamma_min: t.gamma_min(),
            alpha: t.alpha(),
            x_min_eig: t.x_min_eig(),
            condition_bound: t.condition_bound(),
        }
    }
}

/// One iteration of the loop: a row of the paper's NN1 table, and more.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration number, from 0.
    pub iteration: u32,
    /// Targets of this synthesis.
    pub targets: TargetsUsed,
    /// Outcome of the synthesis.
    pub synthesis: SynthesisStatus,
    /// Why the synthesis or verification failed, if it did.
    pub failure: Option<Failure>,
    /// What the synthesis step did beyond the plain solve (a re-solve without the γ
    /// bound), if anything.
    pub note: Option<SynthesisNote>,
    /// The LMI's γ.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma: Option<f64>,
    /// The certified level γ_c.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_certified: Option<f64>,
    /// The loop's decay rate (continuous: −max Re λ; discrete: −ln ρ / T).
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate: Option<f64>,
    /// max Re λ(A + B K); for a discrete plant ln ρ / T of the loop K_d closes.
    #[serde(with = "s2c_json::float_opt")]
    pub max_re_eig: Option<f64>,
    /// Spectral radius of the discrete loop, for a discrete plant.
    #[serde(with = "s2c_json::float_opt")]
    pub spectral_radius: Option<f64>,
    /// ‖H_cl‖∞ = ‖C1 (sI − A_cl)⁻¹ B1‖∞ (discrete-time norm for a discrete plant).
    #[serde(with = "s2c_json::float_opt")]
    pub hinf_disturbance: Option<f64>,
    /// Recomputed ‖T_zw‖∞ (the discrete-time norm of the K_d loop for a discrete plant).
    #[serde(with = "s2c_json::float_opt")]
    pub hinf_tzw: Option<f64>,
    /// Worst Monte Carlo overshoot (fraction).
    #[serde(with = "s2c_json::float_opt")]
    pub overshoot_worst: Option<f64>,
    /// Worst Monte Carlo settling time, s (`None` with `not_settled > 0`).
    #[serde(with = "s2c_json::float_opt")]
    pub settling_worst: Option<f64>,
    /// Monte Carlo trials that did not settle within the horizon.
    pub not_settled: usize,
    /// Certified for the user's plant (never for a discrete plant designed through Tustin).
    pub certified: bool,
    /// The certificate holds on the synthesis plant (the Tustin image when discrete).
    pub certified_image: bool,
    /// Violations of the original requirements.
    pub violations: Vec<Violation>,
    /// Who proposed the next targets (`None` when the loop stopped here).
    pub proposer: Option<Provenance>,
    /// Why an LLM proposal was not used.
    pub fallback: Option<String>,
    /// The proposer's rationale.
    pub rationale: Option<String>,
    /// Target changes applied after this iteration, with their reasons.
    pub target_changes: Vec<TargetChange>,
    /// Requirement relaxations applied after this iteration.
    pub relaxations: Vec<Relaxation>,
    /// Guardrail decisions (clamped or rejected updates).
    pub guardrails: Vec<GuardrailDecision>,
    /// Why the loop stopped after this iteration, if it did.
    pub stop: Option<StopReason>,
    /// Wall time of synthesis, s.
    #[serde(with = "s2c_json::float")]
    pub synthesis_seconds: f64,
    /// Wall time of verification, s.
    #[serde(with = "s2c_json::float")]
    pub verification_seconds: f64,
    /// Conic solves of this iteration: its synthesis (re-solves included) and every
    /// probe of the advisor.
    #[serde(default)]
    pub lmi_solves: u32,
    /// The trial designs the advisor evaluated to choose the next targets (the search
    /// advisor's; empty for the rule-based and LLM advisors).
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// The synthesis path that produced this iteration's design, `lmi` or `riccati`
    /// (`SynthesisSettings::method`, issue 17); `None` when no design came out.
    #[serde(default)]
    pub synthesis_method: Option<s2c_lmi::SynthesisMethod>,
    /// Why `auto` took the LMI (the Riccati path's reason for not applying), or a note on
    /// a conservative Riccati point.
    #[serde(default)]
    pub synthesis_method_note: Option<String>,
}

/// The delivered gain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerGain {
    /// K (n_u × n_x), u = K x, on the synthesis plant (the Tustin image when discrete).
    pub k: Vec<Vec<f64>>,
    /// K_d for the discrete plant, u[k] = K_d x[k].
    pub k_d: Option<Vec<Vec<f64>>>,
    /// Sample time of K_d.
    #[serde(with = "s2c_json::float_opt")]
    pub sample_time: Option<f64>,
}

/// Wall time per stage, s.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimes {
    /// Reading the requirements.
    #[serde(with = "s2c_json::float")]
    pub interpret: f64,
    /// All syntheses.
    #[serde(with = "s2c_json::float")]
    pub synthesis: f64,
    /// All verifications.
    #[serde(with = "s2c_json::float")]
    pub verification: f64,
    /// All adaptation steps.
    #[serde(with = "s2c_json::float")]
    pub adaptation: f64,
    /// The whole run.
    #[serde(with = "s2c_json::float")]
    pub total: f64,
}

/// Everything a run of [`crate::Designer`] found.
///
/// Plain data: it serialises and reads back (serde) with the float convention of
/// `s2c-json` (∞ as `"inf"`), and renders with [`DesignReport::to_markdown`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct DesignReport {
    /// Version of the JSON layout ([`s2c_json::SCHEMA_VERSION`]).
    #[serde(default = "schema_version")]
    pub schema_version: u32,
    /// Version of s2c that made the report.
    pub version: String,
    /// The plant.
    pub plant: PlantInfo,
    /// The requirements and their provenance.
    pub requirements: RequirementsInfo,
    /// The gamma floor was enabled.
    pub gamma_floor: bool,
    /// How a discrete plant was synthesised (`None` for a continuous plant): natively,
    /// so that the discrete loop itself is certified, or on its Tustin image.
    #[serde(default)]
    pub discrete_method: Option<s2c_lmi::DiscreteMethod>,
    /// The design targets at the end of the loop.
    pub final_targets: TargetsUsed,
    /// One row per iteration.
    pub iterations: Vec<IterationRecord>,
    /// How the loop ended.
    pub outcome: Outcome,
    /// Why ([`OutcomeReason`]'s `Display` is the sentence the CLI prints).
    pub outcome_reason: OutcomeReason,
    /// The iteration whose design is delivered.
    pub chosen_iteration: Option<u32>,
    /// Conic solves over the whole run (iterations, re-solves, probes and the
    /// diagnosis); the paper's iteration count is `iterations.len()`.
    #[serde(default)]
    pub lmi_solves: u32,
    /// When the outcome is not `met`: which requirements conflict, with the sampled
    /// certified trade-off as evidence ([`crate::diagnose`]).
    #[serde(default)]
    pub diagnosis: Option<ConflictDiagnosis>,
    /// Each original requirement judged on the delivered design: target, slack, measured
    /// value, certified bound and verdict (docs/method.md §5a).
    pub requirements_met: Vec<Judgement>,
    /// Every relaxation of a requirement, with old and new values. The checks above
    /// are always against the original values.
    pub relaxations: Vec<Relaxation>,
    /// The delivered gain.
    pub controller: Option<ControllerGain>,
    /// The independent verification of the delivered design (certificate included).
    pub verification: Option<VerificationReport>,
    /// The delivered design is certified for the user's plant (always false for a
    /// discrete plant designed through Tustin, see `certified_image`; a native discrete
    /// design certifies the discrete loop itself).
    pub certified: bool,
    /// The certificate holds for the synthesis plant (the Tustin image when discrete).
    pub certified_image: bool,
    /// Closed-loop poles of the delivered design (of the discrete loop when discrete).
    pub poles: Vec<Pole>,
    /// LLM usage summed over the run (zero for the deterministic agents).
    pub usage: Usage,
    /// Wall time per stage.
    pub timing: StageTimes,
}

/// The schema version a report without the field was written with (s2c 0.1).
pub(crate) fn schema_version() -> u32 {
    1
}

/// Why one iteration has no design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Failure {
    /// The conic solver returned no point (infeasible, iteration limit, numerical
    /// failure).
    Solver {
        /// Its status.
        status: SolveStatus,
    },
    /// The synthesis refused its input (for example options out of range).
    Synthesis {
        /// The error, as text.
        message: String,
    },
    /// The verification of the returned design failed numerically.
    Verification {
        /// The error, as text.
        message: String,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Solver { status } => write!(f, "solver status {status:?}"),
            Failure::Synthesis { message } => f.write_str(message),
            Failure::Verification { message } => write!(f, "verification failed: {message}"),
        }
    }
}

/// What a synthesis step did beyond the plain solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SynthesisNote {
    /// No γ ≤ γ_target exists in this decay region; the LMI was solved again without
    /// that bound.
    ResolvedWithoutGammaBound {
        /// The design target γ_target that was infeasible.
        #[serde(with = "s2c_json::float")]
        gamma_target: f64,
        /// The γ of the re-solve.
        #[serde(with = "s2c_json::float")]
        gamma: f64,
    },
}

impl std::fmt::Display for SynthesisNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SynthesisNote::ResolvedWithoutGammaBound {
                gamma_target,
                gamma,
            } => write!(
                f,
                "no γ ≤ γ_target = {gamma_target} in this decay region; re-solved without the bound (γ = {gamma:.6})"
            ),
        }
    }
}

/// A guardrail's decision on one proposed update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "decision", rename_all = "snake_case")]
#[non_exhaustive]
pub enum GuardrailDecision {
    /// The update was applied, limited to what the rule allows.
    Clamped(Clamped),
    /// The update was refused.
    Rejected(Rejected),
}

impl std::fmt::Display for GuardrailDecision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GuardrailDecision::Clamped(c) => {
                write!(f, "clamped to {} ({})", c.applied, c.rule.as_str())
            }
            GuardrailDecision::Rejected(r) => {
                write!(f, "rejected ({}): {}", r.rule.as_str(), r.detail)
            }
        }
    }
}

/// Why the loop ended as it did ([`DesignReport::outcome`] follows from it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum OutcomeReason {
    /// The iteration meets every original requirement and its certificate holds.
    Met {
        /// The delivered iteration.
        iteration: u32,
        /// A discrete plant: only the Tustin image is LMI-certified (the discrete loop
        /// is verified, docs/method.md §3).
        tustin_image_only: bool,
    },
    /// The iteration meets every requirement by measurement, but the H∞ or decay
    /// requirement is not certified for its gain (docs/method.md §5a).
    NotCertified {
        /// The delivered iteration.
        iteration: u32,
        /// The requirements met by measurement only.
        requirements: Vec<RequirementKind>,
        /// The certificate check's reason, if it failed.
        reason: String,
    },
    /// No iteration met every requirement; the best design in memory is delivered.
    BestEffort {
        /// The delivered iteration.
        iteration: u32,
        /// What it misses.
        violated: Vec<Metric>,
    },
    /// Designs were found but none stabilises the loop.
    NoStabilisingDesign {
        /// Iterations run.
        iterations: usize,
    },
    /// No synthesis produced a design.
    NoDesign {
        /// Iterations run.
        iterations: usize,
    },
    /// The plant is not stabilisable by state feedback (PBH test, before the loop): an
    /// eigenvalue on or beyond the stability boundary that the input cannot move.
    Unstabilisable {
        /// Real part of the eigenvalue.
        #[serde(with = "s2c_json::float")]
        re: f64,
        /// Imaginary part of the eigenvalue.
        #[serde(with = "s2c_json::float")]
        im: f64,
        /// Rank of `[A − λI, B]`.
        rank: usize,
        /// The plant's number of states.
        nx: usize,
    },
}

impl OutcomeReason {
    /// The outcome this reason implies.
    pub fn outcome(&self) -> Outcome {
        match self {
            OutcomeReason::Met { .. } => Outcome::Met,
            OutcomeReason::NotCertified { .. } | OutcomeReason::BestEffort { .. } => {
                Outcome::BestEffort
            }
            OutcomeReason::NoStabilisingDesign { .. }
            | OutcomeReason::NoDesign { .. }
            | OutcomeReason::Unstabilisable { .. } => Outcome::Failed,
        }
    }
}

impl std::fmt::Display for OutcomeReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutcomeReason::Met {
                iteration,
                tustin_image_only,
            } => write!(
                f,
                "iteration {iteration} meets every original requirement and {}",
                if *tustin_image_only {
                    "the certificate of its Tustin image holds (the discrete loop is verified, not certified)"
                } else {
                    "its certificate check passed"
                }
            ),
            OutcomeReason::NotCertified {
                iteration,
                requirements,
                reason,
            } => {
                let names: Vec<&str> = requirements.iter().map(|k| k.name()).collect();
                write!(
                    f,
                    "iteration {iteration} meets every requirement by measurement, but {} is not certified for its gain",
                    names.join(" and ")
                )?;
                if !reason.is_empty() {
                    write!(f, " ({reason})")?;
                }
                Ok(())
            }
            OutcomeReason::BestEffort {
                iteration,
                violated,
            } => write!(
                f,
                "no iteration met every requirement; delivering the best design (iteration {iteration}, {} violation(s): {})",
                violated.len(),
                violated
                    .iter()
                    .map(|k| k.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            OutcomeReason::NoStabilisingDesign { iterations } => {
                write!(f, "no stabilising design in {iterations} iterations")
            }
            OutcomeReason::NoDesign { iterations } => write!(
                f,
                "no synthesis produced a design in {iterations} iterations"
            ),
            OutcomeReason::Unstabilisable { re, im, rank, nx } => write!(
                f,
                "the plant is not stabilisable, so no iteration was run: {}",
                s2c_lti::UncontrollableMode {
                    eigenvalue: s2c_lti::Complex64::new(*re, *im),
                    rank: *rank,
                    nx: *nx,
                }
            ),
        }
    }
}

impl ControllerGain {
    /// The gain of a design: K, and K_d with its sample time for a discrete plant.
    pub fn of(design: &StateFeedbackDesign) -> Self {
        Self {
            k: rows_of(design.k.as_ref()),
            k_d: design.discrete.as_ref().map(|d| rows_of(d.k_d.as_ref())),
            sample_time: design.discrete.as_ref().map(|d| d.ts),
        }
    }
}

/// A matrix as row-major nested vectors (the JSON layout of gains).
pub(crate) fn rows_of(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

impl DesignReport {
    /// True when the plant is discrete and was synthesised natively, so that the
    /// certificate (if it passed) is the discrete loop's own.
    pub fn is_native_discrete(&self) -> bool {
        self.discrete_method == Some(s2c_lmi::DiscreteMethod::Native)
    }

    /// How the discrete plant was synthesised, in words (empty for a continuous plant).
    pub fn discrete_method_text(&self) -> &'static str {
        match (self.discrete_method, self.plant.sample_time) {
            (Some(s2c_lmi::DiscreteMethod::Native), _) => {
                "synthesised natively by the discrete bounded-real LMI"
            }
            // A report of an older version predates native synthesis.
            (Some(s2c_lmi::DiscreteMethod::Tustin), _) | (None, Some(_)) => {
                "designed on its Tustin image"
            }
            (None, None) => "",
        }
    }
}
