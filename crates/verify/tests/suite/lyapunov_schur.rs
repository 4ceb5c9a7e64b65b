//! The Bartels–Stewart Lyapunov solvers against a dense Kronecker reference (a second
//! algorithm), closed forms with 2 × 2 Schur blocks and Jordan blocks, residuals at
//! n = 100 and 200, and singular equations.

use crate::common::{from_flat, hurwitz, schur};
use approx::assert_relative_eq;
use faer::prelude::Solve;
use faer::{Mat, MatRef};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_verify::{lyapunov_continuous, lyapunov_discrete, VerifyError};

/// The reference: `vec(A P + P Aᵀ) = (I ⊗ A + A ⊗ I) vec P` or
/// `vec(A P Aᵀ − P) = (A ⊗ A − I) vec P`, all n² unknowns, solved by faer's LU with
/// partial pivoting (O(n⁶), so n ≤ 20 only).
fn kronecker(a: MatRef<'_, f64>, q: MatRef<'_, f64>, discrete: bool) -> Mat<f64> {
    let n = a.nrows();
    let eye = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
    // Row/column index i + n j for P_ij.
    let m = Mat::<f64>::from_fn(n * n, n * n, |r, c| {
        let (i, j, k, l) = (r % n, r / n, c % n, c / n);
        if discrete {
            a[(i, k)] * a[(j, l)] - eye(r, c)
        } else {
            a[(i, k)] * eye(j, l) + eye(i, k) * a[(j, l)]
        }
    });
    let rhs = Mat::<f64>::from_fn(n * n, 1, |r, _| -q[(r % n, r / n)]);
    let v = m.partial_piv_lu().solve(rhs.as_ref());
    Mat::from_fn(n, n, |i, j| v[(i + n * j, 0)])
}

fn random(n: usize, rng: &mut ChaCha8Rng) -> Mat<f64> {
    Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0))
}

fn random_sym(n: usize, rng: &mut ChaCha8Rng) -> Mat<f64> {
    let m = random(n, rng);
    Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)])
}

/// An orthogonal matrix by the Cayley transform (I − S)⁻¹(I + S) of a skew S.
fn orthogonal(n: usize, rng: &mut ChaCha8Rng) -> Mat<f64> {
    let m = random(n, rng);
    let s = Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)] - m[(j, i)]);
    let eye = Mat::<f64>::identity(n, n);
    (&eye - &s).partial_piv_lu().solve((&eye + &s).as_ref())
}

fn rel_diff(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
    (x - y).norm_l2() / y.norm_l2()
}

/// `‖p − exact‖_F ≤ tol ‖exact‖_F`, naming the equation on failure.
fn assert_close(p: &Mat<f64>, exact: &Mat<f64>, tol: f64, what: &str) {
    let d = rel_diff(p, exact);
    assert!(d <= tol, "{what}: relative difference {d:e} > {tol:e}");
}

fn continuous_residual(a: &Mat<f64>, p: &Mat<f64>, q: &Mat<f64>) -> f64 {
    let r = a * p + p * a.transpose() + q;
    r.norm_l2() / (2.0 * a.norm_l2() * p.norm_l2() + q.norm_l2())
}

fn discrete_residual(a: &Mat<f64>, p: &Mat<f64>, q: &Mat<f64>) -> f64 {
    let r = a * p * a.transpose() - p + q;
    r.norm_l2() / ((a.norm_l2().powi(2) + 1.0) * p.norm_l2() + q.norm_l2())
}

