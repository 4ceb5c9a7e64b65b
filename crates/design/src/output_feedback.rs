//! Verification of a dynamic output-feedback design (docs/method.md §5c): the Tester's
//! report on the closed loop of plant and controller.
//!
//! For a controller `K = (A_k, B_k, C_k, D_k)` from y to u the loop w → z has the state
//! `(x, x_k)` of order 2 n_x ([`s2c_lti::Plant::output_feedback_loop`]). The design is
//!
//! ```text
//! certified ⇔ stable ∧ γ_a exists ∧ ‖T_zw‖∞ ≤ γ_a (1 + 1e-6)
//! ```
//!
//! where γ_a is the analysis bounded-real level of that fixed loop, re-checked by
//! Cholesky ([`s2c_lmi::check_output_feedback`]: the synthesis's own closed-loop
//! Lyapunov matrix, or the analysis SDP), and ‖T_zw‖∞ is recomputed by the Hamiltonian
//! method of [`s2c_verify::hinf_norm`], independent of both. The Monte Carlo transients
//! start the plant at random unit states and the controller at `x_k = 0`, and measure
//! ‖x‖, the plant's state.
//!
//! # References
//! - docs/method.md §4 (verification) and §5c (output feedback) of this project.

use s2c_lmi::{check_output_feedback, AnalysisOptions, OutputFeedbackDesign};
use s2c_lti::Plant;
use s2c_verify::{hinf_norm, monte_carlo, MonteCarloReport};
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::verification::VerifyOptions;

/// The relative tolerance of `‖T_zw‖∞ ≤ γ_a (1 + tol)` in [`OutputFeedbackReport::certified`].
pub const OUTPUT_FEEDBACK_CERT_TOL: f64 = 1e-6;

/// A controller's four matrices, row by row, and its time domain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerMatrices {
    /// `A_k`, n_k × n_k.
    #[serde(rename = "A_k")]
    pub a_k: Vec<Vec<f64>>,
    /// `B_k`, n_k × n_y.
    #[serde(rename = "B_k")]
    pub b_k: Vec<Vec<f64>>,
    /// `C_k`, n_u × n_k.
    #[serde(rename = "C_k")]
    pub c_k: Vec<Vec<f64>>,
    /// `D_k`, n_u × n_y.
    #[serde(rename = "D_k")]
    pub d_k: Vec<Vec<f64>>,
    /// The controller's time domain (the plant's).
    pub time: s2c_lti::TimeDomain,
}

impl ControllerMatrices {
    /// The matrices of `k`.
    pub fn of(k: &s2c_lti::StateSpace) -> Self {
        Self {
            a_k: rows(k.a()),
            b_k: rows(k.b()),
            c_k: rows(k.c()),
            d_k: rows(k.d()),
            time: k.time(),
        }
    }

    /// The controller as a checked [`s2c_lti::StateSpace`]: ragged rows, wrong shapes and
    /// non-finite entries are errors naming the matrix.
    pub fn to_state_space(&self) -> Result<s2c_lti::StateSpace> {
        let a = matrix("A_k", &self.a_k, None)?;
        let n = a.nrows();
        let b = matrix("B_k", &self.b_k, None)?;
        let c = matrix("C_k", &self.c_k, Some(n))?;
        let d = matrix("D_k", &self.d_k, Some(b.ncols()))?;
        Ok(s2c_lti::StateSpace::new(a, b, c, d, self.time)?)
    }
}

/// A row-major matrix with every row of one length (`cols` when the shape fixes it).
fn matrix(
    name: &'static str,
    r: &[Vec<f64>],
    cols: Option<usize>,
) -> std::result::Result<faer::Mat<f64>, s2c_lti::LtiError> {
    let width = cols.unwrap_or_else(|| r.first().map_or(0, Vec::len));
    for (i, row) in r.iter().enumerate() {
        if row.len() != width {
            return Err(s2c_lti::LtiError::RaggedRow {
                matrix: name.to_string(),
                row: i,
                expected: width,
                actual: row.len(),
            });
        }
    }
    Ok(faer::Mat::from_fn(r.len(), width, |i, j| r[i][j]))
}

