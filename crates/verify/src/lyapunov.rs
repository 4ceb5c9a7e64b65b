//! Lyapunov equations, solved by the Bartels–Stewart method on the real Schur form.
//!
//! ```text
//! continuous:  A P + P Aᵀ + Q = 0      (unique iff λ_i + λ_j ≠ 0 for all eigenvalues)
//! discrete:    A P Aᵀ − P + Q = 0      (unique iff λ_i λ_j ≠ 1)
//! ```
//!
//! with Q symmetric, so P is symmetric.
//!
//! **Algorithm.** A = U T Uᵀ is the real Schur form (`crate::schur`: Householder–Hessenberg
//! reduction and LAPACK `dlahqr`'s Francis iteration with the Schur vectors, because faer
//! 0.24 keeps its real Schur routines crate-private). With `C = Uᵀ Q U` and `X = Uᵀ P U`
//! the equations become `T X + X Tᵀ + C = 0` and `T X Tᵀ − X + C = 0`, which are solved
//! block column by block column, from the last to the first, over the 1 × 1 and 2 × 2
//! diagonal blocks `T_kk` of T. For block column l (all columns to its right, and by
//! symmetry all rows below it, are known) and block rows k = l, l−1, …:
//!
//! ```text
//! continuous:  T_kk X_kl + X_kl T_llᵀ = −C_kl − Σ_{m>k} T_km X_ml − Σ_{r>l} X_kr T_lrᵀ
//! discrete:    T_kk X_kl T_llᵀ − X_kl = −C_kl − Σ_{(m,r)≠(k,l), m≥k, r≥l} T_km X_mr T_lrᵀ
//! ```
//!
//! each a Kronecker system of order ≤ 4 solved by Gaussian elimination with complete
//! pivoting (LAPACK `dlasy2`'s scheme). In the discrete case the double sum is formed
//! through `Y_ml = Σ_{r≥l} X_mr T_lrᵀ` so that it stays O(n²) per block column (Barraud's
//! arrangement). The parts of the sums over known blocks are matrix products per block
//! column; the rest are rank-≤2 updates as each block is solved. Then `P = U X Uᵀ`,
//! symmetrised, and one step of iterative refinement: the residual `R` of P in the original
//! coordinates is fed through the same factorisation as a right-hand side, and `P + Δ` is
//! kept only when it lowers ‖R‖_F.
//!
//! **Cost.** About 25n³ flops for the Schur form, 8n³ per transformation pair (`UᵀCU`,
//! `UXUᵀ`) and ≈ n³ for the quasi-triangular solve, so O(n³) time and O(n²) memory;
//! n ≤ [`LYAPUNOV_MAX_STATES`] is enforced because the Schur iteration is unblocked.
//!
//! **Uniqueness.** The eigenvalues (from the diagonal blocks of T) are checked first: the
//! equation is refused as singular when `min |λ_i + λ_j| ≤ 10·n·ε·‖A‖_F` (continuous) or
//! `min |1 − λ_i λ_j| ≤ 10·n·ε·max(1, ‖A‖_F²)` (discrete).
//!
//! # References
//! - R. H. Bartels, G. W. Stewart, "Algorithm 432: Solution of the matrix equation
//!   AX + XB = C", *Communications of the ACM* 15(9), 820–826, 1972.
//! - A. Y. Barraud, "A numerical algorithm to solve AᵀXA − X = Q", *IEEE Transactions on
//!   Automatic Control* 22(5), 883–885, 1977.
//! - G. Kitagawa, "An algorithm for solving the matrix equation X = F X Fᵀ + S",
//!   *International Journal of Control* 25(5), 745–753, 1977.
//! - G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §7.6.3 (Bartels–Stewart)
//!   and §3.5.3 (iterative refinement).
//! - LAPACK 3.12, `dtrsyl`, `dlasy2`; SLICOT `SB03MD`.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};
use num_complex::Complex64;

use crate::error::{check_finite, Result, VerifyError};
use crate::schur::{real_schur, RealSchur};

/// The largest state dimension the Lyapunov solvers accept. The real Schur iteration is
/// unblocked (O(n³), about 25n³ flops): n = 256 takes about 0.1 s and n = 384 about 0.25 s
/// in a release build, so larger problems are refused with [`VerifyError::TooLarge`]
/// rather than left to run for seconds.
pub const LYAPUNOV_MAX_STATES: usize = 384;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Continuous,
    Discrete,
}

