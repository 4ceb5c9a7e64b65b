//! CARE on cases with a closed form, a second algorithm and bad input.

use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_baselines::{
    bass_gain, care, care_newton_kleinman, care_residual, care_with, BaselineError, CareMethod,
    CareOptions, NewtonKleinmanOptions,
};

fn m1(v: f64) -> Mat<f64> {
    mat![[v]]
}

#[test]
fn scalar_closed_form() {
    // a x + x a − x² b²/r + q = 0, stabilising root x = (a + √(a² + b²q/r))·r/b²
    // (Anderson–Moore, scalar LQR), k = −b x / r.
    for &(a, b, q, r) in &[
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.25),
        (3.0, -2.0, 0.0, 1.0), // q = 0, unstable a: x = 2a r/b², pole mirrored to −a
        (-1.0, 1.0, 0.0, 1.0), // q = 0, stable a: x = 0
        (1e-3, 10.0, 1e4, 7.0),
    ] {
        let sol = care(
            m1(a).as_ref(),
            m1(b).as_ref(),
            m1(q).as_ref(),
            m1(r).as_ref(),
            None,
        )
        .unwrap();
        let x = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
        // Scalar arithmetic: 1e-12 relative (1e-14 absolute for x = 0).
        assert_relative_eq!(sol.x[(0, 0)], x, max_relative = 1e-12, epsilon = 1e-14);
        assert_relative_eq!(
            sol.k[(0, 0)],
            -b * x / r,
            max_relative = 1e-12,
            epsilon = 1e-14
        );
        let pole = a + b * sol.k[(0, 0)];
        assert_relative_eq!(sol.closed_loop_abscissa, pole, max_relative = 1e-12);
        assert_relative_eq!(pole, -(a * a + b * b * q / r).sqrt(), max_relative = 1e-12);
        assert!(sol.residual <= 1e-14);
        assert_eq!(sol.method, CareMethod::SignFunction);
    }
}

#[test]
fn scalar_with_cross_term() {
    // With S: ã = a − b s/r, q̃ = q − s²/r, x = (ã + √(ã² + b²q̃/r))·r/b², k = −(b x + s)/r.
    let (a, b, q, r, s) = (0.5, 2.0, 3.0, 1.5, 1.0);
    let sol = care(
        m1(a).as_ref(),
        m1(b).as_ref(),
        m1(q).as_ref(),
        m1(r).as_ref(),
        Some(m1(s).as_ref()),
    )
    .unwrap();
    let at = a - b * s / r;
    let qt = q - s * s / r;
    let x = (at + (at * at + b * b * qt / r).sqrt()) * r / (b * b);
    assert_relative_eq!(sol.x[(0, 0)], x, max_relative = 1e-12);
    assert_relative_eq!(sol.k[(0, 0)], -(b * x + s) / r, max_relative = 1e-12);
}

#[test]
fn double_integrator_closed_form() {
    // ẍ = u, Q = I, R = 1: X = [[√3, 1], [1, √3]], K = −[1, √3] (substitute to check),
    // closed-loop poles (−√3 ± j)/2.
    let s3 = 3f64.sqrt();
    let sol = care(
        mat![[0.0, 1.0], [0.0, 0.0]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        m1(1.0).as_ref(),
        None,
    )
    .unwrap();
    let x = mat![[s3, 1.0], [1.0, s3]];
    // 2 × 2 problem: 1e-12 relative per entry.
    for i in 0..2 {
        for j in 0..2 {
            assert_relative_eq!(sol.x[(i, j)], x[(i, j)], max_relative = 1e-12);
        }
    }
    assert_relative_eq!(sol.k[(0, 0)], -1.0, max_relative = 1e-12);
    assert_relative_eq!(sol.k[(0, 1)], -s3, max_relative = 1e-12);
    assert_relative_eq!(sol.closed_loop_abscissa, -s3 / 2.0, max_relative = 1e-12);
}

#[test]
fn diagonal_systems_decouple_into_scalars() {
    // A, B, Q, R diagonal: X is diagonal with the scalar roots; n up to 12, residual bound
    // grows with n (10 n ε).
    for n in [3usize, 7, 12] {
        let a = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i as f64) - 3.0 } else { 0.0 });
        let b = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 + 0.1 * i as f64 } else { 0.0 });
        let q = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 0.5 + i as f64 } else { 0.0 });
        let r = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 2.0 } else { 0.0 });
        let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None).unwrap();
        for i in 0..n {
            let (ai, bi, qi, ri) = (a[(i, i)], b[(i, i)], q[(i, i)], r[(i, i)]);
            let x = (ai + (ai * ai + bi * bi * qi / ri).sqrt()) * ri / (bi * bi);
            assert_relative_eq!(sol.x[(i, i)], x, max_relative = 1e-11);
            for j in 0..n {
                if i != j {
                    assert!(sol.x[(i, j)].abs() <= 1e-12 * x.abs().max(1.0));
                }
            }
        }
        assert!(
            sol.residual <= 10.0 * n as f64 * f64::EPSILON,
            "n = {n}: {}",
            sol.residual
        );
    }
}

