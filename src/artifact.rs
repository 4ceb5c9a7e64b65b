//! From a [`DesignReport`] to the input of [`s2c_codegen`]: the delivered gain (K, or
//! K_d for a discrete plant), its certificate and poles.
//!
//! ```
//! let report = s2c::Designer::builder()
//!     .compleib("NN4")
//!     .requirements_text("H-infinity norm below 2.5")
//!     .build()?
//!     .run()?;
//! let artifact = s2c::controller_artifact(&report, "2026-12-14")?;
//! let files = s2c::codegen::emit(&artifact, s2c::codegen::Language::C)?;
//! assert!(files.iter().any(|f| f.name.ends_with(".h")));
//! # Ok::<(), s2c::DesignError>(())
//! ```
//!
//! # References
//! - method.md §3 (what a discrete design may claim) and §4 (the certificate).

use s2c_codegen::{CertificateSummary, ControllerArtifact, Pole, SampleTime};

use crate::error::{DesignError, Result};
use crate::report::DesignReport;

/// The artifact of the report's delivered design, dated `date` (the caller's clock, so
/// that generation itself is reproducible).
///
/// # Errors
/// [`DesignError::NoController`] when the report has no design;
/// [`DesignError::Codegen`] when the artifact does not validate.
pub fn controller_artifact(report: &DesignReport, date: &str) -> Result<ControllerArtifact> {
    let (Some(c), Some(v)) = (&report.controller, &report.verification) else {
        return Err(DesignError::NoController(report.outcome_reason.clone()));
    };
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
        decay_rate: certified_decay_rate(report),
        max_re_eig: v.max_re_eig,
        psi_max_eig: cert.psi_max_eig,
        x_min_eig: cert.x_min_eig,
        certified: v.certified,
        certified_image: v.certified_image,
        discrete_spectral_radius: v.discrete.as_ref().map(|d| d.spectral_radius),
        discrete_hinf: v.discrete.as_ref().map(|d| d.hinf_tzw),
        reason: cert.reason.clone(),
    };
    let poles = report
        .poles
        .iter()
        .map(|p| Pole { re: p.re, im: p.im })
        .collect();
    Ok(ControllerArtifact::new(
        &report.plant.name,
        &report.plant.hash,
        k,
        time,
        summary,
        poles,
        &format!("s2c {}", report.version),
        date,
    )?)
}

/// The α of the LMI's decay region when the re-check of that region passed, else 0
/// (nothing is certified about decay beyond stability).
fn certified_decay_rate(report: &DesignReport) -> f64 {
    let Some(v) = &report.verification else {
        return 0.0;
    };
    let alpha = report
        .chosen_iteration
        .and_then(|i| report.iterations.iter().find(|r| r.iteration == i))
        .map_or(0.0, |r| r.targets.alpha);
    match v.certificate.decay_max_eig {
        Some(m) if m < 0.0 && v.certificate.lmi_checks_passed => alpha,
        _ => 0.0,
    }
}
