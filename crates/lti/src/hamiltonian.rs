//! The stable invariant subspace of a Hamiltonian matrix by the matrix sign function, and
//! the stabilising solution of the algebraic Riccati equation it encodes.
//!
//! For a real `2n × 2n` Hamiltonian `H = [F, −G; −Q, −Fᵀ]` (G, Q symmetric, of any
//! inertia), the stabilising solution X = Xᵀ of
//!
//! ```text
//! Fᵀ X + X F − X G X + Q = 0,        F − G X Hurwitz,
//! ```
//!
//! exists iff H has no eigenvalue on the imaginary axis and its stable invariant subspace
//! is the graph `range [I; X]`. This module finds that subspace with the Newton iteration
//! for `W = sign(H)` (Roberts 1971; Byers 1987): `Z₀ = H`,
//! `Z_{k+1} = (Z_k/c_k + c_k Z_k⁻¹)/2` with determinant scaling `c_k = |det Z_k|^{1/(2n)}`
//! (dropped once the relative step is below 1e-2). The `−1` eigenspace `ker(W + I)` is the
//! stable subspace; when it is the graph of X, `(W + I)[I; X] = 0`, that is the
//! overdetermined consistent system
//!
//! ```text
//! [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁],
//! ```
//!
//! solved by Householder QR in the least-squares sense and symmetrised. The iteration stops
//! when `‖Z_{k+1} − Z_k‖₁ ≤ tol ‖Z_{k+1}‖₁` or, once the step is below 1e-6, when it no longer
//! halves (rounding level). An (almost) singular `Z_k` (1-norm rcond below 1e-14) means an
//! eigenvalue of H on or next to the imaginary axis; a rank-deficient `[W₁₂; W₂₂ + I]`
//! (σ_min/σ_max ≤ 1e-12) means the stable subspace is not a graph. Each is a typed
//! [`StableSubspaceError`], never a silent answer. One step costs an LU factorisation and an
//! inverse of order 2n, so a solve is O(n³).
//!
//! faer 0.24 has no public ordered real Schur form, which is why the sign function is used
//! rather than the Schur method of Laub (1979). Both the LQ Riccati solver of
//! `s2c-baselines` (`care`) and the H∞ Riccati path of `s2c-lmi` call
//! [`riccati_from_hamiltonian`].
//!
//! ```
//! use faer::mat;
//! // a = 1, g = 1, q = 1: x² − 2x − 1 = 0, stabilising root x = 1 + √2.
//! let h = mat![[1.0, -1.0], [-1.0, -1.0]];
//! let sol = s2c_lti::hamiltonian::riccati_from_hamiltonian(h, &Default::default()).unwrap();
//! assert!((sol.x[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-12);
//! ```
//!
//! # References
//! - J. D. Roberts, "Linear model reduction and solution of the algebraic Riccati equation
//!   by use of the sign function", *Int. J. Control* 32(4), 1980 (report of 1971).
//! - R. Byers, "Solving the algebraic Riccati equation with the matrix sign function",
//!   *Linear Algebra Appl.* 85, 1987.
//! - J. D. Gardiner, A. J. Laub, "A generalization of the matrix-sign-function solution for
//!   algebraic Riccati equations", *Int. J. Control* 44(3), 1986.
//! - A. J. Laub, "A Schur method for solving algebraic Riccati equations", *IEEE Trans.
//!   Automatic Control* 24(6), 1979.
//! - N. J. Higham, *Functions of Matrices*, SIAM, 2008, ch. 5 (sign function, scaling,
//!   stopping).

use faer::linalg::solvers::{DenseSolveCore, SolveLstsq};
use faer::{Mat, MatRef};

use crate::linalg::{norm1, SmallLu, SMALL_INVERSE_MAX};

/// Options of the sign iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignOptions {
    /// Cap on iterations (default 100).
    pub max_iterations: usize,
    /// Relative step at which the iteration stops (default 1e-13).
    pub tol: f64,
}

impl Default for SignOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            tol: 1e-13,
        }
    }
}

