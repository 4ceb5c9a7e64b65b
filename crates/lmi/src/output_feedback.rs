//! Full-order dynamic output-feedback H∞ synthesis by LMIs (docs/method.md §5c).
//!
//! The controller `ẋ_k = A_k x_k + B_k y`, `u = C_k x_k + D_k y` (discrete: `x_k[k+1]`)
//! sees only the measured output `y = C x + D21 w (+ D22 u)`. With the closed-loop
//! Lyapunov matrix `𝒳 = [X M; Mᵀ •]`, `𝒳⁻¹ = [Y N; Nᵀ •]` and the change of variables of
//! Scherer, Gahinet & Chilali
//!
//! ```text
//! Â = X (A + B D_k C) Y + X B C_k Nᵀ + M B_k C Y + M A_k Nᵀ,
//! B̂ = X B D_k + M B_k,   Ĉ = D_k C Y + C_k Nᵀ,   D̂ = D_k,
//! ```
//!
//! the bounded-real lemma of the closed loop becomes, after the congruence by
//! `Π = [Y I; Nᵀ 0]`, an LMI in (X, Y, Â, B̂, Ĉ, D̂, γ). With
//!
//! ```text
//! 𝒜 = [ A Y + B Ĉ   A + B D̂ C ]     ℬ = [ B1 + B D̂ D21 ]     𝒞 = [ C1 Y + D12 Ĉ   C1 + D12 D̂ C ]
//!     [ Â           X A + B̂ C ]         [ X B1 + B̂ D21 ]     𝒟 = D11 + D12 D̂ D21
//! P = [ Y  I ]
//!     [ I  X ]
//! ```
//!
//! continuous time minimises γ subject to
//!
//! ```text
//! [ He(𝒜)  ℬ      𝒞ᵀ  ]
//! [ ℬᵀ     −γ I   𝒟ᵀ  ]  ⪯ −ε (1 + γ) I,    P ⪰ ε_P I,    He(𝒜) + 2 α P ⪯ −ε I  (decay region)
//! [ 𝒞      𝒟      −γ I ]
//! ```
//!
//! and discrete time the discrete bounded-real lemma and the disk |λ| ≤ r = e^(−α T):
//!
//! ```text
//! [ −P   𝒜    ℬ     0   ]
//! [ 𝒜ᵀ   −P   0     𝒞ᵀ  ]  ⪯ −ε (1 + γ) I,          [ −r P  𝒜    ]
//! [ ℬᵀ   0    −γ I  𝒟ᵀ  ]                            [ 𝒜ᵀ    −r P ]  ⪯ −ε I.
//! [ 0    𝒞    𝒟     −γ I ]
//! ```
//!
//! None of this needs the rank conditions on D12 and D21, or the absence of invariant
//! zeros on the imaginary axis, that Riccati-based synthesis (SLICOT SB10AD) needs.
//!
//! # Reconstruction and its conditioning
//!
//! `M Nᵀ = I − X Y` is split by its SVD `U Σ Vᵀ` as `M = U Σ^½`, `N = V Σ^½`, and the
//! controller is recovered by
//!
//! ```text
//! D_k = D̂,   C_k = (Ĉ − D_k C Y) N⁻ᵀ,   B_k = M⁻¹ (B̂ − X B D_k),
//! A_k = M⁻¹ (Â − X A Y − X B Ĉ − B̂ C Y + X B D_k C Y) N⁻ᵀ.
//! ```
//!
//! Near the optimal γ the solver's point drifts to the boundary `P ⪰ 0`, where `I − X Y`
//! is singular and the controller's entries blow up (an LMI peer's reconstruction missed
//! its own γ on 9 of the 18 bundled problems for that reason). So the synthesis solves
//! twice: first the least γ*, then, at the fixed level `γ_t = γ* (1 + level_slack)`, the
//! most central point: it maximises β subject to `[Y βI; βI X] ⪰ 0`, i.e.
//! `X ⪰ β² Y⁻¹`, with X and Y bounded by a multiple of the first point's size, which
//! keeps every eigenvalue of `X Y − I` above `β² − 1`. Where that point's closed loop does
//! not certify within its level, the most compact point is tried too (the least s with
//! X, Y ⪯ s I and X ⪰ 1.1² Y⁻¹: NN3's largest-β point spans ten decades), and the
//! least-γ point itself is a candidate; the slack grows (1e-3, 1e-2, 0.1, 1) until a
//! candidate certifies within its level, and the best-certified one is delivered, with
//! the Lyapunov matrix that proves its level. `cond(I − X Y)` and β are reported.
//! The least-γ solves run at clarabel tolerances of
//! [`OutputFeedbackOptions::least_gamma_tol`] (1e-9), tighter than the rest, because
//! where the infimum is approached only as X and Y grow the default relative gap ends the
//! solve early (AC4: γ* 0.557681 at 1e-8, 0.557334 at 1e-9). A candidate's level is the
//! Cholesky bisection of the synthesis's closed-loop Lyapunov matrix, else the analysis
//! SDPs of its loop; once per synthesis, where those land more than 1e-4 above the loop's
//! recomputed ‖T_zw‖∞, they are run again centred on that norm and kept if lower.
//! Whatever the point, the design is *certified* only by the closed loop it builds
//! ([`check_output_feedback`]): the analysis bounded-real lemma of that loop of order
//! 2 n_x, re-checked by Cholesky, and its stability.
//!
//! # D22
//!
//! A plant with `D22 ≠ 0` is designed as the plant with `D22 = 0` (the measurement
//! `ỹ = y − D22 u`), and the controller is mapped back by the loop transformation
//! `D_k = Δ D̃`, `C_k = Δ C̃`, `B_k = B̃ (I − D22 Δ D̃)`, `A_k = Ã − B̃ D22 Δ C̃`,
//! `Δ = (I + D̃ D22)⁻¹` ([`OutputFeedbackDesign::d22_transformed`]).
//!
//! # References
//! - C. Scherer, P. Gahinet and M. Chilali, *Multiobjective output-feedback control via
//!   LMI optimization*, IEEE TAC 42(7), 1997.
//! - P. Gahinet and P. Apkarian, *A linear matrix inequality approach to H∞ control*,
//!   Int. J. Robust Nonlinear Control 4(4), 1994.
//! - M. Chilali and P. Gahinet, *H∞ design with pole placement constraints: an LMI
//!   approach*, IEEE TAC 41(3), 1996 (LMI regions).
//! - docs/method.md §5c of this project.