fn rows(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// What [`verify_output_feedback`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct OutputFeedbackReport {
    /// The JSON schema version (`s2c_json::SCHEMA_VERSION`).
    pub schema_version: u32,
    /// The controller.
    pub controller: ControllerMatrices,
    /// The level of the LMI point the controller was built from.
    #[serde(with = "s2c_json::float")]
    pub gamma: f64,
    /// The least γ of the synthesis's first solve.
    #[serde(with = "s2c_json::float")]
    pub gamma_solver: f64,
    /// The certified level γ_a of the closed loop (`None`: no certificate).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_a: Option<f64>,
    /// ‖T_zw‖∞ of the closed loop, recomputed (Hamiltonian).
    #[serde(with = "s2c_json::float")]
    pub hinf_tzw: f64,
    /// A peak frequency of ‖T_zw‖∞.
    #[serde(with = "s2c_json::float")]
    pub hinf_peak_frequency: f64,
    /// Every closed-loop pole strictly stable.
    pub stable: bool,
    /// The closed loop's decay rate (continuous −max Re λ; discrete −ln ρ / T).
    #[serde(with = "s2c_json::float")]
    pub decay_rate: f64,
    /// The closed-loop poles, `[re, im]`.
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// The decay region imposed, if any, and whether the poles meet it.
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate_imposed: Option<f64>,
    /// See the module docs.
    pub certified: bool,
    /// β of `X ⪰ β² Y⁻¹` at the synthesis point.
    #[serde(with = "s2c_json::float")]
    pub coupling_beta: f64,
    /// cond(I − X Y) of the reconstruction.
    #[serde(with = "s2c_json::float")]
    pub coupling_condition: f64,
    /// The plant had D22 ≠ 0 and the controller went through the loop transformation.
    pub d22_transformed: bool,
    /// `D_k = 0` was imposed.
    pub strictly_proper: bool,
    /// LMI solves of the synthesis.
    pub solves: u32,
    /// Why there is no certificate, or how it was found.
    pub reason: Option<String>,
    /// Transients from random plant states, controller at rest, measured on ‖x‖.
    pub monte_carlo: MonteCarloReport,
}

/// Verifies an output-feedback design on its closed loop (module docs).
///
/// ```
/// let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
/// let d = s2c_lmi::hinf_output_feedback(&nn2, &Default::default()).unwrap().into_design().unwrap();
/// let r = s2c_design::verify_output_feedback(&nn2, &d, &Default::default()).unwrap();
/// assert!(r.certified && r.hinf_tzw <= r.gamma_a.unwrap() * (1.0 + 1e-6));
/// ```
pub fn verify_output_feedback(
    plant: &Plant,
    design: &OutputFeedbackDesign,
    opts: &VerifyOptions,
) -> Result<OutputFeedbackReport> {
    let cl = plant.output_feedback_loop(&design.controller)?;
    let h = hinf_norm(&cl, &opts.hinf)?;
    let cert = check_output_feedback(
        plant,
        design,
        Some(h.value).filter(|v| v.is_finite()),
        &AnalysisOptions::default(),
    )?;
    let certified = cert.stable
        && cert
            .hinf
            .gamma_a
            .is_some_and(|g| h.value <= g * (1.0 + OUTPUT_FEEDBACK_CERT_TOL));
    let mut mc_opts = match opts.settling_requirement {
        Some(t) => opts.monte_carlo.extended_for_settling(t)?,
        None => opts.monte_carlo,
    };
    if let Some(ts) = plant.time().sample_time() {
        mc_opts.dt = ts;
    }
    mc_opts.measured_states = Some(plant.dims().nx);
    let mc = monte_carlo(&cl, &mc_opts)?;
    Ok(OutputFeedbackReport {
        schema_version: s2c_json::SCHEMA_VERSION,
        controller: ControllerMatrices::of(&design.controller),
        gamma: design.gamma,
        gamma_solver: design.gamma_solver,
        gamma_a: cert.hinf.gamma_a,
        hinf_tzw: h.value,
        hinf_peak_frequency: h.peak_frequency,
        stable: cert.stable,
        decay_rate: cert.decay_rate,
        closed_loop_eigenvalues: cl.poles()?.iter().map(|l| [l.re, l.im]).collect(),
        decay_rate_imposed: design.decay_rate,
        certified,
        coupling_beta: design.coupling_beta,
        coupling_condition: design.coupling_condition,
        d22_transformed: design.d22_transformed,
        strictly_proper: design.strictly_proper,
        solves: design.solves,
        reason: cert.hinf.reason.clone(),
        monte_carlo: mc,
    })
}

