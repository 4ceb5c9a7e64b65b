//! The LLM agents: [`LlmInterpreter`] and [`LlmAdvisor`], with their prompts and the
//! tolerant JSON extraction.
//!
//! Each call is
//!
//! ```text
//!   reply  = backend(prompt(input))
//!   value  = first JSON object in reply          (code fences and text around it are skipped)
//!   output = validate(value)                     (s2c-adapt types; for a proposal also the guardrails)
//!   on any failure: output = deterministic(input), fallback = the failure's message
//! ```
//!
//! so a model can only improve on the deterministic agents, never break the pipeline.
//! A proposal counts as rejected when `s2c_adapt::apply_with_floor` would reject any of
//! its items (a non-positive or non-finite value, a lowered gamma floor, an inactive knob,
//! a forbidden relaxation, ...); magnitude limits only clamp, as for the heuristic.
//!
//! What a model says is not taken on trust:
//! - **Requirements are checked against the text** ([`check_against_text`]): every
//!   target must be in its plausible range ([`PLAUSIBLE`]), agree within 1 % with the
//!   rule-based reading where that reads the same requirement, or else be one of the
//!   numbers of the text (in any of its units); a requirement the rules read and the
//!   model left out is a mismatch too. "H∞ norm less than 20" answered with 1e-9 or
//!   1e308 falls back to the rules, and the reason says why.
//! - **Stop claims are checked against the measurements** ([`check_stop_claim`]):
//!   `requirements_met` while the last design violates a requirement, or
//!   `no_improvement` before there are two designs to compare, is a false claim; the
//!   proposal is ignored and the heuristic answers, with the reason recorded.
//! - **Update lists are de-duplicated and capped** ([`tidy_proposal`]): the first update
//!   of each knob and the first relaxation of each requirement are kept, at most
//!   [`MAX_UPDATES`] items in all, reasons cut at [`MAX_REASON_CHARS`] characters and
//!   the rationale at [`MAX_RATIONALE_CHARS`]; what was dropped is noted in the
//!   rationale.
//! - **Every call goes through the run's [`CallGuard`]** (budget and circuit breaker,
//!   shared by the SpecInt and Adapt agents of a run with [`LlmInterpreter::with_guard`]
//!   and [`LlmAdvisor::with_guard`]); any of the failures above counts against it.
//!
//! The prompts restate, in our words, the content of the paper's SpecIntAgent and
//! AdaptAgent prompts (output JSON shape, interpretation rules, adaptation strategy,
//! iteration bands), with s2c's own defaults (docs/method.md §7) and guardrails (docs/method.md §5),
//! and each states the JSON schema it expects.
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "Agent Prompts" (SpecIntAgent, AdaptAgent).
//! - docs/method.md §5 (guardrails, two layers) and §7 (defaults).

use std::sync::Mutex;
use std::time::Instant;

use s2c_adapt::{apply_with_floor, Band, Proposal, RequirementKind, Requirements, StopReason};
use serde_json::Value;

use crate::error::AgentError;
use crate::guard::CallGuard;
use crate::heuristic::HeuristicAdvisor;
use crate::rules::RuleBasedInterpreter;
use crate::traits::{AdviceRequest, ChatBackend, DesignAdvisor, SpecInterpreter};
use crate::types::{Advice, ChatRequest, Interpretation, Message, PlantSummary, Provenance, Usage};

/// Finds the JSON object in a model's reply: the whole text, else the first fenced code
/// block that parses, else the first `{` (of the first 64) from which an object parses.
///
/// ```
/// let v = s2c_agent::llm::extract_json("Sure:\n```json\n{\"a\": 1}\n```\nDone.")?;
/// assert_eq!(v["a"], 1);
/// # Ok::<(), s2c_agent::AgentError>(())
/// ```
///
/// # Errors
/// [`AgentError::InvalidJson`] with an excerpt of the reply.
pub fn extract_json(text: &str) -> Result<Value, AgentError> {
    let obj = |s: &str| match serde_json::from_str::<Value>(s.trim()) {
        Ok(v @ Value::Object(_)) => Some(v),
        _ => None,
    };
    if let Some(v) = obj(text) {
        return Ok(v);
    }
    // Fenced blocks: ```json ... ``` or ``` ... ```.
    let mut rest = text;
    while let Some(a) = rest.find("```") {
        let after = &rest[a + 3..];
        let body_start = after.find('\n').map_or(0, |n| n + 1);
        let body = &after[body_start..];
        let Some(b) = body.find("```") else { break };
        if let Some(v) = obj(&body[..b]) {
            return Ok(v);
        }
        rest = &body[b + 3..];
    }
    // Bounded: a huge reply full of unclosed braces must not take quadratic time.
    for (i, _) in text.match_indices('{').take(64) {
        let mut it = serde_json::Deserializer::from_str(&text[i..]).into_iter::<Value>();
        if let Some(Ok(v @ Value::Object(_))) = it.next() {
            return Ok(v);
        }
    }
    let mut e: String = text.chars().take(120).collect();
    if text.chars().count() > 120 {
        e.push('…');
    }
    Err(AgentError::InvalidJson {
        context: "model reply".into(),
        message: format!("no JSON object found in {e:?}"),
    })
}

