//! `s2c norm`: the H∞ and H2 norms of a plant's w → z channel, open or closed loop.
//!
//! Without `--gain` the system is the open loop `G = (A, B1, C1, D11)`; with
//! `--gain K.json` it is the state-feedback loop `u = K x`,
//! `T_zw = (A + B K, B1, C1 + D12 K, D11)`. Then
//!
//! ```text
//! ‖G‖∞ = sup_ω σ_max(G(jω))      (discrete: sup_{θ ∈ [0, π]} σ_max(G(e^{jθ})), θ = ωT)
//! ‖G‖₂² = tr(C P Cᵀ)             (discrete: tr(C P Cᵀ + D Dᵀ)), P the controllability Gramian
//! ```
//!
//! both by s2c-verify (Hamiltonian level-set methods for H∞, a Lyapunov equation for H2).
//! A discrete plant gives the discrete-time norms, with the peak frequency in rad/s in
//! `[0, π/T]`. An unstable system has both norms ∞; a continuous one with D11 ≠ 0 has
//! H2 = ∞.
//!
//! # References
//! - docs/method.md §1 (the closed loop) and §4 (norm conventions) of this project.
//! - S. Boyd, V. Balakrishnan, *Systems & Control Letters* 15, 1990; N. A. Bruinsma,
//!   M. Steinbuch, *Systems & Control Letters* 14, 1990 (the two-step method).
//! - S. Boyd, V. Balakrishnan, P. Kabamba, *Math. Control Signals Systems* 2, 1989
//!   (bisection).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use s2c_lti::TimeDomain;
use s2c_verify::{h2_norm, hinf_norm, HinfMethod, HinfNorm, HinfNormOptions};
use serde::Serialize;
use serde_json::Value;

use crate::error::CliError;
use crate::input::PlantSource;
use crate::{gain, output};

/// Arguments of `s2c norm`.
#[derive(Debug, Args)]
#[command(
    after_help = "JSON (--json): {\"plant\", \"system\": \"open_loop\" | \"closed_loop\", \
\"time\", \"sample_time\", \"method\", \"hinf\", \"peak_frequency\", \"iterations\", \"h2\", \
\"stable\"}. JSON has no infinity: an infinite value is the string \"inf\" (an unstable \
system's norms; H2 of a continuous system with D11 != 0; a peak at omega = infinity). \
peak_frequency is null for an unstable system; a norm not asked for (--hinf / --h2) is \
null. Discrete plants give discrete-time norms, peak_frequency in rad/s in [0, pi/T]."
)]
pub struct NormArgs {
    #[command(flatten)]
    source: PlantSource,
    /// Sample time (s) for a discrete plant file with `sample_time: null`.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    ts: Option<f64>,
    /// Close the loop with u = K x from this file: {"K": [[...]]} (nu x nx), or the JSON
    /// printed by `s2c synth --json` (for a discrete plant its "K_discrete" is used).
    #[arg(long, value_name = "K.json")]
    gain: Option<PathBuf>,
    /// Close the loop with a dynamic output-feedback controller from this file:
    /// {"A_k", "B_k", "C_k", "D_k"}, or the JSON of `s2c synth --output-feedback --json`.
    /// The system is then the loop of plant and controller, state (x, x_k).
    #[arg(long, value_name = "K.json", conflicts_with = "gain")]
    controller: Option<PathBuf>,
    /// Only the H∞ norm.
    #[arg(long, conflicts_with = "h2")]
    hinf: bool,
    /// Only the H2 norm.
    #[arg(long)]
    h2: bool,
    /// H∞ algorithm: the quadratically convergent two-step level-set method (default) or
    /// Hamiltonian bisection.
    #[arg(long, value_enum, conflicts_with = "h2")]
    method: Option<MethodArg>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    TwoStep,
    Bisection,
}

#[derive(Serialize)]
struct NormJson {
    plant: String,
    system: &'static str,
    time: &'static str,
    sample_time: Option<f64>,
    /// `"K"` or `"K_discrete"`: the field of the gain file used (closed loop only).
    #[serde(skip_serializing_if = "Option::is_none")]
    gain_field: Option<&'static str>,
    method: Option<HinfMethod>,
    hinf: Value,
    peak_frequency: Value,
    iterations: Option<usize>,
    h2: Value,
    stable: bool,
}

