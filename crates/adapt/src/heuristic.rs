//! The deterministic adapter: the paper's AdaptAgent strategy as fixed rules.
//!
//! The paper falls back to heuristics when the language model fails; s2c makes them the
//! reference adapter. Each rule moves one knob by a relative step `s` chosen from the
//! iteration band and the violation's severity:
//!
//! ```text
//!   s = lo + (hi − lo) · w,   (lo, hi) = (5 %, 10 %) for i = 1–3, (10 %, 20 %) for 4–7,
//!                                        (20 %, 40 %) for i ≥ 8,
//!   w = 0, 1/3, 2/3, 1 for low, medium, high, critical.
//! ```
//!
//! Rules (docs/method.md §5, paper Appendix "AdaptAgent"):
//! - **overshoot** → trade speed for damping: α ← max(α (1 − s), decay bound), where the
//!   decay bound is the decay-rate requirement's `target − slack` (0 without one). The
//!   paper also "increases γ slightly"; here the gamma floor does that.
//!   When α is already at that bound, bound the conditioning of X instead:
//!   cond(X) ≤ κ with κ = [`CONDITION_START`] at first, then κ ← max(κ / 3, 1.01), or the
//!   geometric mean of κ and the largest κ that already had no design (a bisection in
//!   log κ; it stops within 5 % of that κ). Since
//!   V = xᵀX⁻¹x never increases, ‖x(t)‖ ≤ √κ ‖x(0)‖: this is the time-domain shaping
//!   constraint whose absence the paper names as the reason NN1's overshoot stays high.
//! - **settling time** or **decay rate** → α ← α (1 + s).
//! - **poor disturbance rejection** (the H∞ requirement on ‖H_cl‖∞) → tighten
//!   γ_target ← γ_target (1 − s); through the cap this also lowers the floor.
//! - **infeasible or failed synthesis** (the `c`-th failure in a row) → relax γ first,
//!   γ_target ← γ_target (1 + ℓ) with ℓ the band limit (the prompt's 20–30 %, limited by the
//!   band); from `c = 2` also the lowest-priority knob left, α ← max(α (1 − ℓ), decay
//!   bound); from `c = 3` also x_min_eig ← x_min_eig (1 − ℓ). A set condition bound is
//!   relaxed first, κ ← √3 κ. After
//!   [`HeuristicOptions::max_consecutive_failures`] failures: stop.
//! - **unstable loop** with a feasible LMI (numerical trouble) → α ← α (1 + ℓ), or
//!   x_min_eig ← x_min_eig (1 + ℓ) when α = 0.
//!
//! Focus by band: in iterations 1–3 only the highest-ranked violation that some knob can
//! help is acted on (rank = (priority, severity)); from iteration 4 all are, and when
//! overshoot and settling/decay pull α in opposite directions the higher rank wins (ties go
//! to damping), falling back to the other direction when the winner's is blocked. From
//! iteration 8 ("feasibility over optimality") a non-critical requirement violated in
//! each of the last [`HeuristicOptions::relaxation_persistence`] designs is proposed for
//! relaxation by `s`, within its priority's allowance.
//!
//! Stopping ([`StopReason`]): no violation → `RequirementsMet`; `i ≥ N_max` →
//! `IterationLimit`; over the last `w + 1` designs the violation count did not fall and
//! the largest excess `r` fell by less than `min_improvement` → `NoImprovement`; no rule
//! can move a knob and the floor cannot rise → `NothingToAdjust` (the deterministic form
//! of the paper's NN1 "accept current design": overshoot left, α at the decay bound, floor
//! at its cap).
//!
//! Every proposal of this adapter passes [`crate::guard::apply`] without clamp or
//! rejection (a property test checks it).
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "AdaptAgent" (strategy and bands) and Appendix
//!   "NN1 Showcase" (iteration history, "accept current design").
//! - docs/method.md §5.

use serde::{Deserialize, Serialize};

