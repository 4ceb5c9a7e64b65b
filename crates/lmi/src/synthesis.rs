//! H∞ state-feedback synthesis by the bounded-real lemma (the Solv role, docs/method.md §2).
//!
//! With `X = Xᵀ`, `Y` and γ as variables, minimise γ subject to
//!
//! ```text
//! Ψ(X,Y,γ) = [ He(A X + B Y)   B1     (C1 X + D12 Y)ᵀ ]
//!            [ B1ᵀ             −γ I   D11ᵀ            ]  ⪯ −ε (1 + γ) I
//!            [ C1 X + D12 Y    D11    −γ I            ]
//!
//! X ⪰ x_min I
//! He(A X + B Y) + 2 α X ⪯ −ε I        (decay region, when α is set)
//! γ_min ≤ γ ≤ γ_max                    (each bound optional)
//! ```
//!
//! and return `K = Y X⁻¹`. Then `A + B K` is Hurwitz, every closed-loop pole has real part
//! ≤ −α, and `‖T_zw‖∞ < γ` for `T_zw = (A + BK, B1, C1 + D12 K, D11)`. The margin on Ψ
//! grows with γ because an absolute ε fails at large γ (HF2D12 has γ ≈ 1e6).
//!
//! A discrete plant is synthesised natively by default ([`DiscreteMethod::Native`],
//! docs/method.md §5b): the same variables and bounds with the discrete bounded-real matrix
//!
//! ```text
//! [ −X           A X + B Y     B1      0               ]
//! [ (A X + B Y)ᵀ  −X           0       (C1 X + D12 Y)ᵀ ]  ⪯ −ε (1 + γ) I
//! [ B1ᵀ           0            −γ I    D11ᵀ            ]
//! [ 0             C1 X + D12 Y D11     −γ I            ]
//!
//! [ −r X          A X + B Y ]
//! [ (A X + B Y)ᵀ  −r X      ]  ⪯ −ε I,   r = e^(−α T)     (disk region, when α is set)
//! ```
//!
//! so that `K` is the gain of the discrete loop, `ρ(A + BK) ≤ r` and its discrete
//! `‖T_zw‖∞ < γ`. Re-centring uses the same congruence with `T = diag(R⁻ᵀ, R⁻ᵀ, I, I)`.
//! With [`DiscreteMethod::Tustin`] the plant is synthesised on its exact Tustin image
//! (docs/method.md §3); the design then also carries the discrete gain
//! `K_d = ½ (I − ½ K B_d)⁻¹ K (I + A_d)`, which places the discrete poles at the Tustin
//! images of the continuous ones. Its γ bounds the image only, which
//! [`crate::certificate`] reports.
//!
//! # Two paths
//!
//! [`SynthesisSettings::method`] chooses how the problem is solved. The LMI above is the
//! general path. For a continuous synthesis plant with `D12ᵀD12 ≻ 0` and no gain bound,
//! [`crate::riccati`] solves the same problem by γ-iteration on the H∞ Riccati equation
//! in O(n³) time and O(n²) memory, and hands back the same (X, Y), which the same
//! [`check_certificate`] decides (docs/method.md §2a). [`SynthesisMethod::Auto`], the
//! default, takes it where it applies and the constraints allow (no decay region while
//! the LMI fits in memory; the X bounds met at its point), and the LMI otherwise; a plant
//! too large for the LMI goes the Riccati way. [`StateFeedbackDesign::method`] and
//! [`StateFeedbackDesign::method_note`] record which path ran and why.
//!
//! # Where the optimum is not attained
//!
//! On NN3 and AC4 (and mildly NN1, HE1, HF2D14) the infimum of γ lies at X, Y → ∞, so
//! an interior-point method stops where its Newton systems lose accuracy, at a γ that
//! depends on rounding. The synthesis then re-solves the same LMI in the state
//! coordinates `x = R x̂` of its last point (`R Rᵀ = X₀`, Cholesky): each constraint
//! `F ⪰ 0` becomes the congruence `Tᵀ F T` with `T = diag(R⁻ᵀ, I)`, margins included, so
//! the feasible set is unchanged while the last point becomes X̂ = I. One step is bounded
//! by `X ⪯ 10 X₀`, so that the point stays within what an f64 re-check can decide, and a
//! step is kept only when its certified level is lower ([`SynthesisSettings::recentrings`]).
//! A first solve that ends in a numerical failure (the iterates ran off toward X → ∞) is
//! retried once with `X ⪯ 1e6 x_min I`, a compact LMI whose solutions solve the original.
//!
//! # References
//! - P. Gahinet and P. Apkarian, *A linear matrix inequality approach to H∞ control*,
//!   Int. J. Robust Nonlinear Control 4(4), 1994.
//! - S. Boyd et al., *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994,
//!   §7.5 (state-feedback bounded-real lemma) and §5.1 (decay rate).
//! - docs/method.md §2–§3 of this project.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use s2c_lti::{Plant, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::certificate::check_certificate;
use crate::error::{LmiError, Result};
use crate::expr::MatExpr;
use crate::problem::{LmiProblem, SolveInfo, SolverSettings};
use crate::riccati::{
    riccati_applies, riccati_state_feedback, RiccatiNotApplicable, RiccatiOutcome,
};

/// The settling-time rule of the paper: α = 3.9 / T_s (2 % settling of e^{−αt}).
pub const SETTLING_TIME_FACTOR: f64 = 3.9;

/// *What* [`hinf_state_feedback`] solves: the constraints of the LMI (module docs).
///
/// These are the design targets a loop sets per iteration ([`HinfOptions::constraints`]);
/// *how* the LMI is solved lives apart in [`SynthesisSettings`], so that a caller who sets
/// one never overwrites the other.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HinfConstraints {
    /// Decay rate α of the LMI region (`None`: no decay constraint).
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate: Option<f64>,
    /// Lower bound on γ (the gamma floor).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_min: Option<f64>,
    /// Upper bound on γ (the requirement).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_max: Option<f64>,
    /// `X ⪰ x_min_eig · I` (the paper's 0.1).
    #[serde(with = "s2c_json::float")]
    pub x_min_eig: f64,
    /// `X ⪯ x_max_eig · I` (`None`: no bound). With `x_min_eig` it bounds cond(X) by
    /// κ = x_max_eig / x_min_eig, and with it the transient peak of every trajectory:
    /// V = xᵀX⁻¹x does not increase (He(A_cl X) ≺ 0 is a block of Ψ ≺ 0), so
    /// ‖x(t)‖ ≤ √κ · e^(−αt) · ‖x(0)‖ and the state-norm overshoot is at most √κ − 1.
    #[serde(with = "s2c_json::float_opt")]
    pub x_max_eig: Option<f64>,
    /// A bound on the gain, `‖K‖₂ ≤ gain_max` (`None`: no bound), for actuator limits.
    /// Imposed as `[X Yᵀ; Y μ² I] ⪰ 0` with `μ² = gain_max² · x_min_eig`: that is
    /// `K X Kᵀ ⪯ μ² I`, and with `X ⪰ x_min I` it gives `‖K‖₂ ≤ gain_max` (sufficient,
    /// so it may cost more γ than the bound alone would; Boyd et al. 1994, §7.2.3).
    /// Where the optimum is not attained (NN3: ‖K‖ ≈ 1e5 without it) it also makes the
    /// LMI compact.
    #[serde(with = "s2c_json::float_opt")]
    pub gain_max: Option<f64>,
    /// Include D11 in Ψ. `false` is the paper's Ψ; its result is only certified when the
    /// check with the true D11 passes.
    pub include_d11: bool,
}

