//! The Riccati path of state-feedback H∞ synthesis (docs/method.md §2a): γ-iteration on the
//! H∞ algebraic Riccati equation, O(n³) time and O(n²) memory per γ step, with the point it
//! returns certified by the same Cholesky re-check of Ψ as the LMI's
//! ([`crate::check_certificate`]).
//!
//! # The problem
//!
//! For `ẋ = A x + B1 w + B u`, `z = C1 x + D11 w + D12 u` and `u = K x`, with
//! `D1 = [D11 D12]`, `B̄ = [B1 B]`, `S̄ = C1ᵀ D1` and
//!
//! ```text
//! R̄(γ) = D1ᵀ D1 − diag(γ² I_nw, 0)
//! AᵀP + P A + C1ᵀC1 − (P B̄ + S̄) R̄(γ)⁻¹ (B̄ᵀP + S̄ᵀ) = 0,                        (ARE)
//! ```
//!
//! a static gain with `‖T_zw‖∞ < γ` exists iff `γ > σ_max(D11)` and the ARE has a
//! stabilising solution `P ⪰ 0`. The argument: for `γ > σ_max(D11)` and `D12ᵀD12 ≻ 0` the
//! quadratic form `q(x, w, u) = 2xᵀP(Ax + B1w + Bu) + |C1x + D11w + D12u|² − γ²|w|²` is
//! concave in w and convex in u, so `min_u max_w q = max_w min_u q` pointwise in x; the
//! saddle point is the ARE's stationary point `[w; u] = −R̄⁻¹(B̄ᵀP + S̄ᵀ) x`, and the
//! u-rows of that gain are a state feedback `K` (they do not use w). With D11 = 0 this is
//! the familiar `AᵀP + PA + C1ᵀC1 − (PB + C1ᵀD12) R⁻¹ (BᵀP + D12ᵀC1) + γ⁻² P B1 B1ᵀ P = 0`,
//! `K = −R⁻¹(BᵀP + D12ᵀC1)`, `R = D12ᵀD12`. (σ_max(D11) is the static state-feedback bound;
//! full-information control, which sees w, needs only σ_max of D11 projected off range D12.)
//!
//! # The γ-iteration and the certificate
//!
//! The stabilising solution is found by the matrix sign function of the Hamiltonian
//! ([`s2c_lti::hamiltonian`]). γ is bracketed from `max(2σ_max(D11), 1)`, halving the
//! distance to σ_max(D11) while the test passes or multiplying by 4 while it fails; the
//! test at γ passes when γ > σ_max(D11), the Hamiltonian has no eigenvalue on the
//! imaginary axis, its stable subspace is a graph, `P ⪰ 0`, `A + BK` is Hurwitz (the
//! Hamiltonian's own loop includes the worst-case w: on NN8 a `P ⪰ 0` exists below the
//! true optimum with `A + BK` unstable), `F − G P` is Hurwitz (a P ⪰ 0 next to a singular
//! R̄(γ) may be none) and `λ_min(γ P⁻¹) > x_min` (below). The bracket is
//! then narrowed to a relative width of [`GAMMA_REL_TOL`] by secant steps on
//! `λ_min(γ P⁻¹)`, safeguarded by geometric bisection as in Brent's method: where the X
//! bound decides the boundary, `λ_min(γ P⁻¹) − x_min` has a simple root there, and where P
//! blows up there, `λ_min(γ P⁻¹) → 0` linearly; where an eigenvalue pair reaches the axis
//! first (X stays bounded) the secant point leaves the bracket and bisection does the work.
//!
//! The point is then certified as the LMI's is. `P` above solves the Riccati *equation*,
//! so Ψ would be singular (nullity n_x); the returned point instead solves the ARE with
//! `C1ᵀC1 + δ I`, a strict Riccati inequality, at a level `γ_t` just above the γ search's
//! upper end. Then `X = γ_t P⁻¹`, `Y = K X` satisfy `Ψ(X, Y, γ_t) ≺ 0` (the congruence of
//! the bounded-real lemma with `P_BRL = P/γ` by `diag(P_BRL⁻¹, I, I)`), and
//! [`check_certificate`] decides it by Cholesky with its rounding floor; the recomputed
//! ‖T_zw‖∞ (s2c-verify) must be below the certified level too, as for any certified design
//! (docs/method.md §4), or the point is not taken. A ladder of
//! `γ_t = γ_hi (1 + τ)`, τ = 1e-10, 1e-9, …, 10, and at each level δ = 1e-3 … 1e-13
//! relative to ‖C1ᵀC1‖_F (largest first: the most room in Ψ) is walked; the first level
//! with a passing point is refined by a few geometric bisection steps between it and the
//! last level that failed, and the point with the least certified γ_c is returned.
//!
//! # Constraints
//!
//! - Decay rate α: the ARE of `A + αI`. Its `Ψ_α ≺ 0` contains `He(AX + BY) + 2αX ≺ 0` as
//!   a diagonal block and implies `Ψ ≺ 0`, so the point is certified by the decay check
//!   too. It is conservative: the LMI imposes the two inequalities with the same X
//!   separately, not their sum.
//! - `X ⪰ x_min I`: exact, in the γ-test. Every X of the LMI at level γ lies below
//!   `X₊ = γ P₊⁻¹`: with `K = Y X⁻¹` the congruence turns `Ψ ≺ 0` into a strict
//!   bounded-real Riccati inequality for `P = γ X⁻¹` on the loop of K, whose solutions lie
//!   above that loop's stabilising solution `P_K` (Lyapunov, the quadratic term being
//!   ⪰ 0 there), and `P_K ⪰ P₊` because `xᵀP₊x` is the least worst-case cost over all
//!   stabilising state feedbacks (Zhou, Doyle and Glover, ch. 16). So the bound is
//!   feasible at γ only if `λ_min(X₊) ≥ x_min`, and since P₊ decreases as γ grows, X₊
//!   grows: the least level with the bound is where `λ_min(X₊(γ)) = x_min` (or the
//!   unconstrained boundary, whichever is higher). The ladder's points (a δ > 0 makes P
//!   larger, so X smaller) are checked against the bound before the certificate is; those
//!   of the first levels may miss it by construction, and the ladder goes on. A point
//!   certified more than [`X_MIN_SLACK`] above the search's level after some missed the
//!   bound is conservative: said so in its note, and `auto` solves the LMI instead.
//! - `X ⪯ x_max I`: checked on the returned X; X₊ is the largest X, so a failed upper bound
//!   is not met further up the ladder, and `auto` solves the LMI.
//! - `γ_min`: the level is at least γ_min; `γ_max`: a least level above it is infeasibility,
//!   which the γ-test decides exactly.
//! - Not covered (a typed [`RiccatiNotApplicable`]): discrete plants, a gain bound, the
//!   paper's Ψ without D11 on a plant with D11 ≠ 0, `D12ᵀD12` singular, and a Hamiltonian
//!   that has no stabilising solution at any γ tried (an unstabilisable pair, an invariant
//!   zero on the imaginary axis).
//!
//! # References
//! - J. C. Doyle, K. Glover, P. P. Khargonekar, B. A. Francis, "State-space solutions to
//!   standard H2 and H∞ control problems", *IEEE Trans. Automatic Control* 34(8), 1989.
//! - P. P. Khargonekar, I. R. Petersen, K. Zhou, "Robust stabilization of uncertain linear
//!   systems: quadratic stabilizability and H∞ control theory", *IEEE Trans. Automatic
//!   Control* 35(3), 1990.
//! - K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall, 1996,
//!   ch. 16 (full information and state feedback) and ch. 17.
//! - P. Gahinet, P. Apkarian, "A linear matrix inequality approach to H∞ control", *Int. J.
//!   Robust Nonlinear Control* 4(4), 1994 (the LMI whose Ψ certifies the point).
//! - docs/method.md §2 and §2a of this project.

