//! Independent check of a synthesis certificate (docs/method.md §4).
//!
//! At the returned `(X, Y)` and in plain f64, independent of the solver and of the LMI
//! modelling layer:
//!
//! ```text
//! X ≻ 0                                   (Cholesky of X)
//! −Ψ(X, Y, γ′) ≻ 0                        (Cholesky, with the plant's true D11)
//! −(He(A X + B Y) + 2 α X) ≻ 0            (Cholesky, when α is set)
//! ‖K‖₂ ≤ gain_max (1 + 1e-6)              (SVD of K, when a gain bound is set)
//! ```
//!
//! The certified level γ_c is the smallest γ′ ≥ γ, found by bisection up to γ·(1 + 1e-3),
//! for which the first two factor. Ψ depends on γ′ only through its −γ′I blocks, so γ_c
//! exists whenever `He(A X + B Y) ≺ 0` and γ′ is large enough; a point that needs more
//! than γ·(1 + 1e-3) is refused. Eigenvalues are computed only to report margins.
//!
//! A certificate from the LMI alone is not enough to call a design certified: the
//! H∞ norm of the closed loop must also be recomputed by an independent algorithm and
//! satisfy `‖T_zw‖∞ ≤ γ_c (1 + 1e-8)`. That is the seam [`Certificate::with_hinf_norm`]:
//! until it is called, `certified` is `false` with the reason "H∞ norm not recomputed".
//! The verification crate calls it with its Hamiltonian norm.
//!
//! A design made on the Tustin image of a discrete plant certifies the image only
//! (docs/method.md §3): `certified_image` may be true, `certified` stays false. A design
//! synthesised natively on the discrete plant (docs/method.md §5b) is checked with the
//! discrete bounded-real matrix (X ≻ 0 in both state blocks) and the disk region
//! `[−rX, AX + BY; (AX + BY)ᵀ, −rX] ≺ 0`, and its recomputed norm is the discrete-time
//! ‖T_zw‖∞ of the loop K closes, so it can be `certified`.
//!
//! # References
//! - docs/method.md §3–§4 of this project.
//! - S. Boyd et al., *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994.

use faer::{Mat, MatRef, Side};
use s2c_lti::Plant;
use serde::{Deserialize, Serialize};

use crate::error::{LmiError, Result};
use crate::synthesis::StateFeedbackDesign;

/// How far above the solver's γ the certified level may be sought.
pub const GAMMA_SEARCH_FACTOR: f64 = 1e-3;
/// Relative width at which the search for the certified level γ_c stops (it returns the
/// upper end, a level that passed).
pub const GAMMA_CERTIFIED_TOL: f64 = 1e-13;
/// Relative tolerance of the gain check `‖K‖₂ ≤ gain_max (1 + tol)`.
pub const GAIN_CHECK_TOL: f64 = 1e-6;
/// Relative tolerance of the H∞ cross-check `‖T_zw‖∞ ≤ γ_c (1 + tol)`.
pub const HINF_CHECK_TOL: f64 = 1e-8;