impl Default for HinfConstraints {
    fn default() -> Self {
        Self {
            decay_rate: None,
            gamma_min: None,
            gamma_max: None,
            x_min_eig: 0.1,
            x_max_eig: None,
            gain_max: None,
            include_d11: true,
        }
    }
}

/// *How* [`hinf_state_feedback`] solves its LMI: margins, re-solves and the conic
/// solver. None of these change what is certified; they change whether and how tightly
/// the certificate is reached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SynthesisSettings {
    /// Strict-inequality margin ε (docs/method.md §2).
    #[serde(with = "s2c_json::float")]
    pub strict_margin: f64,
    /// How ε enters the bounded-real-lemma constraint.
    pub margin_scaling: MarginScaling,
    /// Re-solves allowed when the solver's point fails the Cholesky re-check at its own
    /// γ (clarabel's feasibility tolerance is relative to its scaled data, so on hard
    /// problems such as HE1, HE2 and DIS2 the point violates Ψ ≺ 0 by more than ε).
    /// A failed check is answered first by *polishing*: the same LMI with `Y = K X` for
    /// the returned K, an analysis problem in (X, γ) that clarabel solves accurately even
    /// where the synthesis problem has an unbounded direction (D12 = 0). If that does not
    /// certify, the next re-solve raises ε to three times the larger of ε and the observed
    /// violation, and so on; the best-certified attempt is returned, and the
    /// design records the margin used.
    pub refinements: u32,
    /// Re-solves of the same LMI in the state coordinates of the best point so far,
    /// `x = R x̂` with `R Rᵀ = X₀`, taken while the last point looks stalled (status
    /// almost optimal, a failed re-check, or cond(X) ≥ 1e4) and kept only when they
    /// certify a lower γ. Where the optimum is not attained (NN3 and AC4: the infimum lies
    /// at X, Y → ∞) the interior-point method stops where its Newton systems lose
    /// accuracy, at a γ that depends on rounding; in the new coordinates the last point is
    /// X̂ = I and the solver goes on. Every constraint is transformed by congruence,
    /// margins included, and one step bounds `X ⪯ 10 X₀` so that the point stays within
    /// what an f64 re-check can decide. A round that gains less than 1e-3 in γ_c is kept
    /// but ends the search. `0` gives the plain single solve.
    pub recentrings: u32,
    /// How a discrete plant is synthesised: natively by the discrete bounded-real lemma
    /// (the default; the certificate covers the loop K closes) or on its Tustin image
    /// (the paper's method; the certificate covers the image only). Ignored for a
    /// continuous plant.
    pub discrete_method: DiscreteMethod,
    /// Retry a first solve that ends in `numerical_error` with the other KKT
    /// factorisation, a larger margin and, with `gamma_max` set, without that bound
    /// (re-checked against it); see `numerical_retries` in this module. `false` keeps only
    /// the compact restart (X ⪯ 1e6 x_min I), the behaviour before these retries.
    pub numerical_retries: bool,
    /// Which path solves the problem: the Riccati path where it applies (`auto`, the
    /// default), or one of them forced ([`SynthesisMethod`], docs/method.md §2a).
    pub method: SynthesisMethod,
    /// Conic solver settings.
    pub solver: SolverSettings,
}

impl Default for SynthesisSettings {
    fn default() -> Self {
        Self {
            strict_margin: 1e-7,
            margin_scaling: MarginScaling::WithGamma,
            refinements: 6,
            recentrings: 3,
            discrete_method: DiscreteMethod::Native,
            numerical_retries: true,
            method: SynthesisMethod::Auto,
            solver: SolverSettings::default(),
        }
    }
}

/// How a discrete plant is synthesised ([`SynthesisSettings::discrete_method`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscreteMethod {
    /// The discrete bounded-real lemma with the disk region |λ| ≤ e^(−α T)
    /// (docs/method.md §5b): K is the gain of the discrete loop, and it is certified.
    #[default]
    Native,
    /// The exact Tustin image, then `K_d` (docs/method.md §3), as the paper does.
    Tustin,
}

impl DiscreteMethod {
    /// The lowercase name (`native`, `tustin`).
    pub fn as_str(self) -> &'static str {
        match self {
            DiscreteMethod::Native => "native",
            DiscreteMethod::Tustin => "tustin",
        }
    }
}

/// Which path [`hinf_state_feedback`] takes ([`SynthesisSettings::method`],
/// docs/method.md §2a). Either way the point is certified by the same Cholesky re-check of
/// Ψ ([`check_certificate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SynthesisMethod {
    /// The Riccati path where it applies and the constraints allow (no gain bound, no
    /// decay region unless the LMI is too large, X bounds met at its point), the LMI
    /// otherwise; the design records which was used and why.
    #[default]
    Auto,
    /// The γ-iteration on the H∞ Riccati equation ([`crate::riccati`]): O(n³) per γ
    /// step, O(n²) memory. Where it does not apply this is an error naming why.
    Riccati,
    /// The bounded-real-lemma LMI of the module docs, solved by clarabel.
    Lmi,
}

impl SynthesisMethod {
    /// The lowercase name (`auto`, `riccati`, `lmi`).
    pub fn as_str(self) -> &'static str {
        match self {
            SynthesisMethod::Auto => "auto",
            SynthesisMethod::Riccati => "riccati",
            SynthesisMethod::Lmi => "lmi",
        }
    }
}

impl std::str::FromStr for SynthesisMethod {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "auto" => Ok(SynthesisMethod::Auto),
            "riccati" => Ok(SynthesisMethod::Riccati),
            "lmi" => Ok(SynthesisMethod::Lmi),
            other => Err(format!(
                "unknown synthesis method {other:?}: expected auto, riccati or lmi"
            )),
        }
    }
}

/// Options of [`hinf_state_feedback`]: what is solved and how.
///
/// ```
/// use s2c_lmi::{HinfConstraints, HinfOptions};
/// let o = HinfOptions::from(HinfConstraints { gamma_max: Some(20.0), ..Default::default() });
/// assert_eq!(o.settings, Default::default());
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct HinfOptions {
    /// The LMI's constraints (γ bounds, α, X bounds, gain bound, D11).
    pub constraints: HinfConstraints,
    /// Margins, re-solves and solver settings.
    pub settings: SynthesisSettings,
}

impl From<HinfConstraints> for HinfOptions {
    fn from(constraints: HinfConstraints) -> Self {
        Self {
            constraints,
            settings: SynthesisSettings::default(),
        }
    }
}