use faer::{Mat, MatRef};
use s2c_lti::{Plant, StateSpace, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::analysis::{
    certified_level_at, hinf_certificate_with, AnalysisOptions, HinfCertificate,
};
use crate::error::{LmiError, Result};
use crate::expr::{FullVar, MatExpr, Scalar, SymmetricVar};
use crate::problem::{LmiProblem, SolveInfo, SolveStatus, SolverSettings};
use crate::synthesis::disk_radius;

/// Options of [`hinf_output_feedback`]: the constraints (γ bounds, decay rate, a strictly
/// proper controller) and how the LMI is solved.
///
/// ```
/// let o = s2c_lmi::OutputFeedbackOptions { gamma_max: Some(20.0), ..Default::default() };
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OutputFeedbackOptions {
    /// Decay rate α of the closed-loop LMI region (`None`: none). The same 𝒳 certifies
    /// the region and the bounded-real inequality, as for state feedback.
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate: Option<f64>,
    /// Lower bound on γ (the gamma floor).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_min: Option<f64>,
    /// Upper bound on γ (the requirement).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_max: Option<f64>,
    /// `D_k = 0`: a strictly proper controller (no direct feedthrough y → u).
    pub strictly_proper: bool,
    /// Strict-inequality margin ε (relative: `ε (1 + γ)` on the bounded-real block).
    #[serde(with = "s2c_json::float")]
    pub strict_margin: f64,
    /// The second solve's level `γ_t = γ* (1 + level_slack)` (module docs); default 2e-4.
    #[serde(with = "s2c_json::float")]
    pub level_slack: f64,
    /// X and Y of the second solve are bounded by `size_factor` times the first point's
    /// largest eigenvalue (default 10).
    #[serde(with = "s2c_json::float")]
    pub size_factor: f64,
    /// Re-solves of the least-γ LMI in the balanced coordinates of the last point
    /// (`Tᵀ X T = T⁻¹ Y T⁻ᵀ` diagonal), kept while γ* drops (default 3). Where the infimum
    /// is approached only as X, Y → ∞ (AC4, NN3) the solver stalls early; in the new
    /// coordinates it goes on.
    pub recentrings: u32,
    /// clarabel's three tolerances in the least-γ solves, when tighter than `solver`'s
    /// (default 1e-9). The infimum is often approached only as X and Y grow (AC4, NN3),
    /// and at a relative gap of 1e-8 clarabel stops early (AC4: γ* 0.557681 at 1e-8,
    /// 0.557334 at 1e-9, hinfsyn 0.557291). The central solves and the closed-loop
    /// analysis keep `solver`'s, which costs half the time. It only ever tightens: each
    /// tolerance is the smaller of this and `solver`'s.
    #[serde(with = "s2c_json::float")]
    pub least_gamma_tol: f64,
    /// Conic solver settings.
    pub solver: SolverSettings,
}

impl Default for OutputFeedbackOptions {
    fn default() -> Self {
        Self {
            decay_rate: None,
            gamma_min: None,
            gamma_max: None,
            strictly_proper: false,
            strict_margin: 1e-7,
            level_slack: 2e-4,
            size_factor: 10.0,
            recentrings: 3,
            least_gamma_tol: 1e-9,
            solver: SolverSettings::default(),
        }
    }
}

impl OutputFeedbackOptions {
    /// Checks every option, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |option: &'static str, reason: String| Err(LmiError::InvalidOption { option, reason });
        if let Some(a) = self.decay_rate {
            if !(a.is_finite() && a >= 0.0) {
                return bad(
                    "decay_rate",
                    format!("must be non-negative and finite, got {a}"),
                );
            }
        }
        for (option, g) in [("gamma_min", self.gamma_min), ("gamma_max", self.gamma_max)] {
            if let Some(g) = g {
                if !(g.is_finite() && g > 0.0) {
                    return bad(option, format!("must be positive and finite, got {g}"));
                }
            }
        }
        if let (Some(lo), Some(hi)) = (self.gamma_min, self.gamma_max) {
            if lo > hi {
                return bad("gamma_min", format!("{lo} exceeds gamma_max {hi}"));
            }
        }
        for (option, v, lo, hi) in [
            ("strict_margin", self.strict_margin, 0.0, 1e-2),
            ("level_slack", self.level_slack, 1e-9, 1.0),
            ("size_factor", self.size_factor, 1.0, 1e6),
            ("least_gamma_tol", self.least_gamma_tol, 1e-12, 1e-4),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return bad(
                    option,
                    format!("must be finite and in [{lo:e}, {hi:e}], got {v}"),
                );
            }
        }
        self.solver.validate()
    }
}

/// A dynamic output-feedback design returned by [`hinf_output_feedback`].
#[derive(Debug, Clone, PartialEq)]
pub struct OutputFeedbackDesign {
    /// The controller `(A_k, B_k, C_k, D_k)` from y to u, in the plant's time domain,
    /// of order n_x.
    pub controller: StateSpace,
    /// The level of the LMI point the controller was built from (γ_t of the module docs,
    /// or γ* when the first point was kept). Not yet checked; see
    /// [`check_output_feedback`].
    pub gamma: f64,
    /// The least γ the first solve returned.
    pub gamma_solver: f64,
    /// X of the change of variables.
    pub x: Mat<f64>,
    /// Y of the change of variables.
    pub y: Mat<f64>,
    /// The closed-loop Lyapunov matrix `𝒳 = [X M; Mᵀ −Mᵀ Y N⁻ᵀ]` of the returned point,
    /// in the closed-loop state `(x, x_k)` ([`s2c_lti::Plant::output_feedback_loop`]).
    /// [`check_output_feedback`] re-checks it by Cholesky.
    pub lyapunov: Mat<f64>,
    /// β of `X ⪰ β² Y⁻¹` at the returned point (`β > 1` strictly inside).
    pub coupling_beta: f64,
    /// The 2-norm condition number of `I − X Y`.
    pub coupling_condition: f64,
    /// The decay rate α imposed (if any).
    pub decay_rate: Option<f64>,
    /// Whether `D_k = 0` was imposed.
    pub strictly_proper: bool,
    /// The plant had `D22 ≠ 0` and the controller went through the loop transformation.
    pub d22_transformed: bool,
    /// Solver statistics of the final solve.
    pub solve: SolveInfo,
    /// LMI solves spent.
    pub solves: u32,
}

