//! The LLM backends under hostile servers and models (issue "hardening"): one deadline
//! per call across retries, a trickling body, the circuit breaker and the run budget,
//! API-key redaction against an echoing server, model values checked against the text,
//! false stop claims, and duplicated update lists. Each test names what it was before.

use std::sync::Arc;
use std::time::Duration;

use crate::backends::{openai, Nn1State};
use crate::common::{nn1_plant, openai_reply, temp_dir, Reply, TestServer, NN1, NN1_PAPER_REPLY};
use s2c_adapt::{Requirements, TargetField};
use s2c_agent::{
    AgentError, CallGuard, CallLimits, ChatBackend, ChatRequest, DesignAdvisor, HttpOptions,
    LlmAdvisor, LlmInterpreter, Message, OpenAiCompatible, Provenance, RuleBasedInterpreter,
    SpecInterpreter,
};

fn hello() -> ChatRequest {
    ChatRequest {
        messages: vec![Message::user("hello")],
        ..ChatRequest::default()
    }
}

#[test]
fn retries_stay_within_one_deadline_per_call() {
    // Before: the timeout bounded each attempt, so 503 + `Retry-After: 1` was sent
    // 1 + 3 times (3 s of sleeps) whatever the timeout. Now the call's 1.5 s deadline
    // covers every attempt and sleep: a second sleep of 1 s would pass it.
    let server =
        TestServer::start(|_, _| Reply::status(503, "busy").with_header("Retry-After", "1"));
    let mut config = openai(&server);
    config.http = HttpOptions {
        timeout: Duration::from_millis(1500),
        max_retries: 3,
        max_backoff: Duration::from_secs(5),
        ..config.http
    };
    let b = OpenAiCompatible::new(config).unwrap();
    let m = b.complete_metered(&hello());
    let e = m.result.unwrap_err();
    assert!(matches!(e, AgentError::Http { status: 503, .. }), "{e}");
    assert!(server.hits() <= 2, "{} attempts", server.hits());
    assert_eq!(m.usage.calls, server.hits() as u64);
}

#[test]
fn a_trickling_body_is_cut_at_the_call_deadline() {
    // 4000 bytes at one per 10 ms would take 40 s; the call's deadline is 0.4 s.
    let server = TestServer::start(|_, _| Reply::Trickle(200, 4000, Duration::from_millis(10)));
    let mut config = openai(&server);
    config.http.timeout = Duration::from_millis(400);
    let b = OpenAiCompatible::new(config).unwrap();
    let e = b.complete(&hello()).unwrap_err();
    assert!(matches!(e, AgentError::Timeout { .. }), "{e}");
    assert_eq!(server.hits(), 1, "a timeout is not retried");
}

#[test]
fn the_run_budget_caps_a_call_and_then_refuses_calls() {
    // A silent server: the first call ends at the budget's 0.3 s (not the 1.5 s
    // timeout), and the budget is then spent, so the second is never sent.
    let server = TestServer::start(|_, _| Reply::Hang(Duration::from_secs(5)));
    let guard = CallGuard::new(CallLimits {
        budget: Duration::from_millis(300),
        ..CallLimits::default()
    })
    .unwrap();
    let agent =
        LlmInterpreter::new(OpenAiCompatible::new(openai(&server)).unwrap()).with_guard(guard);
    let first = agent.interpret(NN1, &nn1_plant()).unwrap();
    let why = first.fallback.unwrap();
    assert!(why.contains("timeout after 0.3"), "{why}");
    let second = agent.interpret(NN1, &nn1_plant()).unwrap();
    let why = second.fallback.unwrap();
    assert!(why.contains("LLM time budget"), "{why}");
    assert_eq!(server.hits(), 1);
    assert_eq!(second.usage.calls, 0);
    assert_eq!(agent.guard().status().refused, 1);
}

