//! Eigenvalues, stability and frequency response.
//!
//! For a state matrix `A` with eigenvalues `λ_i`:
//!
//! ```text
//! spectral abscissa   α(A) = max_i Re λ_i      continuous-time stable  ⇔ α(A) < 0
//! spectral radius     ρ(A) = max_i |λ_i|       discrete-time stable    ⇔ ρ(A) < 1
//! ```
//!
//! and the transfer matrix of `(A, B, C, D)` at a complex point `s` (or `z` in discrete
//! time, with the same formula):
//!
//! ```text
//! G(s) = C (sI − A)⁻¹ B + D.
//! ```
//!
//! Eigenvalues come from faer's real Schur decomposition (`Mat::eigenvalues`).
//!
//! ```
//! use faer::mat;
//! use s2c_lti::{Complex64, StateSpace, TimeDomain};
//! let sys = StateSpace::new(
//!     mat![[-2.0]], mat![[1.0]], mat![[3.0]], mat![[0.5]], TimeDomain::Continuous,
//! ).unwrap();
//! // G(s) = 3 / (s + 2) + 0.5, so G(0) = 2.
//! let g = sys.evaluate(Complex64::new(0.0, 0.0)).unwrap();
//! assert!((g[(0, 0)].re - 2.0).abs() < 1e-15);
//! assert!(sys.is_stable().unwrap());
//! ```
//!
//! # References
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., 2013, §7.5 (QR
//!   algorithm).
//! - K. Zhou, J. C. Doyle and K. Glover, *Robust and Optimal Control*, 1996, §3 (stability,
//!   transfer matrices).

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::model::{check_finite, Plant, StateSpace, TimeDomain};

/// Eigenvalues of a square real matrix, sorted by decreasing real part and then by
/// decreasing imaginary part (so a conjugate pair appears as `+im` then `−im`).
///
/// Errors: not square ([`LtiError::Dimension`]), a non-finite entry
/// ([`LtiError::NonFinite`]), or the QR iteration failing ([`LtiError::NoConvergence`]).
///
/// ```
/// use faer::mat;
/// let ev = s2c_lti::eigenvalues(mat![[0.0, 1.0], [-1.0, 0.0]].as_ref()).unwrap();
/// assert!((ev[0].im - 1.0).abs() < 1e-15 && (ev[1].im + 1.0).abs() < 1e-15);
/// ```
pub fn eigenvalues(a: MatRef<'_, f64>) -> Result<Vec<Complex64>> {
    if a.nrows() != a.ncols() {
        return Err(LtiError::Dimension {
            matrix: "A",
            expected: (a.nrows(), a.nrows()),
            actual: (a.nrows(), a.ncols()),
        });
    }
    check_finite("A", a)?;
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    let qr = |m: MatRef<'_, f64>| {
        m.eigenvalues().map_err(|_| LtiError::NoConvergence {
            method: "eigenvalue QR iteration",
            iterations: 0,
        })
    };
    let mut ev = qr(a)?;
    // With huge or tiny entries the QR iteration can overflow internally and return
    // wrong finite values (1e308·ones gave 0, 0, 0). There the matrix is scaled by an
    // exact power of two, and the scaled result is used unless the unscaled one is
    // finite and its sum matches the trace (a subnormal entry next to a huge one keeps
    // its value that way; scaling would flush it to zero). An eigenvalue that is not
    // representable after scaling back is an error, never a wrong finite number.
    let big = a.norm_max();
    let k = if big > 0.0 && !(EIG_SAFE_MIN..=EIG_SAFE_MAX).contains(&big) {
        big.log2().floor() as i32
    } else {
        0
    };
    if k != 0 {
        let (k1, k2) = (k / 2, k - k / 2);
        let (f, g) = (2f64.powi(-k1), 2f64.powi(-k2));
        let down = |x: f64| x * f * g;
        let trace: f64 = (0..a.nrows()).map(|i| down(a[(i, i)])).sum();
        let sum: f64 = ev.iter().map(|l| down(l.re)).sum();
        let finite = ev.iter().all(|l| l.re.is_finite() && l.im.is_finite());
        // In scaled units the entries are O(1): a mismatch beyond rounding means the
        // unscaled iteration went wrong.
        let consistent = finite && (sum - trace).abs() <= 1e-8 * (a.nrows() as f64).max(1.0);
        if !consistent {
            let scaled = Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| down(a[(i, j)]));
            let (fu, gu) = (2f64.powi(k1), 2f64.powi(k2));
            ev = qr(scaled.as_ref())?
                .into_iter()
                .map(|l| l * fu * gu)
                .collect();
        }
    }
    if ev.iter().any(|l| !(l.re.is_finite() && l.im.is_finite())) {
        return Err(LtiError::Overflow {
            operation: "the eigenvalues of A",
        });
    }
    ev.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    Ok(ev)
}

