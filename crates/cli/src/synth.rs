//! `s2c synth`: certified H∞ state-feedback synthesis (docs/method.md §2–§4).
//!
//! Minimise γ subject to the bounded-real-lemma LMI `Ψ(X, Y, γ) ⪯ −ε(1 + γ) I`,
//! `X ⪰ x_min I`, optionally `He(A X + B Y) + 2 α X ⪯ −ε I` and `γ_min ≤ γ ≤ γ_max`, and
//! return `u = K x` with `K = Y X⁻¹` (s2c-lmi). The certificate is then re-checked by
//! Cholesky at the returned (X, Y) and completed with `‖T_zw‖∞` of
//! `(A + BK, B1, C1 + D12 K, D11)` recomputed by s2c-verify's Hamiltonian method: a
//! design is `certified` only when both agree, `‖T_zw‖∞ ≤ γ_c (1 + 1e-8)`.
//!
//! With `--verify` the design also gets s2c-verify's `VerificationReport` (stability,
//! recomputed ‖T_zw‖∞ and the paper's ‖C1 (sI − A_cl)⁻¹ B1‖∞, H2, Monte Carlo transients
//! over a horizon of max(20 s, 2.5·T_s) when `--settling-time T_s` is given).
//!
//! `--gain-max G` bounds ‖K‖₂ ≤ G (a sufficient LMI condition, checked on the returned K by
//! SVD and reported as `gain_norm`). Where the solver stalls (the optima of NN3 and AC4 are
//! not attained) the LMI is re-solved
//! in the coordinates of its last point (`--recentrings N`, default 3, 0 for one solve);
//! the text and the JSON field `resolves` say how many re-solves led to the point.
//! `--kkt-solver qdldl|faer` forces clarabel's KKT factorisation (default `auto`), and
//! `--threads N` lets the supernodal one use N threads.
//!
//! `--method auto|riccati|lmi` picks the path (docs/method.md §2a): `auto` (the default)
//! runs the γ-iteration on the H∞ Riccati equation where it applies and the constraints
//! allow, and the LMI otherwise; both are certified by the same Cholesky re-check of Ψ.
//! The text's `method:` line and the JSON fields `method`, `method_requested` and
//! `method_note` say which path produced the design and why.
//!
//! A discrete plant is synthesised on its exact Tustin image; the report then also gives
//! `K_d`, the spectral radius `ρ(A_d + B_d K_d)` and the discrete loop's H∞ norm
//! (verified, not LMI-certified), and `certified` stays false (docs/method.md §3).
//!
//! Exit code 0 with a design, 1 when the solver returns none (the report is printed
//! first), 2 on bad input.
//!
//! # References
//! - docs/method.md §2 (the LMI), §3 (discrete plants through Tustin) and §4 (certificate and
//!   verification) of this project.
//! - S. Boyd et al., *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994.

use std::fmt::Write as _;

use clap::{Args, ValueEnum};
use faer::MatRef;
use s2c::{verify_design, VerificationReport, VerifyOptions};
use s2c_lmi::{
    check_certificate, hinf_state_feedback, Certificate, DiscreteMethod, HinfConstraints,
    HinfOptions, KktSolver, SolveInfo, StateFeedbackDesign, Synthesis, SynthesisMethod,
};
use s2c_lti::{Complex64, Plant, TimeDomain};
use s2c_verify::{hinf_norm, HinfNormOptions, MonteCarloReport};
use serde::Serialize;
use serde_json::Value;

use crate::error::CliError;
use crate::input::PlantSource;
use crate::output;

