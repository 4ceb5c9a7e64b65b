//! S2C (search), the new row (issue 14, item 5): its convergence counts recounted from
//! the loop's own records by an independent path, and the two readings of "converged"
//! (the paper's on ‖H_cl‖∞; ours on certified ‖T_zw‖∞) held to their definitions.

use s2c_adapt::{check, Measurements, RequirementKind, SynthesisStatus, Verdict, Violation};
use s2c_design::{Designer, DesignerOptions, IterationRecord, SearchAdvisor, SearchOptions};
use s2c_experiment::{
    experiment_plant, frozen_row, parsed_requirements, run_one, ExperimentMethod,
    ExperimentOptions, MethodResult, TimeReading,
};

/// What `s2c_adapt::check` sees of one iteration, rebuilt here from the record alone.
fn measured(it: &IterationRecord) -> Measurements {
    let Some(max_re) = it.max_re_eig else {
        return Measurements::failed(it.synthesis);
    };
    Measurements {
        synthesis: it.synthesis,
        stable: max_re < 0.0,
        max_re_eig: max_re,
        gamma: it.gamma_certified.unwrap_or(f64::INFINITY),
        hinf_tzw: it.hinf_tzw.unwrap(),
        hinf_disturbance: it.hinf_disturbance.unwrap(),
        settling_time_worst: it.settling_worst.unwrap_or(f64::INFINITY),
        settling_time_median: f64::NAN,
        overshoot_worst: it.overshoot_worst.unwrap(),
        overshoot_median: f64::NAN,
        not_settled: it.not_settled,
    }
}

fn only_overshoot(v: &[Violation]) -> bool {
    v.iter().all(|v| v.metric == s2c_adapt::Metric::Overshoot)
}

/// The search loop, built here with the experiment's settings spelled out (docs/
/// experiment.md §3–§4: 10 iterations, the default Monte Carlo with the horizon the
/// settling requirement asks for, the gamma floor on, the search's default probes).
fn search_result(problem: &str) -> (MethodResult, s2c_design::DesignReport) {
    let reading = TimeReading::AsStated;
    let opts = ExperimentOptions::default();
    let r = run_one(problem, reading, ExperimentMethod::S2cSearch, &opts).unwrap();
    let plant = experiment_plant(problem, reading).unwrap();
    let row = frozen_row(problem, reading).unwrap().unwrap();
    let summary = s2c_design::designer::plant_summary(&plant).unwrap();
    let requirements = parsed_requirements(&row, &summary).unwrap();
    let options = DesignerOptions {
        max_iterations: 10,
        gamma_floor: true,
        ..DesignerOptions::default()
    };
    let advisor = SearchAdvisor::new(
        plant.clone(),
        SearchOptions {
            designer: options,
            ..SearchOptions::default()
        },
    )
    .unwrap();
    let report = Designer::builder()
        .plant(plant)
        .requirements(requirements)
        .advisor(advisor)
        .max_iterations(10)
        .gamma_floor(true)
        .build()
        .unwrap()
        .run()
        .unwrap();
    (r, report)
}

#[test]
fn s2c_search_counts_equal_a_recount_from_the_iteration_records() {
    // NN2 meets everything but overshoot at once and everything at a later iteration;
    // AC17 misses its settling time (the loop delivers a best effort).
    for problem in ["NN2", "AC17"] {
        let (r, report) = search_result(problem);
        let req = &report.requirements.requirements;
        assert_eq!(r.iterations as usize, report.iterations.len(), "{problem}");
        assert_eq!(r.lmi_solves, Some(report.lmi_solves), "{problem}");
        assert!(
            report.iterations.iter().any(|it| !it.probes.is_empty()),
            "{problem}: the search advisor solved no probe"
        );
        // (b): the loop's own violations are exactly s2c_adapt::check on the record.
        let mut first_all = None;
        let mut first_no_os = None;
        for (i, it) in report.iterations.iter().enumerate() {
            let v = check(req, &measured(it));
            assert_eq!(v, it.violations, "{problem} iteration {i}");
            if v.is_empty() && first_all.is_none() {
                first_all = Some(i as u32 + 1);
            }
            if only_overshoot(&v) && first_no_os.is_none() {
                first_no_os = Some(i as u32 + 1);
            }
        }
        let delivered_ok = |skip_os: bool| {
            report.requirements_met.iter().all(|j| {
                (j.verdict != Verdict::NotMet
                    || (skip_os && j.requirement == RequirementKind::Overshoot))
                    && (j.requirement != RequirementKind::HInfinityNorm
                        || j.verdict == Verdict::MetCertified)
            })
        };
        let want = first_no_os.filter(|_| delivered_ok(true));
        assert_eq!(
            r.iterations_to_certified_without_overshoot, want,
            "{problem}"
        );
        assert_eq!(
            r.converged_certified_without_overshoot,
            want.is_some_and(|n| n <= 6),
            "{problem}"
        );
        let want = first_all.filter(|_| delivered_ok(false));
        assert_eq!(r.iterations_to_certified, want, "{problem}");
        assert_eq!(
            r.converged_certified,
            want.is_some_and(|n| n <= 6),
            "{problem}"
        );
        // The delivered judgement is the report's, and a certified H∞ verdict has its
        // bound between the measured ‖T_zw‖∞ and γ_req + slack.
        assert_eq!(r.requirements_met, report.requirements_met, "{problem}");
        for j in &r.requirements_met {
            if j.verdict == Verdict::MetCertified && j.requirement == RequirementKind::HInfinityNorm
            {
                let b = j.certified_bound.unwrap();
                assert!(
                    b >= j.measured * (1.0 - 1e-9),
                    "{problem}: {b} < {}",
                    j.measured
                );
                assert!(b <= j.target + j.slack, "{problem}: {b}");
            }
        }
        // (a): the paper's count on ‖H_cl‖∞, recounted from the records' ‖H_cl‖∞.
        let row = frozen_row(problem, TimeReading::AsStated).unwrap().unwrap();
        let paper_no_os = report
            .iterations
            .iter()
            .position(|it| {
                let m = measured(it);
                let mut m_paper = m.clone();
                // Basis::Paper is `check` with ‖H_cl‖∞ in the place of ‖T_zw‖∞.
                m_paper.hinf_tzw = m.hinf_disturbance;
                only_overshoot(&check(req, &m_paper))
            })
            .map(|p| p as u32 + 1);
        assert_eq!(
            r.iterations_to_converge_without_overshoot, paper_no_os,
            "{problem}"
        );
        if r.converged_without_overshoot {
            let i = paper_no_os.unwrap() as usize - 1;
            let h = report.iterations[i].hinf_disturbance.unwrap();
            assert!(h <= 1.1 * row.gamma_req * (1.0 + 1e-12), "{problem}: {h}");
        }
        assert_eq!(report.iterations[0].synthesis, SynthesisStatus::Optimal);
    }
}