use crate::check::{Metric, Severity, Violation};
use crate::error::{AdaptError, Result};
use crate::floor::{gamma_floor, transient_severity};
use crate::guard::{CONDITION_MIN, CONDITION_STEP};
use crate::memory::{DesignMemory, MEMORY_CAPACITY};
use crate::proposal::{Proposal, RelaxationRequest, StopReason, TargetUpdate};
use crate::requirements::{Priority, Requirements};
use crate::targets::{Band, DesignTargets, TargetField};

/// The first condition bound κ an overshoot violation sets (state-norm overshoot bound
/// √30 − 1 ≈ 4.5; the measured overshoot is usually far below the bound).
pub const CONDITION_START: f64 = 30.0;

/// The relative step for a severity within a band (module docs).
pub fn step_size(band: Band, severity: Severity) -> f64 {
    let (lo, hi) = band.step_range();
    let w = match severity {
        Severity::Low => 0.0,
        Severity::Medium => 1.0 / 3.0,
        Severity::High => 2.0 / 3.0,
        Severity::Critical => 1.0,
    };
    lo + (hi - lo) * w
}

/// Options of [`HeuristicAdapter`].
///
/// Serde: every field is optional in JSON and takes its default when missing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HeuristicOptions {
    /// N_max: at this iteration the adapter stops (default 10, the paper's).
    pub max_iterations: u32,
    /// Window `w` of the no-improvement test (default 3; at least 1 and below
    /// [`MEMORY_CAPACITY`], since the test needs `w + 1` stored designs).
    pub stagnation_window: usize,
    /// Relative decrease of the largest excess that counts as improvement (default 0.05).
    #[serde(with = "s2c_json::float")]
    pub min_improvement: f64,
    /// Designs in a row a violation must persist before a relaxation is proposed
    /// (default 3).
    pub relaxation_persistence: usize,
    /// Failed syntheses in a row after which the adapter gives up (default 4).
    pub max_consecutive_failures: usize,
}

impl Default for HeuristicOptions {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            stagnation_window: 3,
            min_improvement: 0.05,
            relaxation_persistence: 3,
            max_consecutive_failures: 4,
        }
    }
}

impl HeuristicOptions {
    fn validate(&self) -> Result<()> {
        let bad = |option, value: f64, reason| {
            Err(AdaptError::InvalidOption {
                option,
                value,
                reason,
            })
        };
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be at least 1");
        }
        if self.stagnation_window == 0 {
            return bad("stagnation_window", 0.0, "must be at least 1");
        }
        // The test compares the last w + 1 designs, and the memory keeps MEMORY_CAPACITY:
        // a longer window could never fire.
        if self.stagnation_window >= MEMORY_CAPACITY {
            return bad(
                "stagnation_window",
                self.stagnation_window as f64,
                "must be below MEMORY_CAPACITY, the number of designs the memory keeps",
            );
        }
        if !(0.0..1.0).contains(&self.min_improvement) {
            return bad("min_improvement", self.min_improvement, "must be in [0, 1)");
        }
        if self.relaxation_persistence == 0 {
            return bad("relaxation_persistence", 0.0, "must be at least 1");
        }
        if self.max_consecutive_failures == 0 {
            return bad("max_consecutive_failures", 0.0, "must be at least 1");
        }
        Ok(())
    }
}

/// The deterministic adapter of the module docs.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct HeuristicAdapter {
    /// Its options.
    pub options: HeuristicOptions,
}

fn rank(v: &Violation) -> (Priority, Severity) {
    (v.priority.unwrap_or(Priority::Critical), v.severity)
}

fn stop(reason: StopReason, rationale: String) -> Proposal {
    Proposal {
        stop: Some(reason),
        rationale,
        ..Proposal::default()
    }
}

/// The lowest α the rules will set: the decay-rate requirement's bound, else 0.
fn alpha_floor(requirements: &Requirements) -> f64 {
    requirements.decay_rate().map_or(0.0, |r| r.bound())
}

/// What one α rule did.
enum AlphaMove {
    Done(TargetUpdate),
    Blocked(String),
}