/// Solves `A P + P Aᵀ + Q = 0` for symmetric P (Q must be symmetric).
///
/// ```
/// use faer::mat;
/// // A = −2: −4P + 1 = 0.
/// let p = s2c_verify::lyapunov_continuous(mat![[-2.0]].as_ref(), mat![[1.0]].as_ref()).unwrap();
/// assert!((p[(0, 0)] - 0.25).abs() < 1e-15);
/// ```
pub fn lyapunov_continuous(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<Mat<f64>> {
    solve(a, q, Kind::Continuous)
}

/// Solves `A P Aᵀ − P + Q = 0` for symmetric P (Q must be symmetric).
///
/// ```
/// use faer::mat;
/// // A = 0.5: 0.25P − P + 1 = 0.
/// let p = s2c_verify::lyapunov_discrete(mat![[0.5]].as_ref(), mat![[1.0]].as_ref()).unwrap();
/// assert!((p[(0, 0)] - 4.0 / 3.0).abs() < 1e-15);
/// ```
pub fn lyapunov_discrete(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<Mat<f64>> {
    solve(a, q, Kind::Discrete)
}

fn operator(a: MatRef<'_, f64>, p: MatRef<'_, f64>, kind: Kind) -> Mat<f64> {
    match kind {
        Kind::Continuous => a * p + p * a.transpose(),
        Kind::Discrete => a * p * a.transpose() - p,
    }
}

/// `(M + Mᵀ)/2`, exactly symmetric (floating-point addition commutes).
fn symmetrised(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::<f64>::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn solve(a: MatRef<'_, f64>, q: MatRef<'_, f64>, kind: Kind) -> Result<Mat<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(VerifyError::Dimension {
            what: "Lyapunov matrix A",
            expected: (n, n),
            actual: (a.nrows(), a.ncols()),
        });
    }
    if q.nrows() != n || q.ncols() != n {
        return Err(VerifyError::Dimension {
            what: "Lyapunov matrix Q",
            expected: (n, n),
            actual: (q.nrows(), q.ncols()),
        });
    }
    check_finite("Lyapunov matrix A", a)?;
    check_finite("Lyapunov matrix Q", q)?;
    if n > LYAPUNOV_MAX_STATES {
        return Err(VerifyError::TooLarge {
            what: "the Bartels–Stewart Lyapunov solver",
            n,
            max: LYAPUNOV_MAX_STATES,
        });
    }
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let qmax = q.norm_max();
    let tolerance = 1e-10 * qmax;
    let asymmetry = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (q[(i, j)] - q[(j, i)]).abs())
        .fold(0.0, f64::max);
    if asymmetry > tolerance {
        return Err(VerifyError::NotSymmetric {
            what: "Lyapunov matrix Q",
            asymmetry,
            tolerance,
        });
    }
    let q = symmetrised(q);
    let schur = real_schur(a).map_err(|iterations| VerifyError::NoConvergence {
        method: "the real Schur form (Francis QR) of the Lyapunov matrix A",
        iterations,
    })?;
    check_unique(&schur.eigenvalues, a.norm_l2(), kind)?;

    let residual = |p: &Mat<f64>| operator(a, p.as_ref(), kind) + &q;
    let mut p = transformed_solve(&schur, q.as_ref(), kind)?;
    // One step of iterative refinement (Golub–Van Loan §3.5.3): P + Δ with
    // op(Δ) + R = 0, kept only if it lowers the residual.
    let r = residual(&p);
    let rn = r.norm_l2();
    if rn > 0.0 {
        let candidate = &p + transformed_solve(&schur, r.as_ref(), kind)?;
        if residual(&candidate).norm_l2() < rn {
            p = candidate;
        }
    }
    Ok(p)
}

/// Solves `op(P) + Q = 0` through the Schur form: `C = Uᵀ Q U`, the quasi-triangular
/// equation for X, `P = U X Uᵀ` (symmetrised).
fn transformed_solve(schur: &RealSchur, q: MatRef<'_, f64>, kind: Kind) -> Result<Mat<f64>> {
    let u = schur.u.as_ref();
    let c = symmetrised((u.transpose() * q * u).as_ref());
    let x = quasi_triangular(schur, c.as_ref(), kind)?;
    let p = symmetrised((u * x * u.transpose()).as_ref());
    if !p.norm_max().is_finite() {
        return Err(VerifyError::SingularLyapunov {
            equation: label(kind),
            detail: "the solution overflowed (the operator is numerically singular)".into(),
        });
    }
    Ok(p)
}

