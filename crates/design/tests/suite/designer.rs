//! The S2C loop end to end (issue 7 "Must show"): NN1 with the paper's sentence, every
//! bundled problem with docs/experiment.md's frozen requirements, and refusals of bad input.

use s2c_adapt::RequirementKind;
use s2c_design::report::SynthesisNote;
use s2c_design::{DesignError, DesignReport, Designer, Outcome};
use s2c_experiment::{experiment_plant, frozen_row, parsed_requirements, TimeReading};
use s2c_verify::{hinf_norm, HinfMethod, HinfNormOptions};

/// An independent check of a report that claims a certificate: the closed loop rebuilt
/// from the reported K, its ‖T_zw‖∞ recomputed by *bisection* (the designer's verifier
/// uses the two-step method), and compared with the certified level γ_c.
fn assert_certificate_holds(report: &DesignReport) {
    let v = report
        .verification
        .as_ref()
        .expect("a certified report has a verification");
    assert!(
        v.certificate.lmi_checks_passed,
        "{}: certified without LMI checks",
        report.plant.name
    );
    let gamma_c = v.gamma_certified.expect("certified ⇒ γ_c");
    let plant = s2c_lti::compleib::plant(&report.plant.name).unwrap();
    let synth = s2c_lmi::synthesis::synthesis_plant(&plant).unwrap();
    let k = &report.controller.as_ref().unwrap().k;
    let k = faer::Mat::from_fn(k.len(), k[0].len(), |i, j| k[i][j]);
    let cl = synth.closed_loop(k.as_ref()).unwrap();
    let opts = HinfNormOptions {
        method: HinfMethod::Bisection,
        ..Default::default()
    };
    let norm = hinf_norm(&cl, &opts).unwrap().value;
    // docs/method.md §4: ‖T_zw‖∞ ≤ γ_c (1 + 1e-8); the bisection's own tolerance is 1e-10.
    assert!(
        norm <= gamma_c * (1.0 + 1e-8),
        "{}: recomputed ‖T_zw‖∞ = {norm} > γ_c = {gamma_c}",
        report.plant.name
    );
}

#[test]
fn nn1_paper_sentence_end_to_end() {
    let report = Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c_design::NN1_REQUIREMENTS)
        .build()
        .unwrap()
        .run()
        .unwrap();
    // The paper's SpecInt values (appendix "SpecIntAgent Output").
    let r = &report.requirements.requirements;
    assert_eq!(
        report.requirements.provenance,
        s2c_agent::Provenance::RuleBased
    );
    assert!((r.settling_time().unwrap().target() - 16.0).abs() < 1e-12);
    assert!((r.h_infinity_norm().unwrap().target() - 20.0).abs() < 1e-12);
    assert!(report.certified, "{}", report.outcome_reason);
    assert_certificate_holds(&report);
    let status = |k| {
        report
            .requirements_met
            .iter()
            .find(|s| s.requirement == k)
            .unwrap()
    };
    assert!(
        status(RequirementKind::SettlingTime).met(),
        "{:?}",
        report.requirements_met
    );
    assert!(
        status(RequirementKind::DecayRate).met(),
        "{:?}",
        report.requirements_met
    );
    // Overshoot: met, or reported as a violation with its measured value.
    let os = status(RequirementKind::Overshoot);
    if !os.met() {
        assert!(os.measured.is_finite() && os.measured > 0.15);
        assert_eq!(report.outcome, Outcome::BestEffort);
    }
    // The delivered poles are those of A + B K (NN1 is continuous).
    let max_re = report
        .poles
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let v = report.verification.as_ref().unwrap();
    assert!((max_re - v.max_re_eig).abs() <= 1e-9 * v.max_re_eig.abs().max(1.0));
    // The Markdown report carries the iteration table and the certificate.
    let md = report.to_markdown();
    assert!(md.contains("## Iterations") && md.contains("## Certificate"));
    for it in &report.iterations {
        assert!(
            md.contains(&format!("\n| {} | ", it.iteration)),
            "row {} missing",
            it.iteration
        );
    }
}

