//! Property tests: the CARE on random stabilisable systems.

use faer::Mat;
use proptest::prelude::*;
use s2c_baselines::{bass_gain, care, care_newton_kleinman, NewtonKleinmanOptions};

/// An estimate of the distance to uncontrollability (Eising): the smallest
/// σ_min([A − λI, B]) over the eigenvalues λ of A (the PBH test, made quantitative).
fn pbh_distance(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let (n, m) = (a.nrows(), b.ncols());
    let mut best = f64::INFINITY;
    for l in a.eigenvalues().unwrap() {
        let p = Mat::<faer::c64>::from_fn(n, n + m, |i, j| {
            if j < n {
                faer::c64::new(
                    a[(i, j)] - if i == j { l.re } else { 0.0 },
                    if i == j { -l.im } else { 0.0 },
                )
            } else {
                faer::c64::new(b[(i, j - n)], 0.0)
            }
        });
        let sv = p.singular_values().unwrap();
        best = best.min(*sv.last().unwrap());
    }
    best
}

fn system() -> impl Strategy<Value = (usize, usize, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..=6, 1usize..=3).prop_flat_map(|(n, m)| {
        (
            Just(n),
            Just(m),
            prop::collection::vec(-2.0f64..2.0, n * n),
            prop::collection::vec(-2.0f64..2.0, n * m),
            prop::collection::vec(-1.0f64..1.0, n * n),
            prop::collection::vec(-0.5f64..0.5, m * m),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random (A, B) are controllable with probability one, Q = CᵀC + 0.01 I > 0 and
    /// R = I + EᵀE > 0, so a stabilising solution exists. The residual must be at rounding
    /// level (tolerance 1e-11·n, growing with n) and A + BK Hurwitz; where Bass's gain
    /// is not nearly uncontrollable, Newton–Kleinman from Bass's gain must give the same X
    /// (1e-7 relative: both are accurate to about cond(CARE)·ε, and single-input n = 6 draws
    /// reach cond ~ 1e8 even away from uncontrollability).
    #[test]
    fn care_solves_random_stabilisable_systems((n, m, av, bv, cv, ev) in system()) {
        let a = Mat::<f64>::from_fn(n, n, |i, j| av[i * n + j]);
        let b = Mat::<f64>::from_fn(n, m, |i, j| bv[i * m + j]);
        let c = Mat::<f64>::from_fn(n, n, |i, j| cv[i * n + j]);
        let e = Mat::<f64>::from_fn(m, m, |i, j| ev[i * m + j]);
        let q = c.transpose() * &c + 0.01 * Mat::<f64>::identity(n, n);
        let q = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
        let r = Mat::<f64>::identity(m, m) + e.transpose() * &e;
        let r = Mat::<f64>::from_fn(m, m, |i, j| 0.5 * (r[(i, j)] + r[(j, i)]));
        let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None).unwrap();
        prop_assert!(sol.residual <= 1e-11 * n as f64, "residual {:.3e}", sol.residual);
        let acl = &a + &b * &sol.k;
        let alpha = s2c_lti::spectral_abscissa(acl.as_ref()).unwrap();
        prop_assert!(alpha < 0.0 && (alpha - sol.closed_loop_abscissa).abs() <= 1e-12 * (1.0 + alpha.abs()));
        // X is symmetric positive definite (Q > 0).
        let ev = sol.x.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        prop_assert!(ev[0] > 0.0);
        // Newton–Kleinman from Bass's gain, on the pairs that are not nearly uncontrollable
        // (near-uncontrollable draws give X ~ 1e7 and Bass gains ~ 1e5, where the
        // comparison would measure conditioning, not correctness).
        // Bass's gain is huge when its Gramian is ill-conditioned (single input, n = 6),
        // and Newton–Kleinman from a huge start loses digits (or stability) in its first
        // Lyapunov solves, so the cross-check also needs ‖K₀‖_F ≤ 1e3.
        let k0 = bass_gain(a.as_ref(), b.as_ref());
        if pbh_distance(&a, &b) >= 0.05 && k0.as_ref().is_ok_and(|k| k.norm_l2() <= 1e3) {
            let k0 = k0.unwrap();
            let nk = care_newton_kleinman(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), None, k0.as_ref(), &NewtonKleinmanOptions::default()).unwrap();
            let d = (&nk.x - &sol.x).norm_l2() / sol.x.norm_l2();
            prop_assert!(d <= 1e-7, "‖X_NK − X‖/‖X‖ = {:.3e}, residuals {:.2e} {:.2e}", d, nk.residual, sol.residual);
        }
    }
}
