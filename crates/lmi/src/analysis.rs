//! Certificates for a **fixed** gain K (docs/method.md §5a).
//!
//! The delivered controller must have each requirement certified for that K, not for the
//! synthesis point. With the closed loop `T_zw = (A_cl, B1, C_cl, D11)`,
//! `A_cl = A + B K`, `C_cl = C1 + D12 K` (`s2c_lti::Plant::closed_loop`), this module
//! computes three certificates, each from one matrix in f64 and each re-checked at that
//! matrix by Cholesky factorisation with a rounding floor (as in [`crate::certificate`]):
//! a certificate that fails its re-check is reported as absent, never as passed.
//!
//! # 1. H∞ level γ_a: the analysis bounded-real lemma ([`hinf_certificate`])
//!
//! The variable is X = Xᵀ only (K is fixed). Continuous time:
//!
//! ```text
//! Ψ_a(X, γ) = [ A_clᵀX + X A_cl   X B1    C_clᵀ ]
//!             [ B1ᵀX              −γ I    D11ᵀ  ]  ≺ 0,     X ≻ 0
//!             [ C_cl              D11     −γ I  ]
//! ```
//!
//! Discrete time (`x[k+1] = A_cl x[k] + B1 w[k]`):
//!
//! ```text
//! Ψ_a(X, γ) = [ A_clᵀX A_cl − X   A_clᵀX B1         C_clᵀ ]
//!             [ B1ᵀX A_cl         B1ᵀX B1 − γ I     D11ᵀ  ]  ≺ 0,     X ≻ 0
//!             [ C_cl              D11               −γ I  ]
//! ```
//!
//! Either proves ‖T_zw‖∞ < γ (the Schur complement of the −γI block, times γ, is the
//! usual bounded-real inequality in P = γX; Boyd et al. 1994, §2.7.3). The level γ_a
//! is the smallest γ′ for which both `X − f I` and `−Ψ_a(X, γ′) − f(γ′) I` factor by
//! Cholesky at the returned X, f being the rounding floor (found by bisection; Ψ_a
//! depends on γ′ only through −γ′I on its diagonal, so the test is monotone in γ′).
//!
//! **How X is found** (robust on the 18 bundled COMPleib loops, see the crate's tests).
//! First the loop is *scaled* by powers of two, so that every scaled matrix is exact in
//! f64: w and z by s ≈ γ_ref^(−1/2) (the level becomes ≈ 1; HF2D12's is 1e6) and the
//! states by a diagonal T from the observability Gramian. `diag(T, sI, sI)` is then an
//! exact congruence, `Ψ_a(X, γ) ≺ 0 ⟺ Ψ̂_a(TᵀXT, s²γ) ≺ 0`, and the Cholesky re-check
//! runs on the scaled loop (a power-of-two diagonal scaling does not change the
//! rounding of a Cholesky factorisation, only the floor's weights). On it:
//!
//! 1. the SDP `min γ  s.t.  −Ψ_a(X, γ) ⪰ ε (1 + γ) I` (clarabel through
//!    [`crate::LmiProblem`]), then the Cholesky bisection of γ′ at its X;
//! 2. when that level is not within `gamma_rel_tol` of the reference γ_ref (the
//!    caller's norm hint if given, else the SDP's γ), a *centring* SDP at the fixed level
//!    γ_t = γ_ref (1 + centre_offset): `max t  s.t.  −Ψ_a(X, γ_t) ⪰ t I, t ≤ γ_t`. Its X
//!    is the most interior point at γ_t, so the f64 re-check passes there with room, and
//!    the bisection then finds γ_a ∈ [‖T_zw‖∞, γ_t];
//! 3. while the best level is still not within `centre_offset` of γ_ref: the same two
//!    SDPs in a full change of coordinates formed in f64, first the balanced frame
//!    (both Gramians equal and diagonal), then the frame of the observability Gramian,
//!    then (up to three times) the frame of the best X so far (in which it becomes I),
//!    each X mapped back and re-checked on the scaled loop; finally the loop as given,
//!    unscaled. On 17 of the 18 bundled designs step 1 is enough.
//!
//! The lowest level that passes is returned. The hint is only a place to look: it enters
//! no check, and a wrong hint only costs tightness. With the hint ‖T_zw‖∞ from
//! `s2c_verify::hinf_norm`, γ_a ≤ ‖T_zw‖∞ (1 + 1e-5) on every bundled loop but one: the
//! synthesis design of HF2D14, whose A_cl has entries ≈ 1e7 against eigenvalues of −2 to
//! −29 (a near-cancelling gain, ‖K‖ ≈ 1e6), is certified only ≈ 15 % above its norm: the
//! re-check's rounding floor there (≈ 1.1e-6, from 4(m + 1)u·‖Â_cl‖‖X̂‖) exceeds the
//! room the LMI leaves below that level, in every frame tried (the SDPs themselves agree
//! on ≈ 6.06e5 against the norm 5.27e5). An unstable A_cl gives no certificate (a reason),
//! not an error.
//!
//! # 2. Envelope (κ, α) ([`min_envelope`], [`settling_envelope`], [`envelope_curve`])
//!
//! For a rate α ≥ 0, the smallest κ with
//!
//! ```text
//! I ⪯ P ⪯ κ I,    A_clᵀP + P A_cl + 2α P ⪯ 0            (continuous)
//!                 A_clᵀP A_cl ⪯ ρ² P,  ρ = e^(−α ts)       (discrete)
//! ```
//!
//! is the SDP `min t  s.t.  P ⪰ I, t I − P ⪰ 0`, the decay inequality with a small
//! margin `ε s I` (s the size of its terms). Then V = xᵀPx decays like e^(−2αt), so
//!
//! ```text
//! ‖x(t)‖ ≤ √κ e^(−α t) ‖x(0)‖        for every t ≥ 0 (discrete: t = k ts).
//! ```
//!
//! The re-check at the returned P: the decay inequality factors by Cholesky with the
//! rounding floor, and κ = u/ℓ is computed from bounds that factor, `P − ℓ I ≻ 0` and
//! `u I − P ≻ 0` (ℓ, u the extreme eigenvalues of P moved outward by twice the floor),
//! rounded up. So κ does not rely on the solver having met `P ⪰ I`.
//!
//! Attempts, in order, until one passes: the SDP on A_cl as given; in continuous time on
//! c·A_cl with c a power of two near 1/‖A_cl‖_F (the inequality is homogeneous in (A, α),
//! so this is exact); the SDP in the frame of the Lyapunov solution at α (P = L P̃ Lᵀ,
//! mapped back and re-checked); each with up to `margin_retries` ten-fold margins. If no
//! SDP point passes, the Lyapunov solution `(A_cl + αI)ᵀP + P(A_cl + αI) = −I` itself is a
//! feasible P: its cond(P) is a valid κ, not the smallest, and the envelope says so
//! (`optimal = false`). Of the 18 bundled designs only HF2D14's (‖A_cl‖ ≈ 1e7) needs it.
//!
//! - **Overshoot** ([`Envelope::overshoot_bound`]): max_t ‖x(t)‖/‖x(0)‖ − 1 ≤ √κ − 1, at
//!   any α; κ is smallest (the bound tightest) at α = 0.
//! - **Settling** ([`Envelope::settling_bound`]): for t ≥ T = (ln 50 + ½ ln κ)/α,
//!   ‖x(t)‖ ≤ 0.02 ‖x(0)‖ ≤ 0.02 max‖x‖, so no sample from T on leaves the 2 % band of
//!   docs/method.md §4. The Monte Carlo settling time is the first *sample* time after
//!   the last sample outside the band (`s2c_verify::trial_metrics`), so it can exceed T
//!   by up to one step: on the grid t_k = k·dt it is at most ⌈T/dt⌉·dt, which is what
//!   `settling_bound(Some(dt))` returns (computed as `k as f64 * dt`, the expression the
//!   Monte Carlo uses, with ⌈·⌉ taken with a 1e-12 relative allowance upward). With that
//!   rounding, "no Monte Carlo settling measurement exceeds its certified bound" holds
//!   exactly. For a discrete loop use `dt = ts`.
//! - [`settling_envelope`] picks α ∈ (0, decay rate of A_cl) minimising T: a grid of
//!   `settling_grid` rates, then golden-section refinement around the best grid point
//!   (`settling_refinements` steps), one SDP per point.
//! - [`envelope_curve`] returns κ*(α) on the grid α_i = i·α_max/N, i = 0..N−1
//!   (N = `curve_points`), the trade-off evidence for a report.
//!
//! # 3. Decay rate ([`decay_certificate`])
//!
//! P ≻ 0 with `(A_cl + αI)ᵀP + P(A_cl + αI) ≺ 0` (discrete: `A_clᵀ P A_cl ≺ ρ² P`), which
//! proves every pole has Re λ < −α (|λ| < ρ). P is the solution of the Lyapunov
//! equation with Q = I for the shifted matrix (solved here by its Kronecker form, up to
//! [`LYAPUNOV_MAX_STATES`] states), re-checked by Cholesky; if that check fails (α very
//! close to the decay rate), the envelope SDP at α, with its strict margin, is tried.
//! No strict certificate exists at the poles' own rate, and close to it P becomes
//! ill-conditioned: on the 18 bundled designs the certificate holds at
//! α = decay·(1 − 1e-5) for every loop and at decay·(1 − 1e-6) for all but NN3 (whose
//! loop has κ*(0) ≈ 4e6). A requirement met with less room than that is `met (measured)`.
//!
//! # References
//! - S. Boyd, L. El Ghaoui, E. Feron and V. Balakrishnan, *Linear Matrix Inequalities in
//!   System and Control Theory*, SIAM 1994: §2.7.3 (bounded-real lemma), §5.1
//!   (quadratic stability and decay rate, from which the envelope follows).
//! - B. C. Moore, *Principal component analysis in linear systems: controllability,
//!   observability, and model reduction*, IEEE TAC 26(1), 1981 (the balanced frame).
//! - P. Gahinet and P. Apkarian, *A linear matrix inequality approach to H∞ control*,
//!   Int. J. Robust Nonlinear Control 4(4), 1994 (discrete bounded-real lemma).
//! - N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM 2002,
//!   §3.5 and Thm 10.3 (the rounding floor's heuristic).
//! - docs/method.md §4 and §5a of this project.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use s2c_lti::{StateSpace, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::error::{LmiError, Result};
use crate::expr::MatExpr;
use crate::problem::{LmiProblem, SolveStatus, SolverSettings};