/// Outside this range of the largest entry, [`eigenvalues`] rescales the matrix first.
const EIG_SAFE_MIN: f64 = 3.054936363499605e-151; // 2^-500
const EIG_SAFE_MAX: f64 = 3.273390607896142e150; // 2^500

/// Multiples of `n · ε · ‖A‖_F` within which an eigenvalue counts as on the stability
/// boundary ([`stability_tolerance`]).
pub const STABILITY_TOL_FACTOR: f64 = 10.0;

/// The tolerance of every stability decision of this crate: `10 · n · ε · ‖Â‖_F` for an
/// `n × n` matrix A, where Â = D⁻¹ A D is A balanced by an exact diagonal similarity of
/// powers of two (Parlett–Reinsch, as LAPACK's `dgebal` without permutations). That is
/// the size of the rounding error of a backward-stable eigenvalue computation on the
/// balanced matrix, which has A's eigenvalues; balancing keeps a huge off-diagonal
/// coupling (a 1e155 entry of a triangular A with poles at −1) from inflating it. A
/// continuous model is stable when every `Re λ < −tol`, a discrete one when every
/// `|λ| < 1 − tol_d` ([`discrete_stability_tolerance`]). An eigenvalue within the
/// tolerance of the boundary (−3e-35 for a mode at the origin left there by a gain) is
/// marginal, and marginal is not stable.
///
/// ```
/// use faer::mat;
/// let t = s2c_lti::stability_tolerance(mat![[-1.0, 0.0], [0.0, -3e-35]].as_ref());
/// assert!(t > 3e-35 && t < 1e-13);
/// ```
pub fn stability_tolerance(a: MatRef<'_, f64>) -> f64 {
    STABILITY_TOL_FACTOR * a.nrows() as f64 * f64::EPSILON * balanced_norm(a)
}

/// The tolerance `tol_d` of a discrete stability decision, `|λ| < 1 − tol_d`:
/// `10 · n · ε · max(‖Â‖_F, 1)` (see [`stability_tolerance`]).
pub fn discrete_stability_tolerance(a: MatRef<'_, f64>) -> f64 {
    STABILITY_TOL_FACTOR * a.nrows() as f64 * f64::EPSILON * balanced_norm(a).max(1.0)
}

