//! Verification of a synthesised design (the Tester's report, docs/method.md §3–§4).
//!
//! This is the one place where the LMI crate and the verification crate meet: `s2c-verify`
//! computes norms and simulations of any loop and does not depend on `s2c-lmi`.
//!
//! For `u = K x` on the plant the LMI was solved on (the plant itself, or the Tustin
//! image of a discrete plant):
//!
//! ```text
//! A_cl = A + B K,   T_zw = (A_cl, B1, C1 + D12 K, D11),   H_cl = (A_cl, B1, C1, 0)
//! stable ⇔ max Re λ(A_cl) < 0,   certified ⇔ LMI re-check ∧ ‖T_zw‖∞ ≤ γ_c (1 + 1e-8)
//! ```
//!
//! with ‖T_zw‖∞ recomputed by the Hamiltonian method of [`s2c_verify::hinf_norm`], independent of
//! the solver. A discrete plant designed through Tustin is also checked on the loop that
//! `K_d` closes, `x[k+1] = (A_d + B_d K_d) x[k]`: its spectral radius ρ, its discrete H∞
//! norm ("verified, not LMI-certified"), its Monte Carlo metrics and its decay rate
//! −ln ρ / T. There `certified` is always false and `certified_image` carries the
//! continuous certificate (docs/method.md §3).
//!
//! # References
//! - docs/method.md §3–§4 of this project.

use s2c_adapt::CertifiedBounds;
use s2c_lmi::{
    analysis::settling_time_bound, check_certificate, decay_certificate, hinf_certificate,
    min_envelope, settling_envelope, AnalysisOptions, Certificate, DecayCertificate, Envelope,
    HinfCertificate, StateFeedbackDesign,
};
use s2c_lti::{Plant, TimeDomain};
use s2c_verify::{
    h2_norm, hinf_norm, monte_carlo, HinfNormOptions, MonteCarloOptions, MonteCarloReport,
};
use serde::{Deserialize, Serialize};

use crate::error::Result;

/// Options of [`verify_design`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VerifyOptions {
    /// H∞ norm options.
    pub hinf: HinfNormOptions,
    /// Monte Carlo options (horizon 20 s, dt 0.01 s, 50 trials, seed 42).
    pub monte_carlo: MonteCarloOptions,
    /// A settling-time requirement T_req: extends the horizon to max(horizon, 2.5 T_req).
    #[serde(with = "s2c_json::float_opt")]
    pub settling_requirement: Option<f64>,
}

/// The discrete plant's own loop, for designs made through Tustin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct DiscreteLoopReport {
    /// Sample time.
    #[serde(with = "s2c_json::float")]
    pub ts: f64,
    /// ρ(A_d + B_d K_d).
    #[serde(with = "s2c_json::float")]
    pub spectral_radius: f64,
    /// ρ < 1.
    pub stable: bool,
    /// Discrete-time ‖T_zw‖∞ of (A_d + B_d K_d, B1_d, C1_d + D12_d K_d, D11_d):
    /// verified, not LMI-certified.
    #[serde(with = "s2c_json::float")]
    pub hinf_tzw: f64,
    /// Discrete-time ‖H_cl‖∞ of (A_d + B_d K_d, B1_d, C1_d, 0).
    #[serde(with = "s2c_json::float")]
    pub hinf_disturbance: f64,
    /// Decay rate −ln ρ / T.
    #[serde(with = "s2c_json::float")]
    pub decay_rate: f64,
    /// Monte Carlo on the discrete loop (dt = T).
    pub monte_carlo: MonteCarloReport,
}