/// The SpecInt system prompt.
pub const SPECINT_SYSTEM_PROMPT: &str = r#"You are a control engineer who turns plain-language requirements into numeric specifications for H-infinity state-feedback synthesis.

Answer with a single JSON object and nothing else. Its keys are some of the four below; leave a key out when the text does not ask for it. Each value is an object {"target": <number>, "priority": "critical" | "high" | "medium" | "low", "slack": <number>}.
  "h_infinity_norm": upper bound on the disturbance-rejection norm ||C1 (sI - A - B2 K)^-1 B1||_inf (no unit)
  "settling_time":   upper bound on the worst 2 % settling time, in seconds
  "overshoot":       upper bound on the worst overshoot, as a fraction (0.10 means 10 %)
  "decay_rate":      lower bound on -max Re(eig(A + B2 K)), in 1/s
A requirement is met when value <= target + slack (decay_rate: value >= target - slack).

How to read the text:
- A stated number always wins over a descriptive word: "fast settling (target 16 s)" means 16 s.
- Convert units: ms and min to seconds, percentages to fractions. An overshoot tolerance given in percent is in points (5 % means 0.05).
- "tolerance", "slack" and "±" set the slack: "16 seconds with 2 s tolerance" is target 16, slack 2.
- Only when no number is given: "fast" means a settling time of 2-3 s (target 2, slack 1); "smooth" means an overshoot of 5-10 % (target 0.05, slack 0.05); "strongly reject disturbances" means an H-infinity norm of 1.5-2.0 (target 1.5, slack 0.5).
- Priority: the one the text states ("high priority", "critical", "low priority", ...). When it states none: high for h_infinity_norm and overshoot, medium for settling_time and decay_rate.
- Slack: when the text gives none: 10 % of the target for h_infinity_norm, 0 for settling_time and decay_rate, 0.05 for overshoot.
- Never invent a requirement the text does not contain. If no requirement can be read, answer {}.

One more key, also only when the text asks for it: "controller", the structure of the controller, as {"kind": "state_feedback" | "output_feedback", "quote": <the exact words of the text that ask for it>}. Output feedback means the controller may use only the measured outputs y ("only the outputs are measured", "using measurements y", "the states are not measured"); state feedback means every state is measured ("full state feedback", "all states are measured")."#;

/// The Adapt system prompt.
pub const ADAPT_SYSTEM_PROMPT: &str = r#"You refine the design targets of an iterative H-infinity state-feedback design after each verification, so that the next design meets the user's requirements.

The user's requirements are fixed. You move the design targets of the LMI synthesis:
  gamma_target: upper bound on the certified H-infinity level gamma
  gamma_min:    the gamma floor, a lower bound on gamma; raising it trades disturbance rejection for calmer transients. It never decreases and stays at most 0.9 gamma_target.
  alpha:        decay rate of the LMI region Re(eig) < -alpha; larger is faster but tends to more overshoot
  x_min_eig:    lower bound on the eigenvalues of the Lyapunov matrix X (conditioning)
  condition_bound: kappa >= 1, bounds cond(X) <= kappa; it certifies ||x(t)|| <= sqrt(kappa) ||x(0)||, so lowering it reduces the state-norm overshoot at a cost in gamma (none until set; it moves by at most a factor 3 per iteration)

