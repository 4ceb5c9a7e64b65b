//! The continuous algebraic Riccati equation (CARE) and its stabilising solution.
//!
//! For `A` (n × n), `B` (n × m), symmetric `Q` (n × n), symmetric positive definite `R`
//! (m × m) and an optional cross weight `S` (n × m, zero when absent), find the symmetric
//! `X` with
//!
//! ```text
//! AᵀX + XA − (XB + S) R⁻¹ (BᵀX + Sᵀ) + Q = 0,     A + B K Hurwitz,  K = −R⁻¹(BᵀX + Sᵀ),
//! ```
//!
//! which is the optimal state feedback `u = K x` for the cost
//! `∫ xᵀQx + 2xᵀSu + uᵀRu dt`. The inputs are checked: shapes, finite entries, `Q` and `R`
//! symmetric (to 1e-10 of their largest entry), `R` positive definite and
//! `Q − S R⁻¹ Sᵀ` positive semidefinite up to `1e-9` of its scale.
//!
//! # Method: the matrix sign function of the Hamiltonian
//!
//! faer 0.24 has no public (let alone ordered) real Schur form, so the stable invariant
//! subspace of the Hamiltonian
//!
//! ```text
//!     ┌ Ã     −G  ┐      Ã = A − B R⁻¹ Sᵀ,   G = B R⁻¹ Bᵀ,   Q̃ = Q − S R⁻¹ Sᵀ,
//! H = │           │
//!     └ −Q̃   −Ãᵀ  ┘
//! ```
//!
//! is found by the matrix sign function instead (Roberts 1971; Byers 1987): the Newton
//! iteration `Z₀ = H`, `Z_{k+1} = (Z_k/c_k + c_k Z_k⁻¹)/2` with determinant scaling
//! `c_k = |det Z_k|^{1/(2n)}` (dropped once the relative step is below 1e-2) converges to
//! `W = sign(H)`, whose `−1` eigenspace `ker(W + I)` is the stable subspace. When it is
//! the graph of X, `(W + I)[I; X] = 0`, i.e. the overdetermined, consistent system
//!
//! ```text
//! [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁],
//! ```
//!
//! solved by Householder QR in the least-squares sense and symmetrised. The iteration
//! stops when `‖Z_{k+1} − Z_k‖₁ ≤ sign_tol ‖Z_{k+1}‖₁` or, once the step is below 1e-6,
//! when it no longer halves (rounding level). An (almost) singular `Z_k` (1-norm rcond
//! below 1e-14) means an eigenvalue of H on or next to the imaginary axis: no stabilising
//! solution. A rank-deficient `[W₁₂; W₂₂ + I]` means the stable subspace is not a graph
//! (an unstabilisable or undetectable mode). The sign iteration and the graph solve are
//! the shared routine [`s2c_lti::hamiltonian::riccati_from_hamiltonian`], which the H∞
//! Riccati path of `s2c-lmi` uses too.
//!
//! **Refinement and checks.** The sign solution is then refined by Newton steps on the
//! residual (Kleinman's iteration written as a correction, Benner–Byers 1998):
//! `(A + BK)ᵀ ΔX + ΔX (A + BK) = −𝓡(X)`, kept only while they lower the residual (at most
//! `refinement_steps`, and only for n ≤ [`s2c_verify::LYAPUNOV_MAX_STATES`], the size
//! the Lyapunov solver accepts). Finally the relative Frobenius residual
//!
//! ```text
//! res(X) = ‖𝓡(X)‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖(XB + S)R⁻¹(BᵀX + Sᵀ)‖_F + ‖Q‖_F)
//! ```
//!
//! must be at most `max_residual`, and `A + BK` must be Hurwitz; otherwise the solve is an
//! error, never a silent answer.
//!
//! # Second algorithm: Newton–Kleinman
//!
//! [`care_newton_kleinman`] iterates from a stabilising `K₀`: solve
//! `(A + BK_i)ᵀX_i + X_i(A + BK_i) + Q + S K_i + K_iᵀSᵀ + K_iᵀ R K_i = 0`, set
//! `K_{i+1} = −R⁻¹(BᵀX_i + Sᵀ)`, until `‖X_i − X_{i−1}‖_F ≤ tol ‖X_i‖_F` or, below 1e-8,
//! the relative step no longer halves (rounding level). Every iterate
//! is stabilising and X_i decreases monotonically to the stabilising solution
//! (Kleinman 1968). [`bass_gain`] supplies a stabilising `K₀` for a controllable pair
//! (Bass's algorithm). It is independent of the sign method and used to cross-check it.
//!
//! ```
//! use faer::mat;
//! // Scalar: a = 1, b = 1, q = 1, r = 1  →  x = 1 + √2, k = −x.
//! let sol = s2c_baselines::care(
//!     mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(),
//!     mat![[1.0]].as_ref(), None,
//! ).unwrap();
//! assert!((sol.x[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-12);
//! assert!(sol.closed_loop_abscissa < 0.0);
//! ```
//!
//! # References
//! - J. D. Roberts, "Linear model reduction and solution of the algebraic Riccati equation
//!   by use of the sign function", *Int. J. Control* 32(4), 1980 (report of 1971).
//! - R. Byers, "Solving the algebraic Riccati equation with the matrix sign function",
//!   *Linear Algebra Appl.* 85, 1987.
//! - J. D. Gardiner, A. J. Laub, "A generalization of the matrix-sign-function solution for
//!   algebraic Riccati equations", *Int. J. Control* 44(3), 1986.
//! - D. L. Kleinman, "On an iterative technique for Riccati equation computations",
//!   *IEEE Trans. Automatic Control* 13(1), 1968.
//! - P. Benner, R. Byers, "An exact line search method for solving generalized
//!   continuous-time algebraic Riccati equations", *IEEE Trans. Automatic Control* 43(1),
//!   1998 (Newton refinement, residual measure).
//! - R. W. Bass, lecture notes, NASA Langley, 1961, as presented in D. Armstrong, "An
//!   extension of Bass' algorithm for stabilizing linear continuous constant systems",
//!   *IEEE Trans. Automatic Control* 20(1), 1975.
//! - N. J. Higham, *Functions of Matrices*, SIAM, 2008, ch. 5 (sign function, scaling,
//!   stopping).

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};