/// Why a Hamiltonian has no usable stable graph.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StableSubspaceError {
    /// A sign iterate was (numerically) singular: an eigenvalue of H on or next to the
    /// imaginary axis.
    #[error(
        "the Hamiltonian has an eigenvalue on or next to the imaginary axis \
         (sign iteration {iteration}: rcond {rcond:.3e})"
    )]
    ImaginaryAxis {
        /// The iteration at which it was detected.
        iteration: usize,
        /// The 1-norm reciprocal condition number of the iterate.
        rcond: f64,
    },
    /// `[W₁₂; W₂₂ + I]` is rank deficient: the stable subspace is not a graph.
    #[error(
        "the stable invariant subspace of the Hamiltonian is not the graph of a matrix \
         (sigma_min/sigma_max of [W12; W22 + I] = {ratio:.3e}): an unstabilisable or \
         undetectable mode"
    )]
    NotAGraph {
        /// σ_min/σ_max of `[W₁₂; W₂₂ + I]`.
        ratio: f64,
    },
    /// The sign iteration did not converge.
    #[error(
        "the matrix sign function of the Hamiltonian did not converge in {iterations} iterations"
    )]
    NoConvergence {
        /// The iteration cap reached.
        iterations: usize,
    },
    /// H is not square of even order, or holds a non-finite entry.
    #[error("the Hamiltonian must be square of even order with finite entries, got {rows}x{cols}")]
    BadInput {
        /// Rows of H.
        rows: usize,
        /// Columns of H.
        cols: usize,
    },
}

/// The stabilising solution found by [`riccati_from_hamiltonian`].
#[derive(Debug, Clone, PartialEq)]
pub struct StableGraph {
    /// The symmetric X with `range [I; X]` the stable invariant subspace of H.
    pub x: Mat<f64>,
    /// Sign iterations used.
    pub iterations: usize,
}

/// `sign(H)` by the scaled Newton iteration (module docs); returns it and the iteration
/// count.
pub fn sign_function(
    mut z: Mat<f64>,
    opts: &SignOptions,
) -> Result<(Mat<f64>, usize), StableSubspaceError> {
    let dim = z.nrows();
    if z.ncols() != dim || (0..dim).any(|j| (0..dim).any(|i| !z[(i, j)].is_finite())) {
        return Err(StableSubspaceError::BadInput {
            rows: dim,
            cols: z.ncols(),
        });
    }
    let mut prev = f64::INFINITY;
    let mut scale = true;
    let small = dim <= SMALL_INVERSE_MAX;
    let mut small_lu = SmallLu::default();
    let mut zinv = Mat::<f64>::zeros(dim, dim);
    for it in 1..=opts.max_iterations.max(1) {
        // ln|det Z| from the LU's pivots, NaN when the factorisation broke down.
        let logdet = if small {
            small_lu
                .inverse_into(z.as_ref(), zinv.as_mut())
                .unwrap_or(f64::NAN)
        } else {
            let lu = z.partial_piv_lu();
            zinv = lu.inverse();
            let u = lu.U();
            (0..dim).map(|i| u[(i, i)].abs().ln()).sum()
        };
        let (nz, ni) = (norm1(z.as_ref()), norm1(zinv.as_ref()));
        let rcond = if ni.is_finite() && nz > 0.0 && !logdet.is_nan() {
            1.0 / (nz * ni)
        } else {
            0.0
        };
        // NaN (a non-finite inverse) counts as singular.
        if rcond.is_nan() || rcond < 1e-14 {
            return Err(StableSubspaceError::ImaginaryAxis {
                iteration: it,
                rcond,
            });
        }
        let c = if scale {
            let c = (logdet / dim as f64).exp();
            if c.is_finite() && c > 0.0 {
                c
            } else {
                1.0
            }
        } else {
            1.0
        };
        // Z ← (Z/c + c Z⁻¹)/2 in place, with ‖Z_{k+1} − Z_k‖₁ and ‖Z_{k+1}‖₁ on the way.
        let (mut diff, mut norm) = (0.0_f64, 0.0_f64);
        for j in 0..dim {
            let (mut dj, mut nj) = (0.0, 0.0);
            for i in 0..dim {
                let old = z[(i, j)];
                let new = (0.5 / c) * old + (0.5 * c) * zinv[(i, j)];
                dj += (new - old).abs();
                nj += new.abs();
                z[(i, j)] = new;
            }
            diff = nan_max(diff, dj);
            norm = nan_max(norm, nj);
        }
        let step = diff / norm;
        if !step.is_finite() {
            // The iterate collapsed (Z/c = c Z⁻¹ up to sign: a purely imaginary spectrum).
            return Err(StableSubspaceError::ImaginaryAxis {
                iteration: it,
                rcond: 0.0,
            });
        }
        if step <= opts.tol || (step < 1e-6 && step > 0.5 * prev) {
            return Ok((z, it));
        }
        if step < 1e-2 {
            scale = false;
        }
        prev = step;
    }
    Err(StableSubspaceError::NoConvergence {
        iterations: opts.max_iterations,
    })
}

