//! Integration tests of `s2c synth` (std::process::Command on the built binary).
//!
//! Numbers are checked against the CVXPY + Clarabel 0.11.1 reference of
//! shared/reference/brl.json, against analytic facts (the Tustin pole map of docs/method.md §3)
//! and against a second algorithm (H∞ norm by Hamiltonian bisection instead of the
//! two-step method the CLI uses), never against this binary's own earlier output.

use s2c_lti::{compleib, spectral_abscissa, spectral_radius};
use s2c_verify::{hinf_norm, HinfMethod, HinfNormOptions};
use serde_json::{Map, Value};

use crate::common::{f, json_object, matrix, ok_json, s2c, stderr, stdout};

fn assert_status_has_design(m: &Map<String, Value>) {
    let s = m["status"].as_str().unwrap();
    assert!(s == "optimal" || s == "almost_optimal", "{s}");
    assert_eq!(m["solver"]["status"], m["status"]);
    assert!(m["solver"]["iterations"].as_u64().unwrap() > 0);
}

/// The default method on NN4 is the Riccati path (docs/method.md §2a): the same least γ as
/// the reference LMI with X ⪰ 0.1 I, by a different point of the optimal set.
#[test]
fn nn4_by_default_takes_the_riccati_path_to_the_reference_level() {
    let m = ok_json(&["synth", "--compleib", "NN4", "--json"]);
    assert_status_has_design(&m);
    assert_eq!(m["method_requested"], "auto");
    assert_eq!(m["method"], "riccati", "{:?}", m["method_note"]);
    let gamma = f(&m["gamma"]);
    // brl.json, NN4: γ = 1.3069347462905756 (CVXPY + Clarabel, margin 1e-7 I); the Riccati
    // level has no margin, so it may be below it by the margin, and no more than 1e-6 above.
    let reference = 1.306_934_746_290_575_6;
    let rel = (gamma - reference) / reference;
    assert!(
        (-1e-6..1e-6).contains(&rel),
        "γ = {gamma} vs reference {reference}"
    );
    let cert = &m["certificate"];
    assert_eq!(cert["certified"], true, "{cert}");
    assert!(f(&cert["x_min_eig"]) >= 0.1, "{cert}");
}

