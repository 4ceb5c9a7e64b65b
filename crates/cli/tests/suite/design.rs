//! `s2c spec`, `s2c design` and `s2c bench-suite` end to end through the binary.

use crate::common::*;

const NN1: &str = "Design a robust H-infinity controller for the NN1 system with the following requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time (target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm less than 20); Ensure adequate stability margins with decay rate α ≥ 0.25.";

#[test]
fn spec_reads_the_nn1_sentence_as_the_paper() {
    let o = s2c(&["spec", NN1, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let j = json_object(&o);
    assert_eq!(j["provenance"], "rule-based");
    // The paper's SpecInt output (appendix "SpecIntAgent Output").
    let r = &j["requirements"];
    let num = |k: &str, f: &str| r[k][f].as_f64().unwrap();
    for (k, t, s) in [
        ("settling_time", 16.0, 2.0),
        ("overshoot", 0.1, 0.05),
        ("h_infinity_norm", 20.0, 2.0),
        ("decay_rate", 0.25, 0.0),
    ] {
        assert!((num(k, "target") - t).abs() < 1e-12, "{k}");
        assert!((num(k, "slack") - s).abs() < 1e-12, "{k}");
    }
    let o = s2c(&["spec", "make it purple"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("purple"), "{}", stderr(&o));
    let o = s2c(&["spec", NN1, "--llm", "nonsense:model"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--llm"), "{}", stderr(&o));
}

#[test]
fn design_nn1_reports_emits_code_and_exits_by_outcome() {
    let dir = std::env::temp_dir().join(format!("s2c-cli-design-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let report = dir.join("report.md");
    let o = s2c(&[
        "design",
        "--compleib",
        "NN1",
        "--spec",
        NN1,
        "--emit",
        "c",
        "--out",
        dir.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--json",
    ]);
    let j = json_object(&o);
    // The JSON on stdout reads back through the library as the same report.
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    let back: s2c::DesignReport =
        serde_json::from_str(&text).expect("s2c design --json reads back");
    assert_eq!(back.plant.name, "NN1");
    assert_eq!(back.outcome.as_str(), j["outcome"].as_str().unwrap());
    assert_eq!(
        back.iterations.len(),
        j["iterations"].as_array().unwrap().len()
    );
    assert_eq!(
        serde_json::to_value(&back).unwrap(),
        serde_json::Value::Object(j.clone())
    );
    let outcome = j["outcome"].as_str().unwrap();
    // Exit code by outcome: 0 met, 3 best effort, 1 failed.
    let want = match outcome {
        "met" => 0,
        "best-effort" => 3,
        _ => 1,
    };
    assert_eq!(o.status.code(), Some(want), "{}", stderr(&o));
    assert_eq!(j["certified"], true);
    // One progress line per iteration on stderr.
    let iters = j["iterations"].as_array().unwrap().len();
    assert_eq!(
        stderr(&o)
            .lines()
            .filter(|l| l.starts_with("iteration "))
            .count(),
        iters,
        "{}",
        stderr(&o)
    );
    assert!(std::fs::read_to_string(&report)
        .unwrap()
        .contains("## Iterations"));
    let h = std::fs::read_to_string(dir.join("nn1_controller.h")).unwrap();
    assert!(h.contains("u = K x"));
    let _ = std::fs::remove_dir_all(&dir);
    // Bad input: exit 2 with a one-line message.
    let o = s2c(&["design", "--compleib", "NN1", "--spec", "make it purple"]);
    assert_eq!(o.status.code(), Some(2));
    let o = s2c(&[
        "design",
        "--compleib",
        "NN1",
        "--spec",
        NN1,
        "--emit",
        "cobol",
        "--out",
        "x",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--emit"), "{}", stderr(&o));
}

#[test]
fn bench_suite_runs_a_small_subset_and_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("s2c-cli-suite-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let md = dir.join("results.md");
    let js = dir.join("results.json");
    let o = s2c(&[
        "bench-suite",
        "--problems",
        "NN4,DIS5",
        "--methods",
        "brl,lqr-h2",
        "--time-reading",
        "as-stated",
        "--markdown",
        md.to_str().unwrap(),
        "--json",
        js.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&js).unwrap()).unwrap();
    assert_eq!(v["results"].as_array().unwrap().len(), 4);
    assert!(std::fs::read_to_string(&md)
        .unwrap()
        .contains("beside the paper's"));
    let _ = std::fs::remove_dir_all(&dir);
    let o = s2c(&["bench-suite", "--problems", "NOPE"]);
    assert_eq!(o.status.code(), Some(2));
    let o = s2c(&["bench-suite", "--all-bundled", "--methods", "magic"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("method"), "{}", stderr(&o));
}

#[test]
fn design_refuses_a_bad_advisor_or_search_budget_naming_the_flag() {
    for (flag, value, needle) in [
        ("--advisor", "oracle", "--advisor"),
        ("--search-budget", "0", "--search-budget"),
        ("--search-budget", "5000", "--search-budget"),
        ("--search-budget", "many", "--search-budget"),
    ] {
        let o = s2c(&[
            "design",
            "--compleib",
            "NN4",
            "--spec",
            "H-infinity norm below 2.5",
            flag,
            value,
        ]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(needle),
            "{flag} {value}: {}",
            stderr(&o)
        );
    }
    // The rule-based advisor stays available, and the default (search) prints its solves.
    let o = s2c(&[
        "design",
        "--compleib",
        "NN4",
        "--spec",
        "H-infinity norm below 2.5",
        "--advisor",
        "rules",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("met (certified)") && out.contains("LMI solves"),
        "{out}"
    );
}
