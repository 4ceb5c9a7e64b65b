//! `s2c design`: the whole S2C loop from a requirement sentence (docs/method.md §5).
//!
//! ```text
//! s2c design (<FILE> | --compleib NAME) --spec "<text>" [--llm SPEC] [--llm-timeout S]
//!            [--llm-budget S] [--max-iter N]
//!            [--advisor auto|search|rules|llm] [--search-budget N] [--no-floor] [--discrete-method native|tustin] [--method auto|riccati|lmi] [--emit rust|python|c --out DIR]
//!            [--report REPORT.md|REPORT.html] [--plots DIR] [--json]
//!            [--controller auto|state-feedback|output-feedback] [--sample-time T]
//! ```
//!
//! With output feedback (asked for by `--controller`, or by the text under `auto`) the
//! requirements are judged on the closed loop of a dynamic controller
//! (`s2c_design::output_feedback::design_output_feedback`); the JSON is that report.
//!
//! `--report` writes Markdown, or with the extension `.html` (`.htm`) the self-contained
//! HTML certification report with its plots; `--plots DIR` writes the same plots as
//! standalone SVG files. Both paths are checked before the loop runs.
//!
//! Exit codes: 0 requirements met (and certified), 3 best effort, 1 failed, 2 bad input.

use std::path::{Path, PathBuf};

use clap::Args;
use s2c::agent::DesignAdvisor;
use s2c::{
    controller_artifact, DesignReport, Designer, DesignerOptions, Outcome, SearchAdvisor,
    SearchOptions,
};

use crate::error::CliError;
use crate::input::PlantSource;
use crate::output;

/// Arguments of `s2c design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    #[command(flatten)]
    plant: PlantSource,
    /// Sample time for a discrete plant file without one.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    ts: Option<f64>,
    /// The requirements in plain language.
    #[arg(
        long,
        value_name = "TEXT",
        required_unless_present_any = ["requirements", "spec_file"]
    )]
    spec: Option<String>,
    /// Read the requirements text from this file, or from stdin with `-` (at most 1 MiB).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["spec", "requirements"])]
    spec_file: Option<PathBuf>,
    /// The requirements as structured JSON instead of text (the shape `s2c spec --json`
    /// prints: {"h_infinity_norm": {"target": 20, ...}, ...}).
    #[arg(long, value_name = "FILE", conflicts_with = "spec")]
    requirements: Option<PathBuf>,
    /// LLM for SpecInt and Adapt: none (default, deterministic), openai:MODEL,
    /// anthropic:MODEL, ollama:MODEL@URL, vllm:MODEL@URL, replay:FILE, ...
    #[arg(long, value_name = "SPEC", default_value = "none")]
    llm: String,
    #[command(flatten)]
    limits: crate::llm::LlmLimits,
    /// Who adapts the design targets: search (solves LMIs to choose each step), rules (the
    /// paper's rule-based AdaptAgent), llm (the --llm model, falling back to the rules), or
    /// auto: llm when --llm is set, else search.
    #[arg(long, value_name = "NAME", default_value = "auto")]
    advisor: String,
    /// The most trial designs the search advisor solves per iteration (1..=1000).
    #[arg(long = "search-budget", value_name = "N", default_value_t = 36)]
    search_budget: usize,
    /// N_max, the number of syntheses at most.
    #[arg(long = "max-iter", value_name = "N", default_value_t = 10)]
    max_iter: u32,
    /// Disable the gamma floor (docs/method.md §5).
    #[arg(long)]
    no_floor: bool,
    /// How a discrete plant is synthesised: native (the discrete bounded-real lemma, the
    /// default; the discrete loop is certified) or tustin (the paper's method on the exact
    /// Tustin image). Ignored for a continuous plant.
    #[arg(long, value_enum, value_name = "METHOD", default_value = "native")]
    discrete_method: crate::synth::DiscreteMethodArg,
    /// The synthesis path of every iteration: auto (the default: the Riccati path where it
    /// applies, the LMI otherwise), riccati or lmi (docs/method.md §2a).
    #[arg(long, value_enum, value_name = "METHOD", default_value = "auto")]
    method: crate::synth::MethodArg,
    /// Emit the controller in this language (needs --out).
    #[arg(long, value_name = "LANG", requires = "out")]
    emit: Option<String>,
    /// Directory for the emitted files.
    #[arg(long, value_name = "DIR", requires = "emit")]
    out: Option<PathBuf>,
    /// Write the report to this file: Markdown, or HTML with plots when the name ends in
    /// .html (or .htm).
    #[arg(long, value_name = "REPORT.md|REPORT.html")]
    report: Option<PathBuf>,
    /// Write the report's plots as standalone SVG files into this directory (created if
    /// missing).
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Print the whole DesignReport as JSON.
    #[arg(long)]
    json: bool,
    /// The controller structure: state-feedback (u = K x), output-feedback (a dynamic
    /// controller from the measured y, docs/method.md §5c), or auto: output feedback when
    /// the requirement text asks for it ("only the outputs are measured", "output
    /// feedback", ...), else state feedback. The output says which and why.
    #[arg(long, value_enum, value_name = "KIND", default_value = "auto")]
    controller: ControllerArg,
    /// With output feedback and --emit for a continuous plant: the sample time (s) at
    /// which the controller is discretised (Tustin).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    sample_time: Option<f64>,
}

