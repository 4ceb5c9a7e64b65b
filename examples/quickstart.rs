//! Quick start: the paper's NN1 sentence in, a certified controller and its report out.
//!
//! ```text
//! cargo run --release --example quickstart
//! ```
//! Runs offline with the deterministic agents (rule-based SpecInt, heuristic Adapt).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let report = s2c::Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c::NN1_REQUIREMENTS)
        .observer(|it| {
            eprintln!(
                "iteration {}: γ = {:?}, violations = {}",
                it.iteration,
                it.gamma_certified,
                it.violations.len()
            )
        })
        .build()?
        .run()?;
    println!("{}", report.to_markdown());
    Ok(())
}
