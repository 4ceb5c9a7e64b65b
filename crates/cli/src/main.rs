//! `s2c`, the command-line tool of s2c.
//!
//! ```text
//! s2c plant show    (<FILE> | --compleib NAME) [--ts T] [--json]
//! s2c plant convert (<FILE> | --compleib NAME) --to continuous|discrete --method tustin|zoh
//!                   [--ts T] [--prewarp W] [-o OUT.json] [--json]
//! s2c plant list    [--json]
//! s2c synth (<FILE> | --compleib NAME) [--ts T] [--settling-time TS | --decay-rate A]
//!           [--gamma-min G] [--gamma-max G] [--x-min-eig E] [--verify] [--json]
//! s2c norm  (<FILE> | --compleib NAME) [--ts T] [--gain K.json] [--hinf | --h2]
//!           [--method two-step|bisection] [--json]
//! s2c spec  "<requirements text>" [--llm SPEC] [--llm-timeout S] [--llm-budget S] [--json]
//! s2c design (<FILE> | --compleib NAME) --spec "<text>" [--llm SPEC] [--llm-timeout S]
//!           [--llm-budget S] [--max-iter N]
//!           [--no-floor] [--emit rust|python|c --out DIR] [--report REPORT.md] [--json]
//! s2c bench-suite [--problems LIST | --all-bundled] [--time-reading as-stated|paper]
//!           [--methods LIST] [--json OUT.json] [--markdown OUT.md]
//! ```
//!
//! Every subcommand prints readable text by default and exactly one JSON object on
//! stdout with `--json`. Bad input exits with code 2 and a one-line `error: ...` on
//! stderr. Subcommand groups live in their own modules (`plant`, `synth`, `norm`, `spec`,
//! `design`, `suite`), sharing plant loading (`input`), gain files (`gain`), the error type and its
//! exit codes (`error`) and output helpers (`output`).
//!
//! # References
//! - docs/method.md §1–§4 of this project; `data/compleib/README.md` (plant schema).

mod batch;
mod controller;
mod design;
mod error;
mod gain;
mod input;
mod llm;
mod norm;
mod output;
mod plant;
mod spec;
mod suite;
mod synth;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// From plain-language requirements to certified H-infinity state-feedback controllers.
#[derive(Debug, Parser)]
#[command(name = "s2c", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect, convert and list plants.
    Plant(plant::PlantArgs),
    /// Synthesise a certified H-infinity state-feedback gain u = K x (bounded-real LMI),
    /// or with --output-feedback a dynamic controller from the measured outputs.
    Synth(synth::SynthArgs),
    /// H∞ and H2 norms of the w → z channel, open loop or closed with u = K x or a
    /// dynamic controller.
    Norm(norm::NormArgs),
    /// Read plain-language requirements into structured form (SpecInt).
    Spec(spec::SpecArgs),
    /// The whole S2C loop: requirements text in, certified controller (and code) out.
    Design(design::DesignArgs),
    /// Rerun the paper's experiment (docs/experiment.md) on the bundled problems.
    BenchSuite(suite::SuiteArgs),
    /// Run many design or synth jobs from a JSONL file, shardable (docs/scale-out.md).
    Batch(batch::BatchArgs),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Plant(args) => plant::run(args),
        Command::Synth(args) => synth::run(args),
        Command::Norm(args) => norm::run(args),
        Command::Spec(args) => spec::run(args),
        Command::Design(args) => design::run(args),
        Command::BenchSuite(args) => suite::run(args),
        Command::Batch(args) => batch::run(args),
    }
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => error::exit_on_clap_error(e),
    };
    if let Err(e) = run(cli) {
        error::exit_with(&e);
    }
}