/// The outcome of [`hinf_output_feedback`]: a design, or the solver's reason for none.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum OutputFeedbackSynthesis {
    /// The solver returned a point (optimal or almost optimal) and a controller was built.
    Design(OutputFeedbackDesign),
    /// Infeasible, iteration limit or numerical failure.
    NoDesign(SolveInfo),
}

impl OutputFeedbackSynthesis {
    /// The design, if any.
    pub fn design(&self) -> Option<&OutputFeedbackDesign> {
        match self {
            Self::Design(d) => Some(d),
            Self::NoDesign(_) => None,
        }
    }
    /// The design, if any, by value.
    pub fn into_design(self) -> Option<OutputFeedbackDesign> {
        match self {
            Self::Design(d) => Some(d),
            Self::NoDesign(_) => None,
        }
    }
    /// Solver statistics.
    pub fn info(&self) -> SolveInfo {
        match self {
            Self::Design(d) => d.solve,
            Self::NoDesign(i) => *i,
        }
    }
}

/// The plant's data in the change of variables' notation.
struct Data {
    n: usize,
    a: Mat<f64>,
    b1: Mat<f64>,
    b: Mat<f64>,
    c1: Mat<f64>,
    c: Mat<f64>,
    d11: Mat<f64>,
    d12: Mat<f64>,
    d21: Mat<f64>,
    disk: Option<f64>,
    /// The state coordinates of this data: `x = t x̂` in the plant's x.
    t: Mat<f64>,
}

impl Data {
    fn of(plant: &Plant) -> Self {
        Self {
            n: plant.dims().nx,
            a: plant.a().to_owned(),
            b1: plant.b1().to_owned(),
            b: plant.b().to_owned(),
            c1: plant.c1().to_owned(),
            c: plant.c().to_owned(),
            d11: plant.d11().to_owned(),
            d12: plant.d12().to_owned(),
            d21: plant.d21().to_owned(),
            disk: plant.time().sample_time(),
            t: Mat::identity(plant.dims().nx, plant.dims().nx),
        }
    }

