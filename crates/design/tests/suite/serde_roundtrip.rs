//! Reports are plain data both ways: serialise → deserialise gives the same report, for a
//! met design, a best-effort one, an uncertified one (non-finite values included) and a
//! discrete one; and the artifact of an uncertified design reads back (it did not, when
//! γ_c = ∞ was written as `null`).

use s2c_design::{controller_artifact, DesignReport, Designer, Outcome, NN1_REQUIREMENTS};

fn run(plant: &str, text: &str) -> DesignReport {
    Designer::builder()
        .compleib(plant)
        .requirements_text(text)
        .build()
        .unwrap()
        .run()
        .unwrap()
}

/// Serialises, reads back, compares, and checks that writing again gives the same text
/// (so every float came back bit for bit).
fn round_trip(r: &DesignReport) -> String {
    let (back, text) = s2c_json::round_trip(r).unwrap_or_else(|e| panic!("{}: {e}", r.plant.name));
    assert_eq!(&back, r, "{}", r.plant.name);
    assert_eq!(back.schema_version, s2c_json::SCHEMA_VERSION);
    text
}

#[test]
fn met_best_effort_and_discrete_reports_round_trip() {
    let met = run("NN4", "H-infinity norm below 2.5");
    assert_eq!(met.outcome, Outcome::Met, "{}", met.outcome_reason);
    round_trip(&met);

    let best = run("NN1", NN1_REQUIREMENTS);
    assert_eq!(best.outcome, Outcome::BestEffort);
    let text = round_trip(&best);
    // Typed reasons: the outcome reason and the proposer are data, not sentences.
    assert!(text.contains("\"kind\":\"best_effort\""), "{text}");
    assert!(text.contains("\"proposer\":\"rule-based\""), "{text}");

    let dis5 = run("DIS5", "H-infinity norm below 20; settling time under 40 s");
    assert!(dis5.verification.as_ref().unwrap().discrete.is_some());
    // Native discrete synthesis (docs/method.md §5b): the discrete loop is certified.
    assert!(dis5.certified, "{}", dis5.outcome_reason);
    round_trip(&dis5);
}

#[test]
fn an_uncertified_report_with_infinite_values_round_trips() {
    let mut r = run("NN4", "H-infinity norm below 2.5; settling time under 4 s");
    let v = r.verification.as_mut().unwrap();
    v.gamma_certified = None;
    v.certified = false;
    v.certified_image = false;
    v.certificate.certified = false;
    v.certificate.certified_image = false;
    v.certificate.lmi_checks_passed = false;
    v.certificate.gamma_certified = None;
    v.certificate.reason = Some("re-check failed (test)".into());
    v.hinf_peak_frequency = f64::INFINITY;
    v.h2 = f64::INFINITY;
    r.certified = false;
    r.certified_image = false;
    for q in &mut r.requirements_met {
        q.measured = f64::INFINITY;
    }
    let text = round_trip(&r);
    assert!(text.contains("\"h2\":\"inf\""), "{text}");
    assert!(!text.contains("\"h2\":null"));

    // The artifact of the uncertified design: γ_c = ∞ is written and read back.
    let a = controller_artifact(&r, "2026-12-17").unwrap();
    assert!(a.certificate.gamma_certified.is_infinite());
    let json = serde_json::to_string(&a).unwrap();
    let back = s2c_codegen::ControllerArtifact::from_json(&json).unwrap();
    assert_eq!(back, a);
}

#[test]
fn a_report_without_schema_version_reads_as_version_1() {
    let r = run("NN4", "H-infinity norm below 2.5");
    let mut v: serde_json::Value = serde_json::to_value(&r).unwrap();
    v.as_object_mut().unwrap().remove("schema_version");
    let back: DesignReport = serde_json::from_value(v).unwrap();
    assert_eq!(back.schema_version, 1);
}
