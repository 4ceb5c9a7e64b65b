//! The H∞ norm of a stable state-space model, by Hamiltonian level-set methods.
//!
//! For `G(s) = C (sI − A)⁻¹ B + D` with A Hurwitz (continuous time), or
//! `G(z) = C (zI − A)⁻¹ B + D` with ρ(A) < 1 (discrete time, sample time T),
//!
//! ```text
//! ‖G‖∞ = sup_ω σ_max(G(jω))          (continuous)
//! ‖G‖∞ = sup_θ σ_max(G(e^{jθ}))      (discrete, θ = ωT ∈ [0, π])
//! ```
//!
//! # The Hamiltonian test
//!
//! For γ > σ_max(D) let `R = DᵀD − γ²I` and `S = DDᵀ − γ²I` (both negative definite, so
//! they are factored by Cholesky as `γ²I − DᵀD` and `γ²I − DDᵀ`) and
//!
//! ```text
//!        ┌ A − B R⁻¹DᵀC        −γ B R⁻¹ Bᵀ      ┐
//! H(γ) = │                                      │ .
//!        └ γ Cᵀ S⁻¹ C        −(A − B R⁻¹DᵀC)ᵀ   ┘
//! ```
//!
//! γ is a singular value of G(jω) if and only if jω is an eigenvalue of H(γ)
//! (Boyd, Balakrishnan, Kabamba 1989). σ_max(G(jω)) is continuous and tends to σ_max(D)
//! < γ as ω → ∞, so H(γ) has no imaginary-axis eigenvalue exactly when ‖G‖∞ < γ, and the
//! imaginary eigenvalues of H(γ) bound the frequency intervals on which σ_max > γ.
//!
//! **Near σ_max(D).** As γ ↓ σ_max(D), `γ²I − DᵀD` becomes singular, H(γ) gets entries of
//! size 1/(γ² − σ_max(D)²) and its finite eigenvalues lose all accuracy (a crossing can
//! vanish). When D ≠ 0 and `γ² − σ_max(D)² ≤ 10⁻²·γ²` the crossings are therefore taken
//! from the extended pencil instead, which contains no inverse:
//!
//! ```text
//!     ┌ A    0    B    0  ┐        ┌ I         ┐   unknowns (x, p, u, v):
//! M = │ 0   −Aᵀ   0   −Cᵀ │,   E = │    I      │   λx = Ax + Bu,  λp = −Aᵀp − Cᵀv,
//!     │ C    0    D   −γI │        │      0    │   γv = Cx + Du,  γu = Bᵀp + Dᵀv,
//!     └ 0    Bᵀ  −γI   Dᵀ ┘        └        0  ┘
//! ```
//!
//! whose finite eigenvalues are those of H(γ). Its infinite eigenvalues are deflated by an
//! orthogonal basis Z of the left null space of the last `nu + ny` columns K of M (the
//! trailing columns of the full QR factor of K): the 2n × 2n pencil
//! `(Z [M₁₁; M₂₁], Z [I; 0])` has exactly the finite eigenvalues, computed by faer's QZ.
//!
//! # Methods
//!
//! Both start from the lower bound `γ_lb = max σ_max(G(jω))` over the candidate
//! frequencies ω = 0, ω = ∞ (σ_max(D)), ω = 1 and, for each pole p, its resonant
//! frequency `|p| √(max(1/4, 1 − 2ζ²))`, ζ = |Re p|/|p| (Bruinsma–Steinbuch's starting
//! rule as SLICOT's AB13DD applies it, extended so that a supremum at ∞, as for
//! (s + 1)/(s + 2), is not missed). When an evaluation is expensive (many inputs and
//! outputs) only the most resonant poles are seeds (`pole_candidates`). The best seed is
//! then refined by a local maximisation (the polish below) before the first level test,
//! so that usually a single Hamiltonian eigenvalue problem decides the norm.
//!
//! - [`HinfMethod::TwoStep`] (default; Boyd–Balakrishnan 1990, Bruinsma–Steinbuch 1990):
//!   test `γ = (1 + rel_tol)·γ_lb`; sort the nonnegative imaginary parts ω₁ < … < ω_k of
//!   the imaginary eigenvalues of H(γ), evaluate σ_max at a midpoint of every interval
//!   [ω_i, ω_{i+1}] and take the largest as the new γ_lb. Stop when H(γ) has no imaginary
//!   eigenvalue or no midpoint exceeds γ. Convergence is quadratic. The midpoint is the
//!   geometric mean √(ω_i ω_{i+1}) (the arithmetic one if ω_i = 0), so that a wide interval
//!   such as [1, 10⁴] is not crossed in thousands of linear steps; in discrete time it is
//!   the midpoint of the arc, (θ_i + θ_{i+1})/2. Any point of the interval keeps the method
//!   correct; near the peak the intervals are narrow and all midpoints coincide.
//! - [`HinfMethod::Bisection`] (Boyd–Balakrishnan–Kabamba 1989): from `lo = γ_lb`, double
//!   `hi` until the test fails, then bisect `[lo, hi]` until `hi − lo ≤ rel_tol·lo`. A level
//!   counts as "below the norm" only when a midpoint between its crossing frequencies
//!   has σ_max > γ, a certificate by evaluation (a spurious eigenvalue near the axis can
//!   then never raise `lo`). Convergence is linear, one bit per iteration.
//!
//! In both methods the returned `value` is σ_max(G) at the returned `peak_frequency`, the
//! largest value actually evaluated: it is a lower bound, and the last level test shows
//! `value ≤ ‖G‖∞ ≤ value·(1 + rel_tol)`. On small systems (up to 8 states, or 32 with few
//! inputs and outputs) that one value is evaluated once more by a dense LU of `zI − A`
//! with one step of iterative refinement (`crate::freq::refined_sigma_max`), whose error
//! does not grow with the orthogonal reduction's ε‖A‖: on a graded loop (entries of 1e7,
//! eigenvalues −2 to −29) the Hessenberg evaluation was 2.1e-9 high, the refined one is
//! within 2e-10 of the value in 60-digit arithmetic.
//!
//! **Imaginary-axis tolerance.** An eigenvalue λ of H(γ) is taken as imaginary when
//! `|Re λ| ≤ imag_tol · max(|λ|, ‖A‖_F)` (default `imag_tol = 1e-6`). The test is generous
//! on purpose: a spurious crossing only adds a midpoint evaluation, which cannot raise the
//! bound wrongly, whereas a missed crossing could stop the iteration early.
//!
//! **Discrete time** uses the bilinear (Cayley) map `s = (z − 1)/(z + 1)`, which maps the
//! unit circle onto the imaginary axis and the open unit disc onto the open left half
//! plane, so it preserves the H∞ norm exactly. With `M = (I + A)⁻¹` (invertible because
//! ρ(A) < 1) the continuous image is `A_c = (A − I)M`, `B_c = √2 M B`, `C_c = √2 C M`,
//! `D_c = D − C M B` (docs/method.md §3 with T = 2), and `G_c(jν) = G(e^{jθ})` for
//! `ν = tan(θ/2)`. The Hamiltonian test runs on the image; every σ_max is evaluated on the
//! original G at `z = e^{jθ}`, and θ = π (ν = ∞) and θ = 0 are candidates. The returned
//! peak frequency is `θ/T` in rad/s, in `[0, π/T]`.
//!
//! **Graded realisations.** A realisation whose A a diagonal balancing of the states
//! (powers of two, exact) shrinks at least 100 times in ‖A‖_F is replaced by the balanced
//! one before anything else (`balanced_realisation`): the evaluations' rounding grows with
//! ‖A‖, and on a loop graded from 8e-9 to 2.3e7 it made the norm 62 % high.
//!
//! **Eigenvalues.** The poles and the Hamiltonian's eigenvalues come from a
//! Householder–Hessenberg reduction (unblocked below order 96, faer's above) and LAPACK
//! `dlahqr`'s Francis double-shift iteration (`crate::schur`, eigenvalues only: each sweep
//! confined to the active window) up to order 160 (`SMALL_EIG_MAX`), which on the 2n × 2n
//! Hamiltonians of small loops is several times cheaper than faer's general solver and
//! faster up to that order; larger matrices, and the (never observed) case that the
//! iteration does not converge, go to faer. Badly scaled matrices are first rescaled by an
//! exact power of two. The level tests of systems with up to 16 states take H(γ)'s
//! eigenvalues from Van Loan's square-reduced method instead (`crate::square_reduced`):
//! N of order n with eigenvalues λ², so the near-defective quartet ±ε ± iω that H has just
//! above a peak is one conjugate pair there (a 10 × 10 H took 36 Francis sweeps, 23 of them
//! on that quartet). Squaring makes eigenvalues with |λ| ≤ 1e-3·‖H‖ inaccurate; when
//! there is one (for a real λ, one with |λ| ≤ 1e-4·‖H‖: such a λ stays real,
//! `square_reduced::is_trusted`), or when the best frequency so far, next to which the
//! quartet lies, or the slowest pole is itself that small (a peak at ω = 0), the
//! unstructured iteration decides (it used to refine them by inverse iteration, which a
//! review caught losing crossings: the test `a_slow_peak_just_above_a_fast_one_is_not_missed`).
//! A quartet member accepted as imaginary gives the two crossings ω ± |Re λ|, an interval
//! around the coalescing pair, as the unstructured solver's two nearby members do.
//!
//! Before either solver, H(γ)'s blocks are balanced by a diagonal symplectic similarity
//! of powers of two (`square_reduced::symplectic_balance`), exact. A state basis can still
//! make ‖H‖ far larger than its spectrum (a rotated companion form: ‖A‖_F ≈ ω² for poles
//! of modulus ω). When the best frequency so far is above 0 but outside the trusted
//! range, the level test is repeated in the real Schur basis of A (`schur_realisation`,
//! once per norm), whose 2 × 2 blocks the balancing can scale to normal ones; on such a
//! 5-state loop ‖H‖ fell from 4·10⁴ to 5·10², and a slow peak at ω = 0.65 came into range
//! (test `peaks_in_a_rotated_companion_basis_are_not_missed`).
//!
//! **Conventions.** An unstable or marginal model (continuous: some Re λ(A) ≥ −tol;
//! discrete: some |λ(A)| ≥ 1 − tol_d, with the rounding tolerances of
//! `s2c_lti::stability_tolerance`) has `value = +∞` and `peak_frequency = NaN`: the check is on the
//! realisation, so a hidden unstable mode also gives ∞. A model with no inputs or no
//! outputs has norm 0 (peak frequency 0). `peak_frequency` may be `+∞` in continuous time.
//!
//! # References
//! - S. Boyd, V. Balakrishnan, P. Kabamba, "A bisection method for computing the H∞ norm
//!   of a transfer matrix and related problems", *Math. Control Signals Systems* 2, 1989.
//! - S. Boyd, V. Balakrishnan, "A regularity result for the singular values of a transfer
//!   matrix and a quadratically convergent algorithm for computing its L∞-norm",
//!   *Systems & Control Letters* 15, 1990.
//! - N. A. Bruinsma, M. Steinbuch, "A fast algorithm to compute the H∞-norm of a transfer
//!   function matrix", *Systems & Control Letters* 14, 1990.
//! - P. Benner, V. Sima, M. Voigt, "L∞-norm computation for continuous-time descriptor
//!   systems using structured matrix pencils", *IEEE Trans. Automatic Control* 57(1), 2012
//!   (the extended pencil, as used by SLICOT AB13DD).
//! - C. F. Van Loan, "A symplectic method for approximating all the eigenvalues of a
//!   Hamiltonian matrix", *Linear Algebra Appl.* 61, 1984 (the square-reduced method).
//! - LAPACK 3.12, `dlahqr`, `dlarfg`, `dlanv2` (the small-matrix eigenvalue iteration);
//!   G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §7.4–§7.5.
//! - ControlSystems.jl, `hinfnorm` (two-step level-set implementation, read for
//!   comparison).
//! - docs/method.md §3 (bilinear map) and §4 (verification) of this project.

