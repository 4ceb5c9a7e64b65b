//! A deterministic search advisor: it decides the next design targets by solving LMIs.
//!
//! One LMI solve costs milliseconds, so instead of guessing a step from the violations (the
//! paper's AdaptAgent, [`s2c_agent::HeuristicAdvisor`]), [`SearchAdvisor`] tries steps and
//! measures them. At each loop iteration it probes, up to [`SearchOptions::max_probes`]:
//!
//! ```text
//!   α ← α · f          f ∈ {1.25, 1.6, 0.75, 0.5, 0.2}
//!   κ ← κ · f          f ∈ {0.5, 0.25, 1.8}          (κ = 30 or 5 when no bound is set)
//!   γ_target ← γ · f   f ∈ {0.9, 0.75, 1.25}
//!   x_min ← x_min · f  f ∈ {1.8, 0.5, 0.2}
//!   (κ, γ_target) ← (f κ, g γ), (f, g) ∈ {(0.8, 1.1), (0.6, 1.25), (0.5, 1.5), (0.25, 1.8)}
//!                                                      conditioning for H∞ room
//!   (α, γ_target) ← (f α, γ / (1 − ℓ))  f ∈ {1.05, 1.1, 1.2, 1.35, 1.6}: faster decay, H∞ room
//!   (α, x_min) ← (0.2 α, 0.2 x_min)                    a looser region, at once
//!   (α, κ) = (c ln 50 / T_ok, 50^(2(c − 1)))          c ∈ {1.15, 1.4, 1.8, 2.5}
//!   the rule-based advisor's target updates             (its relaxations are not taken)
//! ```
//!
//! The envelope pairs: with α and cond(X) ≤ κ the synthesis certificate bounds the
//! settling time by (ln 50 + ½ ln κ)/α = T_ok = T_req + slack, so each pair *certifies*
//! the settling requirement if it is feasible. The H∞-room steps exist because with a
//! decay region one X certifies both the region and the bounded-real inequality: γ_c grows
//! with α much faster than the gain's own ‖T_zw‖∞, on which the requirement is judged
//! (certified by the analysis level γ_a). On AC4 at α = 15, γ_c = 23.4 where ‖T_zw‖∞ =
//! 0.935. The LMI's γ bound is a design target, not the requirement.
//!
//! Then one joint probe combines the best improving single step of every knob, and a
//! **bisection on α** (up to 4 geometric midpoints) runs between the current α and the α
//! of the probe that comes closest to meeting the nearest violation but breaks another
//! requirement (on AC17, faster decay meets the settling time until ‖T_zw‖∞ passes its
//! bound). Each probe's targets are exactly those the guardrails and the gamma floor
//! produce from its proposal (`s2c_adapt::apply_with_floor_within`), and each is
//! synthesised and verified as the loop would (same options), so the advisor proposes a
//! step whose result it has seen and the next iteration solves exactly that step.
//!
//! **Choice.** Scores follow the delivery order of docs/method.md §5,
//!
//! ```text
//!   (no design or unstable?, number of violations, Σ r, γ_c)       lexicographically,
//! ```
//!
//! and the step is, in this order:
//! 1. the best probe, if it has fewer violations than the current design (or is stable
//!    where it is not);
//! 2. else the probe that most reduces the excess r of the violated requirement *nearest
//!    to being met*, among probes that violate nothing the current design meets;
//! 3. else the best probe, if its Σ r is smaller by more than 0.1 %;
//! 4. else stop with [`StopReason::NoImprovement`].
//!
//! Step 2 is why the search is not plain descent on Σ r: a requirement that state
//! feedback cannot reach (an overshoot r in the hundreds) would dominate Σ r and steer
//! every step, while meeting the nearer one lowers the violation count, the first key.
//! The loop delivers its best design in memory whatever path it took. Every probe is
//! returned in [`Advice::probes`] (and so in the iteration's record), with its LMI solves.
//!
//! **Guardrails.** The search claims a change limit ℓ = [`SearchOptions::change_limit`]
//! (0.8) instead of the band's 10–40 % ([`DesignAdvisor::change_limit`]), because each step
//! it proposes has been solved and measured first; a declared limit is symmetric on a log
//! scale, so a knob may move from 0.2× to 5× per iteration. Everything else the guardrails do still
//! applies to it: the gamma floor and its cap, positivity and finiteness, and requirement
//! relaxations, which it never proposes.
//!
//! # References
//! - docs/method.md §5 (guardrails, the delivery order).
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (the band limits).