/// The settling band of docs/method.md §4 (2 % of the peak).
pub const SETTLING_BAND: f64 = 0.02;

/// The largest A_cl for which [`decay_certificate`] solves the Lyapunov equation by its
/// Kronecker form (n² unknowns); larger loops go straight to the envelope SDP.
pub const LYAPUNOV_MAX_STATES: usize = 40;

/// Options of the fixed-gain certificates (module docs). Every field has a default.
///
/// ```
/// let o = s2c_lmi::AnalysisOptions::default();
/// assert!(o.validate().is_ok());
/// let bad = s2c_lmi::AnalysisOptions { centre_offset: -1.0, ..o };
/// assert!(bad.validate().unwrap_err().to_string().contains("centre_offset"));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AnalysisOptions {
    /// Relative margin ε of the strict inequalities in the SDPs: the BRL is solved with
    /// `−Ψ_a ⪰ ε (1 + γ) I`, the envelope's decay inequality with `ε s I`, s the size of
    /// its terms (default 1e-9).
    #[serde(with = "s2c_json::float")]
    pub strict_margin: f64,
    /// The centring level γ_t = γ_ref (1 + centre_offset) (default 2e-6).
    #[serde(with = "s2c_json::float")]
    pub centre_offset: f64,
    /// The first SDP's level is kept without centring when it is within
    /// γ_ref (1 + gamma_rel_tol) (default 1e-6).
    #[serde(with = "s2c_json::float")]
    pub gamma_rel_tol: f64,
    /// The bisection of γ′ looks up to γ_ref (1 + gamma_search_factor) (default 1: a
    /// loose certificate is still reported; its level says how loose).
    #[serde(with = "s2c_json::float")]
    pub gamma_search_factor: f64,
    /// Re-solves of the envelope SDP with a ten times larger margin when its point fails
    /// the re-check (default 3).
    pub margin_retries: u32,
    /// Grid points of [`settling_envelope`] (default 12, at least 2).
    pub settling_grid: usize,
    /// Golden-section steps of [`settling_envelope`] after the grid (default 16).
    pub settling_refinements: usize,
    /// Points of [`envelope_curve`] (default 12, at least 2).
    pub curve_points: usize,
    /// The conic solver's settings.
    pub solver: SolverSettings,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            strict_margin: 1e-9,
            centre_offset: 2e-6,
            gamma_rel_tol: 1e-6,
            gamma_search_factor: 1.0,
            margin_retries: 3,
            settling_grid: 12,
            settling_refinements: 16,
            curve_points: 12,
            solver: SolverSettings::default(),
        }
    }
}

impl AnalysisOptions {
    /// Checks every field, naming the first bad one ([`LmiError::InvalidOption`]).
    pub fn validate(&self) -> Result<()> {
        let bad =
            |option: &'static str, reason: String| Err(LmiError::InvalidOption { option, reason });
        for (option, v, lo, hi) in [
            ("strict_margin", self.strict_margin, 0.0, 1e-2),
            ("centre_offset", self.centre_offset, 1e-14, 0.1),
            ("gamma_rel_tol", self.gamma_rel_tol, 0.0, 0.1),
            ("gamma_search_factor", self.gamma_search_factor, 1e-12, 1e6),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return bad(
                    option,
                    format!("must be finite and in [{lo:e}, {hi:e}], got {v}"),
                );
            }
        }
        if self.settling_grid < 2 {
            return bad(
                "settling_grid",
                format!("must be at least 2, got {}", self.settling_grid),
            );
        }
        if self.curve_points < 2 {
            return bad(
                "curve_points",
                format!("must be at least 2, got {}", self.curve_points),
            );
        }
        if self.margin_retries > 20 {
            return bad(
                "margin_retries",
                format!("must be at most 20, got {}", self.margin_retries),
            );
        }
        if self.settling_refinements > 200 {
            return bad(
                "settling_refinements",
                format!("must be at most 200, got {}", self.settling_refinements),
            );
        }
        self.solver.validate()
    }
}

/// The analysis bounded-real-lemma certificate of a fixed closed loop (module docs, §1).
///
/// In JSON, non-finite margins follow the `s2c_json` convention.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct HinfCertificate {
    /// The loop's time domain.
    pub time: TimeDomain,
    /// The certified level γ_a ≥ ‖T_zw‖∞, or `None` when no certificate was found.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_a: Option<f64>,
    /// The caller's hint ‖T_zw‖∞ (where the search looked; no check uses it).
    #[serde(with = "s2c_json::float_opt")]
    pub hinf_hint: Option<f64>,
    /// λ_min(X) at the certificate (NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub x_min_eig: f64,
    /// λ_max(X) at the certificate (NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub x_max_eig: f64,
    /// λ_max(Ψ_a(X, γ_a)) (negative; NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub lmi_max_eig: f64,
    /// The rounding floor of the Cholesky checks at γ_a, on the scaled loop the check ran
    /// on (NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub rounding_floor: f64,
    /// Status of the SDP whose X certifies (`None` when no SDP returned a point).
    pub solve_status: Option<SolveStatus>,
    /// SDPs solved.
    pub solves: u32,
    /// X, row by row (empty when absent).
    pub x: Vec<Vec<f64>>,
    /// Why there is no certificate (or a note).
    pub reason: Option<String>,
}

impl HinfCertificate {
    /// `true` when γ_a exists.
    pub fn is_certified(&self) -> bool {
        self.gamma_a.is_some()
    }
}

/// A certified state envelope ‖x(t)‖ ≤ √κ e^(−αt) ‖x(0)‖ (module docs, §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Envelope {
    /// The loop's time domain.
    pub time: TimeDomain,
    /// The rate α ≥ 0 (discrete: ρ = e^(−α ts)).
    #[serde(with = "s2c_json::float")]
    pub alpha: f64,
    /// The certified κ ≥ 1, or `None` when none was found or the re-check failed.
    #[serde(with = "s2c_json::float_opt")]
    pub kappa: Option<f64>,
    /// The lower eigenvalue bound ℓ with P − ℓI ≻ 0 (NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub p_lower: f64,
    /// The upper eigenvalue bound u with uI − P ≻ 0 (NaN when absent).
    #[serde(with = "s2c_json::float")]
    pub p_upper: f64,
    /// λ_max of the decay inequality at P (`A_clᵀP + P A_cl + 2αP` or
    /// `A_clᵀ P A_cl − ρ² P`; NaN when no point).
    #[serde(with = "s2c_json::float")]
    pub decay_max_eig: f64,
    /// The largest rounding floor of the re-checks, for the (possibly power-of-two
    /// scaled) inequality that was checked (NaN when no point).
    #[serde(with = "s2c_json::float")]
    pub rounding_floor: f64,
    /// Status of the last SDP (`None` when none was solved).
    pub solve_status: Option<SolveStatus>,
    /// P, row by row (empty when absent).
    pub p: Vec<Vec<f64>>,
    /// κ is the SDP's minimum at α (up to its tolerance and margin); `false` when P is
    /// the Lyapunov fallback (module docs), a valid bound but not the smallest.
    pub optimal: bool,
    /// Why there is no κ (or, with the Lyapunov fallback, why it was used).
    pub reason: Option<String>,
}

/// The 2 % settling bound of an envelope √κ e^(−αt): T = (ln 50 + ½ ln κ)/α, and with
/// `dt = Some(step)` on the sample grid, ⌈T/dt⌉·dt, which no Monte Carlo settling
/// measurement at that step exceeds ([`Envelope::settling_bound`]). `None` at α ≤ 0, NaN,
/// or a step that is not finite and positive.
///
/// ```
/// let t = s2c_lmi::analysis::settling_time_bound(1.0, 0.5, None).unwrap();
/// assert!((t - 50f64.ln() / 0.5).abs() < 1e-12);
/// ```
pub fn settling_time_bound(kappa: f64, alpha: f64, dt: Option<f64>) -> Option<f64> {
    if alpha.is_nan() || alpha <= 0.0 {
        return None;
    }
    let t = ((1.0 / SETTLING_BAND).ln() + 0.5 * kappa.ln()) / alpha;
    match dt {
        None => Some(t),
        Some(dt) if dt.is_finite() && dt > 0.0 => {
            let k = (t / dt * (1.0 + 1e-12)).ceil().max(0.0);
            Some(k * dt)
        }
        Some(_) => None,
    }
}

impl Envelope {
    /// √κ − 1: no trajectory's ‖x(t)‖/‖x(0)‖ − 1 exceeds it (`None` without κ).
    pub fn overshoot_bound(&self) -> Option<f64> {
        self.kappa.map(|k| (k.sqrt() - 1.0).max(0.0))
    }

    /// The 2 % settling bound T = (ln 50 + ½ ln κ)/α (`None` without κ or at α = 0).
    ///
    /// With `dt = Some(step)` the bound on the sample grid, ⌈T/dt⌉·dt, which no Monte
    /// Carlo settling measurement at that step exceeds (module docs); a discrete loop's
    /// measurements are on its own grid, `dt = ts`.
    ///
    /// ```
    /// use faer::mat;
    /// use s2c_lti::TimeDomain;
    /// let a = mat![[-1.0, 0.0], [0.0, -2.0]];
    /// let e = s2c_lmi::min_envelope(a.as_ref(), TimeDomain::Continuous, 0.5, &Default::default())
    ///     .unwrap();
    /// // A normal matrix: P = I works at every α ≤ 1, so κ = 1.
    /// assert!((e.kappa.unwrap() - 1.0).abs() < 1e-6);
    /// let t = e.settling_bound(None).unwrap();
    /// assert!((t - 50f64.ln() / 0.5).abs() < 1e-5);
    /// let on_grid = e.settling_bound(Some(0.01)).unwrap();
    /// assert!(on_grid >= t && on_grid < t + 0.01 + 1e-12);
    /// ```
    pub fn settling_bound(&self, dt: Option<f64>) -> Option<f64> {
        settling_time_bound(self.kappa?, self.alpha, dt)
    }