struct Ctx<'a> {
    requirements: &'a Requirements,
    targets: &'a DesignTargets,
    band: Band,
    /// The largest condition bound κ at which a synthesis in memory had no design.
    kappa_failed: Option<f64>,
}

impl Ctx<'_> {
    fn lower_alpha(&self, s: f64, why: &str) -> AlphaMove {
        let a = self.targets.alpha();
        let floor = alpha_floor(self.requirements);
        if a <= 0.0 {
            return AlphaMove::Blocked(format!("{why}: no decay region (α = 0) to slow down"));
        }
        if a <= floor {
            return AlphaMove::Blocked(format!(
                "{why}: α = {a} is already at the decay-rate bound {floor}"
            ));
        }
        let new = (a * (1.0 - s)).max(floor);
        AlphaMove::Done(TargetUpdate {
            field: TargetField::Alpha,
            value: new,
            reason: format!(
                "{why}: α {a} → {new} (−{:.1} %, trade speed for damping)",
                s * 100.0
            ),
        })
    }

    fn raise_alpha(&self, s: f64, why: &str) -> AlphaMove {
        let a = self.targets.alpha();
        if a <= 0.0 {
            return AlphaMove::Blocked(format!("{why}: no decay region (α = 0) to speed up"));
        }
        let new = a * (1.0 + s);
        AlphaMove::Done(TargetUpdate {
            field: TargetField::Alpha,
            value: new,
            reason: format!("{why}: α {a} → {new} (+{:.1} %, faster decay)", s * 100.0),
        })
    }

    /// Overshoot with α at its bound: bound cond(X) (module docs), first at
    /// [`CONDITION_START`], then by a factor [`CONDITION_STEP`] per step, down to 1.
    fn tighten_condition(
        &self,
        why: &str,
        blocked: &str,
    ) -> std::result::Result<TargetUpdate, String> {
        let (value, what) = match self.targets.condition_bound() {
            None => (CONDITION_START, "bound".to_string()),
            Some(k) if k <= CONDITION_MIN => {
                return Err(format!(
                    "{why}: {blocked}; cond(X) is already bounded by {CONDITION_MIN}"
                ))
            }
            // Below a κ that had no design, bisect in log κ instead of stepping past it.
            Some(k) => match self.kappa_failed.filter(|f| *f < k) {
                Some(f) if (k / f).ln() < 0.05 => {
                    return Err(format!(
                        "{why}: {blocked}; κ = {k} is already within 5 % of the infeasible κ = {f}"
                    ))
                }
                Some(f) => (
                    (k * f).sqrt(),
                    format!("tighten κ {k} (κ = {f} had no design) →"),
                ),
                None => (
                    (k / CONDITION_STEP).max(CONDITION_MIN),
                    format!("tighten κ {k} →"),
                ),
            },
        };
        Ok(TargetUpdate {
            field: TargetField::ConditionBound,
            value,
            reason: format!(
                "{why}: {blocked}; {what} cond(X) ≤ κ = {value} (X ⪯ κ x_min I, so ‖x(t)‖ ≤ √κ ‖x(0)‖: overshoot ≤ {:.3})",
                value.sqrt() - 1.0
            ),
        })
    }

    fn tighten_gamma(&self, v: &Violation) -> Option<TargetUpdate> {
        let gt = self.targets.gamma_target()?;
        let s = step_size(self.band, v.severity);
        let new = gt * (1.0 - s);
        Some(TargetUpdate {
            field: TargetField::GammaTarget,
            value: new,
            reason: format!(
                "poor disturbance rejection (‖H_cl‖∞ = {} > {}): tighten γ_target {gt} → {new} (−{:.1} %)",
                v.measured,
                v.target + v.slack,
                s * 100.0
            ),
        })
    }

    /// The standalone action for one requirement violation.
    fn action(&self, v: &Violation) -> std::result::Result<TargetUpdate, String> {
        let s = step_size(self.band, v.severity);
        let why = format!(
            "{} {} violation ({} priority, r = {:.3})",
            v.severity.as_str(),
            v.metric.as_str(),
            v.priority.map_or("-", |p| p.as_str()),
            v.excess
        );
        let mv = match v.metric {
            Metric::Overshoot => match self.lower_alpha(s, &why) {
                AlphaMove::Blocked(n) => return self.tighten_condition(&why, &n),
                done => done,
            },
            Metric::SettlingTime | Metric::DecayRate => self.raise_alpha(s, &why),
            Metric::HInfinityNorm => {
                return self
                    .tighten_gamma(v)
                    .ok_or_else(|| format!("{why}: no γ_target to tighten"))
            }
            Metric::Synthesis | Metric::Stability => {
                return Err(format!("{why}: handled elsewhere"))
            }
        };
        match mv {
            AlphaMove::Done(u) => Ok(u),
            AlphaMove::Blocked(n) => Err(n),
        }
    }
}

