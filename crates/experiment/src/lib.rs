//! The paper's experiment, rerun as docs/experiment.md fixes it: the paper's six methods
//! and s2c's search loop on the COMPleib problems, five medians, under two readings of
//! time.
//!
//! For each problem p with frozen requirements (γ_req, T_req, α_req) and each method m:
//!
//! ```text
//!   success_m    = frac_p [ the loop is stabilising ]
//!   conv≤6_m (a) = frac_p [ an iteration i ≤ 5 meets every ORIGINAL requirement but
//!                           overshoot, H∞ read on ‖H_cl‖∞ ]                 (the paper's)
//!   conv≤6_m (b) = frac_p [ an iteration i ≤ 5 meets every ORIGINAL requirement (resp.
//!                           all but overshoot), H∞ on ‖T_zw‖∞, and so does the
//!                           delivered design, its H∞ verdict met (certified) ]   (ours)
//!   ‖H_cl‖ ratio = median_p ‖C1 (sI − A_cl)⁻¹ B1‖∞ / the same for BRL
//!   γ/γ_req      = median_p γ_c / γ_req          (‖T_zw‖∞ for LQR–H2 and PID)
//!   DecaySat     = median_p α_achieved / α_req   (−max Re λ; −ln ρ / T when discrete)
//! ```
//!
//! A method that gives no controller, or an unstable one, counts as not successful, with
//! ‖H_cl‖ = γ = ∞ and DecaySat = 0 in the medians. Each (problem, method) run is
//! deterministic (seeded Monte Carlo, no clock in any decision), so the results do not
//! depend on the number of threads.
//!
//! # References
//! - `docs/experiment.md` and docs/method.md §3–§6 of this project.
//! - S2C paper (`s2c-paper.tex`), §"Experiments" (Table of medians over 14 problems).

use std::time::Instant;

use rayon::prelude::*;
use s2c_adapt::{
    check_on, judge, Basis, CertifiedBounds, Judgement, Measurements, RequirementKind,
    Requirements, SynthesisStatus, Verdict, Violation,
};
use s2c_agent::{PlantSummary, RuleBasedInterpreter, SpecInterpreter};
use s2c_lmi::{
    hinf_certificate, hinf_state_feedback, AnalysisOptions, HinfConstraints, HinfOptions, Synthesis,
};
use s2c_lti::{Plant, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, monte_carlo, HinfNormOptions, MonteCarloOptions};
use serde::{Deserialize, Serialize};

use s2c_design::designer::{loop_measurements as loop_of, measurements, plant_summary};
use s2c_design::verification::certify_gain;
use s2c_design::{
    verify_design, DesignReport, Designer, DesignerOptions, IterationRecord, SearchAdvisor,
    SearchOptions, VerifyOptions,
};

pub use error::{ExperimentError, Result};

mod error;

/// The paper's 14 problems, in its order.
pub const PAPER_PROBLEMS: [&str; 14] = [
    "NN2", "AC5", "REA2", "NN1", "NN3", "NN4", "NN8", "HE1", "HE2", "DIS2", "DIS5", "AC4", "AC15",
    "AC17",
];

/// The four HF2D problems of the extra table.
pub const HF2D_PROBLEMS: [&str; 4] = ["HF2D12", "HF2D13", "HF2D14", "HF2D18"];

/// Problems that the *paper* reading treats as discrete with T = 1 s.
pub const PAPER_DISCRETE: [&str; 4] = ["NN2", "AC5", "NN8", "DIS5"];

/// How to read the time domain of the problems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeReading {
    /// As COMPleib states: only DIS5 is discrete (T = 1 s).
    AsStated,
    /// As the paper: NN2, AC5, NN8 and DIS5 are discrete with T = 1 s.
    Paper,
}

impl TimeReading {
    /// `as-stated` or `paper`.
    pub fn as_str(self) -> &'static str {
        match self {
            TimeReading::AsStated => "as-stated",
            TimeReading::Paper => "paper",
        }
    }
}

impl std::str::FromStr for TimeReading {
    type Err = ExperimentError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "as-stated" => Ok(TimeReading::AsStated),
            "paper" => Ok(TimeReading::Paper),
            _ => Err(ExperimentError::InvalidOption {
                field: "time_reading",
                value: s.to_string(),
                reason: "expected as-stated or paper",
            }),
        }
    }
}

/// The methods of the experiment: the paper's six and s2c's search loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExperimentMethod {
    /// Single-shot γ minimisation with γ ≤ γ_req.
    Brl,
    /// BRL plus the decay region α = α_req.
    BrlAlpha,
    /// The S2C loop without the gamma floor.
    S2cNoFloor,
    /// The S2C loop with the gamma floor.
    S2cFull,
    /// The S2C loop with the gamma floor and the search advisor
    /// ([`s2c_design::SearchAdvisor`], which solves LMIs to choose each step) in place of
    /// the paper's rule-based one.
    S2cSearch,
    /// CARE with Q = C1ᵀC1, R = I.
    LqrH2,
    /// SISO PID y₁ → u₁ tuned on ITAE by Nelder–Mead.
    Pid,
}

impl ExperimentMethod {
    /// All methods, in the paper's table order, with S2C (search) after S2C (full).
    pub const ALL: [ExperimentMethod; 7] = [
        ExperimentMethod::Brl,
        ExperimentMethod::BrlAlpha,
        ExperimentMethod::S2cNoFloor,
        ExperimentMethod::S2cFull,
        ExperimentMethod::S2cSearch,
        ExperimentMethod::LqrH2,
        ExperimentMethod::Pid,
    ];

    /// The name used on the command line and in tables.
    pub fn as_str(self) -> &'static str {
        match self {
            ExperimentMethod::Brl => "brl",
            ExperimentMethod::BrlAlpha => "brl-alpha",
            ExperimentMethod::S2cNoFloor => "s2c-no-floor",
            ExperimentMethod::S2cFull => "s2c-full",
            ExperimentMethod::S2cSearch => "s2c-search",
            ExperimentMethod::LqrH2 => "lqr-h2",
            ExperimentMethod::Pid => "pid",
        }
    }

    /// The name in the paper's table.
    pub fn paper_name(self) -> &'static str {
        match self {
            ExperimentMethod::Brl => "BRL",
            ExperimentMethod::BrlAlpha => "BRL+α",
            ExperimentMethod::S2cNoFloor => "S2C (no floor)",
            ExperimentMethod::S2cFull => "S2C (full)",
            ExperimentMethod::S2cSearch => "S2C (search)",
            ExperimentMethod::LqrH2 => "LQR–H2",
            ExperimentMethod::Pid => "PID",
        }
    }

    /// The LMI methods, whose γ is the certified level.
    pub fn is_lmi(self) -> bool {
        !matches!(self, ExperimentMethod::LqrH2 | ExperimentMethod::Pid)
    }

    /// The S2C loops (several iterations, one report each).
    pub fn is_loop(self) -> bool {
        matches!(
            self,
            ExperimentMethod::S2cNoFloor | ExperimentMethod::S2cFull | ExperimentMethod::S2cSearch
        )
    }
}

impl std::str::FromStr for ExperimentMethod {
    type Err = ExperimentError;
    fn from_str(s: &str) -> Result<Self> {
        ExperimentMethod::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or(ExperimentError::InvalidOption {
                field: "method",
                value: s.to_string(),
                reason:
                    "expected brl, brl-alpha, s2c-no-floor, s2c-full, s2c-search, lqr-h2 or pid",
            })
    }
}

/// One row of docs/experiment.md's frozen requirement table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrozenRow {
    /// Problem name.
    pub problem: &'static str,
    /// γ* of plain BRL.
    pub gamma_star: f64,
    /// α_BRL = −max Re λ of the BRL loop.
    pub alpha_brl: f64,
    /// γ_req.
    pub gamma_req: f64,
    /// T_req, s.
    pub t_req: f64,
    /// Settling slack, s.
    pub tol: f64,
    /// α_req = 3.9 / T_req.
    pub alpha_req: f64,
}

const fn row(
    problem: &'static str,
    gamma_star: f64,
    alpha_brl: f64,
    gamma_req: f64,
    t_req: f64,
    tol: f64,
    alpha_req: f64,
) -> FrozenRow {
    FrozenRow {
        problem,
        gamma_star,
        alpha_brl,
        gamma_req,
        t_req,
        tol,
        alpha_req,
    }
}

/// The frozen table of docs/experiment.md, *as-stated* reading (copied as printed there; it
/// was computed once with CVXPY + Clarabel and must not be recomputed).
pub const FROZEN_AS_STATED: [FrozenRow; 18] = [
    row("NN2", 1.531, 1.218, 2.2, 2.6, 0.325, 1.5),
    row("AC5", 8.411e4, 0.8513, 1.2e5, 3.7, 0.4625, 1.054),
    row("REA2", 0.5736, 4.092, 0.81, 0.76, 0.095, 5.132),
    row("NN1", 14.32, 0.1982, 20.0, 16.0, 2.0, 0.25),
    row("NN3", 5.512, 1.547, 7.8, 2.0, 0.25, 1.95),
    row("NN4", 1.307, 1.109, 1.9, 2.8, 0.35, 1.393),
    row("NN8", 2.502, 1.161, 3.6, 2.7, 0.3375, 1.444),
    row("HE1", 0.07454, 0.2979, 0.11, 10.0, 1.25, 0.39),
    row("HE2", 2.576, 0.9745, 3.7, 3.2, 0.4, 1.219),
    row("DIS2", 0.9761, 1.675, 1.4, 1.9, 0.2375, 2.053),
    row("DIS5", 1.66, 0.06749, 2.4, 46.0, 5.75, 0.08478),
    row("AC4", 0.6622, 7.725, 0.93, 0.4, 0.05, 9.75),
    row("AC15", 18.02, 0.4627, 26.0, 6.7, 0.8375, 0.5821),
    row("AC17", 6.612, 0.7339, 9.3, 4.3, 0.5375, 0.907),
    row("HF2D12", 1.038e6, 0.9647, 1.5e6, 3.2, 0.4, 1.219),
    row("HF2D13", 1.015e5, 1.77, 1.5e5, 1.8, 0.225, 2.167),
    row("HF2D14", 5.271e5, 2.204, 7.4e5, 1.4, 0.175, 2.786),
    row("HF2D18", 93.15, 0.1796, 140.0, 17.0, 2.125, 0.2294),
];

/// The rows that change under the *paper* reading (NN8 has none: its Tustin map is
/// singular).
pub const FROZEN_PAPER: [FrozenRow; 3] = [
    row("NN2", 1.68, 2.084, 2.4, 1.5, 0.1875, 2.6),
    row("AC5", 29.65, 0.06168, 42.0, 51.0, 6.375, 0.07647),
    row("DIS5", 1.66, 0.06749, 2.4, 46.0, 5.75, 0.08478),
];

