//! The S2C design loop (method.md §5, the paper's Algorithm "S2C Iterative Design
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
//! If no iteration meets the requirements, the best design in memory is delivered
//! (fewest violations, then lowest γ) and the outcome is `best-effort`. A synthesis that
//! fails is measured as a critical violation and goes to adaptation, never to an error.
//! A discrete plant is designed on its Tustin image; its metrics are taken on the loop
//! that K_d closes (method.md §3).
//!
//! ```
//! use s2c::Designer;
//! let report = Designer::builder()
//!     .compleib("NN4")
//!     .requirements_text("H-infinity norm below 2.5; settling time under 4 s")
//!     .build()?
//!     .run()?;
//! assert!(report.controller.is_some());
//! # Ok::<(), s2c::DesignError>(())
//! ```
//!
//! # References
//! - method.md §3–§5 of this project.
//! - S2C paper (`s2c-paper.tex`), Algorithm "S2C Iterative Design Pipeline" and
//!   Algorithm "Gamma-Floor Guardrail Update".

use std::time::Instant;

use s2c_adapt::{
    apply, apply_with_floor, check, DesignMemory, DesignRecord, DesignTargets, Measurements,
    Requirements, StopReason, SynthesisStatus,
};
use s2c_agent::{
    AdviceRequest, DesignAdvisor, HeuristicAdvisor, PlantSummary, RuleBasedInterpreter,
    SpecInterpreter, Usage,
};
use s2c_lmi::{hinf_state_feedback, HinfOptions, SolveStatus, StateFeedbackDesign, Synthesis};
use s2c_lti::{Plant, TimeDomain};
use s2c_verify::{
    verify_design, HinfNormOptions, MonteCarloOptions, VerificationReport, VerifyOptions,
};

use crate::error::{DesignError, Result};
use crate::report::{
    ControllerGain, DesignReport, IterationRecord, Outcome, PlantInfo, Pole, RequirementStatus,
    RequirementsInfo, StageTimes, TargetsUsed,
};

/// Options of the loop; `Default` is the paper's setting.
#[derive(Debug, Clone)]
pub struct DesignerOptions {
    /// N_max, the number of syntheses at most (10).
    pub max_iterations: u32,
    /// Apply the gamma floor of method.md §5 after each adaptation (on).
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
    /// Synthesis options. The loop overwrites `gamma_max`, `gamma_min`, `decay_rate`,
    /// `x_min_eig` and `x_max_eig` with the design targets of each iteration; the rest (margin,
    /// refinements, D11, solver settings) is used as given.
    pub synthesis: HinfOptions,
}

impl Default for DesignerOptions {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            gamma_floor: true,
            resolve_without_gamma_bound: true,
            monte_carlo: MonteCarloOptions::default(),
            hinf: HinfNormOptions::default(),
            synthesis: HinfOptions::default(),
        }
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

/// Builder of a [`Designer`].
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
    pub fn plant(mut self, plant: Plant) -> Self {
        self.plant = Some(PlantInput::Plant(Box::new(plant)));
        self
    }

    /// A plant of the bundled COMPleib catalogue, by name (checked in [`Self::build`]).
    pub fn compleib(mut self, name: &str) -> Self {
        self.plant = Some(PlantInput::Catalogue(name.to_string()));
        self
    }

    /// Requirements as plain text, read by the interpreter.
    pub fn requirements_text(mut self, text: impl Into<String>) -> Self {
        self.requirements = Some(RequirementsInput::Text(text.into()));
        self
    }

    /// Requirements already in structured form (no interpreter is used).
    pub fn requirements(mut self, requirements: Requirements) -> Self {
        self.requirements = Some(RequirementsInput::Given(requirements));
        self
    }

    /// The SpecInt role ([`RuleBasedInterpreter`] by default).
    pub fn interpreter(mut self, interpreter: impl SpecInterpreter + 'static) -> Self {
        self.interpreter = Some(Box::new(interpreter));
        self
    }

    /// The Adapt role ([`HeuristicAdvisor`] by default).
    pub fn advisor(mut self, advisor: impl DesignAdvisor + 'static) -> Self {
        self.advisor = Some(Box::new(advisor));
        self
    }

    /// All options at once.
    pub fn options(mut self, options: DesignerOptions) -> Self {
        self.options = options;
        self
    }

    /// N_max (10).
    pub fn max_iterations(mut self, n: u32) -> Self {
        self.options.max_iterations = n;
        self
    }

    /// Enables or disables the gamma floor (enabled).
    pub fn gamma_floor(mut self, on: bool) -> Self {
        self.options.gamma_floor = on;
        self
    }

    /// A callback for each finished iteration.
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
        let n = self.options.max_iterations;
        if !(1..=1000).contains(&n) {
            return Err(DesignError::InvalidOption {
                field: "max_iterations",
                value: n.to_string(),
                reason: "must be between 1 and 1000",
            });
        }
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
struct Verified {
    design: StateFeedbackDesign,
    report: VerificationReport,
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
        let mut timing = StageTimes::default();
        let mut usage = Usage::default();
        let plant = &self.plant;
        let discrete = matches!(plant.time(), TimeDomain::Discrete { .. });
        if discrete {
            s2c_lmi::synthesis::synthesis_plant(plant).map_err(|source| {
                DesignError::Discretisation {
                    plant: plant.name().to_string(),
                    source,
                }
            })?;
        }
        let summary = plant_summary(plant)?;

