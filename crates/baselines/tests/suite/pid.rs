//! The PID baseline: its closed loop against hand-derived polynomials and responses, and
//! tuning runs on COMPleib plants.

use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_baselines::{pid_closed_loop, pid_itae, tune_pid, BaselineError, PidGains, PidOptions};
use s2c_lti::{Complex64, Plant, PlantMatrices, TimeDomain};

/// dx/dt = −a x + w + b u, y = x, z = x: one state, one input of each kind.
fn first_order(a: f64, b: f64) -> Plant {
    Plant::new(
        "first-order",
        PlantMatrices {
            a: mat![[-a]],
            b1: mat![[1.0]],
            b: mat![[b]],
            c1: mat![[1.0]],
            c: mat![[1.0]],
            d11: mat![[0.0]],
            d12: mat![[0.0]],
            d21: mat![[0.0]],
            d22: mat![[0.0]],
        },
        TimeDomain::Continuous,
    )
    .unwrap()
}

fn gains(kp: f64, ki: f64, kd: f64) -> PidGains {
    PidGains {
        kp,
        ki,
        kd,
        n: 10.0,
    }
}

fn trace(m: &Mat<f64>) -> f64 {
    (0..m.nrows()).map(|i| m[(i, i)]).sum()
}

#[test]
fn first_order_loop_matches_the_characteristic_polynomial() {
    // With G = b/(s + a) and C = kp + ki/s + kd N s/(s + N), 1 + G C = 0 reads
    // s³ + (N + a + b kp + b kd N) s² + (a N + b kp N + b ki) s + b ki N = 0 (by hand).
    let (a, b, n) = (0.5, 2.0, 10.0);
    for (kp, ki, kd) in [(1.0, 0.5, 0.1), (3.0, 2.0, 0.0), (-0.2, 0.1, 0.3)] {
        let lp = pid_closed_loop(&first_order(a, b), &gains(kp, ki, kd)).unwrap();
        let acl = lp.tzw.a().to_owned();
        assert_eq!(acl.nrows(), 3, "plant state + integrator + filter");
        let c2 = n + a + b * kp + b * kd * n;
        let c1 = a * n + b * kp * n + b * ki;
        let c0 = b * ki * n;
        // Trace and determinant are the exact coefficient identities: 1e-12 relative.
        assert_relative_eq!(trace(&acl), -c2, max_relative = 1e-12);
        assert_relative_eq!(acl.determinant(), -c0, max_relative = 1e-12);
        for l in lp.tzw.poles().unwrap() {
            let p = l * l * l + c2 * l * l + c1 * l + c0;
            let scale = l.norm().powi(3) + c2 * l.norm().powi(2) + c1.abs() * l.norm() + c0.abs();
            assert!(p.norm() <= 1e-12 * scale, "p({l}) = {p}");
        }
    }
}

#[test]
fn transfer_functions_follow_the_sign_convention() {
    // u = −C y (negative feedback): w → y is 1/(s + a + b C(s)), and L = C(s)·b/(s + a).
    let (a, b) = (0.5, 2.0);
    let g = gains(1.5, 0.7, 0.2);
    let lp = pid_closed_loop(&first_order(a, b), &g).unwrap();
    for s in [
        Complex64::new(0.3, 1.1),
        Complex64::new(-0.2, 4.0),
        Complex64::new(2.0, 0.0),
    ] {
        let c = g.kp + g.ki / s + g.kd * g.n * s / (s + g.n);
        let wy = lp.wy.evaluate(s).unwrap()[(0, 0)];
        let want = 1.0 / (s + a + b * c);
        assert!((wy - want).norm() <= 1e-12 * want.norm(), "{wy} vs {want}");
        let l = lp.loop_gain.evaluate(s).unwrap()[(0, 0)];
        let want = c * b / (s + a);
        assert!((l - want).norm() <= 1e-12 * want.norm(), "{l} vs {want}");
        let ctrl = g.controller().unwrap().evaluate(s).unwrap()[(0, 0)];
        assert!((ctrl - c).norm() <= 1e-12 * c.norm());
    }
}

