//! The LLM agents over real HTTP against a local server speaking the OpenAI and
//! Anthropic wire formats: success, fenced replies, invalid JSON, schema and guardrail
//! violations, retries, bounded 429s, timeouts, oversized bodies, missing keys, and the
//! response cache. Each failure case checks the fallback reason and the usage.

use std::time::Duration;

use crate::common::{
    anthropic_reply, nn1_plant, openai_reply, temp_dir, Reply, TestServer, NN1, NN1_PAPER_REPLY,
};
use s2c_adapt::{
    DesignMemory, DesignRecord, DesignTargets, Measurements, Requirements, SynthesisStatus,
    TargetField,
};
use s2c_agent::{
    AdviceRequest, AgentError, Anthropic, AnthropicConfig, ChatBackend, ChatRequest, Completion,
    DesignAdvisor, HeuristicAdvisor, HttpOptions, LlmAdvisor, LlmInterpreter, Message,
    OpenAiCompatible, OpenAiConfig, PlantSummary, Provenance, RuleBasedInterpreter,
    SpecInterpreter, Usage,
};

/// A model answer that differs from the rule-based reading, so that success and
/// fallback can be told apart: the text's numbers (a reply that contradicts them falls
/// back, see `llm_values_that_contradict_the_text_fall_back`), other priorities and
/// slacks.
const OTHER_REPLY: &str = r#"{"overshoot": {"target": 0.1, "priority": "critical", "slack": 0.01},
  "settling_time": {"target": 16, "priority": "low", "slack": 1},
  "h_infinity_norm": {"target": 20, "priority": "medium", "slack": 1},
  "decay_rate": {"target": 0.25, "priority": "low"}}"#;

pub(crate) fn openai(server: &TestServer) -> OpenAiConfig {
    OpenAiConfig {
        base_url: format!("{}/v1", server.url()),
        model: "qwen2.5:72b".into(),
        api_key_env: None,
        api_key: Some("test-key".into()),
        http: HttpOptions {
            timeout: Duration::from_millis(1500),
            max_retries: 2,
            backoff: Duration::from_millis(5),
            max_backoff: Duration::from_millis(20),
            max_response_bytes: 64 * 1024,
            cache_dir: None,
        },
        reasoning_model: false,
        provider: "vllm".into(),
    }
}

fn interp(server: &TestServer) -> LlmInterpreter<OpenAiCompatible> {
    LlmInterpreter::new(OpenAiCompatible::new(openai(server)).unwrap())
}

fn rule_based(text: &str) -> Requirements {
    RuleBasedInterpreter.parse(text).unwrap()
}

#[test]
fn openai_success_uses_the_model_answer() {
    let server = TestServer::start(|_, _| {
        Reply::json(
            200,
            &openai_reply("qwen2.5-72b-instruct", OTHER_REPLY, 812, 96),
        )
    });
    let agent = interp(&server);
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(
        out.requirements,
        Requirements::from_json(OTHER_REPLY).unwrap()
    );
    assert_eq!(
        out.provenance,
        Provenance::Llm {
            model: "qwen2.5-72b-instruct".into()
        }
    );
    assert_eq!(out.provenance.to_string(), "llm:qwen2.5-72b-instruct");
    assert_eq!(out.raw_reply.as_deref(), Some(OTHER_REPLY));
    assert_eq!(out.fallback, None);
    assert_eq!((out.usage.calls, out.usage.cache_hits), (1, 0));
    assert_eq!(
        (out.usage.prompt_tokens, out.usage.completion_tokens),
        (812, 96)
    );
    assert!(out.usage.latency_seconds.is_finite() && out.usage.latency_seconds >= 0.0);
    assert_eq!(agent.usage(), out.usage);
    assert_eq!(agent.backend().usage(), out.usage);
    // The wire request: path, auth, model, messages, temperature 0, JSON mode.
    let got = server.received();
    assert_eq!(got.len(), 1);
    assert_eq!(
        (got[0].method.as_str(), got[0].path.as_str()),
        ("POST", "/v1/chat/completions")
    );
    assert_eq!(got[0].header("authorization"), Some("Bearer test-key"));
    let body = got[0].json();
    assert_eq!(body["model"], "qwen2.5:72b");
    assert_eq!(body["temperature"], 0.0);
    assert_eq!(body["response_format"]["type"], "json_object");
    assert_eq!(body["messages"][0]["role"], "system");
    assert_eq!(body["messages"][1]["role"], "user");
    let user = body["messages"][1]["content"].as_str().unwrap();
    assert!(user.contains(NN1) && user.contains("Plant NN1"), "{user}");
}