        let t = Instant::now();
        let requirements_info = match &self.requirements {
            RequirementsInput::Given(r) => RequirementsInfo {
                text: None,
                provenance: "given".into(),
                fallback: None,
                raw_reply: None,
                requirements: r.clone(),
            },
            RequirementsInput::Text(text) => {
                let i = self.interpreter.interpret(text, &summary)?;
                usage += i.usage;
                RequirementsInfo {
                    text: Some(text.clone()),
                    provenance: i.provenance.to_string(),
                    fallback: i.fallback,
                    raw_reply: i.raw_reply,
                    requirements: i.requirements,
                }
            }
        };
        timing.interpret = t.elapsed().as_secs_f64();
        let requirements = &requirements_info.requirements;
        let verify_opts = VerifyOptions {
            hinf: self.options.hinf,
            monte_carlo: self.options.monte_carlo,
            settling_requirement: requirements.settling_time().map(|r| r.target()),
        };

        let mut targets = DesignTargets::from_requirements(requirements);
        let mut memory = DesignMemory::new();
        let mut rows: Vec<IterationRecord> = Vec::new();
        let mut designs: Vec<Option<Verified>> = Vec::new();
        let heuristic = HeuristicAdvisor::default();

        for it in 0..self.options.max_iterations {
            // Synthesis.
            let t = Instant::now();
            let opts = synthesis_options(&self.options.synthesis, &targets);
            let mut synthesis = hinf_state_feedback(plant, &opts);
            let mut note = None;
            if self.options.resolve_without_gamma_bound {
                if let (Ok(Synthesis::NoDesign(info)), Some(g)) = (&synthesis, opts.gamma_max) {
                    if info.status == SolveStatus::PrimalInfeasible {
                        // γ_target is a design target: when no γ ≤ γ_target exists in this
                        // decay region, the best γ there still gives a design to measure.
                        let free = HinfOptions {
                            gamma_max: None,
                            ..opts.clone()
                        };
                        let retry = hinf_state_feedback(plant, &free);
                        if let Ok(Synthesis::Design(d)) = &retry {
                            note = Some(format!(
                                "no γ ≤ γ_target = {g} in this decay region; re-solved without the bound (γ = {:.6})",
                                d.gamma
                            ));
                            synthesis = retry;
                        }
                    }
                }
            }
            let synthesis_seconds = t.elapsed().as_secs_f64();
            timing.synthesis += synthesis_seconds;

            // Verification.
            let t = Instant::now();
            let (status, failure, verified) = match synthesis {
                Err(e) => (SynthesisStatus::Failed, Some(e.to_string()), None),
                Ok(Synthesis::NoDesign(info)) => (
                    status_of(info.status),
                    Some(format!("solver status {:?}", info.status)),
                    None,
                ),
                Ok(Synthesis::Design(design)) => {
                    let status = status_of(design.solve.status);
                    match verify_design(plant, &design, &verify_opts) {
                        Ok(report) => (status, None, Some(Verified { design, report })),
                        Err(e) => (
                            SynthesisStatus::Failed,
                            Some(format!("verification failed: {e}")),
                            None,
                        ),
                    }
                }
            };
            let verification_seconds = t.elapsed().as_secs_f64();
            timing.verification += verification_seconds;

            let m = match &verified {
                Some(v) => measurements(status, &v.report),
                None => Measurements::failed(match status {
                    SynthesisStatus::Optimal | SynthesisStatus::Inaccurate => {
                        SynthesisStatus::Failed
                    }
                    s => s,
                }),
            };
            let violations = check(requirements, &m);
            memory.push(DesignRecord::checked(
                it,
                targets.clone(),
                m.clone(),
                requirements,
            ))?;
            let mut row = iteration_row(it, &targets, &m, failure, verified.as_ref());
            row.note = note;
            row.synthesis_seconds = synthesis_seconds;
            row.verification_seconds = verification_seconds;
            row.violations = violations.clone();
            designs.push(verified);

            if violations.is_empty() {
                row.stop = Some(StopReason::RequirementsMet);
                self.finish_row(&mut rows, row);
                break;
            }
            if it + 1 == self.options.max_iterations {
                row.stop = Some(StopReason::IterationLimit);
                self.finish_row(&mut rows, row);
                break;
            }

            // Adaptation.
            let t = Instant::now();
            let request = AdviceRequest {
                requirements,
                targets: &targets,
                violations: &violations,
                memory: &memory,
                iteration: it + 1,
                plant: &summary,
            };
            let advice = match self.advisor.advise(&request) {
                Ok(a) => a,
                Err(e) => {
                    // An advisor that fails is replaced by the deterministic one for
                    // this step; the pipeline never fails because a model did.
                    let mut a = heuristic.advise(&request)?;
                    a.fallback = Some(format!("advisor {} failed: {e}", self.advisor.name()));
                    a
                }
            };
            usage += advice.usage;
            row.proposer = Some(advice.proposer.to_string());
            row.fallback = advice.fallback.clone();
            row.rationale = Some(advice.proposal.rationale.clone());
            if let Some(stop) = advice.proposal.stop {
                row.stop = Some(stop);
                timing.adaptation += t.elapsed().as_secs_f64();
                self.finish_row(&mut rows, row);
                break;
            }
            let applied = if self.options.gamma_floor {
                apply_with_floor(
                    &targets,
                    &advice.proposal,
                    requirements,
                    &violations,
                    memory.last_feasible_gamma(),
                    it + 1,
                )?
            } else {
                apply(&targets, &advice.proposal, requirements, it + 1)?
            };
            let before = targets.history().len();
            row.target_changes = applied.targets.history()[before..].to_vec();
            row.relaxations = applied.relaxations.clone();
            row.guardrails = applied
                .clamped
                .iter()
                .map(|c| format!("clamped to {} ({})", c.applied, c.rule.as_str()))
                .chain(
                    applied
                        .rejected
                        .iter()
                        .map(|r| format!("rejected ({}): {}", r.rule.as_str(), r.detail)),
                )
                .collect();
            targets = applied.targets;
            timing.adaptation += t.elapsed().as_secs_f64();
            self.finish_row(&mut rows, row);
        }