    /// The envelope's bound on ‖x(t)‖/‖x(0)‖ at time t ≥ 0 (`None` without κ).
    pub fn bound_at(&self, t: f64) -> Option<f64> {
        self.kappa.map(|k| k.sqrt() * (-self.alpha * t).exp())
    }

    /// P as a matrix (0 × 0 when absent).
    pub fn p_matrix(&self) -> Mat<f64> {
        rows_to_mat(&self.p)
    }
}

/// A decay-rate certificate (module docs, §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct DecayCertificate {
    /// The loop's time domain.
    pub time: TimeDomain,
    /// The rate α that was certified (or not).
    #[serde(with = "s2c_json::float")]
    pub alpha: f64,
    /// The re-check passed: every pole has Re λ < −α (discrete: |λ| < e^(−α ts)).
    pub certified: bool,
    /// −λ_max(L)/λ_max(P) at the certificate, L the decay inequality's left side
    /// (`(A_cl + αI)ᵀP + P(A_cl + αI)`, or `A_clᵀ P A_cl − ρ² P`): positive when certified,
    /// and then it proves decay ≥ α + margin/2 in continuous time (NaN when no P).
    #[serde(with = "s2c_json::float")]
    pub margin: f64,
    /// Why `certified` is false.
    pub reason: Option<String>,
}

// ---------------------------------------------------------------------------------------
// f64 helpers (the same conventions as crate::certificate).

fn sym_min_max(m: MatRef<'_, f64>) -> (f64, f64) {
    match m.self_adjoint_eigenvalues(Side::Lower) {
        Ok(ev) if !ev.is_empty() => (ev[0], ev[ev.len() - 1]),
        _ => (f64::NAN, f64::NAN),
    }
}

fn frobenius(m: MatRef<'_, f64>) -> f64 {
    m.norm_l2()
}

/// Whether `m − floor·I` factors by Cholesky.
fn is_pd_above(m: MatRef<'_, f64>, floor: f64) -> bool {
    let n = m.nrows();
    let shifted = Mat::from_fn(n, n, |i, j| m[(i, j)] - if i == j { floor } else { 0.0 });
    if (0..n).any(|j| (0..n).any(|i| !shifted[(i, j)].is_finite())) {
        return false;
    }
    shifted.llt(Side::Lower).is_ok()
}

/// `4 (m + 1) u · scale`, the rounding floor of [`crate::certificate`].
fn rounding_floor(m: usize, scale: f64) -> f64 {
    4.0 * (m as f64 + 1.0) * f64::EPSILON * scale
}