#[test]
fn nn1_reply_of_the_paper_gives_the_paper_values() {
    let server = TestServer::start(|_, _| {
        Reply::json(200, &openai_reply("gpt-5", NN1_PAPER_REPLY, 900, 120))
    });
    let out = interp(&server).interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(
        out.requirements,
        Requirements::from_json(NN1_PAPER_REPLY).unwrap()
    );
    // The paper's LLM answer and the rule-based reading agree on NN1 (docs/method.md §7).
    assert_eq!(out.requirements, rule_based(NN1));
    assert_eq!(out.provenance.to_string(), "llm:gpt-5");
}

#[test]
fn reply_in_a_code_fence_is_accepted() {
    let fenced =
        format!("Here is the specification:\n\n```json\n{OTHER_REPLY}\n```\n\nLet me know.");
    let f2 = fenced.clone();
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", &f2, 10, 20)));
    let out = interp(&server).interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(
        out.requirements,
        Requirements::from_json(OTHER_REPLY).unwrap()
    );
    assert_eq!(out.fallback, None);
    assert_eq!(out.raw_reply.as_deref(), Some(fenced.as_str()));
    assert_eq!(out.usage.calls, 1);
}

#[test]
fn invalid_json_falls_back_to_the_rules() {
    let junk = "I think the overshoot should be about ten percent {settling: 16";
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", junk, 30, 12)));
    let agent = interp(&server);
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.requirements, rule_based(NN1));
    assert_eq!(out.provenance, Provenance::RuleBased);
    assert_eq!(out.raw_reply.as_deref(), Some(junk));
    let why = out.fallback.unwrap();
    assert!(
        why.contains("invalid JSON") && why.contains("rule-based"),
        "{why}"
    );
    assert_eq!(
        out.usage,
        Usage {
            calls: 1,
            cache_hits: 0,
            prompt_tokens: 30,
            completion_tokens: 12,
            latency_seconds: out.usage.latency_seconds
        }
    );
    assert_eq!(agent.usage(), out.usage);
}

#[test]
fn negative_target_is_a_schema_violation_and_falls_back() {
    let bad = r#"{"overshoot": {"target": -0.1, "priority": "high", "slack": 0.05}}"#;
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", bad, 40, 15)));
    let out = interp(&server).interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.requirements, rule_based(NN1));
    assert_eq!(out.provenance, Provenance::RuleBased);
    let why = out.fallback.unwrap();
    assert!(
        why.contains("schema violation") && why.contains("overshoot.target"),
        "{why}"
    );
    assert_eq!(
        (
            out.usage.calls,
            out.usage.prompt_tokens,
            out.usage.completion_tokens
        ),
        (1, 40, 15)
    );
}

#[test]
fn http_500_then_200_is_retried() {
    let server = TestServer::start(|k, _| {
        if k == 0 {
            Reply::status(500, r#"{"error": {"message": "upstream overloaded"}}"#)
        } else {
            Reply::json(200, &openai_reply("m", OTHER_REPLY, 50, 20))
        }
    });
    let out = interp(&server).interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.fallback, None);
    assert_eq!(
        out.requirements,
        Requirements::from_json(OTHER_REPLY).unwrap()
    );
    assert_eq!(server.hits(), 2);
    assert_eq!(
        (
            out.usage.calls,
            out.usage.prompt_tokens,
            out.usage.completion_tokens
        ),
        (2, 50, 20)
    );
}

