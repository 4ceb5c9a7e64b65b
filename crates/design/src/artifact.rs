//! From a design to the input of [`s2c_codegen`]: the delivered gain (K, or K_d for a
//! discrete plant), its certificate and poles.
//!
//! Two doors lead to the same artifact: [`controller_artifact`] takes the report of a
//! [`crate::Designer`] run, [`artifact_from_design`] a stand-alone synthesis (such as
//! `s2c synth`) and its [`verify_design`](crate::verify_design) report. Both claim a
//! decay rate only when the decay region's re-check passed
//! ([`VerificationReport::certified_decay_rate`]), and a certified level only when the
//! certificate check passed (docs/method.md §3–§4).
//!
//! ```
//! let report = s2c_design::Designer::builder()
//!     .compleib("NN4")
//!     .requirements_text("H-infinity norm below 2.5")
//!     .build()?
//!     .run()?;
//! let artifact = s2c_design::controller_artifact(&report, "2026-12-14")?;
//! let files = s2c_codegen::emit(&artifact, s2c_codegen::Language::C)?;
//! assert!(files.iter().any(|f| f.name.ends_with(".h")));
//! # Ok::<(), s2c_design::DesignError>(())
//! ```
//!
//! # References
//! - docs/method.md §3 (what a discrete design may claim) and §4 (the certificate).

use s2c_codegen::{CertificateSummary, ControllerArtifact, Pole, SampleTime};
use s2c_lmi::StateFeedbackDesign;
use s2c_lti::Plant;

use crate::designer::closed_loop_poles;
use crate::error::{DesignError, Result};
use crate::report::{ControllerGain, DesignReport};
use crate::verification::VerificationReport;

/// The artifact of the report's delivered design, dated `date` (the caller's clock, so
/// that generation itself is reproducible).
///
/// # Errors
/// [`DesignError::NoController`] when the report has no design;
/// [`DesignError::Codegen`] when the artifact does not validate.
pub fn controller_artifact(report: &DesignReport, date: &str) -> Result<ControllerArtifact> {
    let (Some(c), Some(v)) = (&report.controller, &report.verification) else {
        return Err(DesignError::NoController(report.outcome_reason.to_string()));
    };
    let requirements = report
        .requirements_met
        .iter()
        .map(|q| s2c_codegen::RequirementLine {
            name: q.requirement.name().to_string(),
            lower_bound: q.requirement.is_lower_bound(),
            target: q.target,
            slack: q.slack,
            measured: q.measured,
            certified_bound: q.certified_bound,
            verdict: q.verdict.to_string(),
        })
        .collect();
    Ok(build(
        &report.plant.name,
        &report.plant.hash,
        c,
        v,
        report.poles.clone(),
        &report.version,
        date,
    )?
    .with_requirements(requirements))
}

/// The artifact of a stand-alone design on `plant` and its verification, dated `date`.
///
/// ```
/// let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
/// let d = s2c_lmi::hinf_state_feedback(&nn4, &Default::default())?.into_design().unwrap();
/// let v = s2c_design::verify_design(&nn4, &d, &Default::default())?;
/// let a = s2c_design::artifact_from_design(&nn4, &d, &v, "2026-12-17")?;
/// assert!(a.certificate.certified);
/// # Ok::<(), s2c_design::DesignError>(())
/// ```
///
/// # Errors
/// [`DesignError::Lti`] when the poles cannot be computed, [`DesignError::Codegen`] when
/// the artifact does not validate (for example a verification of another plant).
pub fn artifact_from_design(
    plant: &Plant,
    design: &StateFeedbackDesign,
    verification: &VerificationReport,
    date: &str,
) -> Result<ControllerArtifact> {
    let poles = closed_loop_poles(plant, design)?;
    build(
        plant.name(),
        &s2c_codegen::plant_hash(plant.to_json_string().as_bytes()),
        &ControllerGain::of(design),
        verification,
        poles,
        env!("CARGO_PKG_VERSION"),
        date,
    )
}

fn build(
    plant_name: &str,
    plant_hash: &str,
    c: &ControllerGain,
    v: &VerificationReport,
    poles: Vec<Pole>,
    version: &str,
    date: &str,
) -> Result<ControllerArtifact> {
    let (k, time) = match (&c.k_d, c.sample_time) {
        (Some(kd), Some(ts)) => (kd.clone(), SampleTime::Discrete { ts }),
        _ => (c.k.clone(), SampleTime::Continuous),
    };
    let cert = &v.certificate;
    let summary = CertificateSummary {
        gamma: v.gamma,
        // Without a passed re-check there is no certified level; codegen then prints
        // the design as not certified.
        gamma_certified: v.gamma_certified.unwrap_or(f64::INFINITY),
        hinf_recomputed: v.hinf_tzw,
        decay_rate: v.certified_decay_rate.unwrap_or(0.0),
        max_re_eig: v.max_re_eig,
        psi_max_eig: cert.psi_max_eig,
        x_min_eig: cert.x_min_eig,
        certified: v.certified,
        certified_image: v.certified_image,
        discrete_spectral_radius: v.discrete.as_ref().map(|d| d.spectral_radius),
        discrete_hinf: v.discrete.as_ref().map(|d| d.hinf_tzw),
        reason: cert.reason.clone(),
    };
    Ok(ControllerArtifact::new(
        plant_name,
        plant_hash,
        k,
        time,
        summary,
        poles,
        &format!("s2c {version}"),
        date,
    )?)
}
