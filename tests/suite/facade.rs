//! The facade re-exports the crates a user needs, with matching types: a plant built
//! through `s2c::lti` with `s2c::faer` goes through `s2c::lmi` and `s2c::verify_design`
//! and on to code, without naming any member crate.

use s2c::faer::Mat;
use s2c::lmi::{hinf_state_feedback, HinfOptions};
use s2c::lti::{Plant, PlantMatrices, TimeDomain};

/// ẋ = −x + w + u, z = [x; u]. For u = k x (k < 1) the closed loop is
/// T_zw(s) = [1; k] / (s + 1 − k), whose peak is at ω = 0: ‖T_zw‖∞ = √(1 + k²) / (1 − k).
/// Its derivative vanishes at k = −1, so the H∞ optimum over static state feedback is
/// γ* = 1/√2 at K = −1 (an analytic reference).
fn scalar_plant() -> Plant {
    let m = |r: usize, c: usize, v: &[f64]| Mat::from_fn(r, c, |i, j| v[i * c + j]);
    Plant::new(
        "scalar",
        PlantMatrices {
            a: m(1, 1, &[-1.0]),
            b1: m(1, 1, &[1.0]),
            b: m(1, 1, &[1.0]),
            c1: m(2, 1, &[1.0, 0.0]),
            c: m(1, 1, &[1.0]),
            d11: m(2, 1, &[0.0, 0.0]),
            d12: m(2, 1, &[0.0, 1.0]),
            d21: m(1, 1, &[0.0]),
            d22: m(1, 1, &[0.0]),
        },
        TimeDomain::Continuous,
    )
    .unwrap()
}

#[test]
fn a_design_through_the_facade_alone() {
    let plant = scalar_plant();
    let d = hinf_state_feedback(&plant, &HinfOptions::default())
        .unwrap()
        .into_design()
        .expect("the scalar plant is stabilisable");
    let v = s2c::verify_design(&plant, &d, &Default::default()).unwrap();
    assert!(v.certified, "{:?}", v.certificate.reason);
    // The closed-form norm of the delivered gain, against the verifier's.
    let k = d.k[(0, 0)];
    let closed_form = (1.0 + k * k).sqrt() / (1.0 - k);
    approx::assert_relative_eq!(v.hinf_tzw, closed_form, max_relative = 1e-8);
    // The LMI's level against the analytic optimum (its margin ε = 1e-7 moves it by
    // about that much); K near −1 where the optimum is flat (second order in K).
    let gamma_star = std::f64::consts::FRAC_1_SQRT_2;
    let gc = v.gamma_certified.unwrap();
    assert!(gc >= gamma_star * (1.0 - 1e-9), "γ_c = {gc}");
    approx::assert_relative_eq!(gc, gamma_star, max_relative = 1e-5);
    approx::assert_relative_eq!(k, -1.0, max_relative = 1e-2);
    let a = s2c::artifact_from_design(&plant, &d, &v, "2026-12-17").unwrap();
    let files = s2c::codegen::emit(&a, s2c::codegen::Language::C).unwrap();
    assert_eq!(files.len(), 2);
}