#[test]
fn repeated_429_is_bounded_then_falls_back() {
    let server = TestServer::start(|_, _| {
        Reply::status(429, r#"{"error": {"message": "rate limit"}}"#)
            .with_header("Retry-After", "0")
    });
    let agent = interp(&server); // max_retries = 2
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(server.hits(), 3, "1 request + 2 retries, then stop");
    assert_eq!(out.provenance, Provenance::RuleBased);
    assert_eq!(out.requirements, rule_based(NN1));
    assert_eq!(out.raw_reply, None);
    let why = out.fallback.unwrap();
    assert!(
        why.contains("HTTP 429") && why.contains("3 attempt"),
        "{why}"
    );
    assert_eq!(
        (
            out.usage.calls,
            out.usage.prompt_tokens,
            out.usage.completion_tokens
        ),
        (3, 0, 0)
    );
    // The backend itself reports the bounded failure as an error.
    match agent.backend().complete(&agent.request(NN1, &nn1_plant())) {
        Err(AgentError::Http {
            status: 429,
            attempts: 3,
            ..
        }) => {}
        other => panic!("expected HTTP 429 after 3 attempts, got {other:?}"),
    }
    assert_eq!(agent.backend().usage().calls, 6);
}

/// One "hello" request to the OpenAI-shaped backend of `server`.
fn complete_hello(server: &TestServer) -> Completion {
    let backend = OpenAiCompatible::new(openai(server)).unwrap();
    let req = ChatRequest {
        messages: vec![Message::user("hello")],
        ..ChatRequest::default()
    };
    backend.complete(&req).unwrap()
}

/// A `Retry-After` of 1e20 s (about 3·10¹² years) is larger than any `Duration`; it must
/// be capped at `max_backoff` (20 ms here), not converted blindly (which panics).
#[test]
fn huge_retry_after_on_429_is_capped_and_the_retry_succeeds() {
    let server = TestServer::start(|k, _| {
        if k == 0 {
            Reply::status(429, r#"{"error": {"message": "rate limit"}}"#)
                .with_header("Retry-After", "1e20")
        } else {
            Reply::json(200, &openai_reply("m", OTHER_REPLY, 50, 20))
        }
    });
    let c = complete_hello(&server);
    assert_eq!(c.text, OTHER_REPLY);
    assert_eq!(server.hits(), 2, "one 429, then the retry");
    assert_eq!((c.usage.calls, c.usage.prompt_tokens), (2, 50));
}

/// `Retry-After` means nothing on a success; a nonsense value there is ignored.
#[test]
fn retry_after_on_a_200_is_ignored() {
    let server = TestServer::start(|_, _| {
        Reply::json(200, &openai_reply("m", OTHER_REPLY, 50, 20)).with_header("Retry-After", "1e20")
    });
    let c = complete_hello(&server);
    assert_eq!(c.text, OTHER_REPLY);
    assert_eq!((server.hits(), c.usage.calls), (1, 1));
}

#[test]
fn silent_server_times_out_and_falls_back() {
    // The server holds the connection for 20 s; without the client's timeout the
    // read would end with the server's close (a transport error), not a timeout.
    let server = TestServer::start(|_, _| Reply::Hang(Duration::from_secs(20)));
    let mut c = openai(&server);
    c.http.timeout = Duration::from_millis(300);
    let agent = LlmInterpreter::new(OpenAiCompatible::new(c).unwrap());
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.provenance, Provenance::RuleBased);
    let why = out.fallback.unwrap();
    assert!(why.starts_with("timeout after 0.3 s"), "{why}");
    // Timeouts are not retried.
    assert_eq!(server.hits(), 1);
    assert_eq!((out.usage.calls, out.usage.prompt_tokens), (1, 0));
}

#[test]
fn oversized_body_is_rejected() {
    let big = "x".repeat(200 * 1024);
    let b2 = big.clone();
    let server = TestServer::start(move |k, _| {
        let body = openai_reply("m", &b2, 1, 1).to_string().into_bytes();
        if k % 2 == 0 {
            Reply::Http(200, Vec::new(), body)
        } else {
            Reply::Undeclared(200, body)
        }
    });
    let agent = interp(&server); // limit 64 KiB
                                 // Declared Content-Length over the limit.
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    let why = out.fallback.unwrap();
    assert!(why.contains("exceeds the limit of 65536 bytes"), "{why}");
    assert_eq!(out.provenance, Provenance::RuleBased);
    assert_eq!((out.usage.calls, out.usage.completion_tokens), (1, 0));
    // No Content-Length: the limit applies while reading.
    match agent.backend().complete(&agent.request(NN1, &nn1_plant())) {
        Err(AgentError::ResponseTooLarge { limit: 65536, .. }) => {}
        other => panic!("expected ResponseTooLarge, got {other:?}"),
    }
    assert_eq!(server.hits(), 2);
}

#[test]
fn missing_api_key_variable_is_a_configuration_error() {
    let var = "S2C_AGENT_TEST_KEY_THAT_IS_NEVER_SET";
    assert!(std::env::var_os(var).is_none());
    let c = OpenAiConfig {
        api_key_env: Some(var.into()),
        ..OpenAiConfig::for_model("gpt-5-mini")
    };
    match OpenAiCompatible::new(c) {
        Err(AgentError::Config { setting, message }) => {
            assert_eq!(setting, "api_key_env");
            assert!(message.contains(var), "{message}");
        }
        other => panic!("expected a configuration error, got {other:?}"),
    }
    let c = AnthropicConfig {
        api_key_env: Some(var.into()),
        ..AnthropicConfig::default()
    };
    let e = Anthropic::new(c).unwrap_err().to_string();
    assert!(e.contains(var) && e.contains("api_key_env"), "{e}");
    // Through a spec string, when the real variable is absent on this machine.
    if std::env::var_os("DEEPSEEK_API_KEY").is_none() {
        let e = s2c_agent::interpreter_from_spec("deepseek:deepseek-chat")
            .err()
            .unwrap();
        assert!(e.to_string().contains("DEEPSEEK_API_KEY"), "{e}");
    }
}

#[test]
fn cache_answers_an_identical_request_without_http() {
    let server =
        TestServer::start(|_, _| Reply::json(200, &openai_reply("m", OTHER_REPLY, 70, 30)));
    let dir = temp_dir("cache");
    let mut c = openai(&server);
    c.http.cache_dir = Some(dir.clone());
    let agent = LlmInterpreter::new(OpenAiCompatible::new(c.clone()).unwrap());
    let first = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(server.hits(), 1);
    assert_eq!((first.usage.calls, first.usage.cache_hits), (1, 0));
    let second = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(
        server.hits(),
        1,
        "the second identical request made an HTTP call"
    );
    assert_eq!(second.requirements, first.requirements);
    assert_eq!(second.raw_reply, first.raw_reply);
    assert_eq!(second.provenance, first.provenance);
    assert_eq!(
        second.usage,
        Usage {
            calls: 0,
            cache_hits: 1,
            prompt_tokens: 0,
            completion_tokens: 0,
            latency_seconds: 0.0
        }
    );
    // A fresh backend over the same directory (a new run) hits the cache too.
    let again = LlmInterpreter::new(OpenAiCompatible::new(c).unwrap());
    let third = again.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(server.hits(), 1);
    assert_eq!(third.usage.cache_hits, 1);
    // A different request misses.
    let _ = agent.interpret("overshoot below 5%", &nn1_plant()).unwrap();
    assert_eq!(server.hits(), 2);
    let total = agent.usage();
    assert_eq!(
        (total.calls, total.cache_hits, total.prompt_tokens),
        (2, 1, 140)
    );
    // Cache files are named by a 64-hex-digit SHA-256.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    for n in names {
        let stem = n.strip_suffix(".json").unwrap();
        assert!(
            stem.len() == 64 && stem.chars().all(|c| c.is_ascii_hexdigit()),
            "{n}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn anthropic_wire_format_and_usage() {
    let server = TestServer::start(|k, _| {
        if k == 0 {
            Reply::status(
                529,
                r#"{"type": "error", "error": {"type": "overloaded_error", "message": "Overloaded"}}"#,
            )
        } else {
            Reply::json(
                200,
                &anthropic_reply(
                    "claude-sonnet-4-5-20250929",
                    &format!("```\n{OTHER_REPLY}\n```"),
                    700,
                    80,
                ),
            )
        }
    });
    let c = AnthropicConfig {
        base_url: server.url(),
        model: "claude-sonnet-4-5".into(),
        api_key_env: None,
        api_key: Some("sk-ant-test".into()),
        http: HttpOptions {
            timeout: Duration::from_millis(1500),
            max_retries: 1,
            backoff: Duration::from_millis(5),
            max_backoff: Duration::from_millis(20),
            max_response_bytes: 64 * 1024,
            cache_dir: None,
        },
        ..AnthropicConfig::default()
    };
    let agent = LlmInterpreter::new(Anthropic::new(c).unwrap());
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.fallback, None);
    assert_eq!(out.provenance.to_string(), "llm:claude-sonnet-4-5-20250929");
    assert_eq!(
        out.requirements,
        Requirements::from_json(OTHER_REPLY).unwrap()
    );
    assert_eq!(
        (
            out.usage.calls,
            out.usage.prompt_tokens,
            out.usage.completion_tokens
        ),
        (2, 700, 80)
    );
    let got = server.received();
    assert_eq!(got[1].path, "/v1/messages");
    assert_eq!(got[1].header("x-api-key"), Some("sk-ant-test"));
    assert_eq!(got[1].header("anthropic-version"), Some("2023-06-01"));
    let body = got[1].json();
    assert!(body["system"].as_str().unwrap().contains("JSON object"));
    assert_eq!(body["messages"].as_array().unwrap().len(), 1);
    assert_eq!(body["messages"][0]["role"], "user");
    assert_eq!(body["max_tokens"], 4096);
}

#[test]
fn anthropic_missing_text_is_a_schema_error() {
    let server = TestServer::start(|_, _| {
        Reply::json(
            200,
            &serde_json::json!({
        "id": "msg", "type": "message", "role": "assistant", "model": "claude",
        "content": [], "stop_reason": "end_turn", "usage": {"input_tokens": 5, "output_tokens": 0}}),
        )
    });
    let c = AnthropicConfig {
        base_url: server.url(),
        api_key: Some("k".into()),
        http: HttpOptions {
            timeout: Duration::from_millis(1500),
            ..HttpOptions::default()
        },
        ..AnthropicConfig::default()
    };
    let agent = LlmInterpreter::new(Anthropic::new(c).unwrap());
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    let why = out.fallback.unwrap();
    assert!(
        why.contains("schema violation in Anthropic message"),
        "{why}"
    );
    assert_eq!(out.usage.calls, 1);
}

#[test]
fn reasoning_models_get_no_temperature() {
    let c = OpenAiConfig {
        api_key: Some("k".into()),
        ..OpenAiConfig::for_model("gpt-5-mini")
    };
    assert!(c.reasoning_model);
    let b = OpenAiCompatible::new(c).unwrap();
    let body = b.request_body(&ChatRequest {
        messages: vec![Message::user("hi")],
        max_tokens: Some(500),
        ..ChatRequest::default()
    });
    assert!(body.get("temperature").is_none(), "{body}");
    assert_eq!(body["max_completion_tokens"], 500);
    assert!(body.get("response_format").is_none());
}

// ---------------------------------------------------------------------------------------
// The advisor

/// NN1 after iteration 0 of the paper's table: γ 14.64, OS 93.9 %, T_s 18.6 s.
pub(crate) struct Nn1State {
    req: Requirements,
    targets: DesignTargets,
    memory: DesignMemory,
    plant: PlantSummary,
}

impl Nn1State {
    pub(crate) fn new() -> Self {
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
        Self {
            req,
            targets,
            memory,
            plant: nn1_plant(),
        }
    }

    pub(crate) fn targets_alpha(&self) -> f64 {
        self.targets.alpha()
    }

    pub(crate) fn request(&self) -> AdviceRequest<'_> {
        AdviceRequest {
            requirements: &self.req,
            targets: &self.targets,
            violations: &self.memory.last().unwrap().violations,
            memory: &self.memory,
            iteration: 1,
            plant: &self.plant,
        }
    }
}