/// Solves `T X + X Tᵀ + C = 0` or `T X Tᵀ − X + C = 0` for symmetric X, T the
/// quasi-triangular Schur factor, by block columns from the last (module documentation).
fn quasi_triangular(schur: &RealSchur, c: MatRef<'_, f64>, kind: Kind) -> Result<Mat<f64>> {
    let t = schur.t.as_ref();
    let blocks = &schur.blocks;
    let n = t.nrows();
    let mut x = Mat::<f64>::zeros(n, n);
    for (bl, &(l0, q)) in blocks.iter().enumerate().rev() {
        let le = l0 + q;
        let tl = t.submatrix(l0, l0, q, q);
        // Right-hand sides of block column l, rows 0..le, with every known term.
        let mut r = Mat::<f64>::from_fn(le, q, |i, j| -c[(i, l0 + j)]);
        if le < n {
            let x_right = x.submatrix(0, le, n, n - le);
            let t_right = t.submatrix(l0, le, q, n - le).transpose();
            match kind {
                Kind::Continuous => {
                    // − Σ_{r>l} X_kr T_lrᵀ − Σ_{m>l} T_km X_ml
                    matmul(
                        r.as_mut(),
                        Accum::Add,
                        x_right.subrows(0, le),
                        t_right,
                        -1.0,
                        Par::Seq,
                    );
                    matmul(
                        r.as_mut(),
                        Accum::Add,
                        t.submatrix(0, le, le, n - le),
                        x.submatrix(le, l0, n - le, q),
                        -1.0,
                        Par::Seq,
                    );
                }
                Kind::Discrete => {
                    // Y_m = Σ_{r>l} X_mr T_lrᵀ (all m) + X_ml T_llᵀ (m > l), then − T Y.
                    let mut y = Mat::<f64>::zeros(n, q);
                    matmul(y.as_mut(), Accum::Replace, x_right, t_right, 1.0, Par::Seq);
                    matmul(
                        y.as_mut().subrows_mut(le, n - le),
                        Accum::Add,
                        x.submatrix(le, l0, n - le, q),
                        tl.transpose(),
                        1.0,
                        Par::Seq,
                    );
                    matmul(
                        r.as_mut(),
                        Accum::Add,
                        t.subrows(0, le),
                        y.as_ref(),
                        -1.0,
                        Par::Seq,
                    );
                }
            }
        }
        for &(k0, p) in blocks[..=bl].iter().rev() {
            let tk = t.submatrix(k0, k0, p, p);
            let mut z = small_solve(tk, tl, r.submatrix(k0, 0, p, q), kind).ok_or_else(|| {
                VerifyError::SingularLyapunov {
                    equation: label(kind),
                    detail: format!(
                        "the {p}×{q} block equation at Schur blocks ({k0}, {l0}) is not finite"
                    ),
                }
            })?;
            if k0 == l0 && p == 2 {
                // X_ll is symmetric in exact arithmetic.
                let s = 0.5 * (z[0][1] + z[1][0]);
                z[0][1] = s;
                z[1][0] = s;
            }
            for i in 0..p {
                for j in 0..q {
                    x[(k0 + i, l0 + j)] = z[i][j];
                    x[(l0 + j, k0 + i)] = z[i][j];
                }
            }
            if k0 == 0 {
                continue;
            }
            // Rows above block k: − T_{·k} X_kl (continuous) or − T_{·k} X_kl T_llᵀ.
            let mut v = z;
            if kind == Kind::Discrete {
                for (vi, zi) in v.iter_mut().zip(&z).take(p) {
                    for (j, vij) in vi.iter_mut().enumerate().take(q) {
                        *vij = (0..q).map(|b| zi[b] * tl[(j, b)]).sum();
                    }
                }
            }
            for (m, vm) in v.iter().enumerate().take(p) {
                let tcol = &t
                    .col(k0 + m)
                    .try_as_col_major()
                    .expect("owned column")
                    .as_slice()[..k0];
                for (j, &vmj) in vm.iter().enumerate().take(q) {
                    let rcol = &mut r.col_as_slice_mut(j)[..k0];
                    for (ri, ti) in rcol.iter_mut().zip(tcol) {
                        *ri -= ti * vmj;
                    }
                }
            }
        }
    }
    Ok(x)
}

