//! Integration tests of the `s2c` binary (std::process::Command).

use std::path::PathBuf;
use std::process::Output;

use s2c_lti::{compleib, Plant};
use serde_json::Value;

use crate::common::{json_object, s2c, stderr, stdout};

/// stdout must be exactly one JSON object.
fn one_json_object(o: &Output) -> serde_json::Map<String, Value> {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    json_object(o)
}

/// A bad-input run: exit code 2, nothing on stdout, exactly one `error:` line on stderr.
fn assert_bad_input(o: &Output) -> String {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    assert!(o.stdout.is_empty(), "stdout: {}", stdout(o));
    let err = stderr(o);
    assert_eq!(err.lines().count(), 1, "stderr is not one line: {err:?}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2c-cli-test-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn show_nn1_json() {
    let o = s2c(&["plant", "show", "--compleib", "NN1", "--json"]);
    let m = one_json_object(&o);
    let keys: Vec<&str> = m.keys().map(String::as_str).collect();
    let mut expected = vec![
        "name",
        "time",
        "sample_time",
        "dims",
        "eigenvalues",
        "spectral_abscissa",
        "spectral_radius",
        "stable",
    ];
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    expected.sort_unstable();
    assert_eq!(sorted, expected);
    assert_eq!(m["name"], "NN1");
    assert_eq!(m["time"], "continuous");
    assert!(m["sample_time"].is_null());
    assert_eq!(m["dims"]["nx"], 3);
    assert_eq!(m["dims"]["nu"], 1);
    assert_eq!(m["dims"]["ny"], 2);
    // data/compleib/README.md: max Re = +3.6056; exactly √13 for A = [[0,1,0],[0,0,1],[0,13,0]].
    let a = m["spectral_abscissa"].as_f64().unwrap();
    assert!((a - 3.6056).abs() < 1e-4, "{a}");
    assert!((a - 13f64.sqrt()).abs() < 1e-12, "{a}");
    assert_eq!(m["stable"], false);
    let ev = m["eigenvalues"].as_array().unwrap();
    assert_eq!(ev.len(), 3);
    assert!(ev.iter().all(|p| p.as_array().unwrap().len() == 2));
}

#[test]
fn show_text_and_discrete_plant() {
    let o = s2c(&["plant", "show", "--compleib", "DIS5"]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(text.contains("DIS5") && text.contains("discrete"), "{text}");
    let m = one_json_object(&s2c(&["plant", "show", "--compleib", "dis5", "--json"]));
    assert_eq!(m["time"], "discrete");
    assert_eq!(m["sample_time"], 1.0);
    assert_eq!(m["stable"], false); // max |λ| = 1.0192 (data README)
}

#[test]
fn bad_file_exits_2_with_one_line() {
    let dir = temp_dir("bad");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\n  \"name\": \"x\",\n  \"A\": [[1.0, 2.0],\n").unwrap();
    let err = assert_bad_input(&s2c(&["plant", "show", bad.to_str().unwrap()]));
    assert!(err.contains("line"), "{err}");
    // Not a file at all.
    assert_bad_input(&s2c(&[
        "plant",
        "show",
        dir.join("missing.json").to_str().unwrap(),
    ]));
    // A discrete file with sample_time null needs --ts.
    let text = compleib::json_text("DIS5")
        .unwrap()
        .replace("\"sample_time\": 1.0", "\"sample_time\": null");
    let null_ts = dir.join("dis5-null.json");
    std::fs::write(&null_ts, text).unwrap();
    let err = assert_bad_input(&s2c(&["plant", "show", null_ts.to_str().unwrap()]));
    assert!(err.contains("--ts"), "{err}");
    let m = one_json_object(&s2c(&[
        "plant",
        "show",
        null_ts.to_str().unwrap(),
        "--ts",
        "0.5",
        "--json",
    ]));
    assert_eq!(m["sample_time"], 0.5);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_exit_2_with_one_line() {
    assert_bad_input(&s2c(&["plant", "show", "--compleib", "NN99"]));
    assert_bad_input(&s2c(&["plant", "show"]));
    assert_bad_input(&s2c(&["plant", "show", "--compleib", "NN1", "--bogus"]));
    assert_bad_input(&s2c(&[]));
    assert_bad_input(&s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "discrete",
        "--method",
        "tustin",
    ]));
    assert_bad_input(&s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "continuous",
        "--method",
        "tustin",
    ]));
    assert_bad_input(&s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "discrete",
        "--method",
        "zoh",
        "--ts",
        "0.1",
        "--prewarp",
        "1",
    ]));
    assert_bad_input(&s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "discrete",
        "--method",
        "tustin",
        "--ts",
        "-1",
    ]));
}

