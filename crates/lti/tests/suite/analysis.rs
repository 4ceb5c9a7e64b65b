//! Eigenvalues, stability and transfer-function evaluation against analytic cases.

use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_lti::{
    eigenvalues, spectral_abscissa, spectral_radius, Complex64, LtiError, StateSpace, TimeDomain,
};

#[test]
fn companion_matrix_roots() {
    // Companion matrix of (s-1)(s-2)(s+3) = s³ - 7s + 6: eigenvalues 2, 1, -3 exactly.
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-6.0, 7.0, 0.0]];
    let ev = eigenvalues(a.as_ref()).unwrap();
    let expected = [2.0, 1.0, -3.0]; // sorted by decreasing real part
    for (l, e) in ev.iter().zip(expected) {
        assert_relative_eq!(l.re, e, epsilon = 1e-12);
        assert!(l.im.abs() < 1e-12);
    }
    assert_relative_eq!(spectral_abscissa(a.as_ref()).unwrap(), 2.0, epsilon = 1e-12);
    assert_relative_eq!(spectral_radius(a.as_ref()).unwrap(), 3.0, epsilon = 1e-12);
}

#[test]
fn complex_pair_order_and_stability() {
    // [[a, w], [-w, a]] has eigenvalues a ± jw.
    let sys = |a: f64, w: f64, time| {
        StateSpace::new(
            mat![[a, w], [-w, a]],
            mat![[1.0], [0.0]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
            time,
        )
        .unwrap()
    };
    let s = sys(-0.5, 2.0, TimeDomain::Continuous);
    let p = s.poles().unwrap();
    assert_relative_eq!(p[0].im, 2.0, epsilon = 1e-14);
    assert_relative_eq!(p[1].im, -2.0, epsilon = 1e-14);
    assert!(s.is_stable().unwrap());
    assert_relative_eq!(
        s.spectral_radius().unwrap(),
        4.25f64.sqrt(),
        epsilon = 1e-14
    );
    // Marginal (a = 0) is not stable.
    assert!(!sys(0.0, 1.0, TimeDomain::Continuous).is_stable().unwrap());
    // Discrete: |λ| = sqrt(0.25 + 0.36) < 1 stable; the same matrix with w = 1 is not.
    let d = TimeDomain::discrete(0.1).unwrap();
    assert!(sys(0.5, 0.6, d).is_stable().unwrap());
    assert!(!sys(0.5, 1.0, d).is_stable().unwrap());
    // Continuous-stable but |λ| > 1: unstable when read as discrete.
    assert!(!sys(-0.5, 2.0, d).is_stable().unwrap());
}

#[test]
fn evaluate_diagonal_mimo() {
    // For diagonal A, G(s)_ij = Σ_k c_ik b_kj / (s - a_k) + d_ij (partial fractions).
    let a = [-1.0, -2.5, 0.3];
    let b = mat![[1.0, -2.0], [0.5, 0.0], [3.0, 1.0]];
    let c = mat![[2.0, 1.0, -1.0], [0.0, 4.0, 0.5]];
    let d = mat![[0.1, 0.0], [-0.3, 1.0]];
    let am = Mat::from_fn(3, 3, |i, j| if i == j { a[i] } else { 0.0 });
    let sys = StateSpace::new(am, b.clone(), c.clone(), d.clone(), TimeDomain::Continuous).unwrap();
    for s in [
        Complex64::new(0.0, 1.0),
        Complex64::new(0.0, 0.01),
        Complex64::new(1.5, -4.0),
        Complex64::new(-7.0, 0.0),
    ] {
        let g = sys.evaluate(s).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                let mut e = Complex64::new(d[(i, j)], 0.0);
                for (k, ak) in a.iter().enumerate() {
                    e += c[(i, k)] * b[(k, j)] / (s - ak);
                }
                assert!(
                    (g[(i, j)] - e).norm() <= 1e-14 * e.norm().max(1.0),
                    "s = {s}"
                );
            }
        }
    }
}

#[test]
fn evaluate_at_a_pole_is_an_error() {
    let sys = StateSpace::new(
        mat![[0.0, 1.0], [-4.0, 0.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::discrete(1.0).unwrap(),
    )
    .unwrap();
    // Poles ±2j; in discrete time the same formula at z and the matrix is named zI - A.
    let err = sys.evaluate(Complex64::new(0.0, 2.0)).unwrap_err();
    assert!(
        matches!(
            err,
            LtiError::Singular {
                matrix: "zI - A",
                ..
            }
        ),
        "{err}"
    );
    assert!(sys.evaluate(Complex64::new(f64::NAN, 0.0)).is_err());
}

#[test]
fn eigenvalues_bad_input() {
    assert!(matches!(
        eigenvalues(Mat::<f64>::zeros(2, 3).as_ref()),
        Err(LtiError::Dimension { .. })
    ));
    assert!(matches!(
        eigenvalues(mat![[f64::INFINITY]].as_ref()),
        Err(LtiError::NonFinite { .. })
    ));
}