#[test]
fn itae_matches_the_closed_form_response() {
    // a = 1, b = 1, kp = 2, ki = 2, kd = 0: w → y is 1/(s + 3 + 2/s) = s/((s + 1)(s + 2)),
    // so a unit step gives Y = 1/((s + 1)(s + 2)), y(t) = e^{−t} − e^{−2t} ≥ 0.
    // ITAE = ∫₀²⁰ t (e^{−t} − e^{−2t}) dt = [1 − e^{−20}·21] − [1 − e^{−40}·41]/4.
    let want = (1.0 - (-20f64).exp() * 21.0) - (1.0 - (-40f64).exp() * 41.0) / 4.0;
    let plant = first_order(1.0, 1.0);
    let got = pid_itae(&plant, &gains(2.0, 2.0, 0.0), &PidOptions::default()).unwrap();
    // Exact ZOH samples and the trapezoidal rule at dt = 0.01: error ~ dt²/12·|f′(20) − f′(0)|
    // with f(t) = t y(t), f′(0) = 0, so well below 1e-5 relative.
    assert_relative_eq!(got, want, max_relative = 1e-5);
    // An unstable loop has no ITAE.
    let unstable = pid_itae(
        &first_order(-1.0, 1.0),
        &gains(0.1, 0.0, 0.0),
        &PidOptions::default(),
    )
    .unwrap();
    assert!(unstable.is_infinite());
}

#[test]
fn tune_pid_on_first_order_plant_improves_on_the_start() {
    let plant = first_order(1.0, 1.0);
    let opts = PidOptions::default();
    let d = tune_pid(&plant, &opts).unwrap();
    assert!(d.stable && d.admissible && d.max_re_eig < 0.0);
    let start = pid_itae(&plant, &opts.start, &opts).unwrap();
    assert!(d.itae < start, "tuned {} vs start {start}", d.itae);
    assert_relative_eq!(d.itae, d.objective);
    assert_relative_eq!(
        pid_itae(&plant, &d.gains, &opts).unwrap(),
        d.itae,
        max_relative = 1e-12
    );
    // ITAE rewards high gain here; the bound |k| ≤ max_gain holds.
    assert!(d.gains.kp.abs().max(d.gains.ki.abs()).max(d.gains.kd.abs()) <= opts.max_gain);
}

#[test]
fn tune_pid_on_nn4_gives_a_stable_loop_with_consistent_margins() {
    let plant = s2c_lti::compleib::plant("NN4").unwrap();
    let d = tune_pid(&plant, &PidOptions::default()).unwrap();
    assert!(d.stable && d.admissible, "{:?}", d.gains);
    assert_eq!(d.closed_loop.nx(), plant.dims().nx + 2);
    assert!(d.hinf_tzw.is_finite() && d.hinf_disturbance.is_finite());
    let m = d.margins;
    assert!(m.closed_loop_stable);
    // Åström–Murray, Feedback Systems §10.3: for a stable loop, GM ≥ M_s/(M_s − 1) and
    // |PM| ≥ 2 arcsin(1/(2 M_s)) — a check across the H∞ norm and the crossing search.
    assert!(m.sensitivity_peak >= 1.0);
    assert!(m.gain_margin >= m.sensitivity_peak / (m.sensitivity_peak - 1.0) * (1.0 - 1e-6));
    let pm_bound = 2.0 * (1.0 / (2.0 * m.sensitivity_peak)).asin().to_degrees();
    assert!(m.phase_margin_deg.abs() >= pm_bound * (1.0 - 1e-6), "{m:?}");
    // |M_s − M_t| ≤ 1 since S + T = 1.
    assert!((m.sensitivity_peak - m.complementary_peak).abs() <= 1.0 + 1e-9);
    // Deterministic: the same run twice gives the same gains, bit for bit.
    let again = tune_pid(&plant, &PidOptions::default()).unwrap();
    assert_eq!(d.gains, again.gains);
    assert_eq!(d.evaluations, again.evaluations);
}

#[test]
fn tune_pid_on_nn1_reports_its_result_clearly() {
    // NN1 (open-loop pole +3.6): the search from the documented start does not find a
    // stabilising PID from y₁; the result says so instead of failing.
    let plant = s2c_lti::compleib::plant("NN1").unwrap();
    let d = tune_pid(&plant, &PidOptions::default()).unwrap();
    assert_eq!(d.stable, d.max_re_eig < 0.0);
    if d.stable {
        assert!(d.itae.is_finite() && d.hinf_tzw.is_finite());
    } else {
        assert!(!d.admissible && d.itae.is_infinite() && d.hinf_tzw.is_infinite());
        assert!(d.objective >= PidOptions::default().unstable_penalty);
    }
}