Strategy:
- Overshoot too high: trade speed for damping by lowering alpha (not below the decay-rate requirement's target - slack), or set/lower condition_bound (30 is a loose first bound, 3 a tight one); a settling-time requirement may be relaxed by 15-20 % where its priority allows; the gamma floor may rise a little.
- Settling time too long or decay rate too low: raise alpha.
- Poor disturbance rejection: tighten gamma_target by 10-15 %; time-domain requirements may need relaxing.
- Infeasible or failed synthesis: relax gamma_target by 20-30 % first, then the lowest-priority target.
- Step size by iteration: 1-3 small (5-10 %), focus on the highest-priority violation; 4-7 medium (10-20 %), trade off conflicting requirements; 8 and later large (20-40 %), feasibility over optimality.
- Recommend stopping when every requirement is met, when the last designs brought no improvement, or when the remaining violation is a limitation of the synthesis method.

Guardrails (a proposal that breaks one is discarded): every value positive and finite; a knob changes by at most 10 % in iterations 1-3, 20 % in 4-7, 40 % from 8 on (larger steps are clamped); gamma_min never decreases; gamma_target and gamma_min only exist with an h_infinity_norm requirement, alpha only when it is positive; a critical requirement is never relaxed; in total a high-priority requirement may be relaxed by at most 10 %, medium 25 %, low 50 %.

Answer with a single JSON object and nothing else, of this shape:
{"target_updates": [{"field": "gamma_target" | "gamma_min" | "alpha" | "x_min_eig" | "condition_bound", "value": <number>, "reason": <string>}],
 "requirement_relaxations": [{"requirement": "h_infinity_norm" | "settling_time" | "overshoot" | "decay_rate", "target": <number>, "reason": <string>}],
 "stop": null | "requirements_met" | "no_improvement" | "nothing_to_adjust" | "iteration_limit" | "limitation_identified",
 "rationale": <string>}"#;

/// The messages of a SpecInt request.
pub fn specint_messages(text: &str, plant: &PlantSummary) -> Vec<Message> {
    vec![
        Message::system(SPECINT_SYSTEM_PROMPT),
        Message::user(format!(
            "{}\n\nRequirements:\n{}\n\nReturn the JSON object.",
            plant.to_prompt_text(),
            text.trim()
        )),
    ]
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "inf".into()
    }
}

/// The messages of an Adapt request.
///
/// # Errors
/// [`AgentError::Adapt`] for iteration 0.
pub fn adapt_messages(r: &AdviceRequest<'_>) -> Result<Vec<Message>, AgentError> {
    let band = Band::of(r.iteration)?;
    let (lo, hi) = band.step_range();
    let mut u = format!(
        "Iteration {} (steps of {:.0}-{:.0} %, at most {:.0} % per knob).\n{}\n\n",
        r.iteration,
        lo * 100.0,
        hi * 100.0,
        band.max_change() * 100.0,
        r.plant.to_prompt_text()
    );
    u.push_str("Requirements (fixed):\n");
    for q in r.requirements.iter() {
        u.push_str(&format!(
            "  - {}: target {}, slack {}, priority {}\n",
            q.kind(),
            num(q.target()),
            num(q.slack()),
            q.priority().as_str()
        ));
    }
    let t = r.targets;
    u.push_str(&format!(
        "Current design targets: gamma_target = {}, gamma_min = {}, alpha = {}, x_min_eig = {}, condition_bound = {}\n",
        t.gamma_target().map_or("none".to_string(), num),
        num(t.gamma_min()),
        num(t.alpha()),
        num(t.x_min_eig()),
        t.condition_bound().map_or("none".to_string(), num)
    ));
    for rel in t.relaxations() {
        u.push_str(&format!(
            "  (relaxed earlier: {} {} -> {})\n",
            rel.requirement,
            num(rel.old),
            num(rel.new)
        ));
    }
    u.push_str("Violations of the last design:\n");
    if r.violations.is_empty() {
        u.push_str("  none\n");
    }
    for v in r.violations {
        let bound = if v.metric == s2c_adapt::Metric::DecayRate {
            format!("at least {} - slack {}", num(v.target), num(v.slack))
        } else {
            format!("at most {} + slack {}", num(v.target), num(v.slack))
        };
        let excess = if v.excess.is_finite() {
            crate::rules::format_significant(v.excess, 3)
        } else {
            "inf".into()
        };
        u.push_str(&format!(
            "  - {}: measured {}, required {bound}, relative excess {excess}, severity {}, priority {}\n",
            v.metric.as_str(),
            num(v.measured),
            v.severity.as_str(),
            v.priority.map_or("-", |p| p.as_str())
        ));
    }
    u.push_str("Design history (oldest first):\n");
    for d in r.memory.iter() {
        let m = &d.measurements;
        if d.has_design() {
            u.push_str(&format!(
                "  - iteration {}: gamma {}, ||H_cl|| {}, max Re eig {}, overshoot {}, settling {} s, violations {}\n",
                d.iteration,
                num(m.gamma),
                num(m.hinf_disturbance),
                num(m.max_re_eig),
                num(m.overshoot_worst),
                num(m.settling_time_worst),
                d.violations.len()
            ));
        } else {
            u.push_str(&format!(
                "  - iteration {}: synthesis failed ({:?})\n",
                d.iteration, m.synthesis
            ));
        }
    }
    u.push_str("\nReturn the JSON object.");
    Ok(vec![Message::system(ADAPT_SYSTEM_PROMPT), Message::user(u)])
}