/// The LMI path against the reference point of brl.json (its γ, its gain's loop).
#[test]
fn nn4_matches_the_reference_and_is_certified() {
    let m = ok_json(&["synth", "--compleib", "NN4", "--method", "lmi", "--json"]);
    assert_status_has_design(&m);
    assert_eq!(m["method"], "lmi");
    let gamma = f(&m["gamma"]);
    // brl.json, NN4 (compare: "tight"): CVXPY + Clarabel γ = 1.3069347462905756 with a fixed
    // margin Ψ ⪯ −1e-7 I. The CLI uses the default γ-scaled margin ε(1 + γ) of docs/method.md §2,
    // which raises γ slightly (library value 1.3069349861, 1.8e-7 relative above). We
    // compare against the independent reference, at the 1e-5 relative the reference README
    // asks on tight problems (margin and solver tolerances are both well inside it).
    let reference = 1.306_934_746_290_575_6;
    assert!(
        ((gamma - reference) / reference).abs() < 1e-5,
        "γ = {gamma} vs reference {reference}"
    );
    let cert = &m["certificate"];
    assert_eq!(cert["certified"], true, "{cert}");
    assert_eq!(cert["certified_image"], true);
    assert_eq!(cert["lmi_checks_passed"], true);
    assert!(cert["reason"].is_null(), "{cert}");
    let gc = f(&cert["gamma_certified"]);
    // docs/method.md §4: γ_c ≥ γ, and within γ·(1 + 1e-6) on returned designs (issue 3).
    assert!(gc >= gamma && gc <= gamma * (1.0 + 1e-6), "γ_c = {gc}");
    assert!(f(&cert["psi_max_eig"]) < 0.0);
    assert!(f(&cert["x_min_eig"]) >= 0.1 * (1.0 - 1e-6));
    assert!(cert["decay_max_eig"].is_null());
    assert!(!m.contains_key("K_discrete") && !m.contains_key("discrete_spectral_radius"));
    assert!(!m.contains_key("verification"));

    // The loop of the printed K, rebuilt here: its abscissa is the reported max_re_eig,
    // and its H∞ norm by bisection (a second algorithm) is the certificate's recomputed
    // norm. Both agree to 1e-9 (the norm routine's rel_tol) with rounding slack.
    let k = matrix(&m["K"]);
    assert_eq!((k.nrows(), k.ncols()), (2, 4));
    let nn4 = compleib::plant("NN4").unwrap();
    let cl = nn4.closed_loop(k.as_ref()).unwrap();
    let re = spectral_abscissa(cl.a()).unwrap();
    let max_re = f(&m["max_re_eig"]);
    assert!(max_re < 0.0);
    assert!(
        (re - max_re).abs() <= 1e-12 * re.abs().max(1.0),
        "{re} vs {max_re}"
    );
    // brl.json: the reference gain's loop has max Re λ = −1.1093746294; our K differs
    // from it at the solver-tolerance level, so 1e-6 relative.
    assert!(
        (max_re + 1.109_374_629_407_890_1).abs() < 1e-6 * 1.11,
        "{max_re}"
    );
    let ev = m["closed_loop_eigenvalues"].as_array().unwrap();
    assert_eq!(ev.len(), 4);
    let opts = HinfNormOptions {
        method: HinfMethod::Bisection,
        ..HinfNormOptions::default()
    };
    let h = hinf_norm(&cl, &opts).unwrap().value;
    let h_cli = f(&cert["hinf_recomputed"]);
    assert!(((h - h_cli) / h).abs() < 3e-9, "{h} vs {h_cli}");
    assert!(h_cli <= gc * (1.0 + 1e-8));
    // brl.json: AB13DD gives 1.3066005395 for the reference gain; same 1e-6 slack for
    // the gain difference.
    assert!(
        ((h_cli - 1.306_600_539_504_389_1) / h_cli).abs() < 1e-6,
        "{h_cli}"
    );
}

#[test]
fn nn1_settling_time_meets_the_decay_rate() {
    let m = ok_json(&[
        "synth",
        "--compleib",
        "NN1",
        "--settling-time",
        "10",
        "--json",
    ]);
    assert_status_has_design(&m);
    // α = 3.9 / 10 (the paper's 2 % settling rule); issue 3 asks max Re λ ≤ −α (1 − 1e-6).
    let alpha = 0.39;
    assert!((f(&m["decay_rate"]) - alpha).abs() < 1e-15);
    let max_re = f(&m["max_re_eig"]);
    assert!(max_re <= -alpha * (1.0 - 1e-6), "max Re λ = {max_re}");
    let k = matrix(&m["K"]);
    let cl = compleib::plant("NN1")
        .unwrap()
        .closed_loop(k.as_ref())
        .unwrap();
    let re = spectral_abscissa(cl.a()).unwrap();
    assert!((re - max_re).abs() <= 1e-12, "{re} vs {max_re}");
    let cert = &m["certificate"];
    assert_eq!(cert["certified"], true, "{cert}");
    assert!(f(&cert["decay_max_eig"]) < 0.0);
    // brl.json, NN1 brl_alpha T_s = 10 (compare: "upper_bound"): Clarabel γ = 23.9726; the
    // certified level may not exceed it by more than 1e-3 relative.
    assert!(f(&cert["gamma_certified"]) <= 23.972_620_261_608_984 * (1.0 + 1e-3));
}

#[test]
fn dis5_is_certified_natively_by_default() {
    // docs/method.md §5b: the discrete loop u[k] = K x[k] itself is certified.
    let m = ok_json(&["synth", "--compleib", "DIS5", "--json"]);
    assert_status_has_design(&m);
    let cert = &m["certificate"];
    assert_eq!(cert["certified"], true, "{cert}");
    let k = matrix(&m["K"]);
    assert_eq!(matrix(&m["K_discrete"]), k);
    let loop_d = compleib::plant("DIS5")
        .unwrap()
        .closed_loop(k.as_ref())
        .unwrap();
    let h = hinf_norm(&loop_d, &HinfNormOptions::default())
        .unwrap()
        .value;
    assert!(h <= f(&cert["gamma_certified"]) * (1.0 + 1e-8));
    assert!((h - f(&m["discrete_hinf_norm"])).abs() <= 1e-12 * h);
    // A method that is none of the two is refused by the parser (exit 2), naming it.
    let o = s2c(&["synth", "--compleib", "DIS5", "--discrete-method", "zoh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--discrete-method"), "{}", stderr(&o));
}