/// Arguments of `s2c synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    #[command(flatten)]
    source: PlantSource,
    /// Sample time (s) for a discrete plant file with `sample_time: null`.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    ts: Option<f64>,
    /// Settling-time target (s): decay rate α = 3.9 / TS.
    #[arg(
        long,
        value_name = "TS",
        conflicts_with = "decay_rate",
        allow_negative_numbers = true
    )]
    settling_time: Option<f64>,
    /// Decay rate α: every closed-loop pole has Re λ ≤ −α.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    decay_rate: Option<f64>,
    /// Lower bound on γ.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    gamma_min: Option<f64>,
    /// Upper bound on γ (the H∞ requirement); below the optimum the LMI is infeasible.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    gamma_max: Option<f64>,
    /// X ⪰ E·I (default 0.1, as the paper).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    x_min_eig: Option<f64>,
    /// Bound on the gain, ‖K‖₂ ≤ G (actuator limits; `HinfConstraints::gain_max`).
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    gain_max: Option<f64>,
    /// Re-centrings allowed where the solver stalls (default 3; 0: a single solve, as a
    /// plain CVXPY script would do). See `SynthesisSettings::recentrings`.
    #[arg(long, value_name = "N")]
    recentrings: Option<u32>,
    /// The factorisation of clarabel's KKT systems (default auto: QDLDL for small LMIs,
    /// faer's supernodal LDLᵀ for large ones). See `SolverSettings::kkt_solver`.
    #[arg(long, value_enum, value_name = "METHOD")]
    kkt_solver: Option<KktArg>,
    /// Threads for the supernodal factorisation (default 1, reproducible; 0: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<u32>,
    /// How a discrete plant is synthesised: native (the discrete bounded-real lemma, the
    /// default; the discrete loop is certified) or tustin (the paper's method, on the
    /// exact Tustin image; the image is certified). Ignored for a continuous plant.
    #[arg(long, value_enum, value_name = "METHOD", default_value = "native")]
    discrete_method: DiscreteMethodArg,
    /// The synthesis path: auto (the default: the Riccati path where it applies and the
    /// constraints allow, the LMI otherwise), riccati (γ-iteration on the H∞ Riccati
    /// equation, O(n³) per step and O(n²) memory; an error where it does not apply) or lmi
    /// (the bounded-real-lemma LMI). Both are certified by the same Cholesky re-check of Ψ
    /// (docs/method.md §2a).
    #[arg(long, value_enum, value_name = "METHOD", default_value = "auto")]
    method: MethodArg,
    /// Synthesise a full-order dynamic output-feedback controller from the measured
    /// outputs y instead of u = K x (docs/method.md §5c); certified on the closed loop of
    /// order 2 nx. The JSON carries "controller" {A_k, B_k, C_k, D_k}, γ, γ_a and the
    /// closed-loop poles.
    #[arg(long, conflicts_with_all = ["x_min_eig", "gain_max", "recentrings"])]
    output_feedback: bool,
    /// With --output-feedback: D_k = 0 (no direct feedthrough from y to u).
    #[arg(long, requires = "output_feedback")]
    strictly_proper: bool,
    /// With --output-feedback: emit the controller in discrete time (rust, python or c)
    /// into --out DIR: x_k[k+1] = A_d x_k + B_d y, u = C_d x_k + D_d y.
    #[arg(long, value_name = "LANG", requires_all = ["output_feedback", "out"])]
    emit: Option<String>,
    /// Directory for the emitted files.
    #[arg(long, value_name = "DIR", requires = "emit")]
    out: Option<std::path::PathBuf>,
    /// Sample time (s) at which a continuous plant's controller is discretised for
    /// --emit (a discrete plant's controller runs at the plant's own sample time).
    #[arg(
        long,
        value_name = "T",
        requires = "emit",
        allow_negative_numbers = true
    )]
    sample_time: Option<f64>,
    /// How a continuous controller is discretised for --emit: tustin (default) or zoh.
    #[arg(
        long,
        value_enum,
        value_name = "METHOD",
        requires = "emit",
        default_value = "tustin"
    )]
    discretise: DiscretiseArg,
    /// Also run s2c-verify's verification report of the design (stability, recomputed
    /// norms, H2, Monte Carlo transients; in the JSON as "verification", with infinite
    /// values as the string "inf").
    #[arg(long)]
    verify: bool,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