impl HeuristicAdapter {
    /// An adapter with the given options.
    ///
    /// # Errors
    /// [`AdaptError::InvalidOption`] for a zero count, `min_improvement` outside [0, 1),
    /// or `stagnation_window` of [`MEMORY_CAPACITY`] or more.
    pub fn new(options: HeuristicOptions) -> Result<Self> {
        options.validate()?;
        Ok(Self { options })
    }

    /// Proposes the next targets after the design of adaptation iteration `iteration`
    /// (from 1), whose violations against the original requirements are `violations`.
    /// `memory` should already hold that design (as the paper's loop does:
    /// `Memory.add` before `refine_specs`).
    ///
    /// # Errors
    /// [`AdaptError::InvalidIteration`] for `iteration = 0`;
    /// [`AdaptError::InvalidOption`] for bad options.
    pub fn propose(
        &self,
        requirements: &Requirements,
        targets: &DesignTargets,
        violations: &[Violation],
        memory: &DesignMemory,
        iteration: u32,
    ) -> Result<Proposal> {
        self.options.validate()?;
        let band = Band::of(iteration)?;
        if violations.is_empty() {
            return Ok(stop(
                StopReason::RequirementsMet,
                "all requirements are met".into(),
            ));
        }
        if iteration >= self.options.max_iterations {
            return Ok(stop(
                StopReason::IterationLimit,
                format!(
                    "iteration {iteration} reached N_max = {}: accept the best design",
                    self.options.max_iterations
                ),
            ));
        }
        // Only failures below the current κ bound the next step from below.
        let kappa_failed = targets.condition_bound().and_then(|cur| {
            memory
                .iter()
                .filter(|r| !r.has_design())
                .filter_map(|r| r.targets.condition_bound())
                .filter(|k| *k < cur)
                .fold(None, |m: Option<f64>, k| Some(m.map_or(k, |m| m.max(k))))
        });
        let ctx = Ctx {
            requirements,
            targets,
            band,
            kappa_failed,
        };
        if violations.iter().any(|v| v.metric == Metric::Synthesis) {
            return Ok(self.on_failure(&ctx, memory));
        }
        if violations.iter().any(|v| v.metric == Metric::Stability) {
            return Ok(on_unstable(&ctx));
        }
        if let Some(msg) = self.stagnation(memory) {
            return Ok(stop(StopReason::NoImprovement, msg));
        }

        let mut reqv: Vec<&Violation> = violations
            .iter()
            .filter(|v| v.metric.requirement().is_some())
            .collect();
        // Highest rank first; the stable sort keeps the canonical order among ties.
        reqv.sort_by_key(|v| std::cmp::Reverse(rank(v)));
        let mut updates = Vec::new();
        let mut notes = Vec::new();
        if band == Band::Small {
            for v in &reqv {
                match ctx.action(v) {
                    Ok(u) => {
                        notes.push(format!(
                            "iterations 1–3: focus on the top violation that a knob can help; {}",
                            u.reason
                        ));
                        updates.push(u);
                        break;
                    }
                    Err(n) => notes.push(n),
                }
            }
        } else {
            self.trade_off(&ctx, &reqv, &mut updates, &mut notes);
        }
        let mut relaxations = Vec::new();
        if band == Band::Large {
            self.relaxations(&ctx, &reqv, memory, &mut relaxations, &mut notes);
        }
        if updates.is_empty()
            && relaxations.is_empty()
            && !floor_can_rise(targets, violations, memory, iteration)
        {
            notes.push(
                "no knob can move in a useful direction and the gamma floor cannot rise: accept the best design".into(),
            );
            return Ok(stop(StopReason::NothingToAdjust, notes.join("; ")));
        }
        if transient_severity(violations).is_some() {
            notes.push(
                "transient violation: the gamma floor rule applies after this proposal".into(),
            );
        }
        Ok(Proposal {
            target_updates: updates,
            requirement_relaxations: relaxations,
            stop: None,
            rationale: notes.join("; "),
        })
    }