fn schema(context: &str, e: impl std::fmt::Display) -> AgentError {
    AgentError::Schema {
        context: context.into(),
        message: e.to_string(),
    }
}

/// Reads the requirements and the controller structure from a SpecInt reply to `text`.
///
/// The reply's optional `"controller"` entry, `{"kind": "state_feedback" |
/// "output_feedback", "quote": "<the words of the text>"}`, is taken out before the
/// requirements are read (a `null` one is no entry). Its quote must occur in `text`
/// (ignoring case and surrounding white space): a structure the text does not ask for is
/// an answer s2c does not use.
///
/// ```
/// let text = "H-infinity below 3; only the outputs are measured";
/// let reply = r#"{"h_infinity_norm": {"target": 3, "priority": "high", "slack": 0.3},
///   "controller": {"kind": "output_feedback", "quote": "only the outputs are measured"}}"#;
/// let (r, c) = s2c_agent::llm::parse_specint_reply(reply, text).unwrap();
/// assert!(r.get(s2c_adapt::RequirementKind::HInfinityNorm).is_some());
/// assert_eq!(c.unwrap().kind, s2c_agent::structure::ControllerKind::OutputFeedback);
/// let made_up = reply.replace("only the outputs are measured", "no sensors at all");
/// assert!(s2c_agent::llm::parse_specint_reply(&made_up, text).is_err());
/// ```
pub fn parse_specint_reply(
    reply: &str,
    text: &str,
) -> Result<(Requirements, Option<crate::structure::ControllerRequest>), AgentError> {
    use crate::structure::{ControllerKind, ControllerRequest};
    let mut v = extract_json(reply)?;
    let entry = v.as_object_mut().and_then(|o| o.remove("controller"));
    let controller = match entry {
        None | Some(Value::Null) => None,
        Some(c) => {
            let kind = match c.get("kind").and_then(Value::as_str) {
                Some("state_feedback") => ControllerKind::StateFeedback,
                Some("output_feedback") => ControllerKind::OutputFeedback,
                _ => {
                    return Err(schema(
                        "model reply (controller)",
                        format!("controller.kind must be \"state_feedback\" or \"output_feedback\", found {c}"),
                    ))
                }
            };
            let quote = c
                .get("quote")
                .and_then(Value::as_str)
                .map(str::trim)
                .filter(|q| !q.is_empty())
                .ok_or_else(|| {
                    schema(
                        "model reply (controller)",
                        format!("controller.quote must be the words of the text that ask for it, found {c}"),
                    )
                })?;
            if !text.to_lowercase().contains(&quote.to_lowercase()) {
                return Err(AgentError::TextMismatch {
                    field: "controller.quote".into(),
                    reason: format!("{quote:?} is not in the requirement text"),
                });
            }
            Some(ControllerRequest {
                kind,
                quote: quote.to_string(),
            })
        }
    };
    let r = Requirements::from_value(&v).map_err(|e| schema("model reply (requirements)", e))?;
    Ok((r, controller))
}

/// Reads requirements from a model's reply.
///
/// # Errors
/// [`AgentError::InvalidJson`] or [`AgentError::Schema`].
pub fn parse_requirements_reply(text: &str) -> Result<Requirements, AgentError> {
    let v = extract_json(text)?;
    Requirements::from_value(&v).map_err(|e| schema("model reply (requirements)", e))
}