impl HinfOptions {
    /// Default options with the decay rate of a settling-time target, α = 3.9 / T_s.
    ///
    /// ```
    /// let o = s2c_lmi::HinfOptions::from_settling_time(10.0).unwrap();
    /// assert!((o.constraints.decay_rate.unwrap() - 0.39).abs() < 1e-15);
    /// assert!(s2c_lmi::HinfOptions::from_settling_time(-1.0).is_err());
    /// ```
    pub fn from_settling_time(ts: f64) -> Result<Self> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(LmiError::InvalidOption {
                option: "settling_time",
                reason: format!("must be positive and finite, got {ts}"),
            });
        }
        Ok(HinfConstraints {
            decay_rate: Some(SETTLING_TIME_FACTOR / ts),
            ..HinfConstraints::default()
        }
        .into())
    }

    /// Checks every option, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |option: &'static str, reason: String| Err(LmiError::InvalidOption { option, reason });
        if let Some(a) = self.constraints.decay_rate {
            if !(a.is_finite() && a >= 0.0) {
                return bad(
                    "decay_rate",
                    format!("must be non-negative and finite, got {a}"),
                );
            }
        }
        for (option, g) in [
            ("gamma_min", self.constraints.gamma_min),
            ("gamma_max", self.constraints.gamma_max),
        ] {
            if let Some(g) = g {
                if !(g.is_finite() && g > 0.0) {
                    return bad(option, format!("must be positive and finite, got {g}"));
                }
            }
        }
        if let (Some(lo), Some(hi)) = (self.constraints.gamma_min, self.constraints.gamma_max) {
            if lo > hi {
                return bad("gamma_min", format!("{lo} exceeds gamma_max {hi}"));
            }
        }
        if !(self.constraints.x_min_eig.is_finite() && self.constraints.x_min_eig > 0.0) {
            return bad(
                "x_min_eig",
                format!(
                    "must be positive and finite, got {}",
                    self.constraints.x_min_eig
                ),
            );
        }
        if let Some(hi) = self.constraints.x_max_eig {
            if !(hi.is_finite() && hi > self.constraints.x_min_eig) {
                return bad(
                    "x_max_eig",
                    format!(
                        "must be finite and above x_min_eig = {}, got {hi}",
                        self.constraints.x_min_eig
                    ),
                );
            }
        }
        if let Some(k) = self.constraints.gain_max {
            if !(k.is_finite() && k > 0.0) {
                return bad("gain_max", format!("must be positive and finite, got {k}"));
            }
        }
        if !(self.settings.strict_margin.is_finite() && self.settings.strict_margin >= 0.0) {
            return bad(
                "strict_margin",
                format!(
                    "must be non-negative and finite, got {}",
                    self.settings.strict_margin
                ),
            );
        }
        Ok(())
    }
}

/// How the strict-inequality margin ε enters `Ψ ⪯ −margin · I`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarginScaling {
    /// `Ψ ⪯ −ε (1 + γ) I` (docs/method.md §2, the default): the margin grows with γ, so it
    /// stays meaningful at γ ≈ 1e6 (HF2D12).
    WithGamma,
    /// `Ψ ⪯ −ε I`, a fixed margin (what CVXPY users usually write, and what the bundled
    /// reference values were computed with).
    Absolute,
}

/// The discrete-time part of a design made on a Tustin image.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteGain {
    /// Sample time of the discrete plant.
    pub ts: f64,
    /// `K_d = ½ (I − ½ K B_d)⁻¹ K (I + A_d)`, the gain for the discrete plant.
    pub k_d: Mat<f64>,
}

/// A state-feedback design returned by [`hinf_state_feedback`].
#[derive(Debug, Clone, PartialEq)]
pub struct StateFeedbackDesign {
    /// The gain `K = Y X⁻¹` (for a discrete plant synthesised natively: the discrete gain;
    /// on the Tustin path: the gain of its continuous image).
    pub k: Mat<f64>,
    /// The level of the returned point: γ as the solver returned it, or, when the
    /// solver's point only holds slightly above it (≤ γ·(1 + 1e-3)), that certified level.
    /// Not yet cross-checked; see [`crate::certificate`].
    pub gamma: f64,
    /// γ exactly as the solver returned it.
    pub gamma_solver: f64,
    /// The Lyapunov matrix X.
    pub x: Mat<f64>,
    /// Y = K X.
    pub y: Mat<f64>,
    /// The decay rate α imposed (if any).
    pub decay_rate: Option<f64>,
    /// The gain bound `‖K‖₂ ≤ gain_max` imposed (if any).
    pub gain_max: Option<f64>,
    /// Whether Ψ included D11.
    pub include_d11: bool,
    /// The plant the LMI was solved on: the plant itself (continuous, or discrete
    /// synthesised natively), or the Tustin image of a discrete plant.
    pub synthesis_plant: Plant,
    /// For a discrete plant: the discrete gain.
    pub discrete: Option<DiscreteGain>,
    /// Solver statistics of the final solve.
    pub solve: SolveInfo,
    /// The strict margin ε of the returned attempt.
    pub strict_margin_used: f64,
    /// Re-solves with a larger margin that were needed (see
    /// [`SynthesisSettings::refinements`]).
    pub refinements: u32,
    /// Re-centrings that improved the point (see [`SynthesisSettings::recentrings`]); the
    /// design's X and Y are in the plant's coordinates either way.
    pub recentrings: u32,
    /// The path that produced the point: [`SynthesisMethod::Lmi`] or
    /// [`SynthesisMethod::Riccati`] (never `Auto`). For a Riccati point, `solve` counts
    /// Riccati solves as iterations and `strict_margin_used` is the regularisation δ
    /// (relative) of its strict Riccati inequality.
    pub method: SynthesisMethod,
    /// Why `auto` took this path when it was not the Riccati path (the Riccati path's reason
    /// for not applying), or a note on a conservative Riccati point.
    pub method_note: Option<String>,
}

impl StateFeedbackDesign {
    /// True when the LMI was solved on a discrete plant itself (docs/method.md §5b): then
    /// `k` is the discrete gain (`discrete.k_d` equals it) and the certificate covers the
    /// discrete loop.
    pub fn is_native_discrete(&self) -> bool {
        !self.synthesis_plant.time().is_continuous()
    }

    /// True when a discrete plant was designed on its Tustin image: then the LMI
    /// certifies the image only (docs/method.md §3), whatever the recomputed norm.
    pub fn is_tustin_image(&self) -> bool {
        self.discrete.is_some() && !self.is_native_discrete()
    }
}

/// The outcome of [`hinf_state_feedback`]: a design, or the solver's reason for none.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Synthesis {
    /// The solver returned a point (status optimal or almost optimal).
    Design(StateFeedbackDesign),
    /// Infeasible, iteration limit or numerical failure.
    NoDesign(SolveInfo),
}

impl Synthesis {
    /// The design, if any.
    pub fn design(&self) -> Option<&StateFeedbackDesign> {
        match self {
            Synthesis::Design(d) => Some(d),
            Synthesis::NoDesign(_) => None,
        }
    }
    /// The design, if any, by value.
    pub fn into_design(self) -> Option<StateFeedbackDesign> {
        match self {
            Synthesis::Design(d) => Some(d),
            Synthesis::NoDesign(_) => None,
        }
    }
    /// Solver statistics.
    pub fn info(&self) -> SolveInfo {
        match self {
            Synthesis::Design(d) => d.solve,
            Synthesis::NoDesign(i) => *i,
        }
    }
}

/// The continuous plant on which the Tustin path synthesises a plant: itself, or the
/// exact Tustin image of a discrete plant (docs/method.md §3).
pub fn synthesis_plant(plant: &Plant) -> Result<Plant> {
    match plant.time() {
        TimeDomain::Continuous => Ok(plant.clone()),
        TimeDomain::Discrete { .. } => Ok(plant.d2c(s2c_lti::Method::Tustin { prewarp: None })?),
    }
}

/// The plant the LMI is solved on under `method`: the plant itself when it is continuous
/// or synthesised natively, else its Tustin image ([`synthesis_plant`]).
pub fn synthesis_plant_for(plant: &Plant, method: DiscreteMethod) -> Result<Plant> {
    match (plant.time(), method) {
        (TimeDomain::Discrete { .. }, DiscreteMethod::Native) => Ok(plant.clone()),
        _ => synthesis_plant(plant),
    }
}

