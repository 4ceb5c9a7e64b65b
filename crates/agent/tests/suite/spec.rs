//! Spec strings (with and without the `http` feature), provenance, usage arithmetic and
//! the blanket trait impls.

#[cfg(feature = "http")]
use crate::common::{openai_reply, Reply, TestServer};
use s2c_agent::{
    advisor_from_spec, backend_from_spec, interpreter_from_spec, AgentError, LlmInterpreter,
    PlantSummary, Provenance, RuleBasedInterpreter, SpecInterpreter, Usage,
};

const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/nn1-specint.replay.json"
);

fn config_error(spec: &str) -> String {
    match backend_from_spec(spec) {
        Err(e @ AgentError::Config { .. }) => e.to_string(),
        Err(e) => panic!("{spec:?}: expected a configuration error, got {e}"),
        Ok(b) => panic!(
            "{spec:?}: expected an error, got {:?}",
            b.map(|b| b.model())
        ),
    }
}

#[test]
fn none_gives_the_deterministic_agents() {
    assert!(backend_from_spec("none").unwrap().is_none());
    assert!(backend_from_spec("  ").unwrap().is_none());
    assert_eq!(interpreter_from_spec("none").unwrap().name(), "rule-based");
    assert_eq!(advisor_from_spec("none").unwrap().name(), "heuristic");
}

#[test]
fn bad_specs_are_clear_configuration_errors() {
    let e = config_error("gpt5");
    assert!(e.contains("PROVIDER:MODEL"), "{e}");
    let e = config_error("openrouter:some-model");
    assert!(
        e.contains("unknown provider \"openrouter\"") && e.contains("ollama"),
        "{e}"
    );
    let e = config_error("ollama:");
    assert!(e.contains("model name is empty"), "{e}");
    let e = config_error("ollama:m@");
    assert!(e.contains("URL after @ is empty"), "{e}");
    // The URL's scheme is checked by the HTTP backend itself.
    #[cfg(feature = "http")]
    {
        let e = config_error("vllm:m@ftp://host");
        assert!(e.contains("base_url"), "{e}");
        // A port out of range is refused here, not at the first call (issue 18: port
        // 99999 used to be accepted and then fall back on every call).
        for bad in [
            "vllm:m@http://127.0.0.1:99999",
            "vllm:m@http://h:0/v1",
            "vllm:m@http://h:x",
            "vllm:m@http://:8000",
        ] {
            let e = config_error(bad);
            assert!(
                e.contains("base_url") && (e.contains("port") || e.contains("no host")),
                "{bad}: {e}"
            );
        }
        for good in [
            "vllm:m@http://127.0.0.1:8000",
            "vllm:m@http://[::1]:8000/v1",
            "vllm:m@http://user:pw@h:443",
        ] {
            assert!(backend_from_spec(good).is_ok(), "{good}");
        }
    }
    let e = config_error("replay:");
    assert!(e.contains("replay:FILE"), "{e}");
    assert!(matches!(
        backend_from_spec("replay:/nonexistent/s2c/none.json"),
        Err(AgentError::Io { .. })
    ));
}

/// Every HTTP provider is known to the parser whatever the features; without `http` its
/// spec is a typed error naming the feature to turn on, never a panic or "unknown".
#[test]
fn http_specs_need_the_http_feature() {
    for spec in [
        "openai:gpt-5-mini",
        "deepseek:deepseek-chat",
        "together:meta-llama/Llama-3.3-70B-Instruct-Turbo",
        "vllm:Qwen/Qwen2.5-72B-Instruct@http://127.0.0.1:9",
        "ollama:qwen2.5:72b",
        "Anthropic:claude-sonnet-4-5",
    ] {
        let got = backend_from_spec(spec);
        if cfg!(feature = "http") {
            // Built, or refused for a missing API key variable: a configuration error.
            match got {
                Ok(b) => assert!(b.is_some(), "{spec}"),
                Err(e @ AgentError::Config { .. }) => {
                    assert!(e.to_string().contains("API key"), "{spec}: {e}")
                }
                Err(e) => panic!("{spec}: {e}"),
            }
            continue;
        }
        let provider = spec.split(':').next().unwrap().to_ascii_lowercase();
        match got {
            Err(
                ref e @ AgentError::FeatureDisabled {
                    spec: ref s,
                    provider: ref p,
                    feature,
                },
            ) => {
                assert_eq!(
                    (s.as_str(), p.as_str(), feature),
                    (spec, &*provider, "http")
                );
                let m = e.to_string();
                assert!(
                    m.contains("`http` feature of s2c-agent")
                        && m.contains("`llm` feature of s2c")
                        && m.contains(&format!("`{provider}`")),
                    "{m}"
                );
                assert!(!e.is_model_failure());
            }
            Err(e) => panic!("{spec}: expected FeatureDisabled, got {e}"),
            Ok(_) => panic!("{spec}: expected FeatureDisabled, got a backend"),
        }
        // The agents built from a spec say the same.
        assert!(matches!(
            interpreter_from_spec(spec).map(|_| ()),
            Err(AgentError::FeatureDisabled { .. })
        ));
        assert!(matches!(
            advisor_from_spec(spec).map(|_| ()),
            Err(AgentError::FeatureDisabled { .. })
        ));
    }
    // The deterministic agents and replays need no feature.
    assert_eq!(interpreter_from_spec("none").unwrap().name(), "rule-based");
    let replay = interpreter_from_spec(&format!("replay:{FIXTURE}")).unwrap();
    assert_eq!(replay.name(), "llm:gpt-5");
}