/// The plausible range of each requirement's target in a model's answer (inclusive):
/// H∞ norm 1e-6…1e9, settling time 1e-9…1e7 s, overshoot 1e-6…10 (a fraction, so up to
/// 1000 %), decay rate 1e-9…1e6 1/s. A slack must be finite, non-negative and at most
/// 10 × the target (the decay rate: at most the target).
pub const PLAUSIBLE: [(RequirementKind, f64, f64); 4] = [
    (RequirementKind::HInfinityNorm, 1e-6, 1e9),
    (RequirementKind::SettlingTime, 1e-9, 1e7),
    (RequirementKind::Overshoot, 1e-6, 10.0),
    (RequirementKind::DecayRate, 1e-9, 1e6),
];

/// Relative agreement asked of a model's target with the text's reading.
const AGREE: f64 = 0.01;

/// Numbers of `text` in every unit it could mean: seconds from ns…days, fractions from
/// percent, γ from dB; plus the qualitative defaults of the prompt (2 s, 1 s, 0.05, 1.5,
/// 0.5).
fn text_numbers(text: &str) -> Vec<f64> {
    let mut raw = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b',') {
                i += 1;
            }
            // An exponent: 1e-9, 1.2E+05.
            if i + 1 < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    while j < b.len() && b[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let lit: String = text[start..i]
                .trim_end_matches(['.', ','])
                .chars()
                .filter(|c| *c != ',')
                .collect();
            if let Ok(v) = lit.parse::<f64>() {
                raw.push(v);
                // "1.2×10^5": the mantissa times a power of ten.
                if let Some(rest) = text[i..]
                    .strip_prefix("×10^")
                    .or(text[i..].strip_prefix("x10^"))
                {
                    let exp: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_digit() || *c == '-' || *c == '+')
                        .collect();
                    if let Ok(e) = exp.parse::<i32>() {
                        raw.push(v * 10f64.powi(e.clamp(-300, 300)));
                    }
                }
            }
        } else {
            i += 1;
        }
    }
    let mut out = vec![2.0, 1.0, 0.05, 1.5, 0.5];
    for v in raw.into_iter().take(256) {
        for f in [1.0, 1e-2, 1e-3, 1e-6, 1e-9, 60.0, 3600.0, 86_400.0] {
            out.push(v * f);
        }
        out.push(10f64.powf(v / 20.0));
    }
    out.retain(|x| x.is_finite());
    out
}

fn agrees(a: f64, b: f64) -> bool {
    (a - b).abs() <= AGREE * a.abs().max(b.abs())
}

/// Checks a model's requirements against the text they were read from (module docs):
/// plausible magnitudes, agreement with the rule-based reading `rules` where it reads
/// the same requirement (`None` when the rules cannot read the text), else a number of
/// the text; and no requirement of the rules left out.
///
/// ```
/// use s2c_agent::{llm::check_against_text, RuleBasedInterpreter};
/// use s2c_adapt::Requirements;
/// let text = "H-infinity norm less than 20";
/// let rules = RuleBasedInterpreter.parse(text).ok();
/// let ok = Requirements::from_json(r#"{"h_infinity_norm": {"target": 20}}"#)?;
/// assert!(check_against_text(&ok, text, rules.as_ref()).is_ok());
/// let tiny = Requirements::from_json(r#"{"h_infinity_norm": {"target": 1e-9}}"#)?;
/// let e = check_against_text(&tiny, text, rules.as_ref()).unwrap_err();
/// assert!(e.to_string().contains("h_infinity_norm.target"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`AgentError::Implausible`] or [`AgentError::TextMismatch`] naming the field.
pub fn check_against_text(
    model: &Requirements,
    text: &str,
    rules: Option<&Requirements>,
) -> Result<(), AgentError> {
    let shown = |x: f64| crate::rules::format_significant(x, 6);
    for q in model.iter() {
        let kind = q.kind();
        let (lo, hi) = PLAUSIBLE
            .iter()
            .find(|(k, _, _)| *k == kind)
            .map_or((0.0, f64::INFINITY), |(_, lo, hi)| (*lo, *hi));
        let t = q.target();
        if !(t.is_finite() && (lo..=hi).contains(&t)) {
            return Err(AgentError::Implausible {
                field: format!("{kind}.target"),
                value: t,
                reason: format!("outside the plausible range {lo:e} to {hi:e}"),
            });
        }
        let s = q.slack();
        let s_max = if kind.is_lower_bound() { t } else { 10.0 * t };
        if !(s.is_finite() && (0.0..=s_max).contains(&s)) {
            return Err(AgentError::Implausible {
                field: format!("{kind}.slack"),
                value: s,
                reason: format!("outside 0 to {} (the target is {})", shown(s_max), shown(t)),
            });
        }
        match rules.and_then(|r| r.get(kind)) {
            Some(rq) if !agrees(t, rq.target()) => {
                return Err(AgentError::TextMismatch {
                    field: format!("{kind}.target"),
                    reason: format!(
                        "the model says {}, the text reads as {}",
                        shown(t),
                        shown(rq.target())
                    ),
                })
            }
            Some(_) => {}
            None => {
                if !text_numbers(text).iter().any(|&x| agrees(t, x)) {
                    return Err(AgentError::TextMismatch {
                        field: format!("{kind}.target"),
                        reason: format!(
                            "the model says {}, a number the text does not contain in any unit",
                            shown(t)
                        ),
                    });
                }
            }
        }
    }
    if let Some(r) = rules {
        if let Some(missing) = r.iter().find(|q| model.get(q.kind()).is_none()) {
            return Err(AgentError::TextMismatch {
                field: missing.kind().to_string(),
                reason: format!(
                    "the text asks for {} (target {}) and the model's answer has none",
                    missing.kind(),
                    shown(missing.target())
                ),
            });
        }
    }
    Ok(())
}