        // The delivered design: the last one when it met everything, else memory's best.
        let last = memory.last().expect("the loop runs at least once");
        let chosen = if last.meets_requirements() {
            Some(last)
        } else {
            memory.best().filter(|r| r.has_design())
        };
        let chosen_iteration = chosen.map(|r| r.iteration);
        let chosen_design = chosen_iteration.and_then(|i| designs[i as usize].as_ref());

        let (outcome, outcome_reason) = match (chosen, chosen_design) {
            (Some(rec), Some(v)) => {
                let cert_ok = v.report.certified || (discrete && v.report.certified_image);
                let stable = !rec.measurements.is_unstable();
                if !stable {
                    (
                        Outcome::Failed,
                        format!("no stabilising design in {} iterations", rows.len()),
                    )
                } else if rec.violations.is_empty() && cert_ok {
                    (
                        Outcome::Met,
                        format!(
                            "iteration {} meets every original requirement and {}",
                            rec.iteration,
                            if discrete {
                                "the certificate of its Tustin image holds (the discrete loop is verified, not certified)"
                            } else {
                                "its certificate check passed"
                            }
                        ),
                    )
                } else if rec.violations.is_empty() {
                    (
                        Outcome::BestEffort,
                        format!(
                            "iteration {} meets the requirements but its certificate check failed: {}",
                            rec.iteration,
                            v.report.certificate.reason.clone().unwrap_or_default()
                        ),
                    )
                } else {
                    (
                        Outcome::BestEffort,
                        format!(
                            "no iteration met every requirement; delivering the best design (iteration {}, {} violation(s): {})",
                            rec.iteration,
                            rec.violations.len(),
                            rec.violations
                                .iter()
                                .map(|v| v.metric.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                }
            }
            _ => (
                Outcome::Failed,
                format!(
                    "no synthesis produced a design in {} iterations",
                    rows.len()
                ),
            ),
        };

        let requirements_met = match chosen {
            Some(rec) => requirements
                .iter()
                .map(|q| {
                    let measured = rec.measurements.value_of(q.kind());
                    RequirementStatus {
                        requirement: q.kind(),
                        target: q.target(),
                        slack: q.slack(),
                        measured,
                        met: q.excess(measured) <= 0.0,
                    }
                })
                .collect(),
            None => Vec::new(),
        };
        let (controller, verification, poles) = match chosen_design {
            Some(v) => {
                let poles = closed_loop_poles(plant, &v.design)?;
                (
                    Some(ControllerGain {
                        k: rows_of(v.design.k.as_ref()),
                        k_d: v.design.discrete.as_ref().map(|d| rows_of(d.k_d.as_ref())),
                        sample_time: v.design.discrete.as_ref().map(|d| d.ts),
                    }),
                    Some(v.report.clone()),
                    poles,
                )
            }
            None => (None, None, Vec::new()),
        };
        timing.total = t_run.elapsed().as_secs_f64();
        Ok(DesignReport {
            version: env!("CARGO_PKG_VERSION").to_string(),
            plant: plant_info(plant, &summary),
            gamma_floor: self.options.gamma_floor,
            final_targets: TargetsUsed::of(&targets),
            iterations: rows,
            outcome,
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
            requirements: requirements_info,
        })
    }

    fn finish_row(&self, rows: &mut Vec<IterationRecord>, row: IterationRecord) {
        if let Some(f) = &self.observer {
            f(&row);
        }
        rows.push(row);
    }
}

/// The synthesis options of one iteration: the base options with the design targets.
pub fn synthesis_options(base: &HinfOptions, t: &DesignTargets) -> HinfOptions {
    let mut o = base.clone();
    o.gamma_max = t.gamma_target();
    o.gamma_min = (t.gamma_min() > 0.0).then(|| t.gamma_min());
    o.decay_rate = (t.alpha() > 0.0).then(|| t.alpha());
    o.x_min_eig = t.x_min_eig();
    o.x_max_eig = t.condition_bound().map(|k| k * t.x_min_eig());
    o
}

fn status_of(s: SolveStatus) -> SynthesisStatus {
    match s {
        SolveStatus::Optimal => SynthesisStatus::Optimal,
        SolveStatus::AlmostOptimal => SynthesisStatus::Inaccurate,
        SolveStatus::PrimalInfeasible => SynthesisStatus::Infeasible,
        _ => SynthesisStatus::Failed,
    }
}

/// What the check sees of a verified design: for a discrete plant, the discrete loop
/// (method.md §3), with `ln ρ / T` in place of max Re λ.
pub fn measurements(status: SynthesisStatus, r: &VerificationReport) -> Measurements {
    let (stable, max_re_eig, hinf_tzw, hinf_disturbance, mc) = match &r.discrete {
        Some(d) => (
            d.stable,
            d.spectral_radius.ln() / d.ts,
            d.hinf_tzw,
            d.hinf_disturbance,
            &d.monte_carlo,
        ),
        None => (
            r.stable,
            r.max_re_eig,
            r.hinf_tzw,
            r.hinf_disturbance,
            &r.monte_carlo,
        ),
    };
    let mut m = loop_measurements(stable, max_re_eig, hinf_tzw, hinf_disturbance, mc);
    m.synthesis = status;
    m.gamma = r.gamma_certified.unwrap_or(r.gamma);
    m
}

/// Measurements of a loop from its stability, norms and Monte Carlo report, with
/// γ = ‖T_zw‖∞ (the level of a design without an LMI certificate).
pub(crate) fn loop_measurements(
    stable: bool,
    max_re_eig: f64,
    hinf_tzw: f64,
    hinf_disturbance: f64,
    mc: &s2c_verify::MonteCarloReport,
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
    failure: Option<String>,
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
    }
}

/// The summary the agents see of a plant.
///
/// # Errors
/// [`DesignError::Lti`] when the eigenvalues cannot be computed.
pub fn plant_summary(plant: &Plant) -> Result<PlantSummary> {
    let d = plant.dims();
    let ts = plant.time().sample_time();
    let abscissa = match ts {
        Some(ts) => plant.spectral_radius()?.ln() / ts,
        None => plant.spectral_abscissa()?,
    };
    Ok(PlantSummary {
        name: plant.name().to_string(),
        nx: d.nx,
        nu: d.nu,
        nw: d.nw,
        nz: d.nz,
        discrete_ts: ts,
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

fn rows_of(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn closed_loop_poles(plant: &Plant, d: &StateFeedbackDesign) -> Result<Vec<Pole>> {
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