/// How a continuous controller is turned into the discrete one that is emitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerDiscretisation {
    /// Bilinear (Tustin), no prewarp.
    Tustin,
    /// Zero-order hold.
    Zoh,
}

/// The code-generation artifact of a verified output-feedback design
/// ([`s2c_codegen::emit_dynamic`]), dated `date`.
///
/// A continuous plant's controller is discretised at `sample_time` by `method` (the
/// certificate in the comments is then the continuous loop's); a discrete plant's
/// controller is emitted as it is, at the plant's own sample time (`sample_time`, if
/// given, must equal it).
///
/// ```
/// let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
/// let d = s2c_lmi::hinf_output_feedback(&nn2, &Default::default()).unwrap().into_design().unwrap();
/// let r = s2c_design::verify_output_feedback(&nn2, &d, &Default::default()).unwrap();
/// use s2c_design::output_feedback::{dynamic_artifact, ControllerDiscretisation};
/// let a = dynamic_artifact(&nn2, &r, Some(0.01), ControllerDiscretisation::Tustin, "2026-12-21")?;
/// assert_eq!(a.ts, 0.01);
/// let files = s2c_codegen::emit_dynamic(&a, s2c_codegen::Language::Rust)?;
/// assert!(files[0].contents.contains("pub fn step"));
/// # Ok::<(), s2c_design::DesignError>(())
/// ```
pub fn dynamic_artifact(
    plant: &Plant,
    report: &OutputFeedbackReport,
    sample_time: Option<f64>,
    method: ControllerDiscretisation,
    date: &str,
) -> Result<s2c_codegen::DynamicControllerArtifact> {
    use s2c_codegen::Discretisation;
    let k = report.controller.to_state_space()?;
    let fastest = k.poles()?.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let (dk, ts, how) = match (plant.time(), sample_time) {
        (s2c_lti::TimeDomain::Discrete { ts }, given) => {
            if let Some(t) = given {
                if (t - ts).abs() > 1e-12 * ts {
                    return Err(crate::error::DesignError::InvalidOption {
                        field: "sample_time",
                        value: format!("{t} (the plant is discrete with T = {ts} s)"),
                        reason: "a discrete plant's controller runs at the plant's own sample time",
                    });
                }
            }
            (k, ts, Discretisation::Native)
        }
        (s2c_lti::TimeDomain::Continuous, None) => {
            return Err(crate::error::DesignError::InvalidOption {
                field: "sample_time",
                value: "none".into(),
                reason:
                    "a continuous controller needs a sample time to be emitted in discrete time",
            })
        }
        (s2c_lti::TimeDomain::Continuous, Some(t)) => {
            let (m, how) = match method {
                ControllerDiscretisation::Tustin => (
                    s2c_lti::Method::Tustin { prewarp: None },
                    Discretisation::Tustin,
                ),
                ControllerDiscretisation::Zoh => (s2c_lti::Method::Zoh, Discretisation::Zoh),
            };
            (k.c2d(m, t)?, t, how)
        }
    };
    let a = s2c_codegen::DynamicControllerArtifact {
        plant_name: plant.name().to_string(),
        plant_hash: s2c_codegen::plant_hash(plant.to_json_string().as_bytes()),
        a: rows(dk.a()),
        b: rows(dk.b()),
        c: rows(dk.c()),
        d: rows(dk.d()),
        ts,
        discretisation: how,
        fastest_pole: (how != Discretisation::Native).then_some(fastest),
        certificate: s2c_codegen::DynamicCertificate {
            gamma_a: report.gamma_a,
            hinf_recomputed: report.hinf_tzw,
            certified: report.certified,
            decay_rate: report.decay_rate,
        },
        generator: format!("s2c {}", env!("CARGO_PKG_VERSION")),
        date: date.to_string(),
    };
    a.validate()?;
    Ok(a)
}