/// The frozen requirements of a problem under a reading; `Ok(None)` for NN8 under the
/// paper reading, where the table has no row (Tustin undefined).
///
/// # Errors
/// [`ExperimentError::InvalidOption`] for a problem outside the table.
pub fn frozen_row(problem: &str, reading: TimeReading) -> Result<Option<FrozenRow>> {
    if reading == TimeReading::Paper {
        if problem == "NN8" {
            return Ok(None);
        }
        if let Some(r) = FROZEN_PAPER.iter().find(|r| r.problem == problem) {
            return Ok(Some(*r));
        }
    }
    FROZEN_AS_STATED
        .iter()
        .find(|r| r.problem == problem)
        .copied()
        .map(Some)
        .ok_or(ExperimentError::InvalidOption {
            field: "problem",
            value: problem.to_string(),
            reason: "not in docs/experiment.md's frozen table",
        })
}

/// `x` with up to 4 significant digits, as docs/experiment.md prints numbers in sentences.
pub fn four_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(3 - e);
    let r = (x * scale).round() / scale;
    format!("{r}")
}

/// The requirement sentence of a problem: the paper's own for NN1, else docs/experiment.md's
/// template with the frozen numbers.
pub fn requirement_sentence(r: &FrozenRow) -> String {
    if r.problem == "NN1" {
        return s2c_design::NN1_REQUIREMENTS.to_string();
    }
    format!(
        "Design a robust H-infinity controller for the {} system with the following requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time (target {} seconds with {}s tolerance); Good disturbance rejection (H-infinity norm less than {}); Ensure adequate stability margins with decay rate α ≥ {}.",
        r.problem,
        four_digits(r.t_req),
        four_digits(r.tol),
        four_digits(r.gamma_req),
        four_digits(r.alpha_req)
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

/// Parses the problem's sentence with the rule-based SpecInt and checks it against the
/// frozen row (docs/experiment.md: the run stops with an error if they differ).
///
/// # Errors
/// [`ExperimentError::Agent`] if the sentence cannot be read; [`ExperimentError::InvalidOption`]
/// naming the field when a parsed value differs from the table.
pub fn parsed_requirements(r: &FrozenRow, plant: &PlantSummary) -> Result<Requirements> {
    let text = requirement_sentence(r);
    let parsed = RuleBasedInterpreter.interpret(&text, plant)?.requirements;
    let want = [
        (
            RequirementKind::HInfinityNorm,
            r.gamma_req,
            0.1 * r.gamma_req,
        ),
        (RequirementKind::SettlingTime, r.t_req, r.tol),
        (RequirementKind::Overshoot, 0.1, 0.05),
        (RequirementKind::DecayRate, r.alpha_req, 0.0),
    ];
    for (kind, target, slack) in want {
        // NN1 keeps the paper's own slack of 2 on γ < 20, which is also 10 %.
        let got = parsed.get(kind).ok_or(ExperimentError::InvalidOption {
            field: "requirement",
            value: format!("{} missing", kind.name()),
            reason: "the sentence did not produce every frozen requirement",
        })?;
        if !close(got.target(), four(target)) || !close(got.slack(), four(slack)) {
            return Err(ExperimentError::InvalidOption {
                field: "requirement",
                value: format!(
                    "{} {}: parsed target {} slack {}, frozen {} slack {}",
                    r.problem,
                    kind.name(),
                    got.target(),
                    got.slack(),
                    target,
                    slack
                ),
                reason: "SpecInt's reading differs from docs/experiment.md's frozen table",
            });
        }
    }
    Ok(parsed)
}

fn four(x: f64) -> f64 {
    four_digits(x).parse().unwrap_or(x)
}

/// The plant of a problem under a reading (*paper*: NN2, AC5, NN8 discrete, T = 1 s).
///
/// # Errors
/// [`ExperimentError::Lti`] for an unknown name.
pub fn experiment_plant(problem: &str, reading: TimeReading) -> Result<Plant> {
    let p = s2c_lti::compleib::plant(problem)?;
    if reading == TimeReading::Paper
        && PAPER_DISCRETE.contains(&problem)
        && p.time().is_continuous()
    {
        return Ok(p.with_time(TimeDomain::discrete(1.0)?)?);
    }
    Ok(p)
}

/// Settings shared by every method.
#[derive(Debug, Clone)]
pub struct ExperimentOptions {
    /// Monte Carlo (50 trials, dt 0.01 s, seed 42; horizon max(20 s, 2.5 T_req)).
    pub monte_carlo: MonteCarloOptions,
    /// H∞ norm options.
    pub hinf: HinfNormOptions,
    /// Iterations of the S2C loop (10).
    pub max_iterations: u32,
    /// "Converged within" this many iterations (6).
    pub convergence_iterations: u32,
    /// The most probes the search advisor of S2C (search) solves per loop iteration
    /// ([`SearchOptions::max_probes`]).
    pub search_probes: usize,
}

impl Default for ExperimentOptions {
    fn default() -> Self {
        Self {
            monte_carlo: MonteCarloOptions::default(),
            hinf: HinfNormOptions::default(),
            max_iterations: 10,
            convergence_iterations: 6,
            search_probes: SearchOptions::default().max_probes,
        }
    }
}

impl ExperimentOptions {
    /// The loop options of an S2C method: the experiment's iterations, Monte Carlo and
    /// norm settings, the gamma floor on except for S2C (no floor), everything else the
    /// designer's default. The search advisor's probes use exactly these.
    pub fn designer_options(&self, method: ExperimentMethod) -> DesignerOptions {
        DesignerOptions {
            max_iterations: self.max_iterations,
            gamma_floor: method != ExperimentMethod::S2cNoFloor,
            monte_carlo: self.monte_carlo,
            hinf: self.hinf,
            synthesis: paper_synthesis(),
            ..DesignerOptions::default()
        }
    }
}

/// The synthesis settings of the paper-faithful methods: the defaults, with a discrete
/// plant synthesised on its Tustin image as the paper does (docs/experiment.md), not
/// natively, and the LMI path (the paper's method; docs/method.md §2a) rather than `auto`.
pub fn paper_synthesis() -> s2c_lmi::SynthesisSettings {
    s2c_lmi::SynthesisSettings {
        discrete_method: s2c_lmi::DiscreteMethod::Tustin,
        method: s2c_lmi::SynthesisMethod::Lmi,
        ..s2c_lmi::SynthesisSettings::default()
    }
}

/// The result of one method on one problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodResult {
    /// Problem name.
    pub problem: String,
    /// Time reading.
    pub reading: TimeReading,
    /// ExperimentMethod.
    pub method: ExperimentMethod,
    /// A stabilising controller was found.
    pub success: bool,
    /// Reading (a), the paper's: every original requirement met within the convergence
    /// budget, with the H∞ requirement read on ‖H_cl‖∞ (`s2c_adapt::Basis::Paper`), no
    /// certificate asked for.
    pub converged: bool,
    /// Reading (a) with overshoot not counted: the paper's "conv ≤ 6".
    pub converged_without_overshoot: bool,
    /// Reading (a): iterations used until an iteration met every requirement (`None`:
    /// never).
    pub iterations_to_converge: Option<u32>,
    /// Reading (a): iterations until one met every requirement but overshoot.
    pub iterations_to_converge_without_overshoot: Option<u32>,
    /// Reading (b), ours: the H∞ requirement on ‖T_zw‖∞, an iteration within the budget
    /// meets every original requirement, and so does the delivered design with its H∞
    /// verdict `met (certified)` ([`convergence`]).
    pub converged_certified: bool,
    /// Reading (b) with overshoot not counted.
    pub converged_certified_without_overshoot: bool,
    /// Reading (b): iterations used until the first iteration that met every requirement
    /// (`None` when none did, or the delivered design is not certified).
    pub iterations_to_certified: Option<u32>,
    /// Reading (b), overshoot not counted.
    pub iterations_to_certified_without_overshoot: Option<u32>,
    /// The first iteration meeting every requirement but overshoot on ‖T_zw‖∞, as
    /// iterations used, whatever the delivered design (`None`: none did).
    pub iterations_to_meet_without_overshoot: Option<u32>,
    /// The delivered iteration of an S2C loop (from 0).
    pub chosen_iteration: Option<u32>,
    /// Each original requirement judged on the delivered design (H∞ on ‖T_zw‖∞): target,
    /// slack, measured value, certified bound and verdict (docs/method.md §5a).
    pub requirements_met: Vec<Judgement>,
    /// Iterations run (1 for the single-shot methods).
    pub iterations: u32,
    /// Conic solves of an S2C loop (iterations, re-solves and the advisor's probes).
    pub lmi_solves: Option<u32>,
    /// How an S2C loop ended (the report's outcome sentence).
    pub outcome: Option<String>,
    /// The requirements an S2C loop's conflict diagnosis names as conflicting (empty
    /// without a diagnosis).
    pub conflicting: Vec<RequirementKind>,
    /// The statement of the conflict diagnosis, with its scope.
    pub conflict_statement: Option<String>,
    /// ‖H_cl‖∞ (discrete-time norm for a discrete plant).
    pub hinf_cl: f64,
    /// ‖T_zw‖∞ of the delivered loop, recomputed (the value the H∞ requirement is
    /// judged on under reading (b)).
    pub hinf_tzw: f64,
    /// ‖H_cl‖∞ divided by BRL's on the same problem.
    pub hinf_cl_vs_brl: Option<f64>,
    /// γ_c for LMI methods, the recomputed ‖T_zw‖∞ otherwise.
    pub gamma: f64,
    /// γ / γ_req.
    pub gamma_ratio: f64,
    /// Achieved decay rate.
    pub decay_rate: f64,
    /// Decay rate / α_req.
    pub decay_sat: f64,
    /// Worst Monte Carlo settling time (`None` if a trial never settled).
    pub settling_worst: Option<f64>,
    /// Median Monte Carlo settling time.
    pub settling_median: Option<f64>,
    /// Trials that never settled.
    pub not_settled: usize,
    /// Worst Monte Carlo overshoot (fraction).
    pub overshoot_worst: f64,
    /// Median Monte Carlo overshoot.
    pub overshoot_median: f64,
    /// Certified (LMI methods on a continuous plant; never for a Tustin design).
    pub certified: bool,
    /// Certificate of the synthesis plant (the Tustin image for a discrete plant).
    pub certified_image: bool,
    /// Requirement relaxations the loop reported.
    pub relaxations: usize,
    /// Output-feedback margins, for PID.
    pub pid: Option<PidExtras>,
    /// Why the method produced nothing, when it did not.
    pub note: Option<String>,
    /// Wall time, s (the only non-deterministic field).
    pub wall_seconds: f64,
}

/// What the Tester reports for an output-feedback design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PidExtras {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain.
    pub ki: f64,
    /// Derivative gain.
    pub kd: f64,
    /// M_s = ‖S‖∞.
    pub sensitivity_peak: f64,
    /// M_t = ‖T‖∞.
    pub complementary_peak: f64,
    /// Gain margin (may be ∞).
    pub gain_margin: f64,
    /// Phase margin, degrees.
    pub phase_margin_deg: f64,
}

