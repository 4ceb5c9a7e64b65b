//! Loop margins of a SISO loop `L(s)` closed with negative feedback.
//!
//! For the loop gain `L(s) = C_L (sI − A_L)⁻¹ B_L + D_L` (continuous time, one input, one
//! output) closed as `u = d − L u`:
//!
//! ```text
//! S = 1/(1 + L),   T = L/(1 + L),   M_s = ‖S‖∞,   M_t = ‖T‖∞,
//! ```
//!
//! realised as `S = (A_L − B_L C_L/β, B_L/β, −C_L/β, 1/β)` and
//! `T = (A_L − B_L C_L/β, B_L/β, C_L/β, D_L/β)` with `β = 1 + D_L`, their norms by
//! [`s2c_verify::hinf_norm`] (`+∞` when the closed loop is unstable).
//!
//! - **Phase crossovers** are the frequencies `ω ≥ 0` (ω = ∞ included through `D_L`) where
//!   `L(jω)` is real and negative. There the loop `k·L` gets a closed-loop pole on the axis
//!   for `k = 1/|L(jω)|`. The **gain margin** is the smallest such `k ≥ 1` (`+∞` if none);
//!   the **lower gain margin** the largest `k < 1` (0 if none).
//! - **Gain crossovers** are the `ω > 0` with `|L(jω)| = 1`; the phase margin at one is
//!   `∠L(jω) + 180°` wrapped into `(−180°, 180°]`, and the reported **phase margin** is the
//!   one of smallest magnitude (`+∞` if there is no gain crossover).
//!
//! The crossings are located on a logarithmic grid of 100 points per decade, from
//! `10⁻⁵·min(1, |λ|)` (the smallest nonzero pole modulus of L) up to the first decade
//! beyond `10³·max(1, |λ|)` (the largest) where `|L| < ½` (at most 10¹²), with both ends
//! clamped into `[10⁻³⁰⁰, 10³⁰⁰]` rad/s so that extreme pole moduli (a pole at −10⁻³²⁰ or
//! at −10³⁰⁶) still give a finite grid; crossings outside the grid are not found. They are
//! refined by bisection on `Im L(jω)` or `ln|L(jω)|` to 1e-14 relative width. A crossing
//! is accepted only if the refined point satisfies it to 1e-6 (so a sign change through an
//! imaginary-axis pole is not taken for a crossing). Two crossings closer than a grid cell
//! can be missed; that is the price of not having a zero solver (faer 0.24 has no reliable
//! generalized eigensolver).
//!
//! ```
//! use faer::mat;
//! use s2c_lti::{StateSpace, TimeDomain};
//! // L = 1/(s(s+1)(s+2)): gain margin 6 at ω = √2.
//! let l = StateSpace::new(
//!     mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]],
//!     mat![[0.0], [0.0], [1.0]], mat![[1.0, 0.0, 0.0]], mat![[0.0]], TimeDomain::Continuous,
//! ).unwrap();
//! let m = s2c_baselines::loop_margins(&l).unwrap();
//! assert!((m.gain_margin - 6.0).abs() < 1e-9);
//! assert!((m.phase_crossover_frequency.unwrap() - 2f64.sqrt()).abs() < 1e-9);
//! ```
//!
//! # References
//! - K. J. Åström, R. M. Murray, *Feedback Systems*, 2nd ed., Princeton, 2021, §10.3
//!   (stability margins), §12.2 (sensitivity peaks M_s, M_t).
//! - S. Skogestad, I. Postlethwaite, *Multivariable Feedback Control*, 2nd ed., Wiley,
//!   2005, §2.4.

use faer::Mat;
use s2c_lti::{Complex64, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, HinfNormOptions};
use serde::Serialize;

use crate::error::{BaselineError, Result};

/// Lowest frequency of the crossing grid (rad/s), whatever the pole moduli.
const W_MIN: f64 = 1e-300;
/// Highest frequency of the crossing grid (rad/s), whatever the pole moduli.
const W_MAX: f64 = 1e300;
/// Grid density.
const POINTS_PER_DECADE: f64 = 100.0;
/// Upper bound on the number of grid cells: the 600 decades of `[W_MIN, W_MAX]` at
/// `POINTS_PER_DECADE`.
const MAX_GRID_CELLS: usize = 60_000;

