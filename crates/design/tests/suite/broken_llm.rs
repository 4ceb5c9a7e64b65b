//! A broken language model changes nothing (issue 7): a `Replay` backend whose recorded
//! answers are nonsense gives the same design as the deterministic agents, bit for bit,
//! and every fallback is recorded with its reason.

use s2c_agent::{
    advisor_from_spec, interpreter_from_spec, AgentError, ChatBackend, ChatRequest, Completion,
    LlmAdvisor, LlmInterpreter, Recorder, ReplayLog, Usage,
};
use s2c_design::Designer;

/// A "model" that answers every request with prose and broken JSON.
struct Nonsense;

impl ChatBackend for Nonsense {
    fn complete(&self, _request: &ChatRequest) -> Result<Completion, AgentError> {
        Ok(Completion {
            text: "Sure! The gain should be purple. {\"gamma\": banana".into(),
            usage: Usage {
                calls: 1,
                prompt_tokens: 100,
                completion_tokens: 12,
                ..Usage::default()
            },
            model: "nonsense-1".into(),
        })
    }
    fn model(&self) -> String {
        "nonsense-1".into()
    }
}

#[test]
fn nonsense_replay_gives_the_deterministic_design() {
    let deterministic = Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c_design::NN1_REQUIREMENTS)
        .build()
        .unwrap()
        .run()
        .unwrap();

    // Record the nonsense exchanges of a full run (the recorders are leaked so that
    // the designer, which owns 'static agents, can borrow them)...
    let ri: &'static Recorder<Nonsense> = Box::leak(Box::new(Recorder::new(Nonsense)));
    let ra: &'static Recorder<Nonsense> = Box::leak(Box::new(Recorder::new(Nonsense)));
    let recorded = Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c_design::NN1_REQUIREMENTS)
        .interpreter(LlmInterpreter::new(ri))
        .advisor(LlmAdvisor::new(ra))
        .build()
        .unwrap()
        .run()
        .unwrap();
    let mut log = ReplayLog {
        note: Some("nonsense answers for the NN1 run (test fixture)".into()),
        ..ReplayLog::default()
    };
    log.exchanges.extend(ri.log().exchanges);
    log.exchanges.extend(ra.log().exchanges);
    assert!(!log.exchanges.is_empty());
    let path =
        std::env::temp_dir().join(format!("s2c-nonsense-{}.replay.json", std::process::id()));
    std::fs::write(&path, serde_json::to_string_pretty(&log).unwrap()).unwrap();

    // ... and replay them through the spec-string configuration a user would use.
    let spec = format!("replay:{}", path.display());
    let replayed = Designer::builder()
        .compleib("NN1")
        .requirements_text(s2c_design::NN1_REQUIREMENTS)
        .interpreter(interpreter_from_spec(&spec).unwrap())
        .advisor(advisor_from_spec(&spec).unwrap())
        .build()
        .unwrap()
        .run()
        .unwrap();
    let _ = std::fs::remove_file(&path);

    for r in [&recorded, &replayed] {
        // Same requirements, same iterations, the same gain to the last bit.
        assert_eq!(
            r.requirements.requirements,
            deterministic.requirements.requirements
        );
        assert_eq!(r.iterations.len(), deterministic.iterations.len());
        assert_eq!(r.controller, deterministic.controller);
        assert_eq!(r.outcome, deterministic.outcome);
        assert_eq!(r.certified, deterministic.certified);
        // Every LLM decision fell back, with a reason.
        let f = r
            .requirements
            .fallback
            .as_deref()
            .expect("SpecInt fallback recorded");
        assert!(!f.is_empty());
        for it in r.iterations.iter().filter(|it| it.proposer.is_some()) {
            assert!(
                it.fallback.is_some(),
                "iteration {} has no fallback reason",
                it.iteration
            );
        }
        // The model was called (and its cost counted) although its answers were unused:
        // one SpecInt call plus one per adaptation step until the advisor's circuit
        // breaker opened after three consecutive failures; from then on the model is
        // not called, and the fallback reason says so.
        let advice_steps = r
            .iterations
            .iter()
            .filter(|it| it.proposer.is_some())
            .count() as u64;
        assert!(advice_steps > 3, "{advice_steps} steps");
        assert_eq!(r.usage.calls, 1 + 3, "{:?}", r.usage);
        assert!(r.usage.prompt_tokens >= 100 * r.usage.calls);
        for it in r
            .iterations
            .iter()
            .filter(|it| it.proposer.is_some())
            .skip(3)
        {
            let f = it.fallback.as_deref().unwrap_or_default();
            assert!(
                f.contains("circuit breaker open"),
                "iteration {}: {f}",
                it.iteration
            );
        }
    }
    assert_eq!(deterministic.usage, Usage::default());
}