    /// The plant in the state scaling that balances its system matrix
    /// `[A B1 B; C1 · ·; C · ·]` (SLICOT TB01ID's idea, with powers of two so the scaling
    /// is exact): the LMI's accuracy depends on it (AC4: γ* 0.5589 unscaled, 0.5575
    /// balanced, against hinfsyn's 0.5573).
    fn balanced(plant: &Plant) -> Result<Self> {
        let d = Self::of(plant);
        let n = d.n;
        let mut s = vec![1.0_f64; n];
        for _ in 0..40 {
            let mut moved = false;
            for i in 0..n {
                // Column i of [A; C1; C] and row i of [A B1 B] off the diagonal, scaled.
                let col: f64 = (0..n)
                    .filter(|&k| k != i)
                    .map(|k| (d.a[(k, i)] * s[i] / s[k]).abs())
                    .sum::<f64>()
                    + (0..d.c1.nrows())
                        .map(|k| (d.c1[(k, i)] * s[i]).abs())
                        .sum::<f64>()
                    + (0..d.c.nrows())
                        .map(|k| (d.c[(k, i)] * s[i]).abs())
                        .sum::<f64>();
                let row: f64 = (0..n)
                    .filter(|&k| k != i)
                    .map(|k| (d.a[(i, k)] * s[k] / s[i]).abs())
                    .sum::<f64>()
                    + (0..d.b1.ncols())
                        .map(|k| (d.b1[(i, k)] / s[i]).abs())
                        .sum::<f64>()
                    + (0..d.b.ncols())
                        .map(|k| (d.b[(i, k)] / s[i]).abs())
                        .sum::<f64>();
                if !(col > 0.0 && row > 0.0 && col.is_finite() && row.is_finite()) {
                    continue;
                }
                // s_i → s_i f scales column i by f and row i by 1/f.
                let f = (row / col).sqrt();
                let e = f.log2().round() as i32;
                let f2 = 2.0_f64.powi(e);
                if e != 0 && (f2 * col + row / f2) < 0.95 * (col + row) {
                    s[i] *= f2;
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        let t = Mat::from_fn(n, n, |i, j| if i == j { s[i] } else { 0.0 });
        d.transformed(&t)
    }

    /// The same plant in the state coordinates `x = T x̂`.
    fn transformed(&self, t: &Mat<f64>) -> Result<Self> {
        let (t_inv, rcond) = s2c_lti::linalg::inverse_rcond(t.as_ref(), "T")?;
        if rcond.is_nan() || rcond < 1e-14 {
            return Err(s2c_lti::LtiError::Singular {
                matrix: "T (re-centring coordinates)",
                rcond,
            }
            .into());
        }
        Ok(Self {
            n: self.n,
            a: &t_inv * &self.a * t,
            b1: &t_inv * &self.b1,
            b: &t_inv * &self.b,
            c1: &self.c1 * t,
            c: &self.c * t,
            d11: self.d11.clone(),
            d12: self.d12.clone(),
            d21: self.d21.clone(),
            disk: self.disk,
            t: &self.t * t,
        })
    }
}

/// The variables of the change of variables.
struct Vars {
    x: SymmetricVar,
    y: SymmetricVar,
    ah: FullVar,
    bh: FullVar,
    ch: FullVar,
    dh: Option<FullVar>,
}

/// `𝒜`, `ℬ`, `𝒞`, `𝒟` and `P` of the module docs as expressions.
struct Blocks {
    a: MatExpr,
    b: MatExpr,
    c: MatExpr,
    d: MatExpr,
    p: MatExpr,
}

fn blocks(dat: &Data, v: &Vars) -> Result<Blocks> {
    let n = dat.n;
    let (x, y) = (v.x.expr(), v.y.expr());
    let (ah, bh, ch) = (v.ah.expr(), v.bh.expr(), v.ch.expr());
    let nu = dat.b.ncols();
    let ny = dat.c.nrows();
    let dh = match v.dh {
        Some(d) => d.expr(),
        None => MatExpr::zeros(nu, ny),
    };
    let ay = y
        .left_mul(dat.a.as_ref())?
        .add(&ch.left_mul(dat.b.as_ref())?)?;
    let ad = dh
        .left_mul(dat.b.as_ref())?
        .right_mul(dat.c.as_ref())?
        .add_constant(dat.a.as_ref())?;
    let xa = x
        .right_mul(dat.a.as_ref())?
        .add(&bh.right_mul(dat.c.as_ref())?)?;
    let a = MatExpr::block(&[vec![Some(&ay), Some(&ad)], vec![Some(&ah), Some(&xa)]])?;
    let b_top = dh
        .left_mul(dat.b.as_ref())?
        .right_mul(dat.d21.as_ref())?
        .add_constant(dat.b1.as_ref())?;
    let b_bot = x
        .right_mul(dat.b1.as_ref())?
        .add(&bh.right_mul(dat.d21.as_ref())?)?;
    let b = MatExpr::block(&[vec![Some(&b_top)], vec![Some(&b_bot)]])?;
    let c_left = y
        .left_mul(dat.c1.as_ref())?
        .add(&ch.left_mul(dat.d12.as_ref())?)?;
    let c_right = dh
        .left_mul(dat.d12.as_ref())?
        .right_mul(dat.c.as_ref())?
        .add_constant(dat.c1.as_ref())?;
    let c = MatExpr::block(&[vec![Some(&c_left), Some(&c_right)]])?;
    let d = dh
        .left_mul(dat.d12.as_ref())?
        .right_mul(dat.d21.as_ref())?
        .add_constant(dat.d11.as_ref())?;
    let eye = MatExpr::identity(n, 1.0);
    let p = MatExpr::block(&[vec![Some(&y), Some(&eye)], vec![Some(&eye), Some(&x)]])?;
    Ok(Blocks { a, b, c, d, p })
}

/// The bounded-real matrix (≺ 0 form) of the module docs.
fn brl_expr(dat: &Data, bl: &Blocks, gamma: &Scalar) -> Result<MatExpr> {
    let nw = dat.b1.ncols();
    let nz = dat.c1.nrows();
    let gw = gamma.times_identity(nw).scale(-1.0);
    let gz = gamma.times_identity(nz).scale(-1.0);
    match dat.disk {
        None => {
            let he = bl.a.he()?;
            MatExpr::sym_block(&[
                vec![Some(&he)],
                vec![Some(&bl.b.transpose()), Some(&gw)],
                vec![Some(&bl.c), Some(&bl.d), Some(&gz)],
            ])
        }
        Some(_) => {
            let mp = bl.p.scale(-1.0);
            MatExpr::sym_block(&[
                vec![Some(&mp)],
                vec![Some(&bl.a.transpose()), Some(&mp)],
                vec![Some(&bl.b.transpose()), None, Some(&gw)],
                vec![None, Some(&bl.c), Some(&bl.d), Some(&gz)],
            ])
        }
    }
}

/// The decay-region LMI (≺ 0 form): `He(𝒜) + 2 α P`, or the disk `[−rP 𝒜; 𝒜ᵀ −rP]`.
fn region_expr(dat: &Data, bl: &Blocks, alpha: f64) -> Result<MatExpr> {
    match dat.disk {
        None => bl.a.he()?.add(&bl.p.scale(2.0 * alpha)),
        Some(ts) => {
            let rp = bl.p.scale(-disk_radius(alpha, ts));
            MatExpr::sym_block(&[vec![Some(&rp)], vec![Some(&bl.a.transpose()), Some(&rp)]])
        }
    }
}

/// What the second (central) solve adds: the fixed level, the coupling variable β and
/// the size bounds.
struct Central {
    gamma_t: f64,
    size: f64,
    /// Instead of the largest β: the smallest s with X, Y ⪯ s I and X ⪰ 1.1² Y⁻¹, which
    /// keeps the closed loop's Lyapunov matrix within what an f64 re-check can decide
    /// where the largest-β point spans many decades (NN3).
    compact: bool,
}

struct Posed {
    problem: LmiProblem,
    vars: Vars,
    gamma: Scalar,
    beta: Option<Scalar>,
}

fn pose(dat: &Data, opts: &OutputFeedbackOptions, central: Option<&Central>) -> Result<Posed> {
    let n = dat.n;
    let (nu, ny) = (dat.b.ncols(), dat.c.nrows());
    let mut prob = LmiProblem::new();
    let vars = Vars {
        x: prob.symmetric(n),
        y: prob.symmetric(n),
        ah: prob.full(n, n),
        bh: prob.full(n, ny),
        ch: prob.full(nu, n),
        dh: (!opts.strictly_proper).then(|| prob.full(nu, ny)),
    };
    let gamma = prob.scalar();
    let bl = blocks(dat, &vars)?;
    let eps = opts.strict_margin;
    let psi = brl_expr(dat, &bl, &gamma)?;
    let m = psi.shape().0;
    // −Ψ − ε(1 + γ) I ⪰ 0.
    let lhs = psi
        .scale(-1.0)
        .add(&MatExpr::identity(m, -eps))?
        .sub(&gamma.times_identity(m).scale(eps))?;
    prob.psd("output-feedback bounded-real lemma", &lhs, 0.0)?;
    if let Some(alpha) = opts.decay_rate {
        prob.nsd("decay region", &region_expr(dat, &bl, alpha)?, eps)?;
    }
    let mut beta = None;
    match central {
        None => {
            prob.psd("[Y I; I X] > 0", &bl.p, eps.max(1e-9))?;
            if let Some(g) = opts.gamma_min {
                prob.scalar_ge(&gamma.expr(), g)?;
            }
            if let Some(g) = opts.gamma_max {
                prob.scalar_le(&gamma.expr(), g)?;
            }
            prob.minimize(&gamma.expr())?;
        }
        Some(c) if c.compact => {
            let sv = prob.scalar();
            let (x, y) = (vars.x.expr(), vars.y.expr());
            let bi = MatExpr::identity(n, COMPACT_BETA);
            let coupling = MatExpr::block(&[vec![Some(&y), Some(&bi)], vec![Some(&bi), Some(&x)]])?;
            prob.psd("[Y βI; βI X] >= 0", &coupling, 0.0)?;
            prob.nsd("X <= s I", &x.sub(&sv.times_identity(n))?, 0.0)?;
            prob.nsd("Y <= s I", &y.sub(&sv.times_identity(n))?, 0.0)?;
            prob.scalar_le(&gamma.expr(), c.gamma_t)?;
            prob.minimize(&sv.expr())?;
        }
        Some(c) => {
            // [Y βI; βI X] ⪰ 0 (X ⪰ β² Y⁻¹), X ⪯ s I, Y ⪯ s I, γ = γ_t: maximise β.
            let bv = prob.scalar();
            let bi = bv.times_identity(n);
            let (x, y) = (vars.x.expr(), vars.y.expr());
            let coupling = MatExpr::block(&[vec![Some(&y), Some(&bi)], vec![Some(&bi), Some(&x)]])?;
            prob.psd("[Y βI; βI X] >= 0", &coupling, 0.0)?;
            prob.nsd("X <= size I", &x.add(&MatExpr::identity(n, -c.size))?, 0.0)?;
            prob.nsd("Y <= size I", &y.add(&MatExpr::identity(n, -c.size))?, 0.0)?;
            prob.scalar_le(&gamma.expr(), c.gamma_t)?;
            prob.minimize(&bv.expr().scale(-1.0))?;
            beta = Some(bv);
        }
    }
    Ok(Posed {
        problem: prob,
        vars,
        gamma,
        beta,
    })
}

/// One solved point of the change of variables.
#[derive(Clone)]
struct Point {
    x: Mat<f64>,
    y: Mat<f64>,
    ah: Mat<f64>,
    bh: Mat<f64>,
    ch: Mat<f64>,
    dh: Mat<f64>,
    gamma: f64,
    beta: f64,
    info: SolveInfo,
}

/// The solved point, or the solver's reason for none (a point with non-finite entries
/// counts as a numerical failure).
fn solve(
    dat: &Data,
    opts: &OutputFeedbackOptions,
    central: Option<&Central>,
) -> Result<std::result::Result<Point, SolveInfo>> {
    let posed = pose(dat, opts, central)?;
    let sol = if central.is_none() {
        let t = opts.least_gamma_tol;
        posed.problem.solve(&SolverSettings {
            tol_gap_abs: opts.solver.tol_gap_abs.min(t),
            tol_gap_rel: opts.solver.tol_gap_rel.min(t),
            tol_feas: opts.solver.tol_feas.min(t),
            ..opts.solver.clone()
        })?
    } else {
        posed.problem.solve(&opts.solver)?
    };
    if !sol.info.status.has_solution() {
        return Ok(Err(sol.info));
    }
    let v = &posed.vars;
    let (nu, ny) = (dat.b.ncols(), dat.c.nrows());
    let point = Point {
        x: sol.symmetric(v.x)?,
        y: sol.symmetric(v.y)?,
        ah: sol.full(v.ah)?,
        bh: sol.full(v.bh)?,
        ch: sol.full(v.ch)?,
        dh: match v.dh {
            Some(d) => sol.full(d)?,
            None => Mat::zeros(nu, ny),
        },
        gamma: sol.scalar(posed.gamma)?,
        beta: match posed.beta {
            Some(b) => sol.scalar(b)?,
            None => f64::NAN,
        },
        info: sol.info,
    };
    let finite =
        |m: &Mat<f64>| (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)].is_finite()));
    let ok = [
        &point.x, &point.y, &point.ah, &point.bh, &point.ch, &point.dh,
    ]
    .iter()
    .all(|m| finite(m))
        && point.gamma.is_finite();
    if ok {
        Ok(Ok(point))
    } else {
        Ok(Err(SolveInfo {
            status: SolveStatus::NumericalError,
            ..point.info
        }))
    }
}