fn failed(
    problem: &str,
    reading: TimeReading,
    method: ExperimentMethod,
    note: String,
) -> MethodResult {
    MethodResult {
        problem: problem.to_string(),
        reading,
        method,
        success: false,
        converged: false,
        converged_without_overshoot: false,
        iterations_to_converge: None,
        iterations_to_converge_without_overshoot: None,
        converged_certified: false,
        converged_certified_without_overshoot: false,
        iterations_to_certified: None,
        iterations_to_certified_without_overshoot: None,
        iterations_to_meet_without_overshoot: None,
        chosen_iteration: None,
        requirements_met: Vec::new(),
        iterations: 0,
        lmi_solves: None,
        outcome: None,
        conflicting: Vec::new(),
        conflict_statement: None,
        hinf_cl: f64::INFINITY,
        hinf_tzw: f64::INFINITY,
        hinf_cl_vs_brl: None,
        gamma: f64::INFINITY,
        gamma_ratio: f64::INFINITY,
        decay_rate: f64::NEG_INFINITY,
        decay_sat: 0.0,
        settling_worst: None,
        settling_median: None,
        not_settled: 0,
        overshoot_worst: f64::INFINITY,
        overshoot_median: f64::INFINITY,
        certified: false,
        certified_image: false,
        relaxations: 0,
        pid: None,
        note: Some(note),
        wall_seconds: 0.0,
    }
}

/// Fills the metric fields of a result from the delivered design's measurements.
fn fill(res: &mut MethodResult, row: &FrozenRow, m: &Measurements, gamma: f64) {
    res.success = !m.is_unstable();
    res.hinf_cl = m.hinf_disturbance;
    res.hinf_tzw = m.hinf_tzw;
    res.gamma = gamma;
    res.gamma_ratio = gamma / row.gamma_req;
    res.decay_rate = -m.max_re_eig;
    res.decay_sat = if res.success {
        res.decay_rate / row.alpha_req
    } else {
        0.0
    };
    res.settling_worst =
        (m.not_settled == 0 && m.settling_time_worst.is_finite()).then_some(m.settling_time_worst);
    res.settling_median = m
        .settling_time_median
        .is_finite()
        .then_some(m.settling_time_median);
    res.not_settled = m.not_settled;
    // Transient metrics of an unstable loop are meaningless (they measure the horizon).
    if res.success {
        res.overshoot_worst = m.overshoot_worst;
        res.overshoot_median = m.overshoot_median;
    } else {
        res.settling_worst = None;
        res.settling_median = None;
    }
}

/// True when `violations` are none, or (with `skip_overshoot`) overshoot only.
pub fn meets(violations: &[Violation], skip_overshoot: bool) -> bool {
    violations
        .iter()
        .all(|v| skip_overshoot && v.metric.requirement() == Some(RequirementKind::Overshoot))
}

/// True when the delivered design's judgements meet every requirement (overshoot
/// excepted with `skip_overshoot`) and the H∞ one is `met (certified)`; false without a
/// design.
pub fn delivered_certified(judged: &[Judgement], skip_overshoot: bool) -> bool {
    !judged.is_empty()
        && judged.iter().all(|j| {
            (j.met() || (skip_overshoot && j.requirement == RequirementKind::Overshoot))
                && (j.requirement != RequirementKind::HInfinityNorm
                    || j.verdict == Verdict::MetCertified)
        })
}

/// What the check sees of one loop iteration, rebuilt from its record (the measurements
/// the loop judged it on; a record without a design is a failed synthesis).
pub fn record_measurements(it: &IterationRecord) -> Measurements {
    let (Some(max_re), Some(tzw), Some(hd), Some(os)) = (
        it.max_re_eig,
        it.hinf_tzw,
        it.hinf_disturbance,
        it.overshoot_worst,
    ) else {
        return Measurements::failed(it.synthesis);
    };
    Measurements {
        synthesis: it.synthesis,
        stable: max_re < 0.0,
        max_re_eig: max_re,
        gamma: it.gamma_certified.or(it.gamma).unwrap_or(f64::INFINITY),
        hinf_tzw: tzw,
        hinf_disturbance: hd,
        settling_time_worst: it.settling_worst.unwrap_or(f64::INFINITY),
        settling_time_median: f64::NAN,
        overshoot_worst: os,
        overshoot_median: f64::NAN,
        not_settled: it.not_settled,
    }
}

/// The four convergence counts of one run (docs/experiment.md §5), as iterations used
/// (`Some(i + 1)` for the first qualifying iteration i, counted from 0):
///
/// ```text
///   (a) paper      first i with check_on(Basis::Paper, R, m_i) ⊆ {overshoot}      [no OS]
///                  first i with check_on(Basis::Paper, R, m_i) = ∅                [all]
///   (b) certified  first i with check(R, m_i) = ∅ (resp. ⊆ {overshoot}), provided the
///                  delivered design meets R (resp. R without overshoot) with its H∞
///                  verdict met (certified)
/// ```
///
/// `records` holds one measurement list per iteration (one for a single-shot method),
/// `judged` the delivered design's judgements. Returns `[(a) all, (a) no OS, (b) all,
/// (b) no OS]`.
pub fn convergence(
    requirements: &Requirements,
    records: &[Measurements],
    judged: &[Judgement],
) -> [Option<u32>; 4] {
    let first = |basis: Basis, skip: bool| {
        records
            .iter()
            .position(|m| meets(&check_on(basis, requirements, m), skip))
            .map(|p| p as u32 + 1)
    };
    let certified =
        |skip: bool| first(Basis::Certified, skip).filter(|_| delivered_certified(judged, skip));
    [
        first(Basis::Paper, false),
        first(Basis::Paper, true),
        certified(false),
        certified(true),
    ]
}

/// Sets the convergence fields from [`convergence`] and the budget.
fn set_convergence(
    res: &mut MethodResult,
    requirements: &Requirements,
    records: &[Measurements],
    judged: Vec<Judgement>,
    budget: u32,
) {
    let [a, a_no_os, b, b_no_os] = convergence(requirements, records, &judged);
    let within = |n: Option<u32>| n.is_some_and(|n| n <= budget);
    res.iterations = records.len() as u32;
    res.iterations_to_meet_without_overshoot = records
        .iter()
        .position(|m| meets(&check_on(Basis::Certified, requirements, m), true))
        .map(|p| p as u32 + 1);
    res.iterations_to_converge = a;
    res.iterations_to_converge_without_overshoot = a_no_os;
    res.iterations_to_certified = b;
    res.iterations_to_certified_without_overshoot = b_no_os;
    res.converged = within(a);
    res.converged_without_overshoot = within(a_no_os);
    res.converged_certified = within(b);
    res.converged_certified_without_overshoot = within(b_no_os);
    res.requirements_met = judged;
}

/// The H∞ certificate of a fixed loop without an LMI design (LQR–H2, PID): the analysis
/// BRL level γ_a of `cl` (s2c_lmi::hinf_certificate), the only certified bound these
/// methods carry.
fn fixed_loop_bounds(cl: &StateSpace, m: &Measurements) -> Result<CertifiedBounds> {
    if m.is_unstable() {
        return Ok(CertifiedBounds::default());
    }
    let hint = m.hinf_tzw.is_finite().then_some(m.hinf_tzw);
    let cert = hinf_certificate(cl, hint, &AnalysisOptions::default())?;
    Ok(CertifiedBounds {
        hinf: cert.gamma_a,
        ..CertifiedBounds::default()
    })
}

/// Why a run does not converge under reading (b) (`None` when it does): the delivered
/// design's unmet requirements with their measured values, an H∞ requirement met only by
/// measurement, or a first qualifying iteration beyond the budget; then an iteration that
/// qualified but was not delivered, and the requirements the loop's conflict diagnosis
/// names.
pub fn miss_reason(r: &MethodResult, skip_overshoot: bool, budget: u32) -> Option<String> {
    use std::fmt::Write as _;
    let (converged, first) = if skip_overshoot {
        (
            r.converged_certified_without_overshoot,
            r.iterations_to_certified_without_overshoot,
        )
    } else {
        (r.converged_certified, r.iterations_to_certified)
    };
    if converged {
        return None;
    }
    if !r.success || r.requirements_met.is_empty() {
        return Some(
            r.note
                .clone()
                .unwrap_or_else(|| "no stabilising design".into()),
        );
    }
    let mut parts: Vec<String> = r
        .requirements_met
        .iter()
        .filter(|j| !(skip_overshoot && j.requirement == RequirementKind::Overshoot))
        .filter_map(|j| {
            let limit = j.target + j.slack;
            match (j.requirement, j.verdict) {
                (RequirementKind::DecayRate, Verdict::NotMet) => Some(format!(
                    "decay_rate {} < {}",
                    g4(j.measured),
                    g4(j.target - j.slack)
                )),
                (k, Verdict::NotMet) => Some(format!(
                    "{} {} > {}",
                    k.name(),
                    if k == RequirementKind::Overshoot {
                        pct(j.measured)
                    } else {
                        g4(j.measured)
                    },
                    if k == RequirementKind::Overshoot {
                        pct(limit)
                    } else {
                        g4(limit)
                    }
                )),
                (RequirementKind::HInfinityNorm, Verdict::MetMeasured) => Some(format!(
                    "h_infinity_norm met by measurement only (‖T_zw‖∞ = {}, certified bound {})",
                    g4(j.measured),
                    j.certified_bound.map_or("none".into(), g4)
                )),
                _ => None,
            }
        })
        .collect();
    if parts.is_empty() {
        parts.push(match first {
            Some(n) => format!("first met at iteration {n} > {budget}"),
            None => "no iteration met the requirements".into(),
        });
    }
    let mut why = parts.join("; ");
    if let Some(i) = r.chosen_iteration {
        why = format!("delivered iteration {i}: {why}");
    }
    // An iteration met the requirements but overshoot, and the delivery order
    // (docs/method.md §5) preferred a design that trades one of them for overshoot.
    if let Some(n) = r
        .iterations_to_meet_without_overshoot
        .filter(|&n| skip_overshoot && n <= budget && r.chosen_iteration != Some(n - 1))
    {
        let _ = write!(
            why,
            "; iteration {} had met every requirement but overshoot, but the delivery order (fewest violations, then Σ r, then γ) prefers the delivered design",
            n - 1
        );
    }
    if !r.conflicting.is_empty() {
        let _ = write!(
            why,
            "; conflict diagnosis: {}",
            r.conflicting
                .iter()
                .map(|k| k.name())
                .collect::<Vec<_>>()
                .join(" + ")
        );
    }
    Some(why)
}

