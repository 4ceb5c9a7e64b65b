//! Regenerates `docs/results.md`: the paper's experiment on the bundled COMPleib data
//! (docs/experiment.md), both time readings, plus the HF2D table.
//!
//! ```text
//! cargo run --release -p s2c-experiment --example paper_table            # writes docs/results.md
//! cargo run --release -p s2c-experiment --example paper_table -- OUT.md  # elsewhere
//! ```
//! The same as `s2c bench-suite --all-bundled --markdown docs/results.md`.

use s2c_experiment::{
    results_markdown, run_suite, ExperimentMethod, SuiteSpec, TimeReading, HF2D_PROBLEMS,
    PAPER_PROBLEMS,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/results.md".to_string());
    let spec = SuiteSpec {
        problems: PAPER_PROBLEMS
            .iter()
            .chain(HF2D_PROBLEMS.iter())
            .map(|s| s.to_string())
            .collect(),
        readings: vec![TimeReading::AsStated, TimeReading::Paper],
        methods: ExperimentMethod::ALL.to_vec(),
        options: Default::default(),
        output_feedback: true,
    };
    let results = run_suite(&spec, &|r| {
        eprintln!(
            "{} {} {}: {:.2} s",
            r.reading.as_str(),
            r.problem,
            r.method.as_str(),
            r.wall_seconds
        )
    })?;
    std::fs::write(
        &out,
        results_markdown(&results, &s2c_experiment::machine_description()),
    )?;
    eprintln!("wrote {out} ({:.1} s)", results.wall_seconds);
    Ok(())
}
