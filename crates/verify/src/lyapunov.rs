//! Lyapunov equations, solved exactly by a packed Kronecker (vectorised) linear system.
//!
//! ```text
//! continuous:  A P + P Aᵀ + Q = 0      (unique iff λ_i + λ_j ≠ 0 for all eigenvalues)
//! discrete:    A P Aᵀ − P + Q = 0      (unique iff λ_i λ_j ≠ 1)
//! ```
//!
//! with Q symmetric, so P is symmetric. faer 0.24 exposes no real Schur form publicly
//! (its Schur modules are crate-private), so Bartels–Stewart is not available. Instead the
//! equation is written for the `N = n(n+1)/2` entries `P_kl, k ≤ l`, of the symmetric
//! solution: equation (i, j), i ≤ j, of the continuous case reads
//! `Σ_k A_ik P_kj + Σ_k P_ik A_jk = −Q_ij`, of the discrete case
//! `Σ_{k,l} A_ik P_kl A_jl − P_ij = −Q_ij`. The `N × N` system is solved by LU with
//! partial pivoting and refined twice by iterative refinement on the matrix residual
//! (keeping an iterate only when it lowers the residual). This is exact up to rounding, as
//! Bartels–Stewart is, and costs `O(N³) = O(n⁶/8)` operations and `O(n⁴/4)` memory, which
//! is why `n ≤` [`LYAPUNOV_MAX_STATES`] is enforced (n = 64 takes about a second).
//!
//! Before solving, the eigenvalues of A are checked: the equation is refused as singular
//! when `min |λ_i + λ_j| ≤ 10·n·ε·‖A‖_F` (continuous) or
//! `min |1 − λ_i λ_j| ≤ 10·n·ε·max(1, ‖A‖_F²)` (discrete).
//!
//! # References
//! - R. H. Bartels, G. W. Stewart, "Solution of the matrix equation AX + XB = C",
//!   *Communications of the ACM* 15(9), 1972 (the Schur method this replaces).
//! - G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §7.6.3 (Sylvester
//!   equation and its Kronecker form) and §3.5.3 (iterative refinement).

use faer::prelude::Solve;
use faer::{Mat, MatRef};

use crate::error::{check_finite, Result, VerifyError};
use crate::hinf::eigenvalues;

/// The largest state dimension the dense Kronecker Lyapunov solver accepts.
pub const LYAPUNOV_MAX_STATES: usize = 64;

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

/// Index of `P_kl` (either order) in the packed upper triangle, row by row:
/// `Σ_{r<k} (n − r) + (l − k)` for `k ≤ l`.
fn packed(n: usize, k: usize, l: usize) -> usize {
    let (k, l) = if k <= l { (k, l) } else { (l, k) };
    k * n - k * k.saturating_sub(1) / 2 + (l - k)
}

fn operator(a: MatRef<'_, f64>, p: MatRef<'_, f64>, kind: Kind) -> Mat<f64> {
    match kind {
        Kind::Continuous => a * p + p * a.transpose(),
        Kind::Discrete => a * p * a.transpose() - p,
    }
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
            what: "the dense Kronecker Lyapunov solver",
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
    let q = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
    check_unique(a, kind)?;

    let size = n * (n + 1) / 2;
    let mut m = Mat::<f64>::zeros(size, size);
    for i in 0..n {
        for j in i..n {
            let row = packed(n, i, j);
            match kind {
                Kind::Continuous => {
                    for k in 0..n {
                        m[(row, packed(n, k, j))] += a[(i, k)];
                        m[(row, packed(n, i, k))] += a[(j, k)];
                    }
                }
                Kind::Discrete => {
                    for k in 0..n {
                        let aik = a[(i, k)];
                        if aik == 0.0 {
                            continue;
                        }
                        for l in 0..n {
                            m[(row, packed(n, k, l))] += aik * a[(j, l)];
                        }
                    }
                    m[(row, row)] -= 1.0;
                }
            }
        }
    }
    let lu = m.partial_piv_lu();
    let vech = |x: MatRef<'_, f64>| {
        let mut v = Mat::<f64>::zeros(size, 1);
        for i in 0..n {
            for j in i..n {
                v[(packed(n, i, j), 0)] = -x[(i, j)];
            }
        }
        v
    };
    let unpack = |v: &Mat<f64>| Mat::<f64>::from_fn(n, n, |i, j| v[(packed(n, i, j), 0)]);
    let residual = |p: &Mat<f64>| operator(a, p.as_ref(), kind) + &q;

    let mut p = unpack(&lu.solve(vech(q.as_ref()).as_ref()));
    if !p.norm_max().is_finite() {
        return Err(VerifyError::SingularLyapunov {
            equation: label(kind),
            detail: "the packed Kronecker system is numerically singular".into(),
        });
    }
    let mut r = residual(&p);
    for _ in 0..2 {
        let delta = unpack(&lu.solve(vech(r.as_ref()).as_ref()));
        let candidate = &p + &delta;
        let rc = residual(&candidate);
        if rc.norm_l2() < r.norm_l2() {
            p = candidate;
            r = rc;
        } else {
            break;
        }
    }
    Ok(p)
}

fn label(kind: Kind) -> &'static str {
    match kind {
        Kind::Continuous => "continuous",
        Kind::Discrete => "discrete",
    }
}

fn check_unique(a: MatRef<'_, f64>, kind: Kind) -> Result<()> {
    let n = a.nrows();
    let eig = eigenvalues(a, "eigenvalues of the Lyapunov matrix A")?;
    let norm = a.norm_l2();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_index_is_a_bijection() {
        for n in 1..7 {
            let mut seen = vec![false; n * (n + 1) / 2];
            for k in 0..n {
                for l in k..n {
                    let idx = packed(n, k, l);
                    assert!(!seen[idx]);
                    seen[idx] = true;
                    assert_eq!(idx, packed(n, l, k));
                }
            }
            assert!(seen.iter().all(|&s| s));
        }
    }
}