/// Runs one method on one problem (docs/experiment.md "Methods").
///
/// # Errors
/// Only for a sentence that SpecInt reads differently from the frozen table. ExperimentMethod
/// failures (infeasible LMI, singular Tustin map, failed CARE) are results, not errors.
pub fn run_one(
    problem: &str,
    reading: TimeReading,
    method: ExperimentMethod,
    opts: &ExperimentOptions,
) -> Result<MethodResult> {
    let t = Instant::now();
    let mut res = run_inner(problem, reading, method, opts)?;
    res.wall_seconds = t.elapsed().as_secs_f64();
    Ok(res)
}

fn run_inner(
    problem: &str,
    reading: TimeReading,
    method: ExperimentMethod,
    opts: &ExperimentOptions,
) -> Result<MethodResult> {
    let plant = experiment_plant(problem, reading)?;
    let Some(row) = frozen_row(problem, reading)? else {
        let reason = match s2c_lmi::synthesis::synthesis_plant(&plant) {
            Err(e) => format!("D2C failure: {e}"),
            Ok(_) => "no frozen requirements under this reading".into(),
        };
        return Ok(failed(problem, reading, method, reason));
    };
    let summary = plant_summary(&plant)?;
    let requirements = parsed_requirements(&row, &summary)?;
    let verify = VerifyOptions {
        hinf: opts.hinf,
        monte_carlo: opts.monte_carlo,
        settling_requirement: Some(row.t_req),
    };
    let mut res = failed(problem, reading, method, String::new());
    res.note = None;
    let budget = opts.convergence_iterations;
    // A numerical failure of one method on one problem is a result of the experiment,
    // not a reason to stop the suite.
    let run = |res: &mut MethodResult| -> Result<()> {
        match method {
            ExperimentMethod::Brl | ExperimentMethod::BrlAlpha => {
                let o = HinfOptions {
                    constraints: HinfConstraints {
                        gamma_max: Some(row.gamma_req),
                        decay_rate: (method == ExperimentMethod::BrlAlpha).then_some(row.alpha_req),
                        ..HinfConstraints::default()
                    },
                    settings: paper_synthesis(),
                };
                match hinf_state_feedback(&plant, &o) {
                    Err(e) => res.note = Some(format!("synthesis error: {e}")),
                    Ok(Synthesis::NoDesign(info)) => {
                        res.note = Some(format!("no design: solver status {:?}", info.status))
                    }
                    Ok(Synthesis::Design(d)) => {
                        let mut r = verify_design(&plant, &d, &verify)?;
                        let m = measurements(SynthesisStatus::Optimal, &r);
                        // The gain's own certificates, as the loop gives its delivered
                        // design (docs/method.md §5a).
                        certify_gain(&plant, &d, &mut r, &AnalysisOptions::default())?;
                        let gamma = r.gamma_certified.unwrap_or(f64::INFINITY);
                        fill(res, &row, &m, gamma);
                        let judged = judge(&requirements, &m, &r.bounds);
                        set_convergence(res, &requirements, &[m], judged, budget);
                        res.certified = r.certified;
                        res.certified_image = r.certified_image;
                    }
                }
            }
            ExperimentMethod::S2cNoFloor
            | ExperimentMethod::S2cFull
            | ExperimentMethod::S2cSearch => {
                let report = run_loop(&plant, &requirements, method, opts)?;
                if let (Some(_), Some(v)) = (report.chosen_iteration, &report.verification) {
                    let m = measurements(SynthesisStatus::Optimal, v);
                    let gamma = v.gamma_certified.unwrap_or(f64::INFINITY);
                    fill(res, &row, &m, gamma);
                    res.certified = report.certified;
                    res.certified_image = report.certified_image;
                } else {
                    res.note = Some(report.outcome_reason.to_string());
                }
                let records: Vec<Measurements> =
                    report.iterations.iter().map(record_measurements).collect();
                set_convergence(
                    res,
                    &requirements,
                    &records,
                    report.requirements_met.clone(),
                    budget,
                );
                res.iterations = report.iterations.len() as u32;
                res.relaxations = report.relaxations.len();
                res.lmi_solves = Some(report.lmi_solves);
                res.chosen_iteration = report.chosen_iteration;
                if let Some(d) = &report.diagnosis {
                    res.conflicting = d.conflicting.clone();
                    res.conflict_statement = Some(d.statement.clone());
                }
                res.outcome = Some(report.outcome_reason.to_string());
            }
            ExperimentMethod::LqrH2 => match s2c_baselines::lqr_h2(&plant) {
                Err(e) => res.note = Some(format!("LQR–H2 failed: {e}")),
                Ok(d) => {
                    let synth = s2c_lmi::synthesis::synthesis_plant(&plant)?;
                    let (m, cl) = state_feedback_measurements(
                        &plant,
                        &synth,
                        d.k.as_ref(),
                        d.discrete_k.as_ref().map(|k| k.as_ref()),
                        &verify,
                    )?;
                    fill(res, &row, &m, m.hinf_tzw);
                    let judged = judge(&requirements, &m, &fixed_loop_bounds(&cl, &m)?);
                    set_convergence(res, &requirements, &[m], judged, budget);
                }
            },
            ExperimentMethod::Pid => {
                match s2c_baselines::tune_pid(&plant, &s2c_baselines::PidOptions::default()) {
                    Err(e) => res.note = Some(format!("PID failed: {e}")),
                    Ok(d) => {
                        // A discrete plant is measured on its own loop (the Tustin-discretised
                        // PID), as for every other method.
                        let cl = d.discrete_closed_loop.as_ref().unwrap_or(&d.closed_loop);
                        let m = loop_measurements(cl, d.hinf_disturbance, &verify)?;
                        fill(res, &row, &m, m.hinf_tzw);
                        let judged = judge(&requirements, &m, &fixed_loop_bounds(cl, &m)?);
                        set_convergence(res, &requirements, &[m], judged, budget);
                        res.pid = Some(PidExtras {
                            kp: d.gains.kp,
                            ki: d.gains.ki,
                            kd: d.gains.kd,
                            sensitivity_peak: d.margins.sensitivity_peak,
                            complementary_peak: d.margins.complementary_peak,
                            gain_margin: d.margins.gain_margin,
                            phase_margin_deg: d.margins.phase_margin_deg,
                        });
                    }
                }
            }
        }
        Ok(())
    };
    if let Err(e) = run(&mut res) {
        res = failed(
            problem,
            reading,
            method,
            format!("{} failed: {e}", method.as_str()),
        );
    }
    Ok(res)
}

/// Runs an S2C loop as the experiment does (docs/experiment.md §3): S2C (no floor) and
/// S2C (full) with the rule-based advisor, S2C (search) with the search advisor, whose
/// probes use exactly the loop's options.
///
/// # Errors
/// [`ExperimentError::Design`] for invalid options or requirements; infeasible syntheses
/// are part of the report.
pub fn run_loop(
    plant: &Plant,
    requirements: &Requirements,
    method: ExperimentMethod,
    opts: &ExperimentOptions,
) -> Result<DesignReport> {
    run_loop_with(plant, requirements, method, opts, paper_synthesis())
}

/// [`run_loop`] with the given synthesis settings (the native-discrete section uses the
/// default, native synthesis).
fn run_loop_with(
    plant: &Plant,
    requirements: &Requirements,
    method: ExperimentMethod,
    opts: &ExperimentOptions,
    synthesis: s2c_lmi::SynthesisSettings,
) -> Result<DesignReport> {
    let mut o = opts.designer_options(method);
    o.synthesis = synthesis;
    let mut b = Designer::builder()
        .plant(plant.clone())
        .requirements(requirements.clone())
        .gamma_floor(o.gamma_floor)
        .max_iterations(o.max_iterations)
        .monte_carlo(o.monte_carlo)
        .hinf_norm(o.hinf)
        .resolve_without_gamma_bound(o.resolve_without_gamma_bound)
        .synthesis(o.synthesis.clone());
    if method == ExperimentMethod::S2cSearch {
        // The search's other settings (its step limit) stay at their defaults.
        let mut search = SearchOptions {
            designer: o.clone(),
            ..SearchOptions::default()
        };
        search.max_probes = opts.search_probes;
        b = b.advisor(SearchAdvisor::new(plant.clone(), search)?);
    }
    let designer = b.build()?;
    if designer.options() != &o {
        return Err(ExperimentError::InvalidOption {
            field: "designer",
            value: method.as_str().into(),
            reason: "the loop's options differ from those its advisor probes with",
        });
    }
    Ok(designer.run()?)
}

fn mc_options(v: &VerifyOptions) -> Result<MonteCarloOptions> {
    Ok(match v.settling_requirement {
        Some(t) => v.monte_carlo.extended_for_settling(t)?,
        None => v.monte_carlo,
    })
}

/// Measurements of a state-feedback gain that has no LMI certificate (LQR–H2): on the
/// discrete loop with `k_d` for a discrete plant, as for the LMI methods.
fn state_feedback_measurements(
    plant: &Plant,
    synthesis_plant: &Plant,
    k: faer::MatRef<'_, f64>,
    k_d: Option<faer::MatRef<'_, f64>>,
    v: &VerifyOptions,
) -> Result<(Measurements, StateSpace)> {
    let (p, k) = match (plant.time().sample_time(), k_d) {
        (Some(_), Some(kd)) => (plant, kd),
        _ => (synthesis_plant, k),
    };
    let cl = p.closed_loop(k).map_err(ExperimentError::Lti)?;
    let dist = p.disturbance_channel(k).map_err(ExperimentError::Lti)?;
    let max_re = -cl.decay_rate()?;
    let stable = max_re < 0.0;
    let norm = |s: &StateSpace| -> Result<f64> {
        Ok(hinf_norm(s, &v.hinf)
            .map_err(|e| ExperimentError::InvalidOption {
                field: "hinf",
                value: e.to_string(),
                reason: "H∞ norm failed",
            })?
            .value)
    };
    let (tzw, hd) = if stable {
        (norm(&cl)?, norm(&dist)?)
    } else {
        (f64::INFINITY, f64::INFINITY)
    };
    let mc = monte_carlo(&cl, &mc_options(v)?).map_err(verify_err)?;
    Ok((loop_of(stable, max_re, tzw, hd, &mc), cl))
}

/// Measurements of a closed loop with controller states (PID).
fn loop_measurements(
    cl: &StateSpace,
    hinf_disturbance: f64,
    v: &VerifyOptions,
) -> Result<Measurements> {
    let max_re = -cl.decay_rate()?;
    let stable = max_re < 0.0;
    let tzw = if stable {
        hinf_norm(cl, &v.hinf).map_err(verify_err)?.value
    } else {
        f64::INFINITY
    };
    let mc = monte_carlo(cl, &mc_options(v)?).map_err(verify_err)?;
    Ok(loop_of(stable, max_re, tzw, hinf_disturbance, &mc))
}

fn verify_err(e: s2c_verify::VerifyError) -> ExperimentError {
    ExperimentError::Verify(e)
}