#[test]
fn dis5_is_certified_on_its_tustin_image_only() {
    let m = ok_json(&[
        "synth",
        "--compleib",
        "DIS5",
        "--discrete-method",
        "tustin",
        "--json",
    ]);
    assert_status_has_design(&m);
    let cert = &m["certificate"];
    assert_eq!(cert["certified"], false);
    assert_eq!(cert["certified_image"], true);
    let reason = cert["reason"].as_str().unwrap();
    assert!(reason.contains("Tustin"), "{reason}");
    // brl.json, DIS5 (compare: "upper_bound", solved on the same Tustin image, T = 1 s):
    // Clarabel γ = 1.66008148; γ_c at most 1e-3 relative above it.
    assert!(f(&cert["gamma_certified"]) <= 1.660_081_483_158_757_8 * (1.0 + 1e-3));

    let kd = matrix(&m["K_discrete"]);
    assert_eq!((kd.nrows(), kd.ncols()), (2, 4));
    let dis5 = compleib::plant("DIS5").unwrap();
    let loop_d = dis5.closed_loop(kd.as_ref()).unwrap();
    let rho = spectral_radius(loop_d.a()).unwrap();
    let rho_cli = f(&m["discrete_spectral_radius"]);
    assert!(rho_cli < 1.0);
    assert!((rho - rho_cli).abs() < 1e-12, "{rho} vs {rho_cli}");
    // docs/method.md §3: K_d puts the discrete poles at the Tustin images z = (1 + sT/2)/(1 − sT/2)
    // of the continuous image's poles (T = 1), so ρ = max |z| over the reported poles.
    // 1e-9: the reported poles are printed to full precision, the map is well conditioned.
    let z_max = m["closed_loop_eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let (re, im) = (f(&p[0]), f(&p[1]));
            let num = (1.0 + re / 2.0).hypot(im / 2.0);
            let den = (1.0 - re / 2.0).hypot(im / 2.0);
            num / den
        })
        .fold(0.0, f64::max);
    assert!((z_max - rho_cli).abs() < 1e-9, "{z_max} vs {rho_cli}");
    assert!(f(&m["max_re_eig"]) < 0.0);
    // The discrete loop's norm is reported beside γ (verified, not certified).
    assert!(f(&m["discrete_hinf_norm"]).is_finite());
}