/// One output-feedback synthesis of [`design_output_feedback`] and how it fared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputFeedbackAttempt {
    /// The decay rate α of the LMI region (a design target, never the requirement).
    #[serde(with = "s2c_json::float_opt")]
    pub decay_rate: Option<f64>,
    /// γ_a of the closed loop (`None`: no certificate, or no design).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_a: Option<f64>,
    /// The recomputed ‖T_zw‖∞ (∞ without a design).
    #[serde(with = "s2c_json::float")]
    pub hinf_tzw: f64,
    /// Requirements not met.
    pub violations: usize,
}

/// What [`design_output_feedback`] delivers: the requirements judged on the delivered
/// controller, with how each is met.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct OutputFeedbackDesignReport {
    /// The JSON schema version.
    pub schema_version: u32,
    /// The plant's name.
    pub plant: String,
    /// `"output_feedback"`.
    pub controller_kind: String,
    /// Why output feedback was used (the caller's words: a flag, or the SpecInt quote).
    pub controller_reason: String,
    /// The user's requirements, as read.
    pub requirements: s2c_adapt::Requirements,
    /// `met`, `best_effort` or `failed`.
    pub outcome: String,
    /// Every synthesis tried, in order.
    pub attempts: Vec<OutputFeedbackAttempt>,
    /// The index of the delivered attempt.
    pub chosen: Option<usize>,
    /// Each requirement judged on the delivered controller.
    pub requirements_met: Vec<s2c_adapt::Judgement>,
    /// The certified bounds of the delivered closed loop.
    pub bounds: s2c_adapt::CertifiedBounds,
    /// The delivered design's verification.
    pub report: Option<OutputFeedbackReport>,
}