#[test]
fn newton_kleinman_agrees_with_sign_function() {
    // A third-order unstable plant with two inputs; Bass's gain starts Newton–Kleinman.
    let a = mat![[0.2, 1.0, 0.0], [0.0, -0.5, 2.0], [1.0, 0.0, 0.3]];
    let b = mat![[0.0, 1.0], [1.0, 0.0], [0.5, 0.5]];
    let q = mat![[2.0, 0.5, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 0.1]];
    let r = mat![[1.0, 0.2], [0.2, 0.5]];
    let s = mat![[0.1, 0.0], [0.0, 0.1], [0.0, 0.0]];
    let sign = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        Some(s.as_ref()),
    )
    .unwrap();
    let k0 = bass_gain(a.as_ref(), b.as_ref()).unwrap();
    let nk = care_newton_kleinman(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        Some(s.as_ref()),
        k0.as_ref(),
        &NewtonKleinmanOptions::default(),
    )
    .unwrap();
    assert_eq!(nk.method, CareMethod::NewtonKleinman);
    // Two independent algorithms on a well-conditioned 3 × 3 problem: 1e-10 relative.
    let dx = (&sign.x - &nk.x).norm_l2() / sign.x.norm_l2();
    assert!(dx <= 1e-10, "‖X_sign − X_NK‖/‖X‖ = {dx:.3e}");
    let dk = (&sign.k - &nk.k).norm_l2() / sign.k.norm_l2();
    assert!(dk <= 1e-10, "{dk:.3e}");
    // And the exposed residual agrees with the solver's own.
    let res = care_residual(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        Some(s.as_ref()),
        sign.x.as_ref(),
    )
    .unwrap();
    assert_relative_eq!(res, sign.residual, max_relative = 1e-12, epsilon = 1e-300);
}

#[test]
fn refinement_off_still_solves() {
    let a = mat![[0.0, 1.0], [2.0, -1.0]];
    let b = mat![[0.0], [1.0]];
    let opts = CareOptions {
        refinement_steps: 0,
        ..CareOptions::default()
    };
    let sol = care_with(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        m1(1.0).as_ref(),
        None,
        &opts,
    )
    .unwrap();
    assert_eq!(sol.refinement_steps, 0);
    assert!(sol.residual <= 1e-12);
}

fn err(a: Mat<f64>, b: Mat<f64>, q: Mat<f64>, r: Mat<f64>) -> BaselineError {
    care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None).unwrap_err()
}