use std::f64::consts::{PI, SQRT_2};

use faer::prelude::Solve;
use faer::{Mat, MatRef};
use num_complex::Complex64;
use s2c_lti::linalg::{cholesky_in_place, cholesky_solve_in_place};
use s2c_lti::{StateSpace, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::error::{Result, VerifyError};
use crate::freq::HessenbergRealisation;
use crate::schur::eigenvalues_only;
use crate::square_reduced::{
    above_floor, balanced_norm, balancing_power, hamiltonian_half_spectrum, symplectic_balance,
    TRUSTED_MIN,
};

/// The level-set algorithm used by [`hinf_norm`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HinfMethod {
    /// Quadratically convergent two-step level-set method (Boyd–Balakrishnan 1990,
    /// Bruinsma–Steinbuch 1990).
    #[default]
    TwoStep,
    /// Hamiltonian bisection (Boyd–Balakrishnan–Kabamba 1989).
    Bisection,
}

/// Options of [`hinf_norm`].
///
/// Serde: every field is optional in JSON and takes its default when missing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HinfNormOptions {
    /// The algorithm (default [`HinfMethod::TwoStep`]).
    pub method: HinfMethod,
    /// Relative tolerance: the result satisfies `value ≤ ‖G‖∞ ≤ value·(1 + rel_tol)`.
    /// Default `1e-9`; must lie in `[1e-14, 0.1]`.
    #[serde(with = "s2c_json::float")]
    pub rel_tol: f64,
    /// Imaginary-axis tolerance: λ counts as imaginary when
    /// `|Re λ| ≤ imag_tol · max(|λ|, ‖A‖_F)`. Default `1e-6`; must lie in `(0, 0.1]`.
    #[serde(with = "s2c_json::float")]
    pub imag_tol: f64,
    /// Cap on the number of Hamiltonian eigenvalue problems. Default 200; must be ≥ 1.
    pub max_iterations: usize,
}

impl Default for HinfNormOptions {
    fn default() -> Self {
        Self {
            method: HinfMethod::TwoStep,
            rel_tol: 1e-9,
            imag_tol: 1e-6,
            max_iterations: 200,
        }
    }
}

