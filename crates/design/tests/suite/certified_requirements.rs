//! Issue 14 "Must show" at the design level: NN1 with the paper's sentence under both
//! advisors (delivery rule, verdicts with certificates, the conflict frontier), and on
//! every bundled problem the fixed-gain certificates of the delivered design checked
//! against independent numbers (the recomputed norm, the Monte Carlo measurements).

use s2c_adapt::{RequirementKind, Verdict};
use s2c_agent::HeuristicAdvisor;
use s2c_design::{
    controller_artifact, DesignReport, Designer, DesignerOptions, Outcome, SearchAdvisor,
    SearchOptions, NN1_REQUIREMENTS,
};
use s2c_experiment::{experiment_plant, frozen_row, parsed_requirements, TimeReading};

fn nn1(search: bool) -> DesignReport {
    let plant = s2c_lti::compleib::plant("NN1").unwrap();
    let b = Designer::builder()
        .plant(plant.clone())
        .requirements_text(NN1_REQUIREMENTS);
    let b = if search {
        b.advisor(SearchAdvisor::new(plant, SearchOptions::default()).unwrap())
    } else {
        b.advisor(HeuristicAdvisor::default())
    };
    b.build().unwrap().run().unwrap()
}

/// The delivered design is memory's best by the rule of docs/method.md §5, recomputed
/// here from the iteration rows: fewest violations, then Σ r, then γ.
fn assert_delivered_is_best(r: &DesignReport) {
    let key = |it: &s2c_design::IterationRecord| {
        let sum: f64 = it.violations.iter().map(|v| v.excess).sum();
        (it.violations.len(), sum, it.gamma_certified.or(it.gamma))
    };
    let chosen = r.chosen_iteration.unwrap();
    let c = key(&r.iterations[chosen as usize]);
    for it in r.iterations.iter().filter(|it| it.gamma.is_some()) {
        let k = key(it);
        assert!(
            (k.0, k.1) >= (c.0, c.1) || (k.0 == c.0 && (k.1 - c.1).abs() <= 1e-12),
            "{}: iteration {} {:?} beats the delivered {chosen} {:?}",
            r.plant.name,
            it.iteration,
            k,
            c
        );
    }
}