/// The plant matrices of the LMI, in the plant's state coordinates or in `x = R x̂`.
struct Coeffs {
    a: Mat<f64>,
    b: Mat<f64>,
    b1: Mat<f64>,
    c1: Mat<f64>,
    d12: Mat<f64>,
    d11: Mat<f64>,
}

impl Coeffs {
    fn new(p: &Plant, include_d11: bool, frame: Option<&Frame>) -> Self {
        let d11 = if include_d11 {
            p.d11().to_owned()
        } else {
            Mat::zeros(p.dims().nz, p.dims().nw)
        };
        match frame {
            None => Self {
                a: p.a().to_owned(),
                b: p.b().to_owned(),
                b1: p.b1().to_owned(),
                c1: p.c1().to_owned(),
                d12: p.d12().to_owned(),
                d11,
            },
            Some(f) => Self {
                a: &f.r_inv * p.a() * &f.r,
                b: &f.r_inv * p.b(),
                b1: &f.r_inv * p.b1(),
                c1: p.c1() * &f.r,
                d12: p.d12().to_owned(),
                d11,
            },
        }
    }
}

/// State coordinates `x = R x̂` with `R Rᵀ = X₀` (R the Cholesky factor of a previous
/// point's X). In them `X = R X̂ Rᵀ`, `Y = Ŷ Rᵀ`, and every LMI of the module docs is
/// the congruence `Tᵀ F T` of the original one, `T = diag(R⁻ᵀ, I)`: the same feasible
/// set, with `X ⪰ x_min I` read as `X̂ ⪰ x_min M` and each margin `ε I` as
/// `ε diag(M, I)`, where `M = R⁻¹ R⁻ᵀ` (not X₀⁻¹ = R⁻ᵀ R⁻¹).
struct Frame {
    r: Mat<f64>,
    r_inv: Mat<f64>,
    /// `M = R⁻¹ R⁻ᵀ`.
    metric: Mat<f64>,
}

impl Frame {
    /// `None` when `x0` is not positive definite.
    fn at(x0: MatRef<'_, f64>) -> Option<Self> {
        let llt = x0.llt(Side::Lower).ok()?;
        let r = llt.L().to_owned();
        let n = r.nrows();
        let mut r_inv = Mat::<f64>::identity(n, n);
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            r.as_ref(),
            r_inv.as_mut(),
            faer::Par::Seq,
        );
        let metric = &r_inv * r_inv.transpose();
        let ok = |m: &Mat<f64>| (0..n).all(|j| (0..n).all(|i| m[(i, j)].is_finite()));
        (ok(&r_inv) && ok(&metric)).then_some(Self { r, r_inv, metric })
    }

    /// `X = R X̂ Rᵀ` (symmetrised) and `Y = Ŷ Rᵀ`.
    fn to_plant_coordinates(&self, x_hat: &Mat<f64>, y_hat: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let x = &self.r * x_hat * self.r.transpose();
        let x = Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]));
        (x, y_hat * self.r.transpose())
    }
}

/// `Ψ` of docs/method.md §2 as an affine expression in (X, Y, γ); `d11` may be zero for the
/// paper's variant.
fn psi_expr(c: &Coeffs, x: &MatExpr, y: &MatExpr, gamma: &crate::Scalar) -> Result<MatExpr> {
    let (nw, nz) = (c.b1.ncols(), c.c1.nrows());
    let ax_by = x.left_mul(c.a.as_ref())?.add(&y.left_mul(c.b.as_ref())?)?;
    let he = ax_by.he()?;
    let b1 = MatExpr::constant(c.b1.as_ref());
    let cz = x
        .left_mul(c.c1.as_ref())?
        .add(&y.left_mul(c.d12.as_ref())?)?;
    let gw = gamma.times_identity(nw).scale(-1.0);
    let gz = gamma.times_identity(nz).scale(-1.0);
    let d11 = MatExpr::constant(c.d11.as_ref());
    MatExpr::sym_block(&[
        vec![Some(&he)],
        vec![Some(&b1.transpose()), Some(&gw)],
        vec![Some(&cz), Some(&d11), Some(&gz)],
    ])
}

/// The discrete bounded-real matrix of docs/method.md §5b as an affine expression in
/// (X, Y, γ): rows (x⁺, x, w, z),
///
/// ```text
/// [ −X           A X + B Y     B1      0               ]
/// [ (A X + B Y)ᵀ  −X           0       (C1 X + D12 Y)ᵀ ]
/// [ B1ᵀ           0            −γ I    D11ᵀ            ]
/// [ 0             C1 X + D12 Y D11     −γ I            ]
/// ```
fn psi_discrete_expr(
    c: &Coeffs,
    x: &MatExpr,
    y: &MatExpr,
    gamma: &crate::Scalar,
) -> Result<MatExpr> {
    let (nw, nz) = (c.b1.ncols(), c.c1.nrows());
    let ax_by = x.left_mul(c.a.as_ref())?.add(&y.left_mul(c.b.as_ref())?)?;
    let cz = x
        .left_mul(c.c1.as_ref())?
        .add(&y.left_mul(c.d12.as_ref())?)?;
    let mx = x.scale(-1.0);
    let b1t = MatExpr::constant(c.b1.transpose());
    let gw = gamma.times_identity(nw).scale(-1.0);
    let gz = gamma.times_identity(nz).scale(-1.0);
    let d11 = MatExpr::constant(c.d11.as_ref());
    MatExpr::sym_block(&[
        vec![Some(&mx)],
        vec![Some(&ax_by.transpose()), Some(&mx)],
        vec![Some(&b1t), None, Some(&gw)],
        vec![None, Some(&cz), Some(&d11), Some(&gz)],
    ])
}

/// The disk region |λ(A + BK)| ≤ r as `[−r X, A X + B Y; (A X + B Y)ᵀ, −r X]` (≺ 0).
fn disk_expr(c: &Coeffs, x: &MatExpr, y: &MatExpr, r: f64) -> Result<MatExpr> {
    let ax_by = x.left_mul(c.a.as_ref())?.add(&y.left_mul(c.b.as_ref())?)?;
    let rx = x.scale(-r);
    MatExpr::sym_block(&[vec![Some(&rx)], vec![Some(&ax_by.transpose()), Some(&rx)]])
}

/// The disk radius e^(−α T) of a decay rate α at sample time T.
pub fn disk_radius(alpha: f64, ts: f64) -> f64 {
    (-alpha * ts).exp()
}

