//! The PID baseline of the experiment: a SISO PID with filtered derivative from the
//! measured output y₁ to the control input u₁, tuned by Nelder–Mead on ITAE.
//!
//! # Controller and sign convention
//!
//! ```text
//! C(s) = kp + ki/s + kd·N·s/(s + N),        u₁ = −C(s) y₁      (negative feedback),
//! ```
//!
//! the parallel form with the derivative filter coefficient N (N = 10 by default, as
//! Simulink's PID block writes it). The other control inputs are held at zero (open). Its
//! realisation, with the integrator state x_i and the filter state x_f:
//!
//! ```text
//! dx_i/dt = y₁,  dx_f/dt = −N x_f + y₁,   C: (A_K, B_K, C_K, D_K) = (diag(0, −N), [1; 1], [ki, −kd N²], kp + kd N).
//! ```
//!
//! The gains are not sign-constrained; the negated start below lets the search find the
//! right sign for a plant whose y₁/u₁ gain is negative.
//!
//! # Closed loop with the controller states
//!
//! With `y₁ = c x + d₂₁ w + d₂₂ u₁` (row 0 of C, D21, D22), `b`, `d₁₂` column 0 of B, D12,
//! and `β = 1 + D_K d₂₂ ≠ 0`, the loop gives `u₁ = F_x x + F_k x_K + F_w w` with
//! `F_x = −D_K c/β`, `F_k = −C_K/β`, `F_w = −D_K d₂₁/β`, and the closed loop on `(x, x_K)`
//!
//! ```text
//! A_cl = [[A + b F_x, b F_k], [B_K (c + d₂₂F_x), A_K + B_K d₂₂ F_k]],
//! B_cl = [[B1 + b F_w], [B_K (d₂₁ + d₂₂ F_w)]],
//! T_zw = (A_cl, B_cl, [C1 + d₁₂F_x, d₁₂F_k], D11 + d₁₂F_w),
//! H_cl = (A_cl, B_cl, [C1, 0], 0)   (the paper's disturbance channel, no D12 u term).
//! ```
//!
//! # Tuning
//!
//! The objective is `ITAE = ∫₀^H t |y₁(t)| dt` (H = 20 s) for a unit step on w₁ from rest.
//! The loop `(A_cl, B_cl e₁, [c + d₂₂F_x, d₂₂F_k], d₂₁ + d₂₂F_w)` is sampled exactly by
//! zero-order hold at `dt` (`s2c_lti::c2d`, `Method::Zoh`; a step is exact under ZOH) and
//! the integral is the trapezoidal rule on the samples (error O(dt²)).
//!
//! A candidate is *admissible* when its loop decays at least at rate `min_decay`
//! (`α = max Re λ(A_cl) ≤ −min_decay`, default 1e-6, so that a mode left on the axis, as a
//! cancelled integrator, does not count as stable) and every gain satisfies
//! `|k| ≤ max_gain` (default 10⁴: ITAE alone rewards unbounded gain on some plants, HE1
//! and AC17 among them). An inadmissible candidate scores
//! `P·(1 + min(α + min_decay, 10⁶)⁺ + min(max|k|/max_gain − 1, 10⁶)⁺)` with
//! `P = unstable_penalty` (default 10¹²), which still slopes towards admissibility; an
//! admissible score is capped at P, so every inadmissible candidate ranks below every
//! admissible one.
//! [`crate::nelder_mead()`] minimises over `(kp, ki, kd)` from `start` and, by default, from
//! `−start` as well; the better result (the first on a tie) is kept.
//!
//! The documented start is `kp = 1, ki = 0.5, kd = 0.1`, with initial simplex edges of
//! 50 % of each coordinate.
//!
//! # Discrete plants
//!
//! As for the LMI methods, the design runs on the continuous Tustin image of the plant
//! (docs/method.md §3). The controller actually applied to the discrete plant is the Tustin
//! discretisation `C_d(z) = C((2/T)(z − 1)/(z + 1))`; the discrete loop is then exactly
//! the Tustin image of the continuous one, reported as `discrete_closed_loop`, and ITAE is
//! computed on it, at its own samples `kT`. Stability and H∞ norms are preserved by the
//! Tustin map, so they are the same on both; margin frequencies refer to the continuous
//! image.
//!
//! # Margins
//!
//! `L = C(s)·G₁₁(s)`, the loop broken at u₁ (SISO, so the same at y₁), with `G₁₁` the
//! transfer from u₁ to y₁; see [`crate::margins`].
//!
//! # References
//! - K. J. Åström, T. Hägglund, *Advanced PID Control*, ISA, 2006, §3 (filtered
//!   derivative), §7 (ITAE-type criteria).
//! - D. Graham, R. C. Lathrop, "The synthesis of optimum transient response: criteria and
//!   standard forms", *AIEE Trans.* 72(5), 1953 (ITAE).
//! - docs/experiment.md ("Methods", PID) and docs/method.md §3 of this project.

