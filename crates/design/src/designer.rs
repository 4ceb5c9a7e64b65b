//! The S2C design loop (docs/method.md §5, the paper's Algorithm "S2C Iterative Design
//! Pipeline"): requirements in, a verified state-feedback gain out.
//!
//! For iterations i = 0, 1, …, N_max − 1 with design targets T_i:
//!
//! ```text
//!   R       = SpecInt(text, plant)                          fixed for the whole run
//!   T_0     = targets(R)                                    γ_target, γ_min, α, x_min
//!   K_i     = argmin γ  s.t. BRL(γ) ≺ 0, decay α_i, γ_min,i ≤ γ ≤ γ_target,i
//!   M_i     = Tester(K_i)                                   certificate, ‖·‖∞, Monte Carlo
//!   V_i     = check(R, M_i)                                 always the ORIGINAL R
//!   stop if V_i = ∅ (outcome `met` also needs the certificate to hold)
//!   P_i     = Advisor(R, T_i, V_i, memory, i + 1)
//!   T_{i+1} = guardrails(T_i, P_i) then the gamma floor (when enabled)
//! ```
//!
//! The code follows those lines: [`Designer::run`] reads the requirements
//! (`interpret`), then calls `iterate` once per line block above (`synthesise`,
//! `measure`, `adapt`) on a loop state, and finally `deliver`s the report, whose outcome
//! `classify` decides. If no iteration meets the requirements, the best design in memory
//! is delivered and the outcome is `best-effort`. A synthesis that fails is measured as a
//! critical violation and goes to adaptation, never to an error. A discrete plant is
//! designed on its Tustin image; its metrics are taken on the loop that K_d closes
//! (docs/method.md §3).
//!
//! The caller chooses *how* each step runs ([`DesignerOptions`]: iteration count, the
//! gamma floor, the solver's settings, the verifier's options); *what* each synthesis
//! solves (γ bounds, α, the X bounds) comes from the design targets alone, so no option is
//! silently overwritten.
//!
//! ```
//! use s2c_design::Designer;
//! let report = Designer::builder()
//!     .compleib("NN4")
//!     .requirements_text("H-infinity norm below 2.5; settling time under 4 s")
//!     .max_iterations(3)
//!     .build()?
//!     .run()?;
//! assert!(report.controller.is_some());
//! assert!(report.iterations.len() <= 3);
//! # Ok::<(), s2c_design::DesignError>(())
//! ```
//!
//! # References
//! - docs/method.md §3–§5 of this project.
//! - S2C paper (`s2c-paper.tex`), Algorithm "S2C Iterative Design Pipeline" and
//!   Algorithm "Gamma-Floor Guardrail Update".
//! - argmin's `Executor` (the loop state / step split).

use std::time::Instant;

use s2c_adapt::{
    apply_with_floor_within, apply_within, check, judge, CertifiedBounds, DesignMemory,
    DesignRecord, DesignTargets, Judgement, Measurements, RequirementKind, Requirements,
    StopReason, SynthesisStatus, Verdict,
};
use s2c_agent::{
    AdviceRequest, DesignAdvisor, HeuristicAdvisor, PlantSummary, Provenance, RuleBasedInterpreter,
    SpecInterpreter, Usage,
};
use s2c_lmi::{
    hinf_state_feedback, AnalysisOptions, HinfConstraints, HinfOptions, LmiError, SolveStatus,
    StateFeedbackDesign, Synthesis, SynthesisSettings,
};
use s2c_lti::Plant;
use s2c_verify::{HinfNormOptions, MonteCarloOptions, MonteCarloReport};
use serde::{Deserialize, Serialize};

use crate::diagnosis::diagnose;
use crate::error::{DesignError, Result};
use crate::report::{
    ControllerGain, DesignReport, Failure, GuardrailDecision, IterationRecord, Outcome,
    OutcomeReason, PlantInfo, Pole, RequirementsInfo, StageTimes, SynthesisNote, TargetsUsed,
};
use crate::verification::{certify_gain, verify_design, VerificationReport, VerifyOptions};