    fn trade_off(
        &self,
        ctx: &Ctx<'_>,
        reqv: &[&Violation],
        updates: &mut Vec<TargetUpdate>,
        notes: &mut Vec<String>,
    ) {
        // reqv is sorted by rank, so `find` gives the highest-ranked of each kind.
        let os = reqv.iter().find(|v| v.metric == Metric::Overshoot);
        let up = reqv
            .iter()
            .find(|v| matches!(v.metric, Metric::SettlingTime | Metric::DecayRate));
        let order: Vec<&&Violation> = match (os, up) {
            (Some(o), Some(u)) if rank(o) >= rank(u) => vec![o, u],
            (Some(o), Some(u)) => vec![u, o],
            (Some(o), None) => vec![o],
            (None, Some(u)) => vec![u],
            (None, None) => vec![],
        };
        if order.len() == 2 {
            notes.push(format!(
                "{} and {} pull α in opposite directions: the higher (priority, severity) goes first",
                order[0].metric.as_str(),
                order[1].metric.as_str()
            ));
        }
        for v in order {
            match ctx.action(v) {
                Ok(u) => {
                    notes.push(u.reason.clone());
                    updates.push(u);
                    break;
                }
                Err(n) => notes.push(n),
            }
        }
        if let Some(h) = reqv.iter().find(|v| v.metric == Metric::HInfinityNorm) {
            match ctx.action(h) {
                Ok(u) => {
                    notes.push(u.reason.clone());
                    updates.push(u);
                }
                Err(n) => notes.push(n),
            }
        }
    }

    fn relaxations(
        &self,
        ctx: &Ctx<'_>,
        reqv: &[&Violation],
        memory: &DesignMemory,
        out: &mut Vec<RelaxationRequest>,
        notes: &mut Vec<String>,
    ) {
        let n = self.options.relaxation_persistence;
        for v in reqv {
            let Some(kind) = v.metric.requirement() else {
                continue;
            };
            let Some(req) = ctx.requirements.get(kind) else {
                continue;
            };
            if req.priority() == Priority::Critical || !persisted(memory, v.metric, n) {
                continue;
            }
            let s = step_size(ctx.band, v.severity);
            let original = req.target();
            let cur = ctx
                .targets
                .relaxed_target(kind, ctx.requirements)
                .unwrap_or(original);
            let allowance = req.priority().max_relaxation();
            let new = if kind.is_lower_bound() {
                (cur * (1.0 - s)).max(original * (1.0 - allowance))
            } else {
                (cur * (1.0 + s)).min(original * (1.0 + allowance))
            };
            let relaxes = if kind.is_lower_bound() {
                new < cur
            } else {
                new > cur
            };
            if !relaxes || req.with_target(new).is_err() {
                continue;
            }
            let reason = format!(
                "iterations 8+: feasibility over optimality; {kind} violated in the last {n} designs, relax {} → {} ({} priority allows {} % in total)",
                significant(cur),
                significant(new),
                req.priority().as_str(),
                significant(allowance * 100.0)
            );
            notes.push(reason.clone());
            out.push(RelaxationRequest {
                requirement: kind,
                target: new,
                reason,
            });
        }
    }