use faer::Mat;
use s2c_lti::{Method, Plant, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, HinfNormOptions};
use serde::Serialize;

use crate::error::{BaselineError, Result};
use crate::margins::{loop_margins, LoopMargins};
use crate::nelder_mead::{nelder_mead, NelderMeadOptions};

/// PID gains `C(s) = kp + ki/s + kd·n·s/(s + n)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PidGains {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain.
    pub ki: f64,
    /// Derivative gain.
    pub kd: f64,
    /// Derivative filter coefficient N (rad/s, positive).
    pub n: f64,
}

impl PidGains {
    fn check(&self) -> Result<()> {
        for (name, v) in [("kp", self.kp), ("ki", self.ki), ("kd", self.kd)] {
            if !v.is_finite() {
                return Err(BaselineError::InvalidOption {
                    option: name,
                    value: v,
                    expected: "finite",
                });
            }
        }
        if !(self.n.is_finite() && self.n > 0.0) {
            return Err(BaselineError::InvalidOption {
                option: "n",
                value: self.n,
                expected: "positive and finite",
            });
        }
        Ok(())
    }

    /// `(A_K, B_K, C_K, D_K)` of the module docs, as a continuous model.
    ///
    /// ```
    /// use s2c_baselines::PidGains;
    /// use s2c_lti::Complex64;
    /// let g = PidGains { kp: 2.0, ki: 1.0, kd: 0.5, n: 10.0 };
    /// let s = Complex64::new(0.0, 1.0);
    /// let c = g.controller().unwrap().evaluate(s).unwrap()[(0, 0)];
    /// let want = 2.0 + 1.0 / s + 0.5 * 10.0 * s / (s + 10.0);
    /// assert!((c - want).norm() < 1e-12);
    /// ```
    pub fn controller(&self) -> Result<StateSpace> {
        self.check()?;
        let n = self.n;
        Ok(StateSpace::new(
            faer::mat![[0.0, 0.0], [0.0, -n]],
            faer::mat![[1.0], [1.0]],
            faer::mat![[self.ki, -self.kd * n * n]],
            faer::mat![[self.kp + self.kd * n]],
            TimeDomain::Continuous,
        )?)
    }
}

/// Options of [`tune_pid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOptions {
    /// Derivative filter coefficient N (default 10).
    pub n: f64,
    /// ITAE horizon in seconds (default 20).
    pub horizon: f64,
    /// Simulation step for continuous plants (default 0.01 s; discrete plants use T).
    pub dt: f64,
    /// Start of the search (default kp = 1, ki = 0.5, kd = 0.1; its `n` is ignored).
    pub start: PidGains,
    /// Also search from the negated start (default true).
    pub try_negated_start: bool,
    /// Cap on objective evaluations per start (default 1500).
    pub max_evaluations: usize,
    /// Nelder–Mead vertex tolerance (default 1e-6).
    pub x_tol: f64,
    /// Nelder–Mead value tolerance (default 1e-9).
    pub f_tol: f64,
    /// Initial simplex edge relative to each nonzero start gain (default 0.5).
    pub relative_step: f64,
    /// Initial simplex edge for a zero start gain (default 0.1).
    pub zero_step: f64,
    /// Penalty scale P for inadmissible candidates (default 1e12; positive, finite).
    pub unstable_penalty: f64,
    /// Smallest decay rate −max Re λ(A_cl) of an admissible candidate (default 1e-6; ≥ 0).
    pub min_decay: f64,
    /// Largest |kp|, |ki|, |kd| of an admissible candidate (default 1e4; positive).
    pub max_gain: f64,
}