/// ‖D⁻¹ A D‖_F for the Parlett–Reinsch balancing D (radix 2, so exact), at most 64 sweeps,
/// with an isolated row or column matched against its diagonal entry.
fn balanced_norm(a: MatRef<'_, f64>) -> f64 {
    let n = a.nrows();
    let mut m = a.to_owned();
    for _ in 0..64 {
        let mut converged = true;
        for i in 0..n {
            // A zero off-diagonal row or column isolates a_ii (LAPACK permutes it out);
            // here its other side is matched against |a_ii| instead, which shrinks a
            // huge coupling such as the 1e155 of a triangular A.
            let d = m[(i, i)].abs();
            let c: f64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| m[(j, i)].abs())
                .sum::<f64>()
                .max(d);
            let r: f64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| m[(i, j)].abs())
                .sum::<f64>()
                .max(d);
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let s = c + r;
            let (mut f, mut cc) = (1.0_f64, c);
            let mut steps = 0;
            while cc < r / 2.0 && steps < 1000 {
                f *= 2.0;
                cc *= 4.0;
                steps += 1;
            }
            while cc >= r * 2.0 && steps < 2000 {
                f /= 2.0;
                cc /= 4.0;
                steps += 1;
            }
            // Column i times f, row i divided by f: column sum c·f, row sum r/f.
            if (c * f + r / f) < 0.95 * s {
                converged = false;
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    m.norm_l2()
}

/// Whether the eigenvalue `l` of A is stable beyond the tolerance (see
/// [`stability_tolerance`]).
fn is_stable_eigenvalue(l: Complex64, time: TimeDomain, a: MatRef<'_, f64>) -> bool {
    match time {
        TimeDomain::Continuous => l.re < -stability_tolerance(a),
        TimeDomain::Discrete { .. } => l.norm() < 1.0 - discrete_stability_tolerance(a),
    }
}

/// An eigenvalue of A on or beyond the stability boundary (see
/// [`stability_tolerance`]) that the input cannot move: `rank [A − λI, B] < n` by the
/// Popov–Belevitch–Hautus test. No static or dynamic feedback stabilises such a plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UncontrollableMode {
    /// The eigenvalue.
    pub eigenvalue: Complex64,
    /// The numerical rank of `[A − λI, B]` (below `n`).
    pub rank: usize,
    /// The order n of A.
    pub nx: usize,
}

impl std::fmt::Display for UncontrollableMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let l = self.eigenvalue;
        let value = if l.im == 0.0 {
            format!("{:.6e}", l.re)
        } else {
            format!(
                "{:.6e} {} {:.6e}j",
                l.re,
                if l.im < 0.0 { "-" } else { "+" },
                l.im.abs()
            )
        };
        write!(
            f,
            "the eigenvalue {value} of A is not stable and cannot be moved by the input u: rank [A - λI, B] = {} < nx = {} (PBH test)",
            self.rank, self.nx
        )
    }
}

/// The relative singular-value threshold of the PBH rank test: `[A − λI, B]` has rank
/// below n when its smallest of n singular values is at most `PBH_RTOL · ‖[A, B]‖_F`.
pub const PBH_RTOL: f64 = 1e-10;

/// The first eigenvalue of the plant's A (by decreasing instability) that is not stable
/// within [`stability_tolerance`] and not controllable from u by the PBH test, or `None`
/// when the plant is stabilisable by state feedback.
///
/// The rank of the complex `n × (n + nu)` matrix `M = [A − λI, B]` is read from the
/// singular values of its real form `[[Re M, −Im M], [Im M, Re M]]`, which has each
/// singular value of M twice.
///
/// ```
/// use faer::mat;
/// let p = s2c_lti::compleib::plant("NN1").unwrap();
/// assert!(s2c_lti::uncontrollable_unstable_mode(&p).unwrap().is_none());
/// ```
pub fn uncontrollable_unstable_mode(plant: &Plant) -> Result<Option<UncontrollableMode>> {
    let (a, b) = (plant.a(), plant.b());
    let n = a.nrows();
    let nu = b.ncols();
    let scale = (a.norm_l2().powi(2) + b.norm_l2().powi(2)).sqrt();
    for l in eigenvalues(a)? {
        if is_stable_eigenvalue(l, plant.time(), a) || l.im < 0.0 {
            continue;
        }
        let m = Mat::<f64>::from_fn(2 * n, 2 * (n + nu), |i, j| {
            let (bi, ii) = (i / n, i % n);
            let (bj, jj) = (j / (n + nu), j % (n + nu));
            // Re and Im of M[ii, jj].
            let (re, im) = if jj < n {
                (
                    a[(ii, jj)] - if ii == jj { l.re } else { 0.0 },
                    if ii == jj { -l.im } else { 0.0 },
                )
            } else {
                (b[(ii, jj - n)], 0.0)
            };
            match (bi, bj) {
                (0, 0) | (1, 1) => re,
                (0, 1) => -im,
                _ => im,
            }
        });
        let sv = m.singular_values().map_err(|_| LtiError::NoConvergence {
            method: "PBH singular values",
            iterations: 0,
        })?;
        // Sorted non-increasing; each singular value of M appears twice.
        let threshold = PBH_RTOL * scale.max(f64::MIN_POSITIVE);
        let rank = sv.iter().filter(|&&s| s > threshold).count() / 2;
        if rank < n {
            return Ok(Some(UncontrollableMode {
                eigenvalue: l,
                rank,
                nx: n,
            }));
        }
    }
    Ok(None)
}