/// How the loop runs; `Default` is the paper's setting. What each synthesis solves is set
/// by the design targets, never here (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DesignerOptions {
    /// N_max, the number of syntheses at most (10).
    pub max_iterations: u32,
    /// Apply the gamma floor of docs/method.md §5 after each adaptation (on).
    pub gamma_floor: bool,
    /// Monte Carlo settings (50 trials, 20 s, dt 0.01 s, seed 42; the horizon is
    /// extended to 2.5 T_req when a settling time is required).
    pub monte_carlo: MonteCarloOptions,
    /// H∞ norm settings of the verifier.
    pub hinf: HinfNormOptions,
    /// When the LMI has no solution with γ ≤ γ_target, solve it again without that
    /// bound, so that the iteration still yields a design (γ_target is a design target;
    /// the H∞ requirement is checked on the measured norm). `false` is the paper's loop,
    /// where such an iteration is a synthesis failure. On by default.
    pub resolve_without_gamma_bound: bool,
    /// How each synthesis is solved (margins, re-solves, the conic solver).
    pub synthesis: SynthesisSettings,
    /// How the delivered gain's own certificates are computed (docs/method.md §5a).
    pub analysis: AnalysisOptions,
    /// When the outcome is not `met`, sample the certified trade-offs and name the
    /// conflicting requirements ([`crate::diagnose`]; on).
    pub diagnose: bool,
}

impl Default for DesignerOptions {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            gamma_floor: true,
            resolve_without_gamma_bound: true,
            monte_carlo: MonteCarloOptions::default(),
            hinf: HinfNormOptions::default(),
            synthesis: SynthesisSettings::default(),
            analysis: AnalysisOptions::default(),
            diagnose: true,
        }
    }
}

impl DesignerOptions {
    /// Checks the options, naming the bad one.
    ///
    /// # Errors
    /// [`DesignError::InvalidOption`] for `max_iterations` outside 1..=1000.
    pub fn validate(&self) -> Result<()> {
        let n = self.max_iterations;
        if !(1..=1000).contains(&n) {
            return Err(DesignError::InvalidOption {
                field: "max_iterations",
                value: n.to_string(),
                reason: "must be between 1 and 1000",
            });
        }
        self.analysis.validate()?;
        Ok(())
    }
}

/// Called with each finished iteration (the CLI prints a progress line).
pub type Observer = Box<dyn Fn(&IterationRecord) + Send + Sync>;

enum RequirementsInput {
    Text(String),
    Given(Requirements),
}

enum PlantInput {
    Plant(Box<Plant>),
    Catalogue(String),
}

/// Builder of a [`Designer`]: one setter per option, each independent of the others.
#[derive(Default)]
pub struct DesignerBuilder {
    plant: Option<PlantInput>,
    requirements: Option<RequirementsInput>,
    interpreter: Option<Box<dyn SpecInterpreter>>,
    advisor: Option<Box<dyn DesignAdvisor>>,
    options: DesignerOptions,
    observer: Option<Observer>,
}

impl DesignerBuilder {
    /// The plant to design for.
    #[must_use]
    pub fn plant(mut self, plant: Plant) -> Self {
        self.plant = Some(PlantInput::Plant(Box::new(plant)));
        self
    }

    /// A plant of the bundled COMPleib catalogue, by name (checked in [`Self::build`]).
    #[must_use]
    pub fn compleib(mut self, name: &str) -> Self {
        self.plant = Some(PlantInput::Catalogue(name.to_string()));
        self
    }

    /// Requirements as plain text, read by the interpreter.
    #[must_use]
    pub fn requirements_text(mut self, text: impl Into<String>) -> Self {
        self.requirements = Some(RequirementsInput::Text(text.into()));
        self
    }

    /// Requirements already in structured form (no interpreter is used).
    #[must_use]
    pub fn requirements(mut self, requirements: Requirements) -> Self {
        self.requirements = Some(RequirementsInput::Given(requirements));
        self
    }

    /// The SpecInt role ([`RuleBasedInterpreter`] by default).
    #[must_use]
    pub fn interpreter(mut self, interpreter: impl SpecInterpreter + 'static) -> Self {
        self.interpreter = Some(Box::new(interpreter));
        self
    }

    /// The Adapt role ([`HeuristicAdvisor`] by default).
    #[must_use]
    pub fn advisor(mut self, advisor: impl DesignAdvisor + 'static) -> Self {
        self.advisor = Some(Box::new(advisor));
        self
    }

    /// The Adapt role, already boxed (e.g. chosen at run time).
    #[must_use]
    pub fn boxed_advisor(mut self, advisor: Box<dyn DesignAdvisor>) -> Self {
        self.advisor = Some(advisor);
        self
    }

    /// N_max (10).
    #[must_use]
    pub fn max_iterations(mut self, n: u32) -> Self {
        self.options.max_iterations = n;
        self
    }

