//! The input of code generation: a gain, how it was certified, and where it came from.
//!
//! A [`ControllerArtifact`] holds the static state feedback u = K x (K ∈ R^{nu×nx}; for
//! a discrete plant designed through Tustin, K = K_d of docs/method.md §3) with the
//! [`CertificateSummary`] of docs/method.md §4 and the provenance (plant name and SHA-256,
//! generator version, date). [`ControllerArtifact::new`] and
//! [`ControllerArtifact::validate`] refuse anything that cannot be emitted honestly: a
//! malformed K, and a certificate that claims more than its own numbers show.
//!
//! An artifact is also a JSON file (serde): `{"schema_version": 1, "plant_name": ..,
//! "k": [[..], ..], "time": .., "certificate": {..}, ..}`. Non-finite floats follow the
//! `s2c_json` convention (an uncertified design's `gamma_certified` is `"inf"`), K is a
//! nested row array of finite numbers (checked), and reading, by serde or by
//! [`ControllerArtifact::from_json`], runs [`ControllerArtifact::validate`]: invalid JSON
//! is an error, never an artifact. `schema_version` must be [`s2c_json::SCHEMA_VERSION`];
//! a file without it (written before it existed) reads as version 1.
//!
//! # References
//! - docs/method.md (this project) §3 (discrete plants: the Tustin image is certified, the
//!   discrete loop only verified) and §4 (certified level γ_c, recomputed ‖T_zw‖∞ ≤
//!   γ_c (1 + 1e-8); the decay check max Re λ ≤ −α (1 − 1e-6) is a requirement check,
//!   reported in the text rather than enforced here).

use serde::{Deserialize, Serialize};

use crate::error::CodegenError;
use crate::text::clean_name;

/// Relative slack of the certificate check ‖T_zw‖∞ ≤ γ_c (1 + 1e-8) (docs/method.md §4).
pub const HINF_SLACK: f64 = 1e-8;
/// Relative slack of the decay check max Re λ ≤ −α (1 − 1e-6) (docs/method.md §4), reported
/// in the certificate text.
pub const DECAY_SLACK: f64 = 1e-6;

/// Whether the gain acts in continuous time or every `ts` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleTime {
    /// u(t) = K x(t).
    Continuous,
    /// `u[k] = K_d x[k]` with sample time `ts` seconds.
    Discrete {
        /// Sample time in seconds (finite, > 0).
        #[serde(with = "s2c_json::float")]
        ts: f64,
    },
}

/// One closed-loop pole re + i·im.
///
/// For a continuous plant: an eigenvalue of A + B K (s-plane). For a discrete plant: an
/// eigenvalue of A_d + B_d K_d (z-plane).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pole {
    /// Real part.
    #[serde(with = "s2c_json::float")]
    pub re: f64,
    /// Imaginary part.
    #[serde(with = "s2c_json::float")]
    pub im: f64,
}

/// What the synthesis proved and what the checks measured (docs/method.md §3 and §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CertificateSummary {
    /// γ returned by the LMI solver.
    #[serde(with = "s2c_json::float")]
    pub gamma: f64,
    /// γ_c, the level proven by the Cholesky checks (the level a certificate claims).
    #[serde(with = "s2c_json::float")]
    pub gamma_certified: f64,
    /// Independently recomputed ‖T_zw‖∞ (of the continuous Tustin image for a discrete plant).
    #[serde(with = "s2c_json::float")]
    pub hinf_recomputed: f64,
    /// Decay rate α enforced in the LMI (0 if none).
    #[serde(with = "s2c_json::float")]
    pub decay_rate: f64,
    /// max Re λ(A_cl) (of the continuous image for a discrete plant).
    #[serde(with = "s2c_json::float")]
    pub max_re_eig: f64,
    /// λ_max(Ψ) at the returned point.
    #[serde(with = "s2c_json::float")]
    pub psi_max_eig: f64,
    /// λ_min(X) at the returned point.
    #[serde(with = "s2c_json::float")]
    pub x_min_eig: f64,
    /// Every check of docs/method.md §4 passed on the loop that K closes.
    pub certified: bool,
    /// The checks passed on the continuous image (equal to `certified` for a continuous plant).
    pub certified_image: bool,
    /// ρ(A_d + B_d K_d) of the discrete loop (discrete plants only; verified, not certified).
    #[serde(with = "s2c_json::float_opt")]
    pub discrete_spectral_radius: Option<f64>,
    /// Discrete-time ‖T_zw‖∞ of the discrete loop (discrete plants only; verified, not certified).
    #[serde(with = "s2c_json::float_opt")]
    pub discrete_hinf: Option<f64>,
    /// Why the design is not certified, if it is not.
    pub reason: Option<String>,
}