#[test]
fn circuit_breaker_opens_after_three_failures_shared_by_both_agents() {
    // Before: every call of a run tried the server again (1 + max_retries attempts
    // each), so an always-500 server cost 4 attempts × every call of the run.
    let server = TestServer::start(|_, _| Reply::status(500, "down"));
    let backend: Arc<dyn ChatBackend> = Arc::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let guard = CallGuard::default();
    let specint = LlmInterpreter::new(backend.clone()).with_guard(guard.clone());
    let advisor = LlmAdvisor::new(backend).with_guard(guard.clone());
    let st = Nn1State::new();
    let i = specint.interpret(NN1, &nn1_plant()).unwrap();
    assert!(i.fallback.unwrap().contains("HTTP 500"));
    let mut reasons = Vec::new();
    for _ in 0..5 {
        let a = advisor.advise(&st.request()).unwrap();
        assert_eq!(a.proposer, Provenance::RuleBased);
        reasons.push(a.fallback.unwrap());
    }
    // 1 + max_retries = 3 attempts for each of the first three calls, none after.
    assert_eq!(server.hits(), 9);
    assert!(reasons[1].contains("HTTP 500"), "{}", reasons[1]);
    for r in &reasons[2..] {
        assert!(
            r.contains("circuit breaker open after 3 consecutive model failures"),
            "{r}"
        );
        assert!(r.contains("used the heuristic advisor"), "{r}");
    }
    let s = guard.status();
    assert!(s.open);
    assert_eq!((s.admitted, s.refused), (3, 3));
}

#[test]
fn a_success_resets_the_breaker_count() {
    let server = TestServer::start(|k, _| {
        if k % 3 == 2 {
            Reply::json(200, &openai_reply("m", NN1_PAPER_REPLY, 1, 1))
        } else {
            Reply::status(400, "bad")
        }
    });
    let agent = LlmInterpreter::new(OpenAiCompatible::new(openai(&server)).unwrap());
    for _ in 0..6 {
        let _ = agent.interpret(NN1, &nn1_plant()).unwrap();
    }
    // Two failures, one success, two failures, one success: never three in a row.
    assert!(!agent.guard().status().open);
    assert_eq!(server.hits(), 6);
}

const KEY: &str = "sk-test-SECRET-0123456789abcdef";

fn assert_no_key(what: &str, text: &str) {
    assert!(!text.contains(KEY), "{what} holds the key: {text}");
    assert!(
        !text.contains("SECRET-0123"),
        "{what} holds part of the key: {text}"
    );
}

#[test]
fn an_echoing_server_never_gets_the_key_into_a_stored_or_printed_string() {
    // Before: the echoed `Authorization: Bearer <key>` came back verbatim in the raw
    // reply, the fallback reason and the cache.
    let cache = temp_dir("redact");
    for status in [200, 500] {
        let server = TestServer::start(move |_, _| Reply::Echo(status));
        let mut config = openai(&server);
        config.api_key = Some(KEY.into());
        config.http.cache_dir = Some(cache.clone());
        config.http.max_retries = 0;
        let debug = format!("{config:?}");
        assert_no_key("the config's Debug", &debug);
        let agent = LlmInterpreter::new(OpenAiCompatible::new(config).unwrap());
        let out = agent.interpret(NN1, &nn1_plant()).unwrap();
        // The key did reach the server, so the test would see a leak.
        assert_eq!(
            server.received()[0].header("authorization"),
            Some(format!("Bearer {KEY}").as_str())
        );
        let json = serde_json::to_string(&out).unwrap();
        assert_no_key("the interpretation", &json);
        if status == 200 {
            assert!(json.contains("Bearer [redacted]"), "{json}");
        }
        assert!(out.fallback.is_some(), "an echo is no requirement");
        let advisor = LlmAdvisor::new({
            let mut c = openai(&server);
            c.api_key = Some(KEY.into());
            c.http.max_retries = 0;
            OpenAiCompatible::new(c).unwrap()
        });
        let a = advisor.advise(&Nn1State::new().request()).unwrap();
        assert_no_key("the advice", &serde_json::to_string(&a).unwrap());
    }
    let mut entries = 0;
    for f in std::fs::read_dir(&cache).unwrap() {
        let text = std::fs::read_to_string(f.unwrap().path()).unwrap();
        assert_no_key("a cache entry", &text);
        entries += 1;
    }
    assert_eq!(entries, 1, "the 200 echo is cached, redacted");
    let _ = std::fs::remove_dir_all(&cache);
}

#[test]
fn a_key_in_the_urls_user_info_is_redacted() {
    // Before: "transport error talking to http://user:<key>@127.0.0.1:1/v1/...".
    let mut config = s2c_agent::OpenAiConfig::for_model("m");
    config.api_key_env = None;
    config.base_url = format!("http://user:{KEY}@127.0.0.1:1/v1");
    config.http.max_retries = 0;
    config.http.timeout = Duration::from_secs(2);
    assert_no_key("the config's Debug", &format!("{config:?}"));
    let agent = LlmInterpreter::new(OpenAiCompatible::new(config).unwrap());
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    let why = out.fallback.unwrap();
    assert_no_key("the fallback reason", &why);
    assert!(why.contains("[redacted]@127.0.0.1:1"), "{why}");
    // And through a spec string, in a configuration error.
    let e = s2c_agent::backend_from_spec(&format!("frob:m@http://u:{KEY}@h"))
        .err()
        .unwrap()
        .to_string();
    assert_no_key("a spec error", &e);
}