impl Default for PidOptions {
    fn default() -> Self {
        Self {
            n: 10.0,
            horizon: 20.0,
            dt: 0.01,
            start: PidGains {
                kp: 1.0,
                ki: 0.5,
                kd: 0.1,
                n: 10.0,
            },
            try_negated_start: true,
            max_evaluations: 1500,
            x_tol: 1e-6,
            f_tol: 1e-9,
            relative_step: 0.5,
            zero_step: 0.1,
            unstable_penalty: 1e12,
            min_decay: 1e-6,
            max_gain: 1e4,
        }
    }
}

impl PidOptions {
    fn validate(&self) -> Result<usize> {
        let bad = |option, value, expected| {
            Err(BaselineError::InvalidOption {
                option,
                value,
                expected,
            })
        };
        if !(self.n.is_finite() && self.n > 0.0) {
            return bad("n", self.n, "positive and finite");
        }
        if !(self.horizon.is_finite() && self.horizon > 0.0) {
            return bad("horizon", self.horizon, "positive and finite");
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "positive and finite");
        }
        if !(self.unstable_penalty.is_finite() && self.unstable_penalty > 0.0) {
            return bad(
                "unstable_penalty",
                self.unstable_penalty,
                "positive and finite",
            );
        }
        if !(self.min_decay.is_finite() && self.min_decay >= 0.0) {
            return bad("min_decay", self.min_decay, "finite and >= 0");
        }
        if !(self.max_gain.is_finite() && self.max_gain > 0.0) {
            return bad("max_gain", self.max_gain, "positive and finite");
        }
        for (option, v) in [
            ("start.kp", self.start.kp),
            ("start.ki", self.start.ki),
            ("start.kd", self.start.kd),
        ] {
            if !v.is_finite() {
                return bad(option, v, "finite");
            }
        }
        steps(self.horizon, self.dt)
    }
}

fn steps(horizon: f64, dt: f64) -> Result<usize> {
    let r = horizon / dt;
    let s = if (r - r.round()).abs() <= 1e-9 * r.max(1.0) {
        r.round()
    } else {
        r.ceil()
    };
    if s > 1e7 {
        return Err(BaselineError::InvalidOption {
            option: "horizon",
            value: horizon,
            expected: "at most 1e7 simulation steps",
        });
    }
    Ok((s as usize).max(1))
}

/// A tuned PID and its closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct PidDesign {
    /// The gains found.
    pub gains: PidGains,
    /// ITAE of the final loop (`+∞` if it is unstable).
    pub itae: f64,
    /// The penalised objective value at the gains (equals `itae` when `admissible`).
    pub objective: f64,
    /// Whether the gains are admissible (decay at least `min_decay`, gains within
    /// `max_gain`; module docs).
    pub admissible: bool,
    /// Objective evaluations over all starts.
    pub evaluations: usize,
    /// Whether the Nelder–Mead run that produced the gains met its tolerances.
    pub converged: bool,
    /// The continuous plant the loop was designed on (the plant or its Tustin image).
    pub design_plant: Plant,
    /// `T_zw`: w → z with the controller states (continuous, on `design_plant`).
    pub closed_loop: StateSpace,
    /// For a discrete plant, the Tustin image of `closed_loop` (the discrete plant with
    /// the Tustin-discretised PID).
    pub discrete_closed_loop: Option<StateSpace>,
    /// For a discrete plant, the spectral radius of `discrete_closed_loop`.
    pub discrete_spectral_radius: Option<f64>,
    /// Whether the closed loop is asymptotically stable.
    pub stable: bool,
    /// `max Re λ(A_cl)`.
    pub max_re_eig: f64,
    /// `‖T_zw‖∞` (`+∞` if unstable).
    pub hinf_tzw: f64,
    /// `‖H_cl‖∞` with `H_cl = (A_cl, B_cl, [C1, 0], 0)` (`+∞` if unstable).
    pub hinf_disturbance: f64,
    /// Margins of `L = C G₁₁` broken at u₁.
    pub margins: LoopMargins,
}