    fn on_failure(&self, ctx: &Ctx<'_>, memory: &DesignMemory) -> Proposal {
        let c = memory.consecutive_failures().max(1);
        if c > self.options.max_consecutive_failures {
            return stop(
                StopReason::NothingToAdjust,
                format!("synthesis failed {c} times in a row after relaxing γ, α and x_min_eig: accept the best design"),
            );
        }
        let s = ctx.band.max_change();
        let mut updates = Vec::new();
        let mut notes = vec![format!(
            "synthesis produced no design (failure {c} in a row)"
        )];
        if let Some(k) = ctx.targets.condition_bound() {
            // The conditioning bound is the newest and most restrictive knob: undo half
            // of its last step first (a factor √CONDITION_STEP).
            let new = k * CONDITION_STEP.sqrt();
            let reason =
                format!("relax the conditioning bound first: κ {k} → {new} (×√{CONDITION_STEP})");
            notes.push(reason.clone());
            updates.push(TargetUpdate {
                field: TargetField::ConditionBound,
                value: new,
                reason,
            });
        }
        if let Some(gt) = ctx.targets.gamma_target() {
            let new = gt * (1.0 + s);
            let reason = format!(
                "relax γ first: γ_target {gt} → {new} (+{:.0} %, the band limit)",
                s * 100.0
            );
            notes.push(reason.clone());
            updates.push(TargetUpdate {
                field: TargetField::GammaTarget,
                value: new,
                reason,
            });
        }
        if c >= 2 || updates.is_empty() {
            let why = "then the lowest-priority target: the decay region";
            match ctx.lower_alpha(s, why) {
                AlphaMove::Done(u) => {
                    notes.push(u.reason.clone());
                    updates.push(u);
                }
                AlphaMove::Blocked(n) => {
                    notes.push(n);
                    // The LMI's α is a design target: below the decay-rate requirement it
                    // may still move, because the requirement itself stays checked against
                    // its original value and is reported as violated if missed. A
                    // stabilising best-effort design is worth more than none.
                    let a = ctx.targets.alpha();
                    if a > 0.0 {
                        let new = a * (1.0 - s);
                        let reason = format!(
                            "no design even at the decay-rate bound: α {a} → {new} below it (the decay-rate requirement stays checked and will be reported if missed)"
                        );
                        notes.push(reason.clone());
                        updates.push(TargetUpdate {
                            field: TargetField::Alpha,
                            value: new,
                            reason,
                        });
                    }
                }
            }
        }
        if c >= 3 || updates.is_empty() {
            let x = ctx.targets.x_min_eig();
            let new = x * (1.0 - s);
            let reason = format!("relax the conditioning bound: x_min_eig {x} → {new}");
            notes.push(reason.clone());
            updates.push(TargetUpdate {
                field: TargetField::XMinEig,
                value: new,
                reason,
            });
        }
        Proposal {
            target_updates: updates,
            requirement_relaxations: Vec::new(),
            stop: None,
            rationale: notes.join("; "),
        }
    }

