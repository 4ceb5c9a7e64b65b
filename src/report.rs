//! The design report: what the loop was asked, what it did at each iteration, and what
//! it delivers (method.md §4–§5; the paper's NN1 iteration table).
//!
//! A report is plain data (serde) and renders to Markdown with
//! [`DesignReport::to_markdown`]. Its numbers come from the verification crate, never
//! from the solver alone: `certified` is the verdict of the independent re-check.
//!
//! # References
//! - method.md §3 (what a discrete design certifies), §4 (verification), §5 (the loop).
//! - S2C paper (`s2c-paper.tex`), Appendix "NN1 Showcase", table of iterations.

use std::fmt::Write as _;

use s2c_adapt::{
    DesignTargets, Relaxation, RequirementKind, Requirements, StopReason, SynthesisStatus,
    TargetChange, Violation,
};
use s2c_agent::Usage;
use s2c_verify::VerificationReport;
use serde::Serialize;

/// How the loop ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    pub sample_time: Option<f64>,
    /// Open-loop spectral abscissa (continuous) or `ln ρ / T` (discrete).
    pub open_loop_abscissa: f64,
    /// SHA-256 of the plant's JSON text.
    pub hash: String,
}

/// Where the requirements came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementsInfo {
    /// The text the user gave, if any.
    pub text: Option<String>,
    /// `rule-based`, `llm:<model>` or `given` (passed as [`Requirements`]).
    pub provenance: String,
    /// Why an LLM's reading was not used.
    pub fallback: Option<String>,
    /// The model's raw reply.
    pub raw_reply: Option<String>,
    /// The requirements, as read: the fixed reference of every check.
    pub requirements: Requirements,
}

/// The design targets used by one synthesis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TargetsUsed {
    /// γ upper bound (`None`: free).
    pub gamma_target: Option<f64>,
    /// γ floor (0: none).
    pub gamma_min: f64,
    /// Decay rate of the LMI region (0: none).
    pub alpha: f64,
    /// `X ⪰ x_min_eig I`.
    pub x_min_eig: f64,
    /// Bound κ on cond(X) (`None`: none).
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationRecord {
    /// Iteration number, from 0.
    pub iteration: u32,
    /// Targets of this synthesis.
    pub targets: TargetsUsed,
    /// Outcome of the synthesis.
    pub synthesis: SynthesisStatus,
    /// Why the synthesis or verification failed, if it did.
    pub failure: Option<String>,
    /// What the synthesis step did beyond the plain solve (a re-solve without the γ
    /// bound), if anything.
    pub note: Option<String>,
    /// The LMI's γ.
    pub gamma: Option<f64>,
    /// The certified level γ_c.
    pub gamma_certified: Option<f64>,
    /// The loop's decay rate (continuous: −max Re λ; discrete: −ln ρ / T).
    pub decay_rate: Option<f64>,
    /// max Re λ(A + B K); for a discrete plant ln ρ / T of the loop K_d closes.
    pub max_re_eig: Option<f64>,
    /// Spectral radius of the discrete loop, for a discrete plant.
    pub spectral_radius: Option<f64>,
    /// ‖H_cl‖∞ = ‖C1 (sI − A_cl)⁻¹ B1‖∞ (discrete-time norm for a discrete plant).
    pub hinf_disturbance: Option<f64>,
    /// Recomputed ‖T_zw‖∞ (the discrete-time norm of the K_d loop for a discrete plant).
    pub hinf_tzw: Option<f64>,
    /// Worst Monte Carlo overshoot (fraction).
    pub overshoot_worst: Option<f64>,
    /// Worst Monte Carlo settling time, s (`None` with `not_settled > 0`).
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
    pub proposer: Option<String>,
    /// Why an LLM proposal was not used.
    pub fallback: Option<String>,
    /// The proposer's rationale.
    pub rationale: Option<String>,
    /// Target changes applied after this iteration, with their reasons.
    pub target_changes: Vec<TargetChange>,
    /// Requirement relaxations applied after this iteration.
    pub relaxations: Vec<Relaxation>,
    /// Guardrail decisions (clamped or rejected updates), as text.
    pub guardrails: Vec<String>,
    /// Why the loop stopped after this iteration, if it did.
    pub stop: Option<StopReason>,
    /// Wall time of synthesis, s.
    pub synthesis_seconds: f64,
    /// Wall time of verification, s.
    pub verification_seconds: f64,
}