fn symmetrised(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn mat_to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn rows_to_mat(rows: &[Vec<f64>]) -> Mat<f64> {
    let n = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    Mat::from_fn(n, c, |i, j| rows[i].get(j).copied().unwrap_or(f64::NAN))
}

/// A_cl square, non-empty and finite.
fn check_state_matrix(a: MatRef<'_, f64>) -> Result<()> {
    if a.nrows() != a.ncols() || a.nrows() == 0 {
        return Err(LmiError::NotSquare {
            matrix: "A_cl",
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if !a[(i, j)].is_finite() {
                return Err(LmiError::NonFinite {
                    what: format!("A_cl, entry ({i}, {j})"),
                    value: a[(i, j)],
                });
            }
        }
    }
    Ok(())
}

fn check_alpha(alpha: f64) -> Result<()> {
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(LmiError::InvalidArgument {
            argument: "alpha",
            reason: format!("the decay rate must be non-negative and finite, got {alpha}"),
        });
    }
    Ok(())
}

/// The decay rate of A_cl (−max Re λ, or −ln ρ / ts), or a reason.
fn loop_decay(a: MatRef<'_, f64>, time: TimeDomain) -> Result<f64> {
    Ok(s2c_lti::decay_rate(a, time)?)
}

// ---------------------------------------------------------------------------------------
// 1. The analysis bounded-real lemma.

/// Ψ_a(X, γ) of the module docs in f64.
fn psi_a(sys: &StateSpace, x: &Mat<f64>, gamma: f64) -> Mat<f64> {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let (n, nw, nz) = (a.nrows(), b.ncols(), c.nrows());
    let m = n + nw + nz;
    let mut psi = Mat::<f64>::zeros(m, m);
    let (top, cross, low) = match sys.time() {
        TimeDomain::Continuous => {
            let xa = x * a;
            let top = Mat::from_fn(n, n, |i, j| xa[(i, j)] + xa[(j, i)]);
            (top, x * b, Mat::<f64>::zeros(nw, nw))
        }
        TimeDomain::Discrete { .. } => {
            let xa = x * a;
            let atxa = symmetrised(&(a.transpose() * &xa));
            let top = Mat::from_fn(n, n, |i, j| atxa[(i, j)] - x[(i, j)]);
            let xb = x * b;
            (
                top,
                a.transpose() * &xb,
                symmetrised(&(b.transpose() * &xb)),
            )
        }
    };
    for j in 0..n {
        for i in 0..n {
            psi[(i, j)] = top[(i, j)];
        }
    }
    for j in 0..nw {
        for i in 0..n {
            psi[(i, n + j)] = cross[(i, j)];
            psi[(n + j, i)] = cross[(i, j)];
        }
        for i in 0..nw {
            psi[(n + i, n + j)] = low[(i, j)];
        }
        psi[(n + j, n + j)] -= gamma;
    }
    for i in 0..nz {
        for j in 0..n {
            psi[(n + nw + i, j)] = c[(i, j)];
            psi[(j, n + nw + i)] = c[(i, j)];
        }
        for j in 0..nw {
            psi[(n + nw + i, n + j)] = d[(i, j)];
            psi[(n + j, n + nw + i)] = d[(i, j)];
        }
        psi[(n + nw + i, n + nw + i)] = -gamma;
    }
    psi
}

/// The rounding floors of the X and Ψ_a checks at `gamma`.
fn brl_floors(sys: &StateSpace, x: &Mat<f64>, gamma: f64) -> (f64, f64) {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let (n, nw, nz) = (a.nrows(), b.ncols(), c.nrows());
    let (fa, fb, fx) = (frobenius(a), frobenius(b), frobenius(x.as_ref()));
    let products = match sys.time() {
        TimeDomain::Continuous => 2.0 * fa * fx + fx * fb,
        TimeDomain::Discrete { .. } => fa * fa * fx + fx + fa * fx * fb + fb * fb * fx,
    } + frobenius(c)
        + frobenius(d);
    let gamma_blocks = (nw + nz) as f64 * gamma.abs();
    (
        rounding_floor(n, fx),
        rounding_floor(n + nw + nz, products + gamma_blocks),
    )
}

/// Whether (X, γ′) passes the Cholesky re-check.
fn brl_passes(sys: &StateSpace, x: &Mat<f64>, gamma: f64) -> bool {
    let (fx, fpsi) = brl_floors(sys, x, gamma);
    is_pd_above(x.as_ref(), fx) && is_pd_above((-psi_a(sys, x, gamma)).as_ref(), fpsi)
}

/// The smallest γ′ ∈ [0, hi] that passes at X, by bisection (`None` if `hi` fails).
fn certified_level(sys: &StateSpace, x: &Mat<f64>, hi: f64) -> Option<f64> {
    if !(hi.is_finite() && hi >= 0.0 && brl_passes(sys, x, hi)) {
        return None;
    }
    if brl_passes(sys, x, 0.0) {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (0.0_f64, hi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if brl_passes(sys, x, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The affine Ψ_a(X, γ) for the variable X; `g(k)` is the k × k expression γ I (a
/// variable γ, or a fixed level).
fn psi_a_expr(sys: &StateSpace, x: &MatExpr, g: &dyn Fn(usize) -> MatExpr) -> Result<MatExpr> {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let (nw, nz) = (b.ncols(), c.nrows());
    let gw = g(nw).scale(-1.0);
    let gz = g(nz).scale(-1.0);
    let cc = MatExpr::constant(c);
    let dd = MatExpr::constant(d);
    match sys.time() {
        TimeDomain::Continuous => {
            let top = x.right_mul(a)?.he()?;
            let btx = x.left_mul(b.transpose())?;
            MatExpr::sym_block(&[
                vec![Some(&top)],
                vec![Some(&btx), Some(&gw)],
                vec![Some(&cc), Some(&dd), Some(&gz)],
            ])
        }
        TimeDomain::Discrete { .. } => {
            let xa = x.right_mul(a)?;
            let top = xa.left_mul(a.transpose())?.he()?.scale(0.5).sub(x)?;
            let btxa = xa.left_mul(b.transpose())?;
            let btxb = x.right_mul(b)?.left_mul(b.transpose())?.he()?.scale(0.5);
            let mid = btxb.add(&gw)?;
            MatExpr::sym_block(&[
                vec![Some(&top)],
                vec![Some(&btxa), Some(&mid)],
                vec![Some(&cc), Some(&dd), Some(&gz)],
            ])
        }
    }
}

/// The power of two nearest to `v > 0` (exponent clamped to ±400, so no overflow).
fn pow2_near(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    2f64.powi((v.log2().round() as i32).clamp(-400, 400))
}

/// A rough scale of ‖T_zw‖∞ without solving anything: max(‖D‖_F, ‖G(0)‖_F) (G(1) in
/// discrete time), 1 when both vanish or cannot be formed. Only used to scale.
fn gain_scale(sys: &StateSpace) -> f64 {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let n = a.nrows();
    // Continuous: G(0) = D − C A⁻¹ B; discrete: G(1) = D + C (I − A)⁻¹ B.
    let m = match sys.time() {
        TimeDomain::Continuous => a.to_owned(),
        TimeDomain::Discrete { .. } => {
            Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 } - a[(i, j)])
        }
    };
    let sol = m.partial_piv_lu().solve(b);
    let cg = c * &sol;
    let g0 = match sys.time() {
        TimeDomain::Continuous => d - &cg,
        TimeDomain::Discrete { .. } => d + &cg,
    };
    let g = frobenius(g0.as_ref());
    let v = if g.is_finite() {
        g.max(frobenius(d))
    } else {
        frobenius(d)
    };
    if v > 0.0 && v.is_finite() {
        v
    } else {
        1.0
    }
}

/// The loop in scaled coordinates: `x = T x̂` with `T = diag(t)` and w, z scaled by s, all
/// powers of two, so that every scaled matrix is exact in f64:
/// `Â = T⁻¹ A T, B̂ = s T⁻¹ B, Ĉ = s C T, D̂ = s² D`. Then `diag(T, sI, sI)` is an exact
/// congruence: `Ψ_a(X, γ) ≺ 0` for the loop ⟺ `Ψ̂_a(TᵀXT, s²γ) ≺ 0` for the scaled one.
struct Scaling {
    sys: StateSpace,
    /// s² (γ̂ = s² γ).
    s2: f64,
    /// The diagonal of T.
    t: Vec<f64>,
}

impl Scaling {
    /// s from the norm scale γ_r (ŝ² γ_r ≈ 1); t from the diagonal of the observability
    /// Gramian of the w/z-scaled loop (so that X̂ ≈ its scaled Gramian has a unit
    /// diagonal), up to [`LYAPUNOV_MAX_STATES`] states.
    fn new(sys: &StateSpace, gamma_r: f64) -> Self {
        let identity = || Scaling {
            sys: sys.clone(),
            s2: 1.0,
            t: vec![1.0; sys.nx()],
        };
        let s = pow2_near(1.0 / gamma_r.sqrt());
        let n = sys.nx();
        let c = sys.c() * s;
        let mut t = vec![1.0; n];
        if n <= LYAPUNOV_MAX_STATES {
            // Aᵀ W + W A = −(Cᵀ C + η I)  (discrete: Aᵀ W A − W = −(...)).
            let ctc = c.transpose() * &c;
            let eta = 1e-8 * (0..n).map(|i| ctc[(i, i)]).fold(0.0, f64::max).max(1e-300);
            let q = Mat::from_fn(n, n, |i, j| ctc[(i, j)] + if i == j { eta } else { 0.0 });
            if let Some(w) = lyapunov_kron_q(sys.a(), q.as_ref(), !sys.time().is_continuous()) {
                if (0..n).all(|i| w[(i, i)] > 0.0) {
                    t = (0..n).map(|i| pow2_near(1.0 / w[(i, i)].sqrt())).collect();
                }
            }
        }
        let a = sys.a();
        let (b, cc, d) = (sys.b(), sys.c(), sys.d());
        let ah = Mat::from_fn(n, n, |i, j| a[(i, j)] * t[j] / t[i]);
        let bh = Mat::from_fn(n, b.ncols(), |i, j| s * b[(i, j)] / t[i]);
        let ch = Mat::from_fn(cc.nrows(), n, |i, j| s * cc[(i, j)] * t[j]);
        let dh = Mat::from_fn(d.nrows(), d.ncols(), |i, j| s * s * d[(i, j)]);
        match StateSpace::new(ah, bh, ch, dh, sys.time()) {
            Ok(scaled) => Scaling {
                sys: scaled,
                s2: s * s,
                t,
            },
            Err(_) => identity(),
        }
    }

    /// X = T⁻ᵀ X̂ T⁻¹ in the loop's coordinates.
    fn x_of(&self, x_hat: &Mat<f64>) -> Mat<f64> {
        let n = x_hat.nrows();
        Mat::from_fn(n, n, |i, j| x_hat[(i, j)] / (self.t[i] * self.t[j]))
    }
}

/// A full change of coordinates `x̂ = L⁻ᵀ x̃` of a (scaled) loop, with `W = L Lᵀ` its
/// observability Gramian (`Aᵀ W + W A = −(Cᵀ C + η I)`), so that X̃ ≈ I. Formed in f64, so
/// not exact: a point X̃ found in it is mapped back, `X̂ = L X̃ Lᵀ`, and checked on the loop.
/// (In general `x̂ = T x̃` and `L = T⁻ᵀ`.)
struct Frame {
    sys: StateSpace,
    l: Mat<f64>,
}

impl Frame {
    fn gramian(sys: &StateSpace) -> Option<Self> {
        let n = sys.nx();
        if n > LYAPUNOV_MAX_STATES {
            return None;
        }
        let c = sys.c();
        let ctc = c.transpose() * c;
        let eta = 1e-8 * (0..n).map(|i| ctc[(i, i)]).fold(0.0, f64::max).max(1e-300);
        let q = Mat::from_fn(n, n, |i, j| ctc[(i, j)] + if i == j { eta } else { 0.0 });
        let w = lyapunov_kron_q(sys.a(), q.as_ref(), !sys.time().is_continuous())?;
        Self::at(sys, &w)
    }

    /// The frame in which `w ≻ 0` becomes I.
    fn at(sys: &StateSpace, w: &Mat<f64>) -> Option<Self> {
        let n = sys.nx();
        let l = w.llt(Side::Lower).ok()?.L().to_owned();
        // L⁻ᵀ by a triangular solve of Lᵀ Z = I.
        let mut l_inv = Mat::<f64>::identity(n, n);
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            l.as_ref(),
            l_inv.as_mut(),
            faer::Par::Seq,
        );
        let l_inv_t = l_inv.transpose().to_owned();
        let a = l.transpose() * sys.a() * &l_inv_t;
        let b = l.transpose() * sys.b();
        let cf = sys.c() * &l_inv_t;
        let sys = StateSpace::new(a, b, cf, sys.d().to_owned(), sys.time()).ok()?;
        Some(Self { sys, l })
    }

    /// The balanced frame (Moore 1981): with `Wc = Lc Lcᵀ`, `Wo = Lo Loᵀ` and
    /// `Loᵀ Lc = U Σ Vᵀ`, `T = Lc V Σ^(−1/2)`, `T⁻¹ = Σ^(−1/2) Uᵀ Loᵀ`, in which both
    /// Gramians equal Σ: the coordinates in which the input–output map is best scaled.
    fn balanced(sys: &StateSpace) -> Option<Self> {
        let n = sys.nx();
        if n > LYAPUNOV_MAX_STATES {
            return None;
        }
        let discrete = !sys.time().is_continuous();
        let regularised = |m: Mat<f64>| {
            let eta = 1e-8 * (0..n).map(|i| m[(i, i)]).fold(0.0, f64::max).max(1e-300);
            Mat::from_fn(n, n, |i, j| m[(i, j)] + if i == j { eta } else { 0.0 })
        };
        let qo = regularised(sys.c().transpose() * sys.c());
        let qc = regularised(sys.b() * sys.b().transpose());
        let wo = lyapunov_kron_q(sys.a(), qo.as_ref(), discrete)?;
        let wc = lyapunov_kron_q(sys.a().transpose(), qc.as_ref(), discrete)?;
        let lo = wo.llt(Side::Lower).ok()?.L().to_owned();
        let lc = wc.llt(Side::Lower).ok()?.L().to_owned();
        let svd = (lo.transpose() * &lc).svd().ok()?;
        let sigma = svd.S().column_vector();
        if (0..n).any(|i| !(sigma[i].is_finite() && sigma[i] > 0.0)) {
            return None;
        }
        let t = Mat::from_fn(n, n, |i, j| (&lc * svd.V())[(i, j)] / sigma[j].sqrt());
        let lou = &lo * svd.U();
        // T⁻ᵀ = Lo U Σ^(−1/2).
        let t_inv_t = Mat::from_fn(n, n, |i, j| lou[(i, j)] / sigma[j].sqrt());
        let a = t_inv_t.transpose() * sys.a() * &t;
        let b = t_inv_t.transpose() * sys.b();
        let cf = sys.c() * &t;
        let sys = StateSpace::new(a, b, cf, sys.d().to_owned(), sys.time()).ok()?;
        Some(Self { sys, l: t_inv_t })
    }

    /// X̂ = L X̃ Lᵀ, symmetrised.
    fn x_back(&self, x_tilde: &Mat<f64>) -> Mat<f64> {
        symmetrised(&(&self.l * x_tilde * self.l.transpose()))
    }
}

/// One SDP's point: X and its status.
struct BrlPoint {
    x: Mat<f64>,
    gamma: f64,
    status: SolveStatus,
}

/// Stage 1: `min γ  s.t.  −Ψ_a(X, γ) ⪰ ε (1 + γ) I, γ ≥ 0`.
fn brl_min_gamma(sys: &StateSpace, opts: &AnalysisOptions) -> Result<Option<BrlPoint>> {
    let n = sys.nx();
    let mut prob = LmiProblem::new();
    let xv = prob.symmetric(n);
    let gamma = prob.scalar();
    let psi = psi_a_expr(sys, &xv.expr(), &|k| gamma.times_identity(k))?;
    let m = psi.shape().0;
    let eps = opts.strict_margin;
    let lhs = psi
        .scale(-1.0)
        .add(&MatExpr::identity(m, -eps))?
        .sub(&gamma.times_identity(m).scale(eps))?;
    prob.psd("analysis bounded-real lemma", &lhs, 0.0)?;
    prob.scalar_ge(&gamma.expr(), 0.0)?;
    prob.minimize(&gamma.expr())?;
    let sol = prob.solve(&opts.solver)?;
    if !sol.info.status.has_solution() {
        return Ok(None);
    }
    Ok(Some(BrlPoint {
        x: sol.symmetric(xv)?,
        gamma: sol.scalar(gamma)?,
        status: sol.info.status,
    }))
}

/// Stage 2: `max t  s.t.  −Ψ_a(X, γ_t) ⪰ t I, t ≤ γ_t` at the fixed level γ_t.
fn brl_centre(sys: &StateSpace, gamma_t: f64, opts: &AnalysisOptions) -> Result<Option<BrlPoint>> {
    let n = sys.nx();
    let mut prob = LmiProblem::new();
    let xv = prob.symmetric(n);
    let t = prob.scalar();
    let psi = psi_a_expr(sys, &xv.expr(), &|k| MatExpr::identity(k, gamma_t))?;
    let m = psi.shape().0;
    let lhs = psi.scale(-1.0).sub(&t.times_identity(m))?;
    prob.psd("analysis bounded-real lemma at γ_t", &lhs, 0.0)?;
    prob.scalar_le(&t.expr(), gamma_t.max(1.0))?;
    prob.minimize(&t.expr().scale(-1.0))?;
    let sol = prob.solve(&opts.solver)?;
    if !sol.info.status.has_solution() || sol.scalar(t)?.is_nan() || sol.scalar(t)? <= 0.0 {
        return Ok(None);
    }
    Ok(Some(BrlPoint {
        x: sol.symmetric(xv)?,
        gamma: gamma_t,
        status: sol.info.status,
    }))
}

/// The least level γ ≤ `hi` that the Lyapunov matrix `x` certifies for the fixed loop
/// `sys` by the Cholesky re-check of `X ≻ 0` and `−Ψ_a(X, γ) ≻ 0` with room for rounding
/// (bisection); `None` when `hi` itself fails or `x` has the wrong size.
pub fn certified_level_at(sys: &StateSpace, x: &Mat<f64>, hi: f64) -> Option<f64> {
    let n = sys.nx();
    if x.nrows() != n || x.ncols() != n {
        return None;
    }
    certified_level(sys, &symmetrised(x), hi)
}

/// [`hinf_certificate`], with a candidate Lyapunov matrix X of the caller's (for example
/// the closed-loop matrix a synthesis LMI produced) tried as well: its level is found by
/// the same Cholesky bisection of `X ≻ 0`, `−Ψ_a(X, γ) ≻ 0` with room for rounding, and
/// the lower of the two certified levels is returned. A candidate of the wrong size, or
/// one that certifies nothing below `hi`, changes nothing.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// let sys = StateSpace::new(mat![[-2.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]],
///                           TimeDomain::Continuous).unwrap();
/// // X = 1 satisfies −4X + (X² + 1)/γ ≤ 0 exactly for γ ≥ 1/2 = ‖T‖∞.
/// let c = s2c_lmi::analysis::hinf_certificate_with(&sys, None, Some(&mat![[1.0]]), 1.0,
///                                                  &Default::default()).unwrap();
/// let g = c.gamma_a.unwrap();
/// assert!(g >= 0.5 && g <= 0.5 * (1.0 + 1e-5), "{g}");
/// ```
pub fn hinf_certificate_with(
    sys: &StateSpace,
    hinf_norm: Option<f64>,
    candidate: Option<&Mat<f64>>,
    hi: f64,
    opts: &AnalysisOptions,
) -> Result<HinfCertificate> {
    let mut cert = hinf_certificate(sys, hinf_norm, opts)?;
    let Some(x) = candidate else {
        return Ok(cert);
    };
    let n = sys.nx();
    if x.nrows() != n || x.ncols() != n || loop_decay(sys.a(), sys.time())? <= 0.0 {
        return Ok(cert);
    }
    let x = symmetrised(x);
    let mut tried = vec![x.clone()];
    // The analysis SDPs once more in the coordinates where the candidate is I
    // (ξ = L⁻ᵀ ξ̂, X = L Lᵀ): the search then starts at its centre, and its X̂ is mapped
    // back (X = L X̂ Lᵀ) and re-checked on the loop as given.
    if let Ok(llt) = x.llt(Side::Lower) {
        let l = llt.L().to_owned();
        let lt = l.transpose().to_owned();
        let r = {
            use faer::linalg::solvers::DenseSolveCore;
            lt.partial_piv_lu().inverse()
        };
        if r.norm_max().is_finite() {
            let framed = StateSpace::new(
                &lt * sys.a() * &r,
                &lt * sys.b(),
                sys.c() * &r,
                sys.d().to_owned(),
                sys.time(),
            );
            if let Ok(framed) = framed {
                let inner = hinf_certificate(&framed, hinf_norm, opts)?;
                if inner.gamma_a.is_some()
                    && inner.x.len() == n
                    && inner.x.iter().all(|r| r.len() == n)
                {
                    let xh = Mat::from_fn(n, n, |i, j| inner.x[i][j]);
                    tried.push(symmetrised(&(&l * xh * l.transpose())));
                }
            }
        }
    }
    for x in tried {
        let Some(level) = certified_level(sys, &x, hi) else {
            continue;
        };
        if cert.gamma_a.is_none_or(|g| level < g) {
            let (fx, fpsi) = brl_floors(sys, &x, level);
            let (x_min, x_max) = sym_min_max(x.as_ref());
            let (_, lmi_max) = sym_min_max(psi_a(sys, &x, level).as_ref());
            cert.gamma_a = Some(level);
            cert.x_min_eig = x_min;
            cert.x_max_eig = x_max;
            cert.lmi_max_eig = lmi_max;
            cert.rounding_floor = fx.max(fpsi);
            cert.solve_status = None;
            cert.x = mat_to_rows(&x);
            cert.reason = Some(
                "certified by the caller's Lyapunov matrix, or by the analysis SDP in its coordinates"
                    .into(),
            );
        }
    }
    Ok(cert)
}

/// The analysis bounded-real-lemma certificate γ_a of a fixed closed loop
/// `sys = (A_cl, B1, C_cl, D11)`, continuous or discrete (module docs, §1).
///
/// `hinf_norm` is an optional hint, the loop's ‖T_zw‖∞ (for example from
/// `s2c_verify::hinf_norm`): the search centres just above it, so that γ_a lands within
/// about `centre_offset` of the norm. No check relies on it; a wrong hint only costs
/// tightness. An unstable loop gives `gamma_a = None` with a reason.
///
/// Errors: invalid options, a NaN or negative hint.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// // ẋ = −2x + w, z = x: ‖T‖∞ = 1/2.
/// let sys = StateSpace::new(mat![[-2.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]],
///                           TimeDomain::Continuous).unwrap();
/// let c = s2c_lmi::hinf_certificate(&sys, None, &Default::default()).unwrap();
/// let g = c.gamma_a.unwrap();
/// assert!(g >= 0.5 && g <= 0.5 * (1.0 + 1e-5), "{g}");
/// ```
pub fn hinf_certificate(
    sys: &StateSpace,
    hinf_norm: Option<f64>,
    opts: &AnalysisOptions,
) -> Result<HinfCertificate> {
    opts.validate()?;
    if let Some(h) = hinf_norm {
        if h.is_nan() || h < 0.0 {
            return Err(LmiError::InvalidArgument {
                argument: "hinf_norm",
                reason: format!("the norm hint must be non-negative, got {h}"),
            });
        }
    }
    let mut cert = HinfCertificate {
        time: sys.time(),
        gamma_a: None,
        hinf_hint: hinf_norm,
        x_min_eig: f64::NAN,
        x_max_eig: f64::NAN,
        lmi_max_eig: f64::NAN,
        rounding_floor: f64::NAN,
        solve_status: None,
        solves: 0,
        x: Vec::new(),
        reason: None,
    };
    let decay = loop_decay(sys.a(), sys.time())?;
    if decay.is_nan() || decay <= 0.0 {
        cert.reason = Some(format!(
            "the closed loop is not stable (decay rate {decay:.6e}): ‖T_zw‖∞ = ∞"
        ));
        return Ok(cert);
    }
    if hinf_norm == Some(f64::INFINITY) {
        cert.reason = Some("the norm hint is +∞ although A_cl is stable; searching anyway".into());
    }
    let hint = hinf_norm.filter(|h| h.is_finite());
    if sys.nu() == 0 || sys.ny() == 0 {
        // No w or no z: T_zw = 0, and Ψ_a is the Lyapunov inequality of a stable A_cl.
        cert.gamma_a = Some(0.0);
        cert.reason = Some("no disturbance input or no performance output: T_zw = 0".into());
        return Ok(cert);
    }

    // The scaled loop first (module docs), the loop as given if that does not certify
    // tightly. Levels are compared in the loop's own γ: level̂ / s².
    let gamma_r = hint.filter(|h| *h > 0.0).unwrap_or_else(|| gain_scale(sys));
    let scaled = Scaling::new(sys, gamma_r);
    let plain = Scaling {
        sys: sys.clone(),
        s2: 1.0,
        t: vec![1.0; sys.nx()],
    };
    let mut best: Option<(f64, BrlPoint, usize)> = None;
    // Candidates: the scaled loop; the scaled loop in the frame of its Gramian (a full
    // change of coordinates, inexact, so its X is mapped back and checked on the scaled
    // loop); the loop as given.
    // Then up to RECENTRINGS frames at the best scaled X so far.
    const RECENTRINGS: usize = 3;
    for candidate in 0..4 + RECENTRINGS {
        let (which, sc) = if candidate < 3 + RECENTRINGS {
            (0, &scaled)
        } else {
            (1, &plain)
        };
        let frame = match candidate {
            0 => None,
            1 => match Frame::balanced(&sc.sys) {
                Some(f) => Some(f),
                None => continue,
            },
            2 => match Frame::gramian(&sc.sys) {
                Some(f) => Some(f),
                None => continue,
            },
            c if c < 3 + RECENTRINGS => {
                let at_best = best.as_ref().filter(|(_, _, w)| *w == 0);
                match at_best.and_then(|(_, p, _)| Frame::at(&sc.sys, &p.x)) {
                    Some(f) => Some(f),
                    None => continue,
                }
            }
            _ => None,
        };
        let ssys = frame.as_ref().map_or(&sc.sys, |f| &f.sys);
        let consider = |best: &mut Option<(f64, BrlPoint, usize)>, p: BrlPoint, r_hat: f64| {
            let hi = r_hat.max(p.gamma) * (1.0 + opts.gamma_search_factor) + f64::MIN_POSITIVE;
            let p = match &frame {
                Some(f) => BrlPoint {
                    x: f.x_back(&p.x),
                    ..p
                },
                None => p,
            };
            if let Some(level_hat) = certified_level(&sc.sys, &p.x, hi) {
                let level = level_hat / sc.s2;
                if std::env::var("S2C_DEBUG").is_ok() {
                    eprintln!(
                        "  candidate {candidate} level {level:.9e} status {:?}",
                        p.status
                    );
                }
                if best.as_ref().is_none_or(|(b, _, _)| level < *b) {
                    *best = Some((level, p, which));
                }
            }
        };
        let first = brl_min_gamma(ssys, opts)?;
        cert.solves += 1;
        // The reference level in the scaled loop's γ̂.
        let r_hat = match (&first, hint) {
            (_, Some(h)) => Some(h * sc.s2),
            (Some(p), None) => Some(p.gamma.max(0.0)),
            (None, None) => None,
        };
        if let Some(p) = first {
            consider(&mut best, p, r_hat.unwrap_or(0.0));
        }
        let tight = |b: &Option<(f64, BrlPoint, usize)>, r_hat: f64| {
            b.as_ref()
                .is_some_and(|(level, _, _)| *level * sc.s2 <= r_hat * (1.0 + opts.gamma_rel_tol))
        };
        if let Some(r_hat) = r_hat {
            if !tight(&best, r_hat) {
                let gamma_t = r_hat * (1.0 + opts.centre_offset) + 1e-12;
                if let Some(p) = brl_centre(ssys, gamma_t, opts)? {
                    consider(&mut best, p, r_hat);
                }
                cert.solves += 1;
            }
            if tight(&best, r_hat * (1.0 + opts.centre_offset)) {
                break;
            }
        }
    }
    match best {
        Some((level, p_hat, which)) => {
            let sc = if which == 0 { &scaled } else { &plain };
            let (fx, fpsi) = brl_floors(&sc.sys, &p_hat.x, level * sc.s2);
            let p = BrlPoint {
                x: sc.x_of(&p_hat.x),
                ..p_hat
            };
            let (x_min, x_max) = sym_min_max(p.x.as_ref());
            let (_, lmi_max) = sym_min_max(psi_a(sys, &p.x, level).as_ref());
            cert.gamma_a = Some(level);
            cert.x_min_eig = x_min;
            cert.x_max_eig = x_max;
            cert.lmi_max_eig = lmi_max;
            cert.rounding_floor = fx.max(fpsi);
            cert.solve_status = Some(p.status);
            cert.x = mat_to_rows(&p.x);
        }
        None => {
            cert.reason = Some(
                "no SDP point passed the Cholesky re-check of X ≻ 0 and −Ψ_a(X, γ) ≻ 0 \
                 with room for rounding"
                    .into(),
            );
        }
    }
    Ok(cert)
}

impl HinfCertificate {
    /// X as a matrix (0 × 0 when absent).
    pub fn x_matrix(&self) -> Mat<f64> {
        rows_to_mat(&self.x)
    }
}

// ---------------------------------------------------------------------------------------
// 2. Envelopes.

/// ρ = e^(−α ts) for a discrete loop.
fn rho_of(alpha: f64, time: TimeDomain) -> f64 {
    match time {
        TimeDomain::Continuous => 1.0,
        TimeDomain::Discrete { ts } => (-alpha * ts).exp(),
    }
}

/// The decay inequality's left side L at P: `AᵀP + PA + 2αP` or `AᵀPA − ρ²P`
/// (⪯ 0 wanted), and the size of its terms.
fn decay_lhs(a: MatRef<'_, f64>, time: TimeDomain, alpha: f64, p: &Mat<f64>) -> (Mat<f64>, f64) {
    let n = a.nrows();
    let (fa, fp) = (frobenius(a), frobenius(p.as_ref()));
    match time {
        TimeDomain::Continuous => {
            let pa = p * a;
            (
                Mat::from_fn(n, n, |i, j| {
                    pa[(i, j)] + pa[(j, i)] + 2.0 * alpha * p[(i, j)]
                }),
                2.0 * fa * fp + 2.0 * alpha * fp,
            )
        }
        TimeDomain::Discrete { .. } => {
            let r2 = rho_of(alpha, time).powi(2);
            let apa = symmetrised(&(a.transpose() * (p * a)));
            (
                Mat::from_fn(n, n, |i, j| apa[(i, j)] - r2 * p[(i, j)]),
                fa * fa * fp + r2 * fp,
            )
        }
    }
}

/// The SDP of the module docs, §2, with margin `margin` on the decay inequality. With a
/// frame `L` (P = L P̃ Lᵀ) it is posed in P̃ for Ã = Lᵀ A L⁻ᵀ, the same constraints by
/// congruence with `M = L⁻¹ L⁻ᵀ` in place of I: `P̃ ⪰ M`, `P̃ ⪯ t M`, decay `⪯ −margin M`;
/// the returned P is mapped back, `L P̃ Lᵀ`.
fn envelope_sdp(
    a: MatRef<'_, f64>,
    time: TimeDomain,
    alpha: f64,
    margin: f64,
    frame: Option<&EnvelopeFrame>,
    opts: &AnalysisOptions,
) -> Result<(Option<Mat<f64>>, SolveStatus)> {
    let n = a.nrows();
    let identity = Mat::<f64>::identity(n, n);
    let (a, m) = match frame {
        Some(f) => (f.a.as_ref(), f.m.as_ref()),
        None => (a, identity.as_ref()),
    };
    let mut prob = LmiProblem::new();
    let pv = prob.symmetric(n);
    let t = prob.scalar();
    let p = pv.expr();
    prob.psd("P >= I", &p.sub(&MatExpr::constant(m))?, 0.0)?;
    prob.psd("P <= t I", &t.times(m).sub(&p)?, 0.0)?;
    let lhs = match time {
        TimeDomain::Continuous => p.right_mul(a)?.he()?.add(&p.scale(2.0 * alpha))?,
        TimeDomain::Discrete { .. } => {
            let r2 = rho_of(alpha, time).powi(2);
            p.right_mul(a)?
                .left_mul(a.transpose())?
                .he()?
                .scale(0.5)
                .sub(&p.scale(r2))?
        }
    };
    let lhs = lhs.add(&MatExpr::constant((m * margin).as_ref()))?;
    prob.nsd("decay inequality", &lhs, 0.0)?;
    prob.minimize(&t.expr())?;
    let sol = prob.solve(&opts.solver)?;
    let status = sol.info.status;
    if !status.has_solution() {
        return Ok((None, status));
    }
    let p = symmetrised(&sol.symmetric(pv)?);
    Ok((
        Some(match frame {
            Some(f) => symmetrised(&(&f.l * &p * f.l.transpose())),
            None => p,
        }),
        status,
    ))
}

/// The frame of [`envelope_sdp`]: `L` from the Lyapunov solution `P₀ = L Lᵀ` of the decay
/// equation at α with Q = I, so that P̃₀ = I satisfies the decay inequality in it.
struct EnvelopeFrame {
    l: Mat<f64>,
    m: Mat<f64>,
    a: Mat<f64>,
}

impl EnvelopeFrame {
    fn new(a: MatRef<'_, f64>, time: TimeDomain, alpha: f64) -> Option<Self> {
        let n = a.nrows();
        if n > LYAPUNOV_MAX_STATES {
            return None;
        }
        let shifted = match time {
            TimeDomain::Continuous => {
                Mat::from_fn(n, n, |i, j| a[(i, j)] + if i == j { alpha } else { 0.0 })
            }
            TimeDomain::Discrete { .. } => {
                let r = rho_of(alpha, time);
                Mat::from_fn(n, n, |i, j| a[(i, j)] / r)
            }
        };
        let p0 = lyapunov_kron(shifted.as_ref(), !time.is_continuous())?;
        let l = p0.llt(Side::Lower).ok()?.L().to_owned();
        let mut l_inv = Mat::<f64>::identity(n, n);
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            l.as_ref(),
            l_inv.as_mut(),
            faer::Par::Seq,
        );
        let m = symmetrised(&(&l_inv * l_inv.transpose()));
        let af = l.transpose() * a * l_inv.transpose();
        let finite = |x: &Mat<f64>| (0..n).all(|j| (0..n).all(|i| x[(i, j)].is_finite()));
        (finite(&m) && finite(&af)).then_some(Self { l, m, a: af })
    }
}

/// The scale of the decay inequality's margin for P ⪰ I.
fn margin_scale(a: MatRef<'_, f64>, time: TimeDomain) -> f64 {
    let fa = frobenius(a);
    match time {
        TimeDomain::Continuous => 1.0 + 2.0 * fa,
        TimeDomain::Discrete { .. } => 1.0 + fa * fa,
    }
}

/// Re-checks an envelope point: `Some((ℓ, u, κ))` when every factorisation passes.
fn recheck_envelope(
    a: MatRef<'_, f64>,
    time: TimeDomain,
    alpha: f64,
    p: &Mat<f64>,
) -> (Option<(f64, f64, f64)>, f64, f64, String) {
    let n = a.nrows();
    let (l_eig, u_eig) = sym_min_max(p.as_ref());
    let fp = rounding_floor(n, frobenius(p.as_ref()));
    let (lhs, scale) = decay_lhs(a, time, alpha, p);
    let (_, decay_max) = sym_min_max(lhs.as_ref());
    let fd = rounding_floor(n, scale);
    let floor = fp.max(fd);
    if !is_pd_above((-&lhs).as_ref(), fd) {
        return (
            None,
            decay_max,
            floor,
            format!(
                "the decay inequality fails its Cholesky re-check at P (λ_max = {decay_max:.3e}, \
                 rounding floor {fd:.3e})"
            ),
        );
    }
    for widen in [2.0, 20.0, 200.0] {
        let l = l_eig - widen * fp;
        let u = u_eig + widen * fp;
        if !(l > 0.0 && u.is_finite()) {
            break;
        }
        let lower = Mat::from_fn(n, n, |i, j| p[(i, j)] - if i == j { l } else { 0.0 });
        let upper = Mat::from_fn(n, n, |i, j| if i == j { u } else { 0.0 } - p[(i, j)]);
        if is_pd_above(lower.as_ref(), fp) && is_pd_above(upper.as_ref(), fp) {
            let kappa = (u / l * (1.0 + 4.0 * f64::EPSILON)).max(1.0);
            return (Some((l, u, kappa)), decay_max, floor, String::new());
        }
    }
    (
        None,
        decay_max,
        floor,
        format!("P is not positive definite with room for rounding (λ_min = {l_eig:.3e})"),
    )
}

fn absent_envelope(time: TimeDomain, alpha: f64, reason: String) -> Envelope {
    Envelope {
        time,
        alpha,
        kappa: None,
        p_lower: f64::NAN,
        p_upper: f64::NAN,
        decay_max_eig: f64::NAN,
        rounding_floor: f64::NAN,
        solve_status: None,
        p: Vec::new(),
        optimal: false,
        reason: Some(reason),
    }
}

/// The smallest certified κ at the rate α for the loop matrix `a_cl` (module docs, §2).
///
/// No κ (a reason) when α is not below the loop's decay rate, when the SDP returns no
/// point, or when the point fails its re-check after `margin_retries` larger margins.
///
/// Errors: `a_cl` not square, empty or not finite ([`LmiError::NotSquare`],
/// [`LmiError::NonFinite`]); α negative or not finite ([`LmiError::InvalidArgument`]);
/// invalid options.
///
/// ```
/// use faer::mat;
/// use s2c_lti::TimeDomain;
/// // A non-normal loop: its trajectories grow before they decay, so κ > 1 even at α = 0.
/// let a = mat![[-1.0, 4.0], [0.0, -1.0]];
/// let e = s2c_lmi::min_envelope(a.as_ref(), TimeDomain::Continuous, 0.0, &Default::default())
///     .unwrap();
/// assert!(e.kappa.unwrap() > 1.5);
/// assert!(s2c_lmi::min_envelope(a.as_ref(), TimeDomain::Continuous, -1.0, &Default::default())
///     .is_err());
/// ```
pub fn min_envelope(
    a_cl: MatRef<'_, f64>,
    time: TimeDomain,
    alpha: f64,
    opts: &AnalysisOptions,
) -> Result<Envelope> {
    opts.validate()?;
    check_state_matrix(a_cl)?;
    check_alpha(alpha)?;
    let decay = loop_decay(a_cl, time)?;
    envelope_checked(a_cl, time, alpha, decay, opts)
}

fn envelope_checked(
    a: MatRef<'_, f64>,
    time: TimeDomain,
    alpha: f64,
    decay: f64,
    opts: &AnalysisOptions,
) -> Result<Envelope> {
    if decay.is_nan() || alpha >= decay {
        return Ok(absent_envelope(
            time,
            alpha,
            format!("α = {alpha:.6e} is not below the loop's decay rate {decay:.6e}"),
        ));
    }
    // In continuous time the inequality is homogeneous in (A, α): if the loop as given
    // fails, it is solved and checked for (c A, c α) with c a power of two near 1/‖A‖_F,
    // exact in f64 (stiff loops such as HF2D14's have entries ≈ 1e7).
    let c = match time {
        TimeDomain::Continuous => pow2_near(1.0 / frobenius(a)),
        TimeDomain::Discrete { .. } => 1.0,
    };
    let mut out = absent_envelope(time, alpha, "no SDP was solved".into());
    // The loop as given, then scaled, then scaled and in the frame of its Lyapunov
    // solution (a congruence formed in f64; P is mapped back and re-checked).
    let attempts: &[(f64, bool)] = if (c - 1.0).abs() < 0.5 {
        &[(1.0, false), (1.0, true)]
    } else {
        &[(1.0, false), (c, false), (c, true)]
    };
    for &(c, framed) in attempts {
        let a_scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| c * a[(i, j)]);
        let (a, alpha_s) = (a_scaled.as_ref(), c * alpha);
        let frame = if framed {
            match EnvelopeFrame::new(a, time, alpha_s) {
                Some(f) => Some(f),
                None => continue,
            }
        } else {
            None
        };
        let mut margin = opts.strict_margin * margin_scale(a, time);
        for _ in 0..=opts.margin_retries {
            let (p, status) = envelope_sdp(a, time, alpha_s, margin, frame.as_ref(), opts)?;
            out.solve_status = Some(status);
            let Some(p) = p else {
                out.reason = Some(format!("the envelope SDP ended with status {status}"));
                break;
            };
            let (ok, decay_max, floor, why) = recheck_envelope(a, time, alpha_s, &p);
            out.decay_max_eig = decay_max / c;
            out.rounding_floor = floor;
            if let Some((l, u, kappa)) = ok {
                out.kappa = Some(kappa);
                out.p_lower = l;
                out.p_upper = u;
                out.p = mat_to_rows(&p);
                out.optimal = true;
                out.reason = None;
                return Ok(out);
            }
            out.reason = Some(why);
            margin = (10.0 * margin).max(1e-12);
        }
    }
    // No SDP point passed: the Lyapunov solution at α (Q = I) is a feasible P, so its
    // condition number is a valid, if not the smallest, κ.
    let scales = [1.0, c];
    let scales = if (c - 1.0).abs() < 0.5 {
        &scales[..1]
    } else {
        &scales[..]
    };
    for &c in scales {
        let a_scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| c * a[(i, j)]);
        let (a, alpha_s) = (a_scaled.as_ref(), c * alpha);
        let Some(frame) = EnvelopeFrame::new(a, time, alpha_s) else {
            continue;
        };
        let p = symmetrised(&(&frame.l * frame.l.transpose()));
        let (ok, decay_max, floor, _) = recheck_envelope(a, time, alpha_s, &p);
        if let Some((l, u, kappa)) = ok {
            out.kappa = Some(kappa);
            out.p_lower = l;
            out.p_upper = u;
            out.decay_max_eig = decay_max / c;
            out.rounding_floor = floor;
            out.p = mat_to_rows(&p);
            out.optimal = false;
            out.reason = Some(format!(
                "the SDP found no certified point ({}); κ is cond(P) of the Lyapunov solution \
                 at α: a valid bound, not the smallest",
                out.reason.take().unwrap_or_default()
            ));
            return Ok(out);
        }
    }
    Ok(out)
}

