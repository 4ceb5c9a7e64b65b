//! A deterministic search advisor: it decides the next design targets by solving LMIs.
//!
//! One LMI solve costs milliseconds, so instead of guessing a step from the violations (the
//! paper's AdaptAgent, [`s2c_agent::HeuristicAdvisor`]), [`SearchAdvisor`] tries steps and
//! measures them. At loop iteration i (band limit ℓ of [`Band::max_change`], 10 % in
//! iterations 1–3, 20 % in 4–7, 40 % from 8 on) it probes, for each active knob
//! k ∈ {α, cond(X) bound κ, γ_target, x_min}:
//!
//! ```text
//!   k ← k · f      for f ∈ {1 + ℓ, 1 − ℓ, 1 + ℓ/2, 1 − ℓ/2}
//!   κ ← 30         when no condition bound is set yet (the heuristic's first bound)
//! ```
//!
//! then one joint probe that combines the best improving step of every knob. Each probe's
//! targets are exactly those the guardrails and the gamma floor would produce from its
//! proposal (`s2c_adapt::apply_with_floor`), and each is synthesised and verified as the
//! loop would (same options), so the advisor proposes a step whose result it has seen. The
//! score is the delivery order of docs/method.md §5,
//!
//! ```text
//!   (unstable?, number of violations, Σ r, γ_c)          lexicographically,
//! ```
//!
//! and the proposal is the best probe when it beats the current design; otherwise the
//! advisor stops with [`StopReason::NoImprovement`] and the loop delivers its best design.
//! Every probe is returned in [`Advice::probes`], so the report shows what was tried.
//!
//! Because the proposal lies within the guardrails' band by construction, nothing the
//! search proposes is clamped: the guardrails still decide, the search only chooses among
//! the steps they allow.
//!
//! # References
//! - docs/method.md §5 (guardrails, the delivery order).
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (the band limits).

use s2c_adapt::{
    apply, apply_with_floor, check, Band, DesignTargets, Measurements, Proposal, StopReason,
    SynthesisStatus, TargetField, TargetUpdate, CONDITION_START,
};
use s2c_agent::{Advice, AdviceRequest, AgentError, DesignAdvisor, Probe, Provenance, Usage};
use s2c_lti::Plant;
use serde::{Deserialize, Serialize};

use crate::designer::{measure, measurements, synthesise, DesignerOptions, Measured};
use crate::error::{DesignError, Result};

/// How the search runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SearchOptions {
    /// How each probe is synthesised and measured; must be the loop's own options so that
    /// a probe predicts the next iteration exactly.
    pub designer: DesignerOptions,
    /// The most probes one call may solve (16; at least 1).
    pub max_probes: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            designer: DesignerOptions::default(),
            max_probes: 16,
        }
    }
}

impl SearchOptions {
    /// Checks the options, naming the bad one.
    ///
    /// # Errors
    /// [`DesignError::InvalidOption`] for `max_probes` outside 1..=1000, or bad loop options.
    pub fn validate(&self) -> Result<()> {
        if !(1..=1000).contains(&self.max_probes) {
            return Err(DesignError::InvalidOption {
                field: "max_probes",
                value: self.max_probes.to_string(),
                reason: "must be between 1 and 1000",
            });
        }
        self.designer.validate()
    }
}

/// The search advisor (module docs).
///
/// ```
/// use s2c_design::{Designer, SearchAdvisor, SearchOptions, NN1_REQUIREMENTS};
/// let plant = s2c_lti::compleib::plant("NN1")?;
/// let advisor = SearchAdvisor::new(plant.clone(), SearchOptions::default())?;
/// let report = Designer::builder()
///     .plant(plant)
///     .requirements_text(NN1_REQUIREMENTS)
///     .advisor(advisor)
///     .max_iterations(3)
///     .build()?
///     .run()?;
/// assert!(report.iterations.iter().skip(1).all(|it| it.targets.alpha > 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SearchAdvisor {
    plant: Plant,
    options: SearchOptions,
}

