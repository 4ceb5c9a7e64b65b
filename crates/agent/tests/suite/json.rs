//! The tolerant JSON extraction of model replies.

use proptest::prelude::*;
use s2c_agent::llm::{extract_json, parse_requirements_reply};
use s2c_agent::AgentError;

#[test]
fn finds_the_object_around_text_and_fences() {
    assert_eq!(extract_json(r#"{"a": 1}"#).unwrap()["a"], 1);
    assert_eq!(extract_json("  \n{\"a\": 1}\n").unwrap()["a"], 1);
    let two_fences = "```\n{bad}\n```\nthen\n```json\n{\"a\": 2}\n```";
    assert_eq!(extract_json(two_fences).unwrap()["a"], 2);
    let later = "First {not json}, then {\"a\": 3} and a trailing remark.";
    assert_eq!(extract_json(later).unwrap()["a"], 3);
    let nested = "Answer: {\"a\": {\"b\": [1, 2, {\"c\": \"}\"}]}} — done";
    assert_eq!(extract_json(nested).unwrap()["a"]["b"][2]["c"], "}");
    let unicode = "Voilà ✓ ```JSON\n{\"γ\": 20}\n```";
    assert_eq!(extract_json(unicode).unwrap()["γ"], 20);
}

#[test]
fn no_object_is_invalid_json() {
    for text in [
        "",
        "[1, 2]",
        "no json here",
        "{\"a\": ",
        "```json\n[1]\n```",
        "42",
    ] {
        match extract_json(text) {
            Err(AgentError::InvalidJson { context, .. }) => assert_eq!(context, "model reply"),
            other => panic!("{text:?}: expected InvalidJson, got {other:?}"),
        }
    }
}

#[test]
fn requirement_replies_are_validated_by_s2c_adapt() {
    let ok = parse_requirements_reply("```json\n{\"overshoot\": {\"target\": 0.1}}\n```").unwrap();
    assert_eq!(ok.iter().count(), 1);
    for (reply, field) in [
        (r#"{"overshoot": {"target": 10}}"#, "overshoot.target"),
        (
            r#"{"overshoot": {"target": 0.1, "tolerance": 0.05}}"#,
            "overshoot.tolerance",
        ),
        (
            r#"{"settling_time": {"target": "fast"}}"#,
            "settling_time.target",
        ),
        (r#"{"bandwidth": {"target": 3}}"#, "bandwidth"),
        (r#"{}"#, "no requirement"),
    ] {
        match parse_requirements_reply(reply) {
            Err(AgentError::Schema { message, .. }) => {
                assert!(message.contains(field), "{reply}: {message}")
            }
            other => panic!("{reply}: expected a schema error, got {other:?}"),
        }
    }
}

proptest! {
    #[test]
    fn extraction_never_panics(s in "\\PC{0,200}") {
        let _ = extract_json(&s);
        let _ = parse_requirements_reply(&s);
    }

    #[test]
    fn braces_and_fences_never_panic(parts in proptest::collection::vec(prop_oneof![
        Just("{"), Just("}"), Just("```"), Just("```json\n"), Just("\""), Just("\\"), Just(":"),
        Just("1"), Just("\n"), Just("\"a\""), Just(","), Just("["), Just("]"), Just("é"),
    ], 0..40)) {
        let _ = extract_json(&parts.concat());
    }
}
