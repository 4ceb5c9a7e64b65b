//! `s2c spec`: read plain-language requirements into the structured form (SpecInt).
//!
//! ```text
//! s2c spec ("<requirements text>" | --spec-file FILE|-) [--llm SPEC] [--llm-timeout S] [--llm-budget S] [--json]
//! ```

use clap::Args;
use s2c::agent::{PlantSummary, SpecInterpreter};

use crate::error::CliError;
use crate::output;

/// Arguments of `s2c spec`.
#[derive(Debug, Args)]
pub struct SpecArgs {
    /// The requirements in plain language.
    #[arg(required_unless_present = "spec_file")]
    text: Option<String>,
    /// Read the requirements from this file, or from stdin with `-` (at most 1 MiB).
    #[arg(long, value_name = "FILE", conflicts_with = "text")]
    spec_file: Option<std::path::PathBuf>,
    /// LLM for SpecInt: none (default, rule-based), openai:MODEL, anthropic:MODEL,
    /// ollama:MODEL@URL, vllm:MODEL@URL, replay:FILE, ...
    #[arg(long, value_name = "SPEC", default_value = "none")]
    llm: String,
    #[command(flatten)]
    limits: crate::llm::LlmLimits,
    /// Print JSON: {"requirements": {...}, "provenance", "fallback", "usage"}.
    #[arg(long)]
    json: bool,
}

pub fn run(args: SpecArgs) -> Result<(), CliError> {
    let settings = args.limits.settings()?;
    let (interpreter, _) = s2c::agent::spec::agents_from_spec(&args.llm, &settings)
        .map_err(|e| CliError::Usage(format!("--llm: {e}")))?;
    // No plant is given: the interpreter sees an empty summary.
    let plant = PlantSummary {
        name: "unspecified".into(),
        nx: 0,
        nu: 0,
        nw: 0,
        nz: 0,
        discrete_ts: None,
        open_loop_stable: true,
        spectral_abscissa: 0.0,
    };
    let text = crate::input::spec_text(args.text.as_deref(), args.spec_file.as_deref())?;
    let i = interpreter
        .interpret(&text, &plant)
        .map_err(CliError::Agent)?;
    if args.json {
        output::json(&serde_json::json!({
            "requirements": i.requirements,
            "provenance": i.provenance.to_string(),
            "fallback": i.fallback,
            "raw_reply": i.raw_reply,
            "usage": i.usage,
        }))
    } else {
        let mut s = format!("read by {}", i.provenance);
        if let Some(f) = &i.fallback {
            s.push_str(&format!(" (fallback: {f})"));
        }
        s.push('\n');
        for q in i.requirements.iter() {
            s.push_str(&format!(
                "  {:<16} target {:<10} slack {:<8} priority {}\n",
                q.kind().name(),
                q.target(),
                q.slack(),
                q.priority().as_str()
            ));
        }
        output::stdout(&s)
    }
}