/// Synthesises `u = K x` minimising the certified H∞ level γ (module docs).
///
/// An infeasible LMI (for example `gamma_max` below what the plant allows) is
/// [`Synthesis::NoDesign`], not an error; errors are bad options or a plant whose Tustin
/// image does not exist.
///
/// ```
/// let nn1 = s2c_lti::compleib::plant("NN1").unwrap();
/// let out = s2c_lmi::hinf_state_feedback(&nn1, &Default::default()).unwrap();
/// let design = out.design().expect("NN1 is stabilisable");
/// assert!(design.gamma > 0.0);
/// ```
pub fn hinf_state_feedback(plant: &Plant, opts: &HinfOptions) -> Result<Synthesis> {
    opts.validate()?;
    let sp = synthesis_plant_for(plant, opts.settings.discrete_method)?;
    match opts.settings.method {
        SynthesisMethod::Lmi => lmi_path(plant, &sp, opts, None),
        SynthesisMethod::Riccati => match riccati_state_feedback(&sp, opts, true)? {
            RiccatiOutcome::Design(d) => finish(plant, d),
            RiccatiOutcome::Infeasible(info) => Ok(Synthesis::NoDesign(info)),
            RiccatiOutcome::NotApplicable(why) => Err(LmiError::RiccatiNotApplicable(why)),
        },
        SynthesisMethod::Auto => {
            let fits = check_synthesis_size(&sp, opts).is_ok();
            let skip = match riccati_applies(&sp, opts) {
                Some(why) => Some(why),
                None if fits && opts.constraints.decay_rate.is_some() => {
                    Some(RiccatiNotApplicable::DecayRegionConservative)
                }
                None => None,
            };
            let why = match skip {
                Some(why) => why,
                // With the LMI out of reach a conservative Riccati point is the answer.
                None => match riccati_state_feedback(&sp, opts, !fits)? {
                    RiccatiOutcome::Design(d) => return finish(plant, d),
                    RiccatiOutcome::Infeasible(info) => return Ok(Synthesis::NoDesign(info)),
                    RiccatiOutcome::NotApplicable(why) => why,
                },
            };
            lmi_path(plant, &sp, opts, Some(why))
        }
    }
}

/// The LMI path on the synthesis plant `sp`; `riccati` is why `auto` did not take the
/// Riccati path (recorded in the design, and named in a [`LmiError::TooLarge`]).
fn lmi_path(
    plant: &Plant,
    sp: &Plant,
    opts: &HinfOptions,
    riccati: Option<RiccatiNotApplicable>,
) -> Result<Synthesis> {
    if let Err(e) = check_synthesis_size(sp, opts) {
        return Err(match (e, &riccati) {
            (
                LmiError::TooLarge {
                    estimate_bytes,
                    limit_bytes,
                    largest,
                    ..
                },
                Some(why),
            ) => LmiError::TooLarge {
                estimate_bytes,
                limit_bytes,
                largest,
                alternative: format!(
                    "the Riccati path (O(n²) memory) was tried and does not apply: {why}"
                ),
            },
            (e, _) => e,
        });
    }
    let note = riccati.map(|why| format!("auto chose the LMI: {why}"));
    let out = lmi_synthesis(plant, sp, opts)?;
    Ok(match out {
        Synthesis::Design(mut d) => {
            d.method_note = note;
            Synthesis::Design(d)
        }
        other => other,
    })
}

/// The LMI path proper (module docs), the size already checked.
fn lmi_synthesis(plant: &Plant, sp: &Plant, opts: &HinfOptions) -> Result<Synthesis> {
    let sp = sp.clone();
    let (mut best, opts) = match attempt(&sp, opts, None)? {
        Ok(a) => (a, opts.clone()),
        // A numerical failure is not a verdict on feasibility: see `numerical_retries`.
        Err(info) if info.status == crate::SolveStatus::NumericalError => {
            match numerical_retries(&sp, opts)? {
                Some(found) => found,
                None => return Ok(Synthesis::NoDesign(info)),
            }
        }
        Err(info) => return Ok(Synthesis::NoDesign(info)),
    };
    let opts = &opts;
    let mut rounds = 0;
    // The paper's Ψ without D11 fails the true-D11 check by formulation, not by stalling.
    while opts.constraints.include_d11 && rounds < opts.settings.recentrings && best.stalled() {
        rounds += 1;
        let Some(frame) = Frame::at(best.design.x.as_ref()) else {
            break;
        };
        // A failure in this optional step (solver error, singular X) keeps the design.
        match attempt(&sp, opts, Some(&frame)).unwrap_or_else(|_| Err(best.design.solve)) {
            Ok(mut next) if next.beats(&best) => {
                next.design.recentrings = rounds;
                // A small gain is kept but ends the search: each round is a full solve.
                let small = best.passes && next.certified > best.certified * (1.0 - RECENTRE_GAIN);
                best = next;
                if small {
                    break;
                }
            }
            // No progress in the new coordinates: the earlier point stands.
            _ => break,
        }
    }
    finish(plant, best.design)
}

/// The retries after a first solve that ended in `numerical_error`, in order; the first
/// that gives a point is kept, with the options it was solved with.
///
/// 1. The compact problem: where the optimum is not attained the iterates can run off
///    toward X → ∞ until the Newton systems break down (NN3 with OpenBLAS). The same LMI
///    with X ⪯ 1e6 x_min I is compact, and its solutions are solutions of the original,
///    which re-centring then improves.
/// 2. The other factorisation of the KKT systems (QDLDL ↔ faer's supernodal LDLᵀ):
///    their pivoting and regularisation differ, and so do the breakdowns.
/// 3. A hundred times the strict margin ε: a solution of it solves the original.
/// 4. With `gamma_max` set, the problem without that bound: a slack bound γ ≤ G above
///    the optimum can alone make clarabel fail. A point is kept only when it passes the
///    re-check with γ_c ≤ G, so that it is a certified solution of the problem asked.
fn numerical_retries(sp: &Plant, opts: &HinfOptions) -> Result<Option<(Attempt, HinfOptions)>> {
    let mut variants: Vec<HinfOptions> = Vec::new();
    if opts.constraints.x_max_eig.is_none() {
        let mut compact = opts.clone();
        compact.constraints.x_max_eig = Some(COMPACT_RESTART * opts.constraints.x_min_eig);
        variants.push(compact);
    }
    let mut other_kkt = opts.clone();
    other_kkt.settings.solver.kkt_solver = match opts.settings.solver.kkt_solver {
        crate::KktSolver::Faer => crate::KktSolver::Qdldl,
        _ => crate::KktSolver::Faer,
    };
    let mut margin = opts.clone();
    margin.settings.strict_margin = (opts.settings.strict_margin * 100.0).min(1e-3);
    let bound = opts.constraints.gamma_max;
    if opts.settings.numerical_retries {
        variants.push(other_kkt);
        variants.push(margin);
    }
    if bound.is_some() && opts.settings.numerical_retries {
        let mut free = opts.clone();
        free.constraints.gamma_max = None;
        variants.push(free);
    }
    for v in variants {
        // A failure of a retry (an error of the re-check on a wild point) is only a
        // retry that did not help.
        let Ok(Ok(a)) = attempt(sp, &v, None) else {
            continue;
        };
        if v.constraints.gamma_max.is_none() && bound.is_some() {
            match bound {
                Some(g) if a.passes && a.certified <= g => {}
                _ => continue,
            }
        }
        return Ok(Some((a, v)));
    }
    Ok(None)
}

/// Bytes per term of the expression layer (row, column, variable, coefficient), counted
/// twice for the intermediate products `A X`, `B Y` and their sum.
const EXPR_TERM_BYTES: u64 = 2 * 32;