/// Checks a stop recommendation against the measurements of the request (module docs).
///
/// # Errors
/// [`AgentError::FalseStopClaim`]: `requirements_met` while the last design has
/// violations, `no_improvement` with fewer than two designs in memory.
pub fn check_stop_claim(p: &Proposal, r: &AdviceRequest<'_>) -> Result<(), AgentError> {
    match p.stop {
        Some(StopReason::RequirementsMet) if !r.violations.is_empty() => {
            let names: Vec<&str> = r.violations.iter().map(|v| v.metric.as_str()).collect();
            Err(AgentError::FalseStopClaim {
                claim: "requirements_met".into(),
                reason: format!("the last design violates {}", names.join(", ")),
            })
        }
        Some(StopReason::NoImprovement) if r.memory.len() < 2 => Err(AgentError::FalseStopClaim {
            claim: "no_improvement".into(),
            reason: format!("{} design(s) so far, nothing to compare", r.memory.len()),
        }),
        _ => Ok(()),
    }
}

/// The most target updates plus relaxations kept from one proposal.
pub const MAX_UPDATES: usize = 16;
/// The longest reason kept for one update, characters.
pub const MAX_REASON_CHARS: usize = 200;
/// The longest rationale kept, characters.
pub const MAX_RATIONALE_CHARS: usize = 1000;

fn cut(s: &mut String, n: usize) -> bool {
    if s.chars().count() <= n {
        return false;
    }
    *s = s.chars().take(n).collect::<String>() + "…";
    true
}

/// De-duplicates and caps a model's proposal (module docs): the first update of each
/// knob and the first relaxation of each requirement, at most [`MAX_UPDATES`] in all,
/// strings cut; a note of what was dropped is appended to the rationale.
pub fn tidy_proposal(mut p: Proposal) -> Proposal {
    let n_updates = p.target_updates.len();
    let n_relax = p.requirement_relaxations.len();
    let mut seen = Vec::new();
    p.target_updates.retain(|u| {
        let new = !seen.contains(&u.field);
        seen.push(u.field);
        new
    });
    let mut seen = Vec::new();
    p.requirement_relaxations.retain(|r| {
        let new = !seen.contains(&r.requirement);
        seen.push(r.requirement);
        new
    });
    p.target_updates.truncate(MAX_UPDATES);
    p.requirement_relaxations
        .truncate(MAX_UPDATES.saturating_sub(p.target_updates.len()));
    let mut cut_any = false;
    for u in &mut p.target_updates {
        cut_any |= cut(&mut u.reason, MAX_REASON_CHARS);
    }
    for r in &mut p.requirement_relaxations {
        cut_any |= cut(&mut r.reason, MAX_REASON_CHARS);
    }
    cut_any |= cut(&mut p.rationale, MAX_RATIONALE_CHARS);
    let dropped = n_updates + n_relax - p.target_updates.len() - p.requirement_relaxations.len();
    if dropped > 0 || cut_any {
        let mut note = String::from(" [s2c:");
        if dropped > 0 {
            note.push_str(&format!(" dropped {dropped} duplicate or excess item(s);"));
        }
        if cut_any {
            note.push_str(" long text cut;");
        }
        note.pop();
        note.push(']');
        p.rationale.push_str(&note);
    }
    p
}