/// The result of checking a design's certificate.
///
/// In JSON, non-finite values (a NaN eigenvalue when a decomposition failed, ...) follow
/// the `s2c_json` convention (`"inf"`, `"-inf"`, `"nan"`), so a certificate reads back as
/// it was written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Certificate {
    /// γ as the solver returned it.
    #[serde(with = "s2c_json::float")]
    pub gamma: f64,
    /// The certified level γ_c ≥ γ, if the checks pass.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_certified: Option<f64>,
    /// λ_max(Ψ) at the solver's γ (negative when the LMI holds there).
    #[serde(with = "s2c_json::float")]
    pub psi_max_eig: f64,
    /// λ_min(X).
    #[serde(with = "s2c_json::float")]
    pub x_min_eig: f64,
    /// λ_max(X). With λ_min(X) it bounds every trajectory of the certified loop:
    /// V = xᵀX⁻¹x never increases, so ‖x(t)‖ ≤ √(λ_max/λ_min) ‖x(0)‖.
    #[serde(with = "s2c_json::float")]
    pub x_max_eig: f64,
    /// λ_max(He(A X + B Y) + 2 α X), when α is set (native discrete: λ_max of the disk
    /// matrix `[−rX, AX + BY; (AX + BY)ᵀ, −rX]`).
    #[serde(with = "s2c_json::float_opt")]
    pub decay_max_eig: Option<f64>,
    /// ‖K‖₂ (largest singular value), checked against the design's `gain_max` if set.
    #[serde(with = "s2c_json::float")]
    pub gain_norm: f64,
    /// The rounding-error floor of the checks: each matrix must stay positive definite
    /// after this is subtracted from its diagonal, since a bare f64 Cholesky can succeed
    /// by chance when the entries are large (X ≈ 1e7, Y ≈ 1e9 on NN3 re-centred) and the
    /// eigenvalue tested is tiny. It is `4 (m + 1) u` times the Frobenius size of the
    /// products that form the matrix: a heuristic of the size of the first-order error
    /// bounds, not a proof.
    #[serde(with = "s2c_json::float")]
    pub rounding_floor: f64,
    /// The LMI checks (Cholesky) passed on the plant the LMI was solved on.
    pub lmi_checks_passed: bool,
    /// The recomputed ‖T_zw‖∞ of the synthesis plant's closed loop, once supplied.
    #[serde(with = "s2c_json::float_opt")]
    pub hinf_recomputed: Option<f64>,
    /// The LMI and the recomputed norm certify the synthesis plant (for a discrete plant,
    /// its Tustin image).
    pub certified_image: bool,
    /// The design is certified for the plant it was asked for.
    pub certified: bool,
    /// Why `certified` is false (or a note when true).
    pub reason: Option<String>,
}

fn sym_min_max(m: MatRef<'_, f64>) -> (f64, f64) {
    match m.self_adjoint_eigenvalues(Side::Lower) {
        Ok(ev) if !ev.is_empty() => (ev[0], ev[ev.len() - 1]),
        _ => (f64::NAN, f64::NAN),
    }
}

/// Up to this order [`cholesky_ok`] factors unblocked; above it faer's blocked `llt` is
/// faster.
const UNBLOCKED_CHOLESKY_MAX: usize = 48;

/// Whether `m + diag(shift)` (m symmetric, its lower triangle read) has a Cholesky factor.
/// Up to [`UNBLOCKED_CHOLESKY_MAX`] an unblocked factorisation in `work`, which the caller
/// reuses across the calls of one search (faer's `llt` allocates its scratch on each call,
/// the larger part of the cost at the orders of Ψ of the bundled problems); above, faer's.
fn cholesky_ok(m: MatRef<'_, f64>, shift: impl Fn(usize) -> f64, work: &mut Vec<f64>) -> bool {
    let n = m.nrows();
    if n > UNBLOCKED_CHOLESKY_MAX {
        let shifted = Mat::from_fn(n, n, |i, j| m[(i, j)] + if i == j { shift(i) } else { 0.0 });
        return shifted.llt(Side::Lower).is_ok();
    }
    work.clear();
    work.extend((0..n * n).map(|idx| {
        let (i, j) = (idx % n, idx / n);
        if i < j {
            0.0
        } else if i == j {
            m[(i, i)] + shift(i)
        } else {
            m[(i, j)]
        }
    }));
    s2c_lti::linalg::cholesky_in_place(work, n)
}

fn frobenius(m: MatRef<'_, f64>) -> f64 {
    m.norm_l2()
}

/// Whether `m − floor·I` factors: `m ≻ 0` with room for the rounding errors of forming
/// and factoring it in f64.
fn is_pd_above(m: MatRef<'_, f64>, floor: f64) -> bool {
    cholesky_ok(m, |_| -floor, &mut Vec::new())
}

/// The rounding-error floor of a computed `m × m` matrix whose entries are sums of
/// products of size `scale` (Frobenius norms, the γ blocks by their trace), and of its
/// Cholesky factorisation: `4 (m + 1) u · scale`. A heuristic of the size of the
/// first-order error bounds (Higham, *Accuracy and Stability of Numerical Algorithms*,
/// §3.5 and Thm 10.3), with a factor 4 of room, not a proven bound. Below it a successful
/// factorisation proves nothing (at cond(X) ≈ 1e16 a Cholesky of −Ψ can pass by chance).
fn rounding_floor(m: usize, scale: f64) -> f64 {
    4.0 * (m as f64 + 1.0) * f64::EPSILON * scale
}