    /// Enables or disables the gamma floor (enabled).
    #[must_use]
    pub fn gamma_floor(mut self, on: bool) -> Self {
        self.options.gamma_floor = on;
        self
    }

    /// The Monte Carlo settings of the verifier.
    #[must_use]
    pub fn monte_carlo(mut self, options: MonteCarloOptions) -> Self {
        self.options.monte_carlo = options;
        self
    }

    /// The H∞ norm settings of the verifier.
    #[must_use]
    pub fn hinf_norm(mut self, options: HinfNormOptions) -> Self {
        self.options.hinf = options;
        self
    }

    /// Re-solve without γ ≤ γ_target when that bound is infeasible (on).
    #[must_use]
    pub fn resolve_without_gamma_bound(mut self, on: bool) -> Self {
        self.options.resolve_without_gamma_bound = on;
        self
    }

    /// How each synthesis is solved (margins, re-solves, the conic solver).
    #[must_use]
    pub fn synthesis(mut self, settings: SynthesisSettings) -> Self {
        self.options.synthesis = settings;
        self
    }

    /// How the delivered gain's own certificates are computed.
    #[must_use]
    pub fn analysis(mut self, options: AnalysisOptions) -> Self {
        self.options.analysis = options;
        self
    }

    /// Diagnose the conflict when the outcome is not `met` (on).
    #[must_use]
    pub fn diagnose(mut self, on: bool) -> Self {
        self.options.diagnose = on;
        self
    }

    /// A callback for each finished iteration.
    #[must_use]
    pub fn observer(mut self, f: impl Fn(&IterationRecord) + Send + Sync + 'static) -> Self {
        self.observer = Some(Box::new(f));
        self
    }

    /// Checks the inputs and returns the designer.
    ///
    /// # Errors
    /// [`DesignError::Missing`] without a plant or requirements, [`DesignError::Lti`] for
    /// an unknown catalogue name, [`DesignError::InvalidOption`] for `max_iterations`
    /// outside 1..=1000.
    pub fn build(self) -> Result<Designer> {
        let plant = match self.plant {
            None => {
                return Err(DesignError::Missing {
                    what: "plant",
                    hint: "call .plant(p) or .compleib(name)",
                })
            }
            Some(PlantInput::Plant(p)) => *p,
            Some(PlantInput::Catalogue(name)) => s2c_lti::compleib::plant(&name)?,
        };
        let requirements = self.requirements.ok_or(DesignError::Missing {
            what: "requirements",
            hint: "call .requirements_text(text) or .requirements(r)",
        })?;
        self.options.validate()?;
        Ok(Designer {
            plant,
            requirements,
            interpreter: self
                .interpreter
                .unwrap_or_else(|| Box::new(RuleBasedInterpreter)),
            advisor: self
                .advisor
                .unwrap_or_else(|| Box::new(HeuristicAdvisor::default())),
            options: self.options,
            observer: self.observer,
        })
    }
}

/// The S2C design loop (module docs). Build it with [`Designer::builder`].
pub struct Designer {
    plant: Plant,
    requirements: RequirementsInput,
    interpreter: Box<dyn SpecInterpreter>,
    advisor: Box<dyn DesignAdvisor>,
    options: DesignerOptions,
    observer: Option<Observer>,
}

/// A design with its verification, kept per iteration for the final choice.
pub(crate) struct Verified {
    pub(crate) design: StateFeedbackDesign,
    pub(crate) report: VerificationReport,
}

/// What the loop carries from one iteration to the next.
struct LoopState {
    /// The plant's uncontrollable unstable mode, if any (the loop is then not run).
    unstabilisable: Option<s2c_lti::UncontrollableMode>,
    targets: DesignTargets,
    memory: DesignMemory,
    rows: Vec<IterationRecord>,
    designs: Vec<Option<Verified>>,
    usage: Usage,
    timing: StageTimes,
}

/// Whether the loop goes on after an iteration.
enum Step {
    Continue,
    Stop,
}

/// The outcome of one synthesis step.
pub(crate) struct Synthesised {
    pub(crate) synthesis: s2c_lmi::Result<Synthesis>,
    pub(crate) note: Option<SynthesisNote>,
    /// Conic solves made (a re-solve without the γ bound, refinements, re-centrings).
    pub(crate) solves: u32,
}

/// The outcome of one measurement step.
pub(crate) struct Measured {
    pub(crate) status: SynthesisStatus,
    pub(crate) failure: Option<Failure>,
    pub(crate) verified: Option<Verified>,
}