/// The closed loop of a plant with a PID from y₁ to u₁ (module docs), continuous.
#[derive(Debug, Clone, PartialEq)]
pub struct PidLoop {
    /// `T_zw`: w → z, states `(x, x_i, x_f)`.
    pub tzw: StateSpace,
    /// w → y₁ on the same states.
    pub wy: StateSpace,
    /// The paper's `H_cl = (A_cl, B_cl, [C1, 0], 0)`.
    pub disturbance: StateSpace,
    /// The loop gain `L = C G₁₁` (u₁ → u₁ with the loop open, sign removed).
    pub loop_gain: StateSpace,
}

/// `(A_cl, B_cl, F_x, F_k, F_w)` of the module docs.
type ClosedParts = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

/// The plant's pieces the loop needs (continuous; checked once).
struct Pieces {
    plant: Plant,
}

impl Pieces {
    fn new(plant: &Plant) -> Result<Self> {
        let d = plant.dims();
        for (count, channel) in [
            (d.ny, "measured output y1"),
            (d.nu, "control input u1"),
            (d.nw, "disturbance input w1"),
        ] {
            if count == 0 {
                return Err(BaselineError::MissingChannel {
                    plant: plant.name().to_string(),
                    channel,
                    what: "the PID baseline",
                });
            }
        }
        let plant = if plant.time().is_continuous() {
            plant.clone()
        } else {
            plant.d2c(Method::TUSTIN)?
        };
        Ok(Self { plant })
    }

    /// `(A_cl, B_cl, F_x, F_k, F_w)`.
    fn closed(&self, g: &PidGains) -> Result<ClosedParts> {
        let p = &self.plant;
        let dm = p.dims();
        let (n, nw) = (dm.nx, dm.nw);
        let k = g.controller()?;
        let (ak, bk, ck, dk) = (k.a(), k.b(), k.c(), k.d()[(0, 0)]);
        let c = p.c().subrows(0, 1);
        let d21 = p.d21().subrows(0, 1);
        let d22 = p.d22()[(0, 0)];
        let b = p.b().subcols(0, 1);
        let beta = 1.0 + dk * d22;
        if !(beta.abs() > 1e-12 * (1.0 + (dk * d22).abs())) {
            return Err(BaselineError::IllPosedLoop { value: beta });
        }
        let fx = (-dk / beta) * c;
        let fk = (-1.0 / beta) * ck;
        let fw = (-dk / beta) * d21;
        let cy = c + d22 * &fx;
        let ky = d22 * &fk;
        let wy = d21 + d22 * &fw;
        let mut a = Mat::<f64>::zeros(n + 2, n + 2);
        a.as_mut()
            .submatrix_mut(0, 0, n, n)
            .copy_from(p.a() + b * &fx);
        a.as_mut().submatrix_mut(0, n, n, 2).copy_from(b * &fk);
        a.as_mut().submatrix_mut(n, 0, 2, n).copy_from(bk * &cy);
        a.as_mut()
            .submatrix_mut(n, n, 2, 2)
            .copy_from(ak + bk * &ky);
        let mut bcl = Mat::<f64>::zeros(n + 2, nw);
        bcl.as_mut()
            .submatrix_mut(0, 0, n, nw)
            .copy_from(p.b1() + b * &fw);
        bcl.as_mut().submatrix_mut(n, 0, 2, nw).copy_from(bk * &wy);
        Ok((a, bcl, fx, fk, fw))
    }

