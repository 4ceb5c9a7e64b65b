//! # s2c-adapt
//!
//! The deterministic core of the Adapt role of s2c: requirements, design targets,
//! violations, the gamma-floor guardrail, the heuristic adapter, guardrails on any
//! proposal, and the design memory. Language-model agents (another crate) only *propose*;
//! this crate decides what is applied, so a weak or broken model cannot push the loop
//! outside safe bounds.
//!
//! One adaptation step of the loop (docs/method.md §5, paper Algorithm "S2C Iterative Design
//! Pipeline"), for iteration `i ≥ 1`:
//!
//! ```text
//!   V_i      = check(R, M_i)                        against the ORIGINAL requirements R
//!   memory  ← memory + (i, T_i, M_i, V_i)           last 20 designs
//!   P_i      = adapter.propose(R, T_i, V_i, memory, i)
//!   T_{i+1}  = apply_with_floor(T_i, P_i, R, V_i, γ_last, i)
//!            = raise_gamma_floor(apply(T_i, P_i, R, i), V_i, γ_last, i)
//!   stop when P_i.stop is set; if V ≠ ∅ then, return memory.best()
//! ```
//!
//! - [`requirements`]: what the user asked for (paper SpecInt JSON), fixed.
//! - [`targets`]: the knobs γ_target, γ_min, α, x_min_eig, with change history.
//! - [`mod@check`]: measurements and violations with the severity of docs/method.md §4.
//! - [`floor`]: the gamma floor of docs/method.md §5.
//! - [`proposal`] and [`heuristic`]: proposals and the deterministic adapter.
//! - [`guard`]: the guardrails every proposal goes through.
//! - [`memory`]: the last 20 designs and the best one.
//!
//! ```
//! use s2c_adapt::*;
//! let req = Requirements::from_json(r#"{
//!   "settling_time": {"target": 16.0, "priority": "medium", "slack": 2.0},
//!   "overshoot": {"target": 0.1, "priority": "high", "slack": 0.05},
//!   "h_infinity_norm": {"target": 20.0, "priority": "high", "slack": 2.0}}"#)?;
//! let t0 = DesignTargets::from_requirements(&req);
//! // NN1, iteration 0 of the paper's table: γ = 14.64, OS 93.9 %, T_s 18.6 s, ‖H_cl‖∞ 6.57.
//! let m = Measurements { synthesis: SynthesisStatus::Optimal, stable: true,
//!     max_re_eig: -0.21, gamma: 14.64, hinf_tzw: 14.6, hinf_disturbance: 6.57,
//!     settling_time_worst: 18.6, settling_time_median: 12.0,
//!     overshoot_worst: 0.939, overshoot_median: 0.5, not_settled: 0 };
//! let mut memory = DesignMemory::new();
//! memory.push(DesignRecord::checked(0, t0.clone(), m, &req))?;
//! let v = memory.last().unwrap().violations.clone();
//! let p = HeuristicAdapter::default().propose(&req, &t0, &v, &memory, 1)?;
//! let t1 = apply_with_floor(&t0, &p, &req, &v, memory.last_feasible_gamma(), 1)?.targets;
//! assert!((t1.gamma_min() - 18.0).abs() < 1e-12); // the paper's γ_min = 18
//! # Ok::<(), AdaptError>(())
//! ```
//!
//! # References
//! - S2C paper: "From Natural Language to Certified H-infinity Controllers: Integrating
//!   LLM Agents with LMI-Based Synthesis" (`s2c-paper.tex`): §"AdaptAgent",
//!   §"Gamma-Floor Guardrails", Appendices "Agent Prompts", "NN1 Showcase" and
//!   "Extended Algorithms".
//! - docs/method.md (this project): §4 (verification, severity), §5 (adaptation, gamma
//!   floor), §7 (SpecInt defaults).
#![warn(missing_docs)]

pub mod check;
pub mod error;
pub mod floor;
pub mod guard;
pub mod heuristic;
pub mod memory;
pub mod proposal;
pub mod requirements;
pub mod targets;

pub use check::{
    check, check_on, excess_sum, judge, Basis, CertifiedBounds, Judgement, Measurements, Metric,
    Severity, SynthesisStatus, Verdict, Violation,
};
pub use error::{AdaptError, Result};
pub use floor::{base_fraction, gamma_floor, history_multiplier, transient_severity, GammaFloor};
pub use guard::{
    apply, apply_with_floor, apply_with_floor_within, apply_within, Applied, Clamped,
    ProposedUpdate, Rejected, Rule, CHANGE_TOLERANCE, CONDITION_MIN, CONDITION_STEP,
};
pub use heuristic::{step_size, HeuristicAdapter, HeuristicOptions, CONDITION_START};
pub use memory::{DesignMemory, DesignRecord, MEMORY_CAPACITY};
pub use proposal::{Proposal, RelaxationRequest, StopReason, TargetUpdate};
pub use requirements::{Priority, Requirement, RequirementKind, Requirements};
pub use targets::{
    Band, DesignTargets, Relaxation, TargetChange, TargetField, GAMMA_CAP_FRACTION,
    SETTLING_ALPHA_FACTOR, X_MIN_EIG_DEFAULT,
};
