//! H∞ state-feedback synthesis on the 18 bundled COMPleib problems against the
//! reference of `data/brl.json` (CVXPY + Clarabel 0.11.1 and SCS, the stack the S2C paper
//! used; copied from the project's shared/reference/brl.json).
//!
//! - `compare: "tight"`: both reference solvers agree to 1e-5, so γ must match to 1e-5
//!   relative.
//! - `compare: "upper_bound"`: the reference γ is only an upper bound; our certified level
//!   must not exceed it by more than 1e-3 relative.
//!
//! Every returned design must stabilise the loop and pass the certificate check with
//! γ_c ≤ γ (1 + 1e-6); with a decay rate α, max Re λ(A + BK) ≤ −α (1 − 1e-6).

use faer::Mat;
use s2c_lmi::{check_certificate, hinf_state_feedback, HinfOptions, StateFeedbackDesign};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/brl.json")).unwrap()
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
    assert!(cert.lmi_checks_passed, "{name}: certificate fails: {:?}", cert.reason);
    let gc = cert.gamma_certified.unwrap();
    assert!(
        gc <= d.gamma * (1.0 + 1e-6),
        "{name}: γ_c = {gc} vs γ = {}",
        d.gamma
    );
    gc
}

fn compare(name: &str, mode: &str, ours: f64, certified: f64, reference: f64) {
    match mode {
        "tight" => {
            let rel = (ours - reference).abs() / reference;
            assert!(
                rel <= 1e-5,
                "{name}: γ = {ours} vs reference {reference} (rel {rel:.2e})"
            );
        }
        "upper_bound" => assert!(
            certified <= reference * (1.0 + 1e-3),
            "{name}: certified γ_c = {certified} exceeds reference {reference} + 1e-3"
        ),
        other => panic!("unknown compare mode {other}"),
    }
}

#[test]
fn plain_brl_matches_reference_on_all_problems() {
    let r = reference();
    let mut rows = Vec::new();
    for prob in r["problems"].as_array().unwrap() {
        let name = prob["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let out = hinf_state_feedback(&plant, &HinfOptions::default()).unwrap();
        let d = out
            .design()
            .unwrap_or_else(|| panic!("{name}: no design: {:?}", out.info()));
        let gc = check_design(name, d, None);
        let want = prob["gamma_clarabel"].as_f64().unwrap();
        compare(name, prob["compare"].as_str().unwrap(), d.gamma, gc, want);
        rows.push(format!("{name}: γ = {:.9e} (ref {want:.9e})", d.gamma));
    }
    println!("{}", rows.join("\n"));
}

#[test]
fn brl_with_decay_rate_matches_reference() {
    let r = reference();
    for prob in r["problems"].as_array().unwrap() {
        let name = prob["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let mode = prob["compare"].as_str().unwrap();
        for (ts, entry) in prob["brl_alpha"].as_object().unwrap() {
            let ts: f64 = ts.parse().unwrap();
            let opts = HinfOptions::from_settling_time(ts).unwrap();
            let alpha = opts.decay_rate.unwrap();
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
                compare(&format!("{name} T_s={ts}"), mode, d.gamma, gc, want);
            }
        }
    }
}
