//! proptest fuzzing of the two readers of untrusted text (issue "hardening"): the
//! rule-based requirement reader and the LLM-reply parsers. Arbitrary bytes and
//! structured garbage JSON must give a result or a typed error, never a panic or a hang.
//! Case counts are kept small (256) so that the suite stays fast;
//! `PROPTEST_CASES=20000 cargo test -p s2c-agent --test suite fuzz::` runs a longer
//! campaign.

use proptest::prelude::*;
use s2c_adapt::{
    DesignMemory, DesignRecord, DesignTargets, Measurements, Requirements, SynthesisStatus,
};
use s2c_agent::llm::{
    check_against_text, extract_json, parse_proposal_reply, parse_requirements_reply,
};
use s2c_agent::{AdviceRequest, AgentError, PlantSummary, RuleBasedInterpreter};

use crate::common::{NN1, NN1_PAPER_REPLY};

/// Any JSON value, nested a few levels, with the keys the parsers look for mixed in.
fn json_value() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::{json, Value};
    let key = prop_oneof![
        Just("h_infinity_norm".to_string()),
        Just("settling_time".to_string()),
        Just("overshoot".to_string()),
        Just("decay_rate".to_string()),
        Just("target".to_string()),
        Just("slack".to_string()),
        Just("priority".to_string()),
        Just("target_updates".to_string()),
        Just("requirement_relaxations".to_string()),
        Just("field".to_string()),
        Just("value".to_string()),
        Just("stop".to_string()),
        Just("rationale".to_string()),
        "\\PC{0,12}",
    ];
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<f64>().prop_map(|x| json!(x)),
        any::<i64>().prop_map(|x| json!(x)),
        prop_oneof![
            Just(1e308),
            Just(-1e308),
            Just(1e-320),
            Just(0.0),
            Just(-0.0)
        ]
        .prop_map(|x| json!(x)),
        prop_oneof![
            Just("alpha".to_string()),
            Just("gamma_min".to_string()),
            Just("requirements_met".to_string()),
            Just("critical".to_string()),
            Just("inf".to_string()),
            Just("nan".to_string()),
            "\\PC{0,16}",
        ]
        .prop_map(Value::String),
    ];
    leaf.prop_recursive(4, 48, 6, move |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            proptest::collection::vec((key.clone(), inner), 0..6)
                .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

struct State {
    req: Requirements,
    targets: DesignTargets,
    memory: DesignMemory,
    plant: PlantSummary,
}

fn state() -> State {
    let req = Requirements::from_json(NN1_PAPER_REPLY).unwrap();
    let targets = DesignTargets::from_requirements(&req);
    let m = Measurements {
        synthesis: SynthesisStatus::Optimal,
        stable: true,
        max_re_eig: -0.21,
        gamma: 14.64,
        hinf_tzw: 14.6,
        hinf_disturbance: 6.57,
        settling_time_worst: 18.6,
        settling_time_median: 12.0,
        overshoot_worst: 0.939,
        overshoot_median: 0.5,
        not_settled: 0,
    };
    let mut memory = DesignMemory::new();
    memory
        .push(DesignRecord::checked(1, targets.clone(), m, &req))
        .unwrap();
    State {
        req,
        targets,
        memory,
        plant: PlantSummary::default(),
    }
}

fn campaign_cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// A reader's error must be one of its typed variants.
fn typed_reply_error(e: &AgentError) -> bool {
    matches!(
        e,
        AgentError::InvalidJson { .. }
            | AgentError::Schema { .. }
            | AgentError::Guardrail(_)
            | AgentError::Adapt(_)
    )
}

fn check_all_reply_parsers(text: &str, st: &State) -> Result<(), TestCaseError> {
    let rules = RuleBasedInterpreter.parse(NN1).ok();
    match parse_requirements_reply(text) {
        Ok(r) => {
            // Whatever was read is checked, plausibly or not, without a panic.
            let _ = check_against_text(&r, NN1, rules.as_ref());
            let _ = check_against_text(&r, text, None);
        }
        Err(e) => prop_assert!(typed_reply_error(&e), "{e:?}"),
    }
    let request = AdviceRequest {
        requirements: &st.req,
        targets: &st.targets,
        violations: &st.memory.last().unwrap().violations,
        memory: &st.memory,
        iteration: 1,
        plant: &st.plant,
    };
    if let Err(e) = parse_proposal_reply(text, &request) {
        prop_assert!(typed_reply_error(&e), "{e:?}");
    }
    Ok(())
}

proptest! {
    // 256 cases by default; PROPTEST_CASES sets a longer campaign (an explicit
    // `cases` would override the variable).
    #![proptest_config(ProptestConfig { cases: campaign_cases(), ..ProptestConfig::default() })]

    /// The requirement reader on arbitrary bytes (as a user's file would arrive).
    #[test]
    fn requirement_reader_survives_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        match RuleBasedInterpreter.parse(&text) {
            Ok(r) => for q in r.iter() {
                prop_assert!(q.target().is_finite() && q.target() > 0.0);
                prop_assert!(q.slack().is_finite() && q.slack() >= 0.0);
            },
            Err(e) => prop_assert!(matches!(e, AgentError::Unreadable { .. } | AgentError::Adapt(_)), "{e:?}"),
        }
    }

    /// The requirement reader on sentences of its own vocabulary, pole and unit words
    /// included, where the corner cases are.
    #[test]
    fn requirement_reader_survives_vocabulary_salad(words in proptest::collection::vec(prop_oneof![
        Just("settling time"), Just("overshoot"), Just("H∞"), Just("poles"), Just("Re λ"),
        Just("real parts"), Just("left of"), Just("right of"), Just("to the"), Just("<"),
        Just(">"), Just("≤"), Just("−"), Just("-"), Just("0.5"), Just("−0.5"), Just("1e308"),
        Just("1e-320"), Just("ns"), Just("µs"), Just("us"), Just("h"), Just("hours"),
        Just("days"), Just("weeks"), Just("kg"), Just("%"), Just("dB"), Just("±"),
        Just("between"), Just("and"), Just("tolerance"), Just("critical"), Just(","),
        Just(";"), Just("("), Just(")"), Just("α ≥"), Just("decay rate"), Just("1.2×10^5"),
        Just("120,000"), Just("ten"), Just("\u{feff}"), Just("\u{0}"),
    ], 0..24)) {
        let text = words.join(" ");
        if let Ok(r) = RuleBasedInterpreter.parse(&text) {
            for q in r.iter() {
                prop_assert!(q.target().is_finite() && q.target() > 0.0, "{text:?}");
            }
        }
    }

    /// The LLM-reply parsers on arbitrary bytes.
    #[test]
    fn reply_parsers_survive_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..800)) {
        let st = state();
        check_all_reply_parsers(&String::from_utf8_lossy(&bytes), &st)?;
    }

    /// The LLM-reply parsers on structured garbage: JSON of the right keys and wrong
    /// shapes, bare or wrapped in prose and code fences.
    #[test]
    fn reply_parsers_survive_garbage_json(v in json_value(), wrap in 0usize..3) {
        let st = state();
        let j = v.to_string();
        let text = match wrap {
            0 => j,
            1 => format!("Sure! Here it is:\n```json\n{j}\n```\nHope that helps."),
            _ => format!("{{{{ {j} }} trailing {{"),
        };
        check_all_reply_parsers(&text, &st)?;
    }
}

#[test]
fn reply_parsers_do_not_hang_on_pathological_input() {
    // Many unclosed braces and fences: the extraction is bounded (64 starts), so this
    // is linear in the input, not quadratic.
    let st = state();
    for text in [
        "{".repeat(200_000),
        "```".repeat(50_000),
        format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
        format!("{{\"a\":{}1{}}}", "[".repeat(100_000), "]".repeat(100_000)),
    ] {
        assert!(extract_json(&text).is_err() || text.starts_with("{\"a\""));
        check_all_reply_parsers(&text, &st).unwrap();
    }
}