/// `--controller` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ControllerArg {
    /// From the requirement text.
    Auto,
    /// u = K x.
    StateFeedback,
    /// A dynamic controller from y.
    OutputFeedback,
}

pub fn run(args: DesignArgs) -> Result<(), CliError> {
    // Output paths first: a design is never computed only to be lost at the end.
    if let Some(path) = &args.report {
        output::check_file("--report", path)?;
    }
    if let Some(dir) = &args.plots {
        output::check_dir("--plots", dir)?;
    }
    if let Some(dir) = &args.out {
        output::check_dir("--out", dir)?;
    }
    let plant = args.plant.load(args.ts)?;
    let language = match &args.emit {
        Some(l) => Some(
            l.parse::<s2c::codegen::Language>()
                .map_err(|e| CliError::Usage(format!("--emit: {e}")))?,
        ),
        None => None,
    };
    // One backend and one call guard for SpecInt and Adapt: the budget and the circuit
    // breaker cover the whole run.
    let settings = args.limits.settings()?;
    let (interpreter, llm) = s2c::agent::spec::agents_from_spec(&args.llm, &settings)
        .map_err(|e| CliError::Usage(format!("--llm: {e}")))?;
    let structured = match &args.requirements {
        Some(path) => Some(read_requirements(path)?),
        None => None,
    };
    let text = if structured.is_some() {
        String::new()
    } else {
        crate::input::spec_text(args.spec.as_deref(), args.spec_file.as_deref())?
    };
    // Under `auto` SpecInt reads the text once, here, for the structure it asks for (the
    // model's reading when a model answered, else the rules'); the design then gets the
    // same interpretation, not a second model call.
    let interpreter = Remembered::new(interpreter);
    let request = if matches!(args.controller, ControllerArg::Auto) && !text.trim().is_empty() {
        let summary = s2c::design::designer::plant_summary(&plant).map_err(CliError::Design)?;
        let first = interpreter
            .remember(&text, &summary)
            .map_err(|e| CliError::Design(e.into()))?;
        first.controller.map(|c| (c, first.provenance))
    } else {
        None
    };
    let (output_feedback, why) = match (args.controller, &request) {
        (ControllerArg::OutputFeedback, _) => (true, "--controller output-feedback".to_string()),
        (ControllerArg::StateFeedback, _) => (false, "--controller state-feedback".to_string()),
        (ControllerArg::Auto, Some((r, by))) => (
            r.kind == s2c::agent::structure::ControllerKind::OutputFeedback,
            format!(
                "the requirement text says {:?}, read by {}",
                r.quote,
                provenance_text(by)
            ),
        ),
        (ControllerArg::Auto, None) => (false, "the text names no structure".to_string()),
    };
    if output_feedback {
        return run_output_feedback(
            &args,
            &plant,
            &interpreter,
            structured,
            &text,
            language,
            &why,
        );
    }
    let synthesis = s2c::lmi::SynthesisSettings {
        discrete_method: args.discrete_method.into(),
        method: args.method.into(),
        ..s2c::lmi::SynthesisSettings::default()
    };
    let advisor: Box<dyn DesignAdvisor> = match args.advisor.as_str() {
        "auto" if args.llm != "none" => llm,
        "llm" => llm,
        "auto" | "search" => {
            let options = SearchOptions {
                designer: DesignerOptions {
                    gamma_floor: !args.no_floor,
                    synthesis: synthesis.clone(),
                    ..DesignerOptions::default()
                },
                max_probes: args.search_budget,
                ..SearchOptions::default()
            };
            Box::new(
                SearchAdvisor::new(plant.clone(), options)
                    .map_err(|e| CliError::Usage(format!("--search-budget: {e}")))?,
            )
        }
        "rules" => Box::new(s2c::agent::HeuristicAdvisor::default()),
        other => {
            return Err(CliError::Usage(format!(
                "--advisor: {other:?} is none of auto, search, rules, llm"
            )))
        }
    };
    let builder = Designer::builder().plant(plant.clone());
    let builder = match structured {
        Some(r) => builder.requirements(r),
        None => builder.requirements_text(text),
    };
    let designer = builder
        .interpreter(interpreter)
        .boxed_advisor(advisor)
        .max_iterations(args.max_iter)
        .gamma_floor(!args.no_floor)
        .synthesis(synthesis)
        .observer(|it| output::stderr_line(&progress_line(it)))
        .build()
        .map_err(CliError::Design)?;
    let report = designer.run().map_err(CliError::Design)?;
    // A file that cannot be written after all (a full disk) must not discard the design:
    // the result still goes to stdout, and the write error is the exit status.
    let mut write_error = write_report(
        &report,
        &plant,
        args.report.as_deref(),
        args.plots.as_deref(),
    )
    .err();
    if report.controller.is_none() && language.is_some() {
        output::stderr_line(&format!("no controller to emit: {}", report.outcome_reason));
    } else if let (Some(lang), Some(dir)) = (language, &args.out) {
        let artifact = controller_artifact(&report, &today()).map_err(CliError::Design)?;
        let files = s2c::codegen::emit(&artifact, lang).map_err(|e| CliError::Design(e.into()))?;
        match s2c::codegen::write_files(&files, dir) {
            Ok(()) => {
                for f in &files {
                    output::stderr_line(&format!("wrote {}", dir.join(&f.name).display()));
                }
            }
            Err(e) => {
                write_error.get_or_insert(CliError::Design(e.into()));
            }
        }
    }
    if args.json {
        output::json(&report)?;
    } else {
        output::stdout(&summary(&report))?;
    }
    if let Some(e) = write_error {
        return Err(e);
    }
    match report.outcome {
        Outcome::Met => Ok(()),
        Outcome::BestEffort => Err(CliError::BestEffort(report.outcome_reason.to_string())),
        _ => Err(CliError::DesignFailed(report.outcome_reason.to_string())),
    }
}