/// The delivery order's key of one evaluated design.
#[derive(Debug, Clone, Copy)]
struct Score {
    unstable: bool,
    violations: usize,
    excess: f64,
    gamma: f64,
}

impl Score {
    fn of(m: &Measurements, violations: &[s2c_adapt::Violation]) -> Self {
        let excess = violations
            .iter()
            .map(|v| {
                if v.excess.is_nan() {
                    f64::INFINITY
                } else {
                    v.excess
                }
            })
            .sum();
        Self {
            unstable: !m.synthesis.has_design() || m.is_unstable(),
            violations: violations.len(),
            excess,
            gamma: m.gamma,
        }
    }

    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.unstable
            .cmp(&o.unstable)
            .then(self.violations.cmp(&o.violations))
            .then(self.excess.total_cmp(&o.excess))
            .then(self.gamma.total_cmp(&o.gamma))
    }

    fn better_than(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Less
    }
}

struct Tried {
    probe: Probe,
    proposal: Proposal,
    score: Score,
    field: Option<TargetField>,
    update: Option<TargetUpdate>,
}

impl SearchAdvisor {
    /// A search advisor for `plant`.
    ///
    /// # Errors
    /// [`DesignError::InvalidOption`] for invalid options.
    pub fn new(plant: Plant, options: SearchOptions) -> Result<Self> {
        options.validate()?;
        Ok(Self { plant, options })
    }

    /// The options.
    pub fn options(&self) -> &SearchOptions {
        &self.options
    }

    /// The targets the loop would use after `proposal` (guardrails, then the floor).
    fn next_targets(
        &self,
        r: &AdviceRequest<'_>,
        proposal: &Proposal,
    ) -> s2c_adapt::Result<DesignTargets> {
        let applied = if self.options.designer.gamma_floor {
            apply_with_floor(
                r.targets,
                proposal,
                r.requirements,
                r.violations,
                r.memory.last_feasible_gamma(),
                r.iteration,
            )?
        } else {
            apply(r.targets, proposal, r.requirements, r.iteration)?
        };
        Ok(applied.targets)
    }

    /// Synthesises and measures `targets` as the loop would.
    fn evaluate(&self, r: &AdviceRequest<'_>, targets: &DesignTargets) -> (Score, Probe) {
        let opts = &self.options.designer;
        let s = synthesise(&self.plant, opts, targets);
        let s_solves = s.solves;
        let Measured {
            status, verified, ..
        } = measure(&self.plant, opts, s.synthesis, r.requirements);
        let m = match &verified {
            Some(v) => measurements(status, &v.report),
            None => Measurements::failed(match status {
                SynthesisStatus::Optimal | SynthesisStatus::Inaccurate => SynthesisStatus::Failed,
                s => s,
            }),
        };
        let violations = check(r.requirements, &m);
        let score = Score::of(&m, &violations);
        let probe = Probe {
            label: String::new(),
            targets: targets.clone(),
            synthesis: m.synthesis,
            gamma: m.synthesis.has_design().then_some(m.gamma),
            violations: violations.len(),
            excess_sum: score.excess,
            lmi_solves: s_solves,
            chosen: false,
        };
        (score, probe)
    }

    fn candidates(&self, targets: &DesignTargets, band: f64) -> Vec<(TargetField, f64, String)> {
        let mut out = Vec::new();
        let factors = [1.0 + band, 1.0 - band, 1.0 + band / 2.0, 1.0 - band / 2.0];
        let mut knob = |field: TargetField, value: Option<f64>, name: &str| {
            if let Some(v) = value.filter(|v| v.is_finite() && *v > 0.0) {
                for f in factors {
                    out.push((field, v * f, format!("{name} × {f:.3}")));
                }
            }
        };
        knob(TargetField::Alpha, Some(targets.alpha()), "α");
        knob(TargetField::ConditionBound, targets.condition_bound(), "κ");
        knob(TargetField::GammaTarget, targets.gamma_target(), "γ_target");
        knob(TargetField::XMinEig, Some(targets.x_min_eig()), "x_min");
        if targets.condition_bound().is_none() {
            out.push((
                TargetField::ConditionBound,
                CONDITION_START,
                format!("κ = {CONDITION_START}"),
            ));
        }
        out
    }
}

