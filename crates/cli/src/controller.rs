//! Dynamic output-feedback controllers in the CLI (docs/method.md §5c): `s2c synth
//! --output-feedback` and reading a controller file (`s2c norm --controller K.json`).
//!
//! A controller file is one JSON object with the fields `"A_k"`, `"B_k"`, `"C_k"`,
//! `"D_k"` (row-major, finite), or the object `s2c synth --output-feedback --json` prints,
//! whose `"controller"` holds them. The controller is `ẋ_k = A_k x_k + B_k y`,
//! `u = C_k x_k + D_k y` in the plant's time domain; its shapes are checked against the
//! plant (`n_k × n_k`, `n_k × n_y`, `n_u × n_k`, `n_u × n_y`).
//!
//! # References
//! - docs/method.md §5c of this project.

use std::fmt::Write as _;
use std::path::Path;

use s2c::{verify_output_feedback, ControllerMatrices, OutputFeedbackReport, VerifyOptions};
use s2c_lmi::{hinf_output_feedback, OutputFeedbackOptions, OutputFeedbackSynthesis, SolveInfo};
use s2c_lti::{Plant, StateSpace, TimeDomain};
use serde::Serialize;
use serde_json::Value;

use crate::error::CliError;
use crate::output;

/// Reads a controller for `plant` from `path` (module docs).
pub fn read(path: &Path, plant: &Plant) -> Result<StateSpace, CliError> {
    let err = |message: String| CliError::Gain {
        path: path.display().to_string(),
        message,
    };
    let doc = crate::gain::read_object(
        path,
        "a controller file is {\"A_k\": .., \"B_k\": .., \"C_k\": .., \"D_k\": ..}",
    )?;
    let obj = match doc.get("controller") {
        Some(Value::Object(inner)) => inner,
        Some(Value::Null) => {
            return Err(err(
                "field `controller` is null (the synth run that wrote it found no design)".into(),
            ))
        }
        _ => &doc,
    };
    let get = |name: &'static str| {
        let v = obj.get(name).ok_or_else(|| {
            err(format!(
                "has no field `{name}` (a controller needs A_k, B_k, C_k, D_k)"
            ))
        })?;
        crate::gain::matrix(name, v).map_err(err)
    };
    let (a, b, c, d) = (get("A_k")?, get("B_k")?, get("C_k")?, get("D_k")?);
    let dims = plant.dims();
    let nk = a.nrows();
    for (name, m, shape) in [
        ("A_k", &a, (nk, nk)),
        ("B_k", &b, (nk, dims.ny)),
        ("C_k", &c, (dims.nu, nk)),
        ("D_k", &d, (dims.nu, dims.ny)),
    ] {
        if (m.nrows(), m.ncols()) != shape {
            return Err(err(format!(
                "field `{name}` is {}x{}, expected {}x{} for plant {} (n_k = {nk}, ny = {}, nu = {})",
                m.nrows(),
                m.ncols(),
                shape.0,
                shape.1,
                plant.name(),
                dims.ny,
                dims.nu
            )));
        }
    }
    if let Some(t) = obj.get("time") {
        let time: TimeDomain = serde_json::from_value(t.clone())
            .map_err(|e| err(format!("field `time` is not a time domain: {e}")))?;
        if time != plant.time() {
            return Err(err(format!(
                "the controller is {} but plant {} is {}",
                describe(time),
                plant.name(),
                describe(plant.time())
            )));
        }
    }
    Ok(StateSpace::new(a, b, c, d, plant.time())?)
}

fn describe(t: TimeDomain) -> String {
    match t {
        TimeDomain::Continuous => "continuous".into(),
        TimeDomain::Discrete { ts } => format!("discrete with T = {ts} s"),
    }
}

#[derive(Serialize)]
struct OutputFeedbackJson<'a> {
    plant: String,
    controller_kind: &'static str,
    status: s2c_lmi::SolveStatus,
    #[serde(with = "s2c_json::float_opt")]
    decay_rate: Option<f64>,
    /// The design's verification (null without a design).
    #[serde(flatten)]
    report: Option<&'a OutputFeedbackReport>,
    /// `controller: null` without a design, so a reader finds the field either way.
    #[serde(skip_serializing_if = "Option::is_none")]
    controller: Option<Value>,
    solver: SolveInfo,
}

/// What `--emit` asks for.
pub struct Emit {
    /// The target language.
    pub language: s2c::codegen::Language,
    /// The output directory.
    pub dir: std::path::PathBuf,
    /// `--sample-time`.
    pub sample_time: Option<f64>,
    /// `--discretise`.
    pub method: s2c::design::output_feedback::ControllerDiscretisation,
}