use crate::error::{BaselineError, Result};
use crate::linalg::{
    check_finite, check_shape, check_symmetric, fro, inverse_rcond, max_abs, min_eigenvalue,
    symmetrise,
};

/// Which algorithm produced a [`CareSolution`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CareMethod {
    /// Matrix sign function of the Hamiltonian, with Newton refinement.
    SignFunction,
    /// Newton–Kleinman from a stabilising initial gain.
    NewtonKleinman,
}

/// Options of [`care_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Cap on sign-function iterations (default 100; at least 1).
    pub max_sign_iterations: usize,
    /// Relative step at which the sign iteration stops (default 1e-13; in (0, 1e-2]).
    pub sign_tol: f64,
    /// Newton refinement steps after the sign solution (default 6; 0 switches it off).
    pub refinement_steps: usize,
    /// Largest accepted relative residual (default 1e-8; in (0, 1)).
    pub max_residual: f64,
}

impl Default for CareOptions {
    fn default() -> Self {
        Self {
            max_sign_iterations: 100,
            sign_tol: 1e-13,
            refinement_steps: 6,
            max_residual: 1e-8,
        }
    }
}

impl CareOptions {
    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<()> {
        if self.max_sign_iterations == 0 {
            return Err(BaselineError::InvalidOption {
                option: "max_sign_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        if !(self.sign_tol > 0.0 && self.sign_tol <= 1e-2) {
            return Err(BaselineError::InvalidOption {
                option: "sign_tol",
                value: self.sign_tol,
                expected: "in (0, 1e-2]",
            });
        }
        check_residual_tol(self.max_residual)
    }
}

fn check_residual_tol(t: f64) -> Result<()> {
    if t > 0.0 && t < 1.0 {
        Ok(())
    } else {
        Err(BaselineError::InvalidOption {
            option: "max_residual",
            value: t,
            expected: "in (0, 1)",
        })
    }
}

/// Options of [`care_newton_kleinman`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonKleinmanOptions {
    /// Cap on iterations (default 100; at least 1).
    pub max_iterations: usize,
    /// Stop when `‖X_i − X_{i−1}‖_F ≤ tol ‖X_i‖_F` (default 1e-13; in (0, 1)).
    pub tol: f64,
    /// Largest accepted relative residual (default 1e-8; in (0, 1)).
    pub max_residual: f64,
}

impl Default for NewtonKleinmanOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            tol: 1e-13,
            max_residual: 1e-8,
        }
    }
}