/// Reads a proposal from a model's reply, de-duplicates and caps it
/// ([`tidy_proposal`]) and checks it against the guardrails.
///
/// # Errors
/// [`AgentError::InvalidJson`], [`AgentError::Schema`], or [`AgentError::Guardrail`]
/// listing the rules broken.
pub fn parse_proposal_reply(text: &str, r: &AdviceRequest<'_>) -> Result<Proposal, AgentError> {
    let v = extract_json(text)?;
    let p: Proposal = serde_json::from_value(v).map_err(|e| schema("model reply (proposal)", e))?;
    let p = tidy_proposal(p);
    // An error here can only come from the request's input (which the heuristic then
    // reports) or from what the proposal did to the targets: either way, not this answer.
    let applied = apply_with_floor(
        r.targets,
        &p,
        r.requirements,
        r.violations,
        r.memory.last_feasible_gamma(),
        r.iteration,
    )
    .map_err(|e| AgentError::Guardrail(format!("applying the proposal failed: {e}")))?;
    if !applied.rejected.is_empty() {
        let why: Vec<String> = applied
            .rejected
            .iter()
            .map(|x| format!("{} ({})", x.rule, x.detail))
            .collect();
        return Err(AgentError::Guardrail(why.join("; ")));
    }
    Ok(p)
}

/// The provenance of a used answer: the model the reply names, else (a server that sent
/// an empty name) the backend's.
fn answered_by(reported: String, backend: &impl ChatBackend) -> Provenance {
    let model = if reported.trim().is_empty() {
        backend.model()
    } else {
        reported
    };
    Provenance::Llm { model }
}

fn add(totals: &Mutex<Usage>, u: Usage) {
    if let Ok(mut t) = totals.lock() {
        *t += u;
    }
}

/// A SpecInt agent that asks a model and falls back to the [`RuleBasedInterpreter`].
#[derive(Debug)]
pub struct LlmInterpreter<B: ChatBackend> {
    backend: B,
    /// The deterministic interpreter used on fallback.
    pub fallback: RuleBasedInterpreter,
    /// Completion token limit sent with each request (`None`: the backend's default).
    pub max_tokens: Option<u32>,
    totals: Mutex<Usage>,
    guard: CallGuard,
}

impl<B: ChatBackend> LlmInterpreter<B> {
    /// An interpreter over `backend`, with its own [`CallGuard`] of default limits.
    pub fn new(backend: B) -> Self {
        Self {
            backend,
            fallback: RuleBasedInterpreter,
            max_tokens: None,
            totals: Mutex::new(Usage::default()),
            guard: CallGuard::default(),
        }
    }

    /// The same interpreter under `guard` (share one guard between the agents of a run).
    pub fn with_guard(mut self, guard: CallGuard) -> Self {
        self.guard = guard;
        self
    }

    /// The guard of its calls.
    pub fn guard(&self) -> &CallGuard {
        &self.guard
    }

    /// The backend.
    pub fn backend(&self) -> &B {
        &self.backend
    }

    /// The request sent for `text`.
    pub fn request(&self, text: &str, plant: &PlantSummary) -> ChatRequest {
        ChatRequest {
            messages: specint_messages(text, plant),
            json_response: true,
            temperature: 0.0,
            max_tokens: self.max_tokens,
        }
    }
}