/// [`LmiError::TooLarge`] for a plant whose synthesis LMIs would need more than
/// [`SolverSettings::memory_limit`], decided from the dimensions alone, before any
/// expression is built: the orders of the cones the synthesis creates are known, and for
/// nx in the thousands the expression layer alone (every entry of `A X + B Y` has
/// nx + nu terms) runs to hundreds of GB. [`hinf_state_feedback`] calls it first; a
/// caller can call it before other work on the plant.
pub fn check_synthesis_size(sp: &Plant, opts: &HinfOptions) -> Result<()> {
    let d = sp.dims();
    let blocks = if matches!(sp.time(), TimeDomain::Discrete { .. }) {
        2
    } else {
        1
    };
    let psi = blocks * d.nx + d.nw + d.nz;
    let mut orders = vec![psi, d.nx];
    if opts.constraints.x_max_eig.is_some() {
        orders.push(d.nx);
    }
    if opts.constraints.decay_rate.is_some() {
        orders.push(blocks * d.nx);
    }
    if opts.constraints.gain_max.is_some() {
        orders.push(d.nx + d.nu);
    }
    let nvars = d.nx * (d.nx + 1) / 2 + d.nu * d.nx + 1;
    let per_entry = (d.nx + d.nu) as u64;
    let nnz: u64 = orders
        .iter()
        .map(|&m| {
            (m as u64)
                .saturating_mul(m as u64)
                .saturating_mul(per_entry)
        })
        .fold(0, u64::saturating_add);
    let estimate = crate::problem::kkt_memory_estimate(&orders, 2, nvars, 0)
        .saturating_add(nnz.saturating_mul(EXPR_TERM_BYTES));
    let limit = opts.settings.solver.memory_limit;
    if estimate > limit {
        return Err(LmiError::TooLarge {
            estimate_bytes: estimate,
            limit_bytes: limit,
            largest: format!(
                "bounded-real lemma of order {psi} for nx = {}, nw = {}, nz = {}",
                d.nx, d.nw, d.nz
            ),
            alternative: "or use the Riccati path (--method riccati, SynthesisMethod::Riccati), \
                          which needs O(n²) memory and O(n³) time per γ step where it applies"
                .into(),
        });
    }
    Ok(())
}

/// What the best point of one [`attempt`] proves.
struct Attempt {
    design: StateFeedbackDesign,
    /// The Cholesky re-check passed.
    passes: bool,
    /// The certified level γ_c (∞ when none).
    certified: f64,
    /// λ_max(X) / λ_min(X).
    x_condition: f64,
}

/// cond(X) above which the point is taken as stalled toward X → ∞ (re-centring pays).
const STALL_CONDITION: f64 = 1e4;
/// How far one re-centring may move: `X ⪯ τ X₀`.
const RECENTRE_STEP: f64 = 10.0;
/// `X ⪯ COMPACT_RESTART · x_min I` for the restart after a numerical failure.
const COMPACT_RESTART: f64 = 1e6;
/// The relative gain in γ_c below which re-centring stops.
const RECENTRE_GAIN: f64 = 1e-3;

impl Attempt {
    /// Ranks by what a point proves: a passing re-check first, then the lowest γ_c.
    fn beats(&self, other: &Attempt) -> bool {
        (self.passes, -self.certified) > (other.passes, -other.certified)
    }

    /// The solver stopped short (almost optimal, a failed re-check) or ran X toward
    /// infinity: signs that the same LMI in re-centred coordinates gets further.
    fn stalled(&self) -> bool {
        !self.passes
            || self.design.solve.status == crate::SolveStatus::AlmostOptimal
            || self.x_condition.is_nan()
            || self.x_condition >= STALL_CONDITION
    }
}

/// Solves the LMI in the coordinates `frame`, with the re-check, polish and margin
/// re-solves of [`SynthesisSettings::refinements`]; the best point, or the solver's reason for
/// none.
fn attempt(
    sp: &Plant,
    opts: &HinfOptions,
    frame: Option<&Frame>,
) -> Result<std::result::Result<Attempt, SolveInfo>> {
    let mut eps = opts.settings.strict_margin;
    let mut refinements = 0;
    let mut best: Option<Attempt> = None;
    let mut polish_gain: Option<Mat<f64>> = None;
    let mut last_violation = 0.0_f64;
    loop {
        let lmi = BrlProblem::new(
            sp,
            opts,
            eps,
            polish_gain.as_ref().map(|k| k.as_ref()),
            frame,
        )?;
        let sol = lmi.problem.solve(&opts.settings.solver)?;
        let polished = polish_gain.take();
        if !sol.info.status.has_solution() {
            if polished.is_some() && refinements < opts.settings.refinements {
                // A failed polish is not a verdict on the synthesis problem: go on with
                // a larger margin.
                refinements += 1;
                eps = (3.0 * eps).max(3.0 * last_violation).max(1e-9);
                continue;
            }
            // A re-solve with a larger margin that fails keeps the earlier point.
            return Ok(best.ok_or(sol.info));
        }
        let x_hat = sol.symmetric(lmi.x)?;
        // With a fixed gain there is no Y variable: an empty 0 × nx stands in for it.
        let y_hat = match lmi.y {
            Some(yv) => sol.full(yv)?,
            None => Mat::zeros(0, x_hat.nrows()),
        };
        let (xm, y_free) = match frame {
            None => (x_hat, y_hat),
            Some(f) => f.to_plant_coordinates(&x_hat, &y_hat),
        };
        let k = match polished {
            Some(k) => k,
            None => match gain_from(xm.as_ref(), y_free.as_ref()) {
                Ok(k) => k,
                // A "solved" point whose X is not positive definite is a numerical
                // failure of this solve, not an error of the input: the earlier point
                // stands, or the caller's retries take over.
                Err(LmiError::InvalidOption { option: "X", .. }) => {
                    return Ok(best.ok_or(SolveInfo {
                        status: crate::SolveStatus::NumericalError,
                        ..sol.info
                    }));
                }
                Err(e) => return Err(e),
            },
        };
        // The certificate is checked at (X, K X): the point the deployed K induces, not
        // the solver's Y, which differs from K X by the rounding of Y X⁻¹.
        let ym = &k * &xm;
        let was_polish = lmi.y.is_none();
        let design = StateFeedbackDesign {
            k,
            gamma: sol.scalar(lmi.gamma)?,
            gamma_solver: sol.scalar(lmi.gamma)?,
            x: xm,
            y: ym,
            decay_rate: opts.constraints.decay_rate,
            gain_max: opts.constraints.gain_max,
            include_d11: opts.constraints.include_d11,
            synthesis_plant: sp.clone(),
            discrete: None,
            solve: sol.info,
            strict_margin_used: eps,
            refinements,
            recentrings: 0,
            method: SynthesisMethod::Lmi,
            method_note: None,
        };
        let cert = check_certificate(&design)?;
        let passes = cert.lmi_checks_passed;
        // The largest violation of the LMIs at the returned point, in units of ε.
        let scale = match opts.settings.margin_scaling {
            MarginScaling::WithGamma => 1.0 + design.gamma.max(0.0),
            MarginScaling::Absolute => 1.0,
        };
        // Ψ's margin is ε·scale, the decay region's plain ε: each violation (with the
        // check's rounding floor) in its own units.
        let floor = cert.rounding_floor;
        let violation = ((cert.psi_max_eig + floor) / scale)
            .max(cert.decay_max_eig.map_or(f64::NEG_INFINITY, |m| m + floor))
            .max(0.0);
        if !was_polish {
            last_violation = violation;
        }
        let next_gain = design.k.clone();
        let current = Attempt {
            certified: cert.gamma_certified.unwrap_or(f64::INFINITY),
            x_condition: cert.x_max_eig / cert.x_min_eig,
            design,
            passes,
        };
        if best.as_ref().is_none_or(|b| current.beats(b)) {
            best = Some(current);
        }
        // A passing point is final: it is reported at the level it proves (`finish`).
        // The paper-faithful Ψ (no D11) is re-checked with the true D11, so a failure
        // there is a property of the formulation, not of solver accuracy.
        if passes || !opts.constraints.include_d11 || refinements >= opts.settings.refinements {
            return Ok(Ok(best.expect("at least one attempt was recorded")));
        }
        refinements += 1;
        if !was_polish {
            // First try to certify this very gain: with K fixed the LMI has no unbounded
            // direction (plants with D12 = 0, such as NN3, drive Y to infinity), so
            // clarabel solves it accurately, and its solution is feasible for the
            // synthesis LMI as well.
            polish_gain = Some(next_gain);
            continue;
        }
        // Tightening the solver tolerances does not help: where this happens clarabel
        // stalls at the same point, its error relative to the size of X and Y. A margin
        // three times the observed violation moves the point inside the region.
        eps = (3.0 * eps).max(3.0 * last_violation).max(1e-9);
    }
}