impl HinfNormOptions {
    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<()> {
        // (1 + rel_tol)·γ must differ from γ well above rounding.
        if !(self.rel_tol.is_finite() && (1e-14..=0.1).contains(&self.rel_tol)) {
            return Err(VerifyError::InvalidOption {
                option: "rel_tol",
                value: self.rel_tol,
                expected: "finite and in [1e-14, 0.1]",
            });
        }
        if !(self.imag_tol.is_finite() && self.imag_tol > 0.0 && self.imag_tol <= 0.1) {
            return Err(VerifyError::InvalidOption {
                option: "imag_tol",
                value: self.imag_tol,
                expected: "finite and in (0, 0.1]",
            });
        }
        if self.max_iterations == 0 {
            return Err(VerifyError::InvalidOption {
                option: "max_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        Ok(())
    }
}

/// The result of [`hinf_norm`].
///
/// In JSON, `value` = +∞ is `"inf"` and `peak_frequency` = +∞ or NaN is `"inf"` or
/// `"nan"` (the `s2c_json` convention), so an unstable model's norm reads back.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct HinfNorm {
    /// ‖G‖∞: `+∞` for an unstable model, 0 without inputs or outputs.
    #[serde(with = "s2c_json::float")]
    pub value: f64,
    /// A frequency ω̂ (rad/s) with σ_max(G(jω̂)) = `value` (discrete: G(e^{jω̂T}),
    /// ω̂ ∈ [0, π/T]). May be `+∞` in continuous time; `NaN` for an unstable model.
    #[serde(with = "s2c_json::float")]
    pub peak_frequency: f64,
    /// Hamiltonian eigenvalue problems solved.
    pub iterations: usize,
    /// The method used.
    pub method: HinfMethod,
}

/// The H∞ norm of `sys` (see the module documentation for the method and conventions).
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// use s2c_verify::{hinf_norm, HinfNormOptions};
/// // (s + 1)/(s + 2) = 1 − 1/(s + 2): the supremum 1 is reached at ω = ∞.
/// let sys = StateSpace::new(mat![[-2.0]], mat![[1.0]], mat![[-1.0]], mat![[1.0]],
///                           TimeDomain::Continuous).unwrap();
/// let h = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
/// assert!((h.value - 1.0).abs() < 1e-12);
/// assert!(h.peak_frequency.is_infinite());
/// ```
pub fn hinf_norm(sys: &StateSpace, opts: &HinfNormOptions) -> Result<HinfNorm> {
    opts.validate()?;
    let scaled = balanced_realisation(sys)?;
    let sys = scaled.as_ref().unwrap_or(sys);
    let method = opts.method;
    if sys.nu() == 0 || sys.ny() == 0 {
        return Ok(HinfNorm {
            value: 0.0,
            peak_frequency: 0.0,
            iterations: 0,
            method,
        });
    }
    let original = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
    // The poles from the Hessenberg form just computed (one reduction instead of two);
    // `eigenvalues` (with its rescaling and faer's solver) where that does not apply.
    let poles = match original.eigenvalues() {
        Some(p) => p,
        None => eigenvalues(sys.a(), "eigenvalues of A")?,
    };
    let unstable = HinfNorm {
        value: f64::INFINITY,
        peak_frequency: f64::NAN,
        iterations: 0,
        method,
    };
    match sys.time() {
        TimeDomain::Continuous => {
            // A NaN pole counts as unstable, never as stable; a pole within rounding of
            // the axis is marginal, and marginal is unstable (s2c_lti::stability_tolerance).
            let tol = s2c_lti::stability_tolerance(sys.a());
            if poles.iter().any(|p| p.re.is_nan() || p.re >= -tol) {
                return Ok(unstable);
            }
            let eval = |w: f64| {
                if w.is_finite() {
                    original.sigma_max(Complex64::new(0.0, w))
                } else {
                    original.sigma_max_d()
                }
            };
            let mut candidates = vec![0.0, f64::INFINITY, 1.0];
            for p in pole_candidates(&poles, sys.nu(), sys.ny()) {
                candidates.push(resonance_frequency(p));
            }
            let ham = Hamiltonian::new(
                sys.a(),
                sys.b(),
                sys.c(),
                sys.d(),
                opts.imag_tol,
                original.sigma_max_d()?,
            )
            .with_slowest_pole(poles.iter().copied());
            let sampler = Sampler {
                eval: &eval,
                mid: mid_continuous,
            };
            let (value, peak, iterations) = level_set(&ham, &sampler, candidates, &poles, opts)?;
            let at = peak.is_finite().then(|| Complex64::new(0.0, peak));
            Ok(HinfNorm {
                value: refined_value(sys, value, at)?,
                peak_frequency: peak,
                iterations,
                method,
            })
        }
        TimeDomain::Discrete { ts } => {
            let tol = s2c_lti::discrete_stability_tolerance(sys.a());
            if poles
                .iter()
                .any(|p| p.norm().is_nan() || p.norm() >= 1.0 - tol)
            {
                return Ok(unstable);
            }
            let (ac, bc, cc, dc) = bilinear_image(sys.a(), sys.b(), sys.c(), sys.d())?;
            // ν = tan(θ/2) on the image ⇔ z = e^{jθ} on the original.
            let theta_of = |nu: f64| {
                if nu.is_finite() {
                    2.0 * nu.atan()
                } else {
                    PI
                }
            };
            let eval = |nu: f64| {
                if nu.is_finite() {
                    let theta = theta_of(nu);
                    original.sigma_max(Complex64::new(theta.cos(), theta.sin()))
                } else {
                    original.sigma_max(Complex64::new(-1.0, 0.0))
                }
            };
            let image_poles = eigenvalues(ac.as_ref(), "eigenvalues of the bilinear image")?;
            // θ = 0, θ = π, θ = π/2, the poles' angles, and the image poles' rules.
            let mut candidates = vec![0.0, f64::INFINITY, 1.0];
            for p in pole_candidates(&poles, sys.nu(), sys.ny()) {
                let angle = p.im.atan2(p.re);
                candidates.push(if angle < PI {
                    (angle / 2.0).tan()
                } else {
                    f64::INFINITY
                });
            }
            for p in pole_candidates(&image_poles, sys.nu(), sys.ny()) {
                candidates.push(resonance_frequency(p));
            }
            let sigma_dc = crate::freq::sigma_max_of(
                &(0..dc.ncols())
                    .flat_map(|j| (0..dc.nrows()).map(move |i| (i, j)))
                    .map(|(i, j)| Complex64::new(dc[(i, j)], 0.0))
                    .collect::<Vec<_>>(),
                dc.nrows(),
                dc.ncols(),
            )?;
            let ham = Hamiltonian::new(
                ac.as_ref(),
                bc.as_ref(),
                cc.as_ref(),
                dc.as_ref(),
                opts.imag_tol,
                sigma_dc,
            )
            // The image's poles (p − 1)/(p + 1).
            .with_slowest_pole(poles.iter().map(|p| (p - 1.0) / (p + 1.0)));
            let sampler = Sampler {
                eval: &eval,
                mid: mid_arc,
            };
            let (value, nu, iterations) =
                level_set(&ham, &sampler, candidates, &image_poles, opts)?;
            let theta = theta_of(nu);
            let at = theta
                .is_finite()
                .then(|| Complex64::new(theta.cos(), theta.sin()));
            Ok(HinfNorm {
                value: refined_value(sys, value, at)?,
                peak_frequency: theta_of(nu) / ts,
                iterations,
                method,
            })
        }
    }
}

/// `(D⁻¹AD, D⁻¹B, CD, D)` with D diagonal of powers of two, or `None` when D = I: the
/// same transfer function exactly (a power of two scales without rounding), computed
/// with the rounding of its own, smaller ‖A‖.
///
/// Why: the orthogonal Hessenberg reduction behind every evaluation of G(jω) mixes the
/// scales of a graded A, and its error grows like ε‖A‖‖(jωI − A)⁻¹‖. On a review's
/// 12-state loop with entries from 8e-9 to 2.3e7 and poles of modulus 0.5–7 the norm
/// came out 12.088 against 7.48100043988 (mpmath), 62 % high; SLICOT's AB13DD with its
/// own scaling gave 4.32. This is Parlett and Reinsch's balancing of the state indices of
/// the system matrix [A, B; C, 0] (SLICOT TB01ID's idea, MATLAB's `prescale`): index k is
/// scaled by 2^j with the 1-norms c of column k of [A; C] and r of row k of [A, B] (A
/// off the diagonal) becoming c·2^j ≈ r·2^-j, where c + r falls by 5 %.
fn balanced_realisation(sys: &StateSpace) -> Result<Option<StateSpace>> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let (n, nu, ny) = (a.nrows(), b.ncols(), c.nrows());
    let mut power = vec![0i32; n];
    // 2^power[i], kept beside the powers.
    let pow2 = crate::square_reduced::pow2;
    let mut factor = vec![1.0f64; n];
    let mut changed = false;
    for _sweep in 0..BALANCE_SWEEPS {
        let mut moved = false;
        for k in 0..n {
            let f = factor[k];
            let mut col = 0.0;
            let mut row = 0.0;
            for i in 0..n {
                if i != k {
                    col += (a[(i, k)] * factor[i].recip()).abs();
                    row += (a[(k, i)] * factor[i]).abs();
                }
            }
            // c·f and r/f with the diagonal factor f of index k applied at the end (exact).
            let (col, row) = (col * f, row / f);
            let col = col + (0..ny).map(|i| (c[(i, k)] * f).abs()).sum::<f64>();
            let row = row + (0..nu).map(|j| (b[(k, j)] / f).abs()).sum::<f64>();
            if !(col > 0.0 && row > 0.0 && col.is_finite() && row.is_finite()) {
                continue;
            }
            let Some(j) =
                crate::square_reduced::balance_power(col, row, power[k], BALANCE_MAX_POWER)
            else {
                continue;
            };
            power[k] += j;
            factor[k] = pow2(power[k]);
            moved = true;
        }
        changed |= moved;
        if !moved {
            break;
        }
    }
    if !changed {
        return Ok(None);
    }
    // Only a graded A is rescaled: elsewhere the given realisation is kept, with the
    // rounding of the evaluations it had (on the benchmark's loops the balancing shrank
    // ‖A‖_F by at most 2.6×, and on HF2D14's, whose σ_max is flat to 1e-10 over
    // 0 ≤ ω ≤ 1, it moved the best evaluation away from ω = 0 and doubled the time).
    // Squared norms relative to the largest entry, which cannot overflow.
    let big = a.norm_max();
    let inv: Vec<f64> = power.iter().map(|&p| pow2(-p)).collect();
    let (mut given, mut scaled) = (0.0, 0.0);
    for j in 0..n {
        for i in 0..n {
            let x = a[(i, j)] / big;
            given += x * x;
            let y = x * factor[j] * inv[i];
            scaled += y * y;
        }
    }
    if scaled * BALANCE_GAIN * BALANCE_GAIN > given {
        return Ok(None);
    }
    let d = |i: usize| factor[i];
    let ab = Mat::from_fn(n, n, |i, j| a[(i, j)] * (d(j) / d(i)));
    let bb = Mat::from_fn(n, nu, |i, j| b[(i, j)] / d(i));
    let cb = Mat::from_fn(ny, n, |i, j| c[(i, j)] * d(j));
    // Exact unless an entry over- or underflows (a model near the ends of the exponent
    // range): then the realisation as given.
    let exact = |scaled: MatRef<'_, f64>, given: MatRef<'_, f64>| {
        (0..given.ncols()).all(|j| {
            (0..given.nrows()).all(|i| {
                let (x, y) = (scaled[(i, j)], given[(i, j)]);
                x.is_finite()
                    && (x == 0.0) == (y == 0.0)
                    && (y == 0.0 || x.abs() >= f64::MIN_POSITIVE)
            })
        })
    };
    if !(exact(ab.as_ref(), a) && exact(bb.as_ref(), b) && exact(cb.as_ref(), c)) {
        return Ok(None);
    }
    Ok(Some(StateSpace::new(
        ab,
        bb,
        cb,
        sys.d().to_owned(),
        sys.time(),
    )?))
}

/// [`balanced_realisation`] applies only where it shrinks ‖A‖_F at least this many times
/// (the review's graded loop: 1.5·10⁶ times).
const BALANCE_GAIN: f64 = 100.0;

/// Sweeps of [`balanced_realisation`] at most.
const BALANCE_SWEEPS: usize = 12;

/// The largest |power| of a state's factor in [`balanced_realisation`] (entries scale by at
/// most 2^±128).
const BALANCE_MAX_POWER: i32 = 64;

/// The reported value: the level set's best evaluation, re-evaluated at its point `at`
/// by [`crate::freq::refined_sigma_max`] where that is cheap
/// ([`crate::freq::refine_pays`]). The refined value replaces it only when
/// finite and within 1e-6 of it (the two are evaluations of the same σ_max, differing by
/// rounding); otherwise, and at ω = ∞ (G = D, exact), the value stays.
fn refined_value(sys: &StateSpace, value: f64, at: Option<Complex64>) -> Result<f64> {
    let Some(z) = at else {
        return Ok(value);
    };
    let positive = value.is_finite() && value > 0.0;
    if !(positive && crate::freq::refine_pays(sys.nx(), sys.nu(), sys.ny())) {
        return Ok(value);
    }
    Ok(match crate::freq::refined_sigma_max(sys, z)? {
        Some(v) if v.is_finite() && (v - value).abs() <= 1e-6 * value => v,
        _ => value,
    })
}

/// The poles (upper half plane) whose frequencies seed the lower bound: all of them when
/// an evaluation of σ_max is cheap, else the most resonant ones.
///
/// The seeds are held to [`SEED_BUDGET`] Hamiltonian solves' worth of evaluations
/// ([`evaluations_per_solve`]), but never fewer than
/// [`MIN_SEED_POLES`] poles. They are ranked by Bruinsma and Steinbuch's resonance
/// measure |Im p| / (|Re p|·|p|) (a mode b/(s² + 2ζωs + ω²) peaks at b/(2|Re p|·|p|)),
/// real poles last. Any choice keeps the method exact (the level set finds every peak
/// above the bound); a good bound only saves iterations. With nw = nz = nx = 160 the full
/// set cost six times the rest of the computation.
fn pole_candidates(poles: &[Complex64], nu: usize, ny: usize) -> Vec<Complex64> {
    let mut upper: Vec<Complex64> = poles.iter().copied().filter(|p| p.im >= 0.0).collect();
    let budget = (SEED_BUDGET * evaluations_per_solve(poles.len(), nu, ny)).floor();
    let keep = if budget >= upper.len() as f64 {
        upper.len()
    } else {
        (budget as usize).max(MIN_SEED_POLES)
    };
    if keep < upper.len() {
        let resonance = |p: &Complex64| {
            let d = p.re.abs() * p.norm();
            if d > 0.0 {
                p.im.abs() / d
            } else {
                f64::INFINITY
            }
        };
        upper.sort_by(|a, b| resonance(b).total_cmp(&resonance(a)));
        upper.truncate(keep);
    }
    upper
}

/// The frequency at which a pole's mode peaks: `|p| √(max(1/4, 1 − 2ζ²))` with
/// `ζ = |Re p| / |p|` (the resonant peak of `1/(s² + 2ζ|p|s + |p|²)`, clamped for
/// overdamped and real poles, the rule of SLICOT's AB13DD). One seed per pole: the
/// earlier pair |Im p| and |p| cost twice the evaluations for no better bound.
fn resonance_frequency(p: Complex64) -> f64 {
    let r = p.norm();
    if r == 0.0 {
        return 0.0;
    }
    let zeta = p.re.abs() / r;
    r * (1.0 - 2.0 * zeta * zeta).max(0.25).sqrt()
}

/// How many σ_max evaluations cost as much as one eigenvalue solve of the Hamiltonian,
/// by flop counts: an evaluation about `4n²·nu + 4n·nu·ny + 18 m³` (Hessenberg solve, the
/// product with C̃, the Gram matrix and its eigenvalues; m = min(nu, ny)), the solve
/// about 200 n³ (the Francis iteration on order 2n).
fn evaluations_per_solve(n: usize, nu: usize, ny: usize) -> f64 {
    let n = n as f64;
    let (fu, fy) = (nu as f64, ny as f64);
    let m = fu.min(fy);
    let eval = 4.0 * n * n * fu + 4.0 * n * fu * fy + 18.0 * m * m * m + 1.0;
    200.0 * n * n * n / eval
}

/// Hamiltonian solves' worth of σ_max evaluations spent on the pole seeds.
const SEED_BUDGET: f64 = 2.0;

/// The fewest pole seeds [`pole_candidates`] keeps.
const MIN_SEED_POLES: usize = 12;

/// Eigenvalues of a real square matrix: the small-matrix Francis iteration
/// ([`eigenvalues_only`], `crate::schur`) up to order [`SMALL_EIG_MAX`], faer's general
/// (real Schur based) solver above it or when the former does not converge.
///
/// A matrix whose largest entry lies outside `[2^-500, 2^500]` is first scaled by a power
/// of two (exact), so that neither solver overflows or underflows internally, and the
/// eigenvalues are scaled back. A non-finite eigenvalue (one that is not representable,
/// or an overflow inside either solver) is never returned: the small solver's result then
/// goes to faer, and faer's to a [`VerifyError::Numerical`] error, because a NaN pole
/// would pass every `Re λ ≥ 0` instability test.
pub(crate) fn eigenvalues(a: MatRef<'_, f64>, operation: &'static str) -> Result<Vec<Complex64>> {
    let big = a.norm_max();
    let k = if big.is_finite() && big > 0.0 && !(EIG_SAFE_MIN..=EIG_SAFE_MAX).contains(&big) {
        big.log2().floor() as i32
    } else {
        0
    };
    // 2^k in two factors, each representable for any |k| ≤ 1074.
    let (k1, k2) = (k / 2, k - k / 2);
    let scaled;
    let a = if k == 0 {
        a
    } else {
        let f = 2f64.powi(-k1);
        let g = 2f64.powi(-k2);
        scaled = Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * f * g);
        scaled.as_ref()
    };
    let unscale = |ev: Vec<Complex64>| -> Vec<Complex64> {
        if k == 0 {
            return ev;
        }
        let (f, g) = (2f64.powi(k1), 2f64.powi(k2));
        ev.into_iter().map(|l| l * f * g).collect()
    };
    let finite = |ev: &[Complex64]| ev.iter().all(|l| l.re.is_finite() && l.im.is_finite());
    if a.nrows() <= SMALL_EIG_MAX {
        if let Some(ev) = eigenvalues_only(a) {
            let ev = unscale(ev);
            if finite(&ev) {
                return Ok(ev);
            }
        }
    }
    let ev = unscale(faer_eigenvalues(a).map_err(|e| VerifyError::Numerical {
        operation,
        reason: format!("{e:?}"),
    })?);
    if !finite(&ev) {
        return Err(VerifyError::Numerical {
            operation,
            reason: "an eigenvalue is not finite (not representable, or overflow)".into(),
        });
    }
    Ok(ev)
}

/// faer's eigenvalues (Hessenberg reduction, multishift QR with aggressive early
/// deflation), sequential, with the AED "nibble" threshold at 80 % instead of faer's 50 %:
/// a sweep is skipped when the deflation window deflated that share. On Hamiltonians of
/// order 320 and 632 (lightly damped loops) that was 6–9 % faster, on dense random
/// matrices 2–6 %, measured on the machine of docs/benchmarks.md.
fn faer_eigenvalues(
    a: MatRef<'_, f64>,
) -> std::result::Result<Vec<Complex64>, faer::linalg::evd::EvdError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
    let n = a.nrows();
    let mut params: EvdParams = faer::Auto::<f64>::auto();
    params.schur.nibble_threshold = 80;
    let mut re = faer::diag::Diag::<f64>::zeros(n);
    let mut im = faer::diag::Diag::<f64>::zeros(n);
    let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        faer::Par::Seq,
        params.into(),
    ));
    evd::evd_real(
        a,
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        faer::Par::Seq,
        MemStack::new(&mut mem),
        params.into(),
    )?;
    Ok(re
        .column_vector()
        .iter()
        .zip(im.column_vector().iter())
        .map(|(&r, &i)| Complex64::new(r, i))
        .collect())
}

