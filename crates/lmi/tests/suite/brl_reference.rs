//! H∞ state-feedback synthesis on the 18 bundled COMPleib problems against the
//! reference of `data/brl.json` (CVXPY + Clarabel 0.11.1 and SCS, the stack the S2C paper
//! used; copied from the project's shared/reference/brl.json).
//!
//! - `compare: "tight"`: both reference solvers agree to 1e-5, so γ must match to 1e-5
//!   relative.
//! - `compare: "upper_bound"`: the reference γ is only an upper bound; our certified level
//!   must not exceed it by more than 1e-3 relative.
//!
//! The reference was computed with a fixed margin `Ψ ⪯ −1e-7 I`: solving with
//! ε = 0, 1e-8·(1+γ) and 1e-7·(1+γ) brackets it exactly where a fixed 1e-7 lies (AC15:
//! 18.0156332, 18.0156538, 18.0158393 against the reference 18.0156441). So the
//! comparison runs with [`MarginScaling::Absolute`]; the default `ε (1 + γ)` margin of
//! docs/method.md §2 is checked to be conservative: never below the reference by more than
//! the solver tolerance, and above it by at most 2e-5 relative on tight problems.
//!
//! Every returned design must stabilise the loop and pass the certificate check with
//! γ_c ≤ γ (1 + 1e-6); with a decay rate α, max Re λ(A + BK) ≤ −α (1 − 1e-6).

use faer::Mat;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfOptions, KktSolver, MarginScaling,
    StateFeedbackDesign,
};
use serde_json::Value;

/// The references solved DIS5 on its Tustin image (CVXPY, as the paper), so the
/// comparison does too (native synthesis has its own tests, `native_discrete`).
fn tustin(mut o: HinfOptions) -> HinfOptions {
    o.settings.discrete_method = s2c_lmi::DiscreteMethod::Tustin;
    o
}

fn reference_options(o: HinfOptions) -> HinfOptions {
    let mut o = tustin(o);
    o.settings.margin_scaling = MarginScaling::Absolute;
    o
}

/// The default (γ-scaled) margin gives a γ at least the reference's and close to it.
fn default_margin_is_conservative(
    name: &str,
    mode: &str,
    ours: f64,
    reference: f64,
) -> Option<String> {
    let rel = (ours - reference) / reference;
    let bad = mode == "tight" && !(-1e-6..=2e-5).contains(&rel);
    bad.then(|| {
        format!("{name}: default-margin γ = {ours} vs reference {reference} (rel {rel:.2e})")
    })
}

fn reference() -> Value {
    serde_json::from_str(include_str!("../data/brl.json")).unwrap()
}

fn max_re_eig(a: &Mat<f64>) -> f64 {
    s2c_lti::spectral_abscissa(a.as_ref()).unwrap()
}

/// Checks a returned design and returns its certified level.
fn check_design(name: &str, d: &StateFeedbackDesign, alpha: Option<f64>) -> f64 {
    let p = &d.synthesis_plant;
    let acl = p.a() + p.b() * &d.k;
    let re = max_re_eig(&acl);
    assert!(re < 0.0, "{name}: closed loop unstable, max Re λ = {re}");
    if let Some(alpha) = alpha {
        assert!(
            re <= -alpha * (1.0 - 1e-6),
            "{name}: max Re λ = {re} does not meet −α = {}",
            -alpha
        );
    }
    let cert = check_certificate(d).unwrap();
    assert!(
        cert.lmi_checks_passed,
        "{name}: certificate fails: {:?}",
        cert.reason
    );
    let gc = cert.gamma_certified.unwrap();
    assert!(
        gc <= d.gamma * (1.0 + 1e-6),
        "{name}: γ_c = {gc} vs γ = {}",
        d.gamma
    );
    gc
}

/// Returns a failure message, or `None` when the comparison holds.
fn compare(name: &str, mode: &str, ours: f64, certified: f64, reference: f64) -> Option<String> {
    compare_with(name, mode, ours, certified, reference, 1e-3)
}

