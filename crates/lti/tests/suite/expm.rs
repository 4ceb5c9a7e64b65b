//! The matrix exponential against closed forms and against scipy.linalg.expm.

use crate::common::{data, mat, max_abs_diff, rel};
use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_lti::{expm, expm_into, ExpmWorkspace, LtiError};

/// Closed-form cases are checked entrywise to 1e-13 relative to the largest entry of the
/// exact exponential (issue 2, "Must show").
const CLOSED_FORM_TOL: f64 = 1e-13;

fn check_closed_form(a: Mat<f64>, exact: Mat<f64>) {
    let e = expm(a.as_ref()).unwrap();
    let scale = exact.norm_max();
    let err = max_abs_diff(e.as_ref(), exact.as_ref()) / scale;
    assert!(
        err <= CLOSED_FORM_TOL,
        "relative error {err:e} for A = {a:?}"
    );
}

#[test]
fn diagonal() {
    // exp(diag(d)) = diag(exp(d)); the entries span every Padé degree and the scaled branch.
    let cases: [[f64; 3]; 6] = [
        [1e-3, -2e-3, 5e-3],
        [0.1, -0.2, 0.05],
        [0.5, -0.9, 0.3],
        [1.5, -2.0, 0.7],
        [-3.0, 0.5, 2.0],
        [-40.0, 10.0, 25.0],
    ];
    for d in cases {
        let a = Mat::from_fn(3, 3, |i, j| if i == j { d[i] } else { 0.0 });
        let exact = Mat::from_fn(3, 3, |i, j| if i == j { d[i].exp() } else { 0.0 });
        check_closed_form(a, exact);
    }
}

#[test]
fn nilpotent() {
    // N strictly upper triangular 3x3: e^N = I + N + N²/2 exactly.
    for (a, b, c) in [(1.0, 2.0, 3.0), (-0.3, 0.01, 4.0), (10.0, -7.0, 0.5)] {
        let n = mat![[0.0, a, b], [0.0, 0.0, c], [0.0, 0.0, 0.0]];
        let exact = mat![[1.0, a, b + a * c / 2.0], [0.0, 1.0, c], [0.0, 0.0, 1.0]];
        check_closed_form(n, exact);
    }
}

#[test]
fn rotation() {
    // exp([[0, w], [-w, 0]]) = [[cos w, sin w], [-sin w, cos w]].
    for w in [1e-4, 0.01, 0.3, 1.0, 2.5, 7.0, 20.0] {
        let a = mat![[0.0, w], [-w, 0.0]];
        let (s, c) = f64::sin_cos(w);
        check_closed_form(a, mat![[c, s], [-s, c]]);
    }
}

#[test]
fn jordan_block() {
    // exp([[l, 1], [0, l]]) = e^l [[1, 1], [0, 1]].
    for l in [-5.0, -0.5, 0.0, 0.2, 3.0] {
        let a = mat![[l, 1.0], [0.0, l]];
        let el = f64::exp(l);
        check_closed_form(a, mat![[el, el], [0.0, el]]);
    }
}

#[test]
fn scipy_reference() {
    // tests/data/expm.json: scipy.linalg.expm on random matrices of several scales,
    // including an 8x8 with ‖M‖ ≈ 100 and entries of e^M near 1e39. Issue 2 asks for
    // 1e-12 relative; we measure normwise (Frobenius).
    let cases = data("expm.json");
    let mut worst = 0.0_f64;
    for (k, case) in cases["cases"].as_array().unwrap().iter().enumerate() {
        let m = mat(&case["M"]);
        let reference = mat(&case["expm"]);
        let e = expm(m.as_ref()).unwrap();
        let err = rel(e.as_ref(), reference.as_ref());
        println!(
            "expm case {k} (n = {}): relative error {err:.3e}",
            m.nrows()
        );
        worst = worst.max(err);
        assert!(err <= 1e-12, "case {k}: relative error {err:e}");
    }
    println!("expm scipy reference: max relative error {worst:.3e}");
}

#[test]
fn workspace_reuse_matches_one_shot() {
    // Second algorithm path: the same workspace across sizes and scales must give the
    // one-shot result bit for bit (same operations in the same order).
    let cases = data("expm.json");
    let mut ws = ExpmWorkspace::new(1);
    for case in cases["cases"].as_array().unwrap() {
        let m = mat(&case["M"]);
        let mut out = Mat::zeros(m.nrows(), m.ncols());
        expm_into(m.as_ref(), out.as_mut(), &mut ws).unwrap();
        let one = expm(m.as_ref()).unwrap();
        assert_eq!(out, one);
        assert_eq!(ws.dim(), m.nrows());
    }
}

#[test]
fn inverse_property() {
    // e^A e^-A = I (an identity that uses no reference values).
    let a = mat![[0.3, -1.2, 0.4], [2.0, -0.1, 0.7], [-0.5, 0.9, -1.5]];
    let e = expm(a.as_ref()).unwrap();
    let f = expm((-&a).as_ref()).unwrap();
    let p = &e * &f;
    for i in 0..3 {
        for j in 0..3 {
            let expected = if i == j { 1.0 } else { 0.0 };
            assert_relative_eq!(p[(i, j)], expected, epsilon = 1e-13);
        }
    }
}

#[test]
fn bad_input() {
    assert!(matches!(
        expm(Mat::<f64>::zeros(2, 3).as_ref()),
        Err(LtiError::Dimension { .. })
    ));
    let nan = mat![[0.0, f64::NAN], [0.0, 0.0]];
    assert!(matches!(
        expm(nan.as_ref()),
        Err(LtiError::NonFinite { row: 0, col: 1, .. })
    ));
    let big = mat![[800.0, 0.0], [0.0, 1.0]];
    assert!(matches!(expm(big.as_ref()), Err(LtiError::Overflow { .. })));
    let mut ws = ExpmWorkspace::new(2);
    let mut out = Mat::zeros(3, 3);
    assert!(matches!(
        expm_into(mat![[1.0, 0.0], [0.0, 1.0]].as_ref(), out.as_mut(), &mut ws),
        Err(LtiError::Dimension { matrix: "out", .. })
    ));
}

/// Finite entries whose column sums overflow (‖A‖₁ = ∞) used to give s = i32::MAX and
/// about 2^31 squarings ending in Ok(I); they are now an Overflow error at once.
#[test]
fn infinite_one_norm_is_an_overflow_error() {
    for a in [
        mat![[1e308, 1e308], [1e308, 1e308]],
        mat![[-1e308, -1e308], [-1e308, -1e308]],
        mat![[0.0, 1e308], [0.0, 1e308]],
    ] {
        assert!(
            matches!(expm(a.as_ref()), Err(LtiError::Overflow { .. })),
            "A = {a:?}"
        );
    }
    // A finite norm near f64::MAX is not refused (s = 1022 squarings):
    // e^{−1e308 I} = e^{−1e308} I underflows to exactly 0, while e^{1e308 I} overflows.
    let e = expm(mat![[-1e308, 0.0], [0.0, -1e308]].as_ref()).unwrap();
    assert!(max_abs_diff(e.as_ref(), Mat::<f64>::zeros(2, 2).as_ref()) <= 1e-300);
    assert!(matches!(
        expm(mat![[1e308, 0.0], [0.0, 1e308]].as_ref()),
        Err(LtiError::Overflow { .. })
    ));
}

#[test]
fn empty_matrix() {
    let e = expm(Mat::<f64>::zeros(0, 0).as_ref()).unwrap();
    assert_eq!((e.nrows(), e.ncols()), (0, 0));
}
