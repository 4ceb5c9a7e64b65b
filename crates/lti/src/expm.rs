//! The matrix exponential `e^A = Σ_k A^k / k!` by scaling and squaring.
//!
//! With `η = ‖A‖₁` (the operator 1-norm), the algorithm of Higham (2005) picks the
//! smallest Padé degree `m ∈ {3, 5, 7, 9}` with `η ≤ θ_m`; otherwise it takes `m = 13`
//! and scales, `A ← A / 2^s` with `s = max(0, ⌈log₂(η / θ₁₃)⌉)`. The diagonal `[m/m]`
//! Padé approximant `r_m(A) = q_m(A)⁻¹ p_m(A)`, with `p_m(A) = V + U`, `q_m(A) = V − U`
//! (`U` the odd, `V` the even part), is found by one LU solve
//!
//! ```text
//! (−U + V) X = (U + V),      e^A ≈ X^(2^s)   (s squarings).
//! ```
//!
//! The thresholds `θ_m` bound the backward error by the unit roundoff `2^-53`:
//! θ₃ = 1.496e-2, θ₅ = 2.539e-1, θ₇ = 9.504e-1, θ₉ = 2.098, θ₁₃ = 5.372.
//!
//! [`ExpmWorkspace`] keeps every buffer between calls, so that repeated exponentials of
//! the same size (simulation, ZOH) allocate nothing. [`expm`] is the one-shot form.
//!
//! ```
//! use faer::mat;
//! // exp of the rotation generator [[0, w], [-w, 0]] is the rotation by w.
//! let w = 0.7_f64;
//! let e = s2c_lti::expm(mat![[0.0, w], [-w, 0.0]].as_ref()).unwrap();
//! assert!((e[(0, 0)] - w.cos()).abs() < 1e-14);
//! assert!((e[(0, 1)] - w.sin()).abs() < 1e-14);
//! ```
//!
//! # References
//! - N. J. Higham, "The scaling and squaring method for the matrix exponential
//!   revisited", *SIAM J. Matrix Anal. Appl.* 26(4):1179–1193, 2005 (Algorithm 2.3,
//!   Table 2.3).
//! - N. J. Higham, *Functions of Matrices: Theory and Computation*, SIAM, 2008, §10.3.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};

use crate::error::{LtiError, Result};
use crate::linalg::norm1;
use crate::model::check_finite;

/// θ_m of Higham (2005), Table 2.3, for m = 3, 5, 7, 9, 13.
const THETA_3: f64 = 1.495_585_217_958_292e-2;
const THETA_5: f64 = 2.539_398_330_063_23e-1;
const THETA_7: f64 = 9.504_178_996_162_932e-1;
const THETA_9: f64 = 2.097_847_961_257_068e0;
const THETA_13: f64 = 5.371_920_351_148_152e0;

/// Largest number of squarings: a finite `‖A‖₁ ≤ f64::MAX` needs at most 1022, and
/// beyond about 1100 the scale `2^-s` itself underflows.
const MAX_SQUARINGS: f64 = 1100.0;

/// Padé coefficients b_0..b_m of the [m/m] approximant to e^x (Higham 2005, §2).
const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const B7: [f64; 8] = [
    17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
];
const B9: [f64; 10] = [
    17643225600.0,
    8821612800.0,
    2075673600.0,
    302702400.0,
    30270240.0,
    2162160.0,
    110880.0,
    3960.0,
    90.0,
    1.0,
];
const B13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// Reusable buffers for [`expm_into`] and [`ExpmWorkspace::compute`].
///
/// Buffers are sized for one dimension `n`; a call with another size reallocates once and
/// then keeps the new size.
///
/// ```
/// use faer::{mat, Mat};
/// use s2c_lti::{expm_into, ExpmWorkspace};
/// let mut ws = ExpmWorkspace::new(2);
/// let mut out = Mat::<f64>::zeros(2, 2);
/// for k in 0..3 {
///     let t = 0.1 * k as f64;
///     expm_into(mat![[-t, 0.0], [0.0, -2.0 * t]].as_ref(), out.as_mut(), &mut ws).unwrap();
///     assert!((out[(1, 1)] - (-2.0 * t).exp()).abs() < 1e-15);
/// }
/// ```
pub struct ExpmWorkspace {
    n: usize,
    a: Mat<f64>,
    a2: Mat<f64>,
    a4: Mat<f64>,
    a6: Mat<f64>,
    a8: Mat<f64>,
    t1: Mat<f64>,
    t2: Mat<f64>,
    u: Mat<f64>,
    v: Mat<f64>,
    q: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
}