/// The stabilising solution of a CARE.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// The symmetric stabilising solution X (n × n).
    pub x: Mat<f64>,
    /// The gain `K = −R⁻¹(BᵀX + Sᵀ)` (m × n), so that `u = K x`.
    pub k: Mat<f64>,
    /// The relative Frobenius residual `res(X)` of the module docs.
    pub residual: f64,
    /// `max Re λ(A + B K)` (negative).
    pub closed_loop_abscissa: f64,
    /// The algorithm used.
    pub method: CareMethod,
    /// Sign-function or Newton–Kleinman iterations.
    pub iterations: usize,
    /// Newton refinement steps kept (sign method only).
    pub refinement_steps: usize,
}

/// A validated problem.
struct Problem {
    a: Mat<f64>,
    b: Mat<f64>,
    q: Mat<f64>,
    r: Mat<f64>,
    s: Mat<f64>,
    rinv: Mat<f64>,
}

impl Problem {
    fn new(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        q: MatRef<'_, f64>,
        r: MatRef<'_, f64>,
        s: Option<MatRef<'_, f64>>,
    ) -> Result<Self> {
        let n = a.nrows();
        if n == 0 {
            return Err(BaselineError::Dimension {
                matrix: "A",
                expected: (1, 1),
                actual: (0, a.ncols()),
            });
        }
        check_shape("A", a, n, n)?;
        let m = b.ncols();
        if m == 0 {
            return Err(BaselineError::Dimension {
                matrix: "B",
                expected: (n, 1),
                actual: (b.nrows(), 0),
            });
        }
        check_shape("B", b, n, m)?;
        check_shape("Q", q, n, n)?;
        check_shape("R", r, m, m)?;
        if let Some(s) = s {
            check_shape("S", s, n, m)?;
        }
        check_finite("A", a)?;
        check_finite("B", b)?;
        check_finite("Q", q)?;
        check_finite("R", r)?;
        if let Some(s) = s {
            check_finite("S", s)?;
        }
        let q = check_symmetric("Q", q)?;
        let r = check_symmetric("R", r)?;
        let rmin = min_eigenvalue("R", r.as_ref())?;
        // Positive definite to working precision: R⁻¹ must be computable to a few digits.
        if !(rmin > 1e3 * f64::EPSILON * max_abs(r.as_ref())) {
            return Err(BaselineError::NotPositiveDefinite {
                matrix: "R",
                min_eigenvalue: rmin,
            });
        }
        let llt = r
            .llt(Side::Lower)
            .map_err(|_| BaselineError::NotPositiveDefinite {
                matrix: "R",
                min_eigenvalue: rmin,
            })?;
        let rinv = symmetrise(llt.inverse().as_ref());
        let s = match s {
            Some(s) => s.to_owned(),
            None => Mat::zeros(n, m),
        };
        let p = Self {
            a: a.to_owned(),
            b: b.to_owned(),
            q,
            r,
            s,
            rinv,
        };
        let qt = p.q_tilde();
        let qmin = min_eigenvalue("Q", qt.as_ref())?;
        let scale = max_abs(p.q.as_ref()).max(max_abs((&p.s * &p.rinv * p.s.transpose()).as_ref()));
        let tolerance = 1e-9 * scale;
        if qmin < -tolerance {
            return Err(BaselineError::NotPositiveSemidefinite {
                matrix: if max_abs(p.s.as_ref()) > 0.0 {
                    "Q - S R^-1 S^T"
                } else {
                    "Q"
                },
                min_eigenvalue: qmin,
                tolerance,
            });
        }
        Ok(p)
    }