/// Runs `s2c norm`.
pub fn run(a: NormArgs) -> Result<(), CliError> {
    let plant = a.source.load(a.ts)?;
    let gain = a
        .gain
        .as_ref()
        .map(|path| gain::read(path, &plant))
        .transpose()?;
    let controller = a
        .controller
        .as_ref()
        .map(|path| crate::controller::read(path, &plant))
        .transpose()?;
    let sys = match (&gain, &controller) {
        (Some(g), _) => plant.closed_loop(g.k.as_ref())?,
        (None, Some(k)) => plant.output_feedback_loop(k)?,
        (None, None) => plant.performance_channel(),
    };
    let stable = sys.is_stable()?;
    let method = match a.method.unwrap_or(MethodArg::TwoStep) {
        MethodArg::TwoStep => HinfMethod::TwoStep,
        MethodArg::Bisection => HinfMethod::Bisection,
    };
    let hinf = if a.h2 {
        None
    } else {
        Some(hinf_norm(
            &sys,
            &HinfNormOptions {
                method,
                ..HinfNormOptions::default()
            },
        )?)
    };
    let h2 = if a.hinf { None } else { Some(h2_norm(&sys)?) };

    if a.json {
        return output::json(&NormJson {
            plant: plant.name().to_string(),
            system: match (&gain, &controller) {
                (Some(_), _) => "closed_loop",
                (None, Some(_)) => "closed_loop_output_feedback",
                (None, None) => "open_loop",
            },
            time: plant.time().label(),
            sample_time: plant.time().sample_time(),
            gain_field: gain.as_ref().map(|g| g.field),
            method: hinf.map(|h| h.method),
            hinf: hinf.map_or(Value::Null, |h| output::number(h.value)),
            peak_frequency: hinf.map_or(Value::Null, |h| output::number(h.peak_frequency)),
            iterations: hinf.map(|h| h.iterations),
            h2: h2.map_or(Value::Null, output::number),
            stable,
        });
    }
    let mut s = String::new();
    let time = match plant.time() {
        TimeDomain::Continuous => "continuous".to_string(),
        TimeDomain::Discrete { ts } => format!("discrete, T = {ts} s"),
    };
    let system = match (&gain, &a.gain, &controller, &a.controller) {
        (Some(g), Some(path), _, _) => {
            format!("closed loop u = K x, {} from {}", g.field, path.display())
        }
        (_, _, Some(k), Some(path)) => format!(
            "closed loop with the output-feedback controller of order {} from {} (state (x, x_k))",
            k.nx(),
            path.display()
        ),
        _ => "open loop w → z".to_string(),
    };
    let _ = writeln!(s, "{} ({time}): {system}", plant.name());
    let _ = writeln!(s, "  stable: {}", if stable { "yes" } else { "no" });
    if let Some(h) = hinf {
        let _ = writeln!(s, "  H∞ norm: {}", hinf_text(&h, plant.time()));
    }
    if let Some(v) = h2 {
        let _ = writeln!(s, "  H2 norm: {}", value_text(v));
    }
    output::stdout(&s)
}

fn value_text(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.10}")
    } else {
        "inf".to_string()
    }
}

fn hinf_text(h: &HinfNorm, time: TimeDomain) -> String {
    let method = match h.method {
        HinfMethod::TwoStep => "two-step",
        HinfMethod::Bisection => "bisection",
    };
    if !h.value.is_finite() {
        return "inf (the system is unstable)".to_string();
    }
    let at = if h.peak_frequency.is_infinite() {
        "ω = ∞".to_string()
    } else {
        match time {
            TimeDomain::Continuous => format!("ω = {:.6} rad/s", h.peak_frequency),
            TimeDomain::Discrete { ts } => format!(
                "ω = {:.6} rad/s (θ = ωT = {:.6})",
                h.peak_frequency,
                h.peak_frequency * ts
            ),
        }
    };
    let plural = if h.iterations == 1 { "" } else { "s" };
    format!(
        "{} at {at} ({method}, {} level-set iteration{plural})",
        value_text(h.value),
        h.iterations
    )
}