    fn build(&self, g: &PidGains) -> Result<PidLoop> {
        let p = &self.plant;
        let dm = p.dims();
        let (n, nw, nz) = (dm.nx, dm.nw, dm.nz);
        let (a, bcl, fx, fk, fw) = self.closed(g)?;
        let d12 = p.d12().subcols(0, 1);
        let d22 = p.d22()[(0, 0)];
        let mut cz = Mat::<f64>::zeros(nz, n + 2);
        cz.as_mut()
            .submatrix_mut(0, 0, nz, n)
            .copy_from(p.c1() + d12 * &fx);
        cz.as_mut().submatrix_mut(0, n, nz, 2).copy_from(d12 * &fk);
        let dz = p.d11() + d12 * &fw;
        let mut cy = Mat::<f64>::zeros(1, n + 2);
        cy.as_mut()
            .submatrix_mut(0, 0, 1, n)
            .copy_from(p.c().subrows(0, 1) + d22 * &fx);
        cy.as_mut().submatrix_mut(0, n, 1, 2).copy_from(d22 * &fk);
        let dy = p.d21().subrows(0, 1) + d22 * &fw;
        let mut c1 = Mat::<f64>::zeros(nz, n + 2);
        c1.as_mut().submatrix_mut(0, 0, nz, n).copy_from(p.c1());
        let time = TimeDomain::Continuous;
        let tzw = StateSpace::new(a.clone(), bcl.clone(), cz, dz, time)?;
        let wy = StateSpace::new(a.clone(), bcl.clone(), cy, dy.to_owned(), time)?;
        let disturbance = StateSpace::new(a, bcl, c1, Mat::zeros(nz, nw), time)?;
        // L: u₁ → G₁₁ → y₁ → C → v, states (x, x_K).
        let k = g.controller()?;
        let (ak, bk, ck, dk) = (k.a(), k.b(), k.c(), k.d()[(0, 0)]);
        let c = p.c().subrows(0, 1);
        let b = p.b().subcols(0, 1);
        let mut al = Mat::<f64>::zeros(n + 2, n + 2);
        al.as_mut().submatrix_mut(0, 0, n, n).copy_from(p.a());
        al.as_mut().submatrix_mut(n, 0, 2, n).copy_from(bk * c);
        al.as_mut().submatrix_mut(n, n, 2, 2).copy_from(ak);
        let mut bl = Mat::<f64>::zeros(n + 2, 1);
        bl.as_mut().submatrix_mut(0, 0, n, 1).copy_from(b);
        bl.as_mut().submatrix_mut(n, 0, 2, 1).copy_from(d22 * bk);
        let mut cl = Mat::<f64>::zeros(1, n + 2);
        cl.as_mut().submatrix_mut(0, 0, 1, n).copy_from(dk * c);
        cl.as_mut().submatrix_mut(0, n, 1, 2).copy_from(ck);
        let loop_gain = StateSpace::new(al, bl, cl, faer::mat![[dk * d22]], time)?;
        Ok(PidLoop {
            tzw,
            wy,
            disturbance,
            loop_gain,
        })
    }
}

/// The closed loop of `plant` (its Tustin image if discrete) with the PID `gains`, as
/// the module docs define it.
///
/// ```
/// use s2c_baselines::{pid_closed_loop, PidGains};
/// let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
/// let g = PidGains { kp: -0.3, ki: -0.1, kd: 0.1, n: 10.0 };
/// let lp = pid_closed_loop(&nn4, &g).unwrap();
/// assert_eq!(lp.tzw.nx(), 4 + 2); // plant states, integrator, derivative filter
/// assert!(lp.tzw.is_stable().unwrap());
/// ```
pub fn pid_closed_loop(plant: &Plant, gains: &PidGains) -> Result<PidLoop> {
    Pieces::new(plant)?.build(gains)
}

/// Objective evaluation state.
struct Objective<'a> {
    pieces: &'a Pieces,
    original_time: TimeDomain,
    steps: usize,
    dt: f64,
    penalty: f64,
    min_decay: f64,
    max_gain: f64,
}