/// Whether one original requirement is met by the delivered design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementStatus {
    /// Which requirement.
    pub requirement: RequirementKind,
    /// The user's target.
    pub target: f64,
    /// The user's slack.
    pub slack: f64,
    /// What the delivered design measures (∞ for a trial that never settled).
    pub measured: f64,
    /// Met within the slack.
    pub met: bool,
}

/// The delivered gain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerGain {
    /// K (n_u × n_x), u = K x, on the synthesis plant (the Tustin image when discrete).
    pub k: Vec<Vec<f64>>,
    /// K_d for the discrete plant, u[k] = K_d x[k].
    pub k_d: Option<Vec<Vec<f64>>>,
    /// Sample time of K_d.
    pub sample_time: Option<f64>,
}

/// A closed-loop pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// Wall time per stage, s.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Reading the requirements.
    pub interpret: f64,
    /// All syntheses.
    pub synthesis: f64,
    /// All verifications.
    pub verification: f64,
    /// All adaptation steps.
    pub adaptation: f64,
    /// The whole run.
    pub total: f64,
}

/// Everything a run of [`crate::Designer`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// Version of s2c that made the report.
    pub version: String,
    /// The plant.
    pub plant: PlantInfo,
    /// The requirements and their provenance.
    pub requirements: RequirementsInfo,
    /// The gamma floor was enabled.
    pub gamma_floor: bool,
    /// The design targets at the end of the loop.
    pub final_targets: TargetsUsed,
    /// One row per iteration.
    pub iterations: Vec<IterationRecord>,
    /// How the loop ended.
    pub outcome: Outcome,
    /// Why, in a sentence.
    pub outcome_reason: String,
    /// The iteration whose design is delivered.
    pub chosen_iteration: Option<u32>,
    /// Each original requirement against the delivered design.
    pub requirements_met: Vec<RequirementStatus>,
    /// Every relaxation of a requirement, with old and new values. The checks above
    /// are always against the original values.
    pub relaxations: Vec<Relaxation>,
    /// The delivered gain.
    pub controller: Option<ControllerGain>,
    /// The independent verification of the delivered design (certificate included).
    pub verification: Option<VerificationReport>,
    /// The delivered design is certified for the user's plant (always false for a
    /// discrete plant designed through Tustin; see `certified_image`).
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

fn num(x: Option<f64>) -> String {
    match x {
        None => "—".into(),
        Some(v) if v.is_infinite() => "∞".into(),
        Some(v) if v.is_nan() => "NaN".into(),
        Some(v) => sig4(v),
    }
}

/// Up to four significant digits, the precision of the paper's tables.
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