/// [`LmiError::Shape`] unless `m` is `rows × cols`, naming it.
fn check_shape(what: &'static str, m: MatRef<'_, f64>, rows: usize, cols: usize) -> Result<()> {
    if (m.nrows(), m.ncols()) != (rows, cols) {
        return Err(LmiError::Shape {
            operation: what,
            left: (m.nrows(), m.ncols()),
            right: (rows, cols),
        });
    }
    Ok(())
}

/// X (nx × nx) and Y (nu × nx) of the plant's dimensions, both finite.
fn check_point(p: &Plant, x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Result<()> {
    let (nx, nu) = (p.a().nrows(), p.b().ncols());
    check_shape("X of the design against the plant's nx × nx", x, nx, nx)?;
    check_shape("Y of the design against the plant's nu × nx", y, nu, nx)?;
    for (what, m) in [("X of the design", x), ("Y of the design", y)] {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if !m[(i, j)].is_finite() {
                    return Err(LmiError::NonFinite {
                        what: format!("{what}, entry ({i}, {j})"),
                        value: m[(i, j)],
                    });
                }
            }
        }
    }
    Ok(())
}

/// `Ψ(X, Y, γ)` of docs/method.md §2 as a dense matrix, for the plant's A, B1, B, C1, D11 and
/// D12 (the true D11, always). Errors: X or Y of the wrong shape or not finite.
pub fn psi_matrix(
    p: &Plant,
    x: MatRef<'_, f64>,
    y: MatRef<'_, f64>,
    gamma: f64,
) -> Result<Mat<f64>> {
    check_point(p, x, y)?;
    Ok(psi_unchecked(p, x, y, gamma))
}

/// [`psi_matrix`] for a point already checked.
fn psi_unchecked(p: &Plant, x: MatRef<'_, f64>, y: MatRef<'_, f64>, gamma: f64) -> Mat<f64> {
    let (a, b1, b, c1, d11, d12) = (p.a(), p.b1(), p.b(), p.c1(), p.d11(), p.d12());
    let (nx, nw, nz) = (a.nrows(), b1.ncols(), c1.nrows());
    let axby = a * x + b * y;
    let cz = c1 * x + d12 * y;
    let m = nx + nw + nz;
    let mut psi = Mat::<f64>::zeros(m, m);
    for j in 0..nx {
        for i in 0..nx {
            psi[(i, j)] = axby[(i, j)] + axby[(j, i)];
        }
    }
    for j in 0..nw {
        for i in 0..nx {
            psi[(i, nx + j)] = b1[(i, j)];
            psi[(nx + j, i)] = b1[(i, j)];
        }
        psi[(nx + j, nx + j)] = -gamma;
    }
    for i in 0..nz {
        for j in 0..nx {
            psi[(nx + nw + i, j)] = cz[(i, j)];
            psi[(j, nx + nw + i)] = cz[(i, j)];
        }
        for j in 0..nw {
            psi[(nx + nw + i, nx + j)] = d11[(i, j)];
            psi[(nx + j, nx + nw + i)] = d11[(i, j)];
        }
        psi[(nx + nw + i, nx + nw + i)] = -gamma;
    }
    psi
}

/// The discrete bounded-real matrix of docs/method.md §5b at a point, rows (x⁺, x, w, z).
fn psi_discrete_unchecked(
    p: &Plant,
    x: MatRef<'_, f64>,
    y: MatRef<'_, f64>,
    gamma: f64,
) -> Mat<f64> {
    let (a, b1, b, c1, d11, d12) = (p.a(), p.b1(), p.b(), p.c1(), p.d11(), p.d12());
    let (nx, nw, nz) = (a.nrows(), b1.ncols(), c1.nrows());
    let axby = a * x + b * y;
    let cz = c1 * x + d12 * y;
    let m = 2 * nx + nw + nz;
    let (ox, ow, oz) = (nx, 2 * nx, 2 * nx + nw);
    let mut psi = Mat::<f64>::zeros(m, m);
    for j in 0..nx {
        for i in 0..nx {
            psi[(i, j)] = -x[(i, j)];
            psi[(ox + i, ox + j)] = -x[(i, j)];
            psi[(i, ox + j)] = axby[(i, j)];
            psi[(ox + j, i)] = axby[(i, j)];
        }
    }
    for j in 0..nw {
        for i in 0..nx {
            psi[(i, ow + j)] = b1[(i, j)];
            psi[(ow + j, i)] = b1[(i, j)];
        }
        psi[(ow + j, ow + j)] = -gamma;
    }
    for i in 0..nz {
        for j in 0..nx {
            psi[(oz + i, ox + j)] = cz[(i, j)];
            psi[(ox + j, oz + i)] = cz[(i, j)];
        }
        for j in 0..nw {
            psi[(oz + i, ow + j)] = d11[(i, j)];
            psi[(ow + j, oz + i)] = d11[(i, j)];
        }
        psi[(oz + i, oz + i)] = -gamma;
    }
    psi
}