#[test]
fn advisor_accepts_a_valid_model_proposal() {
    let st = Nn1State::new();
    let alpha = st.targets.alpha();
    let proposal = format!(
        r#"Diagnosis first. {{"target_updates": [{{"field": "alpha", "value": {}, "reason": "trade speed for damping"}}],
            "requirement_relaxations": [], "stop": null, "rationale": "overshoot dominates"}}"#,
        alpha * 0.93
    );
    let server = TestServer::start(move |_, _| {
        Reply::json(200, &openai_reply("gpt-5", &proposal, 1500, 200))
    });
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let out = agent.advise(&st.request()).unwrap();
    assert_eq!(out.fallback, None);
    assert_eq!(out.proposer.to_string(), "llm:gpt-5");
    assert_eq!(out.proposal.target_updates.len(), 1);
    assert_eq!(out.proposal.target_updates[0].field, TargetField::Alpha);
    approx::assert_relative_eq!(
        out.proposal.target_updates[0].value,
        alpha * 0.93,
        max_relative = 1e-12
    );
    assert_eq!(
        (
            out.usage.calls,
            out.usage.prompt_tokens,
            out.usage.completion_tokens
        ),
        (1, 1500, 200)
    );
    // The prompt carries the violations and the band.
    let user = server.received()[0].json()["messages"][1]["content"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(user.contains("Iteration 1 (steps of 5-10 %"), "{user}");
    assert!(user.contains("overshoot: measured 0.939"), "{user}");
    assert!(user.contains("gamma 14.64"), "{user}");
}