#[test]
#[cfg(feature = "http")]
fn local_servers_need_no_key_and_keep_colons_in_model_names() {
    let b = backend_from_spec("ollama:qwen2.5:72b@http://127.0.0.1:11434")
        .unwrap()
        .unwrap();
    assert_eq!(b.model(), "qwen2.5:72b");
    let b = backend_from_spec("ollama:llama3.1:8b").unwrap().unwrap();
    assert_eq!(b.model(), "llama3.1:8b");
}

#[test]
#[cfg(feature = "http")]
fn spec_url_reaches_the_server_with_v1_appended_once() {
    let server = TestServer::start(|_, _| {
        Reply::json(
            200,
            &openai_reply(
                "qwen2.5:72b",
                r#"{"overshoot": {"target": 0.1, "slack": 0.02}}"#,
                5,
                5,
            ),
        )
    });
    for spec in [
        format!("ollama:qwen2.5:72b@{}", server.url()),
        format!("vllm:Qwen/Qwen2.5-72B-Instruct@{}/v1", server.url()),
    ] {
        let agent = interpreter_from_spec(&spec).unwrap();
        let out = agent
            .interpret("overshoot below 10%", &PlantSummary::default())
            .unwrap();
        assert_eq!(out.fallback, None, "{spec}");
        assert_eq!(out.provenance.to_string(), "llm:qwen2.5:72b");
        assert_eq!(agent.usage().calls, 1);
    }
    let paths: Vec<String> = server.received().into_iter().map(|r| r.path).collect();
    assert_eq!(paths, ["/v1/chat/completions", "/v1/chat/completions"]);
    let models: Vec<String> = server
        .received()
        .iter()
        .map(|r| r.json()["model"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(models, ["qwen2.5:72b", "Qwen/Qwen2.5-72B-Instruct"]);
}

#[test]
fn provenance_and_usage() {
    let p = Provenance::Llm {
        model: "gpt-5".into(),
    };
    assert_eq!(serde_json::to_string(&p).unwrap(), "\"llm:gpt-5\"");
    assert_eq!(
        serde_json::to_string(&Provenance::RuleBased).unwrap(),
        "\"rule-based\""
    );
    let back: Provenance = serde_json::from_str("\"llm:qwen2.5:72b\"").unwrap();
    assert_eq!(
        back,
        Provenance::Llm {
            model: "qwen2.5:72b".into()
        }
    );
    assert!(serde_json::from_str::<Provenance>("\"gpt\"").is_err());
    assert!(serde_json::from_str::<Provenance>("\"Rule-Based\"").is_err());
    assert!(serde_json::from_str::<Provenance>("{\"Llm\": {\"model\": \"m\"}}").is_err());
    let a = Usage {
        calls: 1,
        cache_hits: 0,
        prompt_tokens: 10,
        completion_tokens: 5,
        latency_seconds: 0.5,
    };
    let b = Usage {
        calls: 2,
        cache_hits: 1,
        prompt_tokens: 1,
        completion_tokens: 2,
        latency_seconds: 0.25,
    };
    let mut c = a;
    c += b;
    assert_eq!(c, a + b);
    assert_eq!(
        (c.calls, c.cache_hits, c.prompt_tokens, c.completion_tokens),
        (3, 1, 11, 7)
    );
    approx::assert_relative_eq!(c.latency_seconds, 0.75);
    assert_eq!(c.total_tokens(), 18);
    assert_eq!([a, b].into_iter().sum::<Usage>(), c);
}

#[test]
fn blanket_impls_forward() {
    fn takes<I: SpecInterpreter>(i: I) -> String {
        i.name()
    }
    let r = RuleBasedInterpreter;
    assert_eq!(takes::<&RuleBasedInterpreter>(&r), "rule-based");
    let boxed: Box<dyn SpecInterpreter> = Box::new(r);
    assert_eq!(takes(&boxed), "rule-based");
    assert_eq!(takes(boxed), "rule-based");
    // An LLM agent over a borrowed, boxed backend (a replay: no feature needed).
    let b = backend_from_spec(&format!("replay:{FIXTURE}"))
        .unwrap()
        .unwrap();
    let agent = LlmInterpreter::new(&b);
    assert_eq!(agent.name(), "llm:gpt-5");
    #[cfg(feature = "http")]
    {
        let b = backend_from_spec("ollama:m@http://127.0.0.1:9")
            .unwrap()
            .unwrap();
        assert_eq!(LlmInterpreter::new(&b).name(), "llm:m");
    }
}

/// Provenance is typed in reports: its JSON is its `Display` text, and every variant
/// (models with colons, slashes, spaces, or none at all) comes back equal.
#[test]
fn provenance_round_trips_through_json_for_every_variant() {
    let all = [
        (Provenance::RuleBased, "rule-based"),
        (Provenance::Given, "given"),
        (Provenance::Search, "search"),
        (
            Provenance::Llm {
                model: "gpt-5-mini".into(),
            },
            "llm:gpt-5-mini",
        ),
        (
            Provenance::Llm {
                model: "qwen2.5:72b".into(),
            },
            "llm:qwen2.5:72b",
        ),
        (
            Provenance::Llm {
                model: "Qwen/Qwen2.5-72B-Instruct".into(),
            },
            "llm:Qwen/Qwen2.5-72B-Instruct",
        ),
        (
            Provenance::Llm {
                model: " spaced \"name\" ".into(),
            },
            "llm: spaced \"name\" ",
        ),
        (
            Provenance::Llm {
                model: "llm:nested".into(),
            },
            "llm:llm:nested",
        ),
        (
            Provenance::Llm {
                model: "rule-based".into(),
            },
            "llm:rule-based",
        ),
        (
            Provenance::Llm {
                model: String::new(),
            },
            "llm:",
        ),
    ];
    for (p, text) in all {
        assert_eq!(p.to_string(), text);
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(json, serde_json::to_string(text).unwrap());
        let back: Provenance = serde_json::from_str(&json).unwrap();
        assert_eq!(back, p, "{json}");
        assert_eq!(text.parse::<Provenance>().unwrap(), p);
        assert_eq!(p.is_llm(), text.starts_with("llm:"));
    }
}

/// The agents' outputs carry the typed provenance and deserialise to equal values.
#[test]
fn interpretation_and_advice_round_trip_through_json() {
    let i = RuleBasedInterpreter
        .interpret(
            "settle within 3 s, overshoot below 5 %",
            &PlantSummary::default(),
        )
        .unwrap();
    let json = serde_json::to_value(&i).unwrap();
    assert_eq!(json["provenance"], "rule-based");
    let back: s2c_agent::Interpretation = serde_json::from_value(json).unwrap();
    assert_eq!(back, i);

    let replay = LlmInterpreter::new(s2c_agent::Replay::open(FIXTURE).unwrap());
    let i = replay
        .interpret(crate::common::NN1, &crate::common::nn1_plant())
        .unwrap();
    let json = serde_json::to_value(&i).unwrap();
    assert_eq!(json["provenance"], "llm:gpt-5");
    let back: s2c_agent::Interpretation = serde_json::from_value(json).unwrap();
    assert_eq!(back, i);

    let advice = s2c_agent::Advice {
        proposal: s2c_adapt::Proposal::default(),
        proposer: Provenance::Llm {
            model: "claude-sonnet-4-5".into(),
        },
        raw_reply: Some("{}".into()),
        fallback: None,
        usage: Usage::default(),
        probes: Vec::new(),
    };
    let json = serde_json::to_value(&advice).unwrap();
    assert_eq!(json["proposer"], "llm:claude-sonnet-4-5");
    let back: s2c_agent::Advice = serde_json::from_value(json).unwrap();
    assert_eq!(back, advice);
}