#[test]
fn convert_round_trip_through_files() {
    let dir = temp_dir("convert");
    let d = dir.join("nn1-d.json");
    let c = dir.join("nn1-c.json");
    let o = s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "discrete",
        "--method",
        "tustin",
        "--ts",
        "0.1",
        "-o",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pd = Plant::from_json_path(&d).unwrap();
    assert_eq!(pd.time().sample_time(), Some(0.1));
    let o = s2c(&[
        "plant",
        "convert",
        d.to_str().unwrap(),
        "--to",
        "continuous",
        "--method",
        "tustin",
        "-o",
        c.to_str().unwrap(),
        "--json",
    ]);
    let m = one_json_object(&o);
    assert_eq!(m["time"], "continuous");
    let back = Plant::from_json_path(&c).unwrap();
    let nn1 = compleib::plant("NN1").unwrap();
    // d2c∘c2d is the identity up to rounding (issue 2 asks 1e-10 for the library).
    for (x, y) in [
        (back.a(), nn1.a()),
        (back.b1(), nn1.b1()),
        (back.b(), nn1.b()),
        (back.c1(), nn1.c1()),
        (back.c(), nn1.c()),
        (back.d11(), nn1.d11()),
        (back.d12(), nn1.d12()),
    ] {
        let diff = (x - y).norm_max();
        assert!(diff <= 1e-10 * y.norm_max().max(1.0), "{diff:e}");
    }
    // Without -o the converted plant is stdout, in the same schema.
    let o = s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN1",
        "--to",
        "discrete",
        "--method",
        "zoh",
        "--ts",
        "0.1",
    ]);
    assert!(o.status.success());
    let p = Plant::from_json_str(&stdout(&o)).unwrap();
    assert_eq!(
        p,
        s2c_lti::compleib::plant("NN1")
            .unwrap()
            .c2d(s2c_lti::Method::Zoh, 0.1)
            .unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn convert_nn8_as_discrete_tustin_is_refused() {
    // NN8 written as a discrete file with T = 1 (eigenvalue at −1): Tustin d2c must fail.
    let dir = temp_dir("nn8");
    let f = dir.join("nn8-d.json");
    let text = compleib::json_text("NN8")
        .unwrap()
        .replace("\"time\": \"continuous\"", "\"time\": \"discrete\"");
    std::fs::write(&f, text).unwrap();
    let err = assert_bad_input(&s2c(&[
        "plant",
        "convert",
        f.to_str().unwrap(),
        "--ts",
        "1",
        "--to",
        "continuous",
        "--method",
        "tustin",
    ]));
    assert!(err.contains("eigenvalue"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn list() {
    let m = one_json_object(&s2c(&["plant", "list", "--json"]));
    let plants = m["plants"].as_array().unwrap();
    assert_eq!(plants.len(), 18);
    let hf = plants.iter().find(|p| p["name"] == "HF2D12").unwrap();
    assert_eq!(hf["dims"]["nz"], 7);
    let text = stdout(&s2c(&["plant", "list"]));
    assert_eq!(text.lines().count(), 19);
}