/// What to run.
#[derive(Debug, Clone)]
pub struct SuiteSpec {
    /// Problems.
    pub problems: Vec<String>,
    /// Readings (the HF2D problems are run under *as-stated* only, where the two agree).
    pub readings: Vec<TimeReading>,
    /// Methods.
    pub methods: Vec<ExperimentMethod>,
    /// Shared settings.
    pub options: ExperimentOptions,
    /// Also design every problem by dynamic output feedback
    /// ([`SuiteResults::output_feedback`]).
    pub output_feedback: bool,
}

/// Every result of a suite, in a fixed order (reading, problem, method).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuiteResults {
    /// One entry per (reading, problem, method).
    pub results: Vec<MethodResult>,
    /// Medians per (reading, method) over the paper's 14 problems present.
    pub summaries: Vec<MethodSummary>,
    /// Medians per method over the HF2D problems present (as-stated).
    pub hf2d_summaries: Vec<MethodSummary>,
    /// Wall time of the whole suite, s.
    pub wall_seconds: f64,
    /// Worker threads used.
    pub threads: usize,
    /// The convergence budget the counts use ([`ExperimentOptions::convergence_iterations`]).
    pub convergence_iterations: u32,
    /// The discrete plants designed natively and through Tustin (docs/method.md §5b).
    pub native_discrete: Vec<NativeDiscreteRow>,
    /// The problems designed by dynamic output feedback (docs/method.md §5c), when
    /// [`SuiteSpec::output_feedback`] asks for them.
    pub output_feedback: Vec<OutputFeedbackRow>,
}

/// The five medians of one method (docs/experiment.md "Metrics").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodSummary {
    /// Reading.
    pub reading: TimeReading,
    /// ExperimentMethod.
    pub method: ExperimentMethod,
    /// Problems counted.
    pub problems: usize,
    /// Fraction with a stabilising controller.
    pub success: f64,
    /// Reading (a), the paper's (‖H_cl‖∞): fraction converged within the budget,
    /// overshoot counted.
    pub converged: f64,
    /// Reading (a), overshoot not counted: the paper's "conv ≤ 6".
    pub converged_without_overshoot: f64,
    /// Reading (b), ours (certified ‖T_zw‖∞): fraction converged, every requirement.
    pub converged_certified: f64,
    /// Reading (b), overshoot not counted.
    pub converged_certified_without_overshoot: f64,
    /// Median ‖H_cl‖∞ / BRL's.
    pub hinf_cl_vs_brl: f64,
    /// Median γ / γ_req.
    pub gamma_ratio: f64,
    /// Median DecaySat.
    pub decay_sat: f64,
    /// Fraction certified (certified image for discrete plants).
    pub certified: f64,
}

/// One discrete plant of the suite designed both ways (docs/method.md §5b): the
/// single-shot LMI at the decay rate α_req, natively and on the Tustin image, and the
/// S2C loop with the search advisor and native synthesis ("S2C (native discrete)").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NativeDiscreteRow {
    /// Problem name.
    pub problem: String,
    /// Time reading.
    pub reading: TimeReading,
    /// The decay rate of the single-shot designs (α_req), disk radius e^(−α_req T).
    pub alpha_req: f64,
    /// Native: certified γ_c (`None`: no design or a failed re-check).
    pub native_gamma_c: Option<f64>,
    /// Native: the recomputed discrete ‖T_zw‖∞ of the loop K closes.
    pub native_hinf: Option<f64>,
    /// Native: certified (the LMI re-check and the recomputed norm).
    pub native_certified: bool,
    /// Tustin path: γ_c of the continuous image.
    pub tustin_gamma_c: Option<f64>,
    /// Tustin path: the discrete ‖T_zw‖∞ of the loop K_d closes (verified, not certified).
    pub tustin_hinf: Option<f64>,
    /// Why the Tustin path has no design, if it has none.
    pub tustin_note: Option<String>,
    /// S2C (native discrete): the loop's outcome.
    pub loop_outcome: String,
    /// S2C (native discrete): certified.
    pub loop_certified: bool,
    /// S2C (native discrete): reading (b) without overshoot, within the budget.
    pub loop_converged_without_overshoot: bool,
    /// S2C (native discrete): reading (b), every requirement, within the budget.
    pub loop_converged: bool,
    /// S2C (native discrete): loop iterations.
    pub loop_iterations: u32,
}

/// The [`NativeDiscreteRow`]s of the discrete plants of a spec, in job order.
///
/// # Errors
/// [`ExperimentError`] for bad data or options; a failed synthesis is part of the row.
pub fn native_discrete_rows(spec: &SuiteSpec) -> Result<Vec<NativeDiscreteRow>> {
    let mut out = Vec::new();
    for &reading in &spec.readings {
        for problem in &spec.problems {
            let plant = experiment_plant(problem, reading)?;
            if plant.time().is_continuous() {
                continue;
            }
            let Some(row) = frozen_row(problem, reading)?.or(if problem == "NN8" {
                // NN8 has no paper-reading row (its Tustin map is singular): the
                // as-stated requirements stand in.
                frozen_row(problem, TimeReading::AsStated)?
            } else {
                None
            }) else {
                continue;
            };
            out.push(native_discrete_row(&plant, &row, reading, &spec.options)?);
        }
    }
    Ok(out)
}

fn native_discrete_row(
    plant: &Plant,
    row: &FrozenRow,
    reading: TimeReading,
    opts: &ExperimentOptions,
) -> Result<NativeDiscreteRow> {
    let verify = VerifyOptions {
        hinf: opts.hinf,
        monte_carlo: opts.monte_carlo,
        settling_requirement: Some(row.t_req),
    };
    let single = |method: s2c_lmi::DiscreteMethod| {
        let o = HinfOptions {
            constraints: HinfConstraints {
                decay_rate: Some(row.alpha_req),
                ..HinfConstraints::default()
            },
            settings: s2c_lmi::SynthesisSettings {
                discrete_method: method,
                ..s2c_lmi::SynthesisSettings::default()
            },
        };
        hinf_state_feedback(plant, &o)
    };
    let native = match single(s2c_lmi::DiscreteMethod::Native)? {
        Synthesis::Design(d) => Some(verify_design(plant, &d, &verify)?),
        Synthesis::NoDesign(_) => None,
    };
    let (tustin_gamma_c, tustin_hinf, tustin_note) = match single(s2c_lmi::DiscreteMethod::Tustin) {
        Err(e) => (None, None, Some(format!("{e}"))),
        Ok(Synthesis::NoDesign(info)) => {
            (None, None, Some(format!("no design: {:?}", info.status)))
        }
        Ok(Synthesis::Design(d)) => {
            let v = verify_design(plant, &d, &verify)?;
            (
                v.gamma_certified,
                v.discrete.as_ref().map(|d| d.hinf_tzw),
                None,
            )
        }
    };
    let summary = plant_summary(plant)?;
    let requirements = parsed_requirements(row, &summary)?;
    let report = run_loop_with(
        plant,
        &requirements,
        ExperimentMethod::S2cSearch,
        opts,
        s2c_lmi::SynthesisSettings::default(),
    )?;
    let records: Vec<Measurements> = report.iterations.iter().map(record_measurements).collect();
    let [_, _, b, b_no_os] = convergence(&requirements, &records, &report.requirements_met);
    let within = |n: Option<u32>| n.is_some_and(|n| n <= opts.convergence_iterations);
    Ok(NativeDiscreteRow {
        problem: plant.name().to_string(),
        reading,
        alpha_req: row.alpha_req,
        native_gamma_c: native.as_ref().and_then(|v| v.gamma_certified),
        native_hinf: native.as_ref().map(|v| v.hinf_tzw),
        native_certified: native.as_ref().is_some_and(|v| v.certified),
        tustin_gamma_c,
        tustin_hinf,
        tustin_note,
        loop_outcome: report.outcome_reason.to_string(),
        loop_certified: report.certified,
        loop_converged_without_overshoot: within(b_no_os),
        loop_converged: within(b),
        loop_iterations: report.iterations.len() as u32,
    })
}

fn native_discrete_table(s: &mut String, rows: &[NativeDiscreteRow]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "| problem | reading | α_req | native γ_c | native discrete ‖T_zw‖∞ | certified | Tustin γ_c (image) | Tustin K_d: discrete ‖T_zw‖∞ | S2C (native discrete): it | certified | (b) no OS | (b) all |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    let yes = |b: bool| if b { "yes" } else { "no" };
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.problem,
            r.reading.as_str(),
            g4(r.alpha_req),
            opt4(r.native_gamma_c),
            opt4(r.native_hinf),
            yes(r.native_certified),
            opt4(r.tustin_gamma_c),
            match (&r.tustin_hinf, &r.tustin_note) {
                (Some(h), _) => g4(*h),
                (None, Some(n)) => n.clone(),
                (None, None) => "—".into(),
            },
            r.loop_iterations,
            yes(r.loop_certified),
            yes(r.loop_converged_without_overshoot),
            yes(r.loop_converged),
        );
    }
}

/// One bundled problem designed by dynamic output feedback (docs/method.md §5c) beside
/// the static state-feedback optimum and the run's PID loop (as-stated reading, no
/// decay region, γ minimised).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputFeedbackRow {
    /// COMPleib name.
    pub problem: String,
    /// The output-feedback synthesis's least γ (first solve).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_solver: Option<f64>,
    /// The certified level γ_a of the closed loop.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_a: Option<f64>,
    /// The recomputed closed-loop ‖T_zw‖∞.
    #[serde(with = "s2c_json::float_opt")]
    pub hinf: Option<f64>,
    /// Stable ∧ γ_a ∧ ‖T_zw‖∞ ≤ γ_a (1 + 1e-6).
    pub certified: bool,
    /// cond(I − X Y) of the reconstruction.
    #[serde(with = "s2c_json::float_opt")]
    pub coupling_condition: Option<f64>,
    /// The static state-feedback BRL's certified γ_c (no decay region), with the paper's
    /// `X ⪰ 0.1 I`.
    #[serde(with = "s2c_json::float_opt")]
    pub state_feedback_gamma: Option<f64>,
    /// The same with `X ⪰ 1e-6 I`: the paper's bound on X is binding on some problems
    /// (AC15: 18.02 against 14.86), and only this one is the static optimum that dynamic
    /// output feedback cannot beat when D21 = 0.
    #[serde(with = "s2c_json::float_opt")]
    pub state_feedback_gamma_free: Option<f64>,
    /// The run's PID loop ‖T_zw‖∞ (when PID was among the methods).
    #[serde(with = "s2c_json::float_opt")]
    pub pid_hinf: Option<f64>,
    /// D21 ≠ 0: the controller sees w through y.
    pub d21_nonzero: bool,
    /// Wall time of the synthesis and its verification, s.
    pub seconds: f64,
}