#[test]
fn gamma_max_below_the_optimum_is_infeasible_with_exit_1() {
    // NN4's optimum is γ* ≈ 1.3069 (brl.json), so γ ≤ 0.5 is infeasible.
    let o = s2c(&["synth", "--compleib", "NN4", "--gamma-max", "0.5", "--json"]);
    assert_eq!(o.status.code(), Some(1), "stderr: {}", stderr(&o));
    let m = json_object(&o);
    let s = m["status"].as_str().unwrap();
    assert!(s == "primal_infeasible" || s == "dual_infeasible", "{s}");
    for key in [
        "gamma",
        "K",
        "certificate",
        "max_re_eig",
        "closed_loop_eigenvalues",
        "resolves",
    ] {
        assert!(m[key].is_null(), "{key}: {}", m[key]);
    }
    assert_eq!(m["solver"]["status"], m["status"]);
    assert!(m["solver"]["seconds"].as_f64().is_some());
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(!err.contains("panicked"), "{err}");
    // Text mode: the same exit code, and it says there is no design.
    let o = s2c(&["synth", "--compleib", "NN4", "--gamma-max", "0.5"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("no design"), "{}", stdout(&o));
}

/// NN3's optimum is not attained: the default run re-centres and certifies below the
/// single solve (`--recentrings 0`), and below the CVXPY + Clarabel reference 5.5116
/// (brl.json); the gain's closed loop is re-checked by Hamiltonian bisection.
#[test]
fn nn3_recentring_certifies_below_the_single_solve() {
    let level = |m: &Map<String, Value>| f(&m["certificate"]["gamma_certified"]);
    let single = ok_json(&["synth", "--compleib", "NN3", "--recentrings", "0", "--json"]);
    assert_eq!(single["resolves"]["recentrings"], 0);
    let m = ok_json(&["synth", "--compleib", "NN3", "--json"]);
    assert_status_has_design(&m);
    assert!(
        m["resolves"]["recentrings"].as_u64().unwrap() >= 1,
        "{}",
        m["resolves"]
    );
    assert!(f(&m["resolves"]["strict_margin_used"]) > 0.0);
    let (gc, gc_single) = (level(&m), level(&single));
    assert!(gc < gc_single, "{gc} vs single solve {gc_single}");
    assert!(gc < 5.511_647_404_121_887, "{gc}");
    let k = matrix(&m["K"]);
    let p = compleib::plant("NN3").unwrap();
    let cl = p.closed_loop(k.as_ref()).unwrap();
    let opts = HinfNormOptions {
        method: HinfMethod::Bisection,
        ..HinfNormOptions::default()
    };
    let norm = hinf_norm(&cl, &opts).unwrap().value;
    assert!(norm <= gc * (1.0 + 1e-8), "‖T_zw‖∞ = {norm} > γ_c = {gc}");
    // The text says how the point was reached.
    let o = s2c(&["synth", "--compleib", "NN3"]);
    assert!(stdout(&o).contains("re-centring(s)"), "{}", stdout(&o));
}

/// `--gain-max`: the returned gain respects the bound (re-measured here from "K"), the
/// certificate reports the same norm, and the design stays certified.
#[test]
fn gain_max_bounds_the_returned_gain() {
    let m = ok_json(&["synth", "--compleib", "NN3", "--gain-max", "300", "--json"]);
    assert_status_has_design(&m);
    let k = matrix(&m["K"]);
    let norm = k
        .singular_values()
        .unwrap()
        .iter()
        .copied()
        .fold(0.0, f64::max);
    assert!(norm <= 300.0 * (1.0 + 1e-6), "‖K‖ = {norm}");
    let reported = f(&m["certificate"]["gain_norm"]);
    assert!(
        ((reported - norm) / norm).abs() < 1e-12,
        "{reported} vs {norm}"
    );
    assert_eq!(m["certificate"]["certified"], true, "{}", m["certificate"]);
}

/// Both KKT factorisations meet the tight reference of NN4 within the bounds the library's
/// reference test puts on the default margin ([−1e-6, +2e-5] relative), and certify.
#[test]
fn kkt_solver_flag_selects_the_factorisation() {
    // brl.json, NN4 (tight): CVXPY + Clarabel γ = 1.3069347462905756.
    let want = 1.306_934_746_290_575_6;
    for kkt in ["qdldl", "faer"] {
        let m = ok_json(&[
            "synth",
            "--compleib",
            "NN4",
            "--kkt-solver",
            kkt,
            "--threads",
            "2",
            "--json",
        ]);
        assert_status_has_design(&m);
        let g = f(&m["gamma"]);
        let rel = (g - want) / want;
        assert!(
            (-1e-6..=2e-5).contains(&rel),
            "{kkt}: γ {g} vs {want} ({rel:.2e})"
        );
        assert_eq!(
            m["certificate"]["certified"], true,
            "{kkt}: {}",
            m["certificate"]
        );
    }
    let err = assert_bad_input(&["synth", "--compleib", "NN4", "--kkt-solver", "mumps"]);
    assert!(err.contains("mumps"), "{err}");
}

/// A bad-input run: exit code 2, nothing on stdout, one `error:` line on stderr.
fn assert_bad_input(args: &[&str]) -> String {
    let o = s2c(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: stderr {}", stderr(&o));
    assert!(o.stdout.is_empty(), "stdout: {}", stdout(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "stderr is not one line: {err:?}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );
    err
}

#[test]
fn bad_options_exit_2_naming_the_option() {
    let err = assert_bad_input(&["synth", "--compleib", "NN4", "--settling-time", "-3"]);
    assert!(err.contains("settling_time"), "{err}");
    let err = assert_bad_input(&["synth", "--compleib", "NN4", "--x-min-eig", "0", "--json"]);
    assert!(err.contains("x_min_eig"), "{err}");
    let err = assert_bad_input(&["synth", "--compleib", "NN4", "--decay-rate", "nan"]);
    assert!(err.contains("decay_rate"), "{err}");
    let err = assert_bad_input(&[
        "synth",
        "--compleib",
        "NN4",
        "--gamma-min",
        "3",
        "--gamma-max",
        "2",
    ]);
    assert!(err.contains("gamma_min"), "{err}");
    let err = assert_bad_input(&["synth", "--compleib", "NN4", "--gain-max", "-1"]);
    assert!(err.contains("gain_max"), "{err}");
    // clap: the two ways of giving α conflict.
    assert_bad_input(&[
        "synth",
        "--compleib",
        "NN4",
        "--settling-time",
        "3",
        "--decay-rate",
        "1",
    ]);
    assert_bad_input(&["synth", "--compleib", "NN99"]);
    assert_bad_input(&["synth"]);
    let missing = std::env::temp_dir().join(format!("s2c-synth-{}-none.json", std::process::id()));
    assert_bad_input(&["synth", missing.to_str().unwrap()]);
}

#[test]
fn text_summary_and_verify_flag() {
    let o = s2c(&["synth", "--compleib", "NN4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in ["NN4", "status: ", "γ_c", "certified: yes", "K =", "poles"] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    assert!(!text.contains("verification"), "{text}");

    // --verify: s2c-verify's report of the printed design.
    let m = ok_json(&["synth", "--compleib", "NN4", "--verify", "--json"]);
    let v = &m["verification"];
    assert_eq!(v["stable"], true, "{v}");
    assert_eq!(v["certified"], true, "{v}");
    assert_eq!(v["certified_image"], true);
    assert!(v["discrete"].is_null());
    assert_eq!(v["gamma"], m["gamma"]);
    assert_eq!(v["max_re_eig"], m["max_re_eig"]);
    // The loop of the printed K, rebuilt here and checked with the other H∞ algorithm
    // (bisection; both within rel_tol = 1e-9 of the truth, so 3e-9 with rounding).
    let k = matrix(&m["K"]);
    let nn4 = compleib::plant("NN4").unwrap();
    let bis = HinfNormOptions {
        method: HinfMethod::Bisection,
        ..HinfNormOptions::default()
    };
    let cl = nn4.closed_loop(k.as_ref()).unwrap();
    let h = hinf_norm(&cl, &bis).unwrap().value;
    assert!(((f(&v["hinf_tzw"]) - h) / h).abs() < 3e-9, "{v}");
    let dist = nn4.disturbance_channel(k.as_ref()).unwrap();
    let hd = hinf_norm(&dist, &bis).unwrap().value;
    assert!(((f(&v["hinf_disturbance"]) - hd) / hd).abs() < 3e-9, "{v}");
    // hinf.json (AB13DD / scipy Lyapunov) for brl.json's NN4 gain: ‖T_zw‖∞ = 1.3066005395,
    // H2 = 2.7383223301; our K differs from that gain at the solver-tolerance level, 1e-5.
    assert!(((f(&v["hinf_tzw"]) - 1.306_600_539_504_389_1) / 1.3066).abs() < 1e-5);
    assert!(
        ((f(&v["h2"]) - 2.738_322_330_145_037_2) / 2.7383).abs() < 1e-5,
        "{v}"
    );
    // Monte Carlo protocol of docs/method.md §4: 50 trials, seed 42, 20 s, dt 0.01 s.
    let mc = &v["monte_carlo"];
    assert_eq!(mc["trials"], 50);
    assert_eq!(mc["seed"], 42);
    assert_eq!(mc["horizon"], 20.0);
    assert_eq!(mc["settling_time"]["not_settled"], 0, "{mc}");
    // Settling is bounded by the horizon, and every unit-norm trial decays (max Re λ < 0).
    let ts_max = f(&mc["settling_time"]["max"]);
    assert!(ts_max > 0.0 && ts_max < 20.0, "{mc}");

    let text = stdout(&s2c(&["synth", "--compleib", "NN4", "--verify"]));
    for needle in [
        "verification (s2c-verify)",
        "‖T_zw‖∞",
        "Monte Carlo",
        "settling",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn verify_uses_the_settling_requirement_and_writes_inf() {
    // --settling-time 10: docs/method.md §4 extends the horizon to max(20 s, 2.5 · 10 s) = 25 s.
    let m = ok_json(&[
        "synth",
        "--compleib",
        "NN1",
        "--settling-time",
        "10",
        "--verify",
        "--json",
    ]);
    let v = &m["verification"];
    assert_eq!(v["monte_carlo"]["horizon"], 25.0, "{v}");
    assert!(f(&v["decay_rate"]) >= 0.39 * (1.0 - 1e-6), "{v}");
    // AC4 has D11 ≠ 0, so its loop's continuous H2 norm is infinite (hinf.json gives "inf"
    // for both AC4 loops); JSON has no infinity, the report says "inf".
    let m = ok_json(&["synth", "--compleib", "AC4", "--verify", "--json"]);
    assert_eq!(m["verification"]["h2"], "inf", "{}", m["verification"]);
    assert_eq!(m["verification"]["certified"], true);
    // A discrete plant: the report carries its own loop, verified but not LMI-certified.
    let m = ok_json(&[
        "synth",
        "--compleib",
        "DIS5",
        "--discrete-method",
        "tustin",
        "--verify",
        "--json",
    ]);
    let v = &m["verification"];
    assert_eq!(v["certified"], false);
    assert_eq!(v["certified_image"], true);
    let d = &v["discrete"];
    assert_eq!(d["ts"], 1.0);
    assert_eq!(d["stable"], true);
    assert!((f(&d["spectral_radius"]) - f(&m["discrete_spectral_radius"])).abs() < 1e-14);
    assert!(((f(&d["hinf_tzw"]) - f(&m["discrete_hinf_norm"])) / f(&d["hinf_tzw"])).abs() < 1e-12);
}

/// `--method` (issue 17 part 2): the Riccati and the LMI path on NN4 with X free reach the
/// same certified level (to 1e-6 relative, the tolerance of the library's comparison), the
/// JSON and the text say which path ran, and a forced Riccati path that does not apply
/// (NN3: D12 = 0) is a usage error naming why.
#[test]
fn method_riccati_and_lmi_agree_and_the_report_says_which_ran() {
    let run = |method: &str| {
        ok_json(&[
            "synth",
            "--compleib",
            "NN4",
            "--x-min-eig",
            "1e-9",
            "--method",
            method,
            "--json",
        ])
    };
    let ric = run("riccati");
    let lmi = run("lmi");
    assert_eq!(ric["method"], "riccati");
    assert_eq!(ric["method_requested"], "riccati");
    assert_eq!(lmi["method"], "lmi");
    for m in [&ric, &lmi] {
        assert_eq!(m["certificate"]["certified"], true, "{}", m["certificate"]);
    }
    let (gr, gl) = (
        f(&ric["certificate"]["gamma_certified"]),
        f(&lmi["certificate"]["gamma_certified"]),
    );
    assert!(((gr - gl) / gl).abs() < 1e-6, "riccati {gr} vs lmi {gl}");
    // auto with X free takes the Riccati path; the text names it.
    let auto = run("auto");
    assert_eq!(auto["method"], "riccati");
    assert_eq!(auto["method_requested"], "auto");
    let o = s2c(&["synth", "--compleib", "NN4", "--x-min-eig", "1e-9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("method: riccati (requested auto)"),
        "{}",
        stdout(&o)
    );
    // With a gain bound auto solves the LMI and says why.
    let m = ok_json(&["synth", "--compleib", "NN4", "--gain-max", "100", "--json"]);
    assert_eq!(m["method"], "lmi");
    assert!(
        m["method_note"].as_str().unwrap().contains("gain bound"),
        "{}",
        m["method_note"]
    );
    // NN3 has D12 = 0.
    let o = s2c(&["synth", "--compleib", "NN3", "--method", "riccati"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("D12ᵀD12 is singular"), "{}", stderr(&o));
}
