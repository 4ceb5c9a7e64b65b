//! Replay: a recorded NN1 SpecInt exchange is reproduced exactly, and a recording made
//! over HTTP replays to the same interpretation.

use std::path::PathBuf;

use crate::common::{nn1_plant, temp_dir, NN1, NN1_PAPER_REPLY};
use s2c_adapt::Requirements;
use s2c_agent::{
    ChatBackend, Completion, Exchange, LlmInterpreter, Provenance, Recorder, Replay, ReplayLog,
    SpecInterpreter, Usage,
};

fn fixture() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/nn1-specint.replay.json"
    ))
}

/// The exchange the fixture must hold: our SpecInt request for the NN1 sentence, answered
/// with the paper's published reply. Regenerate the file after a prompt change with
/// `S2C_AGENT_REGEN_FIXTURES=1 cargo test -p s2c-agent --test replay`.
fn expected_log() -> ReplayLog {
    let probe = LlmInterpreter::new(Replay::from_log(ReplayLog::default(), "-"));
    ReplayLog {
        note: Some(
            "NN1 SpecInt exchange: s2c's SpecInt request for the paper's NN1 sentence, answered with \
             the reply the paper prints for GPT-5 (s2c-paper.tex, Appendix NN1 Showcase). The paper \
             publishes no token counts, so usage is recorded as one call with zero tokens."
                .into(),
        ),
        exchanges: vec![Exchange {
            request: probe.request(NN1, &nn1_plant()),
            completion: Completion {
                text: NN1_PAPER_REPLY.into(),
                usage: Usage { calls: 1, ..Usage::default() },
                model: "gpt-5".into(),
            },
        }],
        ..ReplayLog::default()
    }
}

#[test]
fn recorded_nn1_exchange_is_reproduced_exactly() {
    if std::env::var_os("S2C_AGENT_REGEN_FIXTURES").is_some() {
        expected_log().save(&fixture()).unwrap();
    }
    let log = ReplayLog::load(&fixture()).unwrap();
    assert_eq!(
        log,
        expected_log(),
        "the fixture is stale (prompt changed?): regenerate it with S2C_AGENT_REGEN_FIXTURES=1"
    );
    let agent = LlmInterpreter::new(Replay::open(fixture()).unwrap());
    let out = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(out.fallback, None);
    assert_eq!(
        out.provenance,
        Provenance::Llm {
            model: "gpt-5".into()
        }
    );
    assert_eq!(out.raw_reply.as_deref(), Some(NN1_PAPER_REPLY));
    assert_eq!(
        out.requirements,
        Requirements::from_json(NN1_PAPER_REPLY).unwrap()
    );
    assert_eq!(
        out.usage,
        Usage {
            calls: 1,
            ..Usage::default()
        }
    );
    // Twice gives the same.
    let again = agent.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(again, out);
    assert_eq!(agent.usage().calls, 2);
}

#[test]
fn replay_miss_falls_back_with_the_reason() {
    let agent = LlmInterpreter::new(Replay::open(fixture()).unwrap());
    let out = agent.interpret("overshoot below 5%", &nn1_plant()).unwrap();
    assert_eq!(out.provenance, Provenance::RuleBased);
    let why = out.fallback.unwrap();
    assert!(why.contains("no recorded exchange matches"), "{why}");
    assert_eq!(out.usage, Usage::default());
}

#[test]
#[cfg(feature = "http")]
fn recording_over_http_replays_to_the_same_interpretation() {
    use crate::common::{openai_reply, Reply, TestServer};
    use s2c_agent::{HttpOptions, OpenAiCompatible, OpenAiConfig};
    use std::time::Duration;

    let server = TestServer::start(|_, _| {
        Reply::json(
            200,
            &openai_reply("gpt-5-2025-08-07", NN1_PAPER_REPLY, 911, 97),
        )
    });
    let config = OpenAiConfig {
        base_url: format!("{}/v1", server.url()),
        api_key: Some("k".into()),
        http: HttpOptions {
            timeout: Duration::from_millis(1500),
            ..HttpOptions::default()
        },
        ..OpenAiConfig::for_model("gpt-5")
    };
    let live = LlmInterpreter::new(Recorder::new(OpenAiCompatible::new(config).unwrap()));
    let a = live.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(a.fallback, None);
    let dir = temp_dir("replay");
    let file = dir.join("run.json");
    live.backend().save(&file).unwrap();
    let replayed = LlmInterpreter::new(Replay::open(&file).unwrap());
    let b = replayed.interpret(NN1, &nn1_plant()).unwrap();
    // Identical, usage included (a replay reports the recorded cost).
    assert_eq!(a, b);
    assert_eq!(b.usage.prompt_tokens, 911);
    assert_eq!(server.hits(), 1);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_replay_files_are_configuration_errors() {
    let dir = temp_dir("replay-bad");
    let f = dir.join("x.json");
    std::fs::write(&f, r#"{"format": "something else", "exchanges": []}"#).unwrap();
    let e = Replay::open(&f).unwrap_err().to_string();
    assert!(e.contains("s2c-agent replay v1"), "{e}");
    std::fs::write(&f, "not json").unwrap();
    let e = Replay::open(&f).unwrap_err().to_string();
    assert!(e.contains("not a replay file"), "{e}");
    let e = Replay::open(dir.join("missing.json"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.json"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Without any HTTP: a recording of a replay (a recorder over any backend) replays to the
/// same interpretation.
#[test]
fn recording_a_replay_round_trips_without_http() {
    let live = LlmInterpreter::new(Recorder::new(Replay::open(fixture()).unwrap()));
    let a = live.interpret(NN1, &nn1_plant()).unwrap();
    assert_eq!(a.fallback, None);
    let log = live.backend().log();
    assert_eq!(log.exchanges.len(), 1);
    let b = LlmInterpreter::new(Replay::from_log(log, "-"))
        .interpret(NN1, &nn1_plant())
        .unwrap();
    assert_eq!(a, b);
    assert_eq!(b.provenance.model(), Some("gpt-5"));
}

/// A reply that names no model is credited to the backend's model, not to `llm:`.
#[test]
fn a_reply_without_a_model_name_is_credited_to_the_backend() {
    struct Nameless;
    impl ChatBackend for Nameless {
        fn complete(
            &self,
            _: &s2c_agent::ChatRequest,
        ) -> Result<Completion, s2c_agent::AgentError> {
            Ok(Completion {
                text: NN1_PAPER_REPLY.into(),
                usage: Usage::default(),
                model: String::new(),
            })
        }
        fn model(&self) -> String {
            "local-model".into()
        }
    }
    let out = LlmInterpreter::new(Nameless)
        .interpret(NN1, &nn1_plant())
        .unwrap();
    assert_eq!(out.fallback, None);
    assert_eq!(out.provenance.to_string(), "llm:local-model");
}