#[test]
fn bad_input_gets_typed_errors() {
    let i2 = || Mat::<f64>::identity(2, 2);
    let b = || mat![[0.0], [1.0]];
    let a = || mat![[0.0, 1.0], [0.0, 0.0]];
    match err(mat![[0.0, f64::NAN], [0.0, 0.0]], b(), i2(), m1(1.0)) {
        BaselineError::NonFinite {
            matrix: "A",
            row: 0,
            col: 1,
            ..
        } => {}
        e => panic!("{e}"),
    }
    match err(a(), mat![[0.0], [1.0], [2.0]], i2(), m1(1.0)) {
        BaselineError::Dimension {
            matrix: "B",
            expected: (2, 1),
            actual: (3, 1),
        } => {}
        e => panic!("{e}"),
    }
    match err(a(), b(), Mat::<f64>::identity(3, 3), m1(1.0)) {
        BaselineError::Dimension { matrix: "Q", .. } => {}
        e => panic!("{e}"),
    }
    match err(a(), b(), i2(), Mat::<f64>::identity(2, 2)) {
        BaselineError::Dimension { matrix: "R", .. } => {}
        e => panic!("{e}"),
    }
    for r in [0.0, -1.0] {
        match err(a(), b(), i2(), m1(r)) {
            BaselineError::NotPositiveDefinite { matrix: "R", .. } => {}
            e => panic!("{e}"),
        }
    }
    match err(
        a(),
        mat![[0.0, 0.0], [1.0, 1.0]],
        i2(),
        mat![[1.0, 0.5], [0.0, 1.0]],
    ) {
        BaselineError::NotSymmetric { matrix: "R", .. } => {}
        e => panic!("{e}"),
    }
    match err(a(), b(), mat![[1.0, 0.0], [0.0, -1.0]], m1(1.0)) {
        BaselineError::NotPositiveSemidefinite { matrix: "Q", .. } => {}
        e => panic!("{e}"),
    }
    match err(a(), b(), mat![[1.0, 2.0], [0.0, 1.0]], m1(1.0)) {
        BaselineError::NotSymmetric { matrix: "Q", .. } => {}
        e => panic!("{e}"),
    }
    // S making Q − S R⁻¹ Sᵀ indefinite.
    let e = care(
        a().as_ref(),
        b().as_ref(),
        i2().as_ref(),
        m1(1.0).as_ref(),
        Some(mat![[2.0], [0.0]].as_ref()),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::NotPositiveSemidefinite {
                matrix: "Q - S R^-1 S^T",
                ..
            }
        ),
        "{e}"
    );
    let e = care(
        a().as_ref(),
        b().as_ref(),
        i2().as_ref(),
        m1(1.0).as_ref(),
        Some(mat![[2.0, 1.0]].as_ref()),
    )
    .unwrap_err();
    assert!(
        matches!(e, BaselineError::Dimension { matrix: "S", .. }),
        "{e}"
    );
    let e = care_with(
        a().as_ref(),
        b().as_ref(),
        i2().as_ref(),
        m1(1.0).as_ref(),
        None,
        &CareOptions {
            max_residual: 0.0,
            ..CareOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::InvalidOption {
                option: "max_residual",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn unstabilisable_and_undetectable_pairs_are_refused() {
    // The unstable mode x₁ (λ = 1) is not reached by u: no stabilising solution.
    let e = err(
        mat![[1.0, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        Mat::<f64>::identity(2, 2),
        m1(1.0),
    );
    assert!(
        matches!(e, BaselineError::NoStabilisingSolution { .. }),
        "{e}"
    );
    // An undamped oscillation that Q does not see: the Hamiltonian has eigenvalues ±j.
    let e = err(
        mat![[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
        mat![[0.0], [0.0], [1.0]],
        Mat::<f64>::zeros(3, 3),
        m1(1.0),
    );
    assert!(
        matches!(e, BaselineError::NoStabilisingSolution { .. }),
        "{e}"
    );
    // Newton–Kleinman refuses a start that does not stabilise.
    let e = care_newton_kleinman(
        m1(1.0).as_ref(),
        m1(1.0).as_ref(),
        m1(1.0).as_ref(),
        m1(1.0).as_ref(),
        None,
        m1(-0.5).as_ref(),
        &NewtonKleinmanOptions::default(),
    )
    .unwrap_err();
    match e {
        BaselineError::InitialGainNotStabilising { abscissa } => assert_relative_eq!(abscissa, 0.5),
        e => panic!("{e}"),
    }
    // Bass's algorithm needs a controllable pair.
    let e = bass_gain(
        mat![[1.0, 0.0], [0.0, -1.0]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
    )
    .unwrap_err();
    assert!(
        matches!(e, BaselineError::NoStabilisingSolution { .. }),
        "{e}"
    );
}