/// The [`OutputFeedbackRow`]s of a spec's problems (as-stated plants), in problem order;
/// `results` supplies the PID norms.
///
/// # Errors
/// [`ExperimentError`] for bad data; a failed synthesis is part of the row.
pub fn output_feedback_rows(
    spec: &SuiteSpec,
    results: &[MethodResult],
) -> Result<Vec<OutputFeedbackRow>> {
    let rows: Vec<Result<OutputFeedbackRow>> = spec
        .problems
        .par_iter()
        .map(|problem| {
            let plant = experiment_plant(problem, TimeReading::AsStated)?;
            let t = Instant::now();
            let of = s2c_lmi::hinf_output_feedback(&plant, &Default::default())?;
            let report = match of.design() {
                Some(d) => Some(s2c_design::verify_output_feedback(
                    &plant,
                    d,
                    &VerifyOptions {
                        hinf: spec.options.hinf,
                        monte_carlo: spec.options.monte_carlo,
                        settling_requirement: None,
                    },
                )?),
                None => None,
            };
            let seconds = t.elapsed().as_secs_f64();
            let sf_at = |x_min: f64| -> Result<Option<f64>> {
                let o = HinfOptions::from(HinfConstraints {
                    x_min_eig: x_min,
                    ..HinfConstraints::default()
                });
                Ok(match hinf_state_feedback(&plant, &o)? {
                    Synthesis::Design(d) => s2c_lmi::check_certificate(&d)?.gamma_certified,
                    Synthesis::NoDesign(_) => None,
                })
            };
            let sf = sf_at(0.1)?;
            let sf_free = sf_at(1e-6)?;
            let pid_hinf = results
                .iter()
                .find(|r| {
                    r.problem == *problem
                        && r.reading == TimeReading::AsStated
                        && r.method == ExperimentMethod::Pid
                        && r.success
                })
                .map(|r| r.hinf_tzw);
            let d21 = plant.d21();
            Ok(OutputFeedbackRow {
                problem: problem.clone(),
                gamma_solver: of.design().map(|d| d.gamma_solver),
                gamma_a: report.as_ref().and_then(|r| r.gamma_a),
                hinf: report.as_ref().map(|r| r.hinf_tzw),
                certified: report.as_ref().is_some_and(|r| r.certified),
                coupling_condition: of.design().map(|d| d.coupling_condition),
                state_feedback_gamma: sf,
                state_feedback_gamma_free: sf_free,
                pid_hinf,
                d21_nonzero: (0..d21.nrows()).any(|i| (0..d21.ncols()).any(|j| d21[(i, j)] != 0.0)),
                seconds,
            })
        })
        .collect();
    rows.into_iter().collect()
}

/// Why the output-feedback γ sits where it does against the state-feedback optimum.
fn output_feedback_reading(r: &OutputFeedbackRow) -> String {
    let Some(of) = r.gamma_a.or(r.hinf) else {
        return "no certified output-feedback design".into();
    };
    let Some(sf) = r.state_feedback_gamma_free.or(r.state_feedback_gamma) else {
        return "no state-feedback design to compare".into();
    };
    let paper_binding = r
        .state_feedback_gamma
        .is_some_and(|g| g > sf * (1.0 + 1e-3));
    let binding = if paper_binding {
        format!(
            "; the paper's X ⪰ 0.1 I is binding in the static LMI (γ_c {} there)",
            opt4(r.state_feedback_gamma)
        )
    } else {
        String::new()
    };
    if of < sf * (1.0 - 1e-3) {
        if r.d21_nonzero {
            format!("below state feedback: D21 ≠ 0, so y carries w and the controller acts on it{binding}")
        } else {
            format!("below state feedback with D21 = 0, which exact arithmetic rules out: the static LMI stopped short of its optimum{binding}")
        }
    } else if of <= sf * (1.0 + 1e-3) {
        format!("equal to the static optimum (X ⪰ 1e-6 I): y measures what it needs{binding}")
    } else {
        format!("above state feedback: y measures less than the state{binding}")
    }
}

fn output_feedback_table(s: &mut String, rows: &[OutputFeedbackRow]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "| problem | output feedback γ* | γ_a (certified) | ‖T_zw‖∞ | certified | cond(I − XY) | state feedback γ_c (X ⪰ 0.1 I) | (X ⪰ 1e-6 I) | PID ‖T_zw‖∞ | s | reading |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {} |",
            r.problem,
            opt4(r.gamma_solver),
            opt4(r.gamma_a),
            opt4(r.hinf),
            if r.certified { "yes" } else { "no" },
            r.coupling_condition
                .map_or_else(|| "—".into(), |c| format!("{c:.1e}")),
            opt4(r.state_feedback_gamma),
            opt4(r.state_feedback_gamma_free),
            opt4(r.pid_hinf),
            r.seconds,
            output_feedback_reading(r)
        );
    }
}

/// The jobs of a spec, in output order.
pub fn jobs(spec: &SuiteSpec) -> Vec<(TimeReading, String, ExperimentMethod)> {
    let mut out = Vec::new();
    for &reading in &spec.readings {
        for p in &spec.problems {
            if reading == TimeReading::Paper && HF2D_PROBLEMS.contains(&p.as_str()) {
                continue;
            }
            for &m in &spec.methods {
                out.push((reading, p.clone(), m));
            }
        }
    }
    out
}

/// Runs a suite in parallel (rayon); `progress` is called once per finished job.
///
/// # Errors
/// The first error of [`run_one`] (in job order).
pub fn run_suite(
    spec: &SuiteSpec,
    progress: &(dyn Fn(&MethodResult) + Sync),
) -> Result<SuiteResults> {
    let t = Instant::now();
    let jobs = jobs(spec);
    let results: Vec<Result<MethodResult>> = jobs
        .par_iter()
        .map(|(reading, p, m)| {
            let r = run_one(p, *reading, *m, &spec.options);
            if let Ok(r) = &r {
                progress(r);
            }
            r
        })
        .collect();
    let mut results = results.into_iter().collect::<Result<Vec<_>>>()?;
    normalise_to_brl(&mut results);
    let summaries = summarise(&results, &PAPER_PROBLEMS);
    let hf2d_summaries = summarise(&results, &HF2D_PROBLEMS);
    let native_discrete = native_discrete_rows(spec)?;
    let output_feedback = if spec.output_feedback {
        output_feedback_rows(spec, &results)?
    } else {
        Vec::new()
    };
    Ok(SuiteResults {
        output_feedback,
        results,
        summaries,
        hf2d_summaries,
        native_discrete,
        wall_seconds: t.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        convergence_iterations: spec.options.convergence_iterations,
    })
}

fn normalise_to_brl(results: &mut [MethodResult]) {
    let brl: Vec<(TimeReading, String, f64)> = results
        .iter()
        .filter(|r| r.method == ExperimentMethod::Brl && r.success)
        .map(|r| (r.reading, r.problem.clone(), r.hinf_cl))
        .collect();
    for r in results.iter_mut() {
        r.hinf_cl_vs_brl = brl
            .iter()
            .find(|(rd, p, _)| *rd == r.reading && *p == r.problem)
            .map(|(_, _, h)| r.hinf_cl / h);
    }
}

/// The median of a sample (∞ counts as a large value; empty gives NaN).
pub fn median(xs: &mut [f64]) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        let (a, b) = (xs[n / 2 - 1], xs[n / 2]);
        if a.is_infinite() && b.is_infinite() {
            a
        } else {
            0.5 * (a + b)
        }
    }
}

fn summarise(results: &[MethodResult], set: &[&str]) -> Vec<MethodSummary> {
    let mut out = Vec::new();
    for reading in [TimeReading::AsStated, TimeReading::Paper] {
        for method in ExperimentMethod::ALL {
            let rs: Vec<&MethodResult> = results
                .iter()
                .filter(|r| {
                    r.reading == reading && r.method == method && set.contains(&r.problem.as_str())
                })
                .collect();
            if rs.is_empty() {
                continue;
            }
            let n = rs.len() as f64;
            let frac =
                |f: &dyn Fn(&MethodResult) -> bool| rs.iter().filter(|r| f(r)).count() as f64 / n;
            let med = |f: &dyn Fn(&MethodResult) -> f64| {
                let mut v: Vec<f64> = rs.iter().map(|r| f(r)).collect();
                median(&mut v)
            };
            out.push(MethodSummary {
                reading,
                method,
                problems: rs.len(),
                success: frac(&|r| r.success),
                converged: frac(&|r| r.converged),
                converged_without_overshoot: frac(&|r| r.converged_without_overshoot),
                converged_certified: frac(&|r| r.converged_certified),
                converged_certified_without_overshoot: frac(&|r| {
                    r.converged_certified_without_overshoot
                }),
                hinf_cl_vs_brl: med(&|r| {
                    if r.success {
                        r.hinf_cl_vs_brl.unwrap_or(f64::INFINITY)
                    } else {
                        f64::INFINITY
                    }
                }),
                gamma_ratio: med(&|r| {
                    if r.success {
                        r.gamma_ratio
                    } else {
                        f64::INFINITY
                    }
                }),
                decay_sat: med(&|r| r.decay_sat),
                certified: frac(&|r| r.certified || (r.certified_image && r.success)),
            });
        }
    }
    out
}

/// The paper's table of medians (docs/experiment.md "The paper's numbers"): success,
/// conv ≤ 6, ‖H_cl‖ vs BRL, γ/γ_target, DecaySat, as fractions.
pub const PAPER_TABLE: [(ExperimentMethod, f64, f64, f64, f64, f64); 6] = [
    (ExperimentMethod::Brl, 0.57, 0.50, 1.00, 0.96, 0.70),
    (ExperimentMethod::BrlAlpha, 0.71, 0.71, 0.968, 0.93, 1.05),
    (ExperimentMethod::S2cNoFloor, 0.86, 0.929, 0.897, 0.88, 1.10),
    (ExperimentMethod::S2cFull, 1.00, 1.00, 0.925, 0.90, 1.20),
    (ExperimentMethod::LqrH2, 0.64, 0.571, 1.352, 1.30, 0.80),
    (ExperimentMethod::Pid, 0.50, 0.357, 1.624, 1.60, 0.60),
];

fn pct(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else if x.is_infinite() {
        "∞".into()
    } else {
        format!("{:.1} %", 100.0 * x)
    }
}

fn g4(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else if x.is_infinite() {
        "∞".into()
    } else if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
        format!("{x:.3e}")
    } else {
        let d = (3 - x.abs().max(1e-3).log10().floor() as i32).max(0) as usize;
        format!("{x:.d$}")
    }
}