use std::time::Instant;

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef, Side};
use s2c_lti::hamiltonian::{self, SignOptions};
use s2c_lti::{Plant, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::certificate::check_certificate;
use crate::error::Result;
use crate::problem::{SolveInfo, SolveStatus};
use crate::synthesis::{HinfOptions, StateFeedbackDesign, SynthesisMethod};

/// The relative width `γ_hi/γ_lo − 1` at which the γ search stops.
pub const GAMMA_REL_TOL: f64 = 1e-10;
/// σ_min(D12)/σ_max(D12) below which `D12ᵀD12` is taken as singular.
pub const D12_RANK_TOL: f64 = 1e-8;
/// The ladder of relative steps τ above the γ search's upper end.
const TAU_LADDER: [f64; 12] = [
    1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0,
];
/// The ladder of regularisations δ (relative to ‖C1ᵀC1‖_F), largest first: the largest
/// that certifies at a level (the most room in Ψ) is kept.
const DELTA_LADDER: [f64; 6] = [1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 1e-13];

/// Why the Riccati path does not apply to a problem; [`crate::SynthesisMethod::Auto`]
/// then uses the LMI, and a forced [`crate::SynthesisMethod::Riccati`] returns it as
/// [`crate::LmiError::RiccatiNotApplicable`].
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum RiccatiNotApplicable {
    /// The synthesis plant is discrete-time (the LMI synthesises it natively).
    #[error("the synthesis plant is discrete-time; the Riccati path covers continuous plants (and Tustin images)")]
    Discrete,
    /// A gain bound is an LMI constraint.
    #[error("a gain bound (gain_max) is an LMI constraint the Riccati path cannot impose")]
    GainBound,
    /// The paper's Ψ without D11 on a plant with D11 ≠ 0: an LMI-only variant.
    #[error("the paper's Ψ without D11 (include_d11 = false) on a plant with D11 ≠ 0 is an LMI-only variant")]
    PaperPsi,
    /// `D12ᵀD12` is singular: the ARE's control weight is not invertible.
    #[error("D12ᵀD12 is singular (σ_min/σ_max of D12 = {ratio:.3e}, nz = {nz}, nu = {nu}): the H∞ Riccati equation needs D12 of full column rank")]
    D12Singular {
        /// σ_min(D12)/σ_max(D12) (0 when nz < nu).
        ratio: f64,
        /// Rows of D12.
        nz: usize,
        /// Columns of D12.
        nu: usize,
    },
    /// A decay region with the LMI available: the shifted-plant Riccati is conservative, so
    /// `auto` uses the LMI while it fits in memory.
    #[error("a decay region is set: the Riccati path through A + αI is conservative, and the LMI fits in memory")]
    DecayRegionConservative,
    /// No γ tried gave a stabilising solution `P ⪰ 0`.
    #[error("no stabilising solution P ⪰ 0 of the H∞ Riccati equation at any γ tried (up to {gamma_max_tried:.3e}): {reason}")]
    NoStabilisingSolution {
        /// The largest γ tried.
        gamma_max_tried: f64,
        /// The last failure (imaginary-axis eigenvalue, not a graph, indefinite P).
        reason: String,
    },
    /// The least certified point violates `X ⪰ x_min I` (the LMI with that bound may do
    /// better).
    #[error("the Riccati point at γ = {gamma:.6e} has λ_min(X) = {lambda_min:.3e} below x_min_eig = {x_min:.3e}")]
    XMinEig {
        /// The level of the point.
        gamma: f64,
        /// λ_min(X) of the point.
        lambda_min: f64,
        /// The bound asked.
        x_min: f64,
    },
    /// The least certified point violates `X ⪯ x_max I`.
    #[error("the Riccati point at γ = {gamma:.6e} has λ_max(X) = {lambda_max:.3e} above x_max_eig = {x_max:.3e}")]
    XMaxEig {
        /// The level of the point.
        gamma: f64,
        /// λ_max(X) of the point.
        lambda_max: f64,
        /// The bound asked.
        x_max: f64,
    },
    /// No point of the ladder passed the Cholesky re-check of Ψ.
    #[error("no Riccati point between γ = {gamma_lo:.6e} and {gamma_hi:.6e} passed the Cholesky re-check of Ψ: {reason}")]
    NotCertified {
        /// The least level tried.
        gamma_lo: f64,
        /// The largest level tried.
        gamma_hi: f64,
        /// The last reason of the check.
        reason: String,
    },
}

/// The sign iteration's settings for the γ-test. Below the optimum the Hamiltonian has
/// eigenvalues on the imaginary axis, computed with real parts at rounding level, and the
/// Newton iteration wanders (about 45 steps on the bundled problems, up to log₂(1/ε) = 52)
/// before it ends in a point that fails the graph or P ⪰ 0 test. Above it the scaled
/// iteration converges quadratically once the spectrum is off the axis: at
/// γ = γ*(1 + 1e-10) a double eigenvalue on the axis has split by about √1e-10 = 1e-5
/// (relative to the spectrum's scale), and on the bundled problems passing levels take
/// 6–14 steps. A cap of 30 leaves about 25 steps for the slow phase, so only levels within
/// roughly 1e-15 relative of a double crossing (for a well-scaled spectrum) are misread as
/// failing. Such a misreading is never certified wrongly: it only raises the bracket, and
/// before an infeasibility verdict at `gamma_max` that level is tested again with the
/// default cap.
const SIGN_OPTIONS: SignOptions = SignOptions {
    max_iterations: 30,
    tol: 1e-13,
};

/// How far above the γ search's level a point may be certified, when regularised points
/// below it missed the X bound, and still count as that level's (not conservative).
const X_MIN_SLACK: f64 = 1e-6;

/// Geometric bisection steps between the last failing and the first passing level.
const REFINE_STEPS: usize = 6;

/// The outcome of one level of the certification ladder.
enum Level {
    /// A point passed the check and the X bounds, with its certified level γ_c.
    Pass(f64, Box<StateFeedbackDesign>),
    /// No point passed the check.
    Fail,
    /// A point passed the check but not `X ⪰ x_min I`.
    XMin(RiccatiNotApplicable),
    /// A point passed the check but not `X ⪯ x_max I` (no larger level helps).
    Refused(RiccatiNotApplicable),
}

/// What [`riccati_state_feedback`] found.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum RiccatiOutcome {
    /// A certified design (its certificate's LMI checks passed).
    Design(StateFeedbackDesign),
    /// The least level exceeds `gamma_max`: the problem is infeasible (the γ-test is exact).
    Infeasible(SolveInfo),
    /// The path does not apply.
    NotApplicable(RiccatiNotApplicable),
}