/// A designed controller ready for code generation.
///
/// Serde reads it through [`ControllerArtifact::validate`] (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawArtifact")]
pub struct ControllerArtifact {
    /// The JSON layout version, [`s2c_json::SCHEMA_VERSION`] (set by
    /// [`ControllerArtifact::new`], checked by [`ControllerArtifact::validate`]).
    pub schema_version: u32,
    /// Plant name (sanitised to printable ASCII by [`ControllerArtifact::new`]).
    pub plant_name: String,
    /// [`crate::plant_hash`] of the plant's JSON: 64 lowercase hex digits.
    pub plant_hash: String,
    /// Number of states.
    pub nx: usize,
    /// Number of inputs.
    pub nu: usize,
    /// The gain, nu rows of nx entries, u = K x. For a discrete plant this is K_d.
    pub k: Vec<Vec<f64>>,
    /// Continuous or discrete with its sample time.
    pub time: SampleTime,
    /// The certificate.
    pub certificate: CertificateSummary,
    /// Closed-loop poles (see [`Pole`] for which matrix).
    pub poles: Vec<Pole>,
    /// Version of the generating software, e.g. `s2c 0.1.0`.
    pub generator_version: String,
    /// Date of generation, given by the caller (no clock is read here, so output is
    /// reproducible).
    pub date: String,
    /// Each requirement as judged on this gain (docs/method.md §5a), for the generated
    /// comments; empty when the caller judged none ([`ControllerArtifact::with_requirements`]).
    pub requirements: Vec<RequirementLine>,
}

/// One requirement as judged on the delivered gain: what was asked, measured and
/// certified, and the verdict (`met (certified)`, `met (measured)`, `not met`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementLine {
    /// The requirement's name (`h_infinity_norm`, `settling_time`, ...).
    pub name: String,
    /// True for a lower bound (the decay rate), false for an upper bound.
    pub lower_bound: bool,
    /// The user's target.
    #[serde(with = "s2c_json::float")]
    pub target: f64,
    /// The user's slack.
    #[serde(with = "s2c_json::float")]
    pub slack: f64,
    /// The measured value.
    #[serde(with = "s2c_json::float")]
    pub measured: f64,
    /// The certified bound, if a certificate passed its re-check.
    #[serde(with = "s2c_json::float_opt", default)]
    pub certified_bound: Option<f64>,
    /// The verdict, as the report prints it.
    pub verdict: String,
}

/// The version of a file without `schema_version`: files written before the field existed.
fn legacy_schema_version() -> u32 {
    1
}

/// The serde shape of a [`ControllerArtifact`] before [`ControllerArtifact::validate`].
#[derive(Deserialize)]
struct RawArtifact {
    #[serde(default = "legacy_schema_version")]
    schema_version: u32,
    plant_name: String,
    plant_hash: String,
    nx: usize,
    nu: usize,
    k: Vec<Vec<f64>>,
    time: SampleTime,
    certificate: CertificateSummary,
    poles: Vec<Pole>,
    generator_version: String,
    date: String,
    #[serde(default)]
    requirements: Vec<RequirementLine>,
}

impl TryFrom<RawArtifact> for ControllerArtifact {
    type Error = CodegenError;
    fn try_from(r: RawArtifact) -> Result<Self, CodegenError> {
        let a = ControllerArtifact {
            schema_version: r.schema_version,
            plant_name: r.plant_name,
            plant_hash: r.plant_hash,
            nx: r.nx,
            nu: r.nu,
            k: r.k,
            time: r.time,
            certificate: r.certificate,
            poles: r.poles,
            generator_version: r.generator_version,
            date: r.date,
            requirements: r.requirements,
        };
        a.validate()?;
        Ok(a)
    }
}

/// The shape (nu, nx) of a gain, or why it is not a gain.
pub(crate) fn gain_shape(k: &[Vec<f64>]) -> Result<(usize, usize), CodegenError> {
    let nu = k.len();
    if nu == 0 {
        return Err(CodegenError::EmptyGain {
            what: "no rows (nu = 0)",
        });
    }
    let nx = k[0].len();
    if nx == 0 {
        return Err(CodegenError::EmptyGain {
            what: "no columns (nx = 0)",
        });
    }
    for (row, r) in k.iter().enumerate() {
        if r.len() != nx {
            return Err(CodegenError::RaggedGain {
                row,
                expected: nx,
                found: r.len(),
            });
        }
        for (col, &value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(CodegenError::NonFiniteGain { row, col, value });
            }
        }
    }
    Ok((nu, nx))
}

fn invalid(field: &'static str, reason: impl Into<String>) -> CodegenError {
    CodegenError::InvalidField {
        field,
        reason: reason.into(),
    }
}

fn inconsistent(reason: impl Into<String>) -> CodegenError {
    CodegenError::InconsistentCertificate {
        reason: reason.into(),
    }
}