/// A SpecInt agent that keeps one answer: [`Remembered::remember`] asks the inner agent
/// and stores the interpretation, and the next [`SpecInterpreter::interpret`] of the same
/// text returns it instead of asking again.
struct Remembered {
    inner: Box<dyn s2c::agent::SpecInterpreter>,
    kept: std::sync::Mutex<Option<(String, s2c::agent::Interpretation)>>,
}

impl Remembered {
    fn new(inner: Box<dyn s2c::agent::SpecInterpreter>) -> Self {
        Self {
            inner,
            kept: std::sync::Mutex::new(None),
        }
    }

    /// Interprets `text` and keeps the answer for the next call.
    fn remember(
        &self,
        text: &str,
        plant: &s2c::agent::PlantSummary,
    ) -> Result<s2c::agent::Interpretation, s2c::agent::AgentError> {
        let i = self.inner.interpret(text, plant)?;
        if let Ok(mut kept) = self.kept.lock() {
            *kept = Some((text.to_string(), i.clone()));
        }
        Ok(i)
    }
}

impl s2c::agent::SpecInterpreter for Remembered {
    fn interpret(
        &self,
        text: &str,
        plant: &s2c::agent::PlantSummary,
    ) -> Result<s2c::agent::Interpretation, s2c::agent::AgentError> {
        let kept = self.kept.lock().ok().and_then(|mut k| k.take());
        match kept {
            Some((t, i)) if t == text => Ok(i),
            _ => self.inner.interpret(text, plant),
        }
    }