/// Spectral abscissa `max Re λ(A)` (−∞ for an empty matrix).
pub fn spectral_abscissa(a: MatRef<'_, f64>) -> Result<f64> {
    Ok(abscissa_of(&eigenvalues(a)?))
}

/// Spectral radius `max |λ(A)|` (0 for an empty matrix).
pub fn spectral_radius(a: MatRef<'_, f64>) -> Result<f64> {
    Ok(radius_of(&eigenvalues(a)?))
}

/// The decay rate of `x' = A x` or `x[k+1] = A x[k]` in its time domain: −max Re λ(A)
/// (continuous) or −ln ρ(A) / T (discrete, sample time T), so that ‖x(t)‖ decays like
/// e^(−rate·t) in both. Positive means stable; +∞ for an empty or (discrete) nilpotent A.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{decay_rate, TimeDomain};
/// let a = mat![[-0.5, 1.0], [0.0, -2.0]];
/// assert!((decay_rate(a.as_ref(), TimeDomain::Continuous).unwrap() - 0.5).abs() < 1e-12);
/// let ad = mat![[0.5, 0.0], [0.0, 0.25]];
/// let r = decay_rate(ad.as_ref(), TimeDomain::discrete(0.1).unwrap()).unwrap();
/// assert!((r - 2.0_f64.ln() / 0.1).abs() < 1e-12);
/// ```
pub fn decay_rate(a: MatRef<'_, f64>, time: TimeDomain) -> Result<f64> {
    let ev = eigenvalues(a)?;
    Ok(match time {
        TimeDomain::Continuous => -abscissa_of(&ev),
        TimeDomain::Discrete { ts } => -radius_of(&ev).ln() / ts,
    })
}