/// The checks a claimed certificate must pass on its own numbers (docs/method.md §4).
/// Comparisons are written so that a NaN fails them.
fn check_claim(c: &CertificateSummary, what: &str) -> Result<(), CodegenError> {
    if !(c.gamma_certified.is_finite() && c.gamma_certified > 0.0) {
        return Err(inconsistent(format!(
            "{what} is claimed but gamma_certified = {} is not a finite positive level",
            c.gamma_certified
        )));
    }
    let within = c.hinf_recomputed <= c.gamma_certified * (1.0 + HINF_SLACK);
    if !within {
        return Err(inconsistent(format!(
            "{what} is claimed but the recomputed H-infinity norm {} exceeds gamma_certified {} (1 + {HINF_SLACK:e})",
            c.hinf_recomputed, c.gamma_certified
        )));
    }
    let stable = c.max_re_eig < 0.0;
    if !stable {
        return Err(inconsistent(format!(
            "{what} is claimed but max Re lambda = {} is not negative",
            c.max_re_eig
        )));
    }
    let x_pd = c.x_min_eig > 0.0;
    if !x_pd {
        return Err(inconsistent(format!(
            "{what} is claimed but lambda_min(X) = {} is not positive",
            c.x_min_eig
        )));
    }
    Ok(())
}

