//! Dynamic output-feedback H∞ synthesis (docs/method.md §5c) on the 18 bundled COMPleib
//! problems, against `data/output_feedback.json`: a copy of the project's
//! shared/reference/output_feedback.json, computed outside this suite with python-control
//! 0.10.2's hinfsyn (SLICOT SB10AD through slycot 0.7.1) and an LMI peer (the same change
//! of variables in CVXPY 1.9.3 + Clarabel 0.11.1), the peer's closed loops recomputed by
//! AB13DD. Its bare `Infinity` tokens (not JSON) were replaced by the string "inf", the
//! project's convention; nothing else was changed.
//!
//! What is checked, per problem:
//! - the design's closed loop (order 2 n_x) is stable, and where it is certified its
//!   Hamiltonian ‖T_zw‖∞ (s2c-verify) lies at or below γ_a (1 + 1e-6);
//! - where the peer's reconstruction reached its own γ (`consistent`), s2c's certified
//!   γ_a ≤ γ_peer (1 + 1e-3);
//! - where it did not, s2c certifies a controller (all 18 problems are certified);
//! - where hinfsyn returned a controller (AC4 only among the bundled problems), γ_a ≤ its
//!   γ (1 + 1e-3): s2c certifies 0.557583 (‖T_zw‖∞ 0.557529) against hinfsyn's 0.557291,
//!   5.2e-4 above.

use faer::{mat, Mat};
use s2c_lmi::{
    check_output_feedback, hinf_output_feedback, LmiError, OutputFeedbackOptions,
    OutputFeedbackSynthesis,
};
use s2c_lti::{Plant, PlantMatrices, StateSpace, TimeDomain};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("../data/output_feedback.json")).unwrap()
}

fn norm(sys: &StateSpace) -> f64 {
    s2c_verify::hinf_norm(sys, &Default::default())
        .unwrap()
        .value
}

/// (certified γ_a or None, recomputed ‖T_zw‖∞, stable).
fn design_and_check(p: &Plant) -> (Option<f64>, f64, bool) {
    let out = hinf_output_feedback(p, &OutputFeedbackOptions::default()).unwrap();
    let d = out
        .design()
        .unwrap_or_else(|| panic!("{}: no design: {:?}", p.name(), out.info()));
    assert_eq!(d.controller.nx(), p.dims().nx, "{}: full order", p.name());
    let cl = p.output_feedback_loop(&d.controller).unwrap();
    let h = norm(&cl);
    let c = check_output_feedback(p, d, Some(h), &Default::default()).unwrap();
    (c.hinf.gamma_a, h, c.stable)
}

