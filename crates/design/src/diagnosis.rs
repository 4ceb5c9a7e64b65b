//! Conflict diagnosis: when no design meets every requirement, which requirements conflict,
//! and the sampled certified trade-off that shows it.
//!
//! Two frontiers are sampled with the synthesis LMI of docs/method.md §2; every certificate
//! is re-checked and every ‖T_zw‖∞ recomputed (docs/method.md §4):
//!
//! ```text
//! H∞ ↔ speed      γ*(α)  = min γ_c  s.t. BRL(γ), decay region α (one X for both), α on a grid
//! H∞ ↔ overshoot  OS*(γ̄) = min { √κ*(0; K) − 1 : K sampled, γ_a(K) ≤ γ̄ }    γ̄ on a grid
//! ```
//!
//! where the gains K are sampled by the synthesis with cond(X) ≤ κ on a log grid
//! κ ∈ [1.1, 1100] (with and without γ ≤ γ_req + slack, with the decay region when a decay
//! rate is required), and each K is judged by its *own* certificates: the analysis level
//! γ_a(K) ≥ ‖T_zw‖∞ and the envelope bound √κ*(0; K) − 1 ≥ its overshoot
//! (`s2c_lmi::hinf_certificate`, `s2c_lmi::min_envelope`); its worst Monte Carlo overshoot
//! is shown beside. So the second frontier is a sampled Pareto front, not an optimum.
//!
//! Here α_need = max(α_req − slack, ln 50 / T_req) the decay the requirements ask for
//! (ln 50 / T_req is the rate whose envelope settles in T_req with κ = 1). A pair of
//! requirements *conflicts* when no sampled point meets both; the closest point is the one
//! with the smallest larger relative excess. The statement is exact about its scope: it
//! holds for static state feedback and these certificates, on the sampled points; the
//! measured overshoot of a design is usually far below its certified bound, so a certified
//! conflict on overshoot is a statement about what can be *certified*.
//!
//! # References
//! - docs/method.md §2, §4, §5a.

use s2c_adapt::{RequirementKind, Requirements};
use s2c_lmi::{
    check_certificate, hinf_certificate, hinf_state_feedback, min_envelope, HinfConstraints,
    HinfOptions, SolveStatus,
};
use s2c_lti::Plant;
use s2c_verify::{hinf_norm, monte_carlo, MonteCarloOptions};
use serde::{Deserialize, Serialize};

use crate::designer::DesignerOptions;
use crate::error::Result;
use crate::verification::VerificationReport;

/// One sampled point of a trade-off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontierPoint {
    /// The abscissa (α for the speed frontier, the γ bound for the overshoot one).
    #[serde(with = "s2c_json::float")]
    pub x: f64,
    /// The certified value there (γ_c, or the overshoot bound), `None` when no point was
    /// certified.
    #[serde(with = "s2c_json::float_opt")]
    pub y: Option<f64>,
    /// The measured value there (the overshoot frontier's worst Monte Carlo overshoot),
    /// when one was measured.
    #[serde(with = "s2c_json::float_opt", default)]
    pub measured: Option<f64>,
    /// The solver's status of the deciding solve.
    pub status: SolveStatus,
    /// Whether the point's certificate passed its re-check.
    pub certified: bool,
}

/// A sampled certified trade-off between two requirements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frontier {
    /// The requirement on the abscissa.
    pub x_requirement: RequirementKind,
    /// The requirement on the ordinate.
    pub y_requirement: RequirementKind,
    /// What x and y are, in words.
    pub description: String,
    /// The points, in increasing x.
    pub points: Vec<FrontierPoint>,
    /// Whether some certified point meets both requirements (within slack).
    pub joint_point_found: bool,
    /// The point closest to meeting both (smallest larger relative excess), if any.
    pub closest: Option<FrontierPoint>,
}

/// The diagnosis of a run that did not meet every requirement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConflictDiagnosis {
    /// The requirements that conflict (no sampled certified point meets them together).
    pub conflicting: Vec<RequirementKind>,
    /// The evidence.
    pub frontiers: Vec<Frontier>,
    /// The statement, with its scope.
    pub statement: String,
    /// Conic solves spent on the diagnosis.
    pub lmi_solves: u32,
}

/// The certified outcome of one solve: γ_c and cond(X), or the status.
struct Solved {
    status: SolveStatus,
    gamma: Option<f64>,
}

fn solve(plant: &Plant, opts: &DesignerOptions, c: HinfConstraints) -> Result<Solved> {
    let o = HinfOptions {
        constraints: c,
        settings: opts.synthesis.clone(),
    };
    let s = hinf_state_feedback(plant, &o)?;
    let info = s.info();
    let Some(d) = s.into_design() else {
        return Ok(Solved {
            status: info.status,
            gamma: None,
        });
    };
    let cl = d.synthesis_plant.closed_loop(d.k.as_ref())?;
    let norm = hinf_norm(&cl, &opts.hinf)?;
    let cert = check_certificate(&d)?.with_hinf_norm(norm.value, !plant.time().is_continuous());
    let ok = cert.certified || cert.certified_image;
    Ok(Solved {
        status: info.status,
        gamma: if ok { cert.gamma_certified } else { None },
    })
}