/// Designs a dynamic output-feedback controller for `requirements` (docs/method.md §5c,
/// §5a): the decay region α is set from the settling and decay requirements
/// (α_need = max(3.9 / T_s, α_req)) and tried at α_need × {1.1, 1, 1.25, 1.5}, γ
/// minimised each time; each controller is verified on its closed loop and its
/// requirements judged, H∞ certified by γ_a and decay, overshoot and settling by the
/// fixed loop's Lyapunov decay certificate and state envelope (with the controller
/// starting at rest, ‖x(t)‖ ≤ ‖(x, x_k)(t)‖ ≤ √κ e^(−αt) ‖x(0)‖, so the loop's envelope
/// bounds the plant's state). The attempt with the fewest violations (then the smallest
/// total excess) is delivered. Only the LMI's α moves; the requirements never change.
///
/// ```
/// use s2c_adapt::Requirements;
/// let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
/// let req: Requirements = serde_json::from_str(r#"{"h_infinity_norm": {"target": 2.5}}"#).unwrap();
/// let r = s2c_design::output_feedback::design_output_feedback(&nn2, &req, "requested", &Default::default())?;
/// assert_eq!(r.outcome, "met");
/// # Ok::<(), s2c_design::DesignError>(())
/// ```
pub fn design_output_feedback(
    plant: &Plant,
    requirements: &s2c_adapt::Requirements,
    reason: &str,
    opts: &VerifyOptions,
) -> Result<OutputFeedbackDesignReport> {
    use s2c_adapt::{judge, CertifiedBounds, RequirementKind};
    let need = requirements
        .iter()
        .filter_map(|q| match q.kind() {
            RequirementKind::SettlingTime => {
                Some(s2c_lmi::synthesis::SETTLING_TIME_FACTOR / q.target())
            }
            RequirementKind::DecayRate => Some(q.target()),
            _ => None,
        })
        .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b))));
    let alphas: Vec<Option<f64>> = match need {
        Some(a) => [1.1, 1.0, 1.25, 1.5].iter().map(|f| Some(a * f)).collect(),
        None => vec![None],
    };
    let settling = requirements
        .iter()
        .find(|q| q.kind() == RequirementKind::SettlingTime)
        .map(|q| q.target());
    let vo = VerifyOptions {
        settling_requirement: settling.or(opts.settling_requirement),
        ..*opts
    };
    let analysis = AnalysisOptions::default();
    let mut attempts = Vec::new();
    let mut best: Option<(usize, f64, usize)> = None;
    type Delivered = (
        usize,
        OutputFeedbackReport,
        CertifiedBounds,
        Vec<s2c_adapt::Judgement>,
    );
    let mut delivered: Vec<Delivered> = Vec::new();
    for alpha in alphas {
        let o = s2c_lmi::OutputFeedbackOptions {
            decay_rate: alpha,
            ..Default::default()
        };
        let out = s2c_lmi::hinf_output_feedback(plant, &o)?;
        let Some(d) = out.design() else {
            attempts.push(OutputFeedbackAttempt {
                decay_rate: alpha,
                gamma_a: None,
                hinf_tzw: f64::INFINITY,
                violations: requirements.iter().count(),
            });
            continue;
        };
        let r = verify_output_feedback(plant, d, &vo)?;
        let cl = plant.output_feedback_loop(&d.controller)?;
        let mut m = crate::designer::loop_measurements(
            r.stable,
            -r.decay_rate,
            r.hinf_tzw,
            hinf_norm(
                &s2c_lti::StateSpace::new(
                    cl.a().to_owned(),
                    cl.b().to_owned(),
                    faer::Mat::from_fn(plant.dims().nz, cl.nx(), |i, j| {
                        if j < plant.dims().nx {
                            plant.c1()[(i, j)]
                        } else {
                            0.0
                        }
                    }),
                    faer::Mat::zeros(plant.dims().nz, plant.dims().nw),
                    cl.time(),
                )?,
                &opts.hinf,
            )?
            .value,
            &r.monte_carlo,
        );
        m.synthesis = crate::designer::status_of(d.solve.status);
        m.gamma = r.gamma_a.unwrap_or(r.gamma);
        let bounds = if r.certified {
            let (_, _, _, mut b) = crate::verification::fixed_loop_certificates(
                &cl,
                r.decay_rate,
                r.monte_carlo.dt,
                &analysis,
            )?;
            b.hinf = r.gamma_a;
            b
        } else {
            CertifiedBounds::default()
        };
        let j = judge(requirements, &m, &bounds);
        let violations = j.iter().filter(|j| !j.met()).count();
        let excess: f64 = requirements
            .iter()
            .map(|q| q.excess(m.value_of(q.kind())).max(0.0))
            .sum();
        attempts.push(OutputFeedbackAttempt {
            decay_rate: alpha,
            gamma_a: r.gamma_a,
            hinf_tzw: r.hinf_tzw,
            violations,
        });
        let idx = attempts.len() - 1;
        if best.is_none_or(|(v, e, _)| (violations, excess) < (v, e)) {
            best = Some((violations, excess, idx));
        }
        delivered.push((idx, r, bounds, j));
        if violations == 0 {
            break;
        }
    }
    let (outcome, chosen, report, bounds, judged) = match best {
        None => ("failed", None, None, CertifiedBounds::default(), Vec::new()),
        Some((v, _, idx)) => {
            let k = delivered
                .iter()
                .position(|d| d.0 == idx)
                .expect("the best attempt produced a design");
            let (_, r, b, j) = delivered.swap_remove(k);
            (
                if v == 0 { "met" } else { "best_effort" },
                Some(idx),
                Some(r),
                b,
                j,
            )
        }
    };
    Ok(OutputFeedbackDesignReport {
        schema_version: s2c_json::SCHEMA_VERSION,
        plant: plant.name().to_string(),
        controller_kind: "output_feedback".into(),
        controller_reason: reason.to_string(),
        requirements: requirements.clone(),
        outcome: outcome.into(),
        attempts,
        chosen,
        requirements_met: judged,
        bounds,
        report,
    })
}
