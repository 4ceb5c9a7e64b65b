//! Stability with a tolerance, overflowing eigenvalues and the PBH stabilisability test
//! (issue 18, "wrong or unclear results").

use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_lti::{
    eigenvalues, stability_tolerance, uncontrollable_unstable_mode, LtiError, Plant, PlantMatrices,
    StateSpace, TimeDomain,
};

#[test]
fn an_eigenvalue_within_rounding_of_the_axis_is_not_stable() {
    // A mode at the origin that the input cannot reach, left at −3e-35 by a gain: before,
    // `is_stable` said true.
    let sys = StateSpace::new(
        mat![[-3e-35, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    assert!(!sys.is_stable().unwrap());
    let tol = stability_tolerance(sys.a());
    assert!(tol > 3e-35 && tol < 1e-12, "{tol}");
    // Well inside the tolerance's scale, a slow but clear pole is stable.
    let slow = StateSpace::new(
        mat![[-1e-9, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    assert!(slow.is_stable().unwrap());
    // Discrete: |λ| = 1 − 1e-17 is on the circle to working precision.
    let d = StateSpace::new(
        mat![[1.0 - 1e-17, 0.0], [0.0, 0.5]],
        mat![[0.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::discrete(1.0).unwrap(),
    )
    .unwrap();
    assert!(!d.is_stable().unwrap());
}

#[test]
fn eigenvalues_of_a_huge_matrix_are_an_overflow_error_not_zeros() {
    // 1e308·ones(3) has eigenvalues 3e308 (not representable), 0, 0: before, 0, 0, 0.
    let a = Mat::from_fn(3, 3, |_, _| 1e308);
    assert!(matches!(
        eigenvalues(a.as_ref()),
        Err(LtiError::Overflow { .. })
    ));
    // 1e300·ones(3): 3e300, 0, 0, computed by scaling.
    let a = Mat::from_fn(3, 3, |_, _| 1e300);
    let ev = eigenvalues(a.as_ref()).unwrap();
    assert_relative_eq!(ev[0].re, 3e300, max_relative = 1e-12);
    assert!(ev[1].norm() < 1e288 && ev[2].norm() < 1e288, "{ev:?}");
    // And tiny: 1e-300·diag(1, 2).
    let a = mat![[2e-300, 0.0], [0.0, 1e-300]];
    let ev = eigenvalues(a.as_ref()).unwrap();
    assert_relative_eq!(ev[0].re, 2e-300, max_relative = 1e-12);
    assert_relative_eq!(ev[1].re, 1e-300, max_relative = 1e-12);
}

fn plant(a: Mat<f64>, b: Mat<f64>, time: TimeDomain) -> Plant {
    let nx = a.nrows();
    let nu = b.ncols();
    Plant::new(
        "pbh",
        PlantMatrices {
            a,
            b1: Mat::identity(nx, 1),
            b,
            c1: Mat::identity(1, nx),
            c: Mat::identity(1, nx),
            d11: Mat::zeros(1, 1),
            d12: Mat::zeros(1, nu),
            d21: Mat::zeros(1, 1),
            d22: Mat::zeros(1, nu),
        },
        time,
    )
    .unwrap()
}

#[test]
fn pbh_names_the_uncontrollable_unstable_eigenvalue() {
    // x1' = 2 x1 is unreachable from u; x2' = −x2 + u.
    let p = plant(
        mat![[2.0, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        TimeDomain::Continuous,
    );
    let m = uncontrollable_unstable_mode(&p)
        .unwrap()
        .expect("unstabilisable");
    assert_relative_eq!(m.eigenvalue.re, 2.0, epsilon = 1e-12);
    assert_eq!(m.rank, 1);
    assert!(m.to_string().contains("2"), "{m}");
    // An uncontrollable mode on the axis (a pure integrator) is unstabilisable too.
    let p = plant(
        mat![[0.0, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        TimeDomain::Continuous,
    );
    assert!(uncontrollable_unstable_mode(&p).unwrap().is_some());
    // A stable uncontrollable mode is fine, and so is a controllable unstable one.
    let p = plant(
        mat![[-2.0, 0.0], [0.0, 1.0]],
        mat![[0.0], [1.0]],
        TimeDomain::Continuous,
    );
    assert!(uncontrollable_unstable_mode(&p).unwrap().is_none());
    // Coupled: x1' = x1 + x2, x2' = u reaches x1 through x2.
    let p = plant(
        mat![[1.0, 1.0], [0.0, 0.0]],
        mat![[0.0], [1.0]],
        TimeDomain::Continuous,
    );
    assert!(uncontrollable_unstable_mode(&p).unwrap().is_none());
    // Discrete: |λ| = 1.5 unreachable.
    let p = plant(
        mat![[1.5, 0.0], [0.0, 0.2]],
        mat![[0.0], [1.0]],
        TimeDomain::discrete(0.1).unwrap(),
    );
    let m = uncontrollable_unstable_mode(&p)
        .unwrap()
        .expect("unstabilisable");
    assert_relative_eq!(m.eigenvalue.re, 1.5, epsilon = 1e-12);
    // Every bundled plant is stabilisable.
    for name in s2c_lti::compleib::names() {
        let p = s2c_lti::compleib::plant(name).unwrap();
        assert!(
            uncontrollable_unstable_mode(&p).unwrap().is_none(),
            "{name}"
        );
    }
}