impl Objective<'_> {
    /// `(objective, ITAE if stable)`.
    fn value(&self, g: &PidGains) -> (f64, Option<f64>) {
        match self.try_value(g) {
            Ok(v) => v,
            Err(_) => (self.penalty * 2.0, None),
        }
    }

    fn try_value(&self, g: &PidGains) -> Result<(f64, Option<f64>)> {
        let (a, bcl, fx, fk, fw) = self.pieces.closed(g)?;
        let alpha = s2c_lti::spectral_abscissa(a.as_ref())?;
        let excess_decay = alpha + self.min_decay;
        let excess_gain = g.kp.abs().max(g.ki.abs()).max(g.kd.abs()) / self.max_gain - 1.0;
        if !(excess_decay <= 0.0 && excess_gain <= 0.0) {
            let clip = |v: f64| if v.is_nan() { 1e6 } else { v.clamp(0.0, 1e6) };
            return Ok((
                self.penalty * (1.0 + clip(excess_decay) + clip(excess_gain)),
                None,
            ));
        }
        let p = &self.pieces.plant;
        let n = p.dims().nx;
        let d22 = p.d22()[(0, 0)];
        let mut cy = Mat::<f64>::zeros(1, n + 2);
        cy.as_mut()
            .submatrix_mut(0, 0, 1, n)
            .copy_from(p.c().subrows(0, 1) + d22 * &fx);
        cy.as_mut().submatrix_mut(0, n, 1, 2).copy_from(d22 * &fk);
        let dy = p.d21()[(0, 0)] + d22 * fw[(0, 0)];
        let sys = StateSpace::new(
            a,
            bcl.subcols(0, 1).to_owned(),
            cy,
            faer::mat![[dy]],
            TimeDomain::Continuous,
        )?;
        let itae = itae_of(&sys, self.original_time, self.steps, self.dt)?;
        if itae.is_finite() {
            Ok((itae.min(self.penalty), Some(itae)))
        } else {
            Ok((self.penalty, None))
        }
    }
}

/// The w₁ → y₁ channel of a loop.
fn lp_wy1(lp: &PidLoop) -> Result<StateSpace> {
    let w = &lp.wy;
    Ok(StateSpace::new(
        w.a().to_owned(),
        w.b().subcols(0, 1).to_owned(),
        w.c().to_owned(),
        w.d().subcols(0, 1).to_owned(),
        TimeDomain::Continuous,
    )?)
}

/// ITAE of the SISO continuous loop `sys` (w₁ → y₁) for a unit step, sampled by ZOH at
/// `dt` (continuous plant) or, for a discrete plant, on its Tustin image at T.
fn itae_of(sys: &StateSpace, time: TimeDomain, steps: usize, dt: f64) -> Result<f64> {
    let (disc, h) = match time {
        TimeDomain::Continuous => (s2c_lti::c2d(sys, Method::Zoh, dt)?, dt),
        TimeDomain::Discrete { ts } => (s2c_lti::c2d(sys, Method::TUSTIN, ts)?, ts),
    };
    let n = disc.nx();
    let (phi, gam, c, d) = (disc.a(), disc.b(), disc.c(), disc.d()[(0, 0)]);
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    let out = |x: &[f64]| (0..n).map(|k| c[(0, k)] * x[k]).sum::<f64>() + d;
    let mut prev = 0.0; // t₀|y₀| = 0
    let mut sum = 0.0;
    for k in 1..=steps {
        for (i, slot) in next.iter_mut().enumerate() {
            *slot = (0..n).map(|j| phi[(i, j)] * x[j]).sum::<f64>() + gam[(i, 0)];
        }
        std::mem::swap(&mut x, &mut next);
        let cur = k as f64 * h * out(&x).abs();
        sum += 0.5 * h * (prev + cur);
        prev = cur;
        if !sum.is_finite() {
            return Ok(f64::INFINITY);
        }
    }
    Ok(sum)
}

