//! The H2 norm of a state-space model, from a Lyapunov equation.
//!
//! ```text
//! continuous:  ‖G‖₂² = tr(C P Cᵀ),           A P + P Aᵀ + B Bᵀ = 0   (A Hurwitz, D = 0)
//! discrete:    ‖G‖₂² = tr(C P Cᵀ + D Dᵀ),    A P Aᵀ − P + B Bᵀ = 0   (ρ(A) < 1)
//! ```
//!
//! P is the controllability Gramian, computed by [`crate::lyapunov_continuous`] /
//! [`crate::lyapunov_discrete`]. Conventions (docs/method.md §4): an unstable realisation gives
//! +∞; in continuous time a nonzero D gives +∞ (G(jω) → D ≠ 0 is not square integrable);
//! a model without inputs or outputs gives 0. The trace is clamped at 0 against rounding.
//!
//! # References
//! - K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall 1996,
//!   §4.4 (H2 norm by Gramians).
//! - docs/method.md §4 of this project.

use faer::Mat;
use s2c_lti::{StateSpace, TimeDomain};

use crate::error::Result;
use crate::hinf::eigenvalues;
use crate::lyapunov::{lyapunov_continuous, lyapunov_discrete};

/// The H2 norm of `sys` (see the module documentation for the conventions).
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// // 1/(s + a) has H2 norm 1/√(2a).
/// let sys = StateSpace::new(mat![[-2.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]],
///                           TimeDomain::Continuous).unwrap();
/// assert!((s2c_verify::h2_norm(&sys).unwrap() - 0.5).abs() < 1e-15);
/// ```
pub fn h2_norm(sys: &StateSpace) -> Result<f64> {
    if sys.nu() == 0 || sys.ny() == 0 {
        return Ok(0.0);
    }
    let poles = eigenvalues(sys.a(), "eigenvalues of A")?;
    let bbt = sys.b() * sys.b().transpose();
    let p: Mat<f64> = match sys.time() {
        TimeDomain::Continuous => {
            // A NaN pole counts as unstable, never as stable.
            if poles.iter().any(|p| p.re.is_nan() || p.re >= 0.0) || sys.d().norm_max() != 0.0 {
                return Ok(f64::INFINITY);
            }
            lyapunov_continuous(sys.a(), bbt.as_ref())?
        }
        TimeDomain::Discrete { .. } => {
            if poles.iter().any(|p| p.norm().is_nan() || p.norm() >= 1.0) {
                return Ok(f64::INFINITY);
            }
            lyapunov_discrete(sys.a(), bbt.as_ref())?
        }
    };
    let cpc = sys.c() * &p * sys.c().transpose();
    let mut trace: f64 = (0..sys.ny()).map(|i| cpc[(i, i)]).sum();
    if !sys.time().is_continuous() {
        let d = sys.d();
        trace += d.norm_l2() * d.norm_l2();
    }
    Ok(trace.max(0.0).sqrt())
}