fn max_eig(m: MatRef<'_, f64>) -> f64 {
    match m.self_adjoint_eigenvalues(faer::Side::Lower) {
        Ok(ev) if !ev.is_empty() => ev[ev.len() - 1],
        _ => f64::NAN,
    }
}

/// A reconstructed controller with what certifies it.
struct Built {
    controller: StateSpace,
    /// cond(I − X Y).
    condition: f64,
    /// The closed-loop Lyapunov matrix `𝒳 = [X M; Mᵀ −Mᵀ Y N⁻ᵀ]` in the state
    /// `(x, x_k)` of the plant's own coordinates.
    lyapunov: Mat<f64>,
}

/// The controller of a point (module docs, "Reconstruction").
fn reconstruct(dat: &Data, p: &Point, time: TimeDomain) -> Result<Option<Built>> {
    let n = dat.n;
    let ixy = Mat::<f64>::identity(n, n) - &p.x * &p.y;
    let svd = match ixy.svd() {
        Ok(s) => s,
        Err(_) => return Ok(None),
    };
    let s = svd.S();
    let (smax, smin) = (s[0], s[n - 1]);
    if !(smin > 0.0 && smax.is_finite()) {
        return Ok(None);
    }
    let cond = smax / smin;
    // M = U Σ^½, N = V Σ^½; M⁻¹ = Σ^-½ Uᵀ, N⁻ᵀ = V Σ^-½.
    let u = svd.U();
    let v = svd.V();
    let m = Mat::from_fn(n, n, |i, j| u[(i, j)] * s[j].sqrt());
    let m_inv = Mat::from_fn(n, n, |i, j| u[(j, i)] / s[i].sqrt());
    let n_inv_t = Mat::from_fn(n, n, |i, j| v[(i, j)] / s[j].sqrt());
    let dk = p.dh.clone();
    let ck = (&p.ch - &dk * &dat.c * &p.y) * &n_inv_t;
    let bk = &m_inv * (&p.bh - &p.x * &dat.b * &dk);
    let inner = &p.ah - &p.x * &dat.a * &p.y - &p.x * &dat.b * &p.ch - &p.bh * &dat.c * &p.y
        + &p.x * &dat.b * &dk * &dat.c * &p.y;
    let ak = &m_inv * inner * &n_inv_t;
    let controller = match StateSpace::new(ak, bk, ck, dk, time) {
        Ok(k) => k,
        // Non-finite entries: the point is too close to the coupling boundary.
        Err(s2c_lti::LtiError::NonFinite { .. }) => return Ok(None),
        Err(e) => return Err(e.into()),
    };
    // 𝒳 in the data's coordinates, then x = T x̂: 𝒳 = diag(T⁻ᵀ, I) 𝒳̂ diag(T⁻¹, I).
    let lower = -(m.transpose() * &p.y * &n_inv_t);
    let hat = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => p.x[(i, j)],
        (true, false) => m[(i, j - n)],
        (false, true) => m[(j, i - n)],
        (false, false) => 0.5 * (lower[(i - n, j - n)] + lower[(j - n, i - n)]),
    });
    let (t_inv, _) = s2c_lti::linalg::inverse_rcond(dat.t.as_ref(), "T")?;
    let w = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => t_inv[(i, j)],
        (false, false) if i == j => 1.0,
        _ => 0.0,
    });
    let lyapunov = w.transpose() * hat * &w;
    Ok(Some(Built {
        controller,
        condition: cond,
        lyapunov,
    }))
}

