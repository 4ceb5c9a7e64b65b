//! Spec strings, provenance, usage arithmetic and the blanket trait impls.

use crate::common::{openai_reply, Reply, TestServer};
use s2c_agent::{
    advisor_from_spec, backend_from_spec, interpreter_from_spec, AgentError, LlmInterpreter,
    PlantSummary, Provenance, RuleBasedInterpreter, SpecInterpreter, Usage,
};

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
    let e = config_error("vllm:m@ftp://host");
    assert!(e.contains("base_url"), "{e}");
    let e = config_error("replay:");
    assert!(e.contains("replay:FILE"), "{e}");
    assert!(matches!(
        backend_from_spec("replay:/nonexistent/s2c/none.json"),
        Err(AgentError::Io { .. })
    ));
}

#[test]
fn local_servers_need_no_key_and_keep_colons_in_model_names() {
    let b = backend_from_spec("ollama:qwen2.5:72b@http://127.0.0.1:11434")
        .unwrap()
        .unwrap();
    assert_eq!(b.model(), "qwen2.5:72b");
    let b = backend_from_spec("ollama:llama3.1:8b").unwrap().unwrap();
    assert_eq!(b.model(), "llama3.1:8b");
}

#[test]
fn spec_url_reaches_the_server_with_v1_appended_once() {
    let server = TestServer::start(|_, _| {
        Reply::json(
            200,
            &openai_reply("qwen2.5:72b", r#"{"overshoot": {"target": 0.07}}"#, 5, 5),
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
    assert!(serde_json::from_str::<Provenance>("\"llm:\"").is_err());
    assert!(serde_json::from_str::<Provenance>("\"gpt\"").is_err());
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
    // An LLM agent over a borrowed, boxed backend.
    let b = backend_from_spec("ollama:m@http://127.0.0.1:9")
        .unwrap()
        .unwrap();
    let agent = LlmInterpreter::new(&b);
    assert_eq!(agent.name(), "llm:m");
}