    fn n(&self) -> usize {
        self.a.nrows()
    }

    fn q_tilde(&self) -> Mat<f64> {
        symmetrise((&self.q - &self.s * &self.rinv * self.s.transpose()).as_ref())
    }

    fn gain(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        -(&self.rinv * (self.b.transpose() * x + self.s.transpose()))
    }

    /// `𝓡(X)` and the relative residual.
    fn residual(&self, x: MatRef<'_, f64>) -> (Mat<f64>, f64) {
        let atx = self.a.transpose() * x;
        let xa = x * &self.a;
        let f = self.b.transpose() * x + self.s.transpose();
        let quad = f.transpose() * &self.rinv * &f;
        let res = symmetrise((&atx + &xa - &quad + &self.q).as_ref());
        let num = fro(res.as_ref());
        let den = fro(atx.as_ref()) + fro(xa.as_ref()) + fro(quad.as_ref()) + fro(self.q.as_ref());
        let rel = if num == 0.0 {
            0.0
        } else if den > 0.0 {
            num / den
        } else {
            f64::INFINITY
        };
        (res, if rel.is_nan() { f64::INFINITY } else { rel })
    }

    fn closed_loop(&self, k: MatRef<'_, f64>) -> Mat<f64> {
        &self.a + &self.b * k
    }
}

fn abscissa(m: MatRef<'_, f64>) -> Result<f64> {
    if !crate::linalg::max_abs(m).is_finite() {
        return Ok(f64::INFINITY);
    }
    Ok(s2c_lti::spectral_abscissa(m)?)
}

/// The stabilising solution of the CARE with default [`CareOptions`] (see the module
/// docs). `s = None` means no cross term.
///
/// Errors: shapes ([`BaselineError::Dimension`]), non-finite entries
/// ([`BaselineError::NonFinite`]), asymmetric `Q`/`R` ([`BaselineError::NotSymmetric`]),
/// `R` not positive definite ([`BaselineError::NotPositiveDefinite`]),
/// `Q − S R⁻¹ Sᵀ` indefinite ([`BaselineError::NotPositiveSemidefinite`]), no stabilising
/// solution ([`BaselineError::NoStabilisingSolution`]), a failed residual check
/// ([`BaselineError::ResidualTooLarge`]) or a sign iteration that does not converge.
pub fn care(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
) -> Result<CareSolution> {
    care_with(a, b, q, r, s, &CareOptions::default())
}

/// [`care`] with explicit options.
pub fn care_with(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    opts: &CareOptions,
) -> Result<CareSolution> {
    opts.validate()?;
    let p = Problem::new(a, b, q, r, s)?;
    let n = p.n();
    let at = &p.a - &p.b * &p.rinv * p.s.transpose();
    let g = symmetrise((&p.b * &p.rinv * p.b.transpose()).as_ref());
    let qt = p.q_tilde();
    let h = s2c_lti::hamiltonian::hamiltonian(at.as_ref(), g.as_ref(), qt.as_ref());
    let sign_opts = s2c_lti::hamiltonian::SignOptions {
        max_iterations: opts.max_sign_iterations,
        tol: opts.sign_tol,
    };
    let graph =
        s2c_lti::hamiltonian::riccati_from_hamiltonian(h, &sign_opts).map_err(stable_error)?;
    let iterations = graph.iterations;
    let x0 = graph.x;
    let mut x = symmetrise(x0.as_ref());
    let (_, mut rel) = p.residual(x.as_ref());
    let mut kept = 0;
    if n <= s2c_verify::LYAPUNOV_MAX_STATES {
        for _ in 0..opts.refinement_steps {
            if rel <= 4.0 * f64::EPSILON {
                break;
            }
            let k = p.gain(x.as_ref());
            let acl = p.closed_loop(k.as_ref());
            if abscissa(acl.as_ref())? >= 0.0 {
                break;
            }
            let (res, _) = p.residual(x.as_ref());
            let Ok(dx) = s2c_verify::lyapunov_continuous(acl.transpose(), res.as_ref()) else {
                break;
            };
            let xn = symmetrise((&x + &dx).as_ref());
            let (_, rn) = p.residual(xn.as_ref());
            if rn < rel {
                x = xn;
                rel = rn;
                kept += 1;
            } else {
                break;
            }
        }
    }
    finish(
        &p,
        x,
        rel,
        opts.max_residual,
        CareMethod::SignFunction,
        iterations,
        kept,
    )
}