/// The LMI of the module docs with its variable handles.
struct BrlProblem {
    problem: LmiProblem,
    x: crate::SymmetricVar,
    /// The Y variable, or `None` when Y = K X for a fixed K.
    y: Option<crate::FullVar>,
    gamma: crate::Scalar,
}

impl BrlProblem {
    /// With `fixed_gain = Some(K)` the same LMI is posed with `Y = K X`: an analysis
    /// problem in (X, γ) for that K, whose solution is also a feasible point of the
    /// synthesis LMI. With `frame` the variables are X̂, Ŷ of [`Frame`].
    fn new(
        sp: &Plant,
        opts: &HinfOptions,
        eps: f64,
        fixed_gain: Option<MatRef<'_, f64>>,
        frame: Option<&Frame>,
    ) -> Result<Self> {
        let d = sp.dims();
        let c = Coeffs::new(sp, opts.constraints.include_d11, frame);
        let mut prob = LmiProblem::new();
        let xv = prob.symmetric(d.nx);
        let x = xv.expr();
        let (yv, y) = match (fixed_gain, frame) {
            (Some(k), None) => (None, x.left_mul(k)?),
            // Y = K X reads Ŷ Rᵀ = K R X̂ Rᵀ, so Ŷ = (K R) X̂.
            (Some(k), Some(f)) => (None, x.left_mul((k * &f.r).as_ref())?),
            (None, _) => {
                let yv = prob.full(d.nu, d.nx);
                (Some(yv), yv.expr())
            }
        };
        let gamma = prob.scalar();

        // A discrete plant here is synthesised natively (docs/method.md §5b): the discrete
        // bounded-real matrix, whose two state blocks both carry X, and the disk region.
        let disk = match sp.time() {
            TimeDomain::Discrete { ts } => Some(ts),
            TimeDomain::Continuous => None,
        };
        let psi = match disk {
            Some(_) => psi_discrete_expr(&c, &x, &y, &gamma)?,
            None => psi_expr(&c, &x, &y, &gamma)?,
        };
        let state_blocks = if disk.is_some() { 2 } else { 1 };
        let m = psi.shape().0;
        let with_gamma = opts.settings.margin_scaling == MarginScaling::WithGamma;
        // The plant-coordinate branch is the frame branch with R = I, written out so that
        // the single solve lowers exactly as before (term order moves clarabel's iterates).
        match frame {
            None => {
                // −Ψ − ε(1+γ) I ⪰ 0, or −Ψ − ε I ⪰ 0.
                let mut lhs = psi.scale(-1.0).add(&MatExpr::identity(m, -eps))?;
                if with_gamma {
                    lhs = lhs.sub(&gamma.times_identity(m).scale(eps))?;
                }
                prob.psd("bounded-real lemma", &lhs, 0.0)?;
                prob.psd("X >= x_min I", &x, opts.constraints.x_min_eig)?;
                if let Some(hi) = opts.constraints.x_max_eig {
                    prob.nsd("X <= x_max I", &x.add(&MatExpr::identity(d.nx, -hi))?, 0.0)?;
                }
                match (opts.constraints.decay_rate, disk) {
                    (Some(alpha), None) => {
                        let he = x.left_mul(sp.a())?.add(&y.left_mul(sp.b())?)?.he()?;
                        let decay = he.add(&x.scale(2.0 * alpha))?;
                        prob.nsd("decay region", &decay, eps)?;
                    }
                    (Some(alpha), Some(ts)) => {
                        let region = disk_expr(&c, &x, &y, disk_radius(alpha, ts))?;
                        prob.nsd("decay region (disk)", &region, eps)?;
                    }
                    (None, _) => {}
                }
            }
            Some(f) => {
                // The congruence of each constraint (see `Frame`).
                let sx = state_blocks * d.nx;
                let w = Mat::from_fn(m, m, |i, j| match (i < sx, j < sx) {
                    (true, true) if i / d.nx == j / d.nx => f.metric[(i % d.nx, j % d.nx)],
                    _ if i == j && i >= sx => 1.0,
                    _ => 0.0,
                });
                let mut lhs = psi
                    .scale(-1.0)
                    .add(&MatExpr::constant((&w * -eps).as_ref()))?;
                if with_gamma {
                    lhs = lhs.sub(&gamma.times(w.as_ref()).scale(eps))?;
                }
                prob.psd("bounded-real lemma", &lhs, 0.0)?;
                let x_lo = MatExpr::constant((&f.metric * -opts.constraints.x_min_eig).as_ref());
                prob.psd("X >= x_min I", &x.add(&x_lo)?, 0.0)?;
                if let Some(hi) = opts.constraints.x_max_eig {
                    let x_hi = MatExpr::constant((&f.metric * -hi).as_ref());
                    prob.nsd("X <= x_max I", &x.add(&x_hi)?, 0.0)?;
                }
                // The step: X ⪯ τ X₀. Unbounded, the solver runs on toward X, Y → ∞
                // until its point is below the rounding floor of any check.
                prob.nsd(
                    "X <= step X0",
                    &x.add(&MatExpr::identity(d.nx, -RECENTRE_STEP))?,
                    0.0,
                )?;
                match (opts.constraints.decay_rate, disk) {
                    (Some(alpha), None) => {
                        let he = x
                            .left_mul(c.a.as_ref())?
                            .add(&y.left_mul(c.b.as_ref())?)?
                            .he()?;
                        let margin = MatExpr::constant((&f.metric * eps).as_ref());
                        let decay = he.add(&x.scale(2.0 * alpha))?.add(&margin)?;
                        prob.nsd("decay region", &decay, 0.0)?;
                    }
                    (Some(alpha), Some(ts)) => {
                        let n2 = 2 * d.nx;
                        let mm = Mat::from_fn(n2, n2, |i, j| {
                            if i / d.nx == j / d.nx {
                                eps * f.metric[(i % d.nx, j % d.nx)]
                            } else {
                                0.0
                            }
                        });
                        let region = disk_expr(&c, &x, &y, disk_radius(alpha, ts))?
                            .add(&MatExpr::constant(mm.as_ref()))?;
                        prob.nsd("decay region (disk)", &region, 0.0)?;
                    }
                    (None, _) => {}
                }
            }
        }
        if let Some(k) = opts.constraints.gain_max {
            // [X Yᵀ; Y μ² I] ⪰ 0; its congruence by diag(R⁻ᵀ, I) is [X̂ Ŷᵀ; Ŷ μ² I].
            let mu2 = MatExpr::identity(d.nu, k * k * opts.constraints.x_min_eig);
            let block = MatExpr::sym_block(&[vec![Some(&x)], vec![Some(&y), Some(&mu2)]])?;
            prob.psd("gain bound", &block, 0.0)?;
        }
        if let Some(g) = opts.constraints.gamma_min {
            prob.scalar_ge(&gamma.expr(), g)?;
        }
        if let Some(g) = opts.constraints.gamma_max {
            prob.scalar_le(&gamma.expr(), g)?;
        }
        prob.minimize(&gamma.expr())?;
        Ok(Self {
            problem: prob,
            x: xv,
            y: yv,
            gamma,
        })
    }
}