/// ITAE of `plant` with the PID `gains` (see the module docs), whether or not the gains
/// are admissible; `+∞` if the loop is unstable. `options` supplies horizon and step.
pub fn pid_itae(plant: &Plant, gains: &PidGains, options: &PidOptions) -> Result<f64> {
    let steps = options.validate()?;
    let pieces = Pieces::new(plant)?;
    let (steps, dt) = match plant.time() {
        TimeDomain::Continuous => (steps, options.dt),
        TimeDomain::Discrete { ts } => (self::steps(options.horizon, ts)?, ts),
    };
    let lp = pieces.build(gains)?;
    if lp.wy.spectral_abscissa()? < 0.0 {
        itae_of(&lp_wy1(&lp)?, plant.time(), steps, dt)
    } else {
        Ok(f64::INFINITY)
    }
}

/// Tunes the PID of the module docs on `plant`.
///
/// Errors: bad options ([`BaselineError::InvalidOption`]), a plant without y₁, u₁ or w₁
/// ([`BaselineError::MissingChannel`]), a discrete plant without a Tustin image, or a
/// failure in the final analysis (norms, margins). An unstable best loop is not an error:
/// it is reported with `stable = false`.
pub fn tune_pid(plant: &Plant, options: &PidOptions) -> Result<PidDesign> {
    let steps = options.validate()?;
    let pieces = Pieces::new(plant)?;
    let (steps, dt) = match plant.time() {
        TimeDomain::Continuous => (steps, options.dt),
        TimeDomain::Discrete { ts } => (self::steps(options.horizon, ts)?, ts),
    };
    let obj = Objective {
        pieces: &pieces,
        original_time: plant.time(),
        steps,
        dt,
        penalty: options.unstable_penalty,
        min_decay: options.min_decay,
        max_gain: options.max_gain,
    };
    let nm = NelderMeadOptions {
        max_evaluations: options.max_evaluations,
        x_tol: options.x_tol,
        f_tol: options.f_tol,
        relative_step: options.relative_step,
        zero_step: options.zero_step,
    };
    let gains_of = |x: &[f64]| PidGains {
        kp: x[0],
        ki: x[1],
        kd: x[2],
        n: options.n,
    };
    let s = options.start;
    let mut starts = vec![[s.kp, s.ki, s.kd]];
    if options.try_negated_start {
        starts.push([-s.kp, -s.ki, -s.kd]);
    }
    let mut best: Option<crate::nelder_mead::NelderMeadResult> = None;
    let mut evaluations = 0;
    for x0 in &starts {
        let r = nelder_mead(|x| obj.value(&gains_of(x)).0, x0, &nm)?;
        evaluations += r.evaluations;
        if best.as_ref().is_none_or(|b| r.f < b.f) {
            best = Some(r);
        }
    }
    let best = best.expect("at least one start");
    let gains = gains_of(&best.x);
    let (objective, admissible_itae) = obj.value(&gains);
    let lp = pieces.build(&gains)?;
    let max_re_eig = lp.tzw.spectral_abscissa()?;
    let stable = max_re_eig < 0.0;
    let itae = match admissible_itae {
        Some(v) => v,
        None if stable => itae_of(&lp_wy1(&lp)?, plant.time(), steps, dt)?,
        None => f64::INFINITY,
    };
    let opts = HinfNormOptions::default();
    let hinf_tzw = hinf_norm(&lp.tzw, &opts)?.value;
    let hinf_disturbance = hinf_norm(&lp.disturbance, &opts)?.value;
    let margins = loop_margins(&lp.loop_gain)?;
    let discrete_closed_loop = match plant.time() {
        TimeDomain::Continuous => None,
        TimeDomain::Discrete { ts } => Some(s2c_lti::c2d(&lp.tzw, Method::TUSTIN, ts)?),
    };
    let discrete_spectral_radius = match &discrete_closed_loop {
        Some(d) => Some(d.spectral_radius()?),
        None => None,
    };
    Ok(PidDesign {
        discrete_spectral_radius,
        gains,
        itae,
        objective,
        admissible: admissible_itae.is_some(),
        evaluations,
        converged: best.converged,
        design_plant: pieces.plant.clone(),
        closed_loop: lp.tzw,
        discrete_closed_loop,
        stable,
        max_re_eig,
        hinf_tzw,
        hinf_disturbance,
        margins,
    })
}
