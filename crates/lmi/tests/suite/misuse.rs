//! Misuse of the public API is a typed error naming what is wrong, never a panic: a gain
//! from matrices of the wrong shape, a hand-built design whose X, Y or K do not fit the
//! plant (every field of `StateFeedbackDesign` is public), and a variable handle of
//! another problem.

use faer::{mat, Mat};
use s2c_lmi::synthesis::gain_from;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfOptions, LmiError, LmiProblem, SolverSettings,
};

#[test]
fn gain_from_checks_shapes_and_definiteness() {
    let x = Mat::<f64>::identity(2, 3);
    let y = Mat::<f64>::zeros(1, 3);
    assert!(matches!(
        gain_from(x.as_ref(), y.as_ref()),
        Err(LmiError::Shape { .. })
    ));
    let x = Mat::<f64>::identity(3, 3);
    let y = Mat::<f64>::zeros(1, 2);
    let e = gain_from(x.as_ref(), y.as_ref()).unwrap_err();
    assert!(
        e.to_string().contains("Y must have X's column count"),
        "{e}"
    );
    let x = mat![[1.0, 0.0], [0.0, -1.0]];
    let y = Mat::<f64>::zeros(1, 2);
    assert!(matches!(
        gain_from(x.as_ref(), y.as_ref()),
        Err(LmiError::InvalidOption { option: "X", .. })
    ));
}

#[test]
fn a_design_that_does_not_fit_its_plant_is_refused() {
    let plant = s2c_lti::compleib::plant("NN4").unwrap();
    let good = hinf_state_feedback(&plant, &HinfOptions::default())
        .unwrap()
        .into_design()
        .unwrap();
    assert!(check_certificate(&good).unwrap().lmi_checks_passed);

    let mut bad = good.clone();
    bad.x = Mat::identity(3, 3);
    let e = check_certificate(&bad).unwrap_err();
    assert!(
        matches!(e, LmiError::Shape { .. }) && e.to_string().contains("X"),
        "{e}"
    );

    let mut bad = good.clone();
    bad.y[(0, 1)] = f64::NAN;
    let e = check_certificate(&bad).unwrap_err();
    assert!(
        matches!(e, LmiError::NonFinite { .. }) && e.to_string().contains("Y"),
        "{e}"
    );

    let mut bad = good;
    bad.k = Mat::zeros(1, 4);
    let e = check_certificate(&bad).unwrap_err();
    assert!(e.to_string().contains("K of the design"), "{e}");
}

#[test]
fn a_handle_of_another_problem_is_an_unknown_variable() {
    // A one-variable problem, and a handle from a problem with three variables.
    let mut small = LmiProblem::new();
    let t = small.scalar();
    small.scalar_ge(&t.expr(), 1.0).unwrap();
    small.minimize(&t.expr()).unwrap();
    let sol = small.solve(&SolverSettings::default()).unwrap();
    approx::assert_relative_eq!(sol.scalar(t).unwrap(), 1.0, max_relative = 1e-6);

    let mut big = LmiProblem::new();
    let _ = big.scalar();
    let wide = big.full(1, 2);
    let sym = big.symmetric(2);
    assert!(matches!(
        sol.full(wide),
        Err(LmiError::UnknownVariable { .. })
    ));
    assert!(matches!(
        sol.symmetric(sym),
        Err(LmiError::UnknownVariable { .. })
    ));
}