/// One sampled gain judged by its own certificates: (γ_a, √κ*(0) − 1, worst measured
/// overshoot), or `None` without a design or without both certificates.
fn sample_gain(
    plant: &Plant,
    opts: &DesignerOptions,
    c: HinfConstraints,
) -> Result<Option<(f64, f64, f64)>> {
    let o = HinfOptions {
        constraints: c,
        settings: opts.synthesis.clone(),
    };
    let Some(d) = hinf_state_feedback(plant, &o)?.into_design() else {
        return Ok(None);
    };
    // The loop the user gets: K_d on the discrete plant, else K on the plant.
    let cl = match &d.discrete {
        Some(g) => plant.closed_loop(g.k_d.as_ref())?,
        None => d.synthesis_plant.closed_loop(d.k.as_ref())?,
    };
    let norm = hinf_norm(&cl, &opts.hinf)?.value;
    if !norm.is_finite() {
        return Ok(None);
    }
    let h = hinf_certificate(&cl, Some(norm), &opts.analysis)?;
    let e = min_envelope(cl.a(), cl.time(), 0.0, &opts.analysis)?;
    let mc_opts = match cl.time().sample_time() {
        Some(ts) => MonteCarloOptions {
            dt: ts,
            ..opts.monte_carlo
        },
        None => opts.monte_carlo,
    };
    let mc = monte_carlo(&cl, &mc_opts)?;
    Ok(match (h.gamma_a, e.overshoot_bound()) {
        (Some(g), Some(b)) => Some((g, b, mc.overshoot.max)),
        _ => None,
    })
}

/// The decay the requirements ask for: max(α_req − slack, ln 50 / T_req), or `None`.
fn alpha_need(r: &Requirements) -> Option<f64> {
    let a = r.decay_rate().map(|q| q.target() - q.slack());
    let t = r
        .settling_time()
        .map(|q| 50f64.ln() / (q.target() + q.slack()));
    match (a, t) {
        (Some(a), Some(t)) => Some(a.max(t)),
        (a, t) => a.or(t),
    }
    .filter(|a| *a > 0.0)
}

/// Relative excess of `v` over an upper-bound requirement (≤ 0 met).
fn excess(r: &Requirements, kind: RequirementKind, v: f64) -> f64 {
    r.get(kind).map_or(0.0, |q| q.excess(v))
}