    fn name(&self) -> String {
        self.inner.name()
    }

    fn usage(&self) -> s2c::agent::Usage {
        self.inner.usage()
    }
}

/// Who read the structure: "the rule-based reader" or "the model NAME".
fn provenance_text(p: &s2c::agent::Provenance) -> String {
    match p.model() {
        Some(model) => format!("the model {model}"),
        None => "the rule-based reader".to_string(),
    }
}

/// `s2c design` with a dynamic output-feedback controller (docs/method.md §5c).
fn run_output_feedback(
    args: &DesignArgs,
    plant: &s2c::lti::Plant,
    interpreter: &dyn s2c::agent::SpecInterpreter,
    structured: Option<s2c::adapt::Requirements>,
    text: &str,
    language: Option<s2c::codegen::Language>,
    why: &str,
) -> Result<(), CliError> {
    if args.report.is_some() || args.plots.is_some() {
        return Err(CliError::Usage(
            "--report and --plots are not available for output feedback yet; use --json".into(),
        ));
    }
    if language.is_some() && plant.time().is_continuous() && args.sample_time.is_none() {
        return Err(CliError::Usage(
            "--emit with output feedback on a continuous plant needs --sample-time T".into(),
        ));
    }
    if plant.dims().ny == 0 {
        return Err(CliError::Usage(format!(
            "plant {} has no measured outputs (ny = 0): output feedback needs y",
            plant.name()
        )));
    }
    output::stderr_line(&format!("controller: dynamic output feedback ({why})"));
    // A plant no controller can stabilise fails before any synthesis, naming the mode.
    if let Some(reason) = s2c_lmi::output_feedback::structural_obstruction(plant)
        .map_err(|e| CliError::Design(e.into()))?
    {
        return Err(CliError::DesignFailed(reason));
    }
    let requirements = match structured {
        Some(r) => r,
        None => {
            let summary = s2c::design::designer::plant_summary(plant).map_err(CliError::Design)?;
            interpreter
                .interpret(text, &summary)
                .map_err(|e| CliError::Design(e.into()))?
                .requirements
        }
    };
    let r = s2c::design::output_feedback::design_output_feedback(
        plant,
        &requirements,
        why,
        &Default::default(),
    )
    .map_err(CliError::Design)?;
    if let (Some(lang), Some(dir), Some(rep)) = (language, &args.out, &r.report) {
        let artifact = s2c::design::output_feedback::dynamic_artifact(
            plant,
            rep,
            args.sample_time,
            s2c::design::output_feedback::ControllerDiscretisation::Tustin,
            &today(),
        )
        .map_err(CliError::Design)?;
        let files =
            s2c::codegen::emit_dynamic(&artifact, lang).map_err(|e| CliError::Design(e.into()))?;
        s2c::codegen::write_files(&files, dir).map_err(|e| CliError::Design(e.into()))?;
        for f in &files {
            output::stderr_line(&format!("wrote {}", dir.join(&f.name).display()));
        }
    }
    if args.json {
        output::json(&r)?;
    } else {
        output::stdout(&output_feedback_summary(&r))?;
    }
    match r.outcome.as_str() {
        "met" => Ok(()),
        "best_effort" => Err(CliError::BestEffort(
            "no output-feedback design met every requirement; delivering the best".into(),
        )),
        _ => Err(CliError::DesignFailed(
            "no output-feedback synthesis produced a design".into(),
        )),
    }
}

