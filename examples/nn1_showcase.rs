//! The paper's appendix case study (NN1 Showcase): our iteration history beside the
//! paper's table, and why the numbers differ where they do.
//!
//! ```text
//! cargo run --release --example nn1_showcase
//! ```

use s2c::lti::compleib;

/// One row of the paper's table: iteration, γ, γ_min, max Re λ, ‖H_cl‖∞, overshoot %,
/// T_s (s), violations.
type PaperRow = (u32, f64, Option<f64>, f64, f64, f64, f64, usize);

/// The paper's Table "NN1 detailed design history" (GPT-5 baseline).
const PAPER: [PaperRow; 6] = [
    (0, 14.64, None, -0.21, 6.57, 93.9, 18.6, 2),
    (1, 18.00, Some(18.0), -0.16, 5.87, 84.2, 18.2, 2),
    (2, 18.00, Some(18.0), -0.17, 6.02, 72.1, 17.4, 2),
    (3, 18.00, Some(18.0), -0.28, 5.74, 58.3, 16.8, 2),
    (4, 18.00, Some(18.0), -0.33, 5.58, 43.5, 16.3, 1),
    (5, 18.00, Some(18.0), -0.31, 5.61, 34.2, 15.9, 1),
];

fn opt(x: Option<f64>) -> String {
    x.map_or("—".into(), |v| format!("{v:.2}"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let report = s2c::Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c::NN1_REQUIREMENTS)
        .build()?
        .run()?;

    println!("NN1: the paper's table (GPT-5) beside s2c (deterministic agents)\n");
    println!(
        "{:>4} | {:>26} | {:>26} | {:>14} | {:>14} | {:>14} | {:>12} | {:>5}",
        "it",
        "γ paper / ours (γ_c)",
        "γ_min paper / ours",
        "maxReλ",
        "‖H_cl‖∞",
        "OS %",
        "T_s s",
        "viol"
    );
    let n = report.iterations.len().max(PAPER.len());
    for i in 0..n {
        let p = PAPER.get(i);
        let o = report.iterations.get(i);
        let pair = |a: Option<String>, b: Option<String>| {
            format!("{} / {}", a.unwrap_or("—".into()), b.unwrap_or("—".into()))
        };
        println!(
            "{:>4} | {:>26} | {:>26} | {:>14} | {:>14} | {:>14} | {:>12} | {:>5}",
            i,
            pair(
                p.map(|p| format!("{:.2}", p.1)),
                o.map(|o| opt(o.gamma_certified))
            ),
            pair(
                p.map(|p| opt(p.2)),
                o.map(|o| format!("{:.2}", o.targets.gamma_min))
            ),
            pair(
                p.map(|p| format!("{:.2}", p.3)),
                o.map(|o| opt(o.max_re_eig))
            ),
            pair(
                p.map(|p| format!("{:.2}", p.4)),
                o.map(|o| opt(o.hinf_disturbance))
            ),
            pair(
                p.map(|p| format!("{:.1}", p.5)),
                o.map(|o| opt(o.overshoot_worst.map(|v| 100.0 * v)))
            ),
            pair(
                p.map(|p| format!("{:.1}", p.6)),
                o.map(|o| opt(o.settling_worst))
            ),
            pair(
                p.map(|p| p.7.to_string()),
                o.map(|o| o.violations.len().to_string())
            ),
        );
    }
    println!(
        "\nOutcome: {} — {}",
        report.outcome.as_str(),
        report.outcome_reason
    );
    println!("Certified: {}", report.certified);

    // Why the numbers differ (docs/method.md §4 and §6).
    let plant = compleib::plant("NN1")?;
    let k_paper = faer::mat![[-3.612, -25.184, -4.597]];
    let poles = plant.closed_loop(k_paper.as_ref())?.poles()?;
    println!("\nWhere and why the numbers differ:");
    println!(
        "- The paper's printed gain K = [−3.612, −25.184, −4.597] gives the poles {:?} on the real NN1,\n  not the printed {{−0.310 ± 0.594j, −0.310}} (docs/method.md §6), so its table cannot be reproduced exactly.",
        poles
            .iter()
            .map(|z| format!("{:.3}{:+.3}j", z.re, z.im))
            .collect::<Vec<_>>()
    );
    println!("- The paper does not define its overshoot; ours is the transient peak max‖x(t)‖/‖x0‖ − 1 over 50 seeded\n  initial conditions (docs/method.md §4), and numpy's random stream cannot be reproduced.");
    println!("- The paper's 'converged' counts its own relaxed spec; ours are always against the original numbers, and\n  every relaxation is listed in the report.");
    println!("- Our γ column is the Cholesky-certified level γ_c, not the solver's value.");
    Ok(())
}