use s2c_adapt::{
    apply_with_floor_within, apply_within, check, DesignRecord, DesignTargets, Proposal,
    StopReason, TargetField, TargetUpdate, CONDITION_START,
};
use s2c_agent::{Advice, AdviceRequest, AgentError, DesignAdvisor, Probe, Provenance, Usage};
use s2c_lti::Plant;
use serde::{Deserialize, Serialize};

use crate::designer::{measure, measurements_of, synthesise, DesignerOptions, Measured};
use crate::error::{DesignError, Result};

/// How the search runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SearchOptions {
    /// How each probe is synthesised and measured; must be the loop's own options so that
    /// a probe predicts the next iteration exactly.
    pub designer: DesignerOptions,
    /// The most probes one call may solve (36; at least 1).
    pub max_probes: usize,
    /// The relative change limit ℓ the search claims for its target updates (0.8: a knob
    /// may move to between 0.2× and 1.8× per iteration). Wider than the band of the
    /// rule-based and LLM advisors because each proposed step has been solved and
    /// measured first; in (0, 0.95].
    pub change_limit: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            designer: DesignerOptions::default(),
            max_probes: 36,
            change_limit: 0.8,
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
        if !(self.change_limit > 0.0 && self.change_limit <= 0.95) {
            return Err(DesignError::InvalidOption {
                field: "change_limit",
                value: self.change_limit.to_string(),
                reason: "must be in (0, 0.95]",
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

/// One evaluated design, ordered by the delivery order of docs/method.md §5
/// ([`DesignRecord::delivery_cmp`]).
#[derive(Debug, Clone)]
struct Score(DesignRecord);

impl Score {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.delivery_cmp(&o.0)
    }

    fn better_than(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Less
    }

    /// Better in a way that moves the requirements: stable where `o` is not, fewer
    /// violations, or a Σ r smaller by more than [`MIN_GAIN`] (relative). A step that only
    /// lowers γ, or Σ r in its fourth digit, is not worth a loop iteration.
    fn clearly_better_than(&self, o: &Self) -> bool {
        let (a, b) = (&self.0, &o.0);
        if !self.better_than(o) {
            return false;
        }
        if a.measurements.is_unstable() != b.measurements.is_unstable()
            || a.violations.len() != b.violations.len()
        {
            return true;
        }
        let (ea, eb) = (a.excess_sum(), b.excess_sum());
        eb.is_infinite() && ea.is_finite() || ea < eb - MIN_GAIN * eb.abs()
    }

    /// A stable loop with a gain (a failed synthesis counts as unstable).
    fn usable(&self) -> bool {
        self.0.has_design() && !self.0.measurements.is_unstable()
    }

    /// The violated requirement nearest to being met (smallest relative excess r), with
    /// its r; `None` without a requirement violation.
    fn nearest_violation(&self) -> Option<(s2c_adapt::Metric, f64)> {
        self.0
            .violations
            .iter()
            .filter(|v| v.metric.requirement().is_some())
            .map(|v| (v.metric, v.ordering_excess()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The relative excess of `metric` in this design (0 when it is met).
    fn excess_of(&self, metric: s2c_adapt::Metric) -> f64 {
        self.0
            .violations
            .iter()
            .find(|v| v.metric == metric)
            .map_or(0.0, |v| v.ordering_excess())
    }

    /// True when every metric violated here is violated in `o` too.
    fn no_new_violation_over(&self, o: &Self) -> bool {
        self.0
            .violations
            .iter()
            .all(|v| o.0.violations.iter().any(|w| w.metric == v.metric))
    }
}

/// The relative decrease of Σ r below which a probe does not count as an improvement.
const MIN_GAIN: f64 = 1e-3;

/// The most midpoints of one α bisection.
const BISECTION_STEPS: usize = 4;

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
        let limit = Some(self.options.change_limit);
        let applied = if self.options.designer.gamma_floor {
            apply_with_floor_within(
                r.targets,
                proposal,
                r.requirements,
                r.violations,
                r.memory.last_feasible_gamma(),
                r.iteration,
                limit,
            )?
        } else {
            apply_within(r.targets, proposal, r.requirements, r.iteration, limit)?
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
        let m = measurements_of(status, verified.as_ref());
        let violations = check(r.requirements, &m);
        let score = Score(DesignRecord {
            iteration: r.iteration,
            targets: targets.clone(),
            measurements: m,
            violations,
        });
        let m = &score.0.measurements;
        let probe = Probe {
            label: String::new(),
            targets: targets.clone(),
            synthesis: m.synthesis,
            gamma: m.synthesis.has_design().then_some(m.gamma),
            violations: score.0.violations.len(),
            excess_sum: score.0.excess_sum(),
            lmi_solves: s_solves,
            chosen: false,
        };
        (score, probe)
    }

    /// Solves the targets `proposal` leads to, unless the guardrails refuse it or those
    /// targets were solved already in this call (`seen`).
    fn probe(
        &self,
        r: &AdviceRequest<'_>,
        proposal: &Proposal,
        label: String,
        seen: &mut Vec<DesignTargets>,
    ) -> Option<(Score, Probe)> {
        let next = self.next_targets(r, proposal).ok()?;
        if seen.contains(&next) {
            return None;
        }
        seen.push(next.clone());
        let (score, mut probe) = self.evaluate(r, &next);
        probe.label = label;
        Some((score, probe))
    }

    /// Bisection on α (module docs): between the current α, whose design violates only
    /// what it violates, and the α of the probe that comes closest to meeting the nearest
    /// violation but breaks something else, up to [`BISECTION_STEPS`] geometric midpoints,
    /// each with that probe's other updates. Each midpoint is one more probe.
    fn bisect_alpha(
        &self,
        r: &AdviceRequest<'_>,
        c: &Score,
        tried: &mut Vec<Tried>,
        seen: &mut Vec<DesignTargets>,
    ) {
        let Some((metric, from)) = c.nearest_violation() else {
            return;
        };
        let alpha_of = |t: &Tried| {
            t.proposal
                .target_updates
                .iter()
                .find(|u| u.field == TargetField::Alpha)
                .map(|u| u.value)
        };
        // The overshooting end: the α probe with the smallest excess on `metric` among
        // those that improve it but add a violation.
        let Some(hi) = tried
            .iter()
            .filter(|t| t.score.usable())
            .filter(|t| !t.score.no_new_violation_over(c))
            .filter(|t| t.score.excess_of(metric) < from)
            .filter(|t| alpha_of(t).is_some())
            .min_by(|a, b| {
                a.score
                    .excess_of(metric)
                    .total_cmp(&b.score.excess_of(metric))
            })
        else {
            return;
        };
        let (Some(mut a_hi), others) = (
            alpha_of(hi),
            hi.proposal
                .target_updates
                .iter()
                .filter(|u| u.field != TargetField::Alpha)
                .cloned()
                .collect::<Vec<_>>(),
        ) else {
            return;
        };
        let mut a_lo = r.targets.alpha();
        if !(a_lo > 0.0 && a_hi > 0.0) {
            return;
        }
        for _ in 0..BISECTION_STEPS {
            if tried.len() >= self.options.max_probes {
                return;
            }
            let mid = (a_lo * a_hi).sqrt();
            let label = format!("α bisection: α = {mid:.6}");
            let mut updates = others.clone();
            updates.push(TargetUpdate {
                field: TargetField::Alpha,
                value: mid,
                reason: format!("search: {label}"),
            });
            let proposal = proposal_of(updates, format!("search: {label}"));
            let Some((score, probe)) = self.probe(r, &proposal, label, seen) else {
                return;
            };
            let keeps = score.usable() && score.no_new_violation_over(c);
            tried.push(Tried {
                probe,
                proposal,
                score,
                field: None,
                update: None,
            });
            if keeps {
                a_lo = mid;
            } else {
                a_hi = mid;
            }
        }
    }

    /// The steps to try: single-knob steps, then (α, κ) pairs whose envelope certifies
    /// the settling requirement (module docs).
    fn candidates(&self, r: &AdviceRequest<'_>) -> Vec<Candidate> {
        let t = r.targets;
        let mut out = Vec::new();
        let mut knob = |field: TargetField, value: Option<f64>, name: &str, factors: &[f64]| {
            if let Some(v) = value.filter(|v| v.is_finite() && *v > 0.0) {
                for &f in factors {
                    out.push(Candidate {
                        updates: vec![(field, v * f)],
                        label: format!("{name} × {f}"),
                    });
                }
            }
        };
        knob(
            TargetField::Alpha,
            Some(t.alpha()),
            "α",
            &[1.25, 1.6, 0.75, 0.5, 0.2],
        );
        knob(
            TargetField::ConditionBound,
            t.condition_bound(),
            "κ",
            &[0.5, 0.25, 1.8],
        );
        knob(
            TargetField::GammaTarget,
            t.gamma_target(),
            "γ_target",
            &[0.9, 0.75, 1.25],
        );
        knob(
            TargetField::XMinEig,
            Some(t.x_min_eig()),
            "x_min",
            &[1.8, 0.5, 0.2],
        );
        // Trade H∞ room for conditioning: a tighter cond(X) bound needs a looser γ bound
        // to stay feasible (the overshoot–γ trade-off of the diagnosis).
        if let (Some(k), Some(g)) = (t.condition_bound(), t.gamma_target()) {
            for (fk, fg) in [(0.8, 1.1), (0.6, 1.25), (0.5, 1.5), (0.25, 1.8)] {
                out.push(Candidate {
                    updates: vec![
                        (TargetField::ConditionBound, k * fk),
                        (TargetField::GammaTarget, g * fg),
                    ],
                    label: format!("κ × {fk}, γ_target × {fg}"),
                });
            }
        }
        // Faster decay with room for γ: with a decay region one X certifies both the
        // region and the bounded-real inequality, so γ_c grows quickly with α while the
        // gain's own ‖T_zw‖∞ (what the requirement is judged on, certified by γ_a) may
        // not. AC4 at α = 15: γ_c = 23.4, ‖T_zw‖∞ = 0.935. The γ bound is a design target,
        // not the requirement.
        if let Some(g) = t.gamma_target() {
            let room = 1.0 / (1.0 - self.options.change_limit);
            for fa in [1.05, 1.1, 1.2, 1.35, 1.6] {
                out.push(Candidate {
                    updates: vec![
                        (TargetField::Alpha, t.alpha() * fa),
                        (TargetField::GammaTarget, g * room),
                    ],
                    label: format!("α × {fa}, γ_target × {room:.3}"),
                });
            }
        }
        // Loosen the whole region at once: a slow LMI decay with a small X bound often
        // gives a gain that is fast anyway (the requirement is checked on K, not on α).
        out.push(Candidate {
            updates: vec![
                (TargetField::Alpha, t.alpha() * 0.2),
                (TargetField::XMinEig, t.x_min_eig() * 0.2),
            ],
            label: "α × 0.2, x_min × 0.2".to_string(),
        });
        if t.condition_bound().is_none() {
            for k in [CONDITION_START, 5.0] {
                out.push(Candidate {
                    updates: vec![(TargetField::ConditionBound, k)],
                    label: format!("κ = {k}"),
                });
            }
        }
        // The paper's rule-based step is one more candidate, so that the search is at
        // least as good per iteration as the rules (its relaxations are not taken).
        if let Ok(a) = s2c_agent::HeuristicAdvisor::default().advise(r) {
            let updates: Vec<(TargetField, f64)> = a
                .proposal
                .target_updates
                .iter()
                .map(|u| (u.field, u.value))
                .collect();
            if !updates.is_empty() {
                out.push(Candidate {
                    updates,
                    label: "the rule-based step".to_string(),
                });
            }
        }
        if let Some(q) = r.requirements.settling_time() {
            // (ln 50 + ½ ln κ)/α = T_ok: α = c ln 50 / T_ok and κ = 50^(2(c − 1)).
            let t_ok = q.target() + q.slack();
            for c in [1.15, 1.4, 1.8, 2.5] {
                let alpha = c * 50f64.ln() / t_ok;
                let kappa = 50f64.powf(2.0 * (c - 1.0));
                out.push(Candidate {
                    updates: vec![
                        (TargetField::Alpha, alpha),
                        (TargetField::ConditionBound, kappa),
                    ],
                    label: format!("envelope pair α = {alpha:.4}, κ = {kappa:.4}"),
                });
            }
        }
        out
    }
}

/// One step to try: target updates and a label.
struct Candidate {
    updates: Vec<(TargetField, f64)>,
    label: String,
}

fn proposal_of(updates: Vec<TargetUpdate>, rationale: String) -> Proposal {
    Proposal {
        target_updates: updates,
        rationale,
        ..Proposal::default()
    }
}

/// The step the search takes (module docs, "Choice").
#[derive(Debug, Clone, Copy)]
enum Step {
    /// The best probe by the delivery order, which has fewer violations than the current
    /// design (or is stable where it is not).
    Fewer(usize),
    /// The probe that brings the violated requirement nearest to being met closest to it,
    /// without violating anything the current design meets.
    Toward {
        index: usize,
        metric: s2c_adapt::Metric,
        from: f64,
        to: f64,
    },
    /// The best probe by the delivery order, clearly better on Σ r.
    Smaller(usize),
    /// Nothing improves.
    Stop,
}

/// Chooses among the probes' scores (module docs, "Choice").
fn choose(scores: &[&Score], current: Option<&Score>) -> Step {
    let best = scores
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| a.cmp(b))
        .map(|(i, s)| (i, *s));
    let Some((i, b)) = best else {
        return Step::Stop;
    };
    let Some(c) = current else {
        return Step::Fewer(i);
    };
    let fewer = |s: &Score| {
        (!s.0.measurements.is_unstable() && c.0.measurements.is_unstable())
            || s.0.measurements.is_unstable() == c.0.measurements.is_unstable()
                && s.0.violations.len() < c.0.violations.len()
    };
    if b.better_than(c) && fewer(b) {
        return Step::Fewer(i);
    }
    if let Some((metric, from)) = c.nearest_violation() {
        let toward = scores
            .iter()
            .enumerate()
            .filter(|(_, s)| s.usable())
            .filter(|(_, s)| s.0.violations.len() <= c.0.violations.len())
            .filter(|(_, s)| s.no_new_violation_over(c))
            .map(|(j, s)| (j, s.excess_of(metric)))
            .filter(|(_, e)| *e < from - MIN_GAIN * from.abs().max(1e-9))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((index, to)) = toward {
            return Step::Toward {
                index,
                metric,
                from,
                to,
            };
        }
    }
    if b.clearly_better_than(c) {
        Step::Smaller(i)
    } else {
        Step::Stop
    }
}

impl DesignAdvisor for SearchAdvisor {
    fn advise(&self, r: &AdviceRequest<'_>) -> std::result::Result<Advice, AgentError> {
        let current = r.memory.last().cloned().map(Score);
        let mut tried: Vec<Tried> = Vec::new();
        let mut seen: Vec<DesignTargets> = vec![r.targets.clone()];
        let budget = self.options.max_probes;
        for Candidate { updates, label } in self.candidates(r) {
            if tried.len() >= budget.saturating_sub(1).max(1) {
                break;
            }
            let updates: Vec<TargetUpdate> = updates
                .into_iter()
                .map(|(field, value)| TargetUpdate {
                    field,
                    value,
                    reason: format!("search: {label}"),
                })
                .collect();
            let single = (updates.len() == 1).then(|| updates[0].clone());
            let proposal = proposal_of(updates, format!("search: {label}"));
            let Some((score, probe)) = self.probe(r, &proposal, label, &mut seen) else {
                continue;
            };
            tried.push(Tried {
                probe,
                proposal,
                score,
                field: single.as_ref().map(|u| u.field),
                update: single,
            });
        }
        // The joint step: the best improving step of each knob together.
        if tried.len() < budget {
            let mut updates: Vec<TargetUpdate> = Vec::new();
            for field in TargetField::ALL {
                let best = tried
                    .iter()
                    .filter(|t| t.field == Some(field))
                    .filter(|t| current.as_ref().is_none_or(|c| t.score.better_than(c)))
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
                if let Some((score, probe)) =
                    self.probe(r, &proposal, format!("joint: {label}"), &mut seen)
                {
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
        if let Some(c) = current.as_ref() {
            self.bisect_alpha(r, c, &mut tried, &mut seen);
        }
        let scores: Vec<&Score> = tried.iter().map(|t| &t.score).collect();
        let step = choose(&scores, current.as_ref());
        let chosen = match step {
            Step::Fewer(i) | Step::Toward { index: i, .. } | Step::Smaller(i) => Some(i),
            Step::Stop => None,
        };
        let proposal = match (step, chosen) {
            (Step::Toward { metric, from, to, .. }, Some(i)) => {
                let mut p = tried[i].proposal.clone();
                p.rationale = format!(
                    "{} (no probe of {} lowers the violation count; toward {}, the violation nearest to being met: r {from:.4} → {to:.4})",
                    p.rationale,
                    tried.len(),
                    metric.as_str(),
                );
                p
            }
            (_, Some(i)) => {
                let mut p = tried[i].proposal.clone();
                p.rationale = format!(
                    "{} (best of {} probes: {} violation(s), Σr = {:.4})",
                    p.rationale,
                    tried.len(),
                    tried[i].score.0.violations.len(),
                    tried[i].score.0.excess_sum()
                );
                p
            }
            _ => Proposal {
                stop: Some(StopReason::NoImprovement),
                rationale: format!(
                    "search: none of {} probes (change limit ±{:.0} %) improves on the current design",
                    tried.len(),
                    self.options.change_limit * 100.0
                ),
                ..Proposal::default()
            },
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

    fn change_limit(&self, _iteration: u32) -> Option<f64> {
        Some(self.options.change_limit)
    }
}