/// The disk-region matrix `[−r X, A X + B Y; (A X + B Y)ᵀ, −r X]` at a point.
fn disk_unchecked(p: &Plant, x: MatRef<'_, f64>, y: MatRef<'_, f64>, r: f64) -> Mat<f64> {
    let axby = p.a() * x + p.b() * y;
    let n = x.nrows();
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => -r * x[(i, j)],
        (false, false) => -r * x[(i - n, j - n)],
        (true, false) => axby[(i, j - n)],
        (false, true) => axby[(j, i - n)],
    })
}

/// Checks the LMI certificate of `design` at its returned (X, Y) (module docs). A design
/// synthesised natively on a discrete plant is checked with the discrete bounded-real
/// matrix and the disk region of docs/method.md §5b.
///
/// `certified` stays `false` until [`Certificate::with_hinf_norm`] supplies the
/// recomputed norm.
pub fn check_certificate(design: &StateFeedbackDesign) -> Result<Certificate> {
    let p = &design.synthesis_plant;
    let (x, y, gamma) = (design.x.as_ref(), design.y.as_ref(), design.gamma);
    check_point(p, x, y)?;
    check_shape(
        "K of the design against the plant's nu × nx",
        design.k.as_ref(),
        p.b().ncols(),
        p.a().nrows(),
    )?;
    let disk_ts = match p.time() {
        s2c_lti::TimeDomain::Discrete { ts } => Some(ts),
        s2c_lti::TimeDomain::Continuous => None,
    };
    let psi_at = |g: f64| match disk_ts {
        Some(_) => psi_discrete_unchecked(p, x, y, g),
        None => psi_unchecked(p, x, y, g),
    };

    let (x_min_eig, x_max_eig) = sym_min_max(x);
    let (_, psi_max_eig) = sym_min_max(psi_at(gamma).as_ref());
    let x_pd = is_pd_above(x, rounding_floor(x.nrows(), frobenius(x)));
    // The size of the products in Ψ: He(AX + BY), C1 X + D12 Y, and the constant blocks.
    // Discrete: A X + B Y and C1 X + D12 Y each appear twice, and −X twice.
    let (copies, x_blocks) = if disk_ts.is_some() {
        (2.0, 2)
    } else {
        (1.0, 1)
    };
    let products = 2.0 * (frobenius(p.a()) * frobenius(x) + frobenius(p.b()) * frobenius(y))
        + copies * (frobenius(p.c1()) * frobenius(x) + frobenius(p.d12()) * frobenius(y))
        + (copies - 1.0) * 2.0 * frobenius(x)
        + frobenius(p.b1())
        + frobenius(p.d11());
    let gamma_blocks = (p.b1().ncols() + p.c1().nrows()) as f64;
    let psi_order = x_blocks * x.nrows() + p.b1().ncols() + p.c1().nrows();
    // The −γ I blocks enter by their trace: Cholesky's backward error scales with tr(−Ψ).
    let psi_floor = |g: f64| rounding_floor(psi_order, products + gamma_blocks * g.abs());
    // Ψ(g) differs from Ψ(0) only on the diagonal of its γ blocks (the last nw + nz rows),
    // where it is −g: the search below forms −Ψ(0) once and shifts that diagonal.
    let neg_psi0 = -psi_at(0.0);
    let first_gamma = psi_order - p.b1().ncols() - p.c1().nrows();
    let mut work = Vec::new();
    let mut neg_pd = |g: f64| {
        let floor = psi_floor(g);
        cholesky_ok(
            neg_psi0.as_ref(),
            |i| if i >= first_gamma { g - floor } else { -floor },
            &mut work,
        )
    };
    let mut floor = psi_floor(gamma);

    let mut reasons = Vec::new();
    if !x_pd {
        reasons.push(format!(
            "X is not positive definite with room for rounding (λ_min = {x_min_eig:.3e})"
        ));
    }
    let gamma_certified = if !(x_pd && gamma.is_finite() && gamma > 0.0) {
        None
    } else if neg_pd(gamma) {
        Some(gamma)
    } else {
        let hi0 = gamma * (1.0 + GAMMA_SEARCH_FACTOR);
        if neg_pd(hi0) {
            let (mut lo, mut hi) = (gamma, hi0);
            // To GAMMA_CERTIFIED_TOL relative: the level is rounded up by no more than that.
            while hi - lo > GAMMA_CERTIFIED_TOL * hi {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if neg_pd(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            Some(hi)
        } else {
            reasons.push(format!(
                "−Ψ is not positive definite for any γ′ ≤ γ·(1 + {GAMMA_SEARCH_FACTOR:e}) \
                 with room {:.3e} for rounding (λ_max(Ψ) at γ = {psi_max_eig:.3e})",
                psi_floor(hi0)
            ));
            None
        }
    };

    // The decay region: the matrix that must be negative definite, the size of its
    // products (for the rounding floor) and the name of the LMI in a refusal.
    let region = design.decay_rate.map(|alpha| {
        let products = 2.0 * (frobenius(p.a()) * frobenius(x) + frobenius(p.b()) * frobenius(y));
        match disk_ts {
            Some(ts) => {
                let r = crate::synthesis::disk_radius(alpha, ts);
                (
                    disk_unchecked(p, x, y, r),
                    products + 2.0 * r * frobenius(x),
                    format!("the disk region [−rX, AX + BY; (AX + BY)ᵀ, −rX] ≺ 0 with r = e^(−αT) = {r:.6}"),
                )
            }
            None => {
                let axby = p.a() * x + p.b() * y;
                let n = x.nrows();
                let m = Mat::from_fn(n, n, |i, j| {
                    axby[(i, j)] + axby[(j, i)] + 2.0 * alpha * x[(i, j)]
                });
                (
                    m,
                    products + 2.0 * alpha * frobenius(x),
                    "the decay-rate LMI He(AX + BY) + 2αX ≺ 0".to_string(),
                )
            }
        }
    });
    let decay_max_eig = region.map(|(m, scale, name)| {
        let (_, max) = sym_min_max(m.as_ref());
        let decay_floor = rounding_floor(m.nrows(), scale);
        floor = floor.max(decay_floor);
        if !is_pd_above((-&m).as_ref(), decay_floor) {
            reasons.push(format!(
                "{name} fails (λ_max = {max:.3e}, rounding floor {decay_floor:.3e})"
            ));
        }
        max
    });

    let gain_norm = match design.k.singular_values() {
        Ok(sv) => sv.iter().copied().fold(0.0, f64::max),
        Err(_) => f64::NAN,
    };
    if let Some(k_max) = design.gain_max {
        // The LMI holds to the solver's tolerance; nothing else enters ‖K‖.
        if gain_norm.is_nan() || gain_norm > k_max * (1.0 + GAIN_CHECK_TOL) {
            reasons.push(format!(
                "‖K‖₂ = {gain_norm:.6e} exceeds gain_max = {k_max:.6e}"
            ));
        }
    }

    let lmi_checks_passed = reasons.is_empty() && gamma_certified.is_some();
    if lmi_checks_passed {
        reasons.push("H∞ norm not recomputed".into());
    }
    Ok(Certificate {
        gamma,
        gamma_certified,
        psi_max_eig,
        x_min_eig,
        x_max_eig,
        decay_max_eig,
        gain_norm,
        rounding_floor: floor,
        lmi_checks_passed,
        hinf_recomputed: None,
        certified_image: false,
        certified: false,
        reason: Some(reasons.join("; ")),
    })
}

impl Certificate {
    /// The state-norm overshoot bound √cond(X) − 1 that the LMI certifies when its checks
    /// passed (`None` otherwise): max_t ‖x(t)‖/‖x(0)‖ − 1 ≤ √(λ_max(X)/λ_min(X)) − 1.
    pub fn overshoot_bound(&self) -> Option<f64> {
        (self.lmi_checks_passed && self.x_min_eig > 0.0)
            .then(|| (self.x_max_eig / self.x_min_eig).sqrt() - 1.0)
    }

    /// Completes the certificate with the independently recomputed `‖T_zw‖∞` of the
    /// synthesis plant's closed loop `(A + BK, B1, C1 + D12 K, D11)`.
    ///
    /// `discrete_plant` says the design was made on a Tustin image; then at most
    /// `certified_image` becomes true (docs/method.md §3).
    pub fn with_hinf_norm(mut self, hinf: f64, discrete_plant: bool) -> Self {
        self.hinf_recomputed = Some(hinf);
        let mut reasons = Vec::new();
        let norm_ok = match self.gamma_certified {
            Some(gc) => {
                let ok = hinf.is_finite() && hinf <= gc * (1.0 + HINF_CHECK_TOL);
                if !ok {
                    reasons.push(format!(
                        "recomputed ‖T_zw‖∞ = {hinf:.10e} exceeds γ_c = {gc:.10e}"
                    ));
                }
                ok
            }
            None => false,
        };
        if !self.lmi_checks_passed {
            if let Some(r) = &self.reason {
                reasons.insert(0, r.clone());
            }
        }
        self.certified_image = self.lmi_checks_passed && norm_ok;
        self.certified = self.certified_image && !discrete_plant;
        if self.certified_image && discrete_plant {
            reasons.push(
                "designed on the Tustin image: the LMI certifies the continuous image only; \
                 the discrete loop is verified, not LMI-certified"
                    .into(),
            );
        }
        self.reason = if reasons.is_empty() {
            None
        } else {
            Some(reasons.join("; "))
        };
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A certificate whose LMI checks passed, before the H∞ cross-check.
    fn lmi_passed() -> Certificate {
        Certificate {
            gamma: 1.5,
            gamma_certified: Some(1.5015),
            psi_max_eig: -2.5e-7,
            x_min_eig: 0.1,
            x_max_eig: 3.0,
            decay_max_eig: Some(-1e-3),
            gain_norm: 4.25,
            rounding_floor: 1e-13,
            lmi_checks_passed: true,
            hinf_recomputed: None,
            certified_image: false,
            certified: false,
            reason: Some("H∞ norm not recomputed".into()),
        }
    }

    fn round_trip(c: &Certificate) -> (Certificate, String) {
        s2c_json::round_trip(c).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn a_certified_and_an_uncertified_certificate_round_trip() {
        let ok = lmi_passed().with_hinf_norm(1.49, false);
        assert!(ok.certified);
        assert_eq!(round_trip(&ok).0, ok);
        // An unstable recomputed loop: ‖T_zw‖∞ = +∞, not certified.
        let bad = lmi_passed().with_hinf_norm(f64::INFINITY, false);
        assert!(!bad.certified);
        let (back, text) = round_trip(&bad);
        assert!(text.contains(r#""hinf_recomputed":"inf""#), "{text}");
        assert_eq!(back, bad);
    }

    #[test]
    fn nan_and_infinite_margins_read_back() {
        let c = Certificate {
            gamma: f64::INFINITY,
            gamma_certified: None,
            psi_max_eig: f64::NAN,
            x_min_eig: f64::NAN,
            x_max_eig: f64::NEG_INFINITY,
            gain_norm: f64::NAN,
            lmi_checks_passed: false,
            ..lmi_passed()
        };
        let (back, text) = round_trip(&c);
        for needle in [
            r#""gamma":"inf""#,
            r#""gamma_certified":null"#,
            r#""psi_max_eig":"nan""#,
            r#""x_max_eig":"-inf""#,
        ] {
            assert!(text.contains(needle), "{needle} in {text}");
        }
        assert!(back.psi_max_eig.is_nan() && back.x_min_eig.is_nan() && back.gain_norm.is_nan());
        let finite = |c: &Certificate| Certificate {
            psi_max_eig: 0.0,
            x_min_eig: 0.0,
            gain_norm: 0.0,
            ..c.clone()
        };
        assert_eq!(finite(&back), finite(&c));
        assert_eq!(back.overshoot_bound(), None);
    }
}
