//! Continuous ↔ discrete conversion: Tustin (bilinear) and zero-order hold.
//!
//! **Tustin** maps `s = (2/τ)(z − 1)/(z + 1)`, with `τ = T`, or with prewarping at `ω`
//! (rad/s) `τ = 2 tan(ωT/2)/ω`, so that the two responses agree exactly at `s = jω`.
//! d2c is exactly docs/method.md §3: with `M = (I + A_d)⁻¹`,
//!
//! ```text
//! A_c = (2/τ)(A_d − I) M,   B_c = (2/τ) M B_d,   C_c = 2 C_d M,   D_c = D_d − C_d M B_d,
//! ```
//!
//! and c2d is its exact inverse, with `N = (I − (τ/2) A_c)⁻¹`,
//!
//! ```text
//! A_d = N (I + (τ/2) A_c),  B_d = τ N B_c,  C_d = C_c N,  D_d = D_c + (τ/2) C_c N B_c,
//! ```
//!
//! which is also `scipy.signal.cont2discrete(method='bilinear')` (its `gbt` with α = ½).
//! Both give `G_c(s) = G_d((1 + sτ/2)/(1 − sτ/2))`. (Since `I + A_d = 2N`, substituting
//! one map into the other returns the original matrices.)
//!
//! A Tustin map inverts `I + A_d` (d2c) or `I − (τ/2) A_c` (c2d). When the 1-norm
//! reciprocal condition number `1/(‖X‖₁ ‖X⁻¹‖₁)` of that matrix is below
//! [`TUSTIN_MIN_RCOND`] the conversion fails with [`LtiError::SingularTustin`], naming the
//! eigenvalue nearest −1 (d2c) or `2/τ` (c2d). No fallback is taken.
//!
//! **Zero-order hold**:
//!
//! ```text
//! c2d:  exp([[A, B], [0, 0]] T) = [[A_d, B_d], [0, I]],            C_d = C, D_d = D;
//! d2c:  log([[A_d, B_d], [0, I]]) / T = [[A_c, B_c], [0, 0]],       C_c = C, D_c = D,
//! ```
//!
//! with the principal real logarithm of [`crate::logm()`]. It exists only when `A_d` has no
//! eigenvalue on the closed negative real axis ([`LtiError::NoRealLogarithm`]) and
//! recovers a continuous `A` only when every eigenvalue satisfies `|Im λ| T < π`
//! (docs/method.md §8).
//!
//! **Plants** convert all channels together: the input matrix `[B1 B]`, the output matrix
//! `[C1; C]` and `[[D11, D12], [D21, D22]]` go through the map as one system and are split
//! again.
//!
//! **Discrete gain** (docs/method.md §3): a gain `K_c` designed on the Tustin image carries to
//! the discrete plant as `K_d = ½ (I − ½ K_c B_d)⁻¹ K_c (I + A_d)`, which makes
//! `A_d + B_d K_d` the Tustin image of `A_c + B_c K_c` for the split above
//! (`B_c = (2/τ) M B_d`); `τ` cancels, so prewarping does not change it.
//!
//! ```
//! use faer::mat;
//! use s2c_lti::{c2d, d2c, Method, StateSpace, TimeDomain};
//! let sys = StateSpace::new(
//!     mat![[-1.0, 2.0], [0.0, -3.0]], mat![[0.0], [1.0]], mat![[1.0, 0.0]], mat![[0.5]],
//!     TimeDomain::Continuous,
//! ).unwrap();
//! for method in [Method::TUSTIN, Method::Zoh] {
//!     let sd = c2d(&sys, method, 0.1).unwrap();
//!     let back = d2c(&sd, method).unwrap();
//!     assert!((back.a()[(0, 1)] - 2.0).abs() < 1e-12);
//! }
//! ```
//!
//! # References
//! - docs/method.md §3 (Tustin d2c and the discrete gain) and §8 (ZOH round trip) of this
//!   project.
//! - SciPy, `scipy.signal.cont2discrete` (methods `bilinear`/`gbt` and `zoh`).
//! - G. F. Franklin, J. D. Powell and M. Workman, *Digital Control of Dynamic Systems*,
//!   3rd ed., 1998, §6.3 (prewarping), §4.3 (zero-order hold).
//! - N. J. Higham, *Functions of Matrices*, SIAM, 2008; A. H. Al-Mohy and N. J. Higham,
//!   SIAM J. Sci. Comput. 34(4), 2012 (matrix logarithm).

use faer::{Mat, MatRef};