#[test]
fn single_shot_methods_are_judged_on_t_zw_with_their_own_certificate() {
    let opts = ExperimentOptions::default();
    for method in [
        ExperimentMethod::Brl,
        ExperimentMethod::BrlAlpha,
        ExperimentMethod::LqrH2,
        ExperimentMethod::Pid,
    ] {
        let r = run_one("NN4", TimeReading::AsStated, method, &opts).unwrap();
        assert!(r.iterations <= 1, "{method:?}");
        if !r.success {
            assert!(!r.converged_certified && !r.converged_without_overshoot);
            continue;
        }
        let h = r
            .requirements_met
            .iter()
            .find(|j| j.requirement == RequirementKind::HInfinityNorm)
            .unwrap();
        assert!((h.measured - r.hinf_tzw).abs() <= 1e-12 * r.hinf_tzw);
        // Every one of these stabilising loops has a certificate (the synthesis γ_c for
        // BRL, the analysis BRL γ_a otherwise), at least the measured norm.
        let b = h.certified_bound.unwrap_or_else(|| panic!("{method:?}"));
        assert!(b >= r.hinf_tzw * (1.0 - 1e-9), "{method:?}: {b}");
        // (b) without overshoot: the three other requirements met, H∞ certified.
        let ok =
            r.requirements_met.iter().all(|j| {
                j.requirement == RequirementKind::Overshoot || j.verdict != Verdict::NotMet
            }) && h.verdict == Verdict::MetCertified;
        assert_eq!(r.converged_certified_without_overshoot, ok, "{method:?}");
        assert_eq!(
            r.iterations_to_certified_without_overshoot,
            ok.then_some(1),
            "{method:?}"
        );
    }
}

#[test]
fn s2c_search_meets_every_requirement_but_overshoot_on_ac4_and_ac17() {
    // The two problems the loop missed before it searched faster decay with room for the
    // LMI's γ bound (γ_c grows with α much faster than the gain's own ‖T_zw‖∞). Checked
    // here by a path independent of the loop: a dense σ_max sweep of the delivered loop
    // for H∞ (a lower bound of ‖T_zw‖∞, so it must also sit below the certified bound).
    for problem in ["AC4", "AC17"] {
        let (r, report) = search_result(problem);
        assert!(
            r.converged_certified_without_overshoot,
            "{problem}: {:?}",
            report.requirements_met
        );
        let row = frozen_row(problem, TimeReading::AsStated).unwrap().unwrap();
        let k = &report.controller.as_ref().unwrap().k;
        let k = faer::Mat::from_fn(k.len(), k[0].len(), |i, j| k[i][j]);
        let plant = experiment_plant(problem, TimeReading::AsStated).unwrap();
        let cl = plant.closed_loop(k.as_ref()).unwrap();
        let w: Vec<f64> = (0..=6000)
            .map(|i| 10f64.powf(-3.0 + 8.0 * f64::from(i) / 6000.0))
            .collect();
        let peak = s2c_verify::sigma_max_response(&cl, &w)
            .unwrap()
            .into_iter()
            .fold(0.0, f64::max);
        let h = report
            .requirements_met
            .iter()
            .find(|j| j.requirement == RequirementKind::HInfinityNorm)
            .unwrap();
        assert_eq!(h.verdict, Verdict::MetCertified, "{problem}");
        // Tolerance: the sweep may miss the peak between grid points (1e-3 relative at
        // this density for these lightly damped loops), never exceed it.
        assert!(
            peak <= 1.1 * row.gamma_req,
            "{problem}: swept {peak} > {}",
            1.1 * row.gamma_req
        );
        assert!(
            peak <= h.certified_bound.unwrap() * (1.0 + 1e-9),
            "{problem}: swept {peak} > γ_a {:?}",
            h.certified_bound
        );
        assert!(
            peak >= h.measured * (1.0 - 1e-3),
            "{problem}: {peak} vs {}",
            h.measured
        );
        // The delivered loop meets the settling time and decay requirements as measured.
        for j in &report.requirements_met {
            if j.requirement != RequirementKind::Overshoot {
                assert_ne!(j.verdict, Verdict::NotMet, "{problem}: {j:?}");
            }
        }
    }
}