fn proposal_of(updates: Vec<TargetUpdate>, rationale: String) -> Proposal {
    Proposal {
        target_updates: updates,
        rationale,
        ..Proposal::default()
    }
}

impl DesignAdvisor for SearchAdvisor {
    fn advise(&self, r: &AdviceRequest<'_>) -> std::result::Result<Advice, AgentError> {
        let band = Band::of(r.iteration)?.max_change();
        let current = r
            .memory
            .last()
            .map(|rec| Score::of(&rec.measurements, &rec.violations));
        let mut tried: Vec<Tried> = Vec::new();
        let mut seen: Vec<DesignTargets> = vec![r.targets.clone()];
        let budget = self.options.max_probes;
        for (field, value, label) in self.candidates(r.targets, band) {
            if tried.len() >= budget.saturating_sub(1).max(1) {
                break;
            }
            let update = TargetUpdate {
                field,
                value,
                reason: format!("search: {label}"),
            };
            let proposal = proposal_of(vec![update.clone()], format!("search: {label}"));
            let Ok(next) = self.next_targets(r, &proposal) else {
                continue;
            };
            if seen.contains(&next) {
                continue;
            }
            seen.push(next.clone());
            let (score, mut probe) = self.evaluate(r, &next);
            probe.label = label;
            tried.push(Tried {
                probe,
                proposal,
                score,
                field: Some(field),
                update: Some(update),
            });
        }
        // The joint step: the best improving step of each knob together.
        if tried.len() < budget {
            let mut updates: Vec<TargetUpdate> = Vec::new();
            for field in TargetField::ALL {
                let best = tried
                    .iter()
                    .filter(|t| t.field == Some(field))
                    .filter(|t| current.is_none_or(|c| t.score.better_than(&c)))
                    .min_by(|a, b| a.score.cmp(&b.score));
                if let Some(u) = best.and_then(|t| t.update.clone()) {
                    updates.push(u);
                }
            }
            if updates.len() > 1 {
                let label = updates
                    .iter()
                    .map(|u| u.reason.trim_start_matches("search: ").to_string())
                    .collect::<Vec<_>>()
                    .join(", ");
                let proposal = proposal_of(updates, format!("search: joint {label}"));
                if let Ok(next) = self.next_targets(r, &proposal) {
                    if !seen.contains(&next) {
                        let (score, mut probe) = self.evaluate(r, &next);
                        probe.label = format!("joint: {label}");
                        tried.push(Tried {
                            probe,
                            proposal,
                            score,
                            field: None,
                            update: None,
                        });
                    }
                }
            }
        }
        let best = tried
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| a.score.cmp(&b.score))
            .map(|(i, t)| (i, t.score));
        let improves = match (best, current) {
            (Some((_, b)), Some(c)) => b.better_than(&c),
            (Some(_), None) => true,
            (None, _) => false,
        };
        let (proposal, chosen) = match best {
            Some((i, _)) if improves => {
                let mut p = tried[i].proposal.clone();
                p.rationale = format!(
                    "{} (best of {} probes: {} violation(s), Σr = {:.4})",
                    p.rationale,
                    tried.len(),
                    tried[i].score.violations,
                    tried[i].score.excess
                );
                (p, Some(i))
            }
            _ => (
                Proposal {
                    stop: Some(StopReason::NoImprovement),
                    rationale: format!(
                        "search: none of {} probes within the ±{:.0} % band improves on the current design",
                        tried.len(),
                        band * 100.0
                    ),
                    ..Proposal::default()
                },
                None,
            ),
        };
        let probes = tried
            .into_iter()
            .enumerate()
            .map(|(i, mut t)| {
                t.probe.chosen = Some(i) == chosen;
                t.probe
            })
            .collect();
        Ok(Advice {
            proposal,
            proposer: Provenance::Search,
            raw_reply: None,
            fallback: None,
            usage: Usage::default(),
            probes,
        })
    }

    fn name(&self) -> String {
        "search".to_string()
    }
}