/// The envelope whose α ∈ (0, decay rate) minimises the settling bound
/// (ln 50 + ½ ln κ*(α))/α: a grid, then golden-section refinement (module docs, §2).
///
/// An unstable loop gives an envelope without κ (a reason). Errors as [`min_envelope`].
///
/// ```
/// use faer::mat;
/// use s2c_lti::TimeDomain;
/// let a = mat![[-1.0, 0.0], [0.0, -3.0]];
/// let e = s2c_lmi::settling_envelope(a.as_ref(), TimeDomain::Continuous, &Default::default())
///     .unwrap();
/// // Normal and decay rate 1: κ = 1 up to α → 1, so T → ln 50.
/// let t = e.settling_bound(None).unwrap();
/// assert!(t >= 50f64.ln() && t < 1.1 * 50f64.ln(), "{t}");
/// ```
pub fn settling_envelope(
    a_cl: MatRef<'_, f64>,
    time: TimeDomain,
    opts: &AnalysisOptions,
) -> Result<Envelope> {
    opts.validate()?;
    check_state_matrix(a_cl)?;
    let decay = loop_decay(a_cl, time)?;
    if !(decay > 0.0 && decay.is_finite()) {
        return Ok(absent_envelope(
            time,
            0.0,
            format!("the loop is not stable (decay rate {decay:.6e}): no settling bound"),
        ));
    }
    let mut best: Option<(f64, Envelope)> = None;
    let eval = |alpha: f64, best: &mut Option<(f64, Envelope)>| -> Result<f64> {
        let e = envelope_checked(a_cl, time, alpha, decay, opts)?;
        let t = e.settling_bound(None).unwrap_or(f64::INFINITY);
        if best.as_ref().is_none_or(|(b, _)| t < *b) {
            *best = Some((t, e));
        }
        Ok(t)
    };
    let n = opts.settling_grid;
    let grid: Vec<f64> = (1..=n).map(|i| decay * i as f64 / (n + 1) as f64).collect();
    let mut values = Vec::with_capacity(n);
    for &alpha in &grid {
        values.push(eval(alpha, &mut best)?);
    }
    let i = (0..n)
        .min_by(|&i, &j| values[i].total_cmp(&values[j]))
        .unwrap_or(0);
    if values[i].is_finite() {
        // Golden section on the bracket around the best grid point.
        let mut lo = if i == 0 { 0.0 } else { grid[i - 1] };
        let mut hi = if i + 1 == n { decay } else { grid[i + 1] };
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let mut x1 = hi - phi * (hi - lo);
        let mut x2 = lo + phi * (hi - lo);
        let mut f1 = eval(x1, &mut best)?;
        let mut f2 = eval(x2, &mut best)?;
        for _ in 0..opts.settling_refinements {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - phi * (hi - lo);
                f1 = eval(x1, &mut best)?;
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + phi * (hi - lo);
                f2 = eval(x2, &mut best)?;
            }
        }
    }
    Ok(match best {
        Some((_, e)) => e,
        None => absent_envelope(time, 0.0, "no rate was evaluated".into()),
    })
}