fn finish(
    p: &Problem,
    x: Mat<f64>,
    residual: f64,
    max_residual: f64,
    method: CareMethod,
    iterations: usize,
    refinement_steps: usize,
) -> Result<CareSolution> {
    let k = p.gain(x.as_ref());
    let alpha = abscissa(p.closed_loop(k.as_ref()).as_ref())?;
    if !(alpha < 0.0) {
        return Err(BaselineError::NoStabilisingSolution {
            reason: format!(
                "the computed gain leaves A + B K with spectral abscissa {alpha:.6e} >= 0 \
                 (an unstabilisable mode, or one of the Hamiltonian on the imaginary axis)"
            ),
        });
    }
    if !(residual <= max_residual) {
        return Err(BaselineError::ResidualTooLarge {
            residual,
            tolerance: max_residual,
        });
    }
    Ok(CareSolution {
        x,
        k,
        residual,
        closed_loop_abscissa: alpha,
        method,
        iterations,
        refinement_steps,
    })
}

/// The CARE's reading of a failure of the shared sign-function routine.
fn stable_error(e: s2c_lti::hamiltonian::StableSubspaceError) -> BaselineError {
    use s2c_lti::hamiltonian::StableSubspaceError as E;
    match e {
        E::NoConvergence { iterations } => BaselineError::NoConvergence {
            method: "matrix sign function of the Hamiltonian",
            iterations,
        },
        other => BaselineError::NoStabilisingSolution {
            reason: other.to_string(),
        },
    }
}

