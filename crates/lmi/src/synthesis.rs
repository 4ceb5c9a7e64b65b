//! H∞ state-feedback synthesis by the bounded-real lemma (the Solv role, method.md §2).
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
//! A discrete plant is synthesised on its exact Tustin image (method.md §3); the design
//! then also carries the discrete gain `K_d = ½ (I − ½ K B_d)⁻¹ K (I + A_d)`, which places
//! the discrete poles at the Tustin images of the continuous ones. Its γ bounds the image
//! only, which [`crate::certificate`] reports.
//!
//! # References
//! - P. Gahinet and P. Apkarian, *A linear matrix inequality approach to H∞ control*,
//!   Int. J. Robust Nonlinear Control 4(4), 1994.
//! - S. Boyd et al., *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994,
//!   §7.5 (state-feedback bounded-real lemma) and §5.1 (decay rate).
//! - method.md §2–§3 of this project.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};
use s2c_lti::{Plant, TimeDomain};

use crate::error::{LmiError, Result};
use crate::expr::MatExpr;
use crate::problem::{LmiProblem, SolveInfo, SolverSettings};

/// The settling-time rule of the paper: α = 3.9 / T_s (2 % settling of e^{−αt}).
pub const SETTLING_TIME_FACTOR: f64 = 3.9;

/// Options of [`hinf_state_feedback`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HinfOptions {
    /// Decay rate α of the LMI region (`None`: no decay constraint).
    pub decay_rate: Option<f64>,
    /// Lower bound on γ (the gamma floor).
    pub gamma_min: Option<f64>,
    /// Upper bound on γ (the requirement).
    pub gamma_max: Option<f64>,
    /// `X ⪰ x_min_eig · I` (the paper's 0.1).
    pub x_min_eig: f64,
    /// Strict-inequality margin ε (method.md §2).
    pub strict_margin: f64,
    /// Include D11 in Ψ. `false` is the paper's Ψ; its result is only certified when the
    /// check with the true D11 passes.
    pub include_d11: bool,
    /// Conic solver settings.
    pub solver: SolverSettings,
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            decay_rate: None,
            gamma_min: None,
            gamma_max: None,
            x_min_eig: 0.1,
            strict_margin: 1e-7,
            include_d11: true,
            solver: SolverSettings::default(),
        }
    }
}