#[test]
fn bundled_problems_against_hinfsyn_and_an_lmi_peer() {
    let r = reference();
    let mut uncertified = Vec::new();
    let mut failures = Vec::new();
    for row in r["problems"].as_array().unwrap() {
        let name = row["name"].as_str().unwrap();
        let p = s2c_lti::compleib::plant(name).unwrap();
        let (ga, h, stable) = design_and_check(&p);
        if !stable {
            failures.push(format!("{name}: closed loop unstable"));
            continue;
        }
        let Some(ga) = ga else {
            uncertified.push(name.to_string());
            continue;
        };
        if h > ga * (1.0 + 1e-6) {
            failures.push(format!("{name}: ‖T_zw‖∞ {h} above γ_a {ga}"));
        }
        let peer = &row["lmi_peer"];
        if peer["consistent"].as_bool() == Some(true) {
            let g = peer["gamma"].as_f64().unwrap();
            if ga > g * (1.0 + 1e-3) {
                failures.push(format!("{name}: γ_a {ga} above the peer's {g} (1 + 1e-3)"));
            }
        }
        if row["hinfsyn"]["status"].as_str() == Some("ok") {
            let g = row["hinfsyn"]["gamma"].as_f64().unwrap();
            if ga > g * (1.0 + 1e-3) {
                failures.push(format!("{name}: γ_a {ga} above hinfsyn's {g} (1 + 1e-3)"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    // NN3 (D12 = 0: the infimum lies at unbounded controller gains) is certified only by
    // the compact central point, at 15.5 against γ* 8.2; the peer could not certify it.
    assert!(uncertified.is_empty(), "{uncertified:?}");
}

/// A plant with a measured state y = x and D21 = 0: a controller with a decoupled
/// state (A_k = −1, B_k = 0, C_k = 0) and D_k = K is the static gain u = K x, so the
/// output-feedback loop has the state-feedback loop's ‖T_zw‖∞ (a second construction).
#[test]
fn a_static_controller_closes_the_state_feedback_loop() {
    let nn1 = s2c_lti::compleib::plant("NN1").unwrap();
    let d = nn1.dims();
    let m = PlantMatrices {
        c: Mat::identity(d.nx, d.nx),
        d21: Mat::zeros(d.nx, d.nw),
        d22: Mat::zeros(d.nx, d.nu),
        ..nn1.matrices()
    };
    let p = Plant::new("NN1 with y = x", m, TimeDomain::Continuous).unwrap();
    let k = mat![[-3.612, -25.184, -4.597]];
    let ctrl = StateSpace::new(
        mat![[-1.0]],
        Mat::zeros(1, d.nx),
        Mat::zeros(d.nu, 1),
        k.clone(),
        TimeDomain::Continuous,
    )
    .unwrap();
    let of = norm(&p.output_feedback_loop(&ctrl).unwrap());
    let sf = norm(&nn1.closed_loop(k.as_ref()).unwrap());
    approx::assert_relative_eq!(of, sf, max_relative = 1e-9);
}

/// D22 ≠ 0 goes through the loop transformation: the controller for the true plant
/// closes the same loop as the one designed for D22 = 0, so its norm and certificate
/// hold on the true plant.
#[test]
fn d22_is_handled_by_the_loop_transformation() {
    let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
    let m = PlantMatrices {
        d22: mat![[0.3]],
        ..nn2.matrices()
    };
    let p = Plant::new("NN2 with D22 = 0.3", m, TimeDomain::Continuous).unwrap();
    let out = hinf_output_feedback(&p, &OutputFeedbackOptions::default()).unwrap();
    let d = out.design().unwrap();
    assert!(d.d22_transformed);
    let (ga0, h0, _) = design_and_check(&nn2);
    let cl = p.output_feedback_loop(&d.controller).unwrap();
    let h = norm(&cl);
    let c = check_output_feedback(&p, d, Some(h), &Default::default()).unwrap();
    assert!(c.stable);
    let ga = c.hinf.gamma_a.unwrap();
    assert!(h <= ga * (1.0 + 1e-6), "{h} vs {ga}");
    // The same design problem: the same optimum, to the solver's tolerance.
    approx::assert_relative_eq!(h, h0, max_relative = 1e-3);
    approx::assert_relative_eq!(ga, ga0.unwrap(), max_relative = 1e-3);
}

#[test]
fn a_strictly_proper_controller_has_no_feedthrough_and_is_certified() {
    let p = s2c_lti::compleib::plant("AC17").unwrap();
    let o = OutputFeedbackOptions {
        strictly_proper: true,
        ..Default::default()
    };
    let d = hinf_output_feedback(&p, &o).unwrap().into_design().unwrap();
    assert!(d.controller.d().norm_max() == 0.0);
    let cl = p.output_feedback_loop(&d.controller).unwrap();
    let h = norm(&cl);
    let c = check_output_feedback(&p, &d, Some(h), &Default::default()).unwrap();
    assert!(c.stable && h <= c.hinf.gamma_a.unwrap() * (1.0 + 1e-6));
}

#[test]
fn a_decay_region_moves_the_closed_loop_poles() {
    let p = s2c_lti::compleib::plant("NN2").unwrap();
    let o = OutputFeedbackOptions {
        decay_rate: Some(0.5),
        ..Default::default()
    };
    let d = hinf_output_feedback(&p, &o).unwrap().into_design().unwrap();
    let c = check_output_feedback(&p, &d, None, &Default::default()).unwrap();
    assert_eq!(c.decay_region_met, Some(true), "decay {}", c.decay_rate);
    assert!(c.decay_rate >= 0.5 * (1.0 - 1e-9));
}

#[test]
fn no_measured_output_is_an_error_naming_c() {
    let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
    let d = nn2.dims();
    let m = PlantMatrices {
        c: Mat::zeros(0, d.nx),
        d21: Mat::zeros(0, d.nw),
        d22: Mat::zeros(0, d.nu),
        ..nn2.matrices()
    };
    let p = Plant::new("no y", m, TimeDomain::Continuous).unwrap();
    match hinf_output_feedback(&p, &Default::default()) {
        Err(LmiError::InvalidArgument { argument, reason }) => {
            assert_eq!(argument, "C");
            assert!(reason.contains("ny = 0"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

/// An unstable mode that y cannot see (C = 0 on it) or u cannot move (B = 0 on it):
/// no controller exists, and the LMI says so (infeasible), never a design.
#[test]
fn undetectable_and_unstabilisable_plants_get_no_design() {
    let base = |b: Mat<f64>, c: Mat<f64>| {
        Plant::new(
            "unstable mode",
            PlantMatrices {
                a: mat![[1.0, 0.0], [0.0, -1.0]],
                b1: mat![[1.0], [1.0]],
                b,
                c1: mat![[1.0, 1.0]],
                c,
                d11: mat![[0.0]],
                d12: mat![[1.0]],
                d21: mat![[1.0]],
                d22: mat![[0.0]],
            },
            TimeDomain::Continuous,
        )
        .unwrap()
    };
    for (what, p, part) in [
        (
            "undetectable",
            base(mat![[1.0], [1.0]], mat![[0.0, 1.0]]),
            "C:",
        ),
        (
            "unstabilisable",
            base(mat![[0.0], [1.0]], mat![[1.0, 1.0]]),
            "B:",
        ),
    ] {
        // The reason, naming the matrix and the mode λ = 1.
        let why = s2c_lmi::output_feedback::structural_obstruction(&p)
            .unwrap()
            .unwrap_or_else(|| panic!("{what}: no obstruction found"));
        assert!(
            why.starts_with(part) && why.contains("1.000000e0"),
            "{what}: {why}"
        );
        match hinf_output_feedback(&p, &Default::default()).unwrap() {
            OutputFeedbackSynthesis::NoDesign(info) => {
                assert!(!info.status.has_solution(), "{what}: {info:?}")
            }
            OutputFeedbackSynthesis::Design(d) => {
                // A returned point must still not be passed off as a stabilising one.
                let c = check_output_feedback(&p, &d, None, &Default::default()).unwrap();
                assert!(!c.stable, "{what}: a stabilising controller cannot exist");
            }
        }
    }
}

#[test]
fn the_bundled_plants_have_no_structural_obstruction() {
    for name in s2c_lti::compleib::names() {
        let p = s2c_lti::compleib::plant(name).unwrap();
        let why = s2c_lmi::output_feedback::structural_obstruction(&p).unwrap();
        assert!(why.is_none(), "{name}: {why:?}");
    }
}

#[test]
fn a_controller_of_the_wrong_shape_is_refused_naming_the_matrix() {
    let nn2 = s2c_lti::compleib::plant("NN2").unwrap(); // ny = 1, nu = 1
    let k = StateSpace::new(
        mat![[-1.0]],
        mat![[1.0, 1.0]], // two inputs: wrong
        mat![[1.0]],
        mat![[0.0, 0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let e = nn2.output_feedback_loop(&k).unwrap_err().to_string();
    assert!(e.contains("B_k"), "{e}");
    let kd = StateSpace::new(
        mat![[0.5]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[0.0]],
        TimeDomain::discrete(1.0).unwrap(),
    )
    .unwrap();
    let e = nn2.output_feedback_loop(&kd).unwrap_err().to_string();
    assert!(e.contains("time domain"), "{e}");
}

#[test]
fn bad_options_are_refused_naming_the_option() {
    let p = s2c_lti::compleib::plant("NN2").unwrap();
    for (o, name) in [
        (
            OutputFeedbackOptions {
                gamma_max: Some(f64::NAN),
                ..Default::default()
            },
            "gamma_max",
        ),
        (
            OutputFeedbackOptions {
                decay_rate: Some(-1.0),
                ..Default::default()
            },
            "decay_rate",
        ),
        (
            OutputFeedbackOptions {
                level_slack: 0.0,
                ..Default::default()
            },
            "level_slack",
        ),
        (
            OutputFeedbackOptions {
                least_gamma_tol: 0.0,
                ..Default::default()
            },
            "least_gamma_tol",
        ),
    ] {
        match hinf_output_feedback(&p, &o) {
            Err(LmiError::InvalidOption { option, .. }) => assert_eq!(option, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// An infeasible γ bound is a NoDesign, not an error and not a design above the bound.
#[test]
fn a_gamma_bound_below_the_optimum_gives_no_design() {
    let p = s2c_lti::compleib::plant("NN2").unwrap();
    let o = OutputFeedbackOptions {
        gamma_max: Some(1.0), // optimum ≈ 1.7645
        ..Default::default()
    };
    assert!(matches!(
        hinf_output_feedback(&p, &o).unwrap(),
        OutputFeedbackSynthesis::NoDesign(_)
    ));
}