/// The stabilising solution by Newton–Kleinman from the stabilising gain `k0`
/// (`u = K₀ x`; see the module docs).
///
/// Errors: as [`care`], plus [`BaselineError::InitialGainNotStabilising`] when
/// `A + B K₀` is not Hurwitz and [`BaselineError::NoConvergence`].
pub fn care_newton_kleinman(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    k0: MatRef<'_, f64>,
    opts: &NewtonKleinmanOptions,
) -> Result<CareSolution> {
    if opts.max_iterations == 0 {
        return Err(BaselineError::InvalidOption {
            option: "max_iterations",
            value: 0.0,
            expected: "at least 1",
        });
    }
    if !(opts.tol > 0.0 && opts.tol < 1.0) {
        return Err(BaselineError::InvalidOption {
            option: "tol",
            value: opts.tol,
            expected: "in (0, 1)",
        });
    }
    check_residual_tol(opts.max_residual)?;
    let p = Problem::new(a, b, q, r, s)?;
    check_shape("K0", k0, p.b.ncols(), p.n())?;
    check_finite("K0", k0)?;
    let mut k = k0.to_owned();
    let mut acl = p.closed_loop(k.as_ref());
    let alpha = abscissa(acl.as_ref())?;
    if !(alpha < 0.0) {
        return Err(BaselineError::InitialGainNotStabilising { abscissa: alpha });
    }
    let mut x_prev: Option<Mat<f64>> = None;
    let mut prev_step = f64::INFINITY;
    for it in 1..=opts.max_iterations {
        let sk = &p.s * &k;
        let qk = symmetrise((&p.q + &sk + sk.transpose() + k.transpose() * &p.r * &k).as_ref());
        let x = symmetrise(s2c_verify::lyapunov_continuous(acl.transpose(), qk.as_ref())?.as_ref());
        k = p.gain(x.as_ref());
        acl = p.closed_loop(k.as_ref());
        let alpha = abscissa(acl.as_ref())?;
        if !(alpha < 0.0) {
            // In exact arithmetic every iterate stabilises; from a far start (a huge K₀)
            // rounding can break that.
            return Err(BaselineError::NoStabilisingSolution {
                reason: format!(
                    "Newton-Kleinman iterate {it} lost stability (spectral abscissa \
                     {alpha:.6e}) through rounding; start from a smaller stabilising gain"
                ),
            });
        }
        // Converged at `tol`, or stalled at rounding level: quadratic convergence halves
        // the step at least, so a small step that no longer halves is noise.
        let step = match &x_prev {
            Some(xp) => fro((&x - xp).as_ref()) / fro(x.as_ref()),
            None => f64::INFINITY,
        };
        let done = step <= opts.tol || (step < 1e-8 && step > 0.5 * prev_step);
        prev_step = step;
        if done || (x_prev.is_some() && fro(x.as_ref()) == 0.0) {
            let (_, rel) = p.residual(x.as_ref());
            return finish(
                &p,
                x,
                rel,
                opts.max_residual,
                CareMethod::NewtonKleinman,
                it,
                0,
            );
        }
        // Rounding can stall the last digits: accept a residual at rounding level.
        let (_, rel) = p.residual(x.as_ref());
        if rel <= 4.0 * f64::EPSILON {
            return finish(
                &p,
                x,
                rel,
                opts.max_residual,
                CareMethod::NewtonKleinman,
                it,
                0,
            );
        }
        x_prev = Some(x);
    }
    Err(BaselineError::NoConvergence {
        method: "Newton-Kleinman",
        iterations: opts.max_iterations,
    })
}

/// A stabilising gain for a controllable pair by Bass's algorithm: with
/// `β = 1 + ‖A‖_F`, solve `(A + βI)P + P(A + βI)ᵀ = 2BBᵀ` and set `K = −BᵀP⁻¹`; then
/// every eigenvalue of `A + BK` has real part `−β`.
///
/// Errors: shapes and finiteness, and [`BaselineError::NoStabilisingSolution`] when P is
/// singular to working precision (the pair is not controllable, or nearly so) or the
/// result does not stabilise.
pub fn bass_gain(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = a.nrows();
    check_shape("A", a, n, n)?;
    check_shape("B", b, n, b.ncols())?;
    check_finite("A", a)?;
    check_finite("B", b)?;
    let beta = 1.0 + fro(a);
    let shifted = Mat::<f64>::from_fn(n, n, |i, j| -a[(i, j)] - if i == j { beta } else { 0.0 });
    let q = 2.0 * (b * b.transpose());
    let p = symmetrise(s2c_verify::lyapunov_continuous(shifted.as_ref(), q.as_ref())?.as_ref());
    let (pinv, rcond) = inverse_rcond(p.as_ref(), "Bass's Gramian P")?;
    if !(rcond > 1e-14) {
        return Err(BaselineError::NoStabilisingSolution {
            reason: format!(
                "Bass's Gramian is singular (rcond {rcond:.3e}): (A, B) is not controllable"
            ),
        });
    }
    let k = -(b.transpose() * &pinv);
    let alpha = abscissa((a + b * &k).as_ref())?;
    if !(alpha < 0.0) {
        return Err(BaselineError::NoStabilisingSolution {
            reason: format!("Bass's gain leaves A + B K with spectral abscissa {alpha:.6e}"),
        });
    }
    Ok(k)
}

/// The relative Frobenius residual `res(X)` of the module docs for a given X (inputs
/// checked as in [`care`]; `x` must be n × n and finite).
pub fn care_residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    x: MatRef<'_, f64>,
) -> Result<f64> {
    let p = Problem::new(a, b, q, r, s)?;
    check_shape("X", x, p.n(), p.n())?;
    check_finite("X", x)?;
    Ok(p.residual(x).1)
}