/// Both solvers are backward stable, so their difference is bounded by the condition
/// number of the Lyapunov operator times O(n ε). With spectral abscissa ≤ −0.2 (radius
/// ≤ 0.8) and ‖A‖ = O(√n) the condition numbers here stay below about 10³, hence a
/// relative tolerance of 1e-13·n² (≈ 4e-11 at n = 20; observed values are below 1e-13).
#[test]
fn matches_the_kronecker_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut worst = (0.0f64, 0.0f64);
    for n in 1..=20 {
        for _ in 0..2 {
            let tol = 1e-13 * (n * n) as f64;
            let q = random_sym(n, &mut rng);
            let a = hurwitz(random(n, &mut rng), 0.2);
            let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
            let d = rel_diff(&p, &kronecker(a.as_ref(), q.as_ref(), false));
            assert!(d <= tol, "continuous n = {n}: relative difference {d:e}");
            worst.0 = worst.0.max(d);
            let a = schur(random(n, &mut rng), 0.8);
            let p = lyapunov_discrete(a.as_ref(), q.as_ref()).unwrap();
            let d = rel_diff(&p, &kronecker(a.as_ref(), q.as_ref(), true));
            assert!(d <= tol, "discrete n = {n}: relative difference {d:e}");
            worst.1 = worst.1.max(d);
        }
    }
    eprintln!(
        "worst relative difference to Kronecker: continuous {:e}, discrete {:e}",
        worst.0, worst.1
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// As above, on proptest's matrices (n ≤ 8, margins down to 0.05): tolerance
    /// 1e-12·n² relative, the conditioning being at most ‖A‖/margin ≈ 10³ here.
    #[test]
    fn matches_the_kronecker_reference_on_random_input(
        (n, a, q, margin) in (1usize..=8).prop_flat_map(|n| (
            Just(n),
            prop::collection::vec(-2.0..2.0f64, n * n),
            prop::collection::vec(-1.0..1.0f64, n * n),
            0.05..1.0f64,
        ))
    ) {
        let m = from_flat(n, n, &q);
        let q = Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)]);
        let tol = 1e-12 * (n * n) as f64;
        let ac = hurwitz(from_flat(n, n, &a), margin);
        let p = lyapunov_continuous(ac.as_ref(), q.as_ref()).unwrap();
        let d = rel_diff(&p, &kronecker(ac.as_ref(), q.as_ref(), false));
        prop_assert!(d <= tol, "continuous n = {n}: {d:e}");
        let ad = schur(from_flat(n, n, &a), 1.0 - margin);
        let p = lyapunov_discrete(ad.as_ref(), q.as_ref()).unwrap();
        let d = rel_diff(&p, &kronecker(ad.as_ref(), q.as_ref(), true));
        prop_assert!(d <= tol, "discrete n = {n}: {d:e}");
    }
}

/// Residuals at n = 100 and 200, relative to the size of the terms, within c·n·ε with
/// c = 10 (Bartels–Stewart is backward stable up to a modest multiple of n ε; the
/// observed values are printed).
#[test]
fn large_residuals_are_at_rounding_level() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for n in [100, 200] {
        let scale = 1.0 / (n as f64).sqrt();
        let m = random(n, &mut rng) * faer::Scale(2.0 * scale);
        let b = random(n, &mut rng);
        let q = &b * b.transpose();
        let tol = 10.0 * n as f64 * f64::EPSILON;
        let a = hurwitz(m.clone(), 0.1);
        let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
        let rc = continuous_residual(&a, &p, &q);
        assert!(rc <= tol, "continuous n = {n}: residual {rc:e} > {tol:e}");
        let a = schur(m, 0.95);
        let p = lyapunov_discrete(a.as_ref(), q.as_ref()).unwrap();
        let rd = discrete_residual(&a, &p, &q);
        assert!(rd <= tol, "discrete n = {n}: residual {rd:e} > {tol:e}");
        eprintln!("n = {n}: relative residual continuous {rc:e}, discrete {rd:e}");
    }
}

