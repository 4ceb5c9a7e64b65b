//! State-space models and generalised plants.
//!
//! A [`StateSpace`] model is
//!
//! ```text
//! continuous:  dx/dt = A x + B u,      y = C x + D u
//! discrete:    x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]   (sample time T)
//! ```
//!
//! and a [`Plant`] is the generalised plant of COMPleib (docs/method.md §1):
//!
//! ```text
//! dx/dt = A x + B1 w + B u
//!     z = C1 x + D11 w + D12 u
//!     y = C  x + D21 w + D22 u
//! ```
//!
//! Both are built by checked constructors that reject wrong shapes, NaN/Inf entries, an
//! empty A and invalid sample times, naming the offending matrix.
//!
//! # References
//! - F. Leibfritz, *COMPleib: COnstrained Matrix-optimization Problem library*, Universität
//!   Trier, 2004.
//! - ControlSystems.jl, `state_space_validation` (the checks mirrored here).

use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

use crate::error::{LtiError, Result};

/// The time domain of a model.
///
/// Serialises as `"continuous"` or `{"discrete": {"ts": T}}`; reading checks the sample
/// time as [`TimeDomain::discrete`] does, so JSON with `ts` ≤ 0, `"inf"` or `"nan"` is an
/// error, never an invalid value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", try_from = "RawTimeDomain")]
pub enum TimeDomain {
    /// Continuous time, `dx/dt = A x + ...`.
    Continuous,
    /// Discrete time with sample time `ts` seconds, `x[k+1] = A x[k] + ...`.
    Discrete {
        /// Sample time in seconds (positive, finite).
        #[serde(with = "s2c_json::float")]
        ts: f64,
    },
}

/// The serde shape of [`TimeDomain`] before the sample time is checked.
#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum RawTimeDomain {
    Continuous,
    Discrete {
        #[serde(with = "s2c_json::float")]
        ts: f64,
    },
}

impl TryFrom<RawTimeDomain> for TimeDomain {
    type Error = LtiError;
    fn try_from(raw: RawTimeDomain) -> Result<Self> {
        match raw {
            RawTimeDomain::Continuous => Ok(TimeDomain::Continuous),
            RawTimeDomain::Discrete { ts } => TimeDomain::discrete(ts),
        }
    }
}

impl TimeDomain {
    /// A discrete time domain with a validated sample time.
    ///
    /// ```
    /// use s2c_lti::TimeDomain;
    /// assert!(TimeDomain::discrete(0.1).is_ok());
    /// assert!(TimeDomain::discrete(0.0).is_err());
    /// ```
    pub fn discrete(ts: f64) -> Result<Self> {
        check_sample_time(ts)?;
        Ok(TimeDomain::Discrete { ts })
    }

    /// `true` for continuous time.
    pub fn is_continuous(&self) -> bool {
        matches!(self, TimeDomain::Continuous)
    }

    /// The sample time, `None` in continuous time.
    pub fn sample_time(&self) -> Option<f64> {
        match self {
            TimeDomain::Continuous => None,
            TimeDomain::Discrete { ts } => Some(*ts),
        }
    }

    /// `"continuous"` or `"discrete"`, as in the JSON schema.
    pub fn label(&self) -> &'static str {
        match self {
            TimeDomain::Continuous => "continuous",
            TimeDomain::Discrete { .. } => "discrete",
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        match self {
            TimeDomain::Continuous => Ok(()),
            TimeDomain::Discrete { ts } => check_sample_time(*ts),
        }
    }
}

pub(crate) fn check_sample_time(ts: f64) -> Result<()> {
    if ts.is_finite() && ts > 0.0 {
        Ok(())
    } else {
        Err(LtiError::InvalidSampleTime { ts })
    }
}

/// Checks that `m` is `rows × cols`.
pub(crate) fn check_shape(
    matrix: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<()> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(LtiError::Dimension {
            matrix,
            expected: (rows, cols),
            actual: (m.nrows(), m.ncols()),
        })
    }
}