fn mat_text(m: &[Vec<f64>]) -> String {
    m.iter()
        .map(|r| {
            r.iter()
                .map(|v| format!("{v:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect::<Vec<_>>()
        .join("; ")
}

impl DesignReport {
    /// The report as Markdown: inputs, the iteration table, the outcome, the gain and its
    /// certificate.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let p = &self.plant;
        let _ = writeln!(s, "# s2c design report: {}\n", p.name);
        let _ = writeln!(
            s,
            "Plant {}: n_x = {}, n_u = {}, n_w = {}, n_z = {}, {}; hash {}.\n",
            p.name,
            p.nx,
            p.nu,
            p.nw,
            p.nz,
            match p.sample_time {
                Some(ts) => format!("discrete, T = {ts} s (designed on its Tustin image)"),
                None => "continuous".into(),
            },
            &p.hash[..p.hash.len().min(16)]
        );
        let r = &self.requirements;
        if let Some(t) = &r.text {
            let _ = writeln!(s, "Requirements text: \"{t}\"\n");
        }
        let _ = writeln!(
            s,
            "Read by: {}{}\n",
            r.provenance,
            r.fallback
                .as_ref()
                .map(|f| format!(" (fallback: {f})"))
                .unwrap_or_default()
        );
        let _ = writeln!(s, "| requirement | target | slack | priority |");
        let _ = writeln!(s, "|---|---|---|---|");
        for q in r.requirements.iter() {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                q.kind().name(),
                sig4(q.target()),
                sig4(q.slack()),
                q.priority().as_str()
            );
        }
        let _ = writeln!(s, "\n## Iterations\n");
        let _ = writeln!(
            s,
            "| it | γ_target | γ_min | α | κ | γ | γ_c | max Re λ | ‖H_cl‖∞ | OS worst | T_s worst | cert | violations | next | changes |"
        );
        let _ = writeln!(
            s,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for it in &self.iterations {
            let viol = if it.violations.is_empty() {
                "none".to_string()
            } else {
                it.violations
                    .iter()
                    .map(|v| format!("{} ({})", v.metric.as_str(), v.severity.as_str()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let ts = if it.not_settled > 0 {
                format!("not settled ({})", it.not_settled)
            } else {
                num(it.settling_worst)
            };
            let next = match (&it.proposer, &it.fallback, it.stop) {
                (_, _, Some(stop)) => format!("stop: {stop:?}"),
                (Some(p), Some(f), _) => format!("{p} (fallback: {f})"),
                (Some(p), None, _) => p.clone(),
                (None, _, _) => "—".into(),
            };
            let changes = it
                .target_changes
                .iter()
                .map(|c| format!("{} {} → {}", c.field.name(), num(c.old), num(c.new)))
                .chain(it.relaxations.iter().map(|x| {
                    format!(
                        "RELAXED {} {} → {}",
                        x.requirement.name(),
                        sig4(x.old),
                        sig4(x.new)
                    )
                }))
                .collect::<Vec<_>>()
                .join("; ");
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                it.iteration,
                num(it.targets.gamma_target),
                sig4(it.targets.gamma_min),
                sig4(it.targets.alpha),
                num(it.targets.condition_bound),
                num(it.gamma),
                num(it.gamma_certified),
                num(it.max_re_eig),
                num(it.hinf_disturbance),
                num(it.overshoot_worst.map(|o| 100.0 * o)).to_string() + " %",
                ts,
                if it.certified {
                    "yes"
                } else if it.certified_image {
                    "image"
                } else {
                    "no"
                },
                viol,
                next,
                if changes.is_empty() {
                    "—".into()
                } else {
                    changes
                },
            );
        }
        let _ = writeln!(s, "\n## Outcome: {}\n", self.outcome.as_str());
        let _ = writeln!(s, "{}\n", self.outcome_reason);
        if !self.requirements_met.is_empty() {
            let _ = writeln!(s, "| requirement | target | slack | measured | met |");
            let _ = writeln!(s, "|---|---|---|---|---|");
            for q in &self.requirements_met {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} |",
                    q.requirement.name(),
                    sig4(q.target),
                    sig4(q.slack),
                    num(Some(q.measured)),
                    if q.met { "yes" } else { "**no**" }
                );
            }
        }
        if self.relaxations.is_empty() {
            let _ = writeln!(s, "\nNo requirement was relaxed.");
        } else {
            let _ = writeln!(s, "\nRequirement relaxations (reported, never hidden):");
            for x in &self.relaxations {
                let _ = writeln!(
                    s,
                    "- {} ({}): {} → {} (original {}): {}",
                    x.requirement.name(),
                    x.priority.as_str(),
                    sig4(x.old),
                    sig4(x.new),
                    sig4(x.original),
                    x.reason
                );
            }
        }
        if let Some(c) = &self.controller {
            let _ = writeln!(s, "\n## Controller (u = K x)\n");
            let _ = writeln!(s, "K = [{}]", mat_text(&c.k));
            if let (Some(kd), Some(ts)) = (&c.k_d, c.sample_time) {
                let _ = writeln!(s, "\nK_d (T = {ts} s) = [{}]", mat_text(kd));
            }
        }
        if let Some(v) = &self.verification {
            let c = &v.certificate;
            let _ = writeln!(s, "\n## Certificate\n");
            let _ = writeln!(
                s,
                "- γ (LMI) = {}, γ_c (Cholesky-certified) = {}",
                sig4(c.gamma),
                num(c.gamma_certified)
            );
            let _ = writeln!(
                s,
                "- λ_max(Ψ) = {:.3e}, λ_min(X) = {:.4}{}",
                c.psi_max_eig,
                c.x_min_eig,
                c.decay_max_eig
                    .map(|d| format!(", λ_max(He(A_cl X) + 2αX) = {d:.3e}"))
                    .unwrap_or_default()
            );
            if let Some(b) = c.overshoot_bound() {
                let _ = writeln!(
                    s,
                    "- cond(X) = {:.4}: every state trajectory obeys ‖x(t)‖ ≤ {:.4}·‖x(0)‖ (certified state-norm overshoot ≤ {:.1} %)",
                    c.x_max_eig / c.x_min_eig,
                    b + 1.0,
                    100.0 * b
                );
            }
            let _ = writeln!(
                s,
                "- recomputed ‖T_zw‖∞ = {} (peak at ω = {}), ‖H_cl‖∞ = {}, ‖T_zw‖₂ = {}",
                sig4(v.hinf_tzw),
                num(Some(v.hinf_peak_frequency)),
                sig4(v.hinf_disturbance),
                num(Some(v.h2))
            );
            if let Some(d) = &v.discrete {
                let _ = writeln!(
                    s,
                    "- discrete loop (T = {} s), verified, not LMI-certified: ρ = {:.6}, ‖T_zw‖∞ = {}, decay −ln ρ / T = {}",
                    d.ts,
                    d.spectral_radius,
                    sig4(d.hinf_tzw),
                    sig4(d.decay_rate)
                );
            }
            let _ = writeln!(
                s,
                "- certified: {}{}{}",
                if self.certified { "yes" } else { "no" },
                if self.plant.sample_time.is_some() {
                    format!(
                        " (Tustin image certified: {})",
                        if self.certified_image { "yes" } else { "no" }
                    )
                } else {
                    String::new()
                },
                c.reason
                    .as_ref()
                    .map(|r| format!(": {r}"))
                    .unwrap_or_default()
            );
        }
        if !self.poles.is_empty() {
            let poles = self
                .poles
                .iter()
                .map(|p| {
                    if p.im == 0.0 {
                        sig4(p.re)
                    } else {
                        format!(
                            "{} {} {}j",
                            sig4(p.re),
                            if p.im < 0.0 { "−" } else { "+" },
                            sig4(p.im.abs())
                        )
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(s, "- closed-loop poles: {poles}");
        }
        let u = &self.usage;
        let _ = writeln!(
            s,
            "\nLLM usage: {} calls ({} from cache), {} prompt + {} completion tokens, {:.2} s.",
            u.calls, u.cache_hits, u.prompt_tokens, u.completion_tokens, u.latency_seconds
        );
        let t = &self.timing;
        let _ = writeln!(
            s,
            "Wall time: {:.3} s (interpret {:.3}, synthesis {:.3}, verification {:.3}, adaptation {:.3}).",
            t.total, t.interpret, t.synthesis, t.verification, t.adaptation
        );
        s
    }
}