#[test]
fn discrete_plant_works_on_its_tustin_image() {
    // DIS5 (T = 1 s): the loop is designed on the Tustin image; the discrete loop is its
    // Tustin image, stable exactly when the continuous one is.
    let plant = s2c_lti::compleib::plant("DIS5").unwrap();
    let d = tune_pid(&plant, &PidOptions::default()).unwrap();
    let dl = d.discrete_closed_loop.as_ref().unwrap();
    assert_eq!(dl.time(), TimeDomain::discrete(1.0).unwrap());
    assert_eq!(dl.spectral_radius().unwrap() < 1.0, d.stable);
    // Tustin maps λ to (1 + λ/2)/(1 − λ/2): ρ < 1 exactly when max Re λ < 0.
    assert!(d.discrete_spectral_radius.unwrap() < 1.0);
    assert!(d.stable);
    // Tustin preserves the H∞ norm: the discrete loop's norm equals the continuous one
    // (1e-6 relative: two level-set computations at rel_tol 1e-9 on an ill-scaled loop).
    let hd = s2c_verify::hinf_norm(dl, &Default::default())
        .unwrap()
        .value;
    assert_relative_eq!(hd, d.hinf_tzw, max_relative = 1e-6);
}

#[test]
fn bad_input_gets_typed_errors() {
    let plant = first_order(1.0, 1.0);
    let e = tune_pid(
        &plant,
        &PidOptions {
            dt: 0.0,
            ..PidOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, BaselineError::InvalidOption { option: "dt", .. }),
        "{e}"
    );
    let e = tune_pid(
        &plant,
        &PidOptions {
            n: -1.0,
            ..PidOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, BaselineError::InvalidOption { option: "n", .. }),
        "{e}"
    );
    let mut o = PidOptions::default();
    o.start.kp = f64::NAN;
    let e = tune_pid(&plant, &o).unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::InvalidOption {
                option: "start.kp",
                ..
            }
        ),
        "{e}"
    );
    let e = gains(f64::INFINITY, 0.0, 0.0).controller().unwrap_err();
    assert!(
        matches!(e, BaselineError::InvalidOption { option: "kp", .. }),
        "{e}"
    );
    // No measured output: the PID has nothing to feed back.
    let mut m = plant.matrices();
    m.c = Mat::zeros(0, 1);
    m.d21 = Mat::zeros(0, 1);
    m.d22 = Mat::zeros(0, 1);
    let blind = Plant::new("blind", m, TimeDomain::Continuous).unwrap();
    let e = tune_pid(&blind, &PidOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::MissingChannel {
                channel: "measured output y1",
                ..
            }
        ),
        "{e}"
    );
    // NN8 read as discrete: its Tustin image does not exist (eigenvalue at −1).
    let nn8 = s2c_lti::compleib::plant("NN8")
        .unwrap()
        .with_time(TimeDomain::discrete(1.0).unwrap())
        .unwrap();
    let e = tune_pid(&nn8, &PidOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::Lti(s2c_lti::LtiError::SingularTustin { .. })
        ),
        "{e}"
    );
    let e = s2c_baselines::lqr_h2(&nn8).unwrap_err();
    assert!(
        matches!(
            e,
            BaselineError::Lti(s2c_lti::LtiError::SingularTustin { .. })
        ),
        "{e}"
    );
}

#[test]
fn simulation_step_count_is_bounded() {
    // horizon/dt is cast to a step count: an overflowing ratio (1e300/1e-300 = ∞) or one
    // beyond the 1e7-step cap must be a typed error naming `horizon`, not a huge loop or a
    // saturated cast.
    let plant = first_order(1.0, 1.0);
    for (horizon, dt) in [(1e300, 1e-300), (1e8, 1e-1)] {
        let o = PidOptions {
            horizon,
            dt,
            ..PidOptions::default()
        };
        let e = pid_itae(&plant, &gains(1.0, 0.5, 0.1), &o).unwrap_err();
        assert!(
            matches!(
                e,
                BaselineError::InvalidOption {
                    option: "horizon",
                    ..
                }
            ),
            "{e}"
        );
        let e = tune_pid(&plant, &o).unwrap_err();
        assert!(
            matches!(
                e,
                BaselineError::InvalidOption {
                    option: "horizon",
                    ..
                }
            ),
            "{e}"
        );
    }
}