#[test]
fn advisor_rejects_a_negative_target_and_falls_back() {
    let st = Nn1State::new();
    let bad = r#"{"target_updates": [{"field": "alpha", "value": -0.2, "reason": "oops"}], "stop": null, "rationale": ""}"#;
    let server = TestServer::start(move |_, _| Reply::json(200, &openai_reply("m", bad, 100, 10)));
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let out = agent.advise(&st.request()).unwrap();
    let heuristic = HeuristicAdvisor::default().advise(&st.request()).unwrap();
    assert_eq!(out.proposal, heuristic.proposal);
    assert_eq!(out.proposer, Provenance::RuleBased);
    assert_eq!(out.raw_reply.as_deref(), Some(bad));
    let why = out.fallback.unwrap();
    assert!(
        why.contains("guardrails") && why.contains("non_positive"),
        "{why}"
    );
    assert!(why.contains("heuristic"), "{why}");
    assert_eq!((out.usage.calls, out.usage.prompt_tokens), (1, 100));
    assert_eq!(agent.usage(), out.usage);
}

#[test]
fn advisor_schema_violation_and_transport_failure_fall_back() {
    let st = Nn1State::new();
    // Unknown field `updates` (the paper's own shape) is not our schema.
    let server = TestServer::start(|k, _| {
        if k == 0 {
            Reply::json(
                200,
                &openai_reply(
                    "m",
                    r#"{"updates": {"settling_time": {"target": 17}}}"#,
                    9,
                    9,
                ),
            )
        } else {
            Reply::status(400, r#"{"error": {"message": "bad request"}}"#)
        }
    });
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let out = agent.advise(&st.request()).unwrap();
    let why = out.fallback.unwrap();
    assert!(
        why.contains("schema violation") && why.contains("updates"),
        "{why}"
    );
    // A 400 is not retried.
    let out = agent.advise(&st.request()).unwrap();
    let why = out.fallback.unwrap();
    assert!(
        why.contains("HTTP 400") && why.contains("1 attempt"),
        "{why}"
    );
    assert_eq!(server.hits(), 2);
    assert_eq!(agent.usage().calls, 2);
    // Nobody listening: a transport error, then the heuristic.
    let dead = {
        let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        l.local_addr().unwrap().port()
    };
    let mut c = openai(&server);
    c.base_url = format!("http://127.0.0.1:{dead}/v1");
    let agent = LlmAdvisor::new(OpenAiCompatible::new(c).unwrap());
    let out = agent.advise(&st.request()).unwrap();
    let why = out.fallback.unwrap();
    assert!(why.contains("transport error"), "{why}");
    assert_eq!(out.usage.calls, 1);
}

#[test]
fn advisor_bad_iteration_is_an_error_not_a_fallback() {
    let st = Nn1State::new();
    let server = TestServer::start(|_, _| Reply::status(500, "{}"));
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let mut r = st.request();
    r.iteration = 0;
    assert!(matches!(agent.advise(&r), Err(AgentError::Adapt(_))));
    assert_eq!(server.hits(), 0);
}

#[test]
fn advisor_clamped_proposal_is_accepted_but_a_lowered_floor_is_not() {
    let st = Nn1State::new();
    let alpha = st.targets.alpha();
    // +25 % on α in iteration 1 is clamped to +10 % by the guardrails: still accepted,
    // as the heuristic's own steps would be (the Designer applies the clamp).
    let big = format!(
        r#"{{"target_updates": [{{"field": "alpha", "value": {}, "reason": "faster"}}], "rationale": "r"}}"#,
        alpha * 1.25
    );
    // γ_min proposed below the current floor 18 (the paper's iteration-1 floor): rejected.
    let low = r#"{"target_updates": [{"field": "gamma_min", "value": 10.0}], "rationale": "r"}"#;
    let server = TestServer::start(move |k, _| {
        let text = if k == 0 { big.clone() } else { low.to_string() };
        Reply::json(200, &openai_reply("m", &text, 3, 4))
    });
    let agent = LlmAdvisor::new(OpenAiCompatible::new(openai(&server)).unwrap());
    let out = agent.advise(&st.request()).unwrap();
    assert_eq!(out.fallback, None);
    approx::assert_relative_eq!(
        out.proposal.target_updates[0].value,
        alpha * 1.25,
        max_relative = 1e-12
    );
    let floored = DesignTargets::new(Some(20.0), 18.0, alpha, 0.1).unwrap();
    let mut r = st.request();
    r.targets = &floored;
    let out = agent.advise(&r).unwrap();
    let why = out.fallback.unwrap();
    assert!(why.contains("gamma_floor"), "{why}");
    assert_eq!(out.proposer, Provenance::RuleBased);
    assert_eq!(agent.usage().calls, 2);
    assert_eq!(agent.usage().completion_tokens, 8);
}

#[test]
fn unusable_cache_directory_is_reported_when_building() {
    let dir = temp_dir("cache-bad");
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let server = TestServer::start(|_, _| Reply::status(500, "{}"));
    let mut c = openai(&server);
    c.http.cache_dir = Some(file.join("sub"));
    match OpenAiCompatible::new(c) {
        Err(AgentError::Io { path, .. }) => assert!(path.ends_with("sub"), "{path}"),
        other => panic!("expected an I/O error, got {other:?}"),
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_transport_options_are_refused_naming_the_field() {
    // No server is contacted: validation happens when the backend is built.
    let cases = [
        (
            HttpOptions {
                timeout: Duration::ZERO,
                ..HttpOptions::default()
            },
            "timeout",
            "must be positive",
        ),
        (
            HttpOptions {
                max_response_bytes: 0,
                ..HttpOptions::default()
            },
            "max_response_bytes",
            "must be positive",
        ),
        (
            HttpOptions {
                max_retries: 21,
                ..HttpOptions::default()
            },
            "max_retries",
            "21 is too many (at most 20)",
        ),
    ];
    for (http, field, why) in cases {
        let expected = format!("configuration error in `{field}`: {why}");
        assert_eq!(http.validate().unwrap_err().to_string(), expected);
        let o = OpenAiConfig {
            api_key: Some("k".into()),
            http: http.clone(),
            ..OpenAiConfig::for_model("gpt-5-mini")
        };
        let e = OpenAiCompatible::new(o).unwrap_err().to_string();
        assert_eq!(e, expected);
        let a = AnthropicConfig {
            api_key: Some("k".into()),
            http,
            ..AnthropicConfig::default()
        };
        let e = Anthropic::new(a).unwrap_err().to_string();
        assert_eq!(e, expected);
    }
    // The boundary of the retry limit is accepted.
    let edge = HttpOptions {
        max_retries: 20,
        ..HttpOptions::default()
    };
    assert!(edge.validate().is_ok());
}

#[test]
fn config_debug_shows_the_transport_options_but_never_the_key() {
    let secret = "sk-do-not-print-0123456789";
    let http = HttpOptions {
        max_retries: 7,
        ..HttpOptions::default()
    };
    let o = OpenAiConfig {
        api_key: Some(secret.into()),
        http: http.clone(),
        ..OpenAiConfig::for_model("gpt-5-mini")
    };
    let a = AnthropicConfig {
        api_key: Some(secret.into()),
        http,
        ..AnthropicConfig::default()
    };
    for shown in [format!("{o:?}"), format!("{a:?}"), format!("{o:#?}")] {
        assert!(!shown.contains(secret), "{shown}");
        assert!(shown.contains("<redacted>"), "{shown}");
        assert!(
            shown.contains("http: HttpOptions") && shown.contains("max_retries: 7"),
            "{shown}"
        );
    }
    // The built backends keep the key out of their Debug output too.
    let shown = format!("{:?}", OpenAiCompatible::new(o).unwrap());
    assert!(
        !shown.contains(secret) && shown.contains("<redacted>"),
        "{shown}"
    );
    let shown = format!("{:?}", Anthropic::new(a).unwrap());
    assert!(
        !shown.contains(secret) && shown.contains("<redacted>"),
        "{shown}"
    );
}