impl<B: ChatBackend> SpecInterpreter for LlmInterpreter<B> {
    fn interpret(&self, text: &str, plant: &PlantSummary) -> Result<Interpretation, AgentError> {
        // The rules' reading: what the model's answer is checked against.
        let rules = self.fallback.parse(text);
        let mut raw = None;
        let mut usage = Usage::default();
        let outcome = match self.guard.admit() {
            Err(e) => Err(e),
            Ok(limit) => {
                let t = Instant::now();
                let m = self
                    .backend
                    .complete_within(&self.request(text, plant), limit);
                add(&self.totals, m.usage);
                usage = m.usage;
                let outcome = m.result.and_then(|c| {
                    raw = Some(c.text.clone());
                    let (r, controller) = parse_specint_reply(&c.text, text)?;
                    check_against_text(&r, text, rules.as_ref().ok())?;
                    Ok((r, controller, c.model))
                });
                self.guard.record(outcome.is_ok(), t.elapsed());
                outcome
            }
        };
        match outcome {
            Ok((requirements, controller, model)) => Ok(Interpretation {
                requirements,
                provenance: answered_by(model, &self.backend),
                raw_reply: raw,
                fallback: None,
                usage,
                // A model that names no structure leaves the rules' reading standing.
                controller: controller.or_else(|| crate::structure::controller_request(text)),
            }),
            Err(e) => Ok(Interpretation {
                requirements: rules?,
                provenance: crate::types::Provenance::RuleBased,
                raw_reply: raw,
                fallback: Some(format!("{e}; used the rule-based interpreter")),
                usage,
                controller: crate::structure::controller_request(text),
            }),
        }
    }

    fn name(&self) -> String {
        format!("llm:{}", self.backend.model())
    }

    fn usage(&self) -> Usage {
        self.totals.lock().map(|u| *u).unwrap_or_default()
    }
}

/// An Adapt agent that asks a model and falls back to the [`HeuristicAdvisor`].
#[derive(Debug)]
pub struct LlmAdvisor<B: ChatBackend> {
    backend: B,
    /// The deterministic advisor used on fallback.
    pub fallback: HeuristicAdvisor,
    /// Completion token limit sent with each request.
    pub max_tokens: Option<u32>,
    totals: Mutex<Usage>,
    guard: CallGuard,
}

impl<B: ChatBackend> LlmAdvisor<B> {
    /// An advisor over `backend`, with its own [`CallGuard`] of default limits.
    pub fn new(backend: B) -> Self {
        Self {
            backend,
            fallback: HeuristicAdvisor::default(),
            max_tokens: None,
            totals: Mutex::new(Usage::default()),
            guard: CallGuard::default(),
        }
    }

    /// The same advisor under `guard` (share one guard between the agents of a run).
    pub fn with_guard(mut self, guard: CallGuard) -> Self {
        self.guard = guard;
        self
    }

    /// The guard of its calls.
    pub fn guard(&self) -> &CallGuard {
        &self.guard
    }

    /// The backend.
    pub fn backend(&self) -> &B {
        &self.backend
    }
}

impl<B: ChatBackend> DesignAdvisor for LlmAdvisor<B> {
    fn advise(&self, r: &AdviceRequest<'_>) -> Result<Advice, AgentError> {
        // Bad input (iteration 0) is an error whoever advises.
        let messages = adapt_messages(r)?;
        let req = ChatRequest {
            messages,
            json_response: true,
            temperature: 0.0,
            max_tokens: self.max_tokens,
        };
        let mut raw = None;
        let mut usage = Usage::default();
        let outcome = match self.guard.admit() {
            Err(e) => Err(e),
            Ok(limit) => {
                let t = Instant::now();
                let m = self.backend.complete_within(&req, limit);
                add(&self.totals, m.usage);
                usage = m.usage;
                let outcome = m.result.and_then(|c| {
                    raw = Some(c.text.clone());
                    let p = parse_proposal_reply(&c.text, r)?;
                    check_stop_claim(&p, r)?;
                    Ok((p, c.model))
                });
                self.guard.record(outcome.is_ok(), t.elapsed());
                outcome
            }
        };
        match outcome {
            Ok((proposal, model)) => Ok(Advice {
                proposal,
                proposer: answered_by(model, &self.backend),
                raw_reply: raw,
                fallback: None,
                usage,
                probes: Vec::new(),
            }),
            Err(e) => {
                let mut out = self.fallback.advise(r)?;
                out.raw_reply = raw;
                out.fallback = Some(format!("{e}; used the heuristic advisor"));
                out.usage = usage;
                Ok(out)
            }
        }
    }

    fn name(&self) -> String {
        format!("llm:{}", self.backend.model())
    }

    fn usage(&self) -> Usage {
        self.totals.lock().map(|u| *u).unwrap_or_default()
    }
}