fn output_feedback_summary(r: &s2c::design::output_feedback::OutputFeedbackDesignReport) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "plant {}: dynamic output feedback ({}), outcome {} ({} synthesis attempt(s))",
        r.plant,
        r.controller_reason,
        r.outcome,
        r.attempts.len()
    );
    for a in &r.attempts {
        let _ = writeln!(
            s,
            "  attempt: α {} → γ_a {} ‖T_zw‖∞ {} ({} violation(s))",
            a.decay_rate
                .map_or_else(|| "—".into(), |v| format!("{v:.4}")),
            a.gamma_a
                .map_or_else(|| "none".into(), |v| format!("{v:.6}")),
            if a.hinf_tzw.is_finite() {
                format!("{:.6}", a.hinf_tzw)
            } else {
                "inf".into()
            },
            a.violations
        );
    }
    for j in &r.requirements_met {
        let _ = writeln!(
            s,
            "  {:<16} target {:<10} slack {:<8} measured {:<12.4} certified {:<12} {}",
            j.requirement.name(),
            short(j.target),
            short(j.slack),
            j.measured,
            j.certified_bound
                .map_or_else(|| "—".into(), |b| format!("{b:.4}")),
            j.verdict
        );
    }
    if let Some(rep) = &r.report {
        let _ = writeln!(
            s,
            "  controller of order {}: γ_a {}, ‖T_zw‖∞ {:.6}, certified: {}",
            rep.controller.a_k.len(),
            rep.gamma_a
                .map_or_else(|| "none".into(), |v| format!("{v:.6}")),
            rep.hinf_tzw,
            if rep.certified { "yes" } else { "no" }
        );
    }
    s
}

/// Structured requirements from `--requirements FILE`, checked as `Requirements` reads
/// them (naming the field at fault).
fn read_requirements(path: &Path) -> Result<s2c::adapt::Requirements, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::Usage(format!(
            "--requirements: cannot read {}: {e}",
            path.display()
        ))
    })?;
    serde_json::from_str(&text)
        .map_err(|e| CliError::Usage(format!("--requirements {}: {e}", path.display())))
}

/// Whether the report path asks for HTML (`.html`, `.htm`, any case).
fn is_html(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("html") || e.eq_ignore_ascii_case("htm"))
}

/// Writes the report (Markdown or HTML by extension) and the plots.
fn write_report(
    report: &DesignReport,
    plant: &s2c::lti::Plant,
    path: Option<&Path>,
    plots: Option<&Path>,
) -> Result<(), CliError> {
    let html = path.is_some_and(is_html);
    let figures = if html || plots.is_some() {
        s2c::design::plots::figures(report, plant).map_err(CliError::Design)?
    } else {
        Vec::new()
    };
    if let Some(path) = path {
        let text = if html {
            report.to_html_with(&figures)
        } else {
            report.to_markdown()
        };
        output::file(path, &text)?;
    }
    if let Some(dir) = plots {
        std::fs::create_dir_all(dir).map_err(|source| CliError::WriteFile {
            path: dir.display().to_string(),
            source,
        })?;
        for f in &figures {
            let file = dir.join(format!("{}.svg", f.name));
            output::file(&file, &f.svg)?;
            output::stderr_line(&format!("wrote {}", file.display()));
        }
    }
    Ok(())
}

