//! clarabel 0.11 with features `["sdp", "blas-src", "lapack-src"]` and no BLAS provider: this
//! crate is the only definition of its BLAS/LAPACK symbols, so these tests link and solve only
//! if the symbols are right.
//!
//! clarabel's problem: min ½xᵀPx + cᵀx s.t. A·x + s = b, s ∈ K. `PSDTriangleConeT(n)` holds
//! svec(X) = (X₀₀, √2·X₀₁, X₁₁, √2·X₀₂, √2·X₁₂, X₂₂, …): the upper triangle by columns with
//! off-diagonals scaled by √2 (see clarabel's `examples/rust/example_sdp.rs`). clarabel
//! special-cases cones of order ≤ 3 for Cholesky/eigen/SVD, so the order-5 and order-6 problems
//! are the ones that reach `dpotrf_`, `dsyevr_` and `dgesdd_`; every size reaches `dgemm_`,
//! `dsyrk_`, `dsyr2k_`.
//!
//! Tolerance 1e-7 on the optimum: clarabel's default stopping tolerances are 1e-8 (absolute
//! and relative gap), and these optima are O(1).
//!
//! References: clarabel 0.11 documentation (PSD triangle cone); Golub–Van Loan §8.5 for the
//! Jacobi reference; the eigenvalues 2 − 2cos(kπ/(n+1)) of tridiag(−1, 2, −1) (Golub–Van Loan
//! §4.8).

// The crate under test must be named, or rustc drops it and the BLAS symbols stay undefined.
use s2c_lapack_faer as _;

use crate::common::{jacobi_eigenvalues, ColMat};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Positions (i, j), i ≤ j, of svec in clarabel's order (upper triangle by columns).
fn svec_positions(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|j| (0..=j).map(move |i| (i, j))).collect()
}

/// svec of a symmetric matrix given by a closure.
fn svec(n: usize, f: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    svec_positions(n)
        .into_iter()
        .map(|(i, j)| if i == j { f(i, i) } else { SQRT2 * f(i, j) })
        .collect()
}

/// A dense matrix (rows of equal length) as CscMatrix, keeping only non-zeros.
fn csc(rows: &[Vec<f64>], ncols: usize) -> CscMatrix<f64> {
    let (mut ii, mut jj, mut vv) = (vec![], vec![], vec![]);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), ncols);
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 {
                ii.push(i);
                jj.push(j);
                vv.push(v);
            }
        }
    }
    CscMatrix::new_from_triplets(rows.len(), ncols, ii, jj, vv)
}

struct Outcome {
    status: SolverStatus,
    objective: f64,
    x: Vec<f64>,
}

fn solve(c: Vec<f64>, a_rows: &[Vec<f64>], b: Vec<f64>, cones: &[SupportedConeT<f64>]) -> Outcome {
    let nx = c.len();
    let p = CscMatrix::<f64>::zeros((nx, nx));
    let a = csc(a_rows, nx);
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &c, &a, &b, cones, settings).expect("valid problem");
    solver.solve();
    Outcome {
        status: solver.solution.status,
        objective: solver.solution.obj_val,
        x: solver.solution.x.clone(),
    }
}

/// λ_max(M) as min t s.t. t·I − M ⪰ 0: svec(tI − M) = b − A·t with A = −svec(I), b = −svec(M).
fn lambda_max(n: usize, m: &dyn Fn(usize, usize) -> f64) -> Outcome {
    let eye = svec(n, |i, j| f64::from(u8::from(i == j)));
    let a_rows: Vec<Vec<f64>> = eye.iter().map(|&e| vec![-e]).collect();
    let b: Vec<f64> = svec(n, m).into_iter().map(|v| -v).collect();
    solve(
        vec![1.0],
        &a_rows,
        b,
        &[SupportedConeT::PSDTriangleConeT(n)],
    )
}