#[test]
fn every_bundled_problem_runs_and_never_overclaims() {
    for name in s2c_lti::compleib::names() {
        let plant = experiment_plant(name, TimeReading::AsStated).unwrap();
        let row = frozen_row(name, TimeReading::AsStated).unwrap().unwrap();
        let summary = s2c_design::designer::plant_summary(&plant).unwrap();
        let req = parsed_requirements(&row, &summary).unwrap();
        let report = Designer::builder()
            .plant(plant)
            .requirements(req)
            .build()
            .unwrap()
            .run()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!report.iterations.is_empty());
        assert!(report.iterations.len() <= 10);
        if report.certified {
            assert_certificate_holds(&report);
        }
        if *name == "DIS5" {
            // docs/method.md §5b: by default a discrete plant is synthesised natively, so
            // the discrete loop itself is certified.
            assert!(report.certified, "{}", report.outcome_reason);
            let d = report
                .verification
                .as_ref()
                .unwrap()
                .discrete
                .as_ref()
                .unwrap();
            assert!(d.spectral_radius < 1.0);
        }
        if report.outcome == Outcome::Met {
            assert!(report.requirements_met.iter().all(|s| s.met()), "{name}");
        }
        // Relaxations, if any, are reported with old and new values and never change
        // the check: requirements_met is against the original targets.
        for (s, q) in report
            .requirements_met
            .iter()
            .zip(report.requirements.requirements.iter())
        {
            assert!((s.target - q.target()).abs() <= 1e-15 * q.target().abs());
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    assert!(matches!(
        Designer::builder().requirements_text("γ < 2").build(),
        Err(DesignError::Missing { what: "plant", .. })
    ));
    assert!(matches!(
        Designer::builder().compleib("NN1").build(),
        Err(DesignError::Missing {
            what: "requirements",
            ..
        })
    ));
    assert!(matches!(
        Designer::builder()
            .compleib("NOPE")
            .requirements_text("γ < 2")
            .build(),
        Err(DesignError::Lti(_))
    ));
    assert!(matches!(
        Designer::builder()
            .compleib("NN1")
            .requirements_text("γ < 2")
            .max_iterations(0)
            .build(),
        Err(DesignError::InvalidOption {
            field: "max_iterations",
            ..
        })
    ));
    // Text with no readable requirement is refused, quoting it.
    let e = Designer::builder()
        .compleib("NN1")
        .requirements_text("make it purple")
        .build()
        .unwrap()
        .run()
        .unwrap_err();
    assert!(matches!(e, DesignError::Agent(_)), "{e}");
    assert!(e.to_string().contains("purple"), "{e}");
    // NN8 read as discrete (T = 1 s) has an eigenvalue at z = −1: no Tustin image.
    let nn8 = s2c_lti::compleib::plant("NN8")
        .unwrap()
        .with_time(s2c_lti::TimeDomain::discrete(1.0).unwrap())
        .unwrap();
    let e = Designer::builder()
        .plant(nn8)
        .requirements_text("H-infinity norm below 4")
        .synthesis(s2c_lmi::SynthesisSettings {
            discrete_method: s2c_lmi::DiscreteMethod::Tustin,
            ..s2c_lmi::SynthesisSettings::default()
        })
        .build()
        .unwrap()
        .run()
        .unwrap_err();
    assert!(matches!(e, DesignError::Discretisation { .. }), "{e}");
}

#[test]
fn an_infeasible_start_goes_to_adaptation_not_to_an_error() {
    // γ* of NN4 is 1.307 (docs/experiment.md): γ < 0.5 is infeasible.
    let text = "H-infinity norm below 0.5 (low priority)";
    // The paper's loop: iteration 0 has no design, and the loop adapts.
    let paper = Designer::builder()
        .compleib("NN4")
        .requirements_text(text)
        .resolve_without_gamma_bound(false)
        .build()
        .unwrap()
        .run()
        .unwrap();
    let first = &paper.iterations[0];
    assert!(first.gamma.is_none(), "{first:?}");
    assert!(first.failure.is_some());
    assert!(paper.iterations.len() > 1);
    assert!(paper.outcome != Outcome::Met);
    // The default loop re-solves without the γ bound, so iteration 0 has a design at
    // γ* (docs/experiment.md: 1.307), and the H∞ requirement is reported as violated.
    let ours = Designer::builder()
        .compleib("NN4")
        .requirements_text(text)
        .build()
        .unwrap()
        .run()
        .unwrap();
    let first = &ours.iterations[0];
    assert!(matches!(
        first.note,
        Some(SynthesisNote::ResolvedWithoutGammaBound { .. })
    ));
    assert!(first
        .note
        .as_ref()
        .unwrap()
        .to_string()
        .contains("re-solved without the bound"));
    let g = first.gamma_certified.unwrap();
    assert!((g / 1.307 - 1.0).abs() < 1e-3, "γ_c = {g}");
    let h = ours
        .requirements_met
        .iter()
        .find(|q| q.requirement == RequirementKind::HInfinityNorm)
        .unwrap();
    assert!(!h.met() && h.measured > 0.55);
    assert_eq!(ours.outcome, Outcome::BestEffort);
}

#[test]
fn builder_setters_are_independent() {
    // Each setter changes its own section only: a later one never resets an earlier one
    // (the old `.options(DesignerOptions::default())` reset max_iterations to 10).
    let settings = s2c_lmi::SynthesisSettings {
        recentrings: 0,
        ..Default::default()
    };
    let mc = s2c_verify::MonteCarloOptions {
        trials: 7,
        ..Default::default()
    };
    let d = Designer::builder()
        .compleib("NN4")
        .requirements_text("H-infinity norm below 2.5")
        .max_iterations(2)
        .synthesis(settings.clone())
        .monte_carlo(mc)
        .gamma_floor(false)
        .build()
        .unwrap();
    let o = d.options();
    assert_eq!(o.max_iterations, 2);
    assert_eq!(o.synthesis, settings);
    assert_eq!(o.monte_carlo.trials, 7);
    assert!(!o.gamma_floor);
    assert_eq!(o.hinf, HinfNormOptions::default());
    // The options read back from JSON as they were.
    let text = serde_json::to_string(o).unwrap();
    let back: s2c_design::DesignerOptions = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, o);
    // A run honours them: at most two iterations, seven Monte Carlo trials.
    let r = d.run().unwrap();
    assert!(r.iterations.len() <= 2);
    assert_eq!(r.verification.unwrap().monte_carlo.trials, 7);
}