/// `Δ = (I + D̃ D22)⁻¹` and the controller for the true measurement (module docs, "D22").
fn undo_d22(k: &StateSpace, d22: MatRef<'_, f64>) -> Result<StateSpace> {
    let nu = k.ny();
    let m = Mat::<f64>::identity(nu, nu) + k.d() * d22;
    let (delta, rcond) = s2c_lti::linalg::inverse_rcond(m.as_ref(), "I + D_k D22")?;
    if rcond.is_nan() || rcond < 1e-12 {
        return Err(s2c_lti::LtiError::Singular {
            matrix: "I + D_k D22 (the loop transformation for D22 is not defined)",
            rcond,
        }
        .into());
    }
    let dk = &delta * k.d();
    let ck = &delta * k.c();
    let ny = k.nu();
    let bk = k.b() * (Mat::<f64>::identity(ny, ny) - d22 * &dk);
    let ak = k.a() - k.b() * d22 * &ck;
    Ok(StateSpace::new(ak, bk, ck, dk, k.time())?)
}

/// Synthesises a full-order output-feedback controller minimising γ (module docs).
///
/// An infeasible LMI (γ_max below what the plant allows, a plant that is not
/// stabilisable through u or not detectable through y) is
/// [`OutputFeedbackSynthesis::NoDesign`]. Errors: bad options, a plant without measured
/// outputs (`ny = 0`) or without control inputs (`nu = 0`), a singular D22 loop
/// transformation.
///
/// ```
/// let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
/// let out = s2c_lmi::hinf_output_feedback(&nn2, &Default::default()).unwrap();
/// let d = out.design().expect("NN2 is stabilisable and detectable");
/// assert_eq!(d.controller.nx(), 2);
/// let cert = s2c_lmi::check_output_feedback(&nn2, d, None, &Default::default()).unwrap();
/// assert!(cert.stable && cert.hinf.is_certified());
/// ```
pub fn hinf_output_feedback(
    plant: &Plant,
    opts: &OutputFeedbackOptions,
) -> Result<OutputFeedbackSynthesis> {
    opts.validate()?;
    let dims = plant.dims();
    if dims.ny == 0 {
        return Err(LmiError::InvalidArgument {
            argument: "C",
            reason: "the plant has no measured outputs (ny = 0): output feedback needs y".into(),
        });
    }
    if dims.nu == 0 {
        return Err(LmiError::InvalidArgument {
            argument: "B",
            reason: "the plant has no control inputs (nu = 0)".into(),
        });
    }
    let d22 = plant.d22();
    let d22_transformed = d22.norm_max() > 0.0;
    // Two starts, the plant's coordinates and a balanced state scaling: the LMI's
    // accuracy depends on the scaling, and neither wins everywhere (AC4 gains 0.2 % from
    // balancing, HF2D12 loses 0.05 %). Each is re-centred; the lower γ* is kept.
    let mut solves = 0;
    let mut start: Option<(Data, Point)> = None;
    let mut failure = None;
    for dat in [Data::of(plant), Data::balanced(plant)?] {
        solves += 1;
        match solve(&dat, opts, None)? {
            Ok(p) => {
                let (dat, p) = recentre(dat, p, opts, &mut solves)?;
                if start.as_ref().is_none_or(|(_, b)| p.gamma < b.gamma) {
                    start = Some((dat, p));
                }
            }
            Err(info) => failure = failure.or(Some(info)),
        }
    }
    let Some((dat, first)) = start else {
        return Ok(OutputFeedbackSynthesis::NoDesign(
            failure.expect("a start that fails records why"),
        ));
    };
    let gamma_star = first.gamma;
    let size = opts.size_factor * max_eig(first.x.as_ref()).max(max_eig(first.y.as_ref()));
    // The slack ladder: the most central point at γ* (1 + s) whose closed loop certifies
    // within its level is kept; else the best-certified candidate.
    let analysis = AnalysisOptions {
        solver: opts.solver.clone(),
        ..AnalysisOptions::default()
    };
    let mut best: Option<(f64, Point, Built)> = None;
    let mut retry = HintedRetry {
        left: 1,
        best: f64::INFINITY,
    };
    // The least-γ point itself is a candidate: where no central point certifies better
    // (HF2D13), it is the design.
    if let Some(mut built) = reconstruct(&dat, &first, plant.time())? {
        let level = closed_loop_level(plant, &mut built, gamma_star, &analysis, &mut retry)?;
        if level.is_finite() {
            best = Some((level, first.clone(), built));
        }
    }
    let mut slacks: Vec<f64> = vec![opts.level_slack];
    slacks.extend(
        SLACK_LADDER
            .iter()
            .copied()
            .filter(|s| *s > opts.level_slack),
    );
    if size.is_finite() && size > 0.0 {
        for slack in slacks {
            // A γ bound caps every rung: a design never lies above what was asked.
            let gamma_t = (gamma_star * (1.0 + slack) + opts.strict_margin)
                .min(opts.gamma_max.unwrap_or(f64::INFINITY));
            let mut done = false;
            for compact in [false, true] {
                let central = Central {
                    gamma_t,
                    size,
                    compact,
                };
                solves += 1;
                let Ok(mut p) = solve(&dat, opts, Some(&central))? else {
                    continue;
                };
                if compact {
                    p.beta = COMPACT_BETA;
                }
                if p.beta.is_nan() || p.beta <= 1.0 {
                    continue;
                }
                let Some(mut built) = reconstruct(&dat, &p, plant.time())? else {
                    continue;
                };
                let level = closed_loop_level(plant, &mut built, gamma_t, &analysis, &mut retry)?;
                done = level <= gamma_t * (1.0 + 1e-6);
                if best.as_ref().is_none_or(|(l, ..)| level < *l) {
                    best = Some((level, p, built));
                }
                if done {
                    break;
                }
            }
            // Certified within its own level: a later rung cannot do better.
            if done {
                break;
            }
        }
    }
    let (point, built) = match best {
        Some((_, p, b)) => (p, b),
        None => match reconstruct(&dat, &first, plant.time())? {
            Some(b) => (first, b),
            None => {
                return Ok(OutputFeedbackSynthesis::NoDesign(SolveInfo {
                    status: SolveStatus::NumericalError,
                    ..first.info
                }))
            }
        },
    };
    let beta = coupling_beta(&point.x, &point.y);
    let controller = if d22_transformed {
        undo_d22(&built.controller, d22)?
    } else {
        built.controller
    };
    // X and Y in the plant's coordinates: X = T⁻ᵀ X̂ T⁻¹, Y = T Ŷ Tᵀ.
    let (t_inv, _) = s2c_lti::linalg::inverse_rcond(dat.t.as_ref(), "T")?;
    let x = t_inv.transpose() * &point.x * &t_inv;
    let y = &dat.t * &point.y * dat.t.transpose();
    Ok(OutputFeedbackSynthesis::Design(OutputFeedbackDesign {
        controller,
        gamma: point.gamma,
        gamma_solver: gamma_star,
        x,
        y,
        lyapunov: built.lyapunov,
        coupling_beta: beta,
        coupling_condition: built.condition,
        decay_rate: opts.decay_rate,
        strictly_proper: opts.strictly_proper,
        d22_transformed,
        solve: point.info,
        solves,
    }))
}