/// `max(a, b)`, NaN when either is (f64::max would drop it).
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The symmetric X whose graph `range [I; X]` is `ker(W + I)` for `W = sign(H)` of order
/// 2n (module docs).
pub fn graph_of_sign(w: MatRef<'_, f64>) -> Result<Mat<f64>, StableSubspaceError> {
    let n = w.nrows() / 2;
    if w.ncols() != 2 * n || w.nrows() != 2 * n {
        return Err(StableSubspaceError::BadInput {
            rows: w.nrows(),
            cols: w.ncols(),
        });
    }
    let mut lhs = Mat::<f64>::zeros(2 * n, n);
    let mut rhs = Mat::<f64>::zeros(2 * n, n);
    for j in 0..n {
        for i in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            lhs[(i, j)] = w[(i, j + n)];
            lhs[(i + n, j)] = w[(i + n, j + n)] + id;
            rhs[(i, j)] = -(w[(i, j)] + id);
            rhs[(i + n, j)] = -w[(i + n, j)];
        }
    }
    let sv = lhs
        .singular_values()
        .map_err(|_| StableSubspaceError::NotAGraph { ratio: f64::NAN })?;
    let smax = sv.first().copied().unwrap_or(0.0);
    let smin = sv.last().copied().unwrap_or(0.0);
    if !matches!(
        smin.partial_cmp(&(1e-12 * smax)),
        Some(std::cmp::Ordering::Greater)
    ) {
        return Err(StableSubspaceError::NotAGraph {
            ratio: if smax > 0.0 { smin / smax } else { 0.0 },
        });
    }
    let x0 = lhs.qr().solve_lstsq(&rhs);
    Ok(Mat::from_fn(n, n, |i, j| 0.5 * (x0[(i, j)] + x0[(j, i)])))
}

/// The stabilising solution of the Riccati equation of the Hamiltonian `h` (module docs):
/// [`sign_function`], then [`graph_of_sign`].
pub fn riccati_from_hamiltonian(
    h: Mat<f64>,
    opts: &SignOptions,
) -> Result<StableGraph, StableSubspaceError> {
    let (w, iterations) = sign_function(h, opts)?;
    Ok(StableGraph {
        x: graph_of_sign(w.as_ref())?,
        iterations,
    })
}

/// The Hamiltonian `[F, −G; −Q, −Fᵀ]` of order 2n from its blocks (G and Q are used as
/// given; the caller symmetrises them).
pub fn hamiltonian(f: MatRef<'_, f64>, g: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Mat<f64> {
    let n = f.nrows();
    let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            h[(i, j)] = f[(i, j)];
            h[(i, j + n)] = -g[(i, j)];
            h[(i + n, j)] = -q[(i, j)];
            h[(i + n, j + n)] = -f[(j, i)];
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    #[test]
    fn an_imaginary_axis_eigenvalue_is_typed() {
        // a = 0, g = 0, q = 0: H = 0 has eigenvalues 0.
        let e = riccati_from_hamiltonian(Mat::zeros(2, 2), &SignOptions::default()).unwrap_err();
        assert!(
            matches!(e, StableSubspaceError::ImaginaryAxis { .. }),
            "{e}"
        );
        // A rotation [0 1; -1 0] (eigenvalues ±j) as an n = 1 Hamiltonian.
        let e = riccati_from_hamiltonian(mat![[0.0, 1.0], [-1.0, 0.0]], &SignOptions::default())
            .unwrap_err();
        assert!(
            matches!(e, StableSubspaceError::ImaginaryAxis { .. }),
            "{e}"
        );
    }

    #[test]
    fn a_stable_subspace_that_is_not_a_graph_is_typed() {
        // F = diag(-1, 1) with G = 0 and Q = 0: the stable subspace of the unstable mode is
        // the costate axis, not a graph over x.
        let f = mat![[-1.0, 0.0], [0.0, 1.0]];
        let z = Mat::<f64>::zeros(2, 2);
        let h = hamiltonian(f.as_ref(), z.as_ref(), z.as_ref());
        let e = riccati_from_hamiltonian(h, &SignOptions::default()).unwrap_err();
        assert!(matches!(e, StableSubspaceError::NotAGraph { .. }), "{e}");
    }
}