impl Designer {
    /// A new builder.
    pub fn builder() -> DesignerBuilder {
        DesignerBuilder::default()
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The options.
    pub fn options(&self) -> &DesignerOptions {
        &self.options
    }

    /// Runs the loop and returns the report.
    ///
    /// # Errors
    /// Only for bad input: requirements that cannot be read ([`DesignError::Agent`]), a
    /// discrete plant without a Tustin image ([`DesignError::Discretisation`]), invalid
    /// requirements ([`DesignError::Adapt`]). Failed syntheses are part of the report.
    pub fn run(&self) -> Result<DesignReport> {
        let t_run = Instant::now();
        let plant = &self.plant;
        if !plant.time().is_continuous() {
            // Only the Tustin path needs the image; a native design has none to fail.
            let method = self.options.synthesis.discrete_method;
            s2c_lmi::synthesis::synthesis_plant_for(plant, method).map_err(|source| {
                DesignError::Discretisation {
                    plant: plant.name().to_string(),
                    source,
                }
            })?;
        }
        // A plant too large for the LMI path is refused before anything else is computed.
        s2c_lmi::synthesis::check_synthesis_size(
            plant,
            &HinfOptions {
                constraints: HinfConstraints::default(),
                settings: self.options.synthesis.clone(),
            },
        )?;
        let summary = plant_summary(plant)?;
        let t = Instant::now();
        let (info, usage) = self.interpret(&summary)?;
        // No gain moves an unreachable unstable mode: say so before spending iterations.
        let unstabilisable = s2c_lti::uncontrollable_unstable_mode(plant)?;
        let mut state = LoopState {
            unstabilisable,
            targets: DesignTargets::from_requirements(&info.requirements),
            memory: DesignMemory::new(),
            rows: Vec::new(),
            designs: Vec::new(),
            usage,
            timing: StageTimes {
                interpret: t.elapsed().as_secs_f64(),
                ..StageTimes::default()
            },
        };
        let iterations = if unstabilisable.is_some() {
            0
        } else {
            self.options.max_iterations
        };
        for it in 0..iterations {
            if let Step::Stop = self.iterate(it, &info.requirements, &summary, &mut state)? {
                break;
            }
        }
        state.timing.total = t_run.elapsed().as_secs_f64();
        self.deliver(state, &summary, info)
    }

    /// SpecInt: the requirements, read from the text or as given, and what reading cost.
    fn interpret(&self, summary: &PlantSummary) -> Result<(RequirementsInfo, Usage)> {
        let mut usage = Usage::default();
        let info = match &self.requirements {
            RequirementsInput::Given(r) => RequirementsInfo {
                text: None,
                provenance: Provenance::Given,
                fallback: None,
                raw_reply: None,
                requirements: r.clone(),
            },
            RequirementsInput::Text(text) => {
                let i = self.interpreter.interpret(text, summary)?;
                usage += i.usage;
                RequirementsInfo {
                    text: Some(text.clone()),
                    provenance: i.provenance,
                    fallback: i.fallback,
                    raw_reply: i.raw_reply,
                    requirements: i.requirements,
                }
            }
        };
        Ok((info, usage))
    }

    /// One iteration: synthesise with the current targets, measure, record, and adapt
    /// the targets unless the loop stops here.
    fn iterate(
        &self,
        it: u32,
        requirements: &Requirements,
        summary: &PlantSummary,
        state: &mut LoopState,
    ) -> Result<Step> {
        let t = Instant::now();
        let Synthesised {
            synthesis,
            note,
            solves,
        } = synthesise(&self.plant, &self.options, &state.targets);
        let synthesis_seconds = t.elapsed().as_secs_f64();
        state.timing.synthesis += synthesis_seconds;
        // Data the LMI layer refuses (non-finite products of huge entries, a problem
        // above the memory limit) is bad input, the same error as `s2c synth` gives,
        // not a failed iteration to adapt around.
        let synthesis = match synthesis {
            Err(e @ (LmiError::NonFinite { .. } | LmiError::TooLarge { .. })) => {
                return Err(DesignError::Lmi(e))
            }
            other => other,
        };

        let t = Instant::now();
        let Measured {
            status,
            failure,
            verified,
        } = measure(&self.plant, &self.options, synthesis, requirements);
        let verification_seconds = t.elapsed().as_secs_f64();
        state.timing.verification += verification_seconds;

        let m = measurements_of(status, verified.as_ref());
        let violations = check(requirements, &m);
        state.memory.push(DesignRecord::checked(
            it,
            state.targets.clone(),
            m.clone(),
            requirements,
        ))?;
        let mut row = iteration_row(it, &state.targets, &m, failure, verified.as_ref());
        row.note = note;
        row.synthesis_seconds = synthesis_seconds;
        row.verification_seconds = verification_seconds;
        row.lmi_solves = solves;
        row.violations = violations.clone();
        state.designs.push(verified);

        let step = if violations.is_empty() {
            row.stop = Some(StopReason::RequirementsMet);
            Step::Stop
        } else if it + 1 == self.options.max_iterations {
            row.stop = Some(StopReason::IterationLimit);
            Step::Stop
        } else {
            let t = Instant::now();
            let step = self.adapt(it, requirements, summary, &violations, &mut row, state)?;
            state.timing.adaptation += t.elapsed().as_secs_f64();
            step
        };
        if let Some(f) = &self.observer {
            f(&row);
        }
        state.rows.push(row);
        Ok(step)
    }

    /// Adapt: the advisor's proposal (the deterministic one when it fails), through the
    /// guardrails and the gamma floor.
    fn adapt(
        &self,
        it: u32,
        requirements: &Requirements,
        summary: &PlantSummary,
        violations: &[s2c_adapt::Violation],
        row: &mut IterationRecord,
        state: &mut LoopState,
    ) -> Result<Step> {
        let request = AdviceRequest {
            requirements,
            targets: &state.targets,
            violations,
            memory: &state.memory,
            iteration: it + 1,
            plant: summary,
        };
        let advice = match self.advisor.advise(&request) {
            Ok(a) => a,
            Err(e) => {
                // An advisor that fails is replaced by the deterministic one for this
                // step; the pipeline never fails because a model did.
                let mut a = HeuristicAdvisor::default().advise(&request)?;
                a.fallback = Some(format!("advisor {} failed: {e}", self.advisor.name()));
                a
            }
        };
        state.usage += advice.usage;
        row.proposer = Some(advice.proposer.clone());
        row.fallback = advice.fallback.clone();
        row.rationale = Some(advice.proposal.rationale.clone());
        row.lmi_solves += advice.probes.iter().map(|p| p.lmi_solves).sum::<u32>();
        row.probes = advice.probes;
        if let Some(stop) = advice.proposal.stop {
            row.stop = Some(stop);
            return Ok(Step::Stop);
        }
        // The advisor's own change limit, unless the deterministic fallback answered.
        let limit = if advice.fallback.is_none() {
            self.advisor.change_limit(it + 1)
        } else {
            None
        };
        let applied = if self.options.gamma_floor {
            apply_with_floor_within(
                &state.targets,
                &advice.proposal,
                requirements,
                violations,
                state.memory.last_feasible_gamma(),
                it + 1,
                limit,
            )?
        } else {
            apply_within(
                &state.targets,
                &advice.proposal,
                requirements,
                it + 1,
                limit,
            )?
        };
        let before = state.targets.history().len();
        row.target_changes = applied.targets.history()[before..].to_vec();
        row.relaxations = applied.relaxations.clone();
        row.guardrails = applied
            .clamped
            .iter()
            .cloned()
            .map(GuardrailDecision::Clamped)
            .chain(
                applied
                    .rejected
                    .iter()
                    .cloned()
                    .map(GuardrailDecision::Rejected),
            )
            .collect();
        state.targets = applied.targets;
        Ok(Step::Continue)
    }

    /// The report: the last design when it met everything, else memory's best.
    fn deliver(
        &self,
        state: LoopState,
        summary: &PlantSummary,
        requirements: RequirementsInfo,
    ) -> Result<DesignReport> {
        let plant = &self.plant;
        let LoopState {
            unstabilisable,
            targets,
            memory,
            rows,
            designs,
            usage,
            timing,
        } = state;
        let chosen = match memory.last() {
            Some(last) if last.meets_requirements() => Some(last),
            _ => memory.best().filter(|r| r.has_design()),
        };
        let chosen_iteration = chosen.map(|r| r.iteration);
        let mut designs = designs;
        let chosen_design = match chosen_iteration {
            Some(i) => match designs[i as usize].as_mut() {
                Some(v) => {
                    // Certificates for the delivered gain itself (docs/method.md §5a).
                    certify_gain(plant, &v.design, &mut v.report, &self.options.analysis)?;
                    Some(&*v)
                }
                None => None,
            },
            None => None,
        };
        let mut lmi_solves: u32 = rows.iter().map(|r| r.lmi_solves).sum();
        let requirements_met = match (chosen, chosen_design) {
            (Some(rec), Some(v)) => judge(
                &requirements.requirements,
                &rec.measurements,
                &v.report.bounds,
            ),
            (Some(rec), None) => judge(
                &requirements.requirements,
                &rec.measurements,
                &CertifiedBounds::default(),
            ),
            _ => Vec::new(),
        };
        let (controller, verification, poles) = match chosen_design {
            Some(v) => (
                Some(ControllerGain::of(&v.design)),
                Some(v.report.clone()),
                closed_loop_poles(plant, &v.design)?,
            ),
            None => (None, None, Vec::new()),
        };
        let outcome_reason = match unstabilisable {
            Some(m) => OutcomeReason::Unstabilisable {
                re: m.eigenvalue.re,
                im: m.eigenvalue.im,
                rank: m.rank,
                nx: m.nx,
            },
            None => classify(
                chosen,
                chosen_design.map(|v| &v.report),
                &requirements_met,
                !plant.time().is_continuous(),
                rows.len(),
            ),
        };
        let diagnosis = if self.options.diagnose
            && unstabilisable.is_none()
            && outcome_reason.outcome() != Outcome::Met
        {
            diagnose(
                plant,
                &requirements.requirements,
                &self.options,
                chosen_design.map(|v| &v.report),
            )?
        } else {
            None
        };
        lmi_solves += diagnosis.as_ref().map_or(0, |d| d.lmi_solves);
        Ok(DesignReport {
            lmi_solves,
            diagnosis,
            schema_version: s2c_json::SCHEMA_VERSION,
            version: env!("CARGO_PKG_VERSION").to_string(),
            plant: plant_info(plant, summary),
            gamma_floor: self.options.gamma_floor,
            discrete_method: (!plant.time().is_continuous())
                .then_some(self.options.synthesis.discrete_method),
            final_targets: TargetsUsed::of(&targets),
            iterations: rows,
            outcome: outcome_reason.outcome(),
            outcome_reason,
            chosen_iteration,
            requirements_met,
            relaxations: targets.relaxations().to_vec(),
            certified: verification.as_ref().is_some_and(|v| v.certified),
            certified_image: verification.as_ref().is_some_and(|v| v.certified_image),
            controller,
            verification,
            poles,
            usage,
            timing,
            requirements,
        })
    }
}

/// Why the loop ends as it does, for the delivered record and its verification.
fn classify(
    chosen: Option<&DesignRecord>,
    verification: Option<&VerificationReport>,
    judged: &[Judgement],
    discrete: bool,
    iterations: usize,
) -> OutcomeReason {
    let (Some(rec), Some(v)) = (chosen, verification) else {
        return OutcomeReason::NoDesign { iterations };
    };
    if rec.measurements.is_unstable() {
        return OutcomeReason::NoStabilisingDesign { iterations };
    }
    if !rec.violations.is_empty() {
        return OutcomeReason::BestEffort {
            iteration: rec.iteration,
            violated: rec.violations.iter().map(|v| v.metric).collect(),
        };
    }
    // `met` needs H∞ and decay certified for this gain (docs/method.md §5a).
    let uncertified: Vec<RequirementKind> = judged
        .iter()
        .filter(|j| {
            matches!(
                j.requirement,
                RequirementKind::HInfinityNorm | RequirementKind::DecayRate
            ) && j.verdict != Verdict::MetCertified
        })
        .map(|j| j.requirement)
        .collect();
    if uncertified.is_empty() {
        OutcomeReason::Met {
            iteration: rec.iteration,
            tustin_image_only: discrete && !v.certified,
        }
    } else {
        OutcomeReason::NotCertified {
            iteration: rec.iteration,
            requirements: uncertified,
            reason: v.certificate.reason.clone().unwrap_or_default(),
        }
    }
}

/// The LMI constraints of one iteration: what the design targets ask for.
pub fn constraints_of(t: &DesignTargets) -> HinfConstraints {
    HinfConstraints {
        gamma_max: t.gamma_target(),
        gamma_min: (t.gamma_min() > 0.0).then(|| t.gamma_min()),
        decay_rate: (t.alpha() > 0.0).then(|| t.alpha()),
        x_min_eig: t.x_min_eig(),
        x_max_eig: t.condition_bound().map(|k| k * t.x_min_eig()),
        ..HinfConstraints::default()
    }
}

pub(crate) fn status_of(s: SolveStatus) -> SynthesisStatus {
    match s {
        SolveStatus::Optimal => SynthesisStatus::Optimal,
        SolveStatus::AlmostOptimal => SynthesisStatus::Inaccurate,
        SolveStatus::PrimalInfeasible => SynthesisStatus::Infeasible,
        _ => SynthesisStatus::Failed,
    }
}

/// What the check sees of one measured iteration: [`measurements`] of its verification,
/// or a failed synthesis (a design whose verification failed counts as failed).
pub(crate) fn measurements_of(
    status: SynthesisStatus,
    verified: Option<&Verified>,
) -> Measurements {
    match verified {
        Some(v) => measurements(status, &v.report),
        None => Measurements::failed(match status {
            SynthesisStatus::Optimal | SynthesisStatus::Inaccurate => SynthesisStatus::Failed,
            s => s,
        }),
    }
}

/// What the check sees of a verified design: for a discrete plant, the discrete loop
/// (docs/method.md §3), with `ln ρ / T` in place of max Re λ.
pub fn measurements(status: SynthesisStatus, r: &VerificationReport) -> Measurements {
    let mut m = match &r.discrete {
        Some(d) => loop_measurements(
            d.stable,
            -d.decay_rate,
            d.hinf_tzw,
            d.hinf_disturbance,
            &d.monte_carlo,
        ),
        None => loop_measurements(
            r.stable,
            r.max_re_eig,
            r.hinf_tzw,
            r.hinf_disturbance,
            &r.monte_carlo,
        ),
    };
    m.synthesis = status;
    m.gamma = r.gamma_certified.unwrap_or(r.gamma);
    m
}

/// Measurements of a loop from its stability, norms and Monte Carlo report, with
/// γ = ‖T_zw‖∞ (the level of a design without an LMI certificate).
pub fn loop_measurements(
    stable: bool,
    max_re_eig: f64,
    hinf_tzw: f64,
    hinf_disturbance: f64,
    mc: &MonteCarloReport,
) -> Measurements {
    Measurements {
        synthesis: SynthesisStatus::Optimal,
        stable,
        max_re_eig,
        gamma: hinf_tzw,
        hinf_tzw,
        hinf_disturbance,
        settling_time_worst: mc.settling_time.max.unwrap_or(f64::INFINITY),
        settling_time_median: mc.settling_time.median.unwrap_or(f64::INFINITY),
        overshoot_worst: mc.overshoot.max,
        overshoot_median: mc.overshoot.median,
        not_settled: mc.settling_time.not_settled,
    }
}

fn iteration_row(
    it: u32,
    targets: &DesignTargets,
    m: &Measurements,
    failure: Option<Failure>,
    v: Option<&Verified>,
) -> IterationRecord {
    let some = |x: f64| v.map(|_| x);
    IterationRecord {
        iteration: it,
        targets: TargetsUsed::of(targets),
        synthesis: m.synthesis,
        failure,
        note: None,
        gamma: v.map(|v| v.report.gamma),
        gamma_certified: v.and_then(|v| v.report.gamma_certified),
        decay_rate: some(-m.max_re_eig),
        max_re_eig: some(m.max_re_eig),
        spectral_radius: v.and_then(|v| v.report.discrete.as_ref().map(|d| d.spectral_radius)),
        hinf_disturbance: some(m.hinf_disturbance),
        hinf_tzw: some(m.hinf_tzw),
        overshoot_worst: some(m.overshoot_worst),
        settling_worst: v.and_then(|_| {
            m.settling_time_worst
                .is_finite()
                .then_some(m.settling_time_worst)
        }),
        not_settled: m.not_settled,
        certified: v.is_some_and(|v| v.report.certified),
        certified_image: v.is_some_and(|v| v.report.certified_image),
        violations: Vec::new(),
        proposer: None,
        fallback: None,
        rationale: None,
        target_changes: Vec::new(),
        relaxations: Vec::new(),
        guardrails: Vec::new(),
        stop: None,
        synthesis_seconds: 0.0,
        verification_seconds: 0.0,
        lmi_solves: 0,
        probes: Vec::new(),
        synthesis_method: v.map(|v| v.design.method),
        synthesis_method_note: v.and_then(|v| v.design.method_note.clone()),
    }
}

/// The summary the agents see of a plant.
///
/// # Errors
/// [`DesignError::Lti`] when the eigenvalues cannot be computed.
pub fn plant_summary(plant: &Plant) -> Result<PlantSummary> {
    let d = plant.dims();
    let abscissa = -plant.decay_rate()?;
    Ok(PlantSummary {
        name: plant.name().to_string(),
        nx: d.nx,
        nu: d.nu,
        nw: d.nw,
        nz: d.nz,
        discrete_ts: plant.time().sample_time(),
        open_loop_stable: abscissa < 0.0,
        spectral_abscissa: abscissa,
    })
}

fn plant_info(plant: &Plant, s: &PlantSummary) -> PlantInfo {
    let d = plant.dims();
    PlantInfo {
        name: s.name.clone(),
        nx: d.nx,
        nu: d.nu,
        nw: d.nw,
        nz: d.nz,
        ny: d.ny,
        sample_time: s.discrete_ts,
        open_loop_abscissa: s.spectral_abscissa,
        hash: s2c_codegen::plant_hash(plant.to_json_string().as_bytes()),
    }
}

/// The poles of the delivered loop: A + B K on the synthesis plant, or A_d + B_d K_d for
/// a discrete plant, sorted by real then imaginary part.
pub(crate) fn closed_loop_poles(plant: &Plant, d: &StateFeedbackDesign) -> Result<Vec<Pole>> {
    let cl = match &d.discrete {
        Some(g) => plant.closed_loop(g.k_d.as_ref())?,
        None => d.synthesis_plant.closed_loop(d.k.as_ref())?,
    };
    let mut p: Vec<Pole> = cl
        .poles()?
        .into_iter()
        .map(|z| Pole { re: z.re, im: z.im })
        .collect();
    p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(p)
}

/// Solv: the LMI with the targets' constraints and the caller's settings, re-solved
/// without γ ≤ γ_target when that bound alone makes it infeasible (an option).
pub(crate) fn synthesise(
    plant: &Plant,
    options: &DesignerOptions,
    targets: &DesignTargets,
) -> Synthesised {
    let opts = HinfOptions {
        constraints: constraints_of(targets),
        settings: options.synthesis.clone(),
    };
    let synthesis = hinf_state_feedback(plant, &opts);
    let mut solves = solves_of(&synthesis);
    if let (true, Ok(Synthesis::NoDesign(info)), Some(g)) = (
        options.resolve_without_gamma_bound,
        &synthesis,
        opts.constraints.gamma_max,
    ) {
        if info.status == SolveStatus::PrimalInfeasible {
            // γ_target is a design target: when no γ ≤ γ_target exists in this
            // decay region, the best γ there still gives a design to measure.
            let mut free = opts.clone();
            free.constraints.gamma_max = None;
            let retry = hinf_state_feedback(plant, &free);
            solves += solves_of(&retry);
            if let Ok(Synthesis::Design(d)) = &retry {
                let note = SynthesisNote::ResolvedWithoutGammaBound {
                    gamma_target: g,
                    gamma: d.gamma,
                };
                return Synthesised {
                    synthesis: retry,
                    note: Some(note),
                    solves,
                };
            }
        }
    }
    Synthesised {
        synthesis,
        note: None,
        solves,
    }
}

/// Conic solves behind one call of `hinf_state_feedback`.
fn solves_of(s: &s2c_lmi::Result<Synthesis>) -> u32 {
    match s {
        Ok(Synthesis::Design(d)) => 1 + d.refinements + d.recentrings,
        Ok(Synthesis::NoDesign(_)) => 1,
        Err(_) => 0,
    }
}

/// Tester: the independent verification of a design (or why there is none).
pub(crate) fn measure(
    plant: &Plant,
    options: &DesignerOptions,
    synthesis: s2c_lmi::Result<Synthesis>,
    requirements: &Requirements,
) -> Measured {
    let verify_opts = VerifyOptions {
        hinf: options.hinf,
        monte_carlo: options.monte_carlo,
        settling_requirement: requirements.settling_time().map(|r| r.target()),
    };
    match synthesis {
        Err(e) => Measured {
            status: SynthesisStatus::Failed,
            failure: Some(Failure::Synthesis {
                message: e.to_string(),
            }),
            verified: None,
        },
        Ok(Synthesis::NoDesign(info)) => Measured {
            status: status_of(info.status),
            failure: Some(Failure::Solver {
                status: info.status,
            }),
            verified: None,
        },
        Ok(Synthesis::Design(design)) => {
            let status = status_of(design.solve.status);
            match verify_design(plant, &design, &verify_opts) {
                Ok(report) => Measured {
                    status,
                    failure: None,
                    verified: Some(Verified { design, report }),
                },
                Err(e) => Measured {
                    status: SynthesisStatus::Failed,
                    failure: Some(Failure::Verification {
                        message: e.to_string(),
                    }),
                    verified: None,
                },
            }
        }
    }
}