/// The report says which synthesis path designed each iteration (issue 17): the LMI under
/// `auto` with the paper's X ⪰ 0.1 I on NN1, with the Riccati path's reason for not
/// applying; the Riccati path where it is asked for (AC15: D12ᵀD12 ≻ 0, no gain bound).
#[test]
fn the_report_names_the_synthesis_path() {
    let run = |name: &str, method: s2c_lmi::SynthesisMethod| {
        Designer::builder()
            .compleib(name)
            .requirements_text("H-infinity norm below 40, decay rate at least 0.1")
            .max_iterations(2)
            .synthesis(s2c_lmi::SynthesisSettings {
                method,
                ..Default::default()
            })
            .build()
            .unwrap()
            .run()
            .unwrap()
    };
    let auto = run("NN1", s2c_lmi::SynthesisMethod::Auto);
    let designed: Vec<_> = auto
        .iterations
        .iter()
        .filter(|it| it.gamma.is_some())
        .collect();
    assert!(!designed.is_empty());
    for it in &designed {
        assert_eq!(it.synthesis_method, Some(s2c_lmi::SynthesisMethod::Lmi));
    }
    let line = auto.synthesis_paths_text().unwrap();
    assert!(
        line.starts_with("Synthesis path: the LMI (iteration"),
        "{line}"
    );
    assert!(auto.to_markdown().contains(&line));
    let forced = run("AC15", s2c_lmi::SynthesisMethod::Riccati);
    let line = forced.synthesis_paths_text().unwrap();
    assert!(line.contains("the Riccati path (iteration"), "{line}");
    for it in forced.iterations.iter().filter(|it| it.gamma.is_some()) {
        assert_eq!(it.synthesis_method, Some(s2c_lmi::SynthesisMethod::Riccati));
    }
}
