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

use s2c_lmi::{check_certificate, Certificate, StateFeedbackDesign};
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
    let max_re_eig = cl.spectral_abscissa()?;
    let hinf = hinf_norm(&cl, &opts.hinf)?;
    let dist = hinf_norm(&sp.disturbance_channel(k)?, &opts.hinf)?;
    let h2 = h2_norm(&cl)?;
    let mc_opts = match opts.settling_requirement {
        Some(t) => opts.monte_carlo.extended_for_settling(t)?,
        None => opts.monte_carlo,
    };
    let monte_carlo_report = monte_carlo(&cl, &mc_opts)?;
    let discrete_plant = matches!(plant.time(), TimeDomain::Discrete { .. });
    let certificate = check_certificate(design)?.with_hinf_norm(hinf.value, discrete_plant);

    let discrete = match (plant.time(), &design.discrete) {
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
    Ok(VerificationReport {
        schema_version: s2c_json::SCHEMA_VERSION,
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