/// A median of counts: whole numbers without decimals, halves with one.
fn count_text(x: f64) -> String {
    if x.is_finite() && x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn opt4(x: Option<f64>) -> String {
    x.map_or("—".into(), g4)
}

fn summary_table(s: &mut String, sums: &[MethodSummary], reading: TimeReading, with_paper: bool) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "| method | success | conv ≤ 6 (a) paper: ‖H_cl‖∞, no OS | conv ≤ 6 (b) certified ‖T_zw‖∞ | (b) no OS | ‖H_cl‖ vs BRL | γ/γ_req | DecaySat | certified |{}",
        if with_paper { " paper: success | conv ≤ 6 | ‖H_cl‖ vs BRL | γ/γ_target | DecaySat |" } else { "" }
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|{}",
        if with_paper {
            "---|---|---|---|---|"
        } else {
            ""
        }
    );
    for m in sums.iter().filter(|m| m.reading == reading) {
        let mut line = format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            m.method.paper_name(),
            pct(m.success),
            pct(m.converged_without_overshoot),
            pct(m.converged_certified),
            pct(m.converged_certified_without_overshoot),
            pct(m.hinf_cl_vs_brl),
            pct(m.gamma_ratio),
            pct(m.decay_sat),
            pct(m.certified)
        );
        if with_paper {
            match PAPER_TABLE.iter().find(|p| p.0 == m.method) {
                Some(p) => {
                    let _ = write!(
                        line,
                        " {} | {} | {} | {} | {} |",
                        pct(p.1),
                        pct(p.2),
                        pct(p.3),
                        pct(p.4),
                        pct(p.5)
                    );
                }
                None => line.push_str(" — | — | — | — | — |"),
            }
        }
        let _ = writeln!(s, "{line}");
    }
}

/// `yes (n)` / `no` for an iteration count and its budget.
fn conv_cell(n: Option<u32>, within: bool) -> String {
    match (n, within) {
        (Some(n), true) => format!("yes ({n})"),
        (Some(n), false) => format!("no ({n})"),
        (None, _) => "no".into(),
    }
}

/// The H∞ verdict of the delivered design, with its certified bound.
fn hinf_cell(r: &MethodResult) -> String {
    r.requirements_met
        .iter()
        .find(|j| j.requirement == RequirementKind::HInfinityNorm)
        .map_or("—".into(), |j| match j.verdict {
            Verdict::MetCertified => {
                format!("cert. ≤ {}", g4(j.certified_bound.unwrap_or(f64::NAN)))
            }
            Verdict::MetMeasured => "measured".into(),
            Verdict::NotMet => "not met".into(),
        })
}

fn problem_table(s: &mut String, results: &[MethodResult], reading: TimeReading, set: &[&str]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "| problem | method | stable | (a) paper no OS (it) | (b) cert. (it) | (b) no OS (it) | it / LMI solves | ‖T_zw‖∞ (H∞ verdict) | ‖H_cl‖∞ | vs BRL | γ/γ_req | DecaySat | T_s worst / median (s) | OS worst / median | certified | note |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for p in set {
        for r in results
            .iter()
            .filter(|r| r.reading == reading && r.problem == *p)
        {
            let ts = if r.not_settled > 0 {
                format!(
                    "{} not settled / {}",
                    r.not_settled,
                    opt4(r.settling_median)
                )
            } else {
                format!("{} / {}", opt4(r.settling_worst), opt4(r.settling_median))
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} |",
                r.problem,
                r.method.paper_name(),
                if r.success { "yes" } else { "**no**" },
                conv_cell(
                    r.iterations_to_converge_without_overshoot,
                    r.converged_without_overshoot
                ),
                conv_cell(r.iterations_to_certified, r.converged_certified),
                conv_cell(
                    r.iterations_to_certified_without_overshoot,
                    r.converged_certified_without_overshoot
                ),
                match r.lmi_solves {
                    Some(n) => format!("{} / {n}", r.iterations),
                    None => format!("{}", r.iterations),
                },
                if r.success {
                    format!("{} ({})", g4(r.hinf_tzw), hinf_cell(r))
                } else {
                    "—".into()
                },
                g4(r.hinf_cl),
                r.hinf_cl_vs_brl.map_or("—".into(), pct),
                pct(r.gamma_ratio),
                pct(r.decay_sat),
                ts,
                pct(r.overshoot_worst),
                pct(r.overshoot_median),
                if r.certified {
                    "yes"
                } else if r.certified_image {
                    "image"
                } else {
                    "no"
                },
                r.note.clone().unwrap_or_default().replace('|', "/"),
            );
        }
    }
}

fn pid_table(s: &mut String, results: &[MethodResult], reading: TimeReading) {
    use std::fmt::Write as _;
    let rows: Vec<_> = results
        .iter()
        .filter(|r| r.reading == reading && r.method == ExperimentMethod::Pid)
        .filter_map(|r| r.pid.map(|p| (r, p)))
        .collect();
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n### PID loops (output feedback y₁ → u₁; margins of L = C G₁₁ broken at u₁)\n"
    );
    let _ = writeln!(
        s,
        "| problem | stable | k_p | k_i | k_d | M_s | M_t | GM | PM (deg) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for (r, p) in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.problem,
            if r.success { "yes" } else { "no" },
            g4(p.kp),
            g4(p.ki),
            g4(p.kd),
            g4(p.sensitivity_peak),
            g4(p.complementary_peak),
            g4(p.gain_margin),
            g4(p.phase_margin_deg)
        );
    }
}

/// `docs/results.md`: our medians beside the paper's, per-problem tables, the HF2D table
/// and the differences, all from the measured results.
pub fn results_markdown(res: &SuiteResults, machine: &str) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "# Reproducing the S2C paper's experiment\n");
    let _ = writeln!(
        s,
        "Generated by `cargo run --release -p s2c-cli -- bench-suite --all-bundled --markdown docs/results.md` \
         (or `cargo run --release -p s2c-experiment --example paper_table`); protocol: `docs/experiment.md` (frozen requirements, \
         Monte Carlo horizon max(20 s, 2.5 T_req), deterministic agents). Do not edit by hand.\n"
    );
    let _ = writeln!(
        s,
        "Run: {} jobs in {:.1} s wall on {} worker thread(s), {machine}.\n",
        res.results.len(),
        res.wall_seconds,
        res.threads
    );
    let _ = writeln!(
        s,
        "Definitions: success = a stabilising controller; conv ≤ 6 is counted against the *original* \
         requirements in two ways. (a) The paper's: one of the first 6 iterations (index 0–5; a single-shot \
         method: its one design) meets every requirement but overshoot, with the H∞ requirement read on \
         ‖H_cl‖∞ (`s2c_adapt::Basis::Paper`) and no certificate asked for. (b) Ours: one of the first 6 \
         iterations meets every requirement (\"(b) no OS\": every one but overshoot) with H∞ read on ‖T_zw‖∞, \
         and the delivered design meets the same requirements with its H∞ verdict *met (certified)*: a certified \
         bound within γ_req + slack (the synthesis γ_c or the analysis BRL level γ_a of the fixed gain; LQR–H2 \
         and PID have only γ_a). \"yes (n)\" gives the iterations used up to the first qualifying one, \"no (n)\" \
         one found after the 6th; \"it / LMI solves\" are the loop's iterations and conic solves (probes of the \
         search advisor included). S2C (no floor) and S2C (full) use the paper's rule-based advisor, S2C (search) \
         the search advisor with the same loop options. ‖H_cl‖ = ‖C1(sI − A_cl)⁻¹B1‖∞ \
         normalised per problem to BRL; γ = the certified level γ_c for LMI methods and the recomputed \
         ‖T_zw‖∞ for LQR–H2 and PID; DecaySat = achieved decay rate / α_req. A method without a stabilising \
         controller counts with ‖H_cl‖ = γ = ∞ and DecaySat = 0. Overshoot is the state-norm peak of \
         docs/method.md §4; settling is the 2 % state-norm settling time. Discrete plants are measured on the \
         discrete loop (K_d), and their certificate covers the Tustin image only (\"image\").\n"
    );
    for reading in [TimeReading::AsStated, TimeReading::Paper] {
        if !res.results.iter().any(|r| r.reading == reading) {
            continue;
        }
        let _ = writeln!(
            s,
            "## Reading: {} ({})\n",
            reading.as_str(),
            match reading {
                TimeReading::AsStated => "only DIS5 is discrete, T = 1 s",
                TimeReading::Paper => "NN2, AC5, NN8 and DIS5 are discrete, T = 1 s",
            }
        );
        let _ = writeln!(
            s,
            "### Medians over the paper's problems, beside the paper's\n"
        );
        summary_table(&mut s, &res.summaries, reading, true);
        let _ = writeln!(s, "\n### Per problem\n");
        problem_table(&mut s, &res.results, reading, &PAPER_PROBLEMS);
        pid_table(&mut s, &res.results, reading);
        let _ = writeln!(s, "\n### Findings ({})\n", reading.as_str());
        findings(&mut s, res, reading);
    }
    if res
        .results
        .iter()
        .any(|r| HF2D_PROBLEMS.contains(&r.problem.as_str()))
    {
        let _ = writeln!(s, "## HF2D problems (as-stated)\n");
        summary_table(&mut s, &res.hf2d_summaries, TimeReading::AsStated, false);
        let _ = writeln!(s);
        problem_table(&mut s, &res.results, TimeReading::AsStated, &HF2D_PROBLEMS);
    }
    if !res.native_discrete.is_empty() {
        let _ = writeln!(s, "\n## Native discrete synthesis (docs/method.md §5b)\n");
        let _ = writeln!(
            s,
            "The discrete plants of the run, designed two ways at the decay rate α_req (disk |λ| ≤ e^(−α_req T); γ minimised, no γ bound): \
             natively by the discrete bounded-real LMI, whose γ_c certifies the discrete loop K closes, and on the exact Tustin image, \
             whose γ_c certifies the image while the loop K_d closes is only verified (its recomputed discrete ‖T_zw‖∞ beside it). \
             \"S2C (native discrete)\" is the S2C loop with the search advisor and native synthesis, judged as S2C (search) (reading (b), \
             within {} iterations). NN8 has no paper-reading row (Tustin cannot map it), so its as-stated requirements stand in. \
             The paper-faithful methods above keep the Tustin path.\n",
            res.convergence_iterations
        );
        native_discrete_table(&mut s, &res.native_discrete);
    }
    if !res.output_feedback.is_empty() {
        let _ = writeln!(s, "\n## Dynamic output feedback (docs/method.md §5c)\n");
        let _ = writeln!(
            s,
            "Every problem of the run as COMPleib states it, designed by full-order dynamic output feedback from the measured y \
             (the Scherer–Gahinet–Chilali LMI, γ minimised, no decay region), beside the static state-feedback BRL optimum (which \
             measures the whole state) and the run's PID loop (SISO y₁ → u₁, the paper's only output-feedback baseline). γ_a is \
             the certified level of the reconstructed closed loop of order 2 n_x (its Lyapunov matrix re-checked by Cholesky); \
             ‖T_zw‖∞ is recomputed by the Hamiltonian method; certified means stable, γ_a found and ‖T_zw‖∞ ≤ γ_a (1 + 1e-6). \
             Neither comparison is a bound: output feedback can beat state feedback where D21 ≠ 0 (y then carries w), never \
             where D21 = 0 (Khargonekar, Petersen & Zhou, IEEE TAC 33(8), 1988: dynamic state feedback does no better than \
             static). The static BRL is shown twice, with the paper's X ⪰ 0.1 I and with X ⪰ 1e-6 I, because the paper's bound \
             on X is binding on several problems: AC15's 18.02 (the figure an LMI peer's output-feedback 14.87 was compared with) \
             is 14.86 without it.\n\n\
             Riccati-based synthesis (python-control 0.10.2's hinfsyn, SLICOT SB10AD; shared/reference/output_feedback.json, \
             40 s per plant) returned a controller on AC4 only (γ = 0.55729) and did not return on the other continuous problems; \
             every problem it did not solve that has a \"yes\" below is one s2c certifies where SB10AD gave nothing.\n"
        );
        output_feedback_table(&mut s, &res.output_feedback);
    }
    s
}