fn abscissa_of(ev: &[Complex64]) -> f64 {
    ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

fn radius_of(ev: &[Complex64]) -> f64 {
    ev.iter().map(|l| l.norm()).fold(0.0, f64::max)
}

fn stable_for(time: TimeDomain, a: MatRef<'_, f64>) -> Result<bool> {
    let ev = eigenvalues(a)?;
    Ok(ev.iter().all(|&l| is_stable_eigenvalue(l, time, a)))
}

impl StateSpace {
    /// Poles: the eigenvalues of A (order as in [`eigenvalues`]).
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        eigenvalues(self.a())
    }
    /// `max Re λ(A)`.
    pub fn spectral_abscissa(&self) -> Result<f64> {
        spectral_abscissa(self.a())
    }
    /// `max |λ(A)|`.
    pub fn spectral_radius(&self) -> Result<f64> {
        spectral_radius(self.a())
    }
    /// The decay rate in the model's own time domain ([`decay_rate`]).
    pub fn decay_rate(&self) -> Result<f64> {
        decay_rate(self.a(), self.time())
    }
    /// Stability in the model's own time domain: `max Re λ < −tol` (continuous) or
    /// `ρ(A) < 1 − tol_d` (discrete), with the rounding tolerances of
    /// [`stability_tolerance`]. Marginal cases (on the boundary to working precision) are
    /// unstable.
    pub fn is_stable(&self) -> Result<bool> {
        stable_for(self.time(), self.a())
    }

    /// `G(s) = C (sI − A)⁻¹ B + D` at the complex point `s` (in discrete time the same
    /// formula at `z`).
    ///
    /// Errors with [`LtiError::Singular`] (matrix `"sI - A"` or `"zI - A"`) when `s` is an
    /// eigenvalue of A to working precision, that is when the 1-norm reciprocal condition
    /// number of `sI − A` is below `f64::EPSILON`, and with [`LtiError::NonFinite`]
    /// (matrix `"s"`) for a non-finite point.
    pub fn evaluate(&self, s: Complex64) -> Result<Mat<Complex64>> {
        let name = if self.time().is_continuous() {
            "sI - A"
        } else {
            "zI - A"
        };
        if !(s.re.is_finite() && s.im.is_finite()) {
            return Err(LtiError::NonFinite {
                matrix: "s",
                row: 0,
                col: 0,
                value: if s.re.is_finite() { s.im } else { s.re },
            });
        }
        let (a, b, c, d) = (self.a(), self.b(), self.c(), self.d());
        let n = a.nrows();
        let m = Mat::<Complex64>::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
            diag - Complex64::new(a[(i, j)], 0.0)
        });
        let inv = m.partial_piv_lu().inverse();
        let rcond = complex_rcond(m.as_ref(), inv.as_ref());
        if rcond.is_nan() || rcond < f64::EPSILON {
            return Err(LtiError::Singular {
                matrix: name,
                rcond: if rcond.is_nan() { 0.0 } else { rcond },
            });
        }
        let bc =
            Mat::<Complex64>::from_fn(b.nrows(), b.ncols(), |i, j| Complex64::new(b[(i, j)], 0.0));
        let cc =
            Mat::<Complex64>::from_fn(c.nrows(), c.ncols(), |i, j| Complex64::new(c[(i, j)], 0.0));
        let x = &inv * &bc;
        let mut g = &cc * &x;
        for j in 0..g.ncols() {
            for i in 0..g.nrows() {
                g[(i, j)] += Complex64::new(d[(i, j)], 0.0);
            }
        }
        Ok(g)
    }
}

fn complex_norm1(m: MatRef<'_, Complex64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        let s: f64 = (0..m.nrows()).map(|i| m[(i, j)].norm()).sum();
        if s.is_nan() {
            return f64::NAN;
        }
        best = best.max(s);
    }
    best
}

fn complex_rcond(m: MatRef<'_, Complex64>, inv: MatRef<'_, Complex64>) -> f64 {
    let ni = complex_norm1(inv);
    let nm = complex_norm1(m);
    if !ni.is_finite() || nm == 0.0 {
        return 0.0;
    }
    1.0 / (nm * ni)
}

impl Plant {
    /// Open-loop poles: the eigenvalues of A (order as in [`eigenvalues`]).
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        eigenvalues(self.a())
    }
    /// `max Re λ(A)`.
    pub fn spectral_abscissa(&self) -> Result<f64> {
        spectral_abscissa(self.a())
    }
    /// `max |λ(A)|`.
    pub fn spectral_radius(&self) -> Result<f64> {
        spectral_radius(self.a())
    }
    /// The open-loop decay rate in the plant's own time domain ([`decay_rate`]; negative
    /// for an unstable plant).
    pub fn decay_rate(&self) -> Result<f64> {
        decay_rate(self.a(), self.time())
    }
    /// Open-loop stability in the plant's own time domain (see
    /// [`StateSpace::is_stable`]).
    pub fn is_stable(&self) -> Result<bool> {
        stable_for(self.time(), self.a())
    }
}