use crate::error::{LtiError, Result};
use crate::expm::expm;
use crate::linalg::{block, block2, hcat, inverse_rcond, vcat};
use crate::logm::{check_no_negative_real_eigenvalue, logm_named, nearest_eigenvalue};
use crate::model::{
    check_finite, check_sample_time, check_shape, Plant, PlantMatrices, StateSpace, TimeDomain,
};

/// Smallest 1-norm reciprocal condition number of `I + A_d` (d2c) or `I − (τ/2) A_c`
/// (c2d) that a Tustin conversion accepts. Below it the converted matrices would carry
/// relative errors of order `ε / rcond ≳ 1e-4`, so the map is refused. The discrete gain
/// uses the same bound for `I − ½ K_c B_d`.
pub const TUSTIN_MIN_RCOND: f64 = 1e-12;

/// A discretisation method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Tustin (bilinear) map, optionally prewarped at `prewarp` rad/s
    /// (`0 < prewarp < π/T`), where `T` is replaced by `2 tan(ωT/2)/ω`.
    Tustin {
        /// Prewarp frequency in rad/s, `None` for the plain map.
        prewarp: Option<f64>,
    },
    /// Zero-order hold on the inputs.
    Zoh,
}

impl Method {
    /// Tustin without prewarping.
    pub const TUSTIN: Method = Method::Tustin { prewarp: None };
}

/// The bilinear map's time constant `τ`: `T`, or `2 tan(ωT/2)/ω` when prewarped.
fn tustin_tau(ts: f64, prewarp: Option<f64>) -> Result<f64> {
    match prewarp {
        None => Ok(ts),
        Some(w) => {
            let half = 0.5 * w * ts;
            if !(w.is_finite() && w > 0.0 && half < std::f64::consts::FRAC_PI_2) {
                return Err(LtiError::InvalidPrewarp { omega: w, ts });
            }
            Ok(2.0 * half.tan() / w)
        }
    }
}

/// Raw matrices of one system (unchecked, used internally).
struct Abcd {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
}

fn tustin_c2d(s: &Abcd, tau: f64) -> Result<Abcd> {
    let n = s.a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let ima = &eye - (0.5 * tau) * &s.a;
    let (nn, rcond) = inverse_rcond(ima.as_ref(), "I - (T/2) A")?;
    if rcond.is_nan() || rcond < TUSTIN_MIN_RCOND {
        let pole = 2.0 / tau;
        return Err(LtiError::SingularTustin {
            eigenvalue: nearest_eigenvalue(s.a.as_ref(), pole),
            pole,
            rcond,
        });
    }
    let a = &nn * (&eye + (0.5 * tau) * &s.a);
    let nb = &nn * &s.b;
    let b = tau * &nb;
    let c = &s.c * &nn;
    let d = &s.d + (0.5 * tau) * (&s.c * &nb);
    Ok(Abcd { a, b, c, d })
}

fn tustin_d2c(s: &Abcd, tau: f64) -> Result<Abcd> {
    let n = s.a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let ipa = &eye + &s.a;
    let (m, rcond) = inverse_rcond(ipa.as_ref(), "I + A")?;
    if rcond.is_nan() || rcond < TUSTIN_MIN_RCOND {
        return Err(LtiError::SingularTustin {
            eigenvalue: nearest_eigenvalue(s.a.as_ref(), -1.0),
            pole: -1.0,
            rcond,
        });
    }
    let k = 2.0 / tau;
    let a = k * ((&s.a - &eye) * &m);
    let mb = &m * &s.b;
    let b = k * &mb;
    let cm = &s.c * &m;
    let c = 2.0 * &cm;
    let d = &s.d - &s.c * &mb;
    Ok(Abcd { a, b, c, d })
}

fn zoh_c2d(s: &Abcd, ts: f64) -> Result<Abcd> {
    let (n, m) = (s.a.nrows(), s.b.ncols());
    let aug = block2(
        s.a.as_ref(),
        s.b.as_ref(),
        Mat::zeros(m, n).as_ref(),
        Mat::zeros(m, m).as_ref(),
    );
    let e = expm((ts * &aug).as_ref())?;
    Ok(Abcd {
        a: block(e.as_ref(), 0, 0, n, n),
        b: block(e.as_ref(), 0, n, n, m),
        c: s.c.clone(),
        d: s.d.clone(),
    })
}