/// Outside this range of the largest entry, [`eigenvalues`] rescales the matrix first.
pub(crate) const EIG_SAFE_MIN: f64 = 3.054936363499605e-151; // 2^-500
pub(crate) const EIG_SAFE_MAX: f64 = 3.273390607896142e150; // 2^500

/// Above this order [`eigenvalues`] hands the matrix to faer's multishift QR; at or below
/// it the unblocked Francis iteration of [`eigenvalues_only`] is used, whose fixed costs
/// are far lower (faer's `lahqr` builds each 3-element reflector through its general SIMD
/// Householder kernel). Measured on the 2-vCPU machine of docs/benchmarks.md: the
/// Francis iteration is faster up to order 128 (a 64-state loop's Hamiltonian: its norm
/// in 3.8 ms against 5.4 ms), faer's from order 320 (0.25 s against 0.33 s at 316 states).
pub(crate) const SMALL_EIG_MAX: usize = 160;

/// The largest n for which the level tests take the Hamiltonian's eigenvalues from Van
/// Loan's square-reduced method (`crate::square_reduced`), order n instead of 2n. At
/// n = 64 it was no faster than the unstructured iteration (modal family: 1.12× against
/// 1.08× AB13DD), and wide spectra put more pairs below its trusted range there.
const SQUARE_REDUCED_MAX: usize = 16;

/// The continuous image `(A_c, B_c, C_c, D_c)` of a discrete model under
/// `s = (z − 1)/(z + 1)`.
type Realisation = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

fn bilinear_image(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
) -> Result<Realisation> {
    let n = a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let i_plus_a = &eye + a;
    let m = i_plus_a.partial_piv_lu().solve(&eye);
    if m.as_ref().norm_max().is_nan() || !m.as_ref().norm_max().is_finite() {
        return Err(VerifyError::Numerical {
            operation: "bilinear image (I + A)⁻¹",
            reason: "I + A is singular".into(),
        });
    }
    let ac = (a - &eye) * &m;
    let mb = &m * b;
    let cm = c * &m;
    let dc = d - c * &mb;
    let bc = mb * faer::Scale(SQRT_2);
    let cc = cm * faer::Scale(SQRT_2);
    Ok((ac, bc, cc, dc))
}

/// Below this value of `(γ² − σ_max(D)²)/γ²` the crossings come from the extended pencil
/// instead of the explicit Hamiltonian.
const PENCIL_SWITCH: f64 = 1e-2;

/// Data of the Hamiltonian H(γ) that does not depend on γ.
struct Hamiltonian<'a> {
    a: MatRef<'a, f64>,
    b: MatRef<'a, f64>,
    c: MatRef<'a, f64>,
    d: MatRef<'a, f64>,
    d_is_zero: bool,
    /// A, B, C, D column-major, for [`Self::blocks`].
    cols: [Vec<f64>; 4],
    /// σ_max(D).
    sigma_d: f64,
    /// ‖A‖_F, the absolute floor of the imaginary-axis test.
    scale: f64,
    /// The smallest |p| of A's real poles and of its complex ones: where either is below
    /// the square-reduced method's trusted range (`square_reduced::above_floor`), so
    /// usually is an eigenvalue of H(γ), that method is not tried (it would decline after
    /// its reduction).
    slowest_pole: [f64; 2],
    imag_tol: f64,
    /// The Schur realisation `(T, UᵀB, CU)` (column-major), computed when first needed
    /// (see [`schur_realisation`]); `None` inside when it does not apply.
    schur: std::cell::OnceCell<Option<[Vec<f64>; 3]>>,
}

impl<'a> Hamiltonian<'a> {
    fn new(
        a: MatRef<'a, f64>,
        b: MatRef<'a, f64>,
        c: MatRef<'a, f64>,
        d: MatRef<'a, f64>,
        imag_tol: f64,
        sigma_d: f64,
    ) -> Self {
        Self {
            a,
            b,
            c,
            d,
            d_is_zero: d.norm_max() == 0.0,
            cols: [a, b, c, d].map(column_major),
            sigma_d,
            scale: a.norm_l2(),
            slowest_pole: [f64::INFINITY; 2],
            imag_tol,
            schur: std::cell::OnceCell::new(),
        }
    }

    /// Records the smallest |pole| of A, real and complex (see the field).
    fn with_slowest_pole(mut self, poles: impl Iterator<Item = Complex64>) -> Self {
        for p in poles {
            let k = usize::from(p.im != 0.0);
            self.slowest_pole[k] = self.slowest_pole[k].min(p.norm());
        }
        self
    }

    /// Whether a pole of A is below the square-reduced method's trusted range for an H of
    /// that size.
    fn slow_pole(&self, size: f64) -> bool {
        let [real, complex] = self.slowest_pole;
        !(above_floor(Complex64::new(real, 0.0), size)
            && above_floor(Complex64::new(0.0, complex), size))
    }

    /// H(γ) for γ > σ_max(D).
    #[cfg(test)]
    fn matrix(&self, gamma: f64) -> Result<Mat<f64>> {
        Ok(self.matrix_of(&self.blocks(gamma)?))
    }

    /// H(γ) assembled from its blocks.
    ///
    /// Balanced as `diag(tI, I)⁻¹ H diag(tI, I) = [A_r, G/t; tQ, −A_rᵀ]` with t a power of
    /// two near √(‖G‖/‖Q‖), an exact similarity: with B·100 and C/100 (the same transfer
    /// function) the unbalanced H gave a norm 5e-9 low (test
    /// `a_slow_peak_just_above_a_fast_one_is_not_missed`).
    fn matrix_of(&self, Blocks { ar, g, q }: &Blocks) -> Mat<f64> {
        let n = self.a.nrows();
        let t = balancing_power(g, q);
        let (gs, qs) = (2f64.powi(-t), 2f64.powi(t));
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => ar[i + j * n],
            (true, false) => g[i + (j - n) * n] * gs,
            (false, true) => q[i - n + j * n] * qs,
            (false, false) => -ar[j - n + (i - n) * n],
        })
    }

    /// The blocks of H(γ) = [A_r, G; Q, −A_rᵀ] for γ > σ_max(D), with
    ///
    /// ```text
    /// A_r = A + B W⁻¹DᵀC,  G = γ B W⁻¹ Bᵀ,  Q = −γ Cᵀ V⁻¹ C,
    /// W = γ²I − DᵀD,  V = γ²I − DDᵀ   (R = −W, S = −V in the module docs),
    /// ```
    ///
    /// by small Cholesky factorisations of W and V (these run once or twice per norm, where
    /// faer's general products and solves cost more than the eigenvalues). G and Q are
    /// symmetrised.
    fn blocks(&self, gamma: f64) -> Result<Blocks> {
        let [a, b, c, _] = &self.cols;
        self.blocks_from([a, b, c], gamma)
    }

    /// [`Self::blocks`] for another realisation `(A, B, C)` (column-major) of the same
    /// state dimension with the same D.
    fn blocks_from(&self, [a, b, c]: [&Vec<f64>; 3], gamma: f64) -> Result<Blocks> {
        let d = &self.cols[3];
        let (n, nu, ny) = (self.a.nrows(), self.b.ncols(), self.c.nrows());
        let mut ar = a.clone();
        let mut g = vec![0.0; n * n];
        let mut q = vec![0.0; n * n];
        if self.d_is_zero {
            for j in 0..n {
                for i in 0..=j {
                    let bb: f64 = (0..nu).map(|k| b[i + k * n] * b[j + k * n]).sum();
                    let cc: f64 = (0..ny).map(|k| c[k + i * ny] * c[k + j * ny]).sum();
                    (g[i + j * n], g[j + i * n]) = (bb / gamma, bb / gamma);
                    (q[i + j * n], q[j + i * n]) = (-cc / gamma, -cc / gamma);
                }
            }
            return Ok(Blocks { ar, g, q });
        }
        let g2 = gamma * gamma;
        let eye = |i: usize, j: usize| if i == j { g2 } else { 0.0 };
        let mut w: Vec<f64> = (0..nu * nu)
            .map(|t| {
                let (i, j) = (t % nu, t / nu);
                eye(i, j) - (0..ny).map(|k| d[k + i * ny] * d[k + j * ny]).sum::<f64>()
            })
            .collect();
        let mut v: Vec<f64> = (0..ny * ny)
            .map(|t| {
                let (i, j) = (t % ny, t / ny);
                eye(i, j) - (0..nu).map(|k| d[i + k * ny] * d[j + k * ny]).sum::<f64>()
            })
            .collect();
        let not_pd = |operation: &'static str| VerifyError::Numerical {
            operation,
            reason: "not positive definite (γ is not above σ_max(D) in floating point)".into(),
        };
        if !cholesky_in_place(&mut w, nu) {
            return Err(not_pd("Cholesky of γ²I − DᵀD"));
        }
        if !cholesky_in_place(&mut v, ny) {
            return Err(not_pd("Cholesky of γ²I − DDᵀ"));
        }
        // X₁ = W⁻¹DᵀC and X₂ = W⁻¹Bᵀ (nu × n), Y = V⁻¹C (ny × n).
        let mut x1: Vec<f64> = (0..nu * n)
            .map(|t| {
                let (i, j) = (t % nu, t / nu);
                (0..ny).map(|k| d[k + i * ny] * c[k + j * ny]).sum()
            })
            .collect();
        let mut x2: Vec<f64> = (0..nu * n).map(|t| b[t / nu + (t % nu) * n]).collect();
        let mut y = c.clone();
        cholesky_solve_in_place(&w, nu, &mut x1);
        cholesky_solve_in_place(&w, nu, &mut x2);
        cholesky_solve_in_place(&v, ny, &mut y);
        for j in 0..n {
            for i in 0..n {
                ar[i + j * n] += (0..nu).map(|k| b[i + k * n] * x1[k + j * nu]).sum::<f64>();
            }
            for i in 0..=j {
                let bx = |i: usize, j: usize| -> f64 {
                    (0..nu).map(|k| b[i + k * n] * x2[k + j * nu]).sum()
                };
                let cy = |i: usize, j: usize| -> f64 {
                    (0..ny).map(|k| c[k + i * ny] * y[k + j * ny]).sum()
                };
                let gij = 0.5 * gamma * (bx(i, j) + bx(j, i));
                let qij = -0.5 * gamma * (cy(i, j) + cy(j, i));
                (g[i + j * n], g[j + i * n]) = (gij, gij);
                (q[i + j * n], q[j + i * n]) = (qij, qij);
            }
        }
        Ok(Blocks { ar, g, q })
    }

    /// The finite eigenvalues of H(γ) from the extended pencil, without inverting
    /// `γ²I − DᵀD` (see the module docs).
    fn pencil_eigenvalues(&self, gamma: f64) -> Result<Vec<Complex64>> {
        let (a, b, c, d) = (self.a, self.b, self.c, self.d);
        let n = a.nrows();
        let (nu, ny) = (b.ncols(), c.nrows());
        let p = nu + ny;
        let big = 2 * n + p;
        // Rows (x, p, v-equation, u-equation), columns (x, p, u, v).
        let m = Mat::<f64>::from_fn(big, big, |i, j| {
            let (r, s) = (block_of(i, n, ny), block_of(j, n, nu));
            match (r, s) {
                ((0, i), (0, j)) => a[(i, j)],
                ((1, i), (1, j)) => -a[(j, i)],
                ((0, i), (2, j)) => b[(i, j)],
                ((1, i), (3, j)) => -c[(j, i)],
                ((2, i), (0, j)) => c[(i, j)],
                ((2, i), (2, j)) => d[(i, j)],
                ((2, i), (3, j)) if i == j => -gamma,
                ((3, i), (1, j)) => b[(j, i)],
                ((3, i), (2, j)) if i == j => -gamma,
                ((3, i), (3, j)) => d[(j, i)],
                _ => 0.0,
            }
        });
        // Z: an orthonormal basis of the left null space of the last p columns K, from the
        // full QR factor of K (columns p.. of Q are orthogonal to range K).
        let k = m.as_ref().submatrix(0, 2 * n, big, p);
        let q = k.qr().compute_Q();
        let z = q.as_ref().submatrix(0, p, big, 2 * n).transpose();
        let mut e = z.submatrix(0, 0, 2 * n, 2 * n).to_owned();
        let mut h = z * m.as_ref().submatrix(0, 0, big, 2 * n);
        generalized_eigenvalues(h.as_mut(), e.as_mut())
    }

    /// The sorted, deduplicated nonnegative ω with jω an eigenvalue of H(γ).
    /// `near` is a frequency next to which the caller expects a crossing pair, the best
    /// one evaluated so far: below the square-reduced method's trusted range
    /// (`crate::square_reduced::TRUSTED_MIN`·‖H‖) that method is not tried.
    fn crossings(&self, gamma: f64, near: f64) -> Result<Vec<f64>> {
        let eig = if self.use_pencil(gamma) {
            self.pencil_eigenvalues(gamma)?
        } else {
            let n = self.a.nrows();
            let balanced = |mut blocks: Blocks| {
                let Blocks { ar, g, q } = &mut blocks;
                symplectic_balance(ar, g, q, n);
                let size = balanced_norm(ar, g, q);
                (blocks, size)
            };
            let (mut blocks, mut size) = balanced(self.blocks(gamma)?);
            // A NaN `near` (no hint) does not rule the method out.
            let below_trusted = |size: f64| near < TRUSTED_MIN * size || self.slow_pole(size);
            if n <= SQUARE_REDUCED_MAX {
                let mut tried = !below_trusted(size);
                // A peak at ω > 0 below the trusted range may be inside it in the Schur
                // basis, whose balanced H can be far smaller (see `schur_realisation`).
                // Not for a peak at ω = 0: near it H has a pair ±λ → 0 in any basis.
                if !tried && near > 0.0 {
                    if let Some([a, b, c]) = self.schur.get_or_init(|| schur_realisation(self)) {
                        let (other, other_size) = balanced(self.blocks_from([a, b, c], gamma)?);
                        if other_size < size {
                            (blocks, size) = (other, other_size);
                            tried = !below_trusted(size);
                        }
                    }
                }
                if tried {
                    let Blocks { ar, g, q } = &blocks;
                    if let Some(half) = hamiltonian_half_spectrum(ar, g, q, n) {
                        return Ok(self.imaginary_pairs(half));
                    }
                }
            }
            let h = self.matrix_of(&blocks);
            eigenvalues(h.as_ref(), "eigenvalues of the Hamiltonian")?
        };
        Ok(self.imaginary(eig.into_iter()))
    }

    /// [`Self::imaginary`] for one member λ of each pair ±λ. The solver gives the quartet
    /// ±ε ± iω of a crossing pair about to coalesce as exactly conjugate members, which
    /// would collapse to one ω; so an accepted λ off the axis gives the two frequencies
    /// ω ± |Re λ|, an interval around the coalescing pair, as the unstructured solver's two
    /// nearby members would. A real pair gives ω = 0 alone, as there.
    fn imaginary_pairs(&self, half: Vec<Complex64>) -> Vec<f64> {
        let accepted = half
            .into_iter()
            .map(|l| Complex64::new(l.re.abs(), l.im.abs()))
            .filter(|l| l.re <= self.imag_tol * l.norm().max(self.scale));
        let mut w = Vec::new();
        for l in accepted {
            if l.re > 0.0 && l.im > 0.0 {
                w.push((l.im - l.re).max(0.0));
                w.push(l.im + l.re);
            } else {
                w.push(l.im);
            }
        }
        w.sort_by(f64::total_cmp);
        w.dedup();
        w
    }

    /// The sorted, distinct imaginary parts ω ≥ 0 of the eigenvalues taken as imaginary.
    fn imaginary(&self, eig: impl Iterator<Item = Complex64>) -> Vec<f64> {
        let mut w: Vec<f64> = eig
            .filter(|l| l.im >= 0.0 && l.re.abs() <= self.imag_tol * l.norm().max(self.scale))
            .map(|l| l.im)
            .collect();
        w.sort_by(f64::total_cmp);
        w.dedup();
        w
    }

    /// Whether γ is close enough to σ_max(D) for the explicit Hamiltonian to lose accuracy.
    fn use_pencil(&self, gamma: f64) -> bool {
        !self.d_is_zero
            && gamma * gamma - self.sigma_d * self.sigma_d <= PENCIL_SWITCH * gamma * gamma
    }
}