impl SynthArgs {
    /// The library options; a value out of range is an [`s2c_lmi::LmiError::InvalidOption`]
    /// naming the option.
    fn options(&self) -> Result<HinfOptions, CliError> {
        let mut o = match self.settling_time {
            Some(ts) => HinfOptions::from_settling_time(ts)?,
            None => HinfOptions::from(HinfConstraints {
                decay_rate: self.decay_rate,
                ..HinfConstraints::default()
            }),
        };
        let c = &mut o.constraints;
        c.gamma_min = self.gamma_min;
        c.gamma_max = self.gamma_max;
        if let Some(e) = self.x_min_eig {
            c.x_min_eig = e;
        }
        c.gain_max = self.gain_max;
        if let Some(n) = self.recentrings {
            o.settings.recentrings = n;
        }
        if let Some(k) = self.kkt_solver {
            o.settings.solver.kkt_solver = match k {
                KktArg::Auto => KktSolver::Auto,
                KktArg::Qdldl => KktSolver::Qdldl,
                KktArg::Faer => KktSolver::Faer,
            };
        }
        if let Some(t) = self.threads {
            o.settings.solver.threads = t;
        }
        o.settings.discrete_method = self.discrete_method.into();
        o.settings.method = self.method.into();
        o.validate()?;
        Ok(o)
    }
}

/// `--discrete-method` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum DiscreteMethodArg {
    /// The discrete bounded-real lemma (docs/method.md §5b).
    Native,
    /// The exact Tustin image (docs/method.md §3), as the paper.
    Tustin,
}

impl From<DiscreteMethodArg> for DiscreteMethod {
    fn from(a: DiscreteMethodArg) -> Self {
        match a {
            DiscreteMethodArg::Native => DiscreteMethod::Native,
            DiscreteMethodArg::Tustin => DiscreteMethod::Tustin,
        }
    }
}

/// `--method` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum MethodArg {
    /// The Riccati path where it applies, the LMI otherwise.
    Auto,
    /// The γ-iteration on the H∞ Riccati equation.
    Riccati,
    /// The bounded-real-lemma LMI.
    Lmi,
}

impl From<MethodArg> for SynthesisMethod {
    fn from(a: MethodArg) -> Self {
        match a {
            MethodArg::Auto => SynthesisMethod::Auto,
            MethodArg::Riccati => SynthesisMethod::Riccati,
            MethodArg::Lmi => SynthesisMethod::Lmi,
        }
    }
}

/// `--discretise` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum DiscretiseArg {
    /// Bilinear (Tustin), no prewarp.
    Tustin,
    /// Zero-order hold.
    Zoh,
}

/// `--kkt-solver` values ([`KktSolver`] is `#[non_exhaustive]`, so clap gets its own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum KktArg {
    /// QDLDL when the factor is sparse, faer's supernodal LDLᵀ otherwise.
    Auto,
    /// QDLDL (simplicial).
    Qdldl,
    /// faer's supernodal LDLᵀ.
    Faer,
}

/// The certificate and the closed-loop facts of a returned design.
struct Report {
    cert: Certificate,
    /// Eigenvalues of the synthesis plant's `A + B K`.
    poles: Vec<Complex64>,
    /// For a discrete plant: `(K_d, ρ(A_d + B_d K_d), ‖discrete T_zw‖∞)`.
    discrete: Option<DiscreteReport>,
}

struct DiscreteReport {
    k_d: Vec<Vec<f64>>,
    spectral_radius: f64,
    hinf: Option<f64>,
}

/// Re-checks the certificate and computes the closed-loop facts of `d`.
fn report(plant: &Plant, d: &StateFeedbackDesign) -> Result<Report, CliError> {
    let loop_c = d.synthesis_plant.closed_loop(d.k.as_ref())?;
    let mut cert = check_certificate(d)?;
    // A norm routine that fails leaves the design uncertified rather than discarding it.
    cert = match hinf_norm(&loop_c, &HinfNormOptions::default()) {
        Ok(h) => cert.with_hinf_norm(h.value, d.is_tustin_image()),
        Err(e) => {
            let prior = cert.reason.take().unwrap_or_default();
            cert.reason = Some(format!("{prior}: the recomputation failed: {e}"));
            cert
        }
    };
    let poles = loop_c.poles()?;
    let discrete = match &d.discrete {
        Some(g) => {
            let loop_d = plant.closed_loop(g.k_d.as_ref())?;
            Some(DiscreteReport {
                k_d: rows(g.k_d.as_ref()),
                spectral_radius: loop_d.spectral_radius()?,
                hinf: hinf_norm(&loop_d, &HinfNormOptions::default())
                    .ok()
                    .map(|h| h.value),
            })
        }
        None => None,
    };
    Ok(Report {
        cert,
        poles,
        discrete,
    })
}