/// Re-centring: the same LMI in the balanced coordinates of the last point, while γ*
/// drops. The controller maps y to u, so a design for the plant in any state coordinates
/// is a design for the plant itself.
fn recentre(
    mut dat: Data,
    mut first: Point,
    opts: &OutputFeedbackOptions,
    solves: &mut u32,
) -> Result<(Data, Point)> {
    for _ in 0..opts.recentrings {
        let Some(t) = balancing(&first.x, &first.y) else {
            break;
        };
        let next_dat = dat.transformed(&t)?;
        *solves += 1;
        match solve(&next_dat, opts, None)? {
            Ok(p) if p.gamma < first.gamma => {
                let small = p.gamma > first.gamma * (1.0 - RECENTRE_GAIN);
                first = p;
                dat = next_dat;
                if small {
                    break;
                }
            }
            _ => break,
        }
    }
    Ok((dat, first))
}

/// The relative distance of a loop's certified level above its recomputed norm beyond
/// which the analysis is tried once more, centred on the norm.
const HINTED_RETRY: f64 = 1e-4;

/// What is left of the hinted second analysis ([`closed_loop_level`]): tries, and the
/// best level certified so far.
struct HintedRetry {
    left: u32,
    best: f64,
}

/// β of the compact central point.
const COMPACT_BETA: f64 = 1.1;

/// The relative γ gain below which re-centring stops.
const RECENTRE_GAIN: f64 = 1e-4;
/// Further slacks of the central solve's level, tried when the closed loop of a
/// tighter one does not certify within its level.
const SLACK_LADDER: [f64; 4] = [1e-3, 1e-2, 1e-1, 1.0];

/// The certified level of the closed loop of a built controller (designed for the plant
/// with D22 = 0): first the synthesis's own 𝒳 by Cholesky bisection, then, when that
/// does not certify within γ_t, the analysis SDPs. ∞ when the loop is unstable or
/// nothing certifies. When the analysis certifies a lower level than the synthesis's 𝒳,
/// its Lyapunov matrix replaces `built.lyapunov`, so that the design carries the matrix
/// that proves its level and [`check_output_feedback`] re-checks exactly that.
fn closed_loop_level(
    plant: &Plant,
    built: &mut Built,
    gamma_t: f64,
    analysis: &AnalysisOptions,
    retry: &mut HintedRetry,
) -> Result<f64> {
    let k = if plant.d22().norm_max() > 0.0 {
        undo_d22(&built.controller, plant.d22())?
    } else {
        built.controller.clone()
    };
    let cl = match plant.output_feedback_loop(&k) {
        Ok(cl) => cl,
        Err(s2c_lti::LtiError::Singular { .. } | s2c_lti::LtiError::NonFinite { .. }) => {
            return Ok(f64::INFINITY)
        }
        Err(e) => return Err(e.into()),
    };
    let decay = s2c_lti::decay_rate(cl.a(), cl.time())?;
    if !(decay.is_finite() && decay > 0.0) {
        return Ok(f64::INFINITY);
    }
    let hi = 2.0 * gamma_t;
    let own = certified_level_at(&cl, &built.lyapunov, hi);
    if let Some(level) = own {
        if level <= gamma_t * (1.0 + 1e-6) {
            retry.best = retry.best.min(level);
            return Ok(level);
        }
    }
    let mut cert = hinf_certificate_with(&cl, None, Some(&built.lyapunov), hi, analysis)?;
    // Centred on the loop's recomputed norm, the analysis SDPs can land much closer to it
    // on an ill-conditioned loop (AC4: 0.55918 → 0.55758 at a norm of 0.55753), and
    // sometimes farther, so the hinted search is a second try, kept only when lower. It
    // costs as much as the first (seconds on HF2D14, where it never helped), hence the
    // budget: once per synthesis, on a loose loop whose norm beats the best level so far.
    if retry.left > 0 {
        let h = s2c_verify::hinf_norm(&cl, &Default::default())
            .ok()
            .map(|h| h.value)
            .filter(|h| h.is_finite() && *h < retry.best);
        if let Some(h) = h {
            if cert.gamma_a.is_none_or(|g| g > h * (1.0 + HINTED_RETRY)) {
                retry.left -= 1;
                // An optional second try: its failure keeps the first certificate.
                let hinted =
                    hinf_certificate_with(&cl, Some(h), Some(&built.lyapunov), hi, analysis);
                if let Ok(hinted) = hinted {
                    if hinted
                        .gamma_a
                        .is_some_and(|g| cert.gamma_a.is_none_or(|c| g < c))
                    {
                        cert = hinted;
                    }
                }
            }
        }
    }
    let n = cl.nx();
    if let Some(level) = cert.gamma_a {
        if own.is_none_or(|o| level < o) && cert.x.len() == n {
            built.lyapunov = Mat::from_fn(n, n, |i, j| cert.x[i][j]);
        }
    }
    let level = cert.gamma_a.unwrap_or(f64::INFINITY);
    retry.best = retry.best.min(level);
    Ok(level)
}

/// `T` with `Tᵀ X T = T⁻¹ Y T⁻ᵀ = Σ` diagonal (`Y = L Lᵀ`, `Lᵀ X L = U Σ² Uᵀ`,
/// `T = L U Σ^-½`); `None` when X or Y is not positive definite.
fn balancing(x: &Mat<f64>, y: &Mat<f64>) -> Option<Mat<f64>> {
    let n = x.nrows();
    let l = y.llt(faer::Side::Lower).ok()?.L().to_owned();
    let m = l.transpose() * x * &l;
    let m = Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let evd = m.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let s = evd.S();
    let u = evd.U();
    if !(0..n).all(|i| s[i] > 0.0 && s[i].is_finite()) {
        return None;
    }
    // Σ = (eigenvalues)^½, so T = L U Σ^-½ = L U diag(s^-¼).
    let t = Mat::from_fn(n, n, |i, j| {
        (0..n).map(|k| l[(i, k)] * u[(k, j)]).sum::<f64>() / s[j].powf(0.25)
    });
    (0..n)
        .all(|i| (0..n).all(|j| t[(i, j)].is_finite()))
        .then_some(t)
}