#[test]
fn two_by_two_lmi_has_optimum_one() {
    // min t s.t. [[t, 1], [1, t]] ⪰ 0: eigenvalues t ± 1, so t* = 1 (analytic).
    let a_rows = vec![vec![-1.0], vec![0.0], vec![-1.0]];
    let b = vec![0.0, SQRT2, 0.0];
    let out = solve(
        vec![1.0],
        &a_rows,
        b,
        &[SupportedConeT::PSDTriangleConeT(2)],
    );
    assert_eq!(out.status, SolverStatus::Solved);
    approx::assert_abs_diff_eq!(out.objective, 1.0, epsilon = 1e-7);
    approx::assert_abs_diff_eq!(out.x[0], 1.0, epsilon = 1e-7);
}

#[test]
fn max_eigenvalue_of_3x3_tridiagonal() {
    // tridiag(1, 2, 1) of order 3 has eigenvalues 2 − √2, 2, 2 + √2 (analytic).
    let m = |i: usize, j: usize| match i.abs_diff(j) {
        0 => 2.0,
        1 => 1.0,
        _ => 0.0,
    };
    let out = lambda_max(3, &m);
    assert_eq!(out.status, SolverStatus::Solved);
    approx::assert_abs_diff_eq!(out.objective, 2.0 + SQRT2, epsilon = 1e-7);
}

#[test]
fn max_eigenvalue_of_5x5_matches_jacobi() {
    // A fixed symmetric 5×5 matrix; reference: cyclic Jacobi (common::jacobi_eigenvalues).
    let data = [
        [4.0, -1.0, 0.5, 2.0, 0.0],
        [-1.0, 3.0, 1.5, -0.5, 1.0],
        [0.5, 1.5, -2.0, 0.0, 0.25],
        [2.0, -0.5, 0.0, 1.0, -1.0],
        [0.0, 1.0, 0.25, -1.0, 0.5],
    ];
    let m = |i: usize, j: usize| data[i][j];
    let reference = *jacobi_eigenvalues(&ColMat::from_fn(5, 5, 5, m))
        .last()
        .unwrap();
    let out = lambda_max(5, &m);
    assert_eq!(out.status, SolverStatus::Solved);
    approx::assert_abs_diff_eq!(out.objective, reference, epsilon = 1e-7);
}

#[test]
fn min_eigenvalue_6x6_by_trace_constrained_sdp() {
    // min ⟨C, X⟩ s.t. tr X = 1, X ⪰ 0 has optimum λ_min(C). C = tridiag(−1, 2, −1), n = 6:
    // λ_min = 2 − 2cos(π/7) (analytic). Variables: the upper triangle of X by columns.
    let n = 6;
    let pos = svec_positions(n);
    let nv = pos.len();
    let cmat = |i: usize, j: usize| match i.abs_diff(j) {
        0 => 2.0,
        1 => -1.0,
        _ => 0.0,
    };
    // ⟨C, X⟩ = Σ C_ii X_ii + 2 Σ_{i<j} C_ij X_ij.
    let c: Vec<f64> = pos
        .iter()
        .map(|&(i, j)| if i == j { cmat(i, i) } else { 2.0 * cmat(i, j) })
        .collect();
    // Row 0 (zero cone): 1 − Σ X_ii = 0. Rows 1.. (PSD cone): svec(X) = 0 − (−D)·x.
    let mut a_rows = vec![pos
        .iter()
        .map(|&(i, j)| f64::from(u8::from(i == j)))
        .collect()];
    let mut b = vec![1.0];
    for (r, &(i, j)) in pos.iter().enumerate() {
        let mut row = vec![0.0; nv];
        row[r] = if i == j { -1.0 } else { -SQRT2 };
        a_rows.push(row);
        b.push(0.0);
    }
    let cones = [
        SupportedConeT::ZeroConeT(1),
        SupportedConeT::PSDTriangleConeT(n),
    ];
    let out = solve(c, &a_rows, b, &cones);
    assert_eq!(out.status, SolverStatus::Solved);
    let expected = 2.0 - 2.0 * (std::f64::consts::PI / 7.0).cos();
    approx::assert_abs_diff_eq!(out.objective, expected, epsilon = 1e-7);
}