/// The trade-off curve κ*(α) on α_i = i·d/N, i = 0..N−1, with d the loop's decay rate
/// and N = `curve_points` (module docs, §2): one [`min_envelope`] per point, α = 0 first.
///
/// An unstable loop gives an empty curve. Errors as [`min_envelope`].
///
/// ```
/// use faer::mat;
/// use s2c_lti::TimeDomain;
/// let a = mat![[-1.0, 4.0], [0.0, -1.0]];
/// let curve = s2c_lmi::envelope_curve(a.as_ref(), TimeDomain::Continuous, &Default::default())
///     .unwrap();
/// assert_eq!(curve.len(), 12);
/// // κ*(α) does not decrease with α.
/// let k: Vec<f64> = curve.iter().map(|e| e.kappa.unwrap()).collect();
/// assert!(k.windows(2).all(|w| w[1] >= w[0] * (1.0 - 1e-6)));
/// ```
pub fn envelope_curve(
    a_cl: MatRef<'_, f64>,
    time: TimeDomain,
    opts: &AnalysisOptions,
) -> Result<Vec<Envelope>> {
    opts.validate()?;
    check_state_matrix(a_cl)?;
    let decay = loop_decay(a_cl, time)?;
    if !(decay > 0.0 && decay.is_finite()) {
        return Ok(Vec::new());
    }
    let n = opts.curve_points;
    (0..n)
        .map(|i| envelope_checked(a_cl, time, decay * i as f64 / n as f64, decay, opts))
        .collect()
}