fn zoh_d2c(s: &Abcd, ts: f64) -> Result<Abcd> {
    let (n, m) = (s.a.nrows(), s.b.ncols());
    // Name the discrete A in the error rather than the augmented matrix (whose extra
    // eigenvalues are all 1).
    check_no_negative_real_eigenvalue(s.a.as_ref(), "A")?;
    let aug = block2(
        s.a.as_ref(),
        s.b.as_ref(),
        Mat::zeros(m, n).as_ref(),
        Mat::<f64>::identity(m, m).as_ref(),
    );
    let l = logm_named(aug.as_ref(), "A")?;
    let inv_t = 1.0 / ts;
    Ok(Abcd {
        a: inv_t * block(l.as_ref(), 0, 0, n, n),
        b: inv_t * block(l.as_ref(), 0, n, n, m),
        c: s.c.clone(),
        d: s.d.clone(),
    })
}

fn convert_c2d(s: &Abcd, method: Method, ts: f64) -> Result<Abcd> {
    check_sample_time(ts)?;
    match method {
        Method::Tustin { prewarp } => tustin_c2d(s, tustin_tau(ts, prewarp)?),
        Method::Zoh => zoh_c2d(s, ts),
    }
}

fn convert_d2c(s: &Abcd, method: Method, ts: f64) -> Result<Abcd> {
    match method {
        Method::Tustin { prewarp } => tustin_d2c(s, tustin_tau(ts, prewarp)?),
        Method::Zoh => zoh_d2c(s, ts),
    }
}

fn finite_or_overflow(s: Abcd, operation: &'static str) -> Result<Abcd> {
    let ok = [&s.a, &s.b, &s.c, &s.d]
        .iter()
        .all(|m| crate::linalg::all_finite(m.as_ref()));
    if ok {
        Ok(s)
    } else {
        Err(LtiError::Overflow { operation })
    }
}

fn require_continuous(time: TimeDomain, operation: &'static str) -> Result<()> {
    match time {
        TimeDomain::Continuous => Ok(()),
        TimeDomain::Discrete { .. } => Err(LtiError::WrongTimeDomain {
            operation,
            expected: "continuous",
            actual: "discrete",
        }),
    }
}

fn require_discrete(time: TimeDomain, operation: &'static str) -> Result<f64> {
    match time {
        TimeDomain::Discrete { ts } => Ok(ts),
        TimeDomain::Continuous => Err(LtiError::WrongTimeDomain {
            operation,
            expected: "discrete",
            actual: "continuous",
        }),
    }
}

/// Continuous → discrete with sample time `ts` (see the module docs for the formulas).
///
/// Errors: `sys` not continuous ([`LtiError::WrongTimeDomain`]), an invalid `ts` or
/// prewarp, a singular Tustin map ([`LtiError::SingularTustin`]), or overflow.
pub fn c2d(sys: &StateSpace, method: Method, ts: f64) -> Result<StateSpace> {
    require_continuous(sys.time(), "c2d")?;
    let s = abcd(sys);
    let r = finite_or_overflow(convert_c2d(&s, method, ts)?, "c2d")?;
    StateSpace::new(r.a, r.b, r.c, r.d, TimeDomain::discrete(ts)?)
}

/// Discrete → continuous, using the model's own sample time (see the module docs).
///
/// Errors: `sys` not discrete, a singular Tustin map ([`LtiError::SingularTustin`]), no
/// real logarithm ([`LtiError::NoRealLogarithm`]), a failed square-root iteration
/// ([`LtiError::NoConvergence`]), an invalid prewarp, or overflow.
pub fn d2c(sys: &StateSpace, method: Method) -> Result<StateSpace> {
    let ts = require_discrete(sys.time(), "d2c")?;
    let s = abcd(sys);
    let r = finite_or_overflow(convert_d2c(&s, method, ts)?, "d2c")?;
    StateSpace::new(r.a, r.b, r.c, r.d, TimeDomain::Continuous)
}

fn abcd(sys: &StateSpace) -> Abcd {
    Abcd {
        a: sys.a().to_owned(),
        b: sys.b().to_owned(),
        c: sys.c().to_owned(),
        d: sys.d().to_owned(),
    }
}

impl StateSpace {
    /// [`c2d`] as a method.
    pub fn c2d(&self, method: Method, ts: f64) -> Result<StateSpace> {
        c2d(self, method, ts)
    }
    /// [`d2c`] as a method.
    pub fn d2c(&self, method: Method) -> Result<StateSpace> {
        d2c(self, method)
    }
}