/// What [`verify_design`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct VerificationReport {
    /// Version of the JSON layout ([`s2c_json::SCHEMA_VERSION`]).
    #[serde(default = "crate::report::schema_version")]
    pub schema_version: u32,
    /// The loop on the synthesis plant is stable.
    pub stable: bool,
    /// max Re λ(A + B K) on the synthesis plant.
    #[serde(with = "s2c_json::float")]
    pub max_re_eig: f64,
    /// Decay rate −max Re λ.
    #[serde(with = "s2c_json::float")]
    pub decay_rate: f64,
    /// γ of the design (the LMI's).
    #[serde(with = "s2c_json::float")]
    pub gamma: f64,
    /// Recomputed ‖T_zw‖∞.
    #[serde(with = "s2c_json::float")]
    pub hinf_tzw: f64,
    /// Frequency of the peak (rad/s; may be ∞).
    #[serde(with = "s2c_json::float")]
    pub hinf_peak_frequency: f64,
    /// The paper's disturbance-rejection metric ‖C1 (sI − A_cl)⁻¹ B1‖∞.
    #[serde(with = "s2c_json::float")]
    pub hinf_disturbance: f64,
    /// ‖T_zw‖₂ (∞ when D11 ≠ 0).
    #[serde(with = "s2c_json::float")]
    pub h2: f64,
    /// Monte Carlo settling and overshoot on the synthesis plant's loop.
    pub monte_carlo: MonteCarloReport,
    /// The LMI re-check, completed with the recomputed norm.
    pub certificate: Certificate,
    /// The decay rate α the LMI certifies for the synthesis plant's loop: the α of the
    /// design's decay region when that region's re-check passed (every pole then has
    /// Re λ ≤ −α), else `None` (nothing beyond stability is certified about decay).
    #[serde(default, with = "s2c_json::float_opt")]
    pub certified_decay_rate: Option<f64>,
    /// The certified level γ_c, if the re-check passed.
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_certified: Option<f64>,
    /// The LMI and the norm certify the synthesis plant (for a discrete plant: its image).
    pub certified_image: bool,
    /// The design is certified for the plant the user gave.
    pub certified: bool,
    /// The discrete plant's own loop, for designs made through Tustin.
    pub discrete: Option<DiscreteLoopReport>,
    /// What is certified about the delivered loop, requirement by requirement
    /// (docs/method.md §5a): from the synthesis certificate ([`certified_bounds`]) and,
    /// once [`certify_gain`] has run, the tighter of it and the fixed-gain certificates.
    #[serde(default)]
    pub bounds: CertifiedBounds,
    /// The certificates for the gain itself (analysis BRL, Lyapunov decay, envelopes);
    /// `None` until [`certify_gain`] runs (the loop runs it on the delivered design).
    #[serde(default)]
    pub gain_certificates: Option<GainCertificates>,
}

/// Certificates for one fixed gain K on the loop it delivers (the discrete loop of K_d
/// for a discrete plant), docs/method.md §5a:
///
/// ```text
/// H∞        ‖T_zw‖∞ ≤ γ_a          analysis BRL in X alone, re-checked by Cholesky
/// decay     Re λ(A_cl) < −α_c       P ≻ 0, (A_cl + α_c I)ᵀP + P(A_cl + α_c I) ≺ 0
/// overshoot ≤ √κ*(0) − 1            the smallest envelope κ at α = 0
/// settling  ≤ (ln 50 + ½ ln κ*(α))/α, minimised over α, on the Monte Carlo grid
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct GainCertificates {
    /// The analysis BRL certificate (level γ_a).
    pub hinf: HinfCertificate,
    /// The Lyapunov decay certificate, at α_c = 0.999 × the loop's decay rate (0.99 × when
    /// that fails).
    pub decay: DecayCertificate,
    /// The envelope at α = 0 (overshoot bound).
    pub overshoot: Envelope,
    /// The settling-optimal envelope.
    pub settling: Envelope,
}

