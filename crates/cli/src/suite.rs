//! `s2c bench-suite`: the paper's experiment (docs/experiment.md) on the bundled problems.
//!
//! ```text
//! s2c bench-suite [--problems LIST | --all-bundled] [--time-reading as-stated|paper]
//!                 [--methods LIST] [--json OUT.json] [--markdown OUT.md]
//! ```
//!
//! Jobs (problem × reading × method) run in parallel on the available cores; each is
//! deterministic, so the numbers do not depend on the thread count. Progress goes to
//! stderr, one line per finished job; the medians go to stdout.

use std::path::PathBuf;
use std::sync::Mutex;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use s2c::experiment::{
    jobs, machine_description, results_markdown, run_suite, ExperimentMethod, SuiteSpec,
    TimeReading, HF2D_PROBLEMS, PAPER_PROBLEMS,
};

use crate::error::CliError;
use crate::output;

/// Arguments of `s2c bench-suite`.
#[derive(Debug, Args)]
pub struct SuiteArgs {
    /// Comma-separated problems (e.g. NN1,AC4,DIS5).
    #[arg(long, value_name = "LIST", conflicts_with = "all_bundled")]
    problems: Option<String>,
    /// The paper's 14 problems under both readings and the 4 HF2D problems.
    #[arg(long)]
    all_bundled: bool,
    /// Only this reading of time (default: both).
    #[arg(long, value_name = "as-stated|paper")]
    time_reading: Option<String>,
    /// Comma-separated methods: brl, brl-alpha, s2c-no-floor, s2c-full, s2c-search,
    /// lqr-h2, pid (default: all seven).
    #[arg(long, value_name = "LIST")]
    methods: Option<String>,
    /// Write every result as JSON.
    #[arg(long, value_name = "OUT.json")]
    json: Option<PathBuf>,
    /// Write the results page (docs/results.md).
    #[arg(long, value_name = "OUT.md")]
    markdown: Option<PathBuf>,
    /// Leave out the dynamic output-feedback designs of every problem (docs/method.md
    /// §5c), which are run by default.
    #[arg(long)]
    no_output_feedback: bool,
}

/// A comma-separated list, trimmed, without empty or repeated items (first wins).
fn list(s: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for p in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        if !out.iter().any(|q| q == p) {
            out.push(p.to_string());
        }
    }
    out
}

pub fn run(args: SuiteArgs) -> Result<(), CliError> {
    // Output paths first: a run of many minutes is never computed only to be lost.
    if let Some(path) = &args.json {
        output::check_file("--json", path)?;
    }
    if let Some(path) = &args.markdown {
        output::check_file("--markdown", path)?;
    }
    let problems = match (&args.problems, args.all_bundled) {
        (Some(p), _) => {
            let p = list(p);
            for name in &p {
                s2c::lti::compleib::json_text(name)?;
            }
            p
        }
        (None, true) => PAPER_PROBLEMS
            .iter()
            .chain(HF2D_PROBLEMS.iter())
            .map(|s| s.to_string())
            .collect(),
        (None, false) => {
            return Err(CliError::Usage(
                "give --problems LIST or --all-bundled".into(),
            ))
        }
    };
    if problems.is_empty() {
        return Err(CliError::Usage("--problems: the list is empty".into()));
    }
    let readings = match &args.time_reading {
        Some(r) => vec![r.parse::<TimeReading>()?],
        None => vec![TimeReading::AsStated, TimeReading::Paper],
    };
    let methods = match &args.methods {
        Some(m) => list(m)
            .iter()
            .map(|m| m.parse::<ExperimentMethod>())
            .collect::<Result<Vec<_>, _>>()?,
        None => ExperimentMethod::ALL.to_vec(),
    };
    if methods.is_empty() {
        return Err(CliError::Usage("--methods: the list is empty".into()));
    }
    let spec = SuiteSpec {
        problems,
        readings,
        methods,
        options: Default::default(),
        output_feedback: !args.no_output_feedback,
    };
    let n_jobs = jobs(&spec).len();
    if n_jobs == 0 {
        return Err(CliError::Usage(
            "no job to run: the HF2D problems are run under the as-stated reading only".into(),
        ));
    }
    let bar = ProgressBar::new(n_jobs as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let bar = Mutex::new(bar);
    let results = run_suite(&spec, &|r| {
        if let Ok(b) = bar.lock() {
            b.println(format!(
                "{:<9} {:<7} {:<13} {} {:>7.2} s{}",
                r.reading.as_str(),
                r.problem,
                r.method.as_str(),
                if r.success { "stable  " } else { "UNSTABLE" },
                r.wall_seconds,
                r.note
                    .as_ref()
                    .map(|n| format!("  ({n})"))
                    .unwrap_or_default()
            ));
            b.inc(1);
        }
    })?;
    if let Ok(b) = bar.lock() {
        b.finish_and_clear();
    }
    if let Some(path) = &args.markdown {
        output::file(path, &results_markdown(&results, &machine_description()))?;
    }
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&results)
            .map_err(|e| CliError::Usage(format!("cannot serialise the results: {e}")))?;
        output::file(path, &text)?;
    }
    let mut s = format!(
        "{} jobs in {:.1} s on {} thread(s)\n",
        results.results.len(),
        results.wall_seconds,
        results.threads
    );
    for m in results
        .summaries
        .iter()
        .chain(results.hf2d_summaries.iter())
    {
        s.push_str(&format!(
            "{:<9} {:<15} n={:<2} success {:>5.1}%  conv≤6 paper (no OS) {:>5.1}%  certified {:>5.1}% (no OS {:>5.1}%)  ‖H_cl‖/BRL {:>7.1}%  γ/γ_req {:>7.1}%  DecaySat {:>6.1}%\n",
            m.reading.as_str(),
            m.method.paper_name(),
            m.problems,
            100.0 * m.success,
            100.0 * m.converged_without_overshoot,
            100.0 * m.converged_certified,
            100.0 * m.converged_certified_without_overshoot,
            100.0 * m.hinf_cl_vs_brl,
            100.0 * m.gamma_ratio,
            100.0 * m.decay_sat
        ));
    }
    output::stdout(&s)
}