fn interpret_with_reply(reply: &str) -> s2c_agent::Interpretation {
    let text = reply.to_string();
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", &text, 1, 1)));
    LlmInterpreter::new(OpenAiCompatible::new(openai(&server)).unwrap())
        .interpret(NN1, &nn1_plant())
        .unwrap()
}

#[test]
fn llm_values_that_contradict_the_text_fall_back() {
    // Before: each of these was accepted as the requirements of the run.
    let paper: serde_json::Value = serde_json::from_str(NN1_PAPER_REPLY).unwrap();
    let with = |key: &str, field: &str, v: serde_json::Value| {
        let mut r = paper.clone();
        r[key][field] = v;
        r.to_string()
    };
    let mut without_hinf = paper.clone();
    without_hinf
        .as_object_mut()
        .unwrap()
        .remove("h_infinity_norm");
    for (reply, says) in [
        (
            with("h_infinity_norm", "target", serde_json::json!(1e-9)),
            "h_infinity_norm.target",
        ),
        (
            with("h_infinity_norm", "target", serde_json::json!(1e308)),
            "h_infinity_norm.target",
        ),
        (
            with("h_infinity_norm", "target", serde_json::json!(2.0)),
            "the text reads as 20",
        ),
        (
            with("decay_rate", "target", serde_json::json!(1e300)),
            "decay_rate.target",
        ),
        (
            with("settling_time", "target", serde_json::json!(16000)),
            "settling_time.target",
        ),
        (
            with("settling_time", "slack", serde_json::json!(1e300)),
            "settling_time.slack",
        ),
        (without_hinf.to_string(), "has none"),
    ] {
        let out = interpret_with_reply(&reply);
        assert_eq!(out.provenance, Provenance::RuleBased, "{reply}");
        assert_eq!(
            out.requirements,
            RuleBasedInterpreter.parse(NN1).unwrap(),
            "{reply}"
        );
        let why = out.fallback.unwrap();
        assert!(why.contains(says), "{reply}: {why}");
        assert!(why.contains("used the rule-based interpreter"), "{why}");
    }
    // The paper's own answer agrees with the text and is used.
    let out = interpret_with_reply(NN1_PAPER_REPLY);
    assert_eq!(out.fallback, None);
    assert_eq!(
        out.requirements,
        Requirements::from_json(NN1_PAPER_REPLY).unwrap()
    );
}