/// Computes the [`GainCertificates`] of a verified design and tightens its `bounds` with
/// them (each bound is the better of the synthesis one and the fixed-gain one; both are
/// valid certificates for the same K).
///
/// # Errors
/// [`crate::DesignError::Lmi`] for malformed data (a non-finite loop); a certificate that
/// cannot be found is reported absent, never as an error.
pub fn certify_gain(
    plant: &Plant,
    design: &StateFeedbackDesign,
    report: &mut VerificationReport,
    opts: &AnalysisOptions,
) -> Result<()> {
    let (cl, hinf, decay, dt) = match (&design.discrete, &report.discrete) {
        (Some(g), Some(d)) => (
            plant.closed_loop(g.k_d.as_ref())?,
            d.hinf_tzw,
            d.decay_rate,
            d.monte_carlo.dt,
        ),
        _ => (
            design.synthesis_plant.closed_loop(design.k.as_ref())?,
            report.hinf_tzw,
            report.decay_rate,
            report.monte_carlo.dt,
        ),
    };
    let hint = hinf.is_finite().then_some(hinf);
    let hinf_cert = hinf_certificate(&cl, hint, opts)?;
    let (decay_cert, overshoot, settling, mut fixed) =
        fixed_loop_certificates(&cl, decay, dt, opts)?;
    fixed.hinf = hinf_cert.gamma_a;
    let b = &mut report.bounds;
    let lower = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    let higher = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    };
    b.hinf = lower(b.hinf, fixed.hinf);
    b.decay_rate = higher(b.decay_rate, fixed.decay_rate);
    b.overshoot = lower(b.overshoot, fixed.overshoot);
    b.settling_time = lower(b.settling_time, fixed.settling_time);
    report.gain_certificates = Some(GainCertificates {
        hinf: hinf_cert,
        decay: decay_cert,
        overshoot,
        settling,
    });
    Ok(())
}

/// The fixed-loop certificates of decay, overshoot and settling for the loop `cl` whose
/// measured decay rate is `decay` (docs/method.md §5a): the Lyapunov decay certificate at
/// 0.999 × the rate (0.99 × when that fails), the envelope at α = 0 and the
/// settling-optimal envelope on the Monte Carlo grid `dt`, with the bounds they give
/// (`hinf` left for the caller's analysis level).
pub(crate) fn fixed_loop_certificates(
    cl: &s2c_lti::StateSpace,
    decay: f64,
    dt: f64,
    opts: &AnalysisOptions,
) -> Result<(DecayCertificate, Envelope, Envelope, CertifiedBounds)> {
    let (a, time) = (cl.a(), cl.time());
    let rate = if decay.is_finite() && decay > 0.0 {
        decay
    } else {
        0.0
    };
    let mut decay_cert = decay_certificate(a, time, 0.999 * rate, opts)?;
    if !decay_cert.certified && rate > 0.0 {
        decay_cert = decay_certificate(a, time, 0.99 * rate, opts)?;
    }
    let overshoot = min_envelope(a, time, 0.0, opts)?;
    let settling = settling_envelope(a, time, opts)?;
    let bounds = CertifiedBounds {
        hinf: None,
        decay_rate: (decay_cert.certified && rate > 0.0).then_some(decay_cert.alpha),
        overshoot: overshoot.overshoot_bound(),
        settling_time: settling.settling_bound(Some(dt)),
    };
    Ok((decay_cert, overshoot, settling, bounds))
}

/// The certified bounds of a verified design's loop (the discrete loop for a discrete
/// plant), from the certificates that passed their re-check:
///
/// ```text
/// H∞        ‖T_zw‖∞ ≤ γ_c                                  synthesis LMI at (X, Y)
/// decay     Re λ ≤ −α                                      its decay region
/// overshoot max ‖x(t)‖/‖x(0)‖ − 1 ≤ √κ − 1,  κ = cond(X)   V = xᵀX⁻¹x never increases
/// settling  T_s ≤ ⌈(ln 50 + ½ ln κ)/α / dt⌉ dt              ‖x(t)‖ ≤ √κ e^(−αt) ‖x(0)‖
/// ```
///
/// The settling bound is rounded up to the Monte Carlo grid dt, because the measured
/// settling time is a sample time (docs/method.md §4): every sample at or after the
/// bound is inside the 2 % band, so no trial can measure more. A discrete plant designed
/// through Tustin (`tustin_image`) has none of these for its own loop (the certificate
/// covers the image); one synthesised natively has all of them, with t = k T.
pub fn certified_bounds(
    certificate: &Certificate,
    certified_decay_rate: Option<f64>,
    tustin_image: bool,
    dt: f64,
) -> CertifiedBounds {
    if tustin_image || !certificate.certified {
        return CertifiedBounds::default();
    }
    let kappa = (certificate.lmi_checks_passed && certificate.x_min_eig > 0.0)
        .then(|| certificate.x_max_eig / certificate.x_min_eig);
    CertifiedBounds {
        hinf: certificate.gamma_certified,
        decay_rate: certified_decay_rate,
        overshoot: certificate.overshoot_bound(),
        settling_time: match (kappa, certified_decay_rate) {
            (Some(k), Some(a)) => settling_time_bound(k, a, Some(dt)),
            _ => None,
        },
    }
}