/// Margins of a SISO loop (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopMargins {
    /// `M_s = ‖S‖∞` (`+∞` if the closed loop is unstable).
    pub sensitivity_peak: f64,
    /// `M_t = ‖T‖∞` (`+∞` if the closed loop is unstable).
    pub complementary_peak: f64,
    /// Smallest factor `k ≥ 1` at a phase crossover (`+∞` if none).
    pub gain_margin: f64,
    /// Largest factor `k < 1` at a phase crossover (0 if none).
    pub lower_gain_margin: f64,
    /// The phase crossover of `gain_margin` (rad/s; `None` if there is none).
    pub phase_crossover_frequency: Option<f64>,
    /// Phase margin in degrees, in `(−180, 180]` (`+∞` if there is no gain crossover).
    pub phase_margin_deg: f64,
    /// The gain crossover of `phase_margin_deg` (rad/s; `None` if there is none).
    pub crossover_frequency: Option<f64>,
    /// Whether `1/(1 + L)` is stable (all poles of its realisation in Re s < 0).
    pub closed_loop_stable: bool,
}

/// The margins of the SISO loop gain `l` (see the module docs).
///
/// Errors: `l` not continuous SISO ([`BaselineError::NotSiso`]), `1 + D_L = 0`
/// ([`BaselineError::IllPosedLoop`]), `L(jω)` not computable at most grid frequencies
/// ([`BaselineError::LoopNotEvaluable`]), or an eigenvalue / norm failure.
pub fn loop_margins(l: &StateSpace) -> Result<LoopMargins> {
    if l.nu() != 1 || l.ny() != 1 || !l.time().is_continuous() {
        return Err(BaselineError::NotSiso {
            inputs: l.nu(),
            outputs: l.ny(),
            time: l.time().label(),
        });
    }
    let dl = l.d()[(0, 0)];
    let beta = 1.0 + dl;
    if !(beta.abs() > 1e-12 * (1.0 + dl.abs())) {
        return Err(BaselineError::IllPosedLoop { value: beta });
    }
    let n = l.nx();
    let a_cl = Mat::<f64>::from_fn(n, n, |i, j| {
        l.a()[(i, j)] - l.b()[(i, 0)] * l.c()[(0, j)] / beta
    });
    let b_cl = Mat::<f64>::from_fn(n, 1, |i, _| l.b()[(i, 0)] / beta);
    let c_s = Mat::<f64>::from_fn(1, n, |_, j| -l.c()[(0, j)] / beta);
    let c_t = Mat::<f64>::from_fn(1, n, |_, j| l.c()[(0, j)] / beta);
    let s = StateSpace::new(
        a_cl.clone(),
        b_cl.clone(),
        c_s,
        faer::mat![[1.0 / beta]],
        TimeDomain::Continuous,
    )?;
    let t = StateSpace::new(
        a_cl.clone(),
        b_cl,
        c_t,
        faer::mat![[dl / beta]],
        TimeDomain::Continuous,
    )?;
    let closed_loop_stable = s2c_lti::spectral_abscissa(a_cl.as_ref())? < 0.0;
    let opts = HinfNormOptions::default();
    let sensitivity_peak = hinf_norm(&s, &opts)?.value;
    let complementary_peak = hinf_norm(&t, &opts)?.value;

    let eval = |w: f64| -> Option<Complex64> {
        l.evaluate(Complex64::new(0.0, w)).ok().map(|g| g[(0, 0)])
    };
    let poles = l.poles()?;
    let moduli: Vec<f64> = poles
        .iter()
        .map(|p| p.norm())
        .filter(|&m| m > 0.0)
        .collect();
    let pmin = moduli.iter().copied().fold(f64::INFINITY, f64::min);
    let pmax = moduli.iter().copied().fold(0.0_f64, f64::max);
    // Pole moduli far outside the normal range (a pole at 1e-320 underflows `lo` to 0, one
    // at 1e306 overflows `hi` to ∞) would make the grid infinite: clamp both ends into
    // [W_MIN, W_MAX], which also keeps ω and 1/ω finite. `f64::max`/`min` return the bound
    // for a NaN operand.
    let lo = (1e-5 * pmin.min(1.0)).max(W_MIN);
    let mut hi = (1e3 * pmax.max(1.0)).min(W_MAX);
    while hi < 1e12 {
        match eval(hi) {
            Some(v) if v.norm() < 0.5 => break,
            _ => hi *= 10.0,
        }
    }
    // A difference of logs: `hi / lo` itself overflows when both ends sit at the clamps.
    let decades = hi.log10() - lo.log10();
    // At most 600 decades after the clamp, so the cap does not thin the grid; it bounds the
    // allocation even if `decades` were not finite.
    let count = ((POINTS_PER_DECADE * decades).ceil().max(2.0) as usize).min(MAX_GRID_CELLS);
    let grid: Vec<f64> = (0..=count)
        .map(|k| lo * 10f64.powf(decades * k as f64 / count as f64))
        .collect();
    let values: Vec<Option<Complex64>> = grid.iter().map(|&w| eval(w)).collect();
    // Points where L(jω) cannot be evaluated (s2c-lti refuses sI − A with rcond < ε) are
    // skipped below. A few are normal: an imaginary-axis pole, or the decades under a
    // round-off pole near 0 (about a quarter of the grid on the COMPleib PID loops). When
    // most of the grid is blind, "no crossing" would be a guess, so say so instead.
    let failed = values.iter().filter(|v| v.is_none()).count();
    if 2 * failed > values.len() {
        return Err(BaselineError::LoopNotEvaluable {
            failed,
            points: values.len(),
            lo,
            hi,
        });
    }

    // Phase crossovers: factors k = 1/|L| where L is real negative.
    let mut factors: Vec<(f64, f64)> = Vec::new();
    if let Some(l0) = eval(0.0) {
        if l0.re < 0.0 && l0.im.abs() <= 1e-12 * l0.norm() {
            factors.push((1.0 / l0.norm(), 0.0));
        }
    }
    if dl < 0.0 {
        factors.push((1.0 / dl.abs(), f64::INFINITY));
    }
    let im = |w: f64| eval(w).map(|v| v.im);
    for root in sign_changes(&grid, &values, |v| v.im, im) {
        if let Some(v) = eval(root) {
            if v.re < 0.0 && v.im.abs() <= 1e-6 * v.norm() && v.norm() < 1e12 {
                factors.push((1.0 / v.norm(), root));
            }
        }
    }
    let upper = factors
        .iter()
        .filter(|(k, _)| *k >= 1.0)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .copied();
    let lower = factors
        .iter()
        .filter(|(k, _)| *k < 1.0)
        .map(|(k, _)| *k)
        .fold(0.0_f64, f64::max);

    // Gain crossovers: |L| = 1.
    let logmag = |w: f64| eval(w).map(|v| v.norm().ln());
    let mut best_pm: Option<(f64, f64)> = None;
    for root in sign_changes(&grid, &values, |v| v.norm().ln(), logmag) {
        if let Some(v) = eval(root) {
            if (v.norm() - 1.0).abs() <= 1e-6 {
                let mut pm = v.im.atan2(v.re).to_degrees() + 180.0;
                if pm > 180.0 {
                    pm -= 360.0;
                }
                if best_pm.is_none_or(|(b, _)| pm.abs() < b.abs()) {
                    best_pm = Some((pm, root));
                }
            }
        }
    }
    Ok(LoopMargins {
        sensitivity_peak,
        complementary_peak,
        gain_margin: upper.map_or(f64::INFINITY, |u| u.0),
        lower_gain_margin: lower,
        phase_crossover_frequency: upper.map(|u| u.1),
        phase_margin_deg: best_pm.map_or(f64::INFINITY, |p| p.0),
        crossover_frequency: best_pm.map(|p| p.1),
        closed_loop_stable,
    })
}

