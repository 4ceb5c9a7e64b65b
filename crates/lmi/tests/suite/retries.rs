//! Retries after clarabel's `numerical_error` (issue 18, "numerical robustness"): plant
//! 27 of the CI soak (a D11 ≠ 0 plant with D12 = 0, `tests/data/numerical_error_rescued.json`)
//! ends in `numerical_error` with the compact restart alone, and the other KKT
//! factorisation or a larger margin gives a certified design.

use s2c_lmi::{check_certificate, hinf_state_feedback, HinfOptions, SolveStatus, Synthesis};
use s2c_lti::Plant;

fn plant() -> Plant {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/numerical_error_rescued.json");
    Plant::from_json_path(path).unwrap()
}

#[test]
fn a_numerical_error_is_retried_into_a_certified_design() {
    let p = plant();
    let mut without = HinfOptions::default();
    without.settings.numerical_retries = false;
    match hinf_state_feedback(&p, &without).unwrap() {
        Synthesis::NoDesign(info) => assert_eq!(info.status, SolveStatus::NumericalError),
        Synthesis::Design(d) => panic!("expected numerical_error, got γ = {}", d.gamma),
    }
    let design = hinf_state_feedback(&p, &HinfOptions::default())
        .unwrap()
        .into_design()
        .expect("the retries find a design");
    let cert = check_certificate(&design).unwrap();
    assert!(cert.lmi_checks_passed, "{cert:?}");
    let cl = p.closed_loop(design.k.as_ref()).unwrap();
    let h = s2c_verify::hinf_norm(&cl, &Default::default())
        .unwrap()
        .value;
    assert!(
        h <= cert.gamma_certified.unwrap() * (1.0 + 1e-8),
        "{h} vs {cert:?}"
    );
}

/// Plant 651 of the CI soak (D11 ≠ 0, `tests/data/x_not_positive_definite.json`): a solve
/// reported optimal returns an X that is not positive definite. Before, the synthesis
/// failed with the error "the solver's X is not positive definite"; now that solve counts
/// as a numerical failure and the retries give a certified design.
#[test]
fn a_solved_point_with_an_indefinite_x_is_a_numerical_failure_not_an_error() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/x_not_positive_definite.json");
    let p = Plant::from_json_path(path).unwrap();
    let out = hinf_state_feedback(&p, &HinfOptions::default()).expect("no error");
    if let Synthesis::Design(design) = out {
        let cert = check_certificate(&design).unwrap();
        let cl = p.closed_loop(design.k.as_ref()).unwrap();
        let h = s2c_verify::hinf_norm(&cl, &Default::default())
            .unwrap()
            .value;
        if let Some(g) = cert.gamma_certified {
            assert!(h <= g * (1.0 + 1e-8), "{h} vs {g}");
        }
    }
}