/// Checks that every entry of `m` is finite, reporting the first one that is not
/// (row-major order, as a user reads a file).
pub(crate) fn check_finite(matrix: &'static str, m: MatRef<'_, f64>) -> Result<()> {
    for row in 0..m.nrows() {
        for col in 0..m.ncols() {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(LtiError::NonFinite {
                    matrix,
                    row,
                    col,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn check_state_matrix(a: MatRef<'_, f64>) -> Result<usize> {
    if a.nrows() == 0 && a.ncols() == 0 {
        return Err(LtiError::EmptyState);
    }
    check_shape("A", a, a.nrows(), a.nrows())?;
    check_finite("A", a)?;
    Ok(a.nrows())
}

/// A state-space model `(A, B, C, D)` in a given time domain.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// let sys = StateSpace::new(
///     mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]], TimeDomain::Continuous,
/// ).unwrap();
/// assert_eq!((sys.nx(), sys.nu(), sys.ny()), (1, 1, 1));
/// // B with the wrong number of rows is refused, naming B.
/// let err = StateSpace::new(
///     mat![[-1.0]], mat![[1.0], [2.0]], mat![[1.0]], mat![[0.0]], TimeDomain::Continuous,
/// ).unwrap_err();
/// assert!(err.to_string().contains("matrix B"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
    time: TimeDomain,
}

impl StateSpace {
    /// Builds a model, checking shapes (A square and non-empty, B `nx × nu`, C `ny × nx`,
    /// D `ny × nu`), finiteness of every entry and the sample time.
    pub fn new(
        a: Mat<f64>,
        b: Mat<f64>,
        c: Mat<f64>,
        d: Mat<f64>,
        time: TimeDomain,
    ) -> Result<Self> {
        let nx = check_state_matrix(a.as_ref())?;
        let nu = b.ncols();
        let ny = c.nrows();
        check_shape("B", b.as_ref(), nx, nu)?;
        check_shape("C", c.as_ref(), ny, nx)?;
        check_shape("D", d.as_ref(), ny, nu)?;
        check_finite("B", b.as_ref())?;
        check_finite("C", c.as_ref())?;
        check_finite("D", d.as_ref())?;
        time.validate()?;
        Ok(Self { a, b, c, d, time })
    }

    /// State matrix A.
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// Input matrix B.
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// Output matrix C.
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// Feedthrough matrix D.
    pub fn d(&self) -> MatRef<'_, f64> {
        self.d.as_ref()
    }
    /// Time domain.
    pub fn time(&self) -> TimeDomain {
        self.time
    }
    /// Number of states.
    pub fn nx(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs.
    pub fn nu(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs.
    pub fn ny(&self) -> usize {
        self.c.nrows()
    }
    /// The matrices `(A, B, C, D)` and the time domain, by value.
    pub fn into_parts(self) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>, TimeDomain) {
        (self.a, self.b, self.c, self.d, self.time)
    }
}

/// Dimensions of a generalised plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantDims {
    /// States.
    pub nx: usize,
    /// Disturbance inputs w.
    pub nw: usize,
    /// Control inputs u.
    pub nu: usize,
    /// Performance outputs z.
    pub nz: usize,
    /// Measured outputs y.
    pub ny: usize,
}

/// The nine matrices of a generalised plant, by value, before validation.
///
/// Used to build a [`Plant`] with [`Plant::new`]; every field must have the shape that
/// [`PlantDims`] derived from A, B1, B, C1 and C implies.
#[derive(Debug, Clone)]
pub struct PlantMatrices {
    /// State matrix, `nx × nx`.
    pub a: Mat<f64>,
    /// Disturbance input matrix, `nx × nw` (the paper's E).
    pub b1: Mat<f64>,
    /// Control input matrix, `nx × nu`.
    pub b: Mat<f64>,
    /// Performance output matrix, `nz × nx` (the paper's Cz).
    pub c1: Mat<f64>,
    /// Measured output matrix, `ny × nx`.
    pub c: Mat<f64>,
    /// `nz × nw`.
    pub d11: Mat<f64>,
    /// `nz × nu` (the paper's Dz).
    pub d12: Mat<f64>,
    /// `ny × nw`.
    pub d21: Mat<f64>,
    /// `ny × nu`.
    pub d22: Mat<f64>,
}

/// A generalised plant (docs/method.md §1), in COMPleib's names.
///
/// ```
/// let nn1 = s2c_lti::compleib::plant("NN1").unwrap();
/// assert_eq!(nn1.dims().nx, 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    name: String,
    source: Option<String>,
    description: Option<String>,
    time: TimeDomain,
    a: Mat<f64>,
    b1: Mat<f64>,
    b: Mat<f64>,
    c1: Mat<f64>,
    c: Mat<f64>,
    d11: Mat<f64>,
    d12: Mat<f64>,
    d21: Mat<f64>,
    d22: Mat<f64>,
}

impl Plant {
    /// Builds a plant, checking every shape against the dimensions implied by A (nx),
    /// B1 (nw), B (nu), C1 (nz) and C (ny), finiteness of every entry and the sample
    /// time.
    pub fn new(name: impl Into<String>, m: PlantMatrices, time: TimeDomain) -> Result<Self> {
        let nx = check_state_matrix(m.a.as_ref())?;
        let (nw, nu, nz, ny) = (m.b1.ncols(), m.b.ncols(), m.c1.nrows(), m.c.nrows());
        let checks: [(&'static str, &Mat<f64>, usize, usize); 8] = [
            ("B1", &m.b1, nx, nw),
            ("B", &m.b, nx, nu),
            ("C1", &m.c1, nz, nx),
            ("C", &m.c, ny, nx),
            ("D11", &m.d11, nz, nw),
            ("D12", &m.d12, nz, nu),
            ("D21", &m.d21, ny, nw),
            ("D22", &m.d22, ny, nu),
        ];
        for (name, mat, rows, cols) in checks {
            check_shape(name, mat.as_ref(), rows, cols)?;
        }
        for (name, mat, _, _) in checks {
            check_finite(name, mat.as_ref())?;
        }
        time.validate()?;
        Ok(Self {
            name: name.into(),
            source: None,
            description: None,
            time,
            a: m.a,
            b1: m.b1,
            b: m.b,
            c1: m.c1,
            c: m.c,
            d11: m.d11,
            d12: m.d12,
            d21: m.d21,
            d22: m.d22,
        })
    }

    /// The plant's name (e.g. `"NN1"`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Where the plant comes from (the JSON field `source`, e.g. `"COMPleib"`), if known.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }
    /// A free-text description (the JSON field `description`), if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }
    /// Time domain.
    pub fn time(&self) -> TimeDomain {
        self.time
    }
    /// Dimensions.
    pub fn dims(&self) -> PlantDims {
        PlantDims {
            nx: self.a.nrows(),
            nw: self.b1.ncols(),
            nu: self.b.ncols(),
            nz: self.c1.nrows(),
            ny: self.c.nrows(),
        }
    }
    /// A.
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// B1 (disturbance input).
    pub fn b1(&self) -> MatRef<'_, f64> {
        self.b1.as_ref()
    }
    /// B (control input).
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// C1 (performance output).
    pub fn c1(&self) -> MatRef<'_, f64> {
        self.c1.as_ref()
    }
    /// C (measured output).
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// D11.
    pub fn d11(&self) -> MatRef<'_, f64> {
        self.d11.as_ref()
    }
    /// D12.
    pub fn d12(&self) -> MatRef<'_, f64> {
        self.d12.as_ref()
    }
    /// D21.
    pub fn d21(&self) -> MatRef<'_, f64> {
        self.d21.as_ref()
    }
    /// D22.
    pub fn d22(&self) -> MatRef<'_, f64> {
        self.d22.as_ref()
    }
    /// The nine matrices, cloned.
    pub fn matrices(&self) -> PlantMatrices {
        PlantMatrices {
            a: self.a.clone(),
            b1: self.b1.clone(),
            b: self.b.clone(),
            c1: self.c1.clone(),
            c: self.c.clone(),
            d11: self.d11.clone(),
            d12: self.d12.clone(),
            d21: self.d21.clone(),
            d22: self.d22.clone(),
        }
    }
    /// The same plant with another name.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
    /// The same plant with another `source` (`None` removes it).
    pub fn with_source(mut self, source: Option<String>) -> Self {
        self.source = source;
        self
    }
    /// The same plant with another `description` (`None` removes it).
    pub fn with_description(mut self, description: Option<String>) -> Self {
        self.description = description;
        self
    }
    /// The same plant read in another time domain (for example NN8 read as discrete with
    /// T = 1 s, as the paper's protocol does). Only the label changes, not the matrices.
    pub fn with_time(mut self, time: TimeDomain) -> Result<Self> {
        time.validate()?;
        self.time = time;
        Ok(self)
    }

    /// The open-loop performance channel w → z, `(A, B1, C1, D11)`.
    pub fn performance_channel(&self) -> StateSpace {
        // Shapes and entries were checked at construction.
        StateSpace {
            a: self.a.clone(),
            b: self.b1.clone(),
            c: self.c1.clone(),
            d: self.d11.clone(),
            time: self.time,
        }
    }

    /// The state-feedback closed loop `u = K x` from w to z (docs/method.md §1):
    /// `(A + B K, B1, C1 + D12 K, D11)`.
    ///
    /// ```
    /// use faer::mat;
    /// let nn1 = s2c_lti::compleib::plant("NN1").unwrap();
    /// let cl = nn1.closed_loop(mat![[-3.612, -25.184, -4.597]].as_ref()).unwrap();
    /// assert_eq!(cl.nx(), 3);
    /// assert!(nn1.closed_loop(mat![[1.0, 2.0]].as_ref()).is_err()); // K must be 1×3
    /// ```
    pub fn closed_loop(&self, k: MatRef<'_, f64>) -> Result<StateSpace> {
        let d = self.dims();
        check_shape("K", k, d.nu, d.nx)?;
        check_finite("K", k)?;
        let a = &self.a + &self.b * k;
        let c = &self.c1 + &self.d12 * k;
        // Finite K and B can still overflow the product (K ≈ 1e300).
        check_finite("A + B K", a.as_ref())?;
        check_finite("C1 + D12 K", c.as_ref())?;
        Ok(StateSpace {
            a,
            b: self.b1.clone(),
            c,
            d: self.d11.clone(),
            time: self.time,
        })
    }

    /// The closed loop of the plant with a dynamic output-feedback controller
    /// `K = (A_k, B_k, C_k, D_k)` from y to u (docs/method.md §5c), from w to z, in the
    /// state `(x, x_k)`:
    ///
    /// ```text
    /// u = E (C_k x_k + D_k C x + D_k D21 w),   E = (I − D_k D22)⁻¹
    /// y = C x + D21 w + D22 u
    /// ẋ = A x + B1 w + B u,   ẋ_k = A_k x_k + B_k y,   z = C1 x + D11 w + D12 u
    /// ```
    ///
    /// With `D22 = 0` (all of COMPleib) `E = I`. The controller must live in the plant's
    /// time domain (same sample time), take `ny` inputs and give `nu` outputs.
    ///
    /// Errors: wrong controller dimensions or time domain naming the matrix, an
    /// ill-posed loop (`I − D_k D22` singular), an overflowing product.
    ///
    /// ```
    /// use faer::mat;
    /// use s2c_lti::{StateSpace, TimeDomain};
    /// let nn2 = s2c_lti::compleib::plant("NN2").unwrap(); // nx 2, ny 1, nu 1
    /// let k = StateSpace::new(mat![[-1.0]], mat![[1.0]], mat![[-0.5]], mat![[0.0]],
    ///                         TimeDomain::Continuous).unwrap();
    /// let cl = nn2.output_feedback_loop(&k).unwrap();
    /// assert_eq!(cl.nx(), 3);
    /// ```
    pub fn output_feedback_loop(&self, k: &StateSpace) -> Result<StateSpace> {
        let d = self.dims();
        if k.time() != self.time {
            return Err(LtiError::WrongTimeDomain {
                operation: "closing the loop with an output-feedback controller (same time domain and sample time)",
                expected: self.time.label(),
                actual: k.time().label(),
            });
        }
        let nk = k.nx();
        check_shape("B_k (controller input matrix, nk × ny)", k.b(), nk, d.ny)?;
        check_shape("C_k (controller output matrix, nu × nk)", k.c(), d.nu, nk)?;
        let ikd = Mat::<f64>::identity(d.nu, d.nu) - k.d() * &self.d22;
        let (e, rcond) = crate::linalg::inverse_rcond(ikd.as_ref(), "I - D_k D22")?;
        if rcond.is_nan() || rcond < 1e-12 {
            return Err(LtiError::Singular {
                matrix: "I - D_k D22 (the loop is not well posed)",
                rcond,
            });
        }
        // u = Fx x + Fk x_k + Fw w.
        let ed = &e * k.d();
        let fx = &ed * &self.c;
        let fk = &e * k.c();
        let fw = &ed * &self.d21;
        // y = Gx x + Gk x_k + Gw w.
        let gx = &self.c + &self.d22 * &fx;
        let gk = &self.d22 * &fk;
        let gw = &self.d21 + &self.d22 * &fw;
        let n = d.nx + nk;
        let a11 = &self.a + &self.b * &fx;
        let a12 = &self.b * &fk;
        let a21 = k.b() * &gx;
        let a22 = k.a() + k.b() * &gk;
        let a = Mat::from_fn(n, n, |i, j| match (i < d.nx, j < d.nx) {
            (true, true) => a11[(i, j)],
            (true, false) => a12[(i, j - d.nx)],
            (false, true) => a21[(i - d.nx, j)],
            (false, false) => a22[(i - d.nx, j - d.nx)],
        });
        let b1 = &self.b1 + &self.b * &fw;
        let b2 = k.b() * &gw;
        let b = Mat::from_fn(n, d.nw, |i, j| {
            if i < d.nx {
                b1[(i, j)]
            } else {
                b2[(i - d.nx, j)]
            }
        });
        let c1 = &self.c1 + &self.d12 * &fx;
        let c2 = &self.d12 * &fk;
        let c = Mat::from_fn(d.nz, n, |i, j| {
            if j < d.nx {
                c1[(i, j)]
            } else {
                c2[(i, j - d.nx)]
            }
        });
        let dd = &self.d11 + &self.d12 * &fw;
        check_finite("A_cl of the output-feedback loop", a.as_ref())?;
        check_finite("B_cl of the output-feedback loop", b.as_ref())?;
        check_finite("C_cl of the output-feedback loop", c.as_ref())?;
        check_finite("D_cl of the output-feedback loop", dd.as_ref())?;
        Ok(StateSpace {
            a,
            b,
            c,
            d: dd,
            time: self.time,
        })
    }

    /// The paper's disturbance-rejection channel of the closed loop,
    /// `H_cl = (A + B K, B1, C1, 0)`; it leaves out the `D12 K` part of z, as the paper's
    /// equation (3) does (docs/method.md §1).
    pub fn disturbance_channel(&self, k: MatRef<'_, f64>) -> Result<StateSpace> {
        let d = self.dims();
        check_shape("K", k, d.nu, d.nx)?;
        check_finite("K", k)?;
        let a = &self.a + &self.b * k;
        check_finite("A + B K", a.as_ref())?;
        Ok(StateSpace {
            a,
            b: self.b1.clone(),
            c: self.c1.clone(),
            d: Mat::zeros(d.nz, d.nw),
            time: self.time,
        })
    }
}