impl HinfOptions {
    /// Default options with the decay rate of a settling-time target, α = 3.9 / T_s.
    ///
    /// ```
    /// let o = s2c_lmi::HinfOptions::from_settling_time(10.0).unwrap();
    /// assert!((o.decay_rate.unwrap() - 0.39).abs() < 1e-15);
    /// assert!(s2c_lmi::HinfOptions::from_settling_time(-1.0).is_err());
    /// ```
    pub fn from_settling_time(ts: f64) -> Result<Self> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(LmiError::InvalidOption {
                option: "settling_time",
                reason: format!("must be positive and finite, got {ts}"),
            });
        }
        Ok(Self {
            decay_rate: Some(SETTLING_TIME_FACTOR / ts),
            ..Self::default()
        })
    }

    /// Checks every option, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        let bad = |option: &'static str, reason: String| Err(LmiError::InvalidOption { option, reason });
        if let Some(a) = self.decay_rate {
            if !(a.is_finite() && a >= 0.0) {
                return bad("decay_rate", format!("must be non-negative and finite, got {a}"));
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
        if !(self.x_min_eig.is_finite() && self.x_min_eig > 0.0) {
            return bad(
                "x_min_eig",
                format!("must be positive and finite, got {}", self.x_min_eig),
            );
        }
        if !(self.strict_margin.is_finite() && self.strict_margin >= 0.0) {
            return bad(
                "strict_margin",
                format!("must be non-negative and finite, got {}", self.strict_margin),
            );
        }
        Ok(())
    }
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
    /// The gain `K = Y X⁻¹` (for a discrete plant: the gain of its continuous image).
    pub k: Mat<f64>,
    /// γ as the solver returned it (not yet checked; see [`crate::certificate`]).
    pub gamma: f64,
    /// The Lyapunov matrix X.
    pub x: Mat<f64>,
    /// Y = K X.
    pub y: Mat<f64>,
    /// The decay rate α imposed (if any).
    pub decay_rate: Option<f64>,
    /// Whether Ψ included D11.
    pub include_d11: bool,
    /// The continuous plant the LMI was solved on: the plant itself, or the Tustin image
    /// of a discrete plant.
    pub synthesis_plant: Plant,
    /// For a discrete plant: the discrete gain.
    pub discrete: Option<DiscreteGain>,
    /// Solver statistics.
    pub solve: SolveInfo,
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

/// The continuous plant on which a plant is synthesised: itself, or the exact Tustin
/// image of a discrete plant (method.md §3).
pub fn synthesis_plant(plant: &Plant) -> Result<Plant> {
    match plant.time() {
        TimeDomain::Continuous => Ok(plant.clone()),
        TimeDomain::Discrete { .. } => Ok(crate::lti_compat::tustin_image(plant)?),
    }
}

/// `Ψ` of method.md §2 as an affine expression in (X, Y, γ); `d11` may be zero for the
/// paper's variant.
fn psi_expr(
    p: &Plant,
    x: &MatExpr,
    y: &MatExpr,
    gamma: &crate::Scalar,
    d11: MatRef<'_, f64>,
) -> Result<MatExpr> {
    let d = p.dims();
    let ax_by = x.left_mul(p.a())?.add(&y.left_mul(p.b())?)?;
    let he = ax_by.he()?;
    let b1 = MatExpr::constant(p.b1());
    let cz = x.left_mul(p.c1())?.add(&y.left_mul(p.d12())?)?;
    let gw = gamma.times_identity(d.nw).scale(-1.0);
    let gz = gamma.times_identity(d.nz).scale(-1.0);
    let d11 = MatExpr::constant(d11);
    MatExpr::sym_block(&[
        vec![Some(&he)],
        vec![Some(&b1.transpose()), Some(&gw)],
        vec![Some(&cz), Some(&d11), Some(&gz)],
    ])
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
    let sp = synthesis_plant(plant)?;
    let d = sp.dims();
    let mut prob = LmiProblem::new();
    let xv = prob.symmetric(d.nx);
    let yv = prob.full(d.nu, d.nx);
    let gamma = prob.scalar();
    let (x, y) = (xv.expr(), yv.expr());

    let d11 = if opts.include_d11 {
        sp.d11().to_owned()
    } else {
        Mat::zeros(d.nz, d.nw)
    };
    let psi = psi_expr(&sp, &x, &y, &gamma, d11.as_ref())?;
    let m = psi.shape().0;
    // −Ψ − ε(1+γ) I ⪰ 0.
    let eps = opts.strict_margin;
    let lhs = psi
        .scale(-1.0)
        .sub(&gamma.times_identity(m).scale(eps))?
        .add(&MatExpr::identity(m, -eps))?;
    prob.psd("bounded-real lemma", &lhs, 0.0)?;
    prob.psd("X >= x_min I", &x, opts.x_min_eig)?;
    if let Some(alpha) = opts.decay_rate {
        let he = x.left_mul(sp.a())?.add(&y.left_mul(sp.b())?)?.he()?;
        let decay = he.add(&x.scale(2.0 * alpha))?;
        prob.nsd("decay region", &decay, eps)?;
    }
    if let Some(g) = opts.gamma_min {
        prob.scalar_ge(&gamma.expr(), g)?;
    }
    if let Some(g) = opts.gamma_max {
        prob.scalar_le(&gamma.expr(), g)?;
    }
    prob.minimize(&gamma.expr())?;
    let sol = prob.solve(&opts.solver)?;
    if !sol.info.status.has_solution() {
        return Ok(Synthesis::NoDesign(sol.info));
    }
    let xm = sol.symmetric(xv);
    let ym = sol.full(yv);
    let k = gain_from(xm.as_ref(), ym.as_ref())?;
    let discrete = match plant.time() {
        TimeDomain::Continuous => None,
        TimeDomain::Discrete { ts } => Some(DiscreteGain {
            ts,
            k_d: crate::lti_compat::discrete_gain(k.as_ref(), plant.b(), plant.a())?,
        }),
    };
    Ok(Synthesis::Design(StateFeedbackDesign {
        k,
        gamma: sol.scalar(gamma),
        x: xm,
        y: ym,
        decay_rate: opts.decay_rate,
        include_d11: opts.include_d11,
        synthesis_plant: sp,
        discrete,
        solve: sol.info,
    }))
}

/// `K = Y X⁻¹`, through the Cholesky factor of X (X ≻ 0 by construction).
pub fn gain_from(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let llt = x.llt(Side::Lower).map_err(|_| LmiError::InvalidOption {
        option: "X",
        reason: "the solver's X is not positive definite; K = Y X⁻¹ is undefined".into(),
    })?;
    // X Kᵀ = Yᵀ.
    let kt = llt.solve(y.transpose());
    Ok(kt.transpose().to_owned())
}