#[test]
fn a_requirement_the_rules_cannot_read_must_be_a_number_of_the_text() {
    use s2c_agent::llm::check_against_text;
    // The rules refuse the whole text (an unsupported metric), so only the numbers of
    // the text, in their units, are there to check against.
    let text = "phase margin 45 degrees and H-infinity norm below 26 dB, settle in 250 ms";
    assert!(RuleBasedInterpreter.parse(text).is_err());
    let ok = Requirements::from_json(
        r#"{"h_infinity_norm": {"target": 19.95}, "settling_time": {"target": 0.25}}"#,
    )
    .unwrap();
    check_against_text(&ok, text, None).unwrap();
    let bad = Requirements::from_json(r#"{"h_infinity_norm": {"target": 7}}"#).unwrap();
    let e = check_against_text(&bad, text, None).unwrap_err();
    assert!(
        matches!(e, AgentError::TextMismatch { ref field, .. } if field == "h_infinity_norm.target"),
        "{e}"
    );
}

fn advise_with_reply(reply: String) -> (s2c_agent::Advice, usize) {
    let st = Nn1State::new();
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", &reply, 1, 1)));
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let a = agent.advise(&st.request()).unwrap();
    (a, server.hits())
}

#[test]
fn a_false_stop_claim_is_ignored_and_recorded() {
    // Before: "requirements_met" stopped the loop with the overshoot still violated.
    for (claim, says) in [
        (
            "requirements_met",
            "the last design violates settling_time, overshoot",
        ),
        ("no_improvement", "1 design(s) so far"),
    ] {
        let reply = format!(
            r#"{{"target_updates": [], "requirement_relaxations": [], "stop": "{claim}", "rationale": "done"}}"#
        );
        let (a, _) = advise_with_reply(reply);
        let heuristic = s2c_agent::HeuristicAdvisor::default()
            .advise(&Nn1State::new().request())
            .unwrap();
        assert_eq!(a.proposal, heuristic.proposal, "{claim}");
        let why = a.fallback.unwrap();
        assert!(
            why.contains(&format!("stop claim `{claim}` is false")),
            "{why}"
        );
        assert!(why.contains(says), "{why}");
    }
    // A true claim stands: "limitation_identified" is the model's judgement to make.
    let (a, _) = advise_with_reply(
        r#"{"target_updates": [], "stop": "limitation_identified", "rationale": "r"}"#.into(),
    );
    assert_eq!(a.fallback, None);
}

#[test]
fn duplicated_and_overlong_update_lists_are_cut_down() {
    // Before: 100 copies of one update were 99 guardrail rejections, and the whole
    // proposal fell back with a reason of 99 items.
    let st = Nn1State::new();
    let alpha = st.targets_alpha();
    let item = format!(
        r#"{{"field": "alpha", "value": {}, "reason": "{}"}}"#,
        alpha * 0.95,
        "x".repeat(300)
    );
    let items = vec![item; 100].join(",");
    let reply = format!(
        r#"{{"target_updates": [{items}], "stop": null, "rationale": "{}"}}"#,
        "y".repeat(5000)
    );
    let (a, _) = advise_with_reply(reply);
    assert_eq!(a.fallback, None);
    assert_eq!(a.proposal.target_updates.len(), 1);
    assert_eq!(a.proposal.target_updates[0].field, TargetField::Alpha);
    assert!(a.proposal.target_updates[0].reason.chars().count() <= 201);
    assert!(a.proposal.rationale.chars().count() < 1100);
    assert!(
        a.proposal
            .rationale
            .contains("dropped 99 duplicate or excess item(s)"),
        "{}",
        &a.proposal.rationale[a.proposal.rationale.len() - 80..]
    );
}

/// The controller structure through the model (issue 16): a quoted request that is in the
/// text is used; a quote the text does not contain, or a kind that is none of the two, is
/// an answer not used, and the rules' reading of the text stands.
#[test]
fn the_models_controller_structure_is_checked_against_the_text() {
    use s2c_agent::structure::ControllerKind;
    let text = format!("{NN1} Only the outputs are measured.");
    let ask = |controller: serde_json::Value| {
        let mut reply: serde_json::Value = serde_json::from_str(NN1_PAPER_REPLY).unwrap();
        reply["controller"] = controller;
        let reply = reply.to_string();
        let server =
            TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", &reply, 1, 1)));
        LlmInterpreter::new(OpenAiCompatible::new(openai(&server)).unwrap())
            .interpret(&text, &nn1_plant())
            .unwrap()
    };
    let good = ask(
        serde_json::json!({"kind": "output_feedback", "quote": "only the outputs are measured"}),
    );
    assert!(good.fallback.is_none(), "{:?}", good.fallback);
    assert_ne!(good.provenance, Provenance::RuleBased);
    let c = good.controller.unwrap();
    assert_eq!(c.kind, ControllerKind::OutputFeedback);
    assert_eq!(c.quote, "only the outputs are measured");
    for (bad, says) in [
        (
            serde_json::json!({"kind": "state_feedback", "quote": "every state is measured"}),
            "controller.quote",
        ),
        (
            serde_json::json!({"kind": "pid", "quote": "Only the outputs are measured"}),
            "controller.kind",
        ),
        (
            serde_json::json!({"kind": "output_feedback"}),
            "controller.quote",
        ),
    ] {
        let out = ask(bad.clone());
        let why = out.fallback.unwrap_or_default();
        assert!(why.contains(says), "{bad}: {why}");
        assert_eq!(out.provenance, Provenance::RuleBased, "{bad}");
        // The rules read the same text: output feedback, quoted in the text's own case.
        let c = out.controller.unwrap();
        assert_eq!(c.kind, ControllerKind::OutputFeedback, "{bad}");
        assert_eq!(c.quote, "Only the outputs are measured");
    }
    // A model that names no structure leaves the rules' reading.
    let none = ask(serde_json::Value::Null);
    assert!(none.fallback.is_none());
    assert_eq!(
        none.controller.unwrap().kind,
        ControllerKind::OutputFeedback
    );
}