/// How far above the solver's γ the certified level may lie before a re-solve.
const REFINE_TOL: f64 = 5e-7;

fn finish(plant: &Plant, mut design: StateFeedbackDesign) -> Result<Synthesis> {
    // A point that holds only slightly above the solver's γ is reported at the level it
    // proves: (X, Y, γ_c) satisfies the LMI, as the Cholesky re-check showed.
    if let Some(gc) = check_certificate(&design)?.gamma_certified {
        if gc > design.gamma * (1.0 + REFINE_TOL) {
            design.gamma = gc;
        }
    }
    if let TimeDomain::Discrete { ts } = plant.time() {
        let k_d = if design.is_native_discrete() {
            design.k.clone()
        } else {
            s2c_lti::discrete_gain(design.k.as_ref(), plant.b(), plant.a())?
        };
        design.discrete = Some(DiscreteGain { ts, k_d });
    }
    Ok(Synthesis::Design(design))
}

/// `K = Y X⁻¹`, through the Cholesky factor of X (X ≻ 0 by construction).
///
/// Errors: X not square, Y without X's column count, or X not positive definite.
pub fn gain_from(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Result<Mat<f64>> {
    if x.nrows() != x.ncols() {
        return Err(LmiError::Shape {
            operation: "gain_from: X must be square",
            left: (x.nrows(), x.ncols()),
            right: (x.nrows(), x.nrows()),
        });
    }
    if y.ncols() != x.nrows() {
        return Err(LmiError::Shape {
            operation: "gain_from: Y must have X's column count",
            left: (y.nrows(), y.ncols()),
            right: (y.nrows(), x.nrows()),
        });
    }
    let llt = x.llt(Side::Lower).map_err(|_| LmiError::InvalidOption {
        option: "X",
        reason: "the solver's X is not positive definite; K = Y X⁻¹ is undefined".into(),
    })?;
    // X Kᵀ = Yᵀ.
    let kt = llt.solve(y.transpose());
    Ok(kt.transpose().to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The LMI posed in another frame is the same LMI: on REA2 (a tight reference
    /// problem) with α, the optimum in the coordinates of an ill-conditioned X₀ (a full
    /// Cholesky factor; the step bound X ⪯ 10 X₀ is inactive) equals the plain optimum, and
    /// so does the polish with K fixed, to 1e-5: the agreement the bundled reference
    /// calls tight (solver tolerances in other scalings; seen 1.6e-6).
    #[test]
    fn a_frame_changes_coordinates_not_the_problem() {
        let plant = s2c_lti::compleib::plant("REA2").unwrap();
        let opts = HinfOptions::from(HinfConstraints {
            decay_rate: Some(0.39),
            ..HinfConstraints::default()
        });
        let solve_eps = |eps: f64, fixed: Option<MatRef<'_, f64>>, frame: Option<&Frame>| {
            let lmi = BrlProblem::new(&plant, &opts, eps, fixed, frame).unwrap();
            let sol = lmi.problem.solve(&opts.settings.solver).unwrap();
            assert_eq!(sol.info.status, crate::SolveStatus::Optimal);
            let x = sol.symmetric(lmi.x).unwrap();
            let y = lmi
                .y
                .map_or_else(|| Mat::zeros(0, 4), |v| sol.full(v).unwrap());
            (sol.scalar(lmi.gamma).unwrap(), x, y)
        };
        let solve = |fixed, frame| solve_eps(1e-7, fixed, frame);
        let (g_plain, x_star, y_star) = solve(None, None);
        // X₀ = 3 X* + 1e6 v vᵀ: X* ⪯ 10 X₀ still, and cond(X₀) ≈ 1e6, so a margin or an
        // x_min bound transformed with the wrong matrix (ε I for ε M, or X₀⁻¹ for M)
        // would move γ by far more than the tolerance.
        let v = [0.5, 0.5, -0.5, 0.5];
        let x0 = Mat::from_fn(4, 4, |i, j| 3.0 * x_star[(i, j)] + 1e6 * v[i] * v[j]);
        let frame = Frame::at(x0.as_ref()).unwrap();
        // The frame's factor is full, so every coefficient block is transformed.
        assert!(frame.r[(3, 0)].abs() > 1e-6);
        let (g_frame, x_hat, y_hat) = solve(None, Some(&frame));
        assert!(
            ((g_frame - g_plain) / g_plain).abs() < 1e-5,
            "{g_frame} vs {g_plain}"
        );
        // The point, back in plant coordinates, passes the independent check there, at a
        // level within the same 1e-5 (the solver's residual, relative to the frame's
        // data, grows by up to cond(X₀) on the way back: seen γ_c = γ (1 + 2.6e-6)).
        let (x, y) = frame.to_plant_coordinates(&x_hat, &y_hat);
        let k = gain_from(x.as_ref(), y.as_ref()).unwrap();
        let design = StateFeedbackDesign {
            k: k.clone(),
            gamma: g_frame,
            gamma_solver: g_frame,
            x,
            y,
            decay_rate: opts.constraints.decay_rate,
            gain_max: None,
            include_d11: true,
            synthesis_plant: plant.clone(),
            discrete: None,
            solve: SolveInfo {
                status: crate::SolveStatus::Optimal,
                iterations: 0,
                seconds: 0.0,
            },
            strict_margin_used: 1e-7,
            refinements: 0,
            recentrings: 0,
            method: SynthesisMethod::Lmi,
            method_note: None,
        };
        let cert = check_certificate(&design).unwrap();
        assert!(cert.lmi_checks_passed, "{:?}", cert.reason);
        let gc = cert.gamma_certified.unwrap();
        assert!(
            gc <= g_frame * (1.0 + 1e-5),
            "γ_c = {gc}, γ = {g_frame}: {cert:?}"
        );

        // The analysis LMI of a fixed gain, in both frames.
        let k_star = gain_from(x_star.as_ref(), y_star.as_ref()).unwrap();
        let (p_plain, _, _) = solve(Some(k_star.as_ref()), None);
        let (p_frame, _, _) = solve(Some(k_star.as_ref()), Some(&frame));
        assert!(
            ((p_frame - p_plain) / p_plain).abs() < 1e-5,
            "polish {p_frame} vs {p_plain}"
        );

        // A large margin makes the decay region's ε M matter too (at 1e-7 the region has
        // slack in the direction v): ε I there would read ε X₀ ≈ 1e3 in plant coordinates.
        let (g_plain, _, _) = solve_eps(1e-3, None, None);
        let (g_frame, _, _) = solve_eps(1e-3, None, Some(&frame));
        assert!(
            ((g_frame - g_plain) / g_plain).abs() < 1e-5,
            "ε = 1e-3: {g_frame} vs {g_plain}"
        );
    }

    #[test]
    fn no_frame_at_an_indefinite_point() {
        assert!(Frame::at(faer::mat![[1.0, 0.0], [0.0, -1.0]].as_ref()).is_none());
        assert!(Frame::at(faer::mat![[f64::NAN]].as_ref()).is_none());
    }
}
