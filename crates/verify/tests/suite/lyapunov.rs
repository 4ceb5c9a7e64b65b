//! Lyapunov solvers: residuals on random equations, H2 against independent formulas,
//! and bad input.

use crate::common::{from_flat, hurwitz, schur};
use approx::assert_relative_eq;
use faer::Mat;
use proptest::prelude::*;
use s2c_lti::{StateSpace, TimeDomain};
use s2c_verify::{
    h2_norm, lyapunov_continuous, lyapunov_discrete, sigma_max_response, VerifyError,
    LYAPUNOV_MAX_STATES,
};

fn sym(n: usize, v: &[f64]) -> Mat<f64> {
    let m = from_flat(n, n, v);
    Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)])
}

fn system() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>, f64)> {
    (1usize..=12)
        .prop_flat_map(|n| {
            (
                Just(n),
                prop::collection::vec(-2.0..2.0f64, n * n),
                prop::collection::vec(-1.0..1.0f64, n * n),
                -2.0..0.0f64,
            )
        })
        .prop_map(|(n, a, q, lm)| (n, a, q, 10f64.powf(lm)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn continuous_residual_is_small((n, a, q, margin) in system()) {
        let a = hurwitz(from_flat(n, n, &a), margin);
        let q = sym(n, &q);
        let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
        let r = &a * &p + &p * a.transpose() + &q;
        // Backward-stable solve plus refinement: residual at rounding level of the terms,
        // with a factor growing with n.
        let scale = 2.0 * a.norm_l2() * p.norm_l2() + q.norm_l2();
        prop_assert!(r.norm_l2() <= 1e-14 * (n * n) as f64 * scale,
            "n = {n}: residual {:.3e} vs scale {scale:.3e}", r.norm_l2());
        // P is symmetrised explicitly, so it is exactly symmetric.
        let asym = (0..n).flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| (p[(i, j)] - p[(j, i)]).abs()).fold(0.0, f64::max);
        prop_assert!(asym <= 0.0);
    }

    #[test]
    fn discrete_residual_is_small((n, a, q, margin) in system()) {
        let a = schur(from_flat(n, n, &a), 1.0 - margin);
        let q = sym(n, &q);
        let p = lyapunov_discrete(a.as_ref(), q.as_ref()).unwrap();
        let r = &a * &p * a.transpose() - &p + &q;
        let scale = (a.norm_l2().powi(2) + 1.0) * p.norm_l2() + q.norm_l2();
        prop_assert!(r.norm_l2() <= 1e-14 * (n * n) as f64 * scale,
            "n = {n}: residual {:.3e} vs scale {scale:.3e}", r.norm_l2());
    }

    #[test]
    fn discrete_h2_equals_the_impulse_response_energy((n, a, b, margin) in system()) {
        // ‖G‖₂² = ‖D‖_F² + Σ_{k≥0} ‖C A^k B‖_F² (Markov parameters), summed until the
        // terms vanish: a second algorithm, independent of the Lyapunov solver.
        let a = schur(from_flat(n, n, &a), 0.9 * (1.0 - margin));
        let b = from_flat(n, 2.min(n), &b[..n * 2.min(n)]);
        let c = Mat::<f64>::from_fn(1, n, |_, j| 1.0 / (1.0 + j as f64));
        let d = Mat::<f64>::from_fn(1, b.ncols(), |_, j| 0.1 * j as f64);
        let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone(),
            TimeDomain::discrete(0.1).unwrap()).unwrap();
        let mut energy = d.norm_l2().powi(2);
        let mut x = b.clone();
        for _ in 0..100_000 {
            let term = (&c * &x).norm_l2().powi(2);
            energy += term;
            if term <= 1e-300 || (term <= 1e-20 * energy && x.norm_l2() <= 1e-12 * b.norm_l2()) { break; }
            x = &a * &x;
        }
        let h2 = h2_norm(&sys).unwrap();
        prop_assert!((h2 - energy.sqrt()).abs() <= 1e-9 * energy.sqrt(), "{h2} vs {}", energy.sqrt());
    }
}

#[test]
fn continuous_h2_equals_parseval_quadrature() {
    // ‖G‖₂² = (1/π) ∫₀^∞ ‖G(jω)‖_F² dω; with ω = tan φ the integrand is smooth on [0, π/2).
    // SISO, so ‖G‖_F = σ_max. Composite Simpson on 20001 points.
    let sys = StateSpace::new(
        Mat::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) => -1.0,
            (0, 1) => 4.0,
            (1, 0) => -4.0,
            (1, 1) => -0.6,
            (2, 2) => -2.5,
            (2, 0) => 1.0,
            _ => 0.0,
        }),
        Mat::from_fn(3, 1, |i, _| [1.0, -0.5, 2.0][i]),
        Mat::from_fn(1, 3, |_, j| [0.3, 1.0, -1.0][j]),
        Mat::zeros(1, 1),
        TimeDomain::Continuous,
    )
    .unwrap();
    let m = 20_000;
    let h = std::f64::consts::FRAC_PI_2 / m as f64;
    let phis: Vec<f64> = (0..m).map(|k| k as f64 * h).collect();
    let ws: Vec<f64> = phis.iter().map(|p| p.tan()).collect();
    let s = sigma_max_response(&sys, &ws).unwrap();
    let f = |k: usize| {
        if k == m {
            // At φ = π/2: ω²|G(jω)|²/(ω² + 1)·(ω² + 1) → |CB|² (D = 0), CB = −2.2.
            2.2f64 * 2.2
        } else {
            s[k] * s[k] / phis[k].cos().powi(2)
        }
    };
    let mut integral = f(0) + f(m);
    for k in 1..m {
        integral += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k);
    }
    integral *= h / 3.0;
    let quad = (integral / std::f64::consts::PI).sqrt();
    // Simpson's error at this resolution is far below 1e-8 for this smooth integrand.
    assert_relative_eq!(h2_norm(&sys).unwrap(), quad, max_relative = 1e-8);
}