/// The entries of `m` in column-major order.
fn column_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols());
    for j in 0..m.ncols() {
        out.extend(m.col(j).iter());
    }
    out
}

/// The realisation `(T, UᵀB, CU)` of the Hamiltonian's system, with `A = U T Uᵀ` the real
/// Schur form (column-major); `None` when an entry of A is outside the range where the
/// unscaled Schur iteration is safe or the iteration fails.
///
/// Why: a state basis such as a rotated companion form (`[0, 1; −ω², −2ζω]` blocks, ‖A‖_F
/// ≈ ω² with poles of modulus ω) makes ‖H(γ)‖ far larger than its spectrum, and the
/// square-reduced method's trusted range with it. The Schur form is orthogonally similar
/// (backward error ε‖A‖, the order of the Hamiltonian eigenvalue solver's own), and its
/// 2 × 2 blocks `[a, b; c, a]` with |b| ≫ |c| are what the diagonal symplectic balancing
/// then scales to `[a, √|bc|; −√|bc|, a]`. On such a 5-state loop ‖H‖ fell from 4·10⁴ to
/// 5·10², which brought a slow peak (ω = 0.65) into the trusted range.
fn schur_realisation(ham: &Hamiltonian<'_>) -> Option<[Vec<f64>; 3]> {
    let (a, b, c) = (ham.a, ham.b, ham.c);
    let (n, nu, ny) = (a.nrows(), b.ncols(), c.nrows());
    let big = a.norm_max();
    if !(big.is_finite() && (big == 0.0 || (EIG_SAFE_MIN..=EIG_SAFE_MAX).contains(&big))) {
        return None;
    }
    let (t, u, _) = crate::schur::schur_columns(a).ok()?;
    let (b, c) = (column_major(b), column_major(c));
    // UᵀB and CU, column-major, from contiguous columns of U and B.
    let mut bs = vec![0.0; n * nu];
    for j in 0..nu {
        for i in 0..n {
            let ui = &u[i * n..(i + 1) * n];
            bs[i + j * n] = ui
                .iter()
                .zip(&b[j * n..(j + 1) * n])
                .map(|(x, y)| x * y)
                .sum();
        }
    }
    let mut cs = vec![0.0; ny * n];
    for j in 0..n {
        for (l, &ulj) in u[j * n..(j + 1) * n].iter().enumerate() {
            for i in 0..ny {
                cs[i + j * ny] += c[i + l * ny] * ulj;
            }
        }
    }
    Some([t, bs, cs])
}

/// The column-major n × n blocks of H(γ) = [ar, g; q, −arᵀ] (g, q symmetric).
struct Blocks {
    ar: Vec<f64>,
    g: Vec<f64>,
    q: Vec<f64>,
}

/// Block index and offset of `i` in the partition (n, n, first, rest).
fn block_of(i: usize, n: usize, first: usize) -> (usize, usize) {
    if i < n {
        (0, i)
    } else if i < 2 * n {
        (1, i - n)
    } else if i < 2 * n + first {
        (2, i - 2 * n)
    } else {
        (3, i - 2 * n - first)
    }
}

/// The finite generalized eigenvalues α/β of the real pencil (H, E) by faer's QZ.
fn generalized_eigenvalues(
    h: faer::MatMut<'_, f64>,
    e: faer::MatMut<'_, f64>,
) -> Result<Vec<Complex64>> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::ComputeEigenvectors;
    use faer::linalg::gevd;
    let n = h.nrows();
    let mut re = faer::diag::Diag::<f64>::zeros(n);
    let mut im = faer::diag::Diag::<f64>::zeros(n);
    let mut beta = faer::diag::Diag::<f64>::zeros(n);
    let par = faer::Par::Seq;
    let mut mem = MemBuffer::new(gevd::gevd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    gevd::gevd_real(
        h,
        e,
        re.as_mut(),
        im.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|err| VerifyError::Numerical {
        operation: "QZ eigenvalues of the extended Hamiltonian pencil",
        reason: format!("{err:?}"),
    })?;
    let (re, im, beta) = (re.column_vector(), im.column_vector(), beta.column_vector());
    // A complex pair is stored as two consecutive entries with imaginary parts of opposite
    // sign. Only the first member is used and the second is its conjugate: faer 0.24.4's
    // port of LAPACK's dhgeqz stores β of the second member as b1a while scaling its α by
    // b2a (LAPACK stores b2a), so the second quotient α/β is wrong when b1a ≠ b2a.
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let pair = im[i] != 0.0 && i + 1 < n && im[i + 1] * im[i] < 0.0;
        if beta[i] != 0.0 {
            let l = Complex64::new(re[i] / beta[i], im[i] / beta[i]);
            if l.re.is_finite() && l.im.is_finite() {
                out.push(l);
                if pair {
                    out.push(l.conj());
                }
            }
        }
        i += if pair { 2 } else { 1 };
    }
    Ok(out)
}

/// How σ_max is evaluated at a frequency of the Hamiltonian's axis, and the point taken
/// inside an interval between two consecutive crossings.
struct Sampler<'a> {
    eval: &'a dyn Fn(f64) -> Result<f64>,
    mid: fn(f64, f64) -> f64,
}

/// Continuous time: the geometric mean of the crossings (the arithmetic one when the
/// interval starts at 0), so that a wide interval such as [1, 10⁴] is split in log scale.
fn mid_continuous(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi.is_finite() {
        (lo * hi).sqrt()
    } else {
        0.5 * (lo + hi)
    }
}

/// Discrete time on the bilinear image: the midpoint of the arc, θ = (θ₁ + θ₂)/2, with
/// θ = 2 atan ν.
fn mid_arc(lo: f64, hi: f64) -> f64 {
    (0.5 * (lo.atan() + hi.atan())).tan()
}