/// Complex pairs (2 × 2 Schur blocks): A = V diag(R_k) Vᵀ with R_k = [[σ_k, ω_k],
/// [−ω_k, σ_k]] and V orthogonal. With Q = I, P = V diag(−1/(2σ_k) I₂) Vᵀ since
/// R_k + R_kᵀ = 2σ_k I; discrete with R_k = r_k·rotation, R_k R_kᵀ = r_k² I and
/// P = V diag(I₂/(1 − r_k²)) Vᵀ. Both closed forms are exact; the tolerance 1e-12 covers
/// the rounding of V and the solve.
#[test]
fn complex_pairs_have_closed_forms() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let pairs = [(-0.3, 5.0), (-1.0, 0.5), (-0.05, 2.0), (-2.0, 30.0)];
    let n = 2 * pairs.len() + 1;
    let v = orthogonal(n, &mut rng);
    let eye = Mat::<f64>::identity(n, n);
    let block = |i: usize, j: usize, f: &dyn Fn(usize) -> [[f64; 2]; 2], last: f64| {
        if i == n - 1 || j == n - 1 {
            return if i == j { last } else { 0.0 };
        }
        if i / 2 != j / 2 {
            return 0.0;
        }
        f(i / 2)[i % 2][j % 2]
    };
    let rot = |k: usize| {
        let (s, w) = pairs[k];
        [[s, w], [-w, s]]
    };
    let d = Mat::<f64>::from_fn(n, n, |i, j| block(i, j, &rot, -0.7));
    let p0 = Mat::<f64>::from_fn(n, n, |i, j| {
        if i != j {
            0.0
        } else if i == n - 1 {
            1.0 / 1.4
        } else {
            -0.5 / pairs[i / 2].0
        }
    });
    let a = &v * &d * v.transpose();
    let p = lyapunov_continuous(a.as_ref(), eye.as_ref()).unwrap();
    let exact = &v * &p0 * v.transpose();
    assert_close(&p, &exact, 1e-12, "continuous");

    let radii = [0.9, 0.5, 0.99, 0.2];
    let drot = |k: usize| {
        let (th, r) = (0.3 + k as f64, radii[k]);
        [[r * th.cos(), r * th.sin()], [-r * th.sin(), r * th.cos()]]
    };
    let d = Mat::<f64>::from_fn(n, n, |i, j| block(i, j, &drot, -0.6));
    let p0 = Mat::<f64>::from_fn(n, n, |i, j| {
        if i != j {
            0.0
        } else if i == n - 1 {
            1.0 / (1.0 - 0.36)
        } else {
            1.0 / (1.0 - radii[i / 2].powi(2))
        }
    });
    let a = &v * &d * v.transpose();
    let p = lyapunov_discrete(a.as_ref(), eye.as_ref()).unwrap();
    let exact = &v * &p0 * v.transpose();
    // 1/(1 − 0.99²) ≈ 50 amplifies rounding; still far below 1e-11.
    assert_close(&p, &exact, 1e-11, "discrete");
}

/// Diagonalisable A = V D Vᵀ with Q = V Q₀ Vᵀ: P = V P₀ Vᵀ with the closed forms
/// `P₀_ij = −Q₀_ij/(d_i + d_j)` and `P₀_ij = Q₀_ij/(1 − d_i d_j)`. Tolerance 1e-12
/// relative (rounding of the similarity, well-conditioned spectra).
#[test]
fn diagonal_closed_form_under_similarity() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let n = 9;
    let v = orthogonal(n, &mut rng);
    let dc: Vec<f64> = (0..n).map(|i| -0.1 - 0.4 * i as f64).collect();
    let dd: Vec<f64> = (0..n).map(|i| 0.95 - 0.2 * i as f64).collect();
    let q0 = random_sym(n, &mut rng);
    let q = &v * &q0 * v.transpose();
    let a = &v * Mat::<f64>::from_fn(n, n, |i, j| if i == j { dc[i] } else { 0.0 }) * v.transpose();
    let p0 = Mat::<f64>::from_fn(n, n, |i, j| -q0[(i, j)] / (dc[i] + dc[j]));
    let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
    let exact = &v * &p0 * v.transpose();
    assert_close(&p, &exact, 1e-12, "continuous");
    let a = &v * Mat::<f64>::from_fn(n, n, |i, j| if i == j { dd[i] } else { 0.0 }) * v.transpose();
    let p0 = Mat::<f64>::from_fn(n, n, |i, j| q0[(i, j)] / (1.0 - dd[i] * dd[j]));
    let p = lyapunov_discrete(a.as_ref(), q.as_ref()).unwrap();
    let exact = &v * &p0 * v.transpose();
    assert_close(&p, &exact, 1e-12, "discrete");
}