/// The largest β with `X ⪰ β² Y⁻¹`: `β² = λ_min(Y^½ X Y^½)` (NaN when Y is not
/// positive definite).
fn coupling_beta(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
    let Ok(llt) = y.llt(faer::Side::Lower) else {
        return f64::NAN;
    };
    let l = llt.L().to_owned();
    let m = l.transpose() * x * &l;
    match m.self_adjoint_eigenvalues(faer::Side::Lower) {
        Ok(ev) if !ev.is_empty() && ev[0] > 0.0 => ev[0].sqrt(),
        _ => f64::NAN,
    }
}

/// The independent check of an output-feedback design on the loop it closes
/// (docs/method.md §5c): the closed loop of order 2 n_x is formed from the plant and the
/// controller, its stability decided from its eigenvalues, and the analysis
/// bounded-real lemma of that fixed loop solved and re-checked by Cholesky, giving γ_a.
///
/// `hinf_hint` (for example `s2c_verify::hinf_norm` of [`OutputFeedbackCertificate::closed_loop`])
/// only centres the search. The caller that recomputes ‖T_zw‖∞ independently calls the
/// design certified when `stable`, γ_a exists and ‖T_zw‖∞ ≤ γ_a (1 + 1e-6).
pub fn check_output_feedback(
    plant: &Plant,
    design: &OutputFeedbackDesign,
    hinf_hint: Option<f64>,
    opts: &AnalysisOptions,
) -> Result<OutputFeedbackCertificate> {
    let cl = plant.output_feedback_loop(&design.controller)?;
    let decay = s2c_lti::decay_rate(cl.a(), cl.time())?;
    let stable = decay.is_finite() && decay > 0.0;
    // The synthesis's own 𝒳 is one candidate (the LMI re-checked at the returned point);
    // the analysis SDPs of the fixed loop are the other.
    let hi = 2.0
        * design
            .gamma
            .max(hinf_hint.filter(|h| h.is_finite()).unwrap_or(0.0));
    let mut hinf = hinf_certificate_with(&cl, hinf_hint, Some(&design.lyapunov), hi, opts)?;
    // The synthesis ran the search without the hint (and, once, with it), and the design
    // carries the Lyapunov matrix that proved its level, a candidate of both searches;
    // where the hinted search lands higher, the plain one is run too.
    let loose = hinf.gamma_a.is_none_or(|g| g > design.gamma * (1.0 + 1e-6));
    if loose && hinf_hint.is_some() {
        let plain = hinf_certificate_with(&cl, None, Some(&design.lyapunov), hi, opts)?;
        if plain
            .gamma_a
            .is_some_and(|p| hinf.gamma_a.is_none_or(|g| p < g))
        {
            hinf = plain;
        }
    }
    let region_met = design.decay_rate.map(|alpha| decay >= alpha * (1.0 - 1e-9));
    Ok(OutputFeedbackCertificate {
        closed_loop: cl,
        stable,
        decay_rate: decay,
        decay_region_met: region_met,
        hinf,
    })
}

/// What [`check_output_feedback`] found on the reconstructed closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputFeedbackCertificate {
    /// The closed loop w → z in the state `(x, x_k)`.
    pub closed_loop: StateSpace,
    /// Every closed-loop pole is strictly stable.
    pub stable: bool,
    /// The closed loop's decay rate (continuous: −max Re λ; discrete: −ln ρ / T).
    pub decay_rate: f64,
    /// With a decay region: whether the loop's poles meet it (measured from the
    /// eigenvalues).
    pub decay_region_met: Option<bool>,
    /// The analysis bounded-real certificate γ_a of the closed loop.
    pub hinf: HinfCertificate,
}

/// Why no output-feedback controller can stabilise `plant`, when the plant itself is the
/// reason (PBH tests, [`s2c_lti::uncontrollable_unstable_mode`]): an unstable mode that u
/// cannot move (naming B), or one that y cannot see (naming C: the same test on the dual
/// pair (Aᵀ, Cᵀ)). `None` when the plant is stabilisable and detectable, so that an
/// infeasible LMI is then the γ bound's or the decay region's doing.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{Plant, PlantMatrices, TimeDomain};
/// let p = Plant::new("hidden", PlantMatrices {
///     a: mat![[1.0, 0.0], [0.0, -1.0]], b1: mat![[1.0], [1.0]], b: mat![[1.0], [1.0]],
///     c1: mat![[1.0, 1.0]], c: mat![[0.0, 1.0]], d11: mat![[0.0]], d12: mat![[1.0]],
///     d21: mat![[1.0]], d22: mat![[0.0]] }, TimeDomain::Continuous).unwrap();
/// let why = s2c_lmi::output_feedback::structural_obstruction(&p).unwrap().unwrap();
/// assert!(why.starts_with("C:") && why.contains("not seen"), "{why}");
/// ```
pub fn structural_obstruction(plant: &Plant) -> Result<Option<String>> {
    if let Some(m) = s2c_lti::uncontrollable_unstable_mode(plant)? {
        return Ok(Some(format!("B: {m}")));
    }
    let d = plant.dims();
    let dual = Plant::new(
        plant.name(),
        s2c_lti::PlantMatrices {
            a: plant.a().transpose().to_owned(),
            b1: Mat::zeros(d.nx, 1),
            b: plant.c().transpose().to_owned(),
            c1: Mat::zeros(1, d.nx),
            c: Mat::zeros(0, d.nx),
            d11: Mat::zeros(1, 1),
            d12: Mat::zeros(1, d.ny),
            d21: Mat::zeros(0, 1),
            d22: Mat::zeros(0, d.ny),
        },
        plant.time(),
    )?;
    Ok(s2c_lti::uncontrollable_unstable_mode(&dual)?.map(|m| {
        let l = m.eigenvalue;
        format!(
            "C: the eigenvalue {:.6e}{} of A is not stable and is not seen in the measured output y: rank [A − λI; C] = {} < nx = {} (PBH test on (Aᵀ, Cᵀ)); no output-feedback controller stabilises the plant",
            l.re,
            if l.im == 0.0 {
                String::new()
            } else {
                format!(" {} {:.6e}j", if l.im < 0.0 { "-" } else { "+" }, l.im.abs())
            },
            m.rank,
            m.nx
        )
    }))
}