/// The largest σ_max over the midpoints of consecutive crossing frequencies, with its
/// frequency; `None` when there are fewer than two crossings.
fn best_midpoint(crossings: &[f64], eval: &Sampler<'_>) -> Result<Option<(f64, f64)>> {
    let mut best: Option<(f64, f64)> = None;
    for pair in crossings.windows(2) {
        let m = (eval.mid)(pair[0], pair[1]);
        let s = (eval.eval)(m)?;
        if best.is_none_or(|(bs, _)| s > bs) {
            best = Some((s, m));
        }
    }
    Ok(best)
}

/// Runs the chosen level-set method; returns (value, frequency, iterations) with the
/// frequency in the units of `eval`'s argument.
fn level_set(
    ham: &Hamiltonian,
    eval: &Sampler<'_>,
    mut candidates: Vec<f64>,
    poles: &[Complex64],
    opts: &HinfNormOptions,
) -> Result<(f64, f64, usize)> {
    // Every pole's seed, the real ones too: skipping a real pole's |p|/2 when the best
    // other seed is at ω = 0 made the loops with five real poles and a peak at ω = 0
    // (HF2D12–18) 17 → 12.5 µs, but a review found real-pole systems whose narrow peak
    // near ω = 0 then went unseen (12 of 1214 at 3–94 % low before the odd-crossings rule
    // of `two_step`, 2 at 2e-9 and 2e-8 low after it).
    candidates.retain(|w| !w.is_nan());
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let mut best = (0.0_f64, 0.0_f64);
    for &w in &candidates {
        let s = (eval.eval)(w)?;
        if s > best.0 {
            best = (s, w);
        }
    }
    if best.0 == 0.0 {
        // A nonzero entry of G is p(s)/q(s) with deg p ≤ n, so G vanishing at more than
        // n further distinct frequencies proves G ≡ 0.
        let n = ham.a.nrows();
        let base = poles.iter().map(|p| p.norm()).fold(0.0, f64::max).max(1.0);
        for k in 0..=n + 1 {
            let w = base * (0.37 + 1.13 * k as f64);
            let s = (eval.eval)(w)?;
            if s > best.0 {
                best = (s, w);
            }
        }
        if best.0 == 0.0 {
            return Ok((0.0, 0.0, 0));
        }
    }
    if !best.0.is_finite() {
        // Only reachable for a pole on the axis, which the stability test excludes.
        return Ok((f64::INFINITY, best.1, 0));
    }
    let run = |best| match opts.method {
        HinfMethod::TwoStep => two_step(ham, eval, best, opts),
        HinfMethod::Bisection => bisection(ham, eval, best, opts),
    };
    // The best seed is polished first, briefly: a lower bound within rel_tol of the peak
    // lets the first level test end the iteration, which is most of the cost for small
    // systems. A seed on the flank of a peak outside ±10 % would only walk to the edge of
    // the bracket (DIS2: 39 evaluations), so the quick polish has a small budget.
    let (n, nu, ny) = (ham.a.nrows(), ham.b.ncols(), ham.c.nrows());
    let steps = (evaluations_per_solve(n, nu, ny) / 4.0)
        .clamp(QUICK_POLISH_STEPS as f64, POLISH_STEPS as f64);
    let best = polish(eval, best, Polish::Quick(steps as usize))?;
    let (mut value, mut peak, mut iterations) = run(best)?;
    // The level tests stop where the computed crossings stop bracketing the peak: for a
    // sharp or very slow peak (ω ≈ 5e-9 next to a mode at 1) their rounding error,
    // absolute in ‖H‖, is a large fraction of the peak's width, and the midpoints miss
    // it (2.6e-6 low on a resonance at 5e-9). A local maximisation of σ_max by
    // evaluation finds the peak; if it rises above the level already tested, the level
    // set goes on from there. Every returned value is still an evaluation, a lower bound.
    // A peak the level set did not move is polished already.
    let mut polished_at = best.1;
    for _ in 0..POLISH_ROUNDS {
        if peak.to_bits() == polished_at.to_bits() {
            break;
        }
        let polished = polish(eval, (value, peak), Polish::Full)?;
        polished_at = polished.1;
        if polished.0 <= value * (1.0 + opts.rel_tol) {
            if polished.0 > value {
                (value, peak) = polished;
            }
            break;
        }
        let (v, w, it) = run(polished)?;
        (value, peak) = if v >= polished.0 { (v, w) } else { polished };
        iterations += it;
    }
    Ok((value, peak, iterations))
}

/// Rounds of [`polish`] and level-set restarts in [`level_set`].
const POLISH_ROUNDS: usize = 3;

/// Iterations per interval of [`polish`]'s Brent search (it stops long before on a
/// smooth peak: about 10–20 evaluations per interval).
const POLISH_STEPS: usize = 60;

/// How much of [`polish`] to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Polish {
    /// The ±10 % interval with the given budget of evaluations (from
    /// [`QUICK_POLISH_STEPS`] for small systems up to [`POLISH_STEPS`], a quarter of a
    /// Hamiltonian solve's worth), moved along and widened while the best point is on
    /// its edge: a better start for the level set, nothing more. (A Hamiltonian solve
    /// costs as much as hundreds of evaluations from n ≈ 20 on: a dense 160-state
    /// system's broad low-frequency peak took four level tests from the edge.)
    Quick(usize),
    /// All three intervals with [`POLISH_STEPS`] each: the safety net after the level set.
    Full,
}

/// The evaluation budget of [`Polish::Quick`]: a smooth interior peak is flat to
/// [`POLISH_FTOL`] after about 7.
const QUICK_POLISH_STEPS: usize = 12;

/// Brent's search ends when the bracket in ln ν is this narrow: 1e-12 relative in
/// frequency, below the 3e-11 a resonance with ζ = 1e-6 needs for 1e-9 in value.
const POLISH_XTOL: f64 = 1e-12;

/// [`polish`]'s Brent search also ends after two evaluations in a row within this of
/// the best value, relative: 1e-2 of the default rel_tol.
const POLISH_FTOL: f64 = 1e-11;

/// A local maximisation of σ_max around the frequency of `best`: Brent's method
/// (parabolic interpolation safeguarded by golden sections) on ln ν over the relative
/// half-widths 1e-1, 1e-3, 1e-6, each around the best point so far; the largest value
/// evaluated, with its frequency. A peak at 0 or ∞ is kept.
///
/// The narrower intervals catch a peak too sharp for the wide search to see. Brent
/// replaces the earlier golden section (48 evaluations per interval): with nw = nz = 160
/// the polish's evaluations were most of the norm's cost.
fn polish(eval: &Sampler<'_>, best: (f64, f64), how: Polish) -> Result<(f64, f64)> {
    let mut best = best;
    if !(best.1.is_finite() && best.1 > 0.0) {
        return Ok(best);
    }
    let (scales, steps): (&[f64], usize) = match how {
        // Up to six intervals, each centred on the best point of the last and twice as
        // wide, while that point is on the edge: a seed on the flank of a broad hump
        // walks up it.
        Polish::Quick(steps) => (&[0.1, 0.2, 0.4, 0.8, 1.6, 3.2], steps),
        Polish::Full => (&[1e-1, 1e-3, 1e-6], POLISH_STEPS),
    };
    for &half in scales {
        let centre = best.1.ln();
        let width = half.ln_1p();
        let f = |t: f64| -> Result<(f64, f64)> {
            let w = t.exp();
            Ok(((eval.eval)(w)?, w))
        };
        let (found, converged) = brent_max(
            &f,
            centre - half.ln_1p(),
            centre + half.ln_1p(),
            (centre, best),
            steps,
        )?;
        if found.0 > best.0 {
            best = found;
        }
        let at_edge = (best.1.ln() - centre).abs() >= 0.98 * width;
        match how {
            // Off the edge, the interval holds its maximum: the level set takes it from
            // there.
            Polish::Quick(_) if !at_edge => break,
            Polish::Quick(_) => {}
            // The bracket closed on a local maximum: a narrower search around the same
            // point would only repeat it.
            Polish::Full if converged => break,
            Polish::Full => {}
        }
    }
    Ok(best)
}

/// The largest value of `f` found by Brent's minimisation of −f on `[a, b]` from the
/// interior point `start` (its argument and its known value). `f` returns the value and
/// the frequency evaluated; the best pair seen is returned, and whether the bracket
/// closed (to [`POLISH_XTOL`]) within `steps` iterations.
fn brent_max(
    f: &dyn Fn(f64) -> Result<(f64, f64)>,
    mut a: f64,
    mut b: f64,
    start: (f64, (f64, f64)),
    steps: usize,
) -> Result<((f64, f64), bool)> {
    const C: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (x0, best0) = start;
    let mut best = best0;
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut fx, mut fw, mut fv) = (-best0.0, -best0.0, -best0.0);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let mut flat = 0;
    for _ in 0..steps {
        let m = 0.5 * (a + b);
        let tol1 = POLISH_XTOL;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            return Ok((best, true));
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // The parabola through (x, fx), (w, fw), (v, fv).
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let previous = e;
            e = d;
            if p.abs() < (0.5 * q * previous).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = C * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let found = f(u)?;
        if found.0 > best.0 {
            best = found;
        }
        let fu = -found.0;
        // Flat: two evaluations in a row within POLISH_FTOL of the best value sit on
        // the top of a smooth peak, where closing the bracket to POLISH_XTOL would take
        // a few dozen more evaluations among rounding noise (about 1e-13 relative).
        if (fu - fx).abs() <= POLISH_FTOL * fx.abs() {
            flat += 1;
            if flat >= 2 {
                return Ok((best, true));
            }
        } else {
            flat = 0;
        }
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            // Exact comparisons of abscissae, as in Brent's algorithm: "the same point".
            if fu <= fw || w.to_bits() == x.to_bits() {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v.to_bits() == x.to_bits() || v.to_bits() == w.to_bits() {
                (v, fv) = (u, fu);
            }
        }
    }
    Ok((best, false))
}

fn two_step(
    ham: &Hamiltonian,
    eval: &Sampler<'_>,
    mut best: (f64, f64),
    opts: &HinfNormOptions,
) -> Result<(f64, f64, usize)> {
    let mut iterations = 0;
    loop {
        if iterations >= opts.max_iterations {
            return Err(VerifyError::NoConvergence {
                method: "H∞ two-step level-set iteration",
                iterations,
            });
        }
        let gamma = best.0 * (1.0 + opts.rel_tol);
        iterations += 1;
        let mut w = ham.crossings(gamma, best.1)?;
        // γ is above σ_max at both ends of the axis (0 and ∞ are seeds, and γ exceeds every
        // evaluation), so in exact arithmetic the crossings come in pairs. An odd count
        // means one was lost, usually the lower one of a pair whose eigenvalues ±iω sit
        // next to 0, where the imaginary-axis test is tightest (a review's real-pole loop:
        // crossings at 1.2e-8 and 0.076 around a peak at 1.3e-3, the first one lost, the
        // norm returned as σ(0), 94 % low). The ends 0 and ∞ then close the unpaired
        // intervals, so that their midpoints are evaluated too (test
        // `an_unpaired_crossing_still_brackets_the_peak`).
        if w.len() % 2 == 1 {
            if w[0] > 0.0 {
                w.insert(0, 0.0);
            }
            if w[w.len() - 1] < f64::INFINITY {
                w.push(f64::INFINITY);
            }
        }
        let Some((s, m)) = best_midpoint(&w, eval)? else {
            break;
        };
        if s > best.0 {
            best = (s, m);
        }
        if s <= gamma {
            // Crossings whose midpoints all lie below γ are numerical artefacts: in exact
            // arithmetic a crossing at γ < ‖G‖∞ bounds an interval where σ_max > γ.
            break;
        }
    }
    Ok((best.0, best.1, iterations))
}