impl ControllerArtifact {
    /// A checked artifact; nx and nu are taken from the shape of `k`, the plant name is
    /// sanitised (see [`ControllerArtifact::validate`] for every check).
    ///
    /// ```
    /// use s2c_codegen::*;
    /// let cert = CertificateSummary {
    ///     gamma: 1.5, gamma_certified: 1.5015, hinf_recomputed: 1.49, decay_rate: 0.0,
    ///     max_re_eig: -0.5, psi_max_eig: -1e-7, x_min_eig: 0.2, certified: true,
    ///     certified_image: true, discrete_spectral_radius: None, discrete_hinf: None,
    ///     reason: None,
    /// };
    /// let a = ControllerArtifact::new("demo", &plant_hash(b"{}"), vec![vec![-1.0, -2.0]],
    ///     SampleTime::Continuous, cert, vec![Pole { re: -0.5, im: 0.0 }],
    ///     "s2c 0.1.0", "2026-12-14")?;
    /// assert_eq!((a.nu, a.nx), (1, 2));
    /// let ragged = ControllerArtifact::new("demo", &plant_hash(b"{}"),
    ///     vec![vec![1.0, 2.0], vec![3.0]], SampleTime::Continuous, a.certificate.clone(),
    ///     vec![], "s2c 0.1.0", "2026-12-14");
    /// assert!(matches!(ragged, Err(CodegenError::RaggedGain { row: 1, .. })));
    /// # Ok::<(), CodegenError>(())
    /// ```
    // One argument per field of the artifact: a builder would add nothing but ceremony.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        plant_name: &str,
        plant_hash: &str,
        k: Vec<Vec<f64>>,
        time: SampleTime,
        certificate: CertificateSummary,
        poles: Vec<Pole>,
        generator_version: &str,
        date: &str,
    ) -> Result<Self, CodegenError> {
        let (nu, nx) = gain_shape(&k)?;
        let a = Self {
            schema_version: s2c_json::SCHEMA_VERSION,
            plant_name: clean_name(plant_name),
            plant_hash: plant_hash.trim().to_ascii_lowercase(),
            nx,
            nu,
            k,
            time,
            certificate,
            poles,
            generator_version: clean_name(generator_version),
            date: clean_name(date),
            requirements: Vec::new(),
        };
        a.validate()?;
        Ok(a)
    }

    /// The artifact with its requirement verdicts, printed in the generated comments.
    #[must_use]
    pub fn with_requirements(mut self, requirements: Vec<RequirementLine>) -> Self {
        self.requirements = requirements;
        self
    }

    /// Parse an artifact from JSON and [`validate`](Self::validate) it.
    ///
    /// # Errors
    /// [`CodegenError::Json`] for text that is not an artifact's JSON; otherwise the typed
    /// error of [`ControllerArtifact::validate`] (serde's `Deserialize` gives the same
    /// checks with the error as text).
    pub fn from_json(json: &str) -> Result<Self, CodegenError> {
        let raw: RawArtifact = serde_json::from_str(json)?;
        Self::try_from(raw)
    }

    /// The artifact as pretty JSON (the layout of the module docs).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an artifact always serialises")
    }

    /// Check everything emission relies on (also run by [`crate::emit()`], since the fields
    /// are public):
    /// - `schema_version` is [`s2c_json::SCHEMA_VERSION`];
    /// - K is nonempty, rectangular and finite, and `nx`, `nu` match it;
    /// - the plant name, version and date are nonempty after sanitising; the hash is 64
    ///   hex digits; a discrete sample time is finite and positive; poles are finite;
    /// - a claimed certificate passes its own checks (γ_c finite, ‖T_zw‖∞ ≤ γ_c (1 + 1e-8),
    ///   max Re λ < 0, λ_min(X) > 0);
    /// - a discrete design carries ρ and the discrete H∞ norm, and is not `certified`
    ///   (through Tustin only the image can be, docs/method.md §3); a continuous one carries
    ///   neither and has `certified_image == certified`.
    pub fn validate(&self) -> Result<(), CodegenError> {
        if self.schema_version != s2c_json::SCHEMA_VERSION {
            return Err(CodegenError::UnsupportedSchemaVersion {
                found: self.schema_version,
                supported: s2c_json::SCHEMA_VERSION,
            });
        }
        let (nu, nx) = gain_shape(&self.k)?;
        if self.nx != nx {
            return Err(CodegenError::DimensionMismatch {
                field: "nx",
                expected: nx,
                found: self.nx,
            });
        }
        if self.nu != nu {
            return Err(CodegenError::DimensionMismatch {
                field: "nu",
                expected: nu,
                found: self.nu,
            });
        }
        if clean_name(&self.plant_name).is_empty() {
            return Err(invalid("plant_name", "empty"));
        }
        if clean_name(&self.generator_version).is_empty() {
            return Err(invalid("generator_version", "empty"));
        }
        if clean_name(&self.date).is_empty() {
            return Err(invalid("date", "empty"));
        }
        let h = &self.plant_hash;
        if h.len() != 64 || !h.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(invalid(
                "plant_hash",
                format!(
                    "expected 64 hex digits (SHA-256, see plant_hash), got `{}`",
                    clean_name(h)
                ),
            ));
        }
        for (i, p) in self.poles.iter().enumerate() {
            if !(p.re.is_finite() && p.im.is_finite()) {
                return Err(invalid(
                    "poles",
                    format!("pole {i} = {} + {}i is not finite", p.re, p.im),
                ));
            }
        }
        let c = &self.certificate;
        if !(c.decay_rate.is_finite() && c.decay_rate >= 0.0) {
            return Err(invalid(
                "certificate.decay_rate",
                format!("{} is not a finite rate >= 0", c.decay_rate),
            ));
        }
        match self.time {
            SampleTime::Continuous => {
                if c.discrete_spectral_radius.is_some() || c.discrete_hinf.is_some() {
                    return Err(inconsistent(
                        "a continuous-time design carries discrete-loop numbers",
                    ));
                }
                if c.certified != c.certified_image {
                    return Err(inconsistent(
                        "for a continuous-time design certified and certified_image must agree",
                    ));
                }
                if c.certified {
                    check_claim(c, "certification")?;
                }
            }
            SampleTime::Discrete { ts } => {
                if !(ts.is_finite() && ts > 0.0) {
                    return Err(invalid(
                        "time.ts",
                        format!("sample time {ts} is not finite and positive"),
                    ));
                }
                let rho = c.discrete_spectral_radius.ok_or_else(|| {
                    invalid(
                        "certificate.discrete_spectral_radius",
                        "missing for a discrete-time design",
                    )
                })?;
                if !(rho.is_finite() && rho >= 0.0) {
                    return Err(invalid(
                        "certificate.discrete_spectral_radius",
                        format!("{rho} is not a finite radius >= 0"),
                    ));
                }
                let hd = c.discrete_hinf.ok_or_else(|| {
                    invalid(
                        "certificate.discrete_hinf",
                        "missing for a discrete-time design",
                    )
                })?;
                if hd.is_nan() || hd < 0.0 {
                    return Err(invalid(
                        "certificate.discrete_hinf",
                        format!("{hd} is not a norm"),
                    ));
                }
                // `certified` for a discrete plant means native synthesis (docs/method.md
                // section 5b): the LMI and the recomputed norm are the discrete loop's own.
                if c.certified {
                    check_claim(c, "certification of the discrete loop (native synthesis)")?;
                    if hd > c.gamma_certified * (1.0 + HINF_SLACK) {
                        return Err(inconsistent(format!(
                            "the discrete loop is claimed certified but its H-infinity norm {hd} exceeds gamma_certified {}",
                            c.gamma_certified
                        )));
                    }
                } else if c.certified_image {
                    check_claim(c, "certification of the Tustin image")?;
                }
            }
        }
        Ok(())
    }

    /// u = K x for this artifact's gain, summed in index order as the emitted code does.
    ///
    /// Returns `None` when `x.len() != nx`.
    pub fn control(&self, x: &[f64]) -> Option<Vec<f64>> {
        if x.len() != self.nx {
            return None;
        }
        Some(
            self.k
                .iter()
                .map(|row| {
                    let mut acc = 0.0;
                    for (kij, xj) in row.iter().zip(x) {
                        acc += kij * xj;
                    }
                    acc
                })
                .collect(),
        )
    }
}
