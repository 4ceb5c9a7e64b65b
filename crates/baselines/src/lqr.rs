//! The LQR–H2 baseline of the experiment (docs/experiment.md, "Methods").
//!
//! For a plant `dx/dt = A x + B1 w + B u, z = C1 x + D11 w + D12 u`, the state feedback
//! `u = K x` with
//!
//! ```text
//! AᵀX + XA − X B Bᵀ X + C1ᵀC1 = 0,    K = −BᵀX        (Q = C1ᵀC1, R = I, no cross term),
//! ```
//!
//! solved by [`crate::care()`]. The weights are exactly docs/experiment.md's: `D12` does not enter
//! (no `S = C1ᵀD12`, no `R = D12ᵀD12`); the reference gains in `brl.json` were computed
//! that way, and the tests match them to 1e-6 relative.
//!
//! **Discrete plants** are designed, as the LMI methods are, on the continuous Tustin
//! image of docs/method.md §3 (`Plant::d2c(Method::TUSTIN)`, its own `C1` in Q); the gain is
//! carried back to the discrete plant as `K_d` by [`s2c_lti::discrete_gain`], so that
//! `A_d + B_d K_d` is the Tustin image of `A_c + B_c K_c`. A plant whose Tustin image does
//! not exist (an eigenvalue at −1, NN8 read as discrete) is an error, never a fallback.
//!
//! ```
//! let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
//! let d = s2c_baselines::lqr_h2(&nn4).unwrap();
//! assert!(d.closed_loop_max_re_eig < 0.0 && d.care.residual < 1e-10);
//! ```
//!
//! # References
//! - B. D. O. Anderson, J. B. Moore, *Optimal Control: Linear Quadratic Methods*,
//!   Prentice Hall, 1990, ch. 2–3.
//! - docs/experiment.md ("Methods") and docs/method.md §3 of this project.

use faer::Mat;
use s2c_lti::{Method, Plant};
use s2c_verify::{hinf_norm, HinfNormOptions};

use crate::care::{care_with, CareOptions, CareSolution};
use crate::error::Result;
use crate::linalg::symmetrise;

/// An LQR–H2 design.
#[derive(Debug, Clone, PartialEq)]
pub struct LqrDesign {
    /// The gain on the design plant (the plant itself, or its Tustin image), `u = K x`.
    pub k: Mat<f64>,
    /// The Riccati solution behind it.
    pub care: CareSolution,
    /// For a discrete plant, the discrete gain `K_d` (docs/method.md §3); `None` otherwise.
    pub discrete_k: Option<Mat<f64>>,
    /// For a discrete plant, the spectral radius `ρ(A_d + B_d K_d)` of the discrete loop.
    pub discrete_spectral_radius: Option<f64>,
    /// The continuous plant the gain was designed on.
    pub design_plant: Plant,
    /// `max Re λ(A + B K)` on the design plant.
    pub closed_loop_max_re_eig: f64,
    /// `‖(A + BK, B1, C1 + D12 K, D11)‖∞` on the design plant (by Tustin invariance also
    /// the norm of the discrete loop with `K_d`).
    pub hinf_tzw: f64,
}

/// The LQR–H2 design of `plant` with default [`CareOptions`] (see the module docs).
pub fn lqr_h2(plant: &Plant) -> Result<LqrDesign> {
    lqr_h2_with(plant, &CareOptions::default())
}

/// [`lqr_h2`] with explicit CARE options.
///
/// Errors: the Tustin map (discrete plants), the CARE (no stabilising solution, residual),
/// the discrete gain, or the H∞ norm computation.
pub fn lqr_h2_with(plant: &Plant, opts: &CareOptions) -> Result<LqrDesign> {
    let design_plant = if plant.time().is_continuous() {
        plant.clone()
    } else {
        plant.d2c(Method::TUSTIN)?
    };
    let c1 = design_plant.c1();
    let q = symmetrise((c1.transpose() * c1).as_ref());
    let nu = design_plant.dims().nu;
    let r = Mat::<f64>::identity(nu, nu);
    let care = care_with(
        design_plant.a(),
        design_plant.b(),
        q.as_ref(),
        r.as_ref(),
        None,
        opts,
    )?;
    let k = care.k.clone();
    let discrete_k = if plant.time().is_continuous() {
        None
    } else {
        Some(plant.discrete_gain(k.as_ref())?)
    };
    let discrete_spectral_radius = match &discrete_k {
        Some(kd) => Some(s2c_lti::spectral_radius(
            (plant.a() + plant.b() * kd).as_ref(),
        )?),
        None => None,
    };
    let cl = design_plant.closed_loop(k.as_ref())?;
    let hinf_tzw = hinf_norm(&cl, &HinfNormOptions::default())?.value;
    Ok(LqrDesign {
        closed_loop_max_re_eig: care.closed_loop_abscissa,
        k,
        care,
        discrete_k,
        discrete_spectral_radius,
        design_plant,
        hinf_tzw,
    })
}