/// Roots of `g` located by sign changes of `key(L(jω))` on the grid and refined by
/// bisection (in log ω) on `g`.
fn sign_changes(
    grid: &[f64],
    values: &[Option<Complex64>],
    key: impl Fn(Complex64) -> f64,
    g: impl Fn(f64) -> Option<f64>,
) -> Vec<f64> {
    let mut roots = Vec::new();
    for k in 0..grid.len() - 1 {
        let (Some(va), Some(vb)) = (values[k], values[k + 1]) else {
            continue;
        };
        let (fa, fb) = (key(va), key(vb));
        if fa == 0.0 {
            roots.push(grid[k]);
            continue;
        }
        if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() || fb == 0.0 {
            continue;
        }
        let (mut a, mut b, mut ga) = (grid[k], grid[k + 1], fa);
        for _ in 0..200 {
            if b - a <= 1e-14 * b {
                break;
            }
            let m = (a * b).sqrt();
            let m = if m > a && m < b { m } else { 0.5 * (a + b) };
            let Some(gm) = g(m) else { break };
            if gm == 0.0 {
                a = m;
                b = m;
                break;
            }
            if gm.signum() == ga.signum() {
                a = m;
                ga = gm;
            } else {
                b = m;
            }
        }
        roots.push(0.5 * (a + b));
    }
    if let (Some(Some(v)), Some(&w)) = (values.last(), grid.last()) {
        if key(*v) == 0.0 {
            roots.push(w);
        }
    }
    roots
}