/// Verifies a design: stability, the certificate with an independent H∞ norm, the
/// paper's disturbance metric, H2 and Monte Carlo (module docs).
///
/// ```
/// let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
/// let d = s2c_lmi::hinf_state_feedback(&nn4, &Default::default()).unwrap().into_design().unwrap();
/// let r = s2c_design::verify_design(&nn4, &d, &Default::default()).unwrap();
/// assert!(r.certified && r.stable);
/// ```
pub fn verify_design(
    plant: &Plant,
    design: &StateFeedbackDesign,
    opts: &VerifyOptions,
) -> Result<VerificationReport> {
    let sp = &design.synthesis_plant;
    let k = design.k.as_ref();
    let cl = sp.closed_loop(k)?;
    let native = design.is_native_discrete();
    // A native discrete loop is measured in its own time domain; its "max Re λ" is the
    // continuous equivalent ln ρ / T, so that stability and decay read as for the rest.
    let max_re_eig = if native {
        -cl.decay_rate()?
    } else {
        cl.spectral_abscissa()?
    };
    let hinf = hinf_norm(&cl, &opts.hinf)?;
    let dist = hinf_norm(&sp.disturbance_channel(k)?, &opts.hinf)?;
    let h2 = h2_norm(&cl)?;
    let mc_opts = match opts.settling_requirement {
        Some(t) => opts.monte_carlo.extended_for_settling(t)?,
        None => opts.monte_carlo,
    };
    let monte_carlo_report = monte_carlo(&cl, &mc_opts)?;
    // Only the Tustin path certifies an image instead of the loop itself.
    let tustin_image = design.is_tustin_image();
    let certificate = check_certificate(design)?.with_hinf_norm(hinf.value, tustin_image);

    let discrete = match (plant.time(), &design.discrete) {
        (TimeDomain::Discrete { ts }, Some(_)) if native => Some(DiscreteLoopReport {
            ts,
            spectral_radius: cl.spectral_radius()?,
            stable: max_re_eig < 0.0,
            hinf_tzw: hinf.value,
            hinf_disturbance: dist.value,
            decay_rate: -max_re_eig,
            monte_carlo: monte_carlo_report.clone(),
        }),
        (TimeDomain::Discrete { ts }, Some(dg)) => {
            let dcl = plant.closed_loop(dg.k_d.as_ref())?;
            let rho = dcl.spectral_radius()?;
            Some(DiscreteLoopReport {
                ts,
                spectral_radius: rho,
                stable: rho < 1.0,
                hinf_tzw: hinf_norm(&dcl, &opts.hinf)?.value,
                hinf_disturbance: hinf_norm(
                    &plant.disturbance_channel(dg.k_d.as_ref())?,
                    &opts.hinf,
                )?
                .value,
                decay_rate: dcl.decay_rate()?,
                monte_carlo: monte_carlo(&dcl, &mc_opts)?,
            })
        }
        _ => None,
    };
    let certified_decay_rate = match (design.decay_rate, certificate.decay_max_eig) {
        (Some(alpha), Some(m)) if m < 0.0 && certificate.lmi_checks_passed => Some(alpha),
        _ => None,
    };
    let bounds = certified_bounds(
        &certificate,
        certified_decay_rate,
        tustin_image,
        monte_carlo_report.dt,
    );
    Ok(VerificationReport {
        schema_version: s2c_json::SCHEMA_VERSION,
        bounds,
        gain_certificates: None,
        certified_decay_rate,
        stable: max_re_eig < 0.0,
        max_re_eig,
        decay_rate: -max_re_eig,
        gamma: design.gamma,
        hinf_tzw: hinf.value,
        hinf_peak_frequency: hinf.peak_frequency,
        hinf_disturbance: dist.value,
        h2,
        monte_carlo: monte_carlo_report,
        gamma_certified: certificate.gamma_certified,
        certified_image: certificate.certified_image,
        certified: certificate.certified,
        certificate,
        discrete,
    })
}
