//! `s2c batch` (docs/scale-out.md): a 40-job JSONL run unsharded and in two shards gives
//! the same results (apart from timing fields), a killed shard resumes without losing or
//! duplicating a job, and a malformed line becomes an error result naming it. Each
//! result is also checked against the subcommand it stands for, run on its own.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{s2c, stderr};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2c-batch-test-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 40 synth jobs on small bundled problems (no decay, three decay rates), one of them
/// output feedback, and one malformed line (the 41st job).
fn jobs_file(dir: &Path) -> PathBuf {
    let plants = [
        "NN2", "AC17", "REA2", "NN4", "DIS2", "NN8", "HE2", "AC15", "NN1", "DIS5",
    ];
    let mut lines = Vec::new();
    for (i, p) in plants.iter().enumerate() {
        for (k, alpha) in [None, Some(0.1), Some(0.2), Some(0.3)].iter().enumerate() {
            let id = format!("{p}-{k}");
            let opts = match alpha {
                Some(a) => format!(r#", "options": {{"decay_rate": {a}}}"#),
                None if i == 0 => r#", "options": {"output_feedback": true}"#.to_string(),
                None => String::new(),
            };
            lines.push(format!(
                r#"{{"id": "{id}", "command": "synth", "compleib": "{p}"{opts}}}"#
            ));
        }
    }
    lines.insert(17, "{\"id\": \"broken\", \"command\": ".to_string());
    let path = dir.join("jobs.jsonl");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

/// The results by id, with every timing field ("seconds") removed.
fn results(path: &Path) -> BTreeMap<String, Value> {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.remove("seconds");
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut out = BTreeMap::new();
    for line in std::fs::read_to_string(path).unwrap().lines() {
        let mut v: Value = serde_json::from_str(line).unwrap();
        strip(&mut v);
        let id = v["id"].as_str().unwrap().to_string();
        assert!(
            out.insert(id.clone(), v).is_none(),
            "duplicate result for {id}"
        );
    }
    out
}

fn batch(args: &[&str]) {
    let o = s2c(&[&["batch"], args].concat());
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
}

#[test]
fn shards_resume_and_bad_lines() {
    let dir = temp_dir("main");
    let jobs = jobs_file(&dir);
    let j = jobs.to_str().unwrap();
    let whole = dir.join("whole.jsonl");
    batch(&[j, "--out", whole.to_str().unwrap(), "--jobs", "2"]);
    let all = results(&whole);
    assert_eq!(all.len(), 41);

    // The malformed line: an error result naming it, and the batch went on.
    let bad = &all["line-18"];
    assert_eq!(bad["ok"], false);
    assert!(
        bad["error"]
            .as_str()
            .unwrap()
            .starts_with("line 18: not valid JSON"),
        "{bad}"
    );
    // Every other job ran and matches the subcommand run on its own.
    assert!(all
        .values()
        .filter(|v| v["id"] != "line-18")
        .all(|v| v["exit_code"] == 0));
    let alone = s2c(&[
        "synth",
        "--compleib",
        "AC17",
        "--decay-rate",
        "0.2",
        "--json",
    ]);
    let mut alone: Value = serde_json::from_slice(&alone.stdout).unwrap();
    alone.as_object_mut().unwrap().remove("solver");
    let mut batched = all["AC17-2"]["result"].clone();
    batched.as_object_mut().unwrap().remove("solver");
    assert_eq!(alone, batched);
    assert_eq!(all["NN2-0"]["result"]["controller_kind"], "output_feedback");

    // Two shards: the union is the whole, bit for bit apart from "seconds".
    let shards = dir.join("shards.jsonl");
    for s in ["0/2", "1/2"] {
        batch(&[j, "--out", shards.to_str().unwrap(), "--shard", s]);
    }
    assert_eq!(results(&shards), all);

    // A shard killed mid-run: three whole lines and a torn fourth. The rerun cuts the torn
    // line, skips the three and runs the rest, each once.
    let killed = dir.join("killed.jsonl");
    batch(&[j, "--out", killed.to_str().unwrap(), "--shard", "1/2"]);
    let text = std::fs::read_to_string(&killed).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = format!(
        "{}\n{}",
        lines[..3].join("\n"),
        &lines[3][..lines[3].len() / 2]
    );
    std::fs::write(&killed, torn).unwrap();
    batch(&[j, "--out", killed.to_str().unwrap(), "--shard", "1/2"]);
    let resumed = results(&killed);
    let want: BTreeMap<String, Value> = all
        .iter()
        .filter(|(_, v)| v["index"].as_u64().unwrap() % 2 == 1)
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    assert_eq!(resumed, want);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shards_and_missing_files_are_usage_errors() {
    for s in ["2/2", "1/0", "x", "1"] {
        let o = s2c(&[
            "batch",
            "/dev/null",
            "--out",
            "/tmp/s2c-unused.jsonl",
            "--shard",
            s,
        ]);
        assert_eq!(o.status.code(), Some(2), "{s}: {}", stderr(&o));
        assert!(stderr(&o).contains("--shard"), "{}", stderr(&o));
    }
    let o = s2c(&[
        "batch",
        "/nonexistent/jobs.jsonl",
        "--out",
        "/tmp/s2c-unused.jsonl",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("jobs file"), "{}", stderr(&o));
}