/// The γ-independent data of the ARE.
struct Are {
    a: Mat<f64>,
    bbar: Mat<f64>,
    sbar: Mat<f64>,
    q: Mat<f64>,
    /// D1ᵀ D1.
    d1td1: Mat<f64>,
    nw: usize,
    nu: usize,
}

/// A solution of the ARE at one γ.
struct AreSolution {
    p: Mat<f64>,
    k: Mat<f64>,
    /// λ_max(P), so that λ_min(X) = γ / λ_max(P) for X = γ P⁻¹.
    p_max_eig: f64,
}

impl AreSolution {
    /// λ_min(X) of X = γ P⁻¹.
    fn x_min_eig(&self, gamma: f64) -> f64 {
        gamma / self.p_max_eig
    }
}

/// Whether [`Are::solve`] checks that `F − G P` is Hurwitz.
#[derive(Clone, Copy, PartialEq)]
enum Stabilising {
    /// Checked: the γ-test, whose verdicts steer the search.
    Check,
    /// Not checked: the certification ladder, whose points the certificate judges.
    Skip,
}

/// `a > b`, false when either is NaN.
fn greater(a: f64, b: f64) -> bool {
    a > b
}

fn sym(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn sigma_max(m: MatRef<'_, f64>) -> f64 {
    if m.nrows() == 0 || m.ncols() == 0 {
        return 0.0;
    }
    m.singular_values()
        .map(|s| s.first().copied().unwrap_or(0.0))
        .unwrap_or(f64::NAN)
}

impl Are {
    fn new(p: &Plant, alpha: f64) -> Self {
        let d = p.dims();
        let (nx, nw, nu, nz) = (d.nx, d.nw, d.nu, d.nz);
        let a = Mat::from_fn(nx, nx, |i, j| {
            p.a()[(i, j)] + if i == j { alpha } else { 0.0 }
        });
        let bbar = Mat::from_fn(nx, nw + nu, |i, j| {
            if j < nw {
                p.b1()[(i, j)]
            } else {
                p.b()[(i, j - nw)]
            }
        });
        let d1 = Mat::from_fn(nz, nw + nu, |i, j| {
            if j < nw {
                p.d11()[(i, j)]
            } else {
                p.d12()[(i, j - nw)]
            }
        });
        Self {
            a,
            bbar,
            sbar: p.c1().transpose() * &d1,
            q: sym((p.c1().transpose() * p.c1()).as_ref()),
            d1td1: sym((d1.transpose() * &d1).as_ref()),
            nw,
            nu,
        }
    }

    /// The stabilising solution at γ of the ARE with `C1ᵀC1 + δ I`, and the gain; or why
    /// not.
    fn solve(
        &self,
        gamma: f64,
        delta: f64,
        stabilising: Stabilising,
        sign: &SignOptions,
    ) -> std::result::Result<AreSolution, String> {
        let n = self.a.nrows();
        let m = self.nw + self.nu;
        let rbar = Mat::from_fn(m, m, |i, j| {
            self.d1td1[(i, j)]
                - if i == j && i < self.nw {
                    gamma * gamma
                } else {
                    0.0
                }
        });
        let (rinv, rcond) =
            s2c_lti::linalg::inverse_rcond(rbar.as_ref(), "R̄(γ)").map_err(|e| e.to_string())?;
        if !greater(rcond, 1e-13) {
            return Err(format!(
                "R̄(γ) is singular at γ = {gamma:.6e} (rcond {rcond:.3e})"
            ));
        }
        let rinv = sym(rinv.as_ref());
        let rinv_st = &rinv * self.sbar.transpose();
        let f = &self.a - &self.bbar * &rinv_st;
        let g = sym((&self.bbar * &rinv * self.bbar.transpose()).as_ref());
        let mut qt = sym((&self.q - &self.sbar * &rinv_st).as_ref());
        for i in 0..n {
            qt[(i, i)] += delta;
        }
        let h = hamiltonian::hamiltonian(f.as_ref(), g.as_ref(), qt.as_ref());
        let sol = hamiltonian::riccati_from_hamiltonian(h, sign).map_err(|e| e.to_string())?;
        let p = sol.x;
        if (0..n).any(|j| (0..n).any(|i| !p[(i, j)].is_finite())) {
            return Err("the Riccati solution is not finite".into());
        }
        // P ⪰ 0, to rounding relative to its size.
        let ev = p
            .self_adjoint_eigenvalues(Side::Lower)
            .map_err(|_| "eigenvalues of P did not converge".to_string())?;
        let (lo, hi) = (ev[0], ev[ev.len() - 1]);
        if lo < -1e-9 * hi.abs().max(f64::MIN_POSITIVE) {
            return Err(format!(
                "the stabilising solution is indefinite at γ = {gamma:.6e} (λ_min(P) = {lo:.3e}, λ_max(P) = {hi:.3e})"
            ));
        }
        let full = -(&rinv * (self.bbar.transpose() * &p + self.sbar.transpose()));
        let k = Mat::from_fn(self.nu, n, |i, j| full[(self.nw + i, j)]);
        // The Hamiltonian's closed loop includes the worst-case w; the state feedback's
        // own loop A + αI + BK must be Hurwitz too (it is not when C1 misses a mode that
        // is not stable, as on NN8, where P ⪰ 0 exists below the true optimum).
        let b = Mat::from_fn(n, self.nu, |i, j| self.bbar[(i, self.nw + j)]);
        let acl = &self.a + &b * &k;
        let abscissa = s2c_lti::spectral_abscissa(acl.as_ref()).map_err(|e| e.to_string())?;
        let tol = s2c_lti::stability_tolerance(acl.as_ref());
        if !greater(-tol, abscissa) {
            return Err(format!(
                "the Riccati gain leaves A + BK with spectral abscissa {abscissa:.3e} at γ = {gamma:.6e}"
            ));
        }
        // The stabilising solution makes F − G P Hurwitz (its eigenvalues are the
        // Hamiltonian's stable ones). Next to a singular R̄(γ) the sign iteration can end in a
        // P ⪰ 0 with a Hurwitz A + BK whose F − G P is not (NN2 near γ = 1.41434, far below
        // its optimum 1.53065): no solution, and a pass there would mislead the search.
        if stabilising == Stabilising::Check {
            let a =
                s2c_lti::spectral_abscissa((&f - &g * &p).as_ref()).map_err(|e| e.to_string())?;
            if !greater(0.0, a) {
                return Err(format!(
                    "F − G P has spectral abscissa {a:.3e} at γ = {gamma:.6e}: P is not the stabilising solution"
                ));
            }
        }
        Ok(AreSolution {
            p,
            k,
            p_max_eig: hi,
        })
    }
}

/// The Riccati path's checks that need no solve: `None` when it applies to `sp` and `opts`
/// (module docs).
pub fn riccati_applies(sp: &Plant, opts: &HinfOptions) -> Option<RiccatiNotApplicable> {
    if !matches!(sp.time(), TimeDomain::Continuous) {
        return Some(RiccatiNotApplicable::Discrete);
    }
    if opts.constraints.gain_max.is_some() {
        return Some(RiccatiNotApplicable::GainBound);
    }
    if !opts.constraints.include_d11 && sigma_max(sp.d11()) > 0.0 {
        return Some(RiccatiNotApplicable::PaperPsi);
    }
    let d = sp.dims();
    let sv = if d.nz >= d.nu && d.nu > 0 {
        sp.d12().singular_values().unwrap_or_default()
    } else {
        Vec::new()
    };
    let ratio = match (sv.first(), sv.last()) {
        (Some(&hi), Some(&lo)) if hi > 0.0 && sv.len() == d.nu => lo / hi,
        _ => 0.0,
    };
    if !greater(ratio, D12_RANK_TOL) {
        return Some(RiccatiNotApplicable::D12Singular {
            ratio,
            nz: d.nz,
            nu: d.nu,
        });
    }
    None
}

/// The Riccati path (module docs) on the synthesis plant `sp` (continuous; the plant
/// itself or a Tustin image). With `conservative_ok = false` a least certified point that
/// violates `X ⪰ x_min I` is [`RiccatiNotApplicable::XMinEig`] (so that `auto` can solve
/// the LMI, which may do better under that bound); with `true` the ladder goes on to the
/// least level whose X meets the bound.
///
/// Errors: only those of [`check_certificate`] on a malformed point.
pub fn riccati_state_feedback(
    sp: &Plant,
    opts: &HinfOptions,
    conservative_ok: bool,
) -> Result<RiccatiOutcome> {
    let t0 = Instant::now();
    if let Some(why) = riccati_applies(sp, opts) {
        return Ok(RiccatiOutcome::NotApplicable(why));
    }
    let c = &opts.constraints;
    let alpha = c.decay_rate.unwrap_or(0.0);
    let are = Are::new(sp, alpha);
    let floor = sigma_max(sp.d11());
    let counter = std::cell::Cell::new(0usize);
    // λ_min(X₊) at the last γ tested, when the test got as far as P (it passes, or fails
    // by the X bound only): the function the search below follows.
    let value = std::cell::Cell::new(None::<f64>);
    let test_with = |g: f64, sign: &SignOptions| -> std::result::Result<AreSolution, String> {
        counter.set(counter.get() + 1);
        value.set(None);
        if !greater(g, floor * (1.0 + 1e-12)) {
            return Err(format!("γ = {g:.6e} is not above σ_max(D11) = {floor:.6e}"));
        }
        let sol = are.solve(g, 0.0, Stabilising::Check, sign)?;
        // Every X of the LMI at level γ lies below X₊ = γ P₊⁻¹ (module docs), so
        // `X ⪰ x_min I` is feasible at γ only if λ_min(X₊) ≥ x_min.
        let x_min_eig = sol.x_min_eig(g);
        value.set(Some(x_min_eig).filter(|v| v.is_finite()));
        if !greater(x_min_eig, c.x_min_eig) {
            return Err(format!(
                "λ_min(γ P⁻¹) = {x_min_eig:.3e} is below x_min_eig = {:.3e} at γ = {g:.6e}",
                c.x_min_eig
            ));
        }
        Ok(sol)
    };
    let test = |g: f64| test_with(g, &SIGN_OPTIONS);
    // The two latest (γ, λ_min(X₊)), newest first, and whether a level has failed by the X
    // bound alone (then the boundary is the root of λ_min(X₊) − x_min, else P₊ may blow up
    // there and λ_min(X₊) → 0).
    let mut recent: [Option<(f64, f64)>; 2] = [None, None];
    let mut bound_decides = false;
    let record = |recent: &mut [Option<(f64, f64)>; 2], bound_decides: &mut bool, g: f64| {
        if let Some(v) = value.get() {
            *recent = [Some((g, v)), recent[0]];
            *bound_decides |= v <= c.x_min_eig;
        }
    };

    // Bracket [lo (fails), hi (passes)]; only pass or fail matters there.
    let mut hi = (2.0 * floor).max(1.0);
    let mut lo = floor;
    let first = test(hi);
    record(&mut recent, &mut bound_decides, hi);
    match first {
        Ok(_) => {
            // Halve toward the floor until a failure.
            loop {
                let g = if floor > 0.0 {
                    floor + 0.5 * (hi - floor)
                } else {
                    0.5 * hi
                };
                if !greater(g, floor * (1.0 + 1e-12)) || g < 1e-300 {
                    lo = floor;
                    break;
                }
                let r = test(g);
                record(&mut recent, &mut bound_decides, g);
                match r {
                    Ok(_) => {
                        hi = g;
                        if floor == 0.0 && hi < 1e-12 {
                            lo = 0.0;
                            break;
                        }
                    }
                    Err(_) => {
                        lo = g;
                        break;
                    }
                }
            }
        }
        Err(e) => {
            let mut last_err = e;
            let mut found = None;
            let mut g = hi;
            for _ in 0..80 {
                lo = g;
                g *= 4.0;
                let r = test(g);
                record(&mut recent, &mut bound_decides, g);
                match r {
                    Ok(_) => {
                        hi = g;
                        found = Some(());
                        break;
                    }
                    Err(e) => last_err = e,
                }
            }
            match found {
                Some(()) => {}
                None => {
                    return Ok(RiccatiOutcome::NotApplicable(
                        RiccatiNotApplicable::NoStabilisingSolution {
                            gamma_max_tried: g,
                            reason: last_err,
                        },
                    ))
                }
            }
        }
    };
    // The boundary between [lo (fails), hi (passes)]. Where the X bound decides it,
    // λ_min(X₊) − x_min is smooth with a simple root there; where P₊ blows up there,
    // λ_min(X₊) → 0 linearly. Either way a secant step through the two latest values finds
    // the boundary in a few tests. Secant iterates tend to approach it from one side while
    // the other end of the bracket stays put (regula falsi's weakness), so after two tests
    // that moved the same end the step is overshot by its own length, which puts the next
    // test across the boundary. Otherwise (no two values, the secant point outside the
    // bracket, or two secant steps that failed to halve its log-width) a geometric
    // bisection step is taken, as in Brent's method. Test points stay a quarter of the
    // tolerance inside the bracket, so that a point at the boundary is followed by one just
    // across it.
    let mut slow = 0;
    // Which end the last two tests moved (true: hi), newest first.
    let mut moved: [Option<bool>; 2] = [None, None];
    while hi > lo * (1.0 + GAMMA_REL_TOL) {
        let bisect = if lo > 0.0 { (lo * hi).sqrt() } else { 0.5 * hi };
        let guard = 0.25 * GAMMA_REL_TOL * hi;
        let target = if bound_decides { c.x_min_eig } else { 0.0 };
        let secant = match recent {
            [Some((g1, v1)), Some((g2, v2))] if slow < 2 && (v1 - v2).abs() > 0.0 => {
                let s = g1 - (v1 - target) * (g1 - g2) / (v1 - v2);
                let step = (s - g1).abs();
                let s = match moved {
                    [Some(true), Some(true)] => s - step,
                    [Some(false), Some(false)] => s + step,
                    _ => s,
                };
                Some(s)
                    .filter(|s| s.is_finite() && *s > lo && *s < hi)
                    .map(|s| s.clamp(lo + guard, hi - guard))
            }
            _ => None,
        };
        if secant.is_none() {
            slow = 0;
        }
        let mid = secant.unwrap_or(bisect);
        if !(mid > lo && mid < hi) {
            break;
        }
        let before = hi / lo;
        let passed = test(mid).is_ok();
        if passed {
            hi = mid;
        } else {
            lo = mid;
        }
        moved = [Some(passed), moved[0]];
        record(&mut recent, &mut bound_decides, mid);
        if secant.is_some() {
            // The bracket's log-width should at least halve per step.
            slow = if lo == 0.0 || (hi / lo).ln() > 0.5 * before.ln() {
                slow + 1
            } else {
                0
            };
        }
    }
    let mut steps = counter.get();
    let info = |status, steps: usize| SolveInfo {
        status,
        iterations: u32::try_from(steps).unwrap_or(u32::MAX),
        seconds: t0.elapsed().as_secs_f64(),
    };
    if let Some(gmax) = c.gamma_max {
        // Infeasibility is a verdict: a level the capped sign iteration failed is tested
        // once more at γ_max with the default cap before it is given.
        if hi > gmax && test_with(gmax, &SignOptions::default()).is_err() {
            return Ok(RiccatiOutcome::Infeasible(info(
                SolveStatus::PrimalInfeasible,
                counter.get(),
            )));
        }
        hi = hi.min(gmax);
    }

    // The certification ladder.
    // δ is relative to C1ᵀC1 (the ARE's constant term), or to 1 when it vanishes.
    let scale = match are.q.norm_l2() {
        q if q > 0.0 && q.is_finite() => q,
        _ => 1.0,
    };
    let gmin = c.gamma_min.unwrap_or(0.0);
    let gmax = c.gamma_max.unwrap_or(f64::INFINITY);
    let mut levels: Vec<f64> = TAU_LADDER
        .iter()
        .map(|t| (hi * (1.0 + t)).max(gmin).min(gmax))
        .collect();
    levels.dedup_by(|a, b| (*a - *b).abs() <= 1e-15 * a.abs());
    let mut last_reason = String::from("no Riccati point was formed");
    let mut x_min_violation: Option<RiccatiNotApplicable> = None;
    // One level of the ladder: the first δ whose point passes the check.
    // Among the δ that pass, the least certified level γ_c (≥ γ_t) is kept; one with
    // γ_c = γ_t ends the search.
    let try_level = |gt: f64, steps: &mut usize, last_reason: &mut String| -> Result<Level> {
        let mut x_min_fail = None;
        let mut found: Option<(f64, StateFeedbackDesign)> = None;
        for &rel in &DELTA_LADDER {
            let sol = match are.solve(gt, rel * scale, Stabilising::Skip, &SIGN_OPTIONS) {
                Ok(s) => s,
                Err(e) => {
                    *last_reason =
                        format!("no stabilising solution at γ = {gt:.6e} with δ = {rel:e}: {e}");
                    continue;
                }
            };
            *steps += 1;
            // λ_min(X) from P's spectrum: a point that misses the bound needs no check.
            if !greater(sol.x_min_eig(gt), c.x_min_eig) {
                x_min_fail.get_or_insert(RiccatiNotApplicable::XMinEig {
                    gamma: gt,
                    lambda_min: sol.x_min_eig(gt),
                    x_min: c.x_min_eig,
                });
                continue;
            }
            let Ok(llt) = sol.p.llt(Side::Lower) else {
                *last_reason = format!("P is singular at γ = {gt:.6e} with δ = {rel:e}");
                continue;
            };
            let x = sym((llt.inverse() * gt).as_ref());
            let y = &sol.k * &x;
            let design = StateFeedbackDesign {
                k: sol.k,
                gamma: gt,
                gamma_solver: gt,
                x,
                y,
                decay_rate: c.decay_rate,
                gain_max: None,
                include_d11: true,
                synthesis_plant: sp.clone(),
                discrete: None,
                solve: info(SolveStatus::Optimal, *steps),
                strict_margin_used: rel,
                refinements: 0,
                recentrings: 0,
                method: SynthesisMethod::Riccati,
                method_note: None,
            };
            let cert = check_certificate(&design)?;
            if !cert.lmi_checks_passed {
                *last_reason = cert.reason.unwrap_or_default();
                continue;
            }
            if let Some(xmax) = c.x_max_eig {
                if cert.x_max_eig > xmax {
                    return Ok(Level::Refused(RiccatiNotApplicable::XMaxEig {
                        gamma: gt,
                        lambda_max: cert.x_max_eig,
                        x_max: xmax,
                    }));
                }
            }
            if cert.x_min_eig < c.x_min_eig {
                // A smaller δ gives a smaller P, so a larger X: go on.
                x_min_fail.get_or_insert(RiccatiNotApplicable::XMinEig {
                    gamma: gt,
                    lambda_min: cert.x_min_eig,
                    x_min: c.x_min_eig,
                });
                continue;
            }
            let gc = cert.gamma_certified.unwrap_or(f64::INFINITY);
            // The definition of certified (docs/method.md §4) also asks the recomputed
            // norm to be below γ_c: a point with almost no room in Ψ can pass the Cholesky
            // test within its rounding floor and still miss that.
            let norm = sp
                .closed_loop(design.k.as_ref())
                .ok()
                .and_then(|cl| s2c_verify::hinf_norm(&cl, &Default::default()).ok())
                .map_or(f64::INFINITY, |h| h.value);
            if greater(norm, gc * (1.0 + crate::certificate::HINF_CHECK_TOL)) || norm.is_nan() {
                *last_reason = format!(
                    "the recomputed ‖T_zw‖∞ = {norm:.10e} exceeds γ_c = {gc:.10e} at γ = {gt:.6e}, δ = {rel:e}"
                );
                continue;
            }
            if found.as_ref().is_none_or(|(g, _)| gc < *g) {
                found = Some((gc, design));
            }
            if gc <= gt * (1.0 + 1e-12) {
                break;
            }
        }
        Ok(match (found, x_min_fail) {
            (Some((gc, d)), _) => Level::Pass(gc, Box::new(d)),
            (None, Some(why)) => Level::XMin(why),
            (None, None) => Level::Fail,
        })
    };
    let mut previous: Option<f64> = None;
    for &gt in &levels {
        if let Some(gmax) = c.gamma_max {
            if gt > gmax {
                break;
            }
        }
        match try_level(gt, &mut steps, &mut last_reason)? {
            Level::Fail => {}
            Level::Refused(why) => return Ok(RiccatiOutcome::NotApplicable(why)),
            // The γ search puts hi where λ_min(X₊) meets the bound, so the regularised
            // points of the first levels may miss it by construction: go on up the ladder,
            // and judge by the level that passes (below).
            Level::XMin(why) => {
                x_min_violation.get_or_insert(why);
            }
            Level::Pass(mut best_gc, found) => {
                let mut best = *found;
                // Between the last level that failed and this one, a few geometric
                // bisection steps find a lower passing level.
                if let Some(mut lo) = previous {
                    let mut hi_t = gt;
                    for _ in 0..REFINE_STEPS {
                        let mid = (lo * hi_t).sqrt();
                        if !(mid > lo && mid < hi_t) {
                            break;
                        }
                        match try_level(mid, &mut steps, &mut last_reason)? {
                            Level::Pass(gc, d) => {
                                if gc < best_gc {
                                    best = *d;
                                    best_gc = gc;
                                }
                                hi_t = mid;
                            }
                            _ => lo = mid,
                        }
                    }
                }
                best.solve = info(SolveStatus::Optimal, steps);
                // A point the X bound pushed more than X_MIN_SLACK above the search's level
                // is conservative: auto solves the LMI instead, which may do better.
                let pushed = best_gc > hi * (1.0 + X_MIN_SLACK);
                if let (true, Some(why)) = (pushed, &x_min_violation) {
                    if !conservative_ok {
                        return Ok(RiccatiOutcome::NotApplicable(why.clone()));
                    }
                    if let RiccatiNotApplicable::XMinEig {
                        lambda_min, gamma, ..
                    } = why
                    {
                        best.method_note = Some(format!(
                            "x_min_eig = {:.3e} is active: the least Riccati level {gamma:.6e} \
                             had λ_min(X) = {lambda_min:.3e}, so this point is conservative",
                            c.x_min_eig
                        ));
                    }
                }
                return Ok(RiccatiOutcome::Design(best));
            }
        }
        previous = Some(gt);
    }
    if let Some(why) = x_min_violation {
        return Ok(RiccatiOutcome::NotApplicable(why));
    }
    Ok(RiccatiOutcome::NotApplicable(
        RiccatiNotApplicable::NotCertified {
            gamma_lo: levels.first().copied().unwrap_or(hi),
            gamma_hi: levels.last().copied().unwrap_or(hi),
            reason: last_reason,
        },
    ))
}