#[test]
fn nn1_delivers_the_best_design_with_verdicts_and_a_frontier() {
    for search in [false, true] {
        let r = nn1(search);
        assert_delivered_is_best(&r);
        let best_os = r
            .iterations
            .iter()
            .filter_map(|it| it.overshoot_worst)
            .fold(f64::INFINITY, f64::min);
        let delivered = &r.iterations[r.chosen_iteration.unwrap() as usize];
        // The old rule delivered iteration 0 with 95 % overshoot (issue 14). Judged on
        // ‖T_zw‖∞, the rules deliver 27.9 % (iteration 7; the 25 % design of iteration 8
        // has ‖T_zw‖∞ > 22, a second violation) and the search 21.8 %.
        let os = delivered.overshoot_worst.unwrap();
        let cap = if search { 0.25 } else { 0.3 };
        assert!(os <= cap, "search = {search}: delivered overshoot {os}");
        assert!(
            os <= best_os + 0.1,
            "search = {search}: {os} vs best {best_os}"
        );
        // Every requirement has a verdict and, for H∞ and decay, a certificate that
        // holds for the delivered K.
        assert_eq!(r.requirements_met.len(), 4);
        let v = r.verification.as_ref().unwrap();
        for q in &r.requirements_met {
            if q.verdict == Verdict::MetCertified {
                let b = q.certified_bound.unwrap();
                match q.requirement {
                    RequirementKind::HInfinityNorm => assert!(b >= v.hinf_tzw),
                    RequirementKind::DecayRate => assert!(b <= v.decay_rate),
                    RequirementKind::SettlingTime => {
                        assert!(b >= v.monte_carlo.settling_time.max.unwrap())
                    }
                    RequirementKind::Overshoot => assert!(b >= v.monte_carlo.overshoot.max),
                }
            }
        }
        let h = r
            .requirements_met
            .iter()
            .find(|q| q.requirement == RequirementKind::HInfinityNorm)
            .unwrap();
        // Judged on ‖T_zw‖∞, not on the paper's ‖H_cl‖∞.
        assert!((h.measured - v.hinf_tzw).abs() <= 1e-12 * v.hinf_tzw);
        // NN1's overshoot ≤ 10 % (+5 %) is not reached: the report says why, with a
        // frontier whose points are certified or carry a solver status.
        assert_eq!(r.outcome, Outcome::BestEffort);
        let d = r
            .diagnosis
            .as_ref()
            .expect("a best-effort run is diagnosed");
        assert!(d.conflicting.contains(&RequirementKind::Overshoot), "{d:?}");
        assert!(d.statement.contains("static state feedback"));
        let f = d
            .frontiers
            .iter()
            .find(|f| f.y_requirement == RequirementKind::Overshoot)
            .unwrap();
        assert!(!f.joint_point_found);
        assert!(f.points.iter().any(|p| p.certified && p.y.is_some()));
        // Non-increasing in the γ bound: a larger bound admits more sampled gains.
        for w in f.points.windows(2) {
            if let (Some(a), Some(b)) = (w[0].y, w[1].y) {
                assert!(b <= a, "{f:?}");
            }
        }
        let md = r.to_markdown();
        assert!(md.contains("certified bound") && md.contains("Conflict diagnosis"));
        assert!(md.contains("met (certified)"));
        // The generated code's comments carry the verdicts.
        let a = controller_artifact(&r, "2026-12-18").unwrap();
        let text = s2c_codegen::certificate_text(&a).unwrap().join("\n");
        assert!(text.contains("Requirements, judged on this gain"), "{text}");
        assert!(text.contains("overshoot <= 0.1"), "{text}");
        if search {
            let probes: usize = r.iterations.iter().map(|it| it.probes.len()).sum();
            assert!(probes > 0);
            let solves: u32 = r.iterations.iter().map(|it| it.lmi_solves).sum();
            assert!(r.lmi_solves >= solves && solves as usize >= probes);
        }
    }
}

#[test]
fn delivered_certificates_bound_the_measurements_on_every_bundled_problem() {
    for name in s2c_lti::compleib::names() {
        let plant = experiment_plant(name, TimeReading::AsStated).unwrap();
        let Some(row) = frozen_row(name, TimeReading::AsStated).unwrap() else {
            continue;
        };
        let summary = s2c_design::designer::plant_summary(&plant).unwrap();
        let req = parsed_requirements(&row, &summary).unwrap();
        let r = Designer::builder()
            .plant(plant)
            .requirements(req)
            .max_iterations(3)
            .build()
            .unwrap()
            .run()
            .unwrap();
        let Some(v) = r.verification.as_ref() else {
            continue;
        };
        let (mc, tzw) = match &v.discrete {
            Some(d) => (&d.monte_carlo, d.hinf_tzw),
            None => (&v.monte_carlo, v.hinf_tzw),
        };
        let g = v
            .gain_certificates
            .as_ref()
            .expect("the delivered gain is certified");
        if let Some(gamma_a) = g.hinf.gamma_a {
            assert!(gamma_a >= tzw, "{name}: γ_a {gamma_a} < ‖T_zw‖∞ {tzw}");
        }
        if let Some(b) = v.bounds.overshoot {
            assert!(
                mc.overshoot.max <= b * (1.0 + 1e-9) + 1e-12,
                "{name}: OS {} > {b}",
                mc.overshoot.max
            );
        }
        if let (Some(b), Some(t)) = (v.bounds.settling_time, mc.settling_time.max) {
            assert!(t <= b + 1e-9, "{name}: T_s {t} > {b}");
        }
        if let Some(a) = v.bounds.decay_rate {
            let measured = v.discrete.as_ref().map_or(v.decay_rate, |d| d.decay_rate);
            assert!(
                a <= measured,
                "{name}: certified decay {a} > measured {measured}"
            );
        }
        // Outcome `met` only with H∞ and decay certified.
        if r.outcome == Outcome::Met {
            assert!(r
                .requirements_met
                .iter()
                .filter(|q| matches!(
                    q.requirement,
                    RequirementKind::HInfinityNorm | RequirementKind::DecayRate
                ))
                .all(|q| q.verdict == Verdict::MetCertified));
        }
    }
}