/// Samples the frontiers that the requirements make relevant and names the conflicts
/// (module docs). `delivered`, the verification of the design the loop delivers (with its
/// fixed-gain certificates), joins the sampled gains. `None` when the requirements have no pair to trade (no H∞ requirement,
/// or no speed or overshoot requirement beside it).
///
/// # Errors
/// [`crate::DesignError`] for malformed data only; infeasible points are part of the
/// frontier.
pub fn diagnose(
    plant: &Plant,
    requirements: &Requirements,
    opts: &DesignerOptions,
    delivered: Option<&VerificationReport>,
) -> Result<Option<ConflictDiagnosis>> {
    let Some(h) = requirements.h_infinity_norm() else {
        return Ok(None);
    };
    let gamma_ok = h.target() + h.slack();
    let need = alpha_need(requirements);
    let speed_kind = if requirements.decay_rate().is_some() {
        RequirementKind::DecayRate
    } else {
        RequirementKind::SettlingTime
    };
    let mut frontiers = Vec::new();
    let mut solves = 0u32;

    if let Some(need) = need {
        let mut points = Vec::new();
        for f in [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0] {
            let alpha = need * f;
            let s = solve(
                plant,
                opts,
                HinfConstraints {
                    decay_rate: Some(alpha),
                    ..HinfConstraints::default()
                },
            )?;
            solves += 1;
            points.push(FrontierPoint {
                x: alpha,
                y: s.gamma,
                measured: None,
                status: s.status,
                certified: s.gamma.is_some(),
            });
        }
        // A point meets both when its α reaches α_need and its γ_c the H∞ requirement.
        let score = |p: &FrontierPoint| {
            p.y.map(|g| {
                let eg = excess(requirements, RequirementKind::HInfinityNorm, g);
                let ea = (need - p.x) / need;
                eg.max(ea)
            })
        };
        frontiers.push(frontier(
            speed_kind,
            RequirementKind::HInfinityNorm,
            format!(
                "minimal certified γ_c against the decay rate α of the LMI region (α_need = {need:.4})"
            ),
            points,
            score,
        ));
    }

    if let Some(os) = requirements.overshoot() {
        // Gains sampled along cond(X) ≤ κ (with and without γ ≤ γ_req + slack), each
        // judged by its own certificates: γ_a of the analysis BRL and the envelope bound
        // √κ*(0) − 1, and by its worst Monte Carlo overshoot.
        let mut samples: Vec<(f64, f64, f64)> = Vec::new(); // (γ_a, OS bound, OS measured)
                                                            // The delivered design is a sampled gain too, with its own certificates.
        if let Some(v) = delivered {
            if let (Some(g), Some(b)) = (
                v.gain_certificates.as_ref().and_then(|c| c.hinf.gamma_a),
                v.bounds.overshoot,
            ) {
                let mc = v
                    .discrete
                    .as_ref()
                    .map_or(&v.monte_carlo, |d| &d.monte_carlo);
                samples.push((g, b, mc.overshoot.max));
            }
        }
        let decay = need.filter(|_| requirements.decay_rate().is_some());
        for gamma_max in [None, Some(gamma_ok)] {
            for i in 0..8 {
                let kappa = 10f64.powf(0.05 + 3.0 * f64::from(i) / 7.0);
                let c = HinfConstraints {
                    gamma_max,
                    decay_rate: decay,
                    x_min_eig: 1e-3,
                    x_max_eig: Some(kappa * 1e-3),
                    ..HinfConstraints::default()
                };
                solves += 1;
                if let Some(sample) = sample_gain(plant, opts, c)? {
                    solves += 3;
                    samples.push(sample);
                }
            }
        }
        let levels: Vec<f64> = [1.0, 1.5, 2.0, 4.0].iter().map(|f| gamma_ok * f).collect();
        let points: Vec<FrontierPoint> = levels
            .iter()
            .map(|&level| {
                let within = samples.iter().filter(|s| s.0 <= level);
                let bound = within.clone().map(|s| s.1).min_by(f64::total_cmp);
                let measured = within.map(|s| s.2).min_by(f64::total_cmp);
                FrontierPoint {
                    x: level,
                    y: bound,
                    measured,
                    status: if bound.is_some() {
                        SolveStatus::Optimal
                    } else {
                        SolveStatus::PrimalInfeasible
                    },
                    certified: bound.is_some(),
                }
            })
            .collect();
        let os_ok = os.target() + os.slack();
        let measured_joint = samples.iter().any(|s| s.0 <= gamma_ok && s.2 <= os_ok);
        let score = |p: &FrontierPoint| {
            p.y.map(|o| {
                let eo = excess(requirements, RequirementKind::Overshoot, o);
                let eg = excess(requirements, RequirementKind::HInfinityNorm, p.x);
                eo.max(eg)
            })
        };
        let mut f = frontier(
            RequirementKind::HInfinityNorm,
            RequirementKind::Overshoot,
            format!(
                "minimal certified overshoot bound √κ*(0) − 1 (and, beside it, the minimal measured overshoot) among {} sampled gains (the delivered one included) whose analysis level γ_a is at most x",
                samples.len()
            ),
            points,
            score,
        );
        if measured_joint {
            f.description
                .push_str("; a sampled gain meets both by measurement, not by certificate");
        }
        frontiers.push(f);
    }
    if frontiers.is_empty() {
        return Ok(None);
    }
    let mut conflicting: Vec<RequirementKind> = Vec::new();
    for f in frontiers.iter().filter(|f| !f.joint_point_found) {
        for k in [f.x_requirement, f.y_requirement] {
            if !conflicting.contains(&k) {
                conflicting.push(k);
            }
        }
    }
    let statement = if conflicting.is_empty() {
        "The sampled certified trade-offs have points that meet each pair of requirements; the loop did not reach one within its iterations and guardrails.".to_string()
    } else {
        let names: Vec<&str> = conflicting.iter().map(|k| k.name()).collect();
        let closest: Vec<String> = frontiers
            .iter()
            .filter(|f| !f.joint_point_found)
            .filter_map(|f| {
                f.closest.as_ref().map(|p| {
                    format!(
                        "{} = {:.4} gives {} {}",
                        f.x_requirement.name(),
                        p.x,
                        f.y_requirement.name(),
                        p.y.map_or("none".into(), |y| format!("{y:.4}"))
                    )
                })
            })
            .collect();
        format!(
            "With static state feedback and these certificates (the bounded-real LMI with a decay region and a bound on cond(X), re-checked), no sampled point meets {} together; closest: {}.",
            names.join(" and "),
            if closest.is_empty() { "none certified".to_string() } else { closest.join("; ") }
        )
    };
    Ok(Some(ConflictDiagnosis {
        conflicting,
        frontiers,
        statement,
        lmi_solves: solves,
    }))
}

fn frontier(
    x_requirement: RequirementKind,
    y_requirement: RequirementKind,
    description: String,
    points: Vec<FrontierPoint>,
    score: impl Fn(&FrontierPoint) -> Option<f64>,
) -> Frontier {
    let closest = points
        .iter()
        .filter_map(|p| score(p).map(|s| (s, p)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    Frontier {
        x_requirement,
        y_requirement,
        description,
        joint_point_found: closest.is_some_and(|(s, _)| s <= 0.0),
        closest: closest.map(|(_, p)| p.clone()),
        points,
    }
}