// ---------------------------------------------------------------------------------------
// 3. Decay.

/// Solves `ÃᵀP + PÃ = −I` (continuous) or `ÃᵀPÃ − P = −I` (discrete) by its Kronecker
/// form; `None` when the system is singular or the result not finite.
fn lyapunov_kron(at: MatRef<'_, f64>, discrete: bool) -> Option<Mat<f64>> {
    let n = at.nrows();
    lyapunov_kron_q(at, Mat::<f64>::identity(n, n).as_ref(), discrete)
}

/// Solves `ÃᵀP + PÃ = −Q` (continuous) or `ÃᵀPÃ − P = −Q` (discrete), Q symmetric.
fn lyapunov_kron_q(at: MatRef<'_, f64>, q: MatRef<'_, f64>, discrete: bool) -> Option<Mat<f64>> {
    let n = at.nrows();
    let nn = n * n;
    // vec(P) column-major: P_{kl} is unknown k + l n; equation (i, j) is row i + j n.
    let mut m = Mat::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            let r = i + j * n;
            if discrete {
                for l in 0..n {
                    for k in 0..n {
                        m[(r, k + l * n)] += at[(k, i)] * at[(l, j)];
                    }
                }
                m[(r, r)] -= 1.0;
            } else {
                for k in 0..n {
                    m[(r, k + j * n)] += at[(k, i)];
                    m[(r, i + k * n)] += at[(k, j)];
                }
            }
        }
    }
    let rhs = Mat::from_fn(nn, 1, |r, _| -q[(r % n, r / n)]);
    let sol = m.partial_piv_lu().solve(&rhs);
    let p = Mat::from_fn(n, n, |i, j| {
        0.5 * (sol[(i + j * n, 0)] + sol[(j + i * n, 0)])
    });
    (0..n)
        .all(|j| (0..n).all(|i| p[(i, j)].is_finite()))
        .then_some(p)
}