fn progress_line(it: &s2c::IterationRecord) -> String {
    let f = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.4}"));
    format!(
        "iteration {}: γ_target {} γ_min {:.4} α {:.4} κ {} | {:?} γ_c {} maxReλ {} ‖T_zw‖∞ {} ‖H_cl‖∞ {} OS {} T_s {} | {} violation(s), {} LMI solves{}",
        it.iteration,
        f(it.targets.gamma_target),
        it.targets.gamma_min,
        it.targets.alpha,
        f(it.targets.condition_bound),
        it.synthesis,
        f(it.gamma_certified),
        f(it.max_re_eig),
        f(it.hinf_tzw),
        f(it.hinf_disturbance),
        it.overshoot_worst.map_or("—".into(), |o| format!("{:.1}%", 100.0 * o)),
        if it.not_settled > 0 { format!("{} not settled", it.not_settled) } else { f(it.settling_worst) },
        it.violations.len(),
        it.lmi_solves,
        match (&it.stop, &it.proposer) {
            (Some(s), _) => format!(" → stop: {s:?}"),
            (None, Some(p)) => format!(" → next by {p}{}", it.fallback.as_ref().map(|f| format!(" (fallback: {f})")).unwrap_or_default()),
            _ => String::new(),
        }
    )
}

fn summary(r: &DesignReport) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "plant {}: outcome {} — {} ({} iterations, {} LMI solves)\n",
        r.plant.name,
        r.outcome.as_str(),
        r.outcome_reason,
        r.iterations.len(),
        r.lmi_solves
    ));
    if let Some(line) = r.synthesis_paths_text() {
        s.push_str(&format!("  {line}\n"));
    }
    for q in &r.requirements_met {
        s.push_str(&format!(
            "  {:<16} target {:<10} slack {:<8} measured {:<12} certified {:<12} {}\n",
            q.requirement.name(),
            q.target,
            q.slack,
            if q.measured.is_finite() {
                format!("{:.4}", q.measured)
            } else {
                "∞".into()
            },
            q.certified_bound.map_or("none".to_string(), |b| {
                let rel = if q.requirement.is_lower_bound() {
                    "≥"
                } else {
                    "≤"
                };
                format!("{rel} {b:.4}")
            }),
            if q.met() {
                q.verdict.to_string()
            } else {
                "NOT met".to_string()
            }
        ));
    }
    if let Some(d) = &r.diagnosis {
        s.push_str(&format!("  conflict: {}\n", d.statement));
        for f in &d.frontiers {
            let pts: Vec<String> = f
                .points
                .iter()
                .map(|p| match p.y {
                    Some(y) => format!("{:.4}→{:.4}", p.x, y),
                    None => format!("{:.4}→{:?}", p.x, p.status),
                })
                .collect();
            s.push_str(&format!("    {}: {}\n", f.description, pts.join(", ")));
        }
    }
    if let Some(c) = &r.controller {
        s.push_str(&format!("  K = {:?}\n", c.k));
        if let Some(kd) = &c.k_d {
            s.push_str(&format!("  K_d = {kd:?}\n"));
        }
    }
    if let Some(v) = &r.verification {
        s.push_str(&format!(
            "  γ = {:.6}, γ_c = {}, recomputed ‖T_zw‖∞ = {:.6}, certified: {}{}\n",
            v.gamma,
            v.gamma_certified.map_or("—".into(), |g| format!("{g:.6}")),
            v.hinf_tzw,
            r.certified,
            if r.is_native_discrete() {
                " (the discrete loop itself: native discrete synthesis)".to_string()
            } else if r.plant.sample_time.is_some() {
                format!(
                    " (Tustin image certified: {}; discrete loop verified, not certified)",
                    r.certified_image
                )
            } else {
                String::new()
            }
        ));
    }
    for x in &r.relaxations {
        s.push_str(&format!(
            "  RELAXED {}: {} → {} ({})\n",
            x.requirement.name(),
            short(x.old),
            short(x.new),
            x.reason
        ));
    }
    s
}

/// Today's UTC date as YYYY-MM-DD (civil-from-days, H. Hinnant's algorithm).
pub(crate) fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// A value with at most 12 significant digits (relaxation steps like 0.1 · 1.1 print as
/// 0.11, not 0.11000000000000001).
fn short(x: f64) -> String {
    format!("{}", format!("{x:.12e}").parse::<f64>().unwrap_or(x))
}