fn rows(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn max_re(poles: &[Complex64]) -> f64 {
    poles.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The re-solves behind a design (`SynthesisSettings::refinements` and `recentrings`).
#[derive(Serialize)]
struct Resolves {
    /// Margin re-solves and polishes in the attempt that produced the point.
    refinements: u32,
    /// Re-centrings kept.
    recentrings: u32,
    /// The strict margin ε of the returned point.
    strict_margin_used: f64,
}

#[derive(Serialize)]
struct SynthJson {
    plant: String,
    status: s2c_lmi::SolveStatus,
    /// The method asked (`auto`, `riccati`, `lmi`).
    method_requested: SynthesisMethod,
    /// The path that produced the design (`riccati` or `lmi`; null without a design).
    method: Option<SynthesisMethod>,
    /// Why `auto` chose the LMI, or a note on a conservative Riccati point.
    method_note: Option<String>,
    /// α imposed (from `--settling-time` or `--decay-rate`).
    #[serde(with = "s2c_json::float_opt")]
    decay_rate: Option<f64>,
    #[serde(with = "s2c_json::float_opt")]
    gamma: Option<f64>,
    #[serde(rename = "K")]
    k: Option<Vec<Vec<f64>>>,
    /// Present for discrete plants only (null without a design).
    #[serde(rename = "K_discrete", skip_serializing_if = "Option::is_none")]
    k_discrete: Option<Option<Vec<Vec<f64>>>>,
    /// Of the synthesis plant's loop (for a discrete plant: its continuous image).
    closed_loop_eigenvalues: Option<Vec<[f64; 2]>>,
    #[serde(with = "s2c_json::float_opt")]
    max_re_eig: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    discrete_spectral_radius: Option<Option<f64>>,
    /// ‖T_zw‖∞ of the discrete loop: verified, not LMI-certified (docs/method.md §3).
    #[serde(skip_serializing_if = "Option::is_none")]
    discrete_hinf_norm: Option<Option<f64>>,
    certificate: Option<Certificate>,
    /// The final solve (re-solves before it are counted in `resolves`).
    solver: SolveInfo,
    /// Re-solves that led to the returned point (null without a design).
    resolves: Option<Resolves>,
    /// With `--verify` only: the `VerificationReport`, `{"error": ...}` if it failed, null
    /// without a design.
    #[serde(skip_serializing_if = "Option::is_none")]
    verification: Option<Value>,
}

/// Runs `s2c synth`.
pub fn run(a: SynthArgs) -> Result<(), CliError> {
    let opts = a.options()?;
    let plant = a.source.load(a.ts)?;
    if a.output_feedback {
        let mut o = s2c_lmi::OutputFeedbackOptions {
            decay_rate: opts.constraints.decay_rate,
            gamma_min: opts.constraints.gamma_min,
            gamma_max: opts.constraints.gamma_max,
            strictly_proper: a.strictly_proper,
            ..Default::default()
        };
        // The output-feedback tolerances stay its own; the factorisation and threads are
        // the user's.
        o.solver.kkt_solver = opts.settings.solver.kkt_solver;
        o.solver.threads = opts.settings.solver.threads;
        o.validate()?;
        let emit = match (&a.emit, &a.out) {
            (Some(lang), Some(dir)) => Some(crate::controller::Emit {
                language: lang
                    .parse::<s2c::codegen::Language>()
                    .map_err(|e| CliError::Usage(format!("--emit: {e}")))?,
                dir: dir.clone(),
                sample_time: a.sample_time,
                method: match a.discretise {
                    DiscretiseArg::Tustin => {
                        s2c::design::output_feedback::ControllerDiscretisation::Tustin
                    }
                    DiscretiseArg::Zoh => {
                        s2c::design::output_feedback::ControllerDiscretisation::Zoh
                    }
                },
            }),
            _ => None,
        };
        return crate::controller::synth(&plant, &o, a.settling_time, a.json, emit.as_ref());
    }
    let is_discrete = matches!(plant.time(), TimeDomain::Discrete { .. });
    let synthesis = hinf_state_feedback(&plant, &opts)?;
    let info = synthesis.info();
    let design = match &synthesis {
        Synthesis::Design(d) => Some((d, report(&plant, d)?)),
        Synthesis::NoDesign(_) => None,
    };
    let verified = match (&design, a.verify) {
        (Some((d, _)), true) => {
            let vo = VerifyOptions {
                settling_requirement: a.settling_time,
                ..VerifyOptions::default()
            };
            Some(verify_design(&plant, d, &vo).map_err(|e| e.to_string()))
        }
        _ => None,
    };
    let verification = a.verify.then(|| match &verified {
        Some(Ok(r)) => verification_json(r),
        Some(Err(e)) => serde_json::json!({ "error": e }),
        None => Value::Null,
    });

    if a.json {
        let disc = |f: &dyn Fn(&DiscreteReport) -> Option<f64>| {
            is_discrete.then(|| {
                design
                    .as_ref()
                    .and_then(|(_, r)| r.discrete.as_ref().and_then(f))
            })
        };
        output::json(&SynthJson {
            plant: plant.name().to_string(),
            status: info.status,
            method_requested: opts.settings.method,
            method: design.as_ref().map(|(d, _)| d.method),
            method_note: design.as_ref().and_then(|(d, _)| d.method_note.clone()),
            decay_rate: opts.constraints.decay_rate,
            gamma: design.as_ref().map(|(d, _)| d.gamma),
            k: design.as_ref().map(|(d, _)| rows(d.k.as_ref())),
            k_discrete: is_discrete.then(|| {
                design
                    .as_ref()
                    .and_then(|(_, r)| r.discrete.as_ref().map(|g| g.k_d.clone()))
            }),
            closed_loop_eigenvalues: design
                .as_ref()
                .map(|(_, r)| r.poles.iter().map(|l| [l.re, l.im]).collect()),
            max_re_eig: design.as_ref().map(|(_, r)| max_re(&r.poles)),
            discrete_spectral_radius: disc(&|g| Some(g.spectral_radius)),
            discrete_hinf_norm: disc(&|g| g.hinf),
            certificate: design.as_ref().map(|(_, r)| r.cert.clone()),
            solver: info,
            resolves: design.as_ref().map(|(d, _)| Resolves {
                refinements: d.refinements,
                recentrings: d.recentrings,
                strict_margin_used: d.strict_margin_used,
            }),
            verification,
        })?;
    } else {
        let mut s = text(&plant, &opts, info, design.as_ref());
        if a.verify {
            match &verified {
                Some(Ok(r)) => {
                    let tustin = design.as_ref().is_some_and(|(d, _)| d.is_tustin_image());
                    verification_text(&mut s, r, tustin)
                }
                Some(Err(_)) => {} // the error line on stderr says it
                None => s.push_str("verification: no design to verify\n"),
            }
        }
        output::stdout(&s)?;
    }
    match (design, verified) {
        (None, _) => {
            // Say why when the plant itself is the reason: no gain moves this mode.
            if let Ok(Some(m)) = s2c_lti::uncontrollable_unstable_mode(&plant) {
                output::stderr_line(&format!("note: the plant is not stabilisable: {m}"));
            }
            Err(CliError::NoDesign {
                status: info.status,
            })
        }
        (Some(_), Some(Err(e))) => Err(CliError::VerificationFailed(e)),
        (Some(_), _) => Ok(()),
    }
}

/// The report as JSON, in the float convention of `s2c-json` (∞ as `"inf"`), so that it
/// reads back as a [`VerificationReport`].
fn verification_json(r: &VerificationReport) -> Value {
    serde_json::to_value(r).unwrap_or(Value::Null)
}

fn seconds(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |t| format!("{t:.2} s"))
}

fn monte_carlo_text(s: &mut String, indent: &str, mc: &MonteCarloReport) {
    let _ = writeln!(
        s,
        "{indent}Monte Carlo ({} unit initial states, seed {}, {} s, dt {} s): settling median {}, max {}, not settled {}; overshoot median {:.4}, max {:.4}",
        mc.trials,
        mc.seed,
        mc.horizon,
        mc.dt,
        seconds(mc.settling_time.median),
        seconds(mc.settling_time.max),
        mc.settling_time.not_settled,
        mc.overshoot.median,
        mc.overshoot.max
    );
}

/// A short text summary of the verification report.
fn verification_text(s: &mut String, r: &VerificationReport, tustin: bool) {
    let _ = writeln!(s, "verification (s2c-verify):");
    let _ = writeln!(
        s,
        "  stable: {} (max Re λ = {:+.6}, decay rate {:.6})",
        yes_no(r.stable),
        r.max_re_eig,
        r.decay_rate
    );
    let peak = if r.hinf_peak_frequency.is_infinite() {
        "∞".to_string()
    } else {
        format!("{:.6} rad/s", r.hinf_peak_frequency)
    };
    let _ = writeln!(
        s,
        "  ‖T_zw‖∞ = {} at ω = {peak}; γ = {}",
        number(r.hinf_tzw),
        number(r.gamma)
    );
    let _ = writeln!(
        s,
        "  ‖C1 (sI − A_cl)⁻¹ B1‖∞ = {}",
        number(r.hinf_disturbance)
    );
    let h2 = if r.h2.is_finite() {
        number(r.h2)
    } else {
        "inf".to_string()
    };
    let _ = writeln!(s, "  ‖T_zw‖₂ = {h2}");
    monte_carlo_text(s, "  ", &r.monte_carlo);
    // A native design certifies the discrete loop itself: the image notes do not apply.
    if let Some(d) = &r.discrete {
        let _ = writeln!(
            s,
            "  discrete loop (T = {} s): ρ = {:.6}, stable: {}, ‖T_zw‖∞ = {} ({}), decay rate {:.6}",
            d.ts,
            d.spectral_radius,
            yes_no(d.stable),
            number(d.hinf_tzw),
            if tustin {
                "verified, not LMI-certified"
            } else {
                "LMI-certified"
            },
            d.decay_rate
        );
        monte_carlo_text(s, "    ", &d.monte_carlo);
    }
    let _ = writeln!(
        s,
        "  certified: {}{}",
        yes_no(r.certified),
        if tustin {
            format!(" (on the Tustin image: {})", yes_no(r.certified_image))
        } else {
            String::new()
        }
    );
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// Fixed notation for moderate magnitudes, scientific otherwise (HF2D12 has γ ≈ 1e6).
fn number(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.6}")
    } else {
        format!("{v:.5e}")
    }
}