impl Plant {
    fn stacked(&self) -> Abcd {
        Abcd {
            a: self.a().to_owned(),
            b: hcat(self.b1(), self.b()),
            c: vcat(self.c1(), self.c()),
            d: block2(self.d11(), self.d12(), self.d21(), self.d22()),
        }
    }

    fn unstacked(&self, s: Abcd, time: TimeDomain) -> Result<Plant> {
        let dm = self.dims();
        let (nx, nw, nu, nz, ny) = (dm.nx, dm.nw, dm.nu, dm.nz, dm.ny);
        let m = PlantMatrices {
            a: s.a,
            b1: block(s.b.as_ref(), 0, 0, nx, nw),
            b: block(s.b.as_ref(), 0, nw, nx, nu),
            c1: block(s.c.as_ref(), 0, 0, nz, nx),
            c: block(s.c.as_ref(), nz, 0, ny, nx),
            d11: block(s.d.as_ref(), 0, 0, nz, nw),
            d12: block(s.d.as_ref(), 0, nw, nz, nu),
            d21: block(s.d.as_ref(), nz, 0, ny, nw),
            d22: block(s.d.as_ref(), nz, nw, ny, nu),
        };
        Ok(Plant::new(self.name(), m, time)?
            .with_source(self.source().map(str::to_string))
            .with_description(self.description().map(str::to_string)))
    }

    /// Continuous → discrete with sample time `ts`, all channels together (see the module
    /// docs). Name, source and description are kept.
    pub fn c2d(&self, method: Method, ts: f64) -> Result<Plant> {
        require_continuous(self.time(), "c2d")?;
        let r = finite_or_overflow(convert_c2d(&self.stacked(), method, ts)?, "c2d")?;
        self.unstacked(r, TimeDomain::discrete(ts)?)
    }

    /// Discrete → continuous with the plant's own sample time, all channels together.
    pub fn d2c(&self, method: Method) -> Result<Plant> {
        let ts = require_discrete(self.time(), "d2c")?;
        let r = finite_or_overflow(convert_d2c(&self.stacked(), method, ts)?, "d2c")?;
        self.unstacked(r, TimeDomain::Continuous)
    }

    /// [`discrete_gain`] with this (discrete) plant's control input `B` and `A`.
    pub fn discrete_gain(&self, k_c: MatRef<'_, f64>) -> Result<Mat<f64>> {
        require_discrete(self.time(), "discrete_gain")?;
        discrete_gain(k_c, self.b(), self.a())
    }
}

/// The discrete static gain of docs/method.md §3,
/// `K_d = ½ (I − ½ K_c B_d)⁻¹ K_c (I + A_d)`.
///
/// `k_c` (`nu × nx`) is a gain designed on the Tustin image made by [`d2c`] (or
/// [`Plant::d2c`]) with [`Method::Tustin`]; `b_d` (`nx × nu`) is the control input matrix
/// `B` of the discrete plant (not `[B1 B]`), and `a_d` (`nx × nx`) its state matrix. Then
/// `A_d + B_d K_d` equals the Tustin image of `A_c + B_c K_c`, for any prewarp.
///
/// Errors: shape mismatch or non-finite entries ([`LtiError::Dimension`],
/// [`LtiError::NonFinite`]) and [`LtiError::Singular`] when `I − ½ K_c B_d` is singular
/// (1-norm rcond below [`TUSTIN_MIN_RCOND`]); that happens exactly when the continuous
/// closed loop has an eigenvalue at `2/τ`.
pub fn discrete_gain(
    k_c: MatRef<'_, f64>,
    b_d: MatRef<'_, f64>,
    a_d: MatRef<'_, f64>,
) -> Result<Mat<f64>> {
    let nx = a_d.nrows();
    let nu = b_d.ncols();
    check_shape("A_d", a_d, nx, nx)?;
    check_shape("B_d", b_d, nx, nu)?;
    check_shape("K_c", k_c, nu, nx)?;
    check_finite("A_d", a_d)?;
    check_finite("B_d", b_d)?;
    check_finite("K_c", k_c)?;
    let s = Mat::<f64>::identity(nu, nu) - 0.5 * (k_c * b_d);
    let (sinv, rcond) = inverse_rcond(s.as_ref(), "I - K_c B_d / 2")?;
    if rcond.is_nan() || rcond < TUSTIN_MIN_RCOND {
        return Err(LtiError::Singular {
            matrix: "I - K_c B_d / 2",
            rcond,
        });
    }
    let ipa = Mat::<f64>::identity(nx, nx) + a_d;
    Ok(0.5 * (&sinv * (k_c * &ipa)))
}
