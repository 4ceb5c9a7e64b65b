//! Integration tests of `s2c norm` (std::process::Command on the built binary).
//!
//! Closed-loop norms are checked against SLICOT AB13DD (tests/data/hinf.json, a copy of
//! shared/reference/hinf.json), open-loop ones against analytic values and against the
//! library called with the other H∞ algorithm, never against this binary's own output.

use std::path::{Path, PathBuf};
use std::process::Output;

use faer::Mat;
use s2c_lti::{compleib, Plant, PlantMatrices, TimeDomain};
use s2c_verify::{h2_norm, hinf_norm, sigma_max_at, HinfMethod, HinfNormOptions};
use serde_json::Value;

use crate::common::{f, matrix, ok_json, s2c, stderr, stdout};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2c-norm-test-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn rel(x: f64, reference: f64) -> f64 {
    ((x - reference) / reference).abs()
}

/// A bad-input run: exit code 2, nothing on stdout, one `error:` line on stderr.
fn assert_bad_input(o: &Output) -> String {
    assert_eq!(o.status.code(), Some(2), "stderr {}", stderr(o));
    assert!(o.stdout.is_empty(), "stdout: {}", stdout(o));
    let err = stderr(o);
    assert_eq!(err.lines().count(), 1, "stderr is not one line: {err:?}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );
    err
}

fn reference_entry(plant: &str, system: &str) -> Value {
    let doc: Value = serde_json::from_str(include_str!("../data/hinf.json")).unwrap();
    doc["systems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["plant"] == plant && e["system"] == system)
        .unwrap_or_else(|| panic!("{plant} {system} not in hinf.json"))
        .clone()
}

fn write_gain(dir: &Path, name: &str, k: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::json!({ "K": k }).to_string()).unwrap();
    path
}

#[test]
fn closed_loops_match_ab13dd() {
    let dir = temp_dir("ab13dd");
    // A peak at ω ≈ 0.99 (AC15), D11 ≠ 0 with H2 = inf (AC4), the LQR loops of HE1 and
    // NN3 (peaks away from 0) and the BRL loops of NN4 and HF2D12 (γ ≈ 1e6).
    for (plant, system) in [
        ("AC15", "brl_closed_loop"),
        ("AC4", "brl_closed_loop"),
        ("HE1", "lqr_closed_loop"),
        ("NN3", "lqr_closed_loop"),
        ("NN4", "brl_closed_loop"),
        ("HF2D12", "brl_closed_loop"),
    ] {
        let entry = reference_entry(plant, system);
        let gain = write_gain(&dir, &format!("{plant}-{system}.json"), &entry["gain"]);
        let reference = f(&entry["hinf"]);
        for method in ["two-step", "bisection"] {
            let m = ok_json(&[
                "norm",
                "--compleib",
                plant,
                "--gain",
                gain.to_str().unwrap(),
                "--method",
                method,
                "--json",
            ]);
            let label = format!("{plant} {system} {method}");
            assert_eq!(m["system"], "closed_loop", "{label}");
            assert_eq!(m["stable"], true, "{label}");
            assert!(m["iterations"].as_u64().unwrap() >= 1, "{label}");
            // hinf.json: AB13DD at tolerance 1e-10, "precise to about 1e-9 relative;
            // compare the value at 1e-7" (shared/reference/README.md).
            let h = f(&m["hinf"]);
            assert!(
                rel(h, reference) <= 1e-7,
                "{label}: {h} vs AB13DD {reference}"
            );
            // At the printed peak frequency σ_max reaches the norm (README: do not compare
            // ω̂ itself); σ_max by the library on the loop rebuilt here.
            let k = matrix(&entry["gain"]);
            let cl = compleib::plant(plant)
                .unwrap()
                .closed_loop(k.as_ref())
                .unwrap();
            let s = sigma_max_at(&cl, f(&m["peak_frequency"])).unwrap();
            assert!(s >= h * (1.0 - 1e-8), "{label}: σ(ω̂) = {s} < {h}");
            // H2 by a Lyapunov equation (scipy) in hinf.json; 1e-8 relative as issue 4.
            match entry["h2"].as_f64() {
                Some(r) => {
                    let h2 = f(&m["h2"]);
                    assert!(rel(h2, r) <= 1e-8, "{label}: H2 {h2} vs {r}");
                }
                None => {
                    assert_eq!(entry["h2"], "inf");
                    assert_eq!(m["h2"], "inf", "{label}");
                }
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dis5_reference_loop_on_its_tustin_image_file() {
    // hinf.json's DIS5 loops are on the Tustin image (T = 1 s): write that image with
    // `s2c plant convert` and read it back as a plant file.
    let dir = temp_dir("dis5");
    let image = dir.join("dis5-c.json");
    let o = s2c(&[
        "plant",
        "convert",
        "--compleib",
        "DIS5",
        "--to",
        "continuous",
        "--method",
        "tustin",
        "-o",
        image.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let entry = reference_entry("DIS5", "brl_closed_loop");
    let gain = write_gain(&dir, "k.json", &entry["gain"]);
    let m = ok_json(&[
        "norm",
        image.to_str().unwrap(),
        "--gain",
        gain.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(m["time"], "continuous");
    // AB13DD value, 1e-7 relative (shared/reference/README.md); D11 ≠ 0 on the image.
    let reference = f(&entry["hinf"]);
    assert!(rel(f(&m["hinf"]), reference) <= 1e-7, "{m:?}");
    assert_eq!(m["h2"], "inf");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The analytic plants: z = x with dx/dt = −a x + w (continuous) or x⁺ = p x + w
/// (discrete), u entering nowhere.
fn first_order_plant(a: f64, time: TimeDomain) -> Plant {
    let one = || Mat::from_fn(1, 1, |_, _| 1.0);
    let zero = || Mat::<f64>::zeros(1, 1);
    Plant::new(
        "first-order",
        PlantMatrices {
            a: Mat::from_fn(1, 1, |_, _| a),
            b1: one(),
            b: zero(),
            c1: one(),
            c: one(),
            d11: zero(),
            d12: zero(),
            d21: zero(),
            d22: zero(),
        },
        time,
    )
    .unwrap()
}

#[test]
fn open_loop_analytic_and_against_the_library() {
    let dir = temp_dir("open");
    // 1/(s + 2): ‖G‖∞ = 1/2 at ω = 0, ‖G‖₂ = 1/√(2·2) = 1/2 (analytic; the norm routine's
    // rel_tol is 1e-9, H2 is exact to rounding).
    let path = dir.join("lag.json");
    std::fs::write(
        &path,
        first_order_plant(-2.0, TimeDomain::Continuous).to_json_string(),
    )
    .unwrap();
    let m = ok_json(&["norm", path.to_str().unwrap(), "--json"]);
    assert_eq!(m["system"], "open_loop");
    assert_eq!(m["stable"], true);
    assert!(rel(f(&m["hinf"]), 0.5) <= 1e-9, "{m:?}");
    assert!(f(&m["peak_frequency"]).abs() <= 1e-9);
    assert!(rel(f(&m["h2"]), 0.5) <= 1e-12, "{m:?}");

    // Discrete, T = 0.1 s: G(z) = 1/(z − 0.5) peaks at z = 1 (θ = 0) with 1/(1 − 0.5) = 2;
    // ‖G‖₂² = Σ 0.25^k = 4/3 (analytic).
    let path = dir.join("lag-d.json");
    let p = first_order_plant(0.5, TimeDomain::discrete(0.1).unwrap());
    std::fs::write(&path, p.to_json_string()).unwrap();
    let m = ok_json(&["norm", path.to_str().unwrap(), "--json"]);
    assert_eq!(m["time"], "discrete");
    assert_eq!(m["sample_time"], 0.1);
    assert!(rel(f(&m["hinf"]), 2.0) <= 1e-9, "{m:?}");
    assert!(f(&m["peak_frequency"]).abs() <= 1e-9);
    assert!(rel(f(&m["h2"]), (4.0f64 / 3.0).sqrt()) <= 1e-12, "{m:?}");

    // NN4's open loop w → z is stable: the CLI (two-step by default) against the library
    // by bisection, a second algorithm, each within 1e-9 of the truth.
    let nn4 = compleib::plant("NN4").unwrap().performance_channel();
    let lib = hinf_norm(
        &nn4,
        &HinfNormOptions {
            method: HinfMethod::Bisection,
            ..HinfNormOptions::default()
        },
    )
    .unwrap();
    let m = ok_json(&["norm", "--compleib", "NN4", "--json"]);
    assert_eq!(m["stable"], true);
    assert_eq!(m["method"], "two_step");
    assert!(rel(f(&m["hinf"]), lib.value) <= 2e-9, "{m:?} vs {lib:?}");
    let h2 = h2_norm(&nn4).unwrap();
    assert!(rel(f(&m["h2"]), h2) <= 1e-14, "{m:?} vs {h2}");

    // --hinf / --h2 select one norm; the other is null.
    let m = ok_json(&["norm", "--compleib", "NN4", "--hinf", "--json"]);
    assert!(m["h2"].is_null() && m["hinf"].is_number());
    let m = ok_json(&["norm", "--compleib", "NN4", "--h2", "--json"]);
    assert!(m["hinf"].is_null() && m["peak_frequency"].is_null() && m["iterations"].is_null());
    assert!(m["h2"].is_number());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unstable_open_loop_is_inf() {
    // NN1's A has eigenvalue +√13 (data/compleib/README.md): both norms ∞ by convention.
    let m = ok_json(&["norm", "--compleib", "NN1", "--json"]);
    assert_eq!(m["stable"], false);
    assert_eq!(m["hinf"], "inf");
    assert_eq!(m["h2"], "inf");
    // NaN ("not defined") in the s2c-json convention.
    assert_eq!(m["peak_frequency"], "nan");
    let text = stdout(&s2c(&["norm", "--compleib", "NN1"]));
    assert!(
        text.contains("stable: no") && text.contains("inf"),
        "{text}"
    );
}

#[test]
fn synth_json_is_accepted_as_gain_file() {
    let dir = temp_dir("pipe");
    // Continuous: the loop of synth's K. Its norm is synth's recomputed one (same K, same
    // routine: a check of the round trip), and within 1e-6 of AB13DD's for the reference
    // gain of brl.json (our K differs from it at the solver-tolerance level).
    let o = s2c(&["synth", "--compleib", "NN4", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let synth: Value = serde_json::from_slice(&o.stdout).unwrap();
    let file = dir.join("nn4-synth.json");
    std::fs::write(&file, &o.stdout).unwrap();
    let m = ok_json(&[
        "norm",
        "--compleib",
        "NN4",
        "--gain",
        file.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(m["gain_field"], "K");
    let h = f(&m["hinf"]);
    let h_synth = f(&synth["certificate"]["hinf_recomputed"]);
    assert!(rel(h, h_synth) <= 1e-12, "{h} vs {h_synth}");
    assert!(rel(h, 1.306_600_539_504_389_1) <= 1e-6, "{h}");

    // Discrete: synth's report has K (Tustin image) and K_discrete; on the discrete plant
    // the latter is used, and the discrete-time norm is synth's discrete_hinf_norm.
    let o = s2c(&[
        "synth",
        "--compleib",
        "DIS5",
        "--discrete-method",
        "tustin",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let synth: Value = serde_json::from_slice(&o.stdout).unwrap();
    let file = dir.join("dis5-synth.json");
    std::fs::write(&file, &o.stdout).unwrap();
    let m = ok_json(&[
        "norm",
        "--compleib",
        "DIS5",
        "--gain",
        file.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(m["gain_field"], "K_discrete");
    assert_eq!(m["time"], "discrete");
    assert_eq!(m["stable"], true);
    let h = f(&m["hinf"]);
    let h_synth = f(&synth["discrete_hinf_norm"]);
    assert!(rel(h, h_synth) <= 1e-12, "{h} vs {h_synth}");
    // Bisection, a second algorithm, on the loop rebuilt from the printed K_discrete;
    // the discrete peak lies in [0, π/T].
    let kd = matrix(&synth["K_discrete"]);
    let loop_d = compleib::plant("DIS5")
        .unwrap()
        .closed_loop(kd.as_ref())
        .unwrap();
    let bis = hinf_norm(
        &loop_d,
        &HinfNormOptions {
            method: HinfMethod::Bisection,
            ..HinfNormOptions::default()
        },
    )
    .unwrap();
    assert!(rel(h, bis.value) <= 2e-9, "{h} vs {}", bis.value);
    let w = f(&m["peak_frequency"]);
    assert!((0.0..=std::f64::consts::PI).contains(&w), "{w}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_gain_files_exit_2_naming_the_field() {
    let dir = temp_dir("bad");
    let run = |content: &str, name: &str| {
        let path = dir.join(name);
        std::fs::write(&path, content).unwrap();
        assert_bad_input(&s2c(&[
            "norm",
            "--compleib",
            "NN4",
            "--gain",
            path.to_str().unwrap(),
        ]))
    };
    // NN4 has nu = 2, nx = 4.
    let err = run(r#"{"K": [[1.0, 2.0, 3.0]]}"#, "dims.json");
    assert!(
        err.contains("`K`") && err.contains("1x3") && err.contains("2x4"),
        "{err}"
    );
    let err = run(r#"{"K": [[1, 2, 3, 4], [1, "nan", 3, 4]]}"#, "nan.json");
    assert!(
        err.contains("`K`") && err.contains("(1, 1)") && err.contains("finite"),
        "{err}"
    );
    let err = run(r#"{"K": [[1, 2, 3, 4], [1, 2, 3]]}"#, "ragged.json");
    assert!(err.contains("row 1"), "{err}");
    let err = run(r#"{"gain": [[1, 2, 3, 4], [1, 2, 3, 4]]}"#, "nofield.json");
    assert!(err.contains("no field `K`"), "{err}");
    let err = run(r#"{"K": null, "status": "primal_infeasible"}"#, "null.json");
    assert!(err.contains("null"), "{err}");
    let err = run(r#"{"K": [[1, 2, 3, 4], [1, 2, 3, 4]"#, "truncated.json");
    assert!(err.contains("not valid JSON"), "{err}");
    let missing = dir.join("missing.json");
    let err = assert_bad_input(&s2c(&[
        "norm",
        "--compleib",
        "NN4",
        "--gain",
        missing.to_str().unwrap(),
    ]));
    assert!(err.contains("cannot read"), "{err}");
    // Flags that do not go together.
    assert_bad_input(&s2c(&["norm", "--compleib", "NN4", "--hinf", "--h2"]));
    assert_bad_input(&s2c(&[
        "norm",
        "--compleib",
        "NN4",
        "--h2",
        "--method",
        "bisection",
    ]));
    assert_bad_input(&s2c(&["norm", "--compleib", "NN4", "--method", "newton"]));
    assert_bad_input(&s2c(&["norm"]));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn text_output() {
    let o = s2c(&["norm", "--compleib", "NN4", "--method", "bisection"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in [
        "NN4",
        "open loop",
        "stable: yes",
        "H∞ norm",
        "bisection",
        "H2 norm",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}