/// A 2 × 2 Jordan block A = [[−a, 1], [0, −a]] (defective) with Q = I. Solving the three
/// scalar equations by hand: P₂₂ = 1/(2a), P₁₂ = 1/(4a²), P₁₁ = (1 + 1/(2a²))/(2a).
/// Few operations: tolerance 1e-13 relative.
#[test]
fn jordan_block_closed_form() {
    for a in [0.5, 1.0, 3.0] {
        let am = faer::mat![[-a, 1.0], [0.0, -a]];
        let p = lyapunov_continuous(am.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap();
        let exact = faer::mat![
            [(1.0 + 0.5 / (a * a)) / (2.0 * a), 0.25 / (a * a)],
            [0.25 / (a * a), 0.5 / a]
        ];
        for i in 0..2 {
            for j in 0..2 {
                assert_relative_eq!(p[(i, j)], exact[(i, j)], max_relative = 1e-13);
            }
        }
    }
}

/// Defective and strongly non-normal matrices against the Kronecker reference: a 6 × 6
/// Jordan block at −0.5, the same under an orthogonal similarity, and [[−1, 100], [0, −2]]
/// (departure from normality 100). The operators are ill conditioned (κ up to ~10⁵), so
/// the relative tolerance is 1e-9; residuals stay at rounding level (10·n·ε).
#[test]
fn defective_and_non_normal_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 6;
    let jordan = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            -0.5
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let v = orthogonal(n, &mut rng);
    let mixed = &v * &jordan * v.transpose();
    let steep = faer::mat![[-1.0, 100.0], [0.0, -2.0]];
    for a in [jordan.clone(), mixed, steep] {
        let n = a.nrows();
        let q = random_sym(n, &mut rng);
        let tol = 10.0 * n as f64 * f64::EPSILON;
        let p = lyapunov_continuous(a.as_ref(), q.as_ref()).unwrap();
        let d = rel_diff(&p, &kronecker(a.as_ref(), q.as_ref(), false));
        assert!(d <= 1e-9, "continuous n = {n}: {d:e}");
        assert!(continuous_residual(&a, &p, &q) <= tol);
        // Discrete versions with spectral radius 0.4: J + 0.9 I, and 0.2·steep.
        let ad = &a * faer::Scale(if n == 2 { 0.2 } else { 1.0 });
        let ad = &ad + Mat::<f64>::identity(n, n) * faer::Scale(if n == 2 { 0.0 } else { 0.9 });
        let p = lyapunov_discrete(ad.as_ref(), q.as_ref()).unwrap();
        let d = rel_diff(&p, &kronecker(ad.as_ref(), q.as_ref(), true));
        assert!(d <= 1e-9, "discrete n = {n}: {d:e}");
        assert!(discrete_residual(&ad, &p, &q) <= tol);
    }
}

/// Singular operators inside larger, non-diagonal matrices are refused with the typed
/// error: an undamped pair ±2i next to stable modes (continuous: λ + λ̄ = 0), a pair on
/// the unit circle (discrete: λ λ̄ = 1), and eigenvalues 2 and 1/2 of a triangular matrix
/// (discrete: λ_i λ_j = 1) — the Schur form must find them.
#[test]
fn singular_equations_inside_larger_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n = 5;
    let v = orthogonal(n, &mut rng);
    let d = Mat::<f64>::from_fn(n, n, |i, j| match (i, j) {
        (0, 1) => 2.0,
        (1, 0) => -2.0,
        (2, 2) => -1.0,
        (3, 3) => -2.0,
        (4, 4) => -3.0,
        (2, 3) | (3, 4) => 1.0,
        _ => 0.0,
    });
    let a = &v * &d * v.transpose();
    let q = Mat::<f64>::identity(n, n);
    assert!(matches!(
        lyapunov_continuous(a.as_ref(), q.as_ref()),
        Err(VerifyError::SingularLyapunov {
            equation: "continuous",
            ..
        })
    ));
    let (c, s) = (0.6, 0.8);
    let d = Mat::<f64>::from_fn(n, n, |i, j| match (i, j) {
        (0, 0) | (1, 1) => c,
        (0, 1) => s,
        (1, 0) => -s,
        (2, 2) => 0.5,
        (3, 3) => -0.3,
        (4, 4) => 0.1,
        (2, 4) => 1.0,
        _ => 0.0,
    });
    let a = &v * &d * v.transpose();
    assert!(matches!(
        lyapunov_discrete(a.as_ref(), q.as_ref()),
        Err(VerifyError::SingularLyapunov {
            equation: "discrete",
            ..
        })
    ));
    let t = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            [2.0, 0.3, 0.5, -0.2, 0.1][i]
        } else if j > i {
            1.0
        } else {
            0.0
        }
    });
    assert!(matches!(
        lyapunov_discrete(t.as_ref(), q.as_ref()),
        Err(VerifyError::SingularLyapunov {
            equation: "discrete",
            ..
        })
    ));
}