/// The `p × q` block equation (p, q ∈ {1, 2}) `T_k Z + Z T_lᵀ = R` or `T_k Z T_lᵀ − Z = R`
/// as a Kronecker system of order `p q ≤ 4`, solved by Gaussian elimination with complete
/// pivoting; a pivot below `ε·max|M|` is raised to it, as in LAPACK `dlasy2` (the
/// uniqueness test has already passed). `None` if the solution is not finite.
fn small_solve(
    tk: MatRef<'_, f64>,
    tl: MatRef<'_, f64>,
    rhs: MatRef<'_, f64>,
    kind: Kind,
) -> Option<[[f64; 2]; 2]> {
    let (p, q) = (tk.nrows(), tl.nrows());
    let size = p * q;
    let mut m = [[0.0f64; 4]; 4];
    let mut b = [0.0f64; 4];
    // Unknown Z_ij is number i + p j (column-major vec).
    for j in 0..q {
        for i in 0..p {
            let row = i + p * j;
            b[row] = rhs[(i, j)];
            match kind {
                Kind::Continuous => {
                    for a in 0..p {
                        m[row][a + p * j] += tk[(i, a)];
                    }
                    for c in 0..q {
                        m[row][i + p * c] += tl[(j, c)];
                    }
                }
                Kind::Discrete => {
                    for a in 0..p {
                        for c in 0..q {
                            m[row][a + p * c] += tk[(i, a)] * tl[(j, c)];
                        }
                    }
                    m[row][row] -= 1.0;
                }
            }
        }
    }
    let big = m
        .iter()
        .take(size)
        .flat_map(|r| r.iter().take(size))
        .fold(0.0f64, |acc, x| acc.max(x.abs()));
    let smin = (f64::EPSILON * big).max(f64::MIN_POSITIVE);
    let mut perm = [0usize, 1, 2, 3];
    for s in 0..size {
        let (mut pi, mut pj, mut pv) = (s, s, -1.0);
        for (i, row) in m.iter().enumerate().take(size).skip(s) {
            for (j, x) in row.iter().enumerate().take(size).skip(s) {
                if x.abs() > pv {
                    (pi, pj, pv) = (i, j, x.abs());
                }
            }
        }
        m.swap(s, pi);
        b.swap(s, pi);
        for row in m.iter_mut() {
            row.swap(s, pj);
        }
        perm.swap(s, pj);
        if m[s][s].abs() < smin {
            m[s][s] = smin;
        }
        let (top, bottom) = m.split_at_mut(s + 1);
        let pivot = &top[s];
        for (i, row) in bottom.iter_mut().enumerate().take(size - s - 1) {
            let f = row[s] / pivot[s];
            for (x, pv) in row[s..size].iter_mut().zip(&pivot[s..size]) {
                *x -= f * pv;
            }
            b[s + 1 + i] -= f * b[s];
        }
    }
    let mut y = [0.0f64; 4];
    for s in (0..size).rev() {
        let tail: f64 = (s + 1..size).map(|j| m[s][j] * y[j]).sum();
        y[s] = (b[s] - tail) / m[s][s];
    }
    let mut z = [[0.0f64; 2]; 2];
    for s in 0..size {
        let unknown = perm[s];
        let value = y[s];
        if !value.is_finite() {
            return None;
        }
        z[unknown % p][unknown / p] = value;
    }
    Some(z)
}

fn label(kind: Kind) -> &'static str {
    match kind {
        Kind::Continuous => "continuous",
        Kind::Discrete => "discrete",
    }
}

fn check_unique(eig: &[Complex64], norm: f64, kind: Kind) -> Result<()> {
    let n = eig.len();
    let eps = f64::EPSILON * 10.0 * n as f64;
    for (i, li) in eig.iter().enumerate() {
        for lj in &eig[i..] {
            let (value, threshold, what) = match kind {
                Kind::Continuous => ((li + lj).norm(), eps * norm, "λ_i + λ_j"),
                Kind::Discrete => (
                    (1.0 - li * lj).norm(),
                    eps * norm.powi(2).max(1.0),
                    "1 − λ_i λ_j",
                ),
            };
            if value <= threshold {
                return Err(VerifyError::SingularLyapunov {
                    equation: label(kind),
                    detail: format!(
                        "λ_i = {li}, λ_j = {lj}: |{what}| = {value:.3e} ≤ {threshold:.3e}"
                    ),
                });
            }
        }
    }
    Ok(())
}