fn compare_with(
    name: &str,
    mode: &str,
    ours: f64,
    certified: f64,
    reference: f64,
    upper_tol: f64,
) -> Option<String> {
    let rel = (ours - reference) / reference;
    println!("{name:>14} [{mode:>11}]: γ = {ours:.10e}  ref {reference:.10e}  rel {rel:+.2e}");
    match mode {
        "tight" => (rel.abs() > 1e-5)
            .then(|| format!("{name}: γ = {ours} vs reference {reference} (rel {rel:.2e})")),
        "upper_bound" => (certified > reference * (1.0 + upper_tol)).then(|| {
            format!(
                "{name}: certified γ_c = {certified} exceeds reference {reference} + {upper_tol:e}"
            )
        }),
        other => Some(format!("unknown compare mode {other}")),
    }
}

/// Plain BRL with options `o` on every problem against the reference; the failures.
fn plain_comparison(o: &HinfOptions, label: &str) -> Vec<String> {
    let r = reference();
    let mut failures = Vec::new();
    for prob in r["problems"].as_array().unwrap() {
        let name = prob["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let want = prob["gamma_clarabel"].as_f64().unwrap();
        let mode = prob["compare"].as_str().unwrap();
        let out = hinf_state_feedback(&plant, o).unwrap();
        let d = out
            .design()
            .unwrap_or_else(|| panic!("{name}{label}: no design: {:?}", out.info()));
        let gc = check_design(name, d, None);
        failures.extend(compare(&format!("{name}{label}"), mode, d.gamma, gc, want));
    }
    failures
}

#[test]
fn plain_brl_matches_reference_on_all_problems() {
    let mut failures = plain_comparison(&reference_options(HinfOptions::default()), "");
    for prob in reference()["problems"].as_array().unwrap() {
        let name = prob["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let want = prob["gamma_clarabel"].as_f64().unwrap();
        let mode = prob["compare"].as_str().unwrap();
        let out = hinf_state_feedback(&plant, &tustin(HinfOptions::default())).unwrap();
        let d = out.design().unwrap_or_else(|| panic!("{name}: no design"));
        check_design(name, d, None);
        failures.extend(default_margin_is_conservative(name, mode, d.gamma, want));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The same comparison with each KKT factorisation forced (the default `Auto` picks per
/// problem): QDLDL and faer's supernodal LDLᵀ must both meet the reference.
#[test]
fn plain_brl_matches_reference_with_each_kkt_factorisation() {
    let mut failures = Vec::new();
    for kkt in [KktSolver::Qdldl, KktSolver::Faer] {
        let mut o = reference_options(HinfOptions::default());
        o.settings.solver.kkt_solver = kkt;
        failures.extend(plain_comparison(&o, &format!(" {kkt:?}")));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn brl_with_decay_rate_matches_reference() {
    let r = reference();
    let mut failures = Vec::new();
    for prob in r["problems"].as_array().unwrap() {
        let name = prob["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let mode = prob["compare"].as_str().unwrap();
        for (ts, entry) in prob["brl_alpha"].as_object().unwrap() {
            let ts: f64 = ts.parse().unwrap();
            let opts = reference_options(HinfOptions::from_settling_time(ts).unwrap());
            let alpha = opts.constraints.decay_rate.unwrap();
            assert!((alpha - entry["alpha"].as_f64().unwrap()).abs() < 1e-12);
            let out = hinf_state_feedback(&plant, &opts).unwrap();
            let status = entry["status"].as_str().unwrap();
            let feasible_ref = status.starts_with("optimal");
            assert_eq!(
                out.design().is_some(),
                feasible_ref,
                "{name} T_s = {ts}: feasibility verdict differs from reference ({status}): {:?}",
                out.info()
            );
            if let Some(d) = out.design() {
                let gc = check_design(&format!("{name} T_s={ts}"), d, Some(alpha));
                let want = entry["gamma"].as_f64().unwrap();
                let label = format!("{name} T_s={ts}");
                failures.extend(compare(&label, mode, d.gamma, gc, want));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
