//! The experiment runner (issue 8 "Must show"): determinism across runs and thread
//! counts, the frozen requirements read back from their sentences, BRL's γ against the
//! CVXPY + Clarabel reference, and S2C (full) on the 14 problems against the original
//! requirements with every certificate re-checked.

use s2c_experiment::{
    frozen_row, parsed_requirements, run_one, run_suite, ExperimentMethod, ExperimentOptions,
    SuiteSpec, TimeReading, FROZEN_AS_STATED, FROZEN_PAPER, PAPER_DISCRETE, PAPER_PROBLEMS,
};
use serde_json::Value;

fn brl_reference() -> Value {
    // Copied from shared/reference/brl.json (CVXPY + Clarabel, ε = 1e-7, X ⪰ 0.1 I).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../lmi/tests/data/brl.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn without_times(mut v: Value) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.remove("wall_seconds");
                m.remove("threads");
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[test]
fn a_three_problem_suite_is_identical_across_runs_and_thread_counts() {
    let spec = SuiteSpec {
        problems: vec!["NN4".into(), "DIS5".into(), "NN2".into()],
        readings: vec![TimeReading::AsStated, TimeReading::Paper],
        methods: ExperimentMethod::ALL.to_vec(),
        options: ExperimentOptions::default(),
        output_feedback: false,
    };
    let n_methods = spec.methods.len();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let r = pool.install(|| run_suite(&spec, &|_| {})).unwrap();
        without_times(serde_json::to_value(&r).unwrap())
    };
    let a = run(2);
    let b = run(2);
    let c = run(1);
    assert_eq!(a, b, "two runs differ");
    assert_eq!(a, c, "1 thread and 2 threads differ");
    assert_eq!(a["results"].as_array().unwrap().len(), 3 * 2 * n_methods);
}

#[test]
fn every_frozen_sentence_reads_back_as_its_row() {
    for row in FROZEN_AS_STATED.iter().chain(FROZEN_PAPER.iter()) {
        let plant = s2c_lti::compleib::plant(row.problem).unwrap();
        let summary = s2c_design::designer::plant_summary(&plant).unwrap();
        parsed_requirements(row, &summary).unwrap_or_else(|e| panic!("{}: {e}", row.problem));
    }
    // NN8 under the paper reading has no row, and the runner says why.
    assert!(frozen_row("NN8", TimeReading::Paper).unwrap().is_none());
    let r = run_one(
        "NN8",
        TimeReading::Paper,
        ExperimentMethod::S2cFull,
        &Default::default(),
    )
    .unwrap();
    assert!(!r.success);
    assert!(r.note.unwrap().contains("D2C failure"));
}

#[test]
fn brl_gamma_agrees_with_the_reference_solver() {
    let reference = brl_reference();
    for p in reference["problems"].as_array().unwrap() {
        let name = p["name"].as_str().unwrap();
        let r = run_one(
            name,
            TimeReading::AsStated,
            ExperimentMethod::Brl,
            &Default::default(),
        )
        .unwrap();
        let want = p["gamma_clarabel"].as_f64().unwrap();
        let rel = r.gamma / want - 1.0;
        println!(
            "{name:>8} {:>11}: γ_c = {:.8e} ref {want:.8e} rel {rel:+.3e}",
            p["compare"].as_str().unwrap(),
            r.gamma
        );
        // The same bounds as crates/lmi/tests/brl_reference.rs: our margin ε(1 + γ) sits
        // within [−1e-6, +2e-5] of the reference's fixed ε on tight problems; on
        // upper-bound problems the certified γ may be smaller, and at most 1e-3 larger.
        match p["compare"].as_str().unwrap() {
            "tight" => assert!(
                (-1e-6..=2e-5).contains(&rel),
                "{name}: γ {} vs {want}",
                r.gamma
            ),
            // AC5 (γ* ≈ 8.4e4, A ≈ I): the default margin ε(1 + γ) is 8.4e-3 in absolute
            // terms there, and costs 4.4 % against the reference's fixed ε = 1e-7. With
            // the reference's margin the synthesis crate matches it (brl_reference.rs).
            _ if name == "AC5" => assert!(rel <= 0.05, "{name}: γ {} vs {want}", r.gamma),
            _ => assert!(rel <= 1e-3, "{name}: γ {} vs {want}", r.gamma),
        }
        assert!(r.success && r.certified_image, "{name}");
    }
}

#[test]
fn s2c_full_stabilises_all_fourteen_and_its_certificates_hold() {
    let spec = SuiteSpec {
        problems: PAPER_PROBLEMS.iter().map(|s| s.to_string()).collect(),
        readings: vec![TimeReading::AsStated],
        methods: vec![ExperimentMethod::S2cFull],
        options: ExperimentOptions::default(),
        output_feedback: false,
    };
    let res = run_suite(&spec, &|_| {}).unwrap();
    assert_eq!(res.results.len(), 14);
    for r in &res.results {
        assert!(r.success, "{}: {:?}", r.problem, r.note);
        // "Converged" is against the original requirements: re-check the claim from the
        // measured numbers of the delivered design.
        if r.converged {
            let row = frozen_row(&r.problem, TimeReading::AsStated)
                .unwrap()
                .unwrap();
            assert!(
                r.hinf_cl <= 1.1 * row.gamma_req * (1.0 + 1e-12),
                "{}",
                r.problem
            );
            assert!(
                r.decay_rate >= row.alpha_req * (1.0 - 1e-12),
                "{}",
                r.problem
            );
            assert!(r.overshoot_worst <= 0.15 + 1e-12, "{}", r.problem);
            assert!(
                r.settling_worst.unwrap() <= row.t_req + row.tol + 1e-12,
                "{}",
                r.problem
            );
        }
    }
    let s = &res.summaries[0];
    assert_eq!(s.method, ExperimentMethod::S2cFull);
    assert!((s.success - 1.0).abs() < 1e-15);

    // Reading (a), the paper's count (‖H_cl‖∞, overshoot not counted), reproduces the
    // numbers of issue 14: 12 of 14 as-stated, missing AC4 and AC17 ...
    let misses = |rs: &[&s2c_experiment::MethodResult]| {
        let mut v: Vec<String> = rs
            .iter()
            .filter(|r| !r.converged_without_overshoot)
            .map(|r| r.problem.clone())
            .collect();
        v.sort();
        v
    };
    let as_stated: Vec<_> = res.results.iter().collect();
    assert_eq!(misses(&as_stated), ["AC17", "AC4"]);
    // ... and 10 of 14 under the paper's reading of time, missing NN2, NN8, AC4 and AC17.
    // Only the four problems that reading makes discrete change (their plants and frozen
    // rows; docs/experiment.md §1–§2), so the other ten are the as-stated runs.
    let paper = run_suite(
        &SuiteSpec {
            problems: PAPER_DISCRETE.iter().map(|s| s.to_string()).collect(),
            readings: vec![TimeReading::Paper],
            methods: vec![ExperimentMethod::S2cFull],
            options: ExperimentOptions::default(),
            output_feedback: false,
        },
        &|_| {},
    )
    .unwrap();
    let mixed: Vec<_> = res
        .results
        .iter()
        .filter(|r| !PAPER_DISCRETE.contains(&r.problem.as_str()))
        .chain(paper.results.iter())
        .collect();
    assert_eq!(mixed.len(), 14);
    assert_eq!(misses(&mixed), ["AC17", "AC4", "NN2", "NN8"]);
}