/// Runs `s2c synth --output-feedback` on a loaded plant.
pub fn synth(
    plant: &Plant,
    opts: &OutputFeedbackOptions,
    settling_requirement: Option<f64>,
    json: bool,
    emit: Option<&Emit>,
) -> Result<(), CliError> {
    if let Some(e) = emit {
        // A bad sample time is found before the synthesis, not after it.
        if let Some(t) = e.sample_time {
            if !(t.is_finite() && t > 0.0) {
                return Err(CliError::Usage(format!(
                    "--sample-time must be positive and finite, got {t}"
                )));
            }
        }
        if plant.time().is_continuous() && e.sample_time.is_none() {
            return Err(CliError::Usage(
                "--emit for a continuous plant needs --sample-time T (the controller is emitted in discrete time)".into(),
            ));
        }
    }
    let out = hinf_output_feedback(plant, opts)?;
    let info = out.info();
    let report = match &out {
        OutputFeedbackSynthesis::Design(d) => Some(verify_output_feedback(
            plant,
            d,
            &VerifyOptions {
                settling_requirement,
                ..VerifyOptions::default()
            },
        )?),
        OutputFeedbackSynthesis::NoDesign(_) => None,
    };
    if let (Some(e), Some(r)) = (emit, &report) {
        let artifact = s2c::design::output_feedback::dynamic_artifact(
            plant,
            r,
            e.sample_time,
            e.method,
            &crate::design::today(),
        )
        .map_err(CliError::Design)?;
        if let Some(w) = artifact.fastest_pole.filter(|w| w * artifact.ts > 0.1) {
            output::stderr_line(&format!(
                "warning: the controller's fastest pole is {w:.4e} rad/s, so ω T = {:.3} > 0.1: its discrete equivalent may differ from the designed controller; choose a smaller --sample-time",
                w * artifact.ts
            ));
        }
        let files = s2c::codegen::emit_dynamic(&artifact, e.language)
            .map_err(|err| CliError::Design(err.into()))?;
        s2c::codegen::write_files(&files, &e.dir).map_err(|err| CliError::Design(err.into()))?;
        for f in &files {
            output::stderr_line(&format!("wrote {}", e.dir.join(&f.name).display()));
        }
    }
    if json {
        output::json(&OutputFeedbackJson {
            plant: plant.name().to_string(),
            controller_kind: "output_feedback",
            status: info.status,
            decay_rate: opts.decay_rate,
            report: report.as_ref(),
            controller: report.is_none().then_some(Value::Null),
            solver: info,
        })?;
    } else {
        output::stdout(&text(plant, opts, info, report.as_ref()))?;
    }
    match report {
        Some(_) => Ok(()),
        None => {
            // Say why when the plant itself is the reason.
            if let Ok(Some(why)) = s2c_lmi::output_feedback::structural_obstruction(plant) {
                output::stderr_line(&format!(
                    "note: no output-feedback controller exists: {why}"
                ));
            }
            Err(CliError::NoDesign {
                status: info.status,
            })
        }
    }
}

fn text(
    plant: &Plant,
    opts: &OutputFeedbackOptions,
    info: SolveInfo,
    r: Option<&OutputFeedbackReport>,
) -> String {
    let mut s = String::new();
    let time = match plant.time() {
        TimeDomain::Continuous => "continuous".to_string(),
        TimeDomain::Discrete { ts } => format!("discrete, T = {ts} s; discrete bounded-real lemma"),
    };
    let _ = writeln!(
        s,
        "H∞ dynamic output feedback for {} ({time}): a controller of order {} from y ({} outputs) to u ({} inputs)",
        plant.name(),
        plant.dims().nx,
        plant.dims().ny,
        plant.dims().nu
    );
    if let Some(alpha) = opts.decay_rate {
        let _ = writeln!(s, "  decay rate α = {alpha:.6} on the closed loop");
    }
    let _ = writeln!(
        s,
        "  status: {} ({} iterations, {:.3} s, final solve)",
        info.status, info.iterations, info.seconds
    );
    let Some(r) = r else {
        let _ = writeln!(
            s,
            "  no design: the LMI is infeasible (γ bound too low, or the plant is not \
             stabilisable through u or not detectable through y) or the solver failed"
        );
        return s;
    };
    let _ = writeln!(
        s,
        "  γ (LMI point) = {:.10}   γ* (least) = {:.10}   {} LMI solves",
        r.gamma, r.gamma_solver, r.solves
    );
    match r.gamma_a {
        Some(g) => {
            let _ = writeln!(
                s,
                "  γ_a = {g:.10} (certified level of the closed loop, Cholesky re-check)"
            );
        }
        None => {
            let _ = writeln!(s, "  γ_a = none (no certificate of the closed loop)");
        }
    }
    let _ = writeln!(s, "  ‖T_zw‖∞ recomputed = {:.10}", r.hinf_tzw);
    let _ = writeln!(
        s,
        "  closed loop (order {}): stable: {}, decay rate {:.6}",
        r.closed_loop_eigenvalues.len(),
        if r.stable { "yes" } else { "no" },
        r.decay_rate
    );
    let _ = writeln!(s, "  certified: {}", if r.certified { "yes" } else { "no" });
    if let Some(reason) = &r.reason {
        let _ = writeln!(s, "  note: {reason}");
    }
    let _ = writeln!(
        s,
        "  reconstruction: cond(I − XY) = {:.3e}, β = {:.4}{}{}",
        r.coupling_condition,
        r.coupling_beta,
        if r.strictly_proper {
            ", strictly proper (D_k = 0)"
        } else {
            ""
        },
        if r.d22_transformed {
            ", D22 ≠ 0 through the loop transformation"
        } else {
            ""
        }
    );
    let c: &ControllerMatrices = &r.controller;
    for (name, m) in [
        ("A_k", &c.a_k),
        ("B_k", &c.b_k),
        ("C_k", &c.c_k),
        ("D_k", &c.d_k),
    ] {
        let _ = writeln!(s, "  {name} =");
        for row in m {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:>14.6e}")).collect();
            let _ = writeln!(s, "    [{} ]", cells.join(" "));
        }
    }
    let mc = &r.monte_carlo;
    let secs = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |t| format!("{t:.2} s"));
    let _ = writeln!(
        s,
        "  Monte Carlo ({} unit plant states, controller at rest, {} s): settling max {}, overshoot max {:.4}",
        mc.trials,
        mc.horizon,
        secs(mc.settling_time.max),
        mc.overshoot.max
    );
    s
}