#[test]
fn singular_equations_are_refused() {
    // Continuous: eigenvalues ±1 give λ_i + λ_j = 0.
    let a = Mat::from_fn(2, 2, |i, j| if i == j { [1.0, -1.0][i] } else { 0.0 });
    let q = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        lyapunov_continuous(a.as_ref(), q.as_ref()),
        Err(VerifyError::SingularLyapunov {
            equation: "continuous",
            ..
        })
    ));
    // Discrete: eigenvalues 2 and 0.5 give λ_i λ_j = 1.
    let a = Mat::from_fn(2, 2, |i, j| if i == j { [2.0, 0.5][i] } else { 0.0 });
    assert!(matches!(
        lyapunov_discrete(a.as_ref(), q.as_ref()),
        Err(VerifyError::SingularLyapunov {
            equation: "discrete",
            ..
        })
    ));
    // A marginal oscillator: 2 Re λ = 0.
    let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-1.0, 0.0]][i][j]);
    assert!(lyapunov_continuous(a.as_ref(), q.as_ref()).is_err());
}

#[test]
fn bad_input_is_refused() {
    let a = Mat::<f64>::identity(2, 2) * faer::Scale(-1.0);
    let bad_q = Mat::from_fn(2, 2, |i, j| [[1.0, 0.5], [0.0, 1.0]][i][j]);
    assert!(matches!(
        lyapunov_continuous(a.as_ref(), bad_q.as_ref()),
        Err(VerifyError::NotSymmetric { .. })
    ));
    assert!(matches!(
        lyapunov_continuous(a.as_ref(), Mat::<f64>::identity(3, 3).as_ref()),
        Err(VerifyError::Dimension { .. })
    ));
    assert!(matches!(
        lyapunov_continuous(
            Mat::<f64>::zeros(2, 3).as_ref(),
            Mat::<f64>::identity(2, 2).as_ref()
        ),
        Err(VerifyError::Dimension { .. })
    ));
    let nan_q = Mat::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
    assert!(matches!(
        lyapunov_discrete(a.as_ref(), nan_q.as_ref()),
        Err(VerifyError::NonFinite { .. })
    ));
    let n = LYAPUNOV_MAX_STATES + 1;
    let big = Mat::<f64>::identity(n, n) * faer::Scale(-1.0);
    assert!(matches!(
        lyapunov_continuous(big.as_ref(), Mat::<f64>::identity(n, n).as_ref()),
        Err(VerifyError::TooLarge { .. })
    ));
}

#[test]
fn largest_supported_size_solves_accurately() {
    // n = 24: a diagonal-dominant stable A, Q = I (a mid-sized case with a full Schur
    // form; larger sizes are in lyapunov_schur.rs).
    let n = 24;
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            -3.0 - i as f64 * 0.1
        } else {
            ((i * 31 + j * 17) % 13) as f64 / 13.0 - 0.5
        }
    });
    let q = Mat::<f64>::identity(n, n);
    let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
    let r = &a * &p + &p * a.transpose() + &q;
    assert!(
        r.norm_l2() <= 1e-14 * (n * n) as f64 * (2.0 * a.norm_l2() * p.norm_l2() + q.norm_l2())
    );
}

/// The uniqueness test |λ_i + λ_j| ≤ 10·n·ε·‖A‖_F is relative to ‖A‖, so a stable A scaled
/// far up or down is accepted (audit question: A = −1e100·I₂ was suspected of being
/// refused as singular; it is not). Closed forms: P = Q/(2a) for A = −a·I, and
/// ‖G‖₂ = √(tr P) = √(n/(2a)) with B = C = I.
#[test]
fn uniqueness_test_is_scale_invariant() {
    for a in [1e-100, 1e100, 1e300] {
        let am = Mat::<f64>::identity(2, 2) * faer::Scale(-a);
        let p = lyapunov_continuous(am.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                let exact = if i == j { 0.5 / a } else { 0.0 };
                // One division: rounding only.
                assert_relative_eq!(p[(i, j)], exact, max_relative = 1e-14, epsilon = 1e-14 / a);
            }
        }
        let eye = Mat::<f64>::identity(2, 2);
        let sys = StateSpace::new(
            am.clone(),
            eye.clone(),
            eye.clone(),
            Mat::zeros(2, 2),
            TimeDomain::Continuous,
        )
        .unwrap();
        assert_relative_eq!(
            h2_norm(&sys).unwrap(),
            (1.0 / a).sqrt(),
            max_relative = 1e-14
        );
    }
}