#[test]
fn search_options_are_validated() {
    let plant = s2c_lti::compleib::plant("NN1").unwrap();
    let bad = SearchOptions {
        max_probes: 0,
        ..SearchOptions::default()
    };
    let e = SearchAdvisor::new(plant.clone(), bad).err().unwrap();
    assert!(e.to_string().contains("max_probes"), "{e}");
    let bad = SearchOptions {
        designer: DesignerOptions {
            max_iterations: 0,
            ..DesignerOptions::default()
        },
        ..SearchOptions::default()
    };
    assert!(SearchAdvisor::new(plant, bad).is_err());
}

#[test]
fn each_search_iteration_is_the_probe_the_search_chose() {
    // The search proposes a step it has solved; the loop must then solve exactly that
    // step (same targets under the same guardrails, so the same design). This failed
    // while `Box<dyn DesignAdvisor>` did not forward the declared change limit: the loop
    // clamped the step to the band's 10 % and solved something the search never saw.
    let r = nn1(true);
    let mut checked = 0;
    for w in r.iterations.windows(2) {
        let Some(p) = w[0].probes.iter().find(|p| p.chosen) else {
            continue;
        };
        assert_eq!(
            s2c_design::report::TargetsUsed::of(&p.targets),
            w[1].targets,
            "iteration {}: chose {:?}",
            w[1].iteration,
            p.label
        );
        let (a, b) = (p.gamma.unwrap(), w[1].gamma_certified.unwrap());
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
        checked += 1;
    }
    assert!(checked >= 2, "only {checked} search steps");
}

#[test]
fn a_discrete_plant_is_designed_natively_unless_tustin_is_asked_for() {
    // NN8 read as discrete (T = 1 s) has an eigenvalue at −1: no Tustin image, but a
    // native design of the discrete loop itself, certified (docs/method.md §5b).
    let plant = s2c_lti::compleib::plant("NN8")
        .unwrap()
        .with_time(s2c_lti::TimeDomain::discrete(1.0).unwrap())
        .unwrap();
    let text = "Good disturbance rejection (H-infinity norm less than 3.6); Ensure adequate stability margins with decay rate α ≥ 0.05.";
    let r = Designer::builder()
        .plant(plant.clone())
        .requirements_text(text)
        .max_iterations(2)
        .build()
        .unwrap()
        .run()
        .unwrap();
    assert!(r.certified, "{}", r.outcome_reason);
    assert_eq!(r.outcome, Outcome::Met, "{}", r.outcome_reason);
    let c = r.controller.as_ref().unwrap();
    assert_eq!(c.k_d.as_ref(), Some(&c.k), "native: K is the discrete gain");
    assert_eq!(r.discrete_method, Some(s2c_lmi::DiscreteMethod::Native));
    assert!(r.to_markdown().contains("synthesised natively"));
    let tustin = s2c_lmi::SynthesisSettings {
        discrete_method: s2c_lmi::DiscreteMethod::Tustin,
        ..s2c_lmi::SynthesisSettings::default()
    };
    let e = Designer::builder()
        .plant(plant)
        .requirements_text(text)
        .synthesis(tustin)
        .build()
        .unwrap()
        .run()
        .unwrap_err();
    assert!(e.to_string().contains("Tustin"), "{e}");
}