impl std::fmt::Debug for ExpmWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExpmWorkspace")
            .field("n", &self.n)
            .finish_non_exhaustive()
    }
}

impl ExpmWorkspace {
    /// Buffers for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        let z = || Mat::<f64>::zeros(n, n);
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, n, Par::Seq));
        Self {
            n,
            a: z(),
            a2: z(),
            a4: z(),
            a6: z(),
            a8: z(),
            t1: z(),
            t2: z(),
            u: z(),
            v: z(),
            q: z(),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: MemBuffer::new(req),
        }
    }

    /// The dimension the buffers are sized for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Computes `e^A` into the workspace and returns a view of it (valid until the next
    /// call). Errors: `A` not square, a non-finite entry, or overflow (of `‖A‖₁` or of
    /// the result).
    pub fn compute(&mut self, a: MatRef<'_, f64>) -> Result<MatRef<'_, f64>> {
        if a.nrows() != a.ncols() {
            return Err(LtiError::Dimension {
                matrix: "A",
                expected: (a.nrows(), a.nrows()),
                actual: (a.nrows(), a.ncols()),
            });
        }
        check_finite("A", a)?;
        let n = a.nrows();
        if n != self.n {
            *self = Self::new(n);
        }
        if n == 0 {
            return Ok(self.v.as_ref());
        }
        self.a.copy_from(a);
        let eta = norm1(a);

        // Degree selection (Higham 2005, Algorithm 2.3).
        let (m, s) = if eta <= THETA_3 {
            (3, 0)
        } else if eta <= THETA_5 {
            (5, 0)
        } else if eta <= THETA_7 {
            (7, 0)
        } else if eta <= THETA_9 {
            (9, 0)
        } else {
            // An infinite 1-norm (finite entries whose column sum overflows) would give
            // s = i32::MAX and about 2^31 squarings of a zero matrix. A finite η gives
            // s ≤ 1022; the bound is a second guard against an absurd count.
            if !eta.is_finite() {
                return Err(LtiError::Overflow {
                    operation: "matrix exponential of A (its 1-norm ‖A‖₁ is not representable)",
                });
            }
            let s = (eta / THETA_13).log2().ceil().max(0.0);
            if s > MAX_SQUARINGS {
                return Err(LtiError::Overflow {
                    operation: "matrix exponential of A (too many squarings for ‖A‖₁)",
                });
            }
            (13, s as i32)
        };
        if s > 0 {
            let scale = 2f64.powi(-s);
            scale_in_place(self.a.as_mut(), scale);
        }

        mul(self.a2.as_mut(), self.a.as_ref(), self.a.as_ref());
        if m >= 5 {
            mul(self.a4.as_mut(), self.a2.as_ref(), self.a2.as_ref());
        }
        if m >= 7 {
            mul(self.a6.as_mut(), self.a4.as_ref(), self.a2.as_ref());
        }
        if m == 9 {
            mul(self.a8.as_mut(), self.a4.as_ref(), self.a4.as_ref());
        }

        match m {
            13 => {
                let b = &B13;
                // U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I]
                lincomb(
                    self.t1.as_mut(),
                    &[
                        (b[13], self.a6.as_ref()),
                        (b[11], self.a4.as_ref()),
                        (b[9], self.a2.as_ref()),
                    ],
                    0.0,
                );
                mul(self.t2.as_mut(), self.a6.as_ref(), self.t1.as_ref());
                add_lincomb(
                    self.t2.as_mut(),
                    &[
                        (b[7], self.a6.as_ref()),
                        (b[5], self.a4.as_ref()),
                        (b[3], self.a2.as_ref()),
                    ],
                    b[1],
                );
                mul(self.u.as_mut(), self.a.as_ref(), self.t2.as_ref());
                // V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I
                lincomb(
                    self.t1.as_mut(),
                    &[
                        (b[12], self.a6.as_ref()),
                        (b[10], self.a4.as_ref()),
                        (b[8], self.a2.as_ref()),
                    ],
                    0.0,
                );
                mul(self.v.as_mut(), self.a6.as_ref(), self.t1.as_ref());
                add_lincomb(
                    self.v.as_mut(),
                    &[
                        (b[6], self.a6.as_ref()),
                        (b[4], self.a4.as_ref()),
                        (b[2], self.a2.as_ref()),
                    ],
                    b[0],
                );
            }
            _ => {
                let b: &[f64] = match m {
                    3 => &B3,
                    5 => &B5,
                    7 => &B7,
                    _ => &B9,
                };
                let powers = [
                    self.a2.as_ref(),
                    self.a4.as_ref(),
                    self.a6.as_ref(),
                    self.a8.as_ref(),
                ];
                let half = (m - 1) / 2; // number of non-identity even powers used
                let mut odd: [(f64, MatRef<'_, f64>); 4] = [(0.0, powers[0]); 4];
                let mut even: [(f64, MatRef<'_, f64>); 4] = [(0.0, powers[0]); 4];
                for k in 0..half {
                    odd[k] = (b[2 * k + 3], powers[k]);
                    even[k] = (b[2 * k + 2], powers[k]);
                }
                // U = A (b1 I + b3 A2 + ... + b_m A^(m-1)), V = b0 I + b2 A2 + ... + b_(m-1) A^(m-1)
                lincomb(self.t1.as_mut(), &odd[..half], b[1]);
                mul(self.u.as_mut(), self.a.as_ref(), self.t1.as_ref());
                lincomb(self.v.as_mut(), &even[..half], b[0]);
            }
        }

        // q = V − U, v = V + U; solve q X = v in place (X lands in v).
        for j in 0..n {
            for i in 0..n {
                let (u, v) = (self.u[(i, j)], self.v[(i, j)]);
                self.q[(i, j)] = v - u;
                self.v[(i, j)] = v + u;
            }
        }
        let (_, perm) = factor::lu_in_place::<usize, f64>(
            self.q.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        solve::solve_in_place::<usize, f64, f64>(
            self.q.as_ref(),
            self.q.as_ref(),
            perm,
            self.v.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );

        for _ in 0..s {
            mul(self.t1.as_mut(), self.v.as_ref(), self.v.as_ref());
            std::mem::swap(&mut self.v, &mut self.t1);
        }

        if !crate::linalg::all_finite(self.v.as_ref()) {
            return Err(LtiError::Overflow {
                operation: "matrix exponential of A",
            });
        }
        Ok(self.v.as_ref())
    }
}

/// `e^A` into `out`, reusing `ws` (no allocation when `ws` already has A's size).
///
/// Errors: `A` not square, `out` of another shape, a non-finite entry of `A`, or overflow.
pub fn expm_into(
    a: MatRef<'_, f64>,
    mut out: MatMut<'_, f64>,
    ws: &mut ExpmWorkspace,
) -> Result<()> {
    if out.nrows() != a.nrows() || out.ncols() != a.ncols() {
        return Err(LtiError::Dimension {
            matrix: "out",
            expected: (a.nrows(), a.ncols()),
            actual: (out.nrows(), out.ncols()),
        });
    }
    let e = ws.compute(a)?;
    out.copy_from(e);
    Ok(())
}

/// `e^A` (one-shot; allocates a workspace). See the module docs for the algorithm.
pub fn expm(a: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let mut ws = ExpmWorkspace::new(a.nrows());
    Ok(ws.compute(a)?.to_owned())
}

fn mul(dst: MatMut<'_, f64>, lhs: MatRef<'_, f64>, rhs: MatRef<'_, f64>) {
    matmul(dst, Accum::Replace, lhs, rhs, 1.0, Par::Seq);
}

fn scale_in_place(mut m: MatMut<'_, f64>, k: f64) {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            m[(i, j)] *= k;
        }
    }
}

/// `dst = Σ c_k M_k + diag·I`.
fn lincomb(mut dst: MatMut<'_, f64>, terms: &[(f64, MatRef<'_, f64>)], diag: f64) {
    dst.fill(0.0);
    add_lincomb(dst.as_mut(), terms, diag);
}

/// `dst += Σ c_k M_k + diag·I`.
fn add_lincomb(mut dst: MatMut<'_, f64>, terms: &[(f64, MatRef<'_, f64>)], diag: f64) {
    let n = dst.nrows();
    for j in 0..dst.ncols() {
        for i in 0..n {
            let mut s = dst[(i, j)];
            for (c, m) in terms {
                s += c * m[(i, j)];
            }
            if i == j {
                s += diag;
            }
            dst[(i, j)] = s;
        }
    }
}