fn write_rows(s: &mut String, name: &str, m: &[Vec<f64>]) {
    let _ = writeln!(s, "  {name} =");
    for row in m {
        let cells: Vec<String> = row.iter().map(|&v| format!("{:>13}", number(v))).collect();
        let _ = writeln!(s, "    [{} ]", cells.join(" "));
    }
}

fn text(
    plant: &Plant,
    opts: &HinfOptions,
    info: SolveInfo,
    design: Option<&(&StateFeedbackDesign, Report)>,
) -> String {
    let mut s = String::new();
    let time = match plant.time() {
        TimeDomain::Continuous => "continuous".to_string(),
        TimeDomain::Discrete { ts } => match opts.settings.discrete_method {
            DiscreteMethod::Native => format!(
                "discrete, T = {ts} s; synthesised natively by the discrete bounded-real lemma"
            ),
            DiscreteMethod::Tustin => {
                format!("discrete, T = {ts} s; synthesised on its Tustin image")
            }
        },
    };
    let native = plant.time().sample_time().is_some()
        && opts.settings.discrete_method == DiscreteMethod::Native;
    let _ = writeln!(s, "H∞ state feedback for {} ({time})", plant.name());
    if let Some(alpha) = opts.constraints.decay_rate {
        match plant.time().sample_time() {
            Some(ts) if native => {
                let _ = writeln!(
                    s,
                    "  decay rate α = {alpha:.6} (|λ| ≤ e^(−α T) = {:.6})",
                    s2c_lmi::synthesis::disk_radius(alpha, ts)
                );
            }
            _ => {
                let _ = writeln!(s, "  decay rate α = {alpha:.6} (Re λ ≤ −α)");
            }
        }
    }
    let what = match design {
        Some((d, _)) if d.method == SynthesisMethod::Riccati => "Riccati solves",
        _ => "iterations",
    };
    let _ = writeln!(
        s,
        "  status: {} ({} {what}, {:.3} s)",
        info.status, info.iterations, info.seconds
    );
    let Some((d, r)) = design else {
        let _ = writeln!(s, "  no design: the LMI is infeasible or the solver failed");
        return s;
    };
    let _ = writeln!(
        s,
        "  method: {} (requested {}){}",
        d.method.as_str(),
        opts.settings.method.as_str(),
        d.method_note
            .as_ref()
            .map_or_else(String::new, |n| format!("; {n}"))
    );
    if d.refinements > 0 || d.recentrings > 0 {
        let _ = writeln!(
            s,
            "  re-solves: {} re-centring(s), {} margin/polish re-solve(s) (ε = {:.1e}); the \
             status is the final solve's",
            d.recentrings, d.refinements, d.strict_margin_used
        );
    }
    let c = &r.cert;
    let _ = writeln!(s, "  γ   = {:.10}", d.gamma);
    match c.gamma_certified {
        Some(gc) => {
            let _ = writeln!(s, "  γ_c = {gc:.10} (certified level)");
        }
        None => {
            let _ = writeln!(s, "  γ_c = none (the LMI re-check fails)");
        }
    }
    if let Some(h) = c.hinf_recomputed {
        let _ = writeln!(s, "  ‖T_zw‖∞ recomputed = {h:.10}");
    }
    let _ = writeln!(s, "  certified: {}", yes_no(c.certified));
    if plant.time().sample_time().is_some() && !native {
        let _ = writeln!(
            s,
            "  certified on the Tustin image: {}",
            yes_no(c.certified_image)
        );
    }
    if let Some(reason) = &c.reason {
        let _ = writeln!(s, "  reason: {reason}");
    }
    write_rows(&mut s, "K", &rows(d.k.as_ref()));
    match d.gain_max {
        Some(k) => {
            let _ = writeln!(s, "  ‖K‖₂ = {:.6} (bound {k})", c.gain_norm);
        }
        None => {
            let _ = writeln!(s, "  ‖K‖₂ = {:.6}", c.gain_norm);
        }
    }
    let _ = writeln!(s, "  closed-loop poles (A + B K):");
    for l in &r.poles {
        let _ = writeln!(
            s,
            "    {:+.6} {} {:.6}j",
            l.re,
            if l.im < 0.0 { '-' } else { '+' },
            l.im.abs()
        );
    }
    if native {
        let rho = r.poles.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let _ = writeln!(s, "  ρ(A + B K): {rho:.6}");
    } else {
        let _ = writeln!(s, "  max Re λ: {:+.6}", max_re(&r.poles));
    }
    // Native: K is the discrete gain and its loop is the certified one printed above.
    if let Some(g) = r.discrete.as_ref().filter(|_| !native) {
        write_rows(&mut s, "K_d (discrete gain)", &g.k_d);
        let _ = writeln!(s, "  ρ(A_d + B_d K_d) = {:.6}", g.spectral_radius);
        if let Some(h) = g.hinf {
            let _ = writeln!(
                s,
                "  discrete ‖T_zw‖∞ = {h:.6} (verified, not LMI-certified)"
            );
        }
    }
    s
}