/// Re-checks a decay certificate at P: `Some(margin)` when P ≻ 0 and −L ≻ 0 factor.
fn recheck_decay(a: MatRef<'_, f64>, time: TimeDomain, alpha: f64, p: &Mat<f64>) -> Option<f64> {
    let n = a.nrows();
    let fp = rounding_floor(n, frobenius(p.as_ref()));
    let (lhs, scale) = decay_lhs(a, time, alpha, p);
    let fd = rounding_floor(n, scale);
    if !(is_pd_above(p.as_ref(), fp) && is_pd_above((-&lhs).as_ref(), fd)) {
        return None;
    }
    let (_, l_max) = sym_min_max(lhs.as_ref());
    let (_, p_max) = sym_min_max(p.as_ref());
    Some(-l_max / p_max)
}

/// The decay certificate at α for the loop matrix `a_cl` (module docs, §3): P ≻ 0 with
/// `(A_cl + αI)ᵀP + P(A_cl + αI) ≺ 0` (discrete: `A_clᵀ P A_cl ≺ ρ² P`), re-checked by
/// Cholesky.
///
/// Errors as [`min_envelope`].
///
/// ```
/// use faer::mat;
/// use s2c_lti::TimeDomain;
/// let a = mat![[-1.0, 10.0], [0.0, -2.0]];
/// let opts = Default::default();
/// let c = s2c_lmi::decay_certificate(a.as_ref(), TimeDomain::Continuous, 0.99, &opts).unwrap();
/// assert!(c.certified && c.margin > 0.0);
/// let no = s2c_lmi::decay_certificate(a.as_ref(), TimeDomain::Continuous, 1.01, &opts).unwrap();
/// assert!(!no.certified && no.reason.is_some());
/// ```
pub fn decay_certificate(
    a_cl: MatRef<'_, f64>,
    time: TimeDomain,
    alpha: f64,
    opts: &AnalysisOptions,
) -> Result<DecayCertificate> {
    opts.validate()?;
    check_state_matrix(a_cl)?;
    check_alpha(alpha)?;
    let decay = loop_decay(a_cl, time)?;
    let mut out = DecayCertificate {
        time,
        alpha,
        certified: false,
        margin: f64::NAN,
        reason: None,
    };
    if decay.is_nan() || alpha >= decay {
        out.reason = Some(format!(
            "the loop's decay rate {decay:.6e} is not above α = {alpha:.6e}"
        ));
        return Ok(out);
    }
    let n = a_cl.nrows();
    if n <= LYAPUNOV_MAX_STATES {
        let shifted = match time {
            TimeDomain::Continuous => {
                Mat::from_fn(n, n, |i, j| a_cl[(i, j)] + if i == j { alpha } else { 0.0 })
            }
            TimeDomain::Discrete { .. } => {
                let r = rho_of(alpha, time);
                Mat::from_fn(n, n, |i, j| a_cl[(i, j)] / r)
            }
        };
        let p = lyapunov_kron(shifted.as_ref(), !time.is_continuous());
        if let Some(margin) = p.and_then(|p| recheck_decay(a_cl, time, alpha, &p)) {
            out.certified = true;
            out.margin = margin;
            return Ok(out);
        }
    }
    // The envelope SDP at α has a strict margin on the same inequality.
    let env = envelope_checked(a_cl, time, alpha, decay, opts)?;
    if env.kappa.is_some() {
        if let Some(margin) = recheck_decay(a_cl, time, alpha, &env.p_matrix()) {
            out.certified = true;
            out.margin = margin;
            return Ok(out);
        }
    }
    out.reason = Some(format!(
        "neither the Lyapunov solution nor the envelope SDP passed the Cholesky re-check at \
         α = {alpha:.6e} (decay rate {decay:.6e}){}",
        env.reason.map(|r| format!(": {r}")).unwrap_or_default()
    ));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop whose scaling is not trivial: states of very different sizes, a level far
    /// from 1.
    fn uneven_loop(time: TimeDomain) -> StateSpace {
        let a = faer::mat![[-3.0, 200.0, 0.01], [0.0, -1.5, 0.3], [0.4, -7.0, -90.0]];
        let a = match time {
            TimeDomain::Continuous => a,
            TimeDomain::Discrete { .. } => Mat::from_fn(3, 3, |i, j| a[(i, j)] * 1e-3),
        };
        StateSpace::new(
            a,
            faer::mat![[1.0, 0.0], [0.0, 30.0], [0.5, 0.001]],
            faer::mat![[100.0, 0.0, 1.0], [0.0, 0.01, 2.0]],
            faer::mat![[0.5, 0.0], [0.0, 3.0]],
            time,
        )
        .unwrap()
    }

    /// The claim of the module docs: with powers of two, Ψ̂_a(TᵀXT, s²γ) is *bitwise*
    /// diag(T, sI, sI) Ψ_a(X, γ) diag(T, sI, sI), so the re-check on the scaled loop is the
    /// re-check of the loop's own inequality.
    #[test]
    fn power_of_two_scaling_is_an_exact_congruence() {
        for time in [TimeDomain::Continuous, TimeDomain::discrete(0.1).unwrap()] {
            let sys = uneven_loop(time);
            let sc = Scaling::new(&sys, 1234.5);
            assert!(sc.t.iter().any(|&t| (t - 1.0).abs() > 0.5), "{:?}", sc.t);
            assert!((sc.s2 - 1.0).abs() > 0.5);
            let s = sc.s2.sqrt();
            let x = faer::mat![[2.0, 0.3, -0.1], [0.3, 1.0, 0.2], [-0.1, 0.2, 0.7]];
            let x_hat = Mat::from_fn(3, 3, |i, j| x[(i, j)] * sc.t[i] * sc.t[j]);
            let gamma = 7.25;
            let psi = psi_a(&sys, &x, gamma);
            let psi_hat = psi_a(&sc.sys, &x_hat, sc.s2 * gamma);
            let w = |i: usize| if i < 3 { sc.t[i] } else { s };
            for j in 0..psi.ncols() {
                for i in 0..psi.nrows() {
                    let expected = w(i) * psi[(i, j)] * w(j);
                    assert_eq!(
                        psi_hat[(i, j)].to_bits(),
                        expected.to_bits(),
                        "{time:?} ({i}, {j}): {} vs {expected}",
                        psi_hat[(i, j)]
                    );
                }
            }
            // And X maps back exactly.
            let back = sc.x_of(&x_hat);
            assert!((0..3).all(|j| (0..3).all(|i| back[(i, j)].to_bits() == x[(i, j)].to_bits())));
        }
    }

    /// The bisection returns the threshold: it passes there and fails just below.
    #[test]
    fn certified_level_is_the_threshold() {
        let sys = uneven_loop(TimeDomain::Continuous);
        assert!(sys.is_stable().unwrap());
        let c = hinf_certificate(&sys, None, &AnalysisOptions::default()).unwrap();
        let g = c.gamma_a.unwrap_or_else(|| panic!("{c:?}"));
        let x = c.x_matrix();
        // The X is reported in the loop's coordinates; at γ_a (and not below it) it passes
        // the unscaled check too, up to the floors' different weights: allow 1e-6.
        assert!(brl_passes(&sys, &x, g * (1.0 + 1e-6)), "{c:?}");
        assert!(!brl_passes(&sys, &x, g * (1.0 - 1e-6)), "{c:?}");
    }
}