fn findings(s: &mut String, res: &SuiteResults, reading: TimeReading) {
    use std::fmt::Write as _;
    let budget = res.convergence_iterations;
    let rs: Vec<&MethodResult> = res
        .results
        .iter()
        .filter(|r| r.reading == reading && PAPER_PROBLEMS.contains(&r.problem.as_str()))
        .collect();
    let of = |m: ExperimentMethod| rs.iter().filter(move |r| r.method == m);
    let names = |v: Vec<&&MethodResult>| {
        v.iter()
            .map(|r| r.problem.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let full_unstable: Vec<_> = of(ExperimentMethod::S2cFull)
        .filter(|r| !r.success)
        .collect();
    let _ = writeln!(
        s,
        "- **S2C (full) stabilises {} of {} problems.**{}",
        of(ExperimentMethod::S2cFull).filter(|r| r.success).count(),
        of(ExperimentMethod::S2cFull).count(),
        if full_unstable.is_empty() {
            String::new()
        } else {
            format!(
                " Not stabilised: {} ({}).",
                names(full_unstable.clone()),
                full_unstable
                    .iter()
                    .map(|r| r.note.clone().unwrap_or_default())
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        }
    );
    let count =
        |m: ExperimentMethod, f: &dyn Fn(&MethodResult) -> bool| of(m).filter(|r| f(r)).count();
    let n_of = |m: ExperimentMethod| of(m).count();
    let list_or_none = |v: Vec<&&MethodResult>| {
        if v.is_empty() {
            "none".to_string()
        } else {
            names(v)
        }
    };
    let _ = writeln!(
        s,
        "- **Convergence against the original requirements, two ways** (within {budget} iterations; (a) the paper's: H∞ on ‖H_cl‖∞, overshoot not counted, no certificate; (b) ours: H∞ on ‖T_zw‖∞ and certified on the delivered design, every requirement / overshoot not counted). Problems converged, (a) / (b) / (b) without overshoot: {}. S2C (full) misses under (a): {}; under (b) without overshoot: {}. The paper counts convergence against the specification its AdaptAgent relaxed; s2c never relaxes a requirement silently (relaxations reported per run: {} in total for S2C (full)).",
        ExperimentMethod::ALL
            .iter()
            .filter(|m| n_of(**m) > 0)
            .map(|&m| format!(
                "{} {}/{}/{} of {}",
                m.paper_name(),
                count(m, &|r| r.converged_without_overshoot),
                count(m, &|r| r.converged_certified),
                count(m, &|r| r.converged_certified_without_overshoot),
                n_of(m)
            ))
            .collect::<Vec<_>>()
            .join(", "),
        list_or_none(
            of(ExperimentMethod::S2cFull)
                .filter(|r| !r.converged_without_overshoot)
                .collect()
        ),
        list_or_none(
            of(ExperimentMethod::S2cFull)
                .filter(|r| !r.converged_certified_without_overshoot)
                .collect()
        ),
        of(ExperimentMethod::S2cFull).map(|r| r.relaxations).sum::<usize>()
    );
    let search = ExperimentMethod::S2cSearch;
    if n_of(search) > 0 {
        let misses: Vec<String> = of(search)
            .filter_map(|r| {
                miss_reason(r, true, budget).map(|why| format!("{} ({why})", r.problem))
            })
            .collect();
        let with_os: Vec<_> = of(search).filter(|r| r.converged_certified).collect();
        let mut solves: Vec<f64> = of(search)
            .filter_map(|r| r.lmi_solves)
            .map(f64::from)
            .collect();
        let mut its: Vec<f64> = of(search)
            .filter(|r| r.lmi_solves.is_some())
            .map(|r| f64::from(r.iterations))
            .collect();
        let total: u32 = of(search).filter_map(|r| r.lmi_solves).sum();
        let _ = writeln!(
            s,
            "- **S2C (search)** (the same loop with the search advisor, which solves LMIs to choose each step) converges under (b) without overshoot on {} of {} problems{}. With overshoot counted it converges on {} ({}). Under the paper's reading (a): {} of {}. Median {} loop iterations and {} LMI solves per problem ({} solves in all; the iteration count is the paper's, the solves include every probe).",
            count(search, &|r| r.converged_certified_without_overshoot),
            n_of(search),
            if misses.is_empty() {
                String::new()
            } else {
                format!("; it misses {}", misses.join(", "))
            },
            with_os.len(),
            list_or_none(with_os.clone()),
            count(search, &|r| r.converged_without_overshoot),
            n_of(search),
            count_text(median(&mut its)),
            count_text(median(&mut solves)),
            total
        );
    }
    let os_over: Vec<_> = of(ExperimentMethod::S2cFull)
        .filter(|r| r.success && r.overshoot_worst > 0.15)
        .collect();
    let _ = writeln!(
        s,
        "- **Overshoot is the requirement state feedback does not reach.** With our overshoot (peak of ‖x(t)‖/‖x0‖ − 1 \
         over 50 unit initial states, docs/method.md §4; the paper does not define its own), S2C (full) exceeds 10 % + 5 points on {}. \
         The bounded-real lemma with a decay region constrains the spectrum, not the transient peak of a non-normal loop.",
        if os_over.is_empty() { "no problem".into() } else { names(os_over) }
    );
    let ratio = |m: ExperimentMethod| {
        res.summaries
            .iter()
            .find(|x| x.reading == reading && x.method == m)
    };
    if let (Some(b), Some(f)) = (
        ratio(ExperimentMethod::Brl),
        ratio(ExperimentMethod::S2cFull),
    ) {
        let _ = writeln!(
            s,
            "- **Success of the single-shot BRL.** BRL stabilises {} of the problems here (the paper: 57 %). \
             On the real data every problem is state-feedback stabilisable and the γ ≤ 1.4 γ* bound is feasible by \
             construction of the frozen requirements, so BRL's failures in the paper do not reproduce. S2C (full): \
             {} success, median γ/γ_req {}, DecaySat {}.",
            pct(b.success),
            pct(f.success),
            pct(f.gamma_ratio),
            pct(f.decay_sat)
        );
    }
    if let (Some(nf), Some(f), Some(b)) = (
        ratio(ExperimentMethod::S2cNoFloor),
        ratio(ExperimentMethod::S2cFull),
        ratio(ExperimentMethod::BrlAlpha),
    ) {
        let differ: Vec<_> = of(ExperimentMethod::S2cFull)
            .filter(|r| {
                of(ExperimentMethod::S2cNoFloor)
                    .find(|n| n.problem == r.problem)
                    .is_some_and(|n| (n.hinf_cl - r.hinf_cl).abs() > 1e-9 * r.hinf_cl.abs())
            })
            .collect();
        let _ = writeln!(
            s,
            "- **The gamma floor changes little here.** S2C with and without the floor differ on {} (median ‖H_cl‖ vs BRL {} with, {} without). The floor acts only after a transient violation and trades disturbance rejection for damping; on this data the overshoot violations it reacts to are not reachable by either loop.",
            if differ.is_empty() { "no problem".into() } else { names(differ) },
            pct(f.hinf_cl_vs_brl),
            pct(nf.hinf_cl_vs_brl)
        );
        let _ = writeln!(
            s,
            "- **Where s2c does better than the paper reports.** S2C (full) stabilises {} with every design's certificate re-checked ({} certified, Tustin images counted for discrete plants); its median ‖H_cl‖ is {} of BRL's (paper: 92.5 %) and its median DecaySat {} (paper: 120 %). Single-shot BRL+α is infeasible on {} of the problems at α_req; the loop recovers them by moving its design targets (the re-solve without the γ bound, the decay target and the conditioning bound κ). {}",
            pct(f.success),
            pct(f.certified),
            pct(f.hinf_cl_vs_brl),
            pct(f.decay_sat),
            pct(1.0 - b.success),
            match of(ExperimentMethod::S2cFull).map(|r| r.relaxations).sum::<usize>() {
                0 => "No requirement was relaxed.".to_string(),
                n => format!(
                    "It also relaxed requirements {n} time(s) in total (iterations 8+, within each priority's allowance); every relaxation is in the run's report, and convergence above is still counted against the original values."
                ),
            }
        );
    }
    let lqr_bad: Vec<_> = of(ExperimentMethod::LqrH2).filter(|r| !r.success).collect();
    let pid_bad: Vec<_> = of(ExperimentMethod::Pid).filter(|r| !r.success).collect();
    let _ = writeln!(
        s,
        "- **Baselines.** LQR–H2 fails to stabilise {}; PID (y₁ → u₁ only) fails on {}. PID is an output-feedback \
         design on one loop of a multivariable plant, so its failures on open-loop unstable plants with several \
         unstable modes are structural.",
        if lqr_bad.is_empty() { "no problem".into() } else { names(lqr_bad) },
        if pid_bad.is_empty() { "no problem".into() } else { names(pid_bad) }
    );
    let _ = writeln!(
        s,
        "- **The data differ from the paper's table** (docs/method.md §6): REA2, HE1, DIS2, DIS5 and AC4 are open-loop \
         unstable although the paper calls them stable; only NN1 matches the paper's dimensions; AC4 has D11 ≠ 0, \
         which the paper's Ψ omits (its γ = 0.467 would not bound the true ‖T_zw‖∞ = 0.6965); the paper's Tustin \
         formula halves the strictly proper part (we use the exact map of docs/method.md §3)."
    );
    if reading == TimeReading::Paper {
        let nn8: Vec<_> = rs.iter().filter(|r| r.problem == "NN8").collect();
        if let Some(r) = nn8.first() {
            let _ = writeln!(
                s,
                "- **NN8 under the paper reading** is a D2C failure for every method: {}",
                r.note.clone().unwrap_or_default()
            );
        }
    }
    let _ = writeln!(s);
}

/// A one-line description of this machine for the results file (CPU model and cores,
/// read from /proc/cpuinfo where it exists).
pub fn machine_description() -> String {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{model}, {cores} core(s) available")
}