fn bisection(
    ham: &Hamiltonian,
    eval: &Sampler<'_>,
    mut best: (f64, f64),
    opts: &HinfNormOptions,
) -> Result<(f64, f64, usize)> {
    let mut iterations = 0;
    // γ < ‖G‖∞ is accepted only when certified by an evaluation above γ.
    let mut below = |gamma: f64, best: &mut (f64, f64)| -> Result<bool> {
        if iterations >= opts.max_iterations {
            return Err(VerifyError::NoConvergence {
                method: "H∞ Hamiltonian bisection",
                iterations,
            });
        }
        iterations += 1;
        let w = ham.crossings(gamma, best.1)?;
        match best_midpoint(&w, eval)? {
            Some((s, m)) => {
                if s > best.0 {
                    *best = (s, m);
                }
                Ok(s > gamma)
            }
            None => Ok(false),
        }
    };
    let mut lo = best.0;
    let mut hi = 2.0 * lo;
    while below(hi, &mut best)? {
        lo = hi;
        hi *= 2.0;
    }
    while hi - lo > opts.rel_tol * lo {
        let mid = 0.5 * (lo + hi);
        if below(mid, &mut best)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((best.0, best.1, iterations))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    /// The weight of the slow mode's second state in C of [`two_modes`].
    const C01: f64 = 0.3;

    /// |g(jω)| of the system of [`two_modes`] written out by hand: a slow mode (ω₁, ζ₁),
    /// a fast one (ω₂, ζ₂) with input weight b₂, and a real pole −r with residue k.
    fn two_mode_gain(
        slow: (f64, f64),
        fast: (f64, f64),
        b2: f64,
        real: (f64, f64),
        om: f64,
    ) -> f64 {
        use num_complex::Complex64 as C;
        let ((w1, z1), (w2, z2), (r, k)) = (slow, fast, real);
        let s = C::new(0.0, om);
        let fast = C::new(w2 * b2, 0.0) / ((s + z2 * w2) * (s + z2 * w2) + w2 * w2);
        let slow =
            (C::new(w1, 0.0) + (s + z1 * w1) * C01) / ((s + z1 * w1) * (s + z1 * w1) + w1 * w1);
        (slow + fast + C::new(k, 0.0) / (s + r)).norm()
    }

    /// (A, B, C) in modal form of [`two_mode_gain`]'s system: the blocks
    /// `[−ζω, ω; −ω, −ζω]` and, when k ≠ 0, the real pole −r as a third block.
    fn two_modes(
        slow: (f64, f64),
        fast: (f64, f64),
        b2: f64,
        real: (f64, f64),
    ) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let n = if real.1 == 0.0 { 4 } else { 5 };
        let mut a = Mat::<f64>::zeros(n, n);
        for (j, (w, z)) in [slow, fast].into_iter().enumerate() {
            a[(2 * j, 2 * j)] = -z * w;
            a[(2 * j + 1, 2 * j + 1)] = -z * w;
            a[(2 * j, 2 * j + 1)] = w;
            a[(2 * j + 1, 2 * j)] = -w;
        }
        let mut b = Mat::<f64>::zeros(n, 1);
        let mut c = Mat::<f64>::zeros(1, n);
        (b[(1, 0)], b[(3, 0)]) = (1.0, b2);
        (c[(0, 0)], c[(0, 1)], c[(0, 2)]) = (1.0, C01, 1.0);
        if n == 5 {
            a[(4, 4)] = -real.0;
            (b[(4, 0)], c[(0, 4)]) = (1.0, real.1);
        }
        (a, b, c)
    }

    /// The maximum of `f` on [a, b] by 120 golden sections (a unimodal interval).
    fn golden_max(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..120 {
            let (c, d) = (b - r * (b - a), a + r * (b - a));
            if f(c) > f(d) {
                b = d;
            } else {
                a = c;
            }
        }
        f(0.5 * (a + b))
    }

    /// b₂ such that the slow peak of [`two_mode_gain`] is `k`·1e-9 relative above the fast
    /// one, and the two peaks.
    fn calibrated(slow: (f64, f64), fast: (f64, f64), real: (f64, f64), k: f64) -> (f64, f64, f64) {
        let ((w1, z1), (w2, z2)) = (slow, fast);
        let peaks = |b2: f64| {
            let g = |om: f64| two_mode_gain(slow, fast, b2, real, om);
            (
                golden_max(&g, 0.9 * w1, 1.1 * w1),
                golden_max(&g, 0.98 * w2, 1.02 * w2),
            )
        };
        let mut b2 = z2 * w2 / (z1 * w1);
        for _ in 0..20 {
            let (p1, p2) = peaks(b2);
            b2 *= p1 / (1.0 + k * 1e-9) / p2;
        }
        let (p1, p2) = peaks(b2);
        (b2, p1, p2)
    }

    /// Two lightly damped modes whose peaks differ by k·1e-9 relative, the slow one at
    /// ω₁ ≪ ‖H‖ the higher (a review's reproduction), with B·s and C/s for s = 1, 1e-2,
    /// 1e2: the best seed is the fast peak, the level test's crossings of the slow one lie
    /// below the square-reduced method's trusted range, and the norm must still be the
    /// slow peak to rel_tol. The reference is the peak of the transfer function written out
    /// by hand, maximised by golden sections. An earlier refinement of small eigenvalues by
    /// inverse iteration returned values down to 1e-5 below it (s = 1); the unstructured
    /// solver on the unbalanced Hamiltonian did so at s = 1e2.
    #[test]
    fn a_slow_peak_just_above_a_fast_one_is_not_missed() {
        let (w2, z2) = (5000.0, 0.01);
        let modes = [
            (1.0, 0.01),
            (0.1, 0.01),
            (0.01, 0.01),
            (0.001, 0.01),
            (0.01, 0.001),
            (0.01, 0.1),
        ];
        for ((w1, z1), scale) in modes
            .into_iter()
            .flat_map(|m| [(m, 1.0), (m, 1e-2), (m, 1e2)])
        {
            for k in [2.0, 5.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
                let none = (1.0, 0.0);
                let (b2, p1, p2) = calibrated((w1, z1), (w2, z2), none, k);
                let (a, b, c) = two_modes((w1, z1), (w2, z2), b2, none);
                // B·s, C/s: the same transfer function, another balance of H's blocks.
                let b = b * faer::Scale(scale);
                let c = c * faer::Scale(1.0 / scale);
                let sys =
                    StateSpace::new(a, b, c, Mat::zeros(1, 1), TimeDomain::Continuous).unwrap();
                let h = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
                let truth = p1.max(p2);
                // The known limit: a slow peak 1e-5 rad/s wide at 1e-3 rad/s next to a mode
                // at 5000 rad/s is narrower than the rounding of H's eigenvalues, and the
                // level set, with either eigenvalue solver, stops up to 1e-8 low.
                let tol = if w1 < 0.005 && z1 > 0.005 { 2e-8 } else { 1e-9 };
                assert!(
                    h.value * (1.0 + tol) >= truth * (1.0 - 1e-14),
                    "ω₁ = {w1}, ζ₁ = {z1}, k = {k}, s = {scale}: {} against {truth} ({:.1e})",
                    h.value,
                    h.value / truth - 1.0
                );
            }
        }
    }

    /// The blocks by small Cholesky factors against the textbook formula with faer's
    /// inverses, A_r = A + B W⁻¹DᵀC, G = γ B W⁻¹ Bᵀ, Q = −γ Cᵀ V⁻¹ C, on a system with
    /// D ≠ 0 (3 states, 2 inputs, 3 outputs); and the typed error below γ = σ_max(D).
    /// The systems of [`two_mode_gain`] with a fast mode at 180 rad/s, a slow one from
    /// 0.05 to 1 rad/s, and a real pole at −0.8 or −2.6 (or none), realised in a rotated
    /// companion basis: each mode's states scaled to (x, ẋ/ω), so that its block is
    /// `[−ζω, 1; −ω², −ζω]`, then a random orthogonal change of basis, as in the benchmark's
    /// small-n family (‖A‖_F ≈ 3e4 with poles of modulus ≤ 180). Such a slow real pole, in
    /// the original basis below the square-reduced method's trusted range for complex
    /// pairs, is a real pair the method trusts ([`crate::square_reduced::is_trusted`]);
    /// such a slow peak is inside its range in the Schur basis (`schur_realisation`). The
    /// norm must be the higher peak to within rel_tol, whichever of the two it is, and not
    /// above it by more than that either (the evaluation's rounding in this basis, about
    /// ε‖A‖‖(jωI − A)⁻¹‖, reached 4e-11).
    #[test]
    fn peaks_in_a_rotated_companion_basis_are_not_missed() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let fast = (180.0, 0.01);
        let mut checked = 0;
        for slow in [(1.0, 0.01), (0.65, 0.003), (0.2, 0.01), (0.05, 0.02)] {
            for real in [(1.0, 0.0), (0.8, 0.05), (2.6, 0.3)] {
                // The slow peak higher by k·1e-9, or lower (k < 0).
                for k in [-1e3, -10.0, 2.0, 10.0, 1e3, 1e5] {
                    let (b2, p1, p2) = calibrated(slow, fast, real, k);
                    let (a, b, c) = two_modes(slow, fast, b2, real);
                    let n = a.nrows();
                    let mut t = Mat::<f64>::identity(n, n);
                    (t[(1, 1)], t[(3, 3)]) = (1.0 / slow.0, 1.0 / fast.0);
                    let t_inv =
                        Mat::from_fn(n, n, |i, j| if i == j { 1.0 / t[(i, i)] } else { 0.0 });
                    let q = random_orthogonal(n, &mut rng);
                    let a = q.transpose() * &t_inv * &a * &t * &q;
                    let b = q.transpose() * &t_inv * &b;
                    let c = &c * &t * &q;
                    let sys =
                        StateSpace::new(a, b, c, Mat::zeros(1, 1), TimeDomain::Continuous).unwrap();
                    let h = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
                    let truth = p1.max(p2);
                    assert!(
                        h.value * (1.0 + 1e-9) >= truth && h.value <= truth * (1.0 + 1e-9),
                        "slow {slow:?}, real {real:?}, k = {k}: {} against {truth} ({:.1e})",
                        h.value,
                        h.value / truth - 1.0
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 72);
    }

    /// A random orthogonal matrix (the Q factor of a Gaussian one).
    fn random_orthogonal(n: usize, rng: &mut rand_chacha::ChaCha8Rng) -> Mat<f64> {
        use rand_distr::Distribution;
        let normal = rand_distr::StandardNormal;
        let m = Mat::<f64>::from_fn(n, n, |_, _| normal.sample(rng));
        m.qr().compute_Q()
    }

    /// A review's loop with two real poles (−4.07e-4, −4.40e-3), σ(0) = 0.0247 and a
    /// narrow peak 0.3903857769 (mpmath) at ω = 1.34e-3. From the lower bound σ(0), the
    /// level test at σ(0)(1 + 1e-9) finds the crossing at 0.076 but loses the one at
    /// 1.2e-8 (a pair ±iω next to 0, below the imaginary-axis test's floor): one crossing,
    /// no interval, and the two-step iteration used to stop at σ(0), 94 % low. An odd
    /// count now closes the interval with ω = 0.
    #[test]
    fn an_unpaired_crossing_still_brackets_the_peak() {
        let sys = StateSpace::new(
            mat![
                [-0.0016402880915173594, 0.0018444989767615202],
                [0.0018463944148679194, -0.0031686169277223]
            ],
            mat![[-0.8340148477823135], [-0.5517595581528653]],
            mat![[-0.23684194758523586, 0.3545976877603605]],
            Mat::zeros(1, 1),
            TimeDomain::Continuous,
        )
        .unwrap();
        let original = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
        let eval = |w: f64| {
            if w.is_finite() {
                original.sigma_max(Complex64::new(0.0, w))
            } else {
                original.sigma_max_d()
            }
        };
        let ham = Hamiltonian::new(sys.a(), sys.b(), sys.c(), sys.d(), 1e-6, 0.0);
        let sampler = Sampler {
            eval: &eval,
            mid: mid_continuous,
        };
        let dc = eval(0.0).unwrap();
        assert!((dc - 0.0246712).abs() < 1e-6);
        let opts = HinfNormOptions::default();
        let (value, peak, _) = two_step(&ham, &sampler, (dc, 0.0), &opts).unwrap();
        approx::assert_relative_eq!(value, 0.3903857769, max_relative = 1e-8);
        assert!((peak - 1.337e-3).abs() < 1e-5, "peak at {peak}");
        // And the whole norm.
        let h = hinf_norm(&sys, &opts).unwrap();
        approx::assert_relative_eq!(h.value, 0.3903857769, max_relative = 1e-8);
    }

    #[test]
    fn blocks_match_the_formula_and_refuse_gamma_below_sigma_d() {
        use faer::linalg::solvers::DenseSolveCore;
        let a = mat![[-1.0, 2.0, 0.5], [0.0, -3.0, 1.0], [0.3, 0.0, -0.7]];
        let b = mat![[1.0, 0.2], [0.0, -1.0], [0.5, 0.4]];
        let c = mat![[0.3, 1.0, 0.0], [-0.2, 0.0, 2.0], [1.0, 1.0, 1.0]];
        let d = mat![[0.2, -0.1], [0.05, 0.3], [0.0, 0.1]];
        let sigma_d = d.singular_values().unwrap()[0];
        let ham = Hamiltonian::new(
            a.as_ref(),
            b.as_ref(),
            c.as_ref(),
            d.as_ref(),
            1e-6,
            sigma_d,
        );
        let gamma = 1.7;
        let w = Mat::<f64>::identity(2, 2) * faer::Scale(gamma * gamma) - d.transpose() * &d;
        let v = Mat::<f64>::identity(3, 3) * faer::Scale(gamma * gamma) - &d * d.transpose();
        let (wi, vi) = (w.partial_piv_lu().inverse(), v.partial_piv_lu().inverse());
        let ar = &a + &b * &wi * d.transpose() * &c;
        let g = &b * &wi * b.transpose() * faer::Scale(gamma);
        let q = c.transpose() * &vi * &c * faer::Scale(-gamma);
        let blocks = ham.blocks(gamma).unwrap();
        for (ours, reference) in [(&blocks.ar, &ar), (&blocks.g, &g), (&blocks.q, &q)] {
            for j in 0..3 {
                for i in 0..3 {
                    approx::assert_relative_eq!(
                        ours[i + j * 3],
                        reference[(i, j)],
                        epsilon = 1e-14,
                        max_relative = 1e-13
                    );
                }
            }
        }
        let err = ham.blocks(0.99 * sigma_d).map(|_| ()).unwrap_err();
        assert!(matches!(err, VerifyError::Numerical { .. }), "{err}");
    }

    /// Largest distance from an eigenvalue of `x` to the nearest one of `y`, both ways.
    fn spectral_gap(x: &[Complex64], y: &[Complex64]) -> f64 {
        let one_way = |p: &[Complex64], q: &[Complex64]| {
            p.iter()
                .map(|a| {
                    q.iter()
                        .map(|b| (a - b).norm())
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max)
        };
        one_way(x, y).max(one_way(y, x))
    }

    /// The small-matrix Francis iteration against faer's solver (an independent
    /// implementation) and against the trace, on random matrices of every order up to
    /// SMALL_EIG_MAX, random Hamiltonians, and structured cases.
    #[test]
    fn small_eigenvalues_match_faer() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        // (matrix, tolerance of the spectral match relative to max(‖A‖, 1)).
        let mut cases: Vec<(Mat<f64>, f64)> = Vec::new();
        for n in 1..=SMALL_EIG_MAX {
            for _ in 0..3 {
                cases.push((Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0)), 1e-8));
            }
        }
        // Hamiltonians [[A, G], [Q, −Aᵀ]] with G, Q symmetric: spectra symmetric about the
        // imaginary axis, often with eigenvalues on it.
        for n in [2, 4, 8, 16] {
            let a = Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0));
            let g0 = Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0));
            let q0 = Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0));
            let g = &g0 * g0.transpose();
            let q = (&q0 * q0.transpose()) * faer::Scale(-1.0);
            let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
                (true, true) => a[(i, j)],
                (true, false) => g[(i, j - n)],
                (false, true) => q[(i - n, j)],
                (false, false) => -a[(j - n, i - n)],
            });
            cases.push((h, 1e-8));
        }
        // Simple eigenvalues of these are well conditioned enough for 1e-8·‖A‖; the
        // defective companion matrix of (s + 1)⁴ has sensitivity ε^{1/4}, hence 1e-3.
        cases.push((mat![[0.0, 1.0], [-1.0, 0.0]], 1e-8));
        cases.push((Mat::zeros(5, 5), 1e-8));
        cases.push((Mat::identity(6, 6), 1e-8));
        cases.push((
            Mat::from_fn(5, 5, |i, j| if i <= j { 1.0 + j as f64 } else { 0.0 }),
            1e-8,
        ));
        cases.push((
            mat![
                [-4.0, -6.0, -4.0, -1.0],
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0]
            ],
            1e-3,
        ));
        for (a, rel) in &cases {
            let n = a.nrows();
            let ours = eigenvalues_only(a.as_ref()).expect("converges");
            let theirs = a.eigenvalues().unwrap();
            assert_eq!(ours.len(), n);
            let norm = a.norm_l2().max(1.0);
            // Trace: backward stable to a few ulps of ‖A‖ per eigenvalue.
            let trace: f64 = (0..n).map(|i| a[(i, i)]).sum();
            let sum: Complex64 = ours.iter().sum();
            assert!(
                (sum.re - trace).abs() <= 1e-12 * n as f64 * norm
                    && sum.im.abs() <= 1e-12 * n as f64 * norm,
                "n = {n}: Σλ = {sum} vs trace {trace}"
            );
            let tol = rel * norm;
            let gap = spectral_gap(&ours, &theirs);
            assert!(gap <= tol, "n = {n}: spectra differ by {gap:e}");
        }
        // [[0, 1], [−1, 0]]: ±j to rounding (dlanv2 keeps the real part at 0).
        let ev = eigenvalues_only(mat![[0.0, 1.0], [-1.0, 0.0]].as_ref()).unwrap();
        assert!(ev
            .iter()
            .all(|l| l.re.abs() < 1e-15 && (l.im.abs() - 1.0).abs() < 1e-15));
        assert!(eigenvalues_only(mat![[f64::NAN]].as_ref()).is_none());
    }

    /// A non-finite eigenvalue is an error, never returned (a NaN pole would pass the
    /// `Re λ ≥ 0` instability test), and huge or tiny but representable eigenvalues come
    /// out right. [[1, 1], [1, 1]]·1e308 has eigenvalues 2e308 (not representable) and 0;
    /// the Francis path returned +∞ for it.
    #[test]
    fn eigenvalues_at_extreme_scales() {
        let a = mat![[1e308, 1e308], [1e308, 1e308]];
        match eigenvalues(a.as_ref(), "test") {
            Err(VerifyError::Numerical { .. }) => {}
            other => panic!("expected a Numerical error, got {other:?}"),
        }
        // [[x, y], [−y, x]] has eigenvalues x ± jy, and diag(−1, −2, −3) conjugated by the
        // unit lower-triangular L = [[1, 0, 0], [1, 1, 0], [1, 1, 1]] (L·D·L⁻¹) has −1, −2,
        // −3 (closed forms); scaled by s, the eigenvalues scale by s. Tolerance: a few ulps
        // of the matrix norm (well-conditioned eigenvalues).
        let lower = mat![[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]];
        let lower_inv = mat![[1.0, 0.0, 0.0], [-1.0, 1.0, 0.0], [0.0, -1.0, 1.0]];
        let ldl = &lower * mat![[-1.0, 0.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, -3.0]] * &lower_inv;
        for s in [1e-300, 1e-155, 1.0, 1e155, 1e300] {
            let ev = eigenvalues(
                (mat![[-1.0, 1.0], [-1.0, -1.0]] * faer::Scale(s)).as_ref(),
                "test",
            )
            .unwrap();
            assert_eq!(ev.len(), 2);
            for l in &ev {
                assert!((l.re + s).abs() <= 1e-14 * s, "s = {s:e}: {l}");
                assert!((l.im.abs() - s).abs() <= 1e-14 * s, "s = {s:e}: {l}");
            }
            let mut ev: Vec<f64> = eigenvalues((&ldl * faer::Scale(s)).as_ref(), "test")
                .unwrap()
                .iter()
                .map(|l| {
                    assert!(l.im.abs() <= 1e-12 * s, "s = {s:e}: {l}");
                    l.re
                })
                .collect();
            ev.sort_by(f64::total_cmp);
            for (l, exact) in ev.iter().zip([-3.0, -2.0, -1.0]) {
                assert!((l - exact * s).abs() <= 1e-12 * s, "s = {s:e}: {l:e}");
            }
        }
    }

    /// The explicit Hamiltonian and the deflated extended pencil have the same eigenvalues
    /// when γ is well above σ_max(D) (two independent constructions).
    #[test]
    fn pencil_matches_explicit_hamiltonian() {
        let a = mat![[-1.0, 2.0, 0.0], [-2.0, -0.5, 1.0], [0.3, 0.0, -2.0]];
        let b = mat![[1.0, 0.0], [0.5, 1.0], [0.0, -1.0]];
        let c = mat![[1.0, 0.0, 2.0], [0.0, 1.0, -1.0]];
        let d = mat![[0.2, 0.1], [0.0, 0.3]];
        let ham = Hamiltonian::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 1e-6, 0.36);
        for gamma in [0.8, 1.5, 4.0] {
            let x = eigenvalues(ham.matrix(gamma).unwrap().as_ref(), "test").unwrap();
            let y = ham.pencil_eigenvalues(gamma).unwrap();
            assert_eq!(x.len(), 6);
            assert_eq!(y.len(), 6);
            // Match each eigenvalue with its nearest counterpart (the spectra are symmetric
            // about the imaginary axis, so sorting is not a safe pairing).
            for list in [(&x, &y), (&y, &x)] {
                for p in list.0 {
                    let dist = list
                        .1
                        .iter()
                        .map(|q| (p - q).norm())
                        .fold(f64::INFINITY, f64::min);
                    // Well-separated eigenvalues of a well-conditioned problem.
                    assert!(
                        dist <= 1e-10 * (1.0 + p.norm()),
                        "γ = {gamma}: {p} unmatched"
                    );
                }
            }
        }
    }
}