    fn stagnation(&self, memory: &DesignMemory) -> Option<String> {
        let w = self.options.stagnation_window;
        // Needs w + 1 designs; written without `w + 1`, which overflows for usize::MAX.
        if memory.len() <= w {
            return None;
        }
        let recent: Vec<_> = memory.iter().rev().take(w.saturating_add(1)).collect();
        if recent
            .iter()
            .any(|r| !r.has_design() || r.violations.is_empty())
        {
            return None;
        }
        let worst = |r: &crate::memory::DesignRecord| {
            r.violations
                .iter()
                .map(crate::check::Violation::ordering_excess)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let (last, first) = (recent[0], recent[w]);
        let (wl, wf) = (worst(last), worst(first));
        if last.violations.len() >= first.violations.len()
            && wl >= (1.0 - self.options.min_improvement) * wf
        {
            Some(format!(
                "no improvement over the last {w} designs (iterations {}–{}): violations {} → {}, largest excess {wf:.3} → {wl:.3}; accept the best design",
                first.iteration,
                last.iteration,
                first.violations.len(),
                last.violations.len()
            ))
        } else {
            None
        }
    }
}

fn on_unstable(ctx: &Ctx<'_>) -> Proposal {
    let s = ctx.band.max_change();
    let (field, old) = if ctx.targets.alpha() > 0.0 {
        (TargetField::Alpha, ctx.targets.alpha())
    } else {
        (TargetField::XMinEig, ctx.targets.x_min_eig())
    };
    let new = old * (1.0 + s);
    let reason = format!(
        "unstable closed loop from a feasible LMI (numerical trouble): {field} {old} → {new} for more margin"
    );
    Proposal {
        target_updates: vec![TargetUpdate {
            field,
            value: new,
            reason: reason.clone(),
        }],
        requirement_relaxations: Vec::new(),
        stop: None,
        rationale: reason,
    }
}

/// True when `metric` is violated in each of the last `n` records, all with a design.
fn persisted(memory: &DesignMemory, metric: Metric, n: usize) -> bool {
    memory.len() >= n
        && memory
            .iter()
            .rev()
            .take(n)
            .all(|r| r.has_design() && r.violations.iter().any(|v| v.metric == metric))
}

/// Would the gamma-floor rule raise γ_min now?
fn floor_can_rise(
    targets: &DesignTargets,
    violations: &[Violation],
    memory: &DesignMemory,
    iteration: u32,
) -> bool {
    let (Some(sev), Some(gt)) = (transient_severity(violations), targets.gamma_target()) else {
        return false;
    };
    gamma_floor(
        targets.gamma_min(),
        gt,
        sev,
        memory.last_feasible_gamma(),
        iteration,
    )
    .is_ok_and(|f| f.value > targets.gamma_min())
}

/// `x` to 12 significant digits, for messages: 0.1 · 1.1 reads 0.11, not
/// 0.11000000000000001.
fn significant(x: f64) -> String {
    format!("{}", format!("{x:.11e}").parse::<f64>().unwrap_or(x))
}

#[cfg(test)]
mod message_tests {
    use super::significant;

    #[test]
    fn messages_print_values_without_float_noise() {
        assert_eq!(significant(0.1 * 1.1), "0.11");
        assert_eq!(significant(0.1 * 100.0), "10");
        assert_eq!(significant(1.0 / 3.0), "0.333333333333");
        assert_eq!(significant(18.0), "18");
    }
}

#[cfg(test)]
mod stagnation_tests {
    use super::{HeuristicAdapter, HeuristicOptions};
    use crate::check::{Measurements, SynthesisStatus};
    use crate::memory::{DesignMemory, DesignRecord};
    use crate::requirements::Requirements;
    use crate::targets::DesignTargets;

    /// The window arithmetic itself must not overflow, even for options that bypassed
    /// validation (the fields are public): `w + 1` with `w = usize::MAX` used to.
    #[test]
    fn stagnation_test_does_not_overflow_for_any_window() {
        let req = Requirements::from_json(
            r#"{"settling_time": {"target": 16.0, "priority": "medium", "slack": 2.0}}"#,
        )
        .unwrap();
        let t = DesignTargets::from_requirements(&req);
        let m = Measurements {
            synthesis: SynthesisStatus::Optimal,
            stable: true,
            max_re_eig: -0.5,
            gamma: 15.0,
            hinf_tzw: 15.0,
            hinf_disturbance: 6.0,
            settling_time_worst: 30.0,
            settling_time_median: 25.0,
            overshoot_worst: 0.05,
            overshoot_median: 0.02,
            not_settled: 0,
        };
        let mut mem = DesignMemory::new();
        for i in 0..3 {
            mem.push(DesignRecord::checked(i, t.clone(), m.clone(), &req))
                .unwrap();
        }
        let at = |w| HeuristicAdapter {
            options: HeuristicOptions {
                stagnation_window: w,
                ..HeuristicOptions::default()
            },
        };
        // Three identical violating designs: a window of 2 sees no improvement, any
        // longer window has too few designs to judge.
        assert!(at(2).stagnation(&mem).is_some());
        for w in [3, 4, usize::MAX - 1, usize::MAX] {
            assert_eq!(at(w).stagnation(&mem), None, "w = {w}");
        }
    }
}
