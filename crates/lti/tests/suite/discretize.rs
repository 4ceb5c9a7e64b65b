//! Tustin and ZOH conversions against scipy.signal.cont2discrete, round trips, the
//! transfer-function identity, the discrete gain of docs/method.md §3, and the error cases.

use crate::common::{data, mat, rel};
use faer::{mat, Mat, MatRef};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use s2c_lti::{
    c2d, compleib, d2c, discrete_gain, eigenvalues, logm, Complex64, LtiError, Method, StateSpace,
    TimeDomain,
};

fn system(v: &serde_json::Value, time: TimeDomain) -> StateSpace {
    StateSpace::new(mat(&v["A"]), mat(&v["B"]), mat(&v["C"]), mat(&v["D"]), time).unwrap()
}

/// Largest per-matrix normwise relative difference between two systems.
fn sys_rel(x: &StateSpace, y: &StateSpace) -> f64 {
    [
        rel(x.a(), y.a()),
        rel(x.b(), y.b()),
        rel(x.c(), y.c()),
        rel(x.d(), y.d()),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn tustin_matches_scipy_and_round_trips() {
    // tests/data/tustin.json, field "tustin": scipy.signal.cont2discrete(method='bilinear').
    // Issue 2: c2d to 1e-12 relative, d2c(c2d(sys)) = sys to 1e-10.
    let cases = data("tustin.json");
    let (mut worst_c2d, mut worst_rt, mut worst_d2c) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (k, case) in cases["cases"].as_array().unwrap().iter().enumerate() {
        let t = case["T"].as_f64().unwrap();
        let sys = system(&case["continuous"], TimeDomain::Continuous);
        let reference = system(&case["tustin"], TimeDomain::discrete(t).unwrap());
        let sd = c2d(&sys, Method::TUSTIN, t).unwrap();
        assert_eq!(sd.time(), TimeDomain::Discrete { ts: t });
        let e1 = sys_rel(&sd, &reference);
        let back = d2c(&sd, Method::TUSTIN).unwrap();
        let e2 = sys_rel(&back, &sys);
        // docs/method.md's d2c applied to scipy's own discrete system recovers the original.
        let e3 = sys_rel(&d2c(&reference, Method::TUSTIN).unwrap(), &sys);
        println!("tustin case {k} (n = {}, T = {t}): c2d {e1:.2e}, round trip {e2:.2e}, d2c(scipy) {e3:.2e}", sys.nx());
        assert!(e1 <= 1e-12, "case {k}: c2d relative error {e1:e}");
        assert!(e2 <= 1e-10, "case {k}: round trip relative error {e2:e}");
        assert!(e3 <= 1e-10, "case {k}: d2c(scipy) relative error {e3:e}");
        worst_c2d = worst_c2d.max(e1);
        worst_rt = worst_rt.max(e2);
        worst_d2c = worst_d2c.max(e3);
    }
    println!("tustin: max c2d {worst_c2d:.2e}, max round trip {worst_rt:.2e}, max d2c(scipy) {worst_d2c:.2e}");
}

fn max_imag_times(a: MatRef<'_, f64>, t: f64) -> f64 {
    eigenvalues(a)
        .unwrap()
        .iter()
        .map(|l| l.im.abs() * t)
        .fold(0.0, f64::max)
}

#[test]
fn zoh_matches_scipy_and_round_trips() {
    // tests/data/tustin.json, field "zoh": scipy.signal.cont2discrete(method='zoh').
    let cases = data("tustin.json");
    let (mut worst_c2d, mut worst_rt) = (0.0_f64, 0.0_f64);
    for (k, case) in cases["cases"].as_array().unwrap().iter().enumerate() {
        let t = case["T"].as_f64().unwrap();
        let sys = system(&case["continuous"], TimeDomain::Continuous);
        let reference = system(&case["zoh"], TimeDomain::discrete(t).unwrap());
        let sd = c2d(&sys, Method::Zoh, t).unwrap();
        let e1 = sys_rel(&sd, &reference);
        // The principal log recovers A only when |Im λ| T < π (docs/method.md §8).
        let wt = max_imag_times(sys.a(), t);
        assert!(wt < std::f64::consts::PI, "case {k}: |Im λ| T = {wt}");
        let back = d2c(&sd, Method::Zoh).unwrap();
        let e2 = sys_rel(&back, &sys);
        println!("zoh case {k} (n = {}, T = {t}, max |Im λ|T = {wt:.2}): c2d {e1:.2e}, round trip {e2:.2e}", sys.nx());
        assert!(e1 <= 1e-12, "case {k}: c2d relative error {e1:e}");
        assert!(e2 <= 1e-10, "case {k}: round trip relative error {e2:e}");
        worst_c2d = worst_c2d.max(e1);
        worst_rt = worst_rt.max(e2);
    }
    println!("zoh: max c2d {worst_c2d:.2e}, max round trip {worst_rt:.2e}");
}

#[test]
fn zoh_round_trip_fails_beyond_nyquist() {
    // The converse of docs/method.md §8: with |Im λ| T > π the principal log returns a
    // different (aliased) A, with the same exp(A T).
    let w = 4.0;
    let sys = StateSpace::new(
        mat![[-0.1, w], [-w, -0.1]],
        mat![[0.0], [1.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let t = 1.0; // w T = 4 > π
    let back = d2c(&c2d(&sys, Method::Zoh, t).unwrap(), Method::Zoh).unwrap();
    assert!(rel(back.a(), sys.a()) > 0.1);
    let again = c2d(&back, Method::Zoh, t).unwrap();
    let first = c2d(&sys, Method::Zoh, t).unwrap();
    assert!(rel(again.a(), first.a()) < 1e-12);
}

fn cnorm(m: MatRef<'_, Complex64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)].norm_sqr();
        }
    }
    s.sqrt()
}

fn crel(x: MatRef<'_, Complex64>, y: MatRef<'_, Complex64>) -> f64 {
    cnorm((x - y).as_ref()) / cnorm(y).max(f64::MIN_POSITIVE)
}

/// A random Hurwitz matrix: R − (‖R‖₁ + margin) I has every eigenvalue in Re < −margin.
fn hurwitz(r: &[f64], n: usize, margin: f64) -> Mat<f64> {
    let m = Mat::from_fn(n, n, |i, j| r[i * n + j]);
    let norm = (0..n)
        .map(|j| (0..n).map(|i| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    Mat::from_fn(n, n, |i, j| {
        m[(i, j)] - if i == j { norm + margin } else { 0.0 }
    })
}

fn from_vec(v: &[f64], r: usize, c: usize) -> Mat<f64> {
    Mat::from_fn(r, c, |i, j| v[i * c + j])
}

prop_compose! {
    /// A random stable continuous system with D ≠ 0 (each entry of D at least 0.1 away
    /// from 0 in magnitude, so D is never the zero matrix).
    fn stable_system()(n in 1usize..=5, nu in 1usize..=3, ny in 1usize..=3)
        (r in prop::collection::vec(-2.0..2.0f64, n * n),
         b in prop::collection::vec(-2.0..2.0f64, n * nu),
         c in prop::collection::vec(-2.0..2.0f64, ny * n),
         d in prop::collection::vec(prop_oneof![-2.0..-0.1f64, 0.1..2.0f64], ny * nu),
         margin in 0.05..2.0f64,
         n in Just(n), nu in Just(nu), ny in Just(ny)) -> StateSpace {
        StateSpace::new(
            hurwitz(&r, n, margin),
            from_vec(&b, n, nu),
            from_vec(&c, ny, n),
            from_vec(&d, ny, nu),
            TimeDomain::Continuous,
        ).unwrap()
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        // Integration tests have no lib.rs above them; keep regressions beside this file.
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::default()
    })]

    /// G_c(s) = G_d((1 + sT/2)/(1 − sT/2)) at s = jω (issue 2: 1e-9 relative).
    #[test]
    fn tustin_transfer_function(sys in stable_system(), t in 0.01..2.0f64,
                                logw in -2.0..2.0f64) {
        let w = 10f64.powf(logw);
        let sd = c2d(&sys, Method::TUSTIN, t).unwrap();
        let s = Complex64::new(0.0, w);
        let z = (1.0 + s * (t / 2.0)) / (1.0 - s * (t / 2.0));
        let gc = sys.evaluate(s).unwrap();
        let gd = sd.evaluate(z).unwrap();
        let e = crel(gd.as_ref(), gc.as_ref());
        prop_assert!(e <= 1e-9, "relative error {e:e}");
        // And back: the d2c image of the discrete system has the same response.
        let back = d2c(&sd, Method::TUSTIN).unwrap();
        let e2 = crel(back.evaluate(s).unwrap().as_ref(), gc.as_ref());
        prop_assert!(e2 <= 1e-9, "d2c relative error {e2:e}");
    }

    /// Prewarping at ω makes the responses agree at s = jω and z = e^{jωT}.
    #[test]
    fn tustin_prewarp_matches_at_the_prewarp_frequency(sys in stable_system(),
                                                        t in 0.01..1.0f64, frac in 0.05..0.9f64) {
        let w = frac * std::f64::consts::PI / t;
        let method = Method::Tustin { prewarp: Some(w) };
        let sd = c2d(&sys, method, t).unwrap();
        let gc = sys.evaluate(Complex64::new(0.0, w)).unwrap();
        let gd = sd.evaluate(Complex64::from_polar(1.0, w * t)).unwrap();
        prop_assert!(crel(gd.as_ref(), gc.as_ref()) <= 1e-9);
        let back = d2c(&sd, method).unwrap();
        prop_assert!(rel(back.a(), sys.a()) <= 1e-10);
        prop_assert!(rel(back.b(), sys.b()) <= 1e-10);
        prop_assert!(rel(back.c(), sys.c()) <= 1e-10);
        prop_assert!(rel(back.d(), sys.d()) <= 1e-10);
    }

    /// docs/method.md §3: A_d + B_d K_d equals the Tustin image of A_c + B_c K_c
    /// (issue 2: 1e-10).
    #[test]
    fn discrete_gain_matches_tustin_image(n in 1usize..=5, nu in 1usize..=3,
                                          seed in prop::collection::vec(-1.0..1.0f64, 50),
                                          t in 0.05..2.0f64) {
        let ad = Mat::from_fn(n, n, |i, j| 0.8 * seed[i * n + j] / n as f64);
        let bd = Mat::from_fn(n, nu, |i, j| seed[25 + i * nu + j]);
        let kc = Mat::from_fn(nu, n, |i, j| 0.7 * seed[(i * n + j + 7) % 50]);
        let plant_d = StateSpace::new(ad.clone(), bd.clone(), Mat::identity(n, n),
                                      Mat::zeros(n, nu), TimeDomain::discrete(t).unwrap()).unwrap();
        let plant_c = d2c(&plant_d, Method::TUSTIN).unwrap();
        let kd = match discrete_gain(kc.as_ref(), bd.as_ref(), ad.as_ref()) {
            Ok(k) => k,
            Err(LtiError::Singular { .. }) => return Err(TestCaseError::reject("singular")),
            Err(e) => panic!("{e}"),
        };
        let acl_c = plant_c.a() + plant_c.b() * &kc;
        let cl_c = StateSpace::new(acl_c, Mat::zeros(n, 1), Mat::zeros(1, n), Mat::zeros(1, 1),
                                   TimeDomain::Continuous).unwrap();
        let image = match c2d(&cl_c, Method::TUSTIN, t) {
            Ok(s) => s,
            Err(LtiError::SingularTustin { .. }) => return Err(TestCaseError::reject("singular")),
            Err(e) => panic!("{e}"),
        };
        let acl_d = &ad + &bd * &kd;
        let e = rel(acl_d.as_ref(), image.a());
        prop_assert!(e <= 1e-10, "relative error {e:e}");
    }
}

#[test]
fn plant_conversion_converts_all_channels_together() {
    // Converting the stacked plant and splitting it must agree with converting each
    // channel on its own (both maps act column-wise on inputs and row-wise on outputs).
    // Tolerance 1e-12: the stacked and the single-channel computations round differently
    // (ZOH's augmented matrix has another norm, hence another scaling; HF2D12 with ZOH
    // showed 1.5e-13).
    for name in ["NN1", "AC15", "HF2D12"] {
        let p = compleib::plant(name).unwrap();
        for method in [
            Method::TUSTIN,
            Method::Zoh,
            Method::Tustin { prewarp: Some(0.5) },
        ] {
            let t = 0.1;
            let pd = p.c2d(method, t).unwrap();
            assert_eq!(pd.dims(), p.dims());
            assert_eq!(pd.name(), name);
            let ch = c2d(&p.performance_channel(), method, t).unwrap();
            assert!(
                sys_rel(&pd.performance_channel(), &ch) <= 1e-12,
                "{name} {method:?}"
            );
            let u = StateSpace::new(
                p.a().to_owned(),
                p.b().to_owned(),
                p.c().to_owned(),
                p.d22().to_owned(),
                TimeDomain::Continuous,
            )
            .unwrap();
            let ud = c2d(&u, method, t).unwrap();
            assert!(
                rel(pd.b(), ud.b()) <= 1e-12,
                "{name} {method:?}: {:e}",
                rel(pd.b(), ud.b())
            );
            assert!(rel(pd.c(), ud.c()) <= 1e-12);
            let back = pd.d2c(method).unwrap();
            assert_eq!(back.time(), TimeDomain::Continuous);
            for (x, y) in [
                (back.a(), p.a()),
                (back.b1(), p.b1()),
                (back.b(), p.b()),
                (back.c1(), p.c1()),
                (back.c(), p.c()),
                (back.d11(), p.d11()),
                (back.d12(), p.d12()),
                (back.d21(), p.d21()),
            ] {
                assert!(rel(x, y) <= 1e-10, "{name} {method:?}: {}", rel(x, y));
            }
        }
    }
}

#[test]
fn dis5_tustin_image_and_gain() {
    // DIS5 is discrete with T = 1 s; its Tustin image maps back exactly.
    let p = compleib::plant("DIS5").unwrap();
    let pc = p.d2c(Method::TUSTIN).unwrap();
    let back = pc.c2d(Method::TUSTIN, 1.0).unwrap();
    assert!(rel(back.a(), p.a()) <= 1e-12);
    assert!(rel(back.d11(), p.d11()) <= 1e-12);
    let k = Mat::<f64>::zeros(p.dims().nu, p.dims().nx);
    // K_c = 0 gives K_d = 0.
    assert!(p.discrete_gain(k.as_ref()).unwrap().norm_max() <= f64::MIN_POSITIVE);
    assert!(matches!(
        compleib::plant("NN1").unwrap().discrete_gain(k.as_ref()),
        Err(LtiError::WrongTimeDomain { .. })
    ));
}

#[test]
fn tustin_d2c_of_nn8_read_as_discrete_is_singular() {
    // NN8 has an eigenvalue at −1 (data/compleib/README.md): I + A_d is singular.
    let p = compleib::plant("NN8")
        .unwrap()
        .with_time(TimeDomain::discrete(1.0).unwrap())
        .unwrap();
    let err = p.d2c(Method::TUSTIN).unwrap_err();
    match err {
        LtiError::SingularTustin {
            eigenvalue,
            pole,
            rcond,
        } => {
            assert!((eigenvalue + 1.0).norm() < 1e-8, "{eigenvalue}");
            assert!((pole + 1.0).abs() < 1e-15);
            assert!(rcond < s2c_lti::TUSTIN_MIN_RCOND);
        }
        other => panic!("{other:?}"),
    }
    // Its message names the eigenvalue.
    let msg = p.d2c(Method::TUSTIN).unwrap_err().to_string();
    assert!(msg.contains("eigenvalue"), "{msg}");
}

#[test]
fn tustin_c2d_singular_at_two_over_t() {
    let sys = StateSpace::new(
        mat![[2.0, 0.0], [0.0, -1.0]],
        mat![[1.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    match c2d(&sys, Method::TUSTIN, 1.0).unwrap_err() {
        LtiError::SingularTustin {
            eigenvalue, pole, ..
        } => {
            assert!((pole - 2.0).abs() < 1e-15);
            assert!((eigenvalue.re - 2.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn zoh_d2c_with_negative_real_eigenvalue_has_no_real_log() {
    let sys = StateSpace::new(
        mat![[-0.5, 0.0], [1.0, 0.3]],
        mat![[1.0], [0.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::discrete(0.1).unwrap(),
    )
    .unwrap();
    match d2c(&sys, Method::Zoh).unwrap_err() {
        LtiError::NoRealLogarithm { matrix, eigenvalue } => {
            assert_eq!(matrix, "A");
            assert!((eigenvalue.re + 0.5).abs() < 1e-12 && eigenvalue.im.abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // A zero eigenvalue (a pure delay) has no logarithm either.
    let sys0 = StateSpace::new(
        mat![[0.0, 1.0], [0.0, 0.5]],
        mat![[0.0], [1.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::discrete(0.1).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        d2c(&sys0, Method::Zoh),
        Err(LtiError::NoRealLogarithm { .. })
    ));
}

#[test]
fn wrong_time_domain_and_bad_parameters() {
    let p = compleib::plant("NN1").unwrap();
    assert!(matches!(
        p.d2c(Method::TUSTIN),
        Err(LtiError::WrongTimeDomain { .. })
    ));
    let pd = p.c2d(Method::TUSTIN, 0.1).unwrap();
    assert!(matches!(
        pd.c2d(Method::TUSTIN, 0.1),
        Err(LtiError::WrongTimeDomain { .. })
    ));
    assert!(matches!(
        p.c2d(Method::Zoh, 0.0),
        Err(LtiError::InvalidSampleTime { .. })
    ));
    assert!(matches!(
        p.c2d(Method::Zoh, f64::NAN),
        Err(LtiError::InvalidSampleTime { .. })
    ));
    // Prewarp must be below the Nyquist frequency π/T.
    let m = Method::Tustin {
        prewarp: Some(40.0),
    };
    assert!(matches!(
        p.c2d(m, 0.1),
        Err(LtiError::InvalidPrewarp { .. })
    ));
    let m = Method::Tustin {
        prewarp: Some(-1.0),
    };
    assert!(matches!(
        p.c2d(m, 0.1),
        Err(LtiError::InvalidPrewarp { .. })
    ));
}

/// ZOH of A = [[−1, −1], [−1, −1]] at T = 1e308: the entries of T·A are finite but its
/// 1-norm overflows; the matrix exponential used to square about 2^31 times (85 s) and
/// return a wrong result. Now an Overflow error, for a StateSpace and a Plant alike.
#[test]
fn zoh_with_overflowing_norm_is_an_error() {
    let sys = StateSpace::new(
        mat![[-1.0, -1.0], [-1.0, -1.0]],
        mat![[1.0], [0.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    assert!(matches!(
        sys.c2d(Method::Zoh, 1e308),
        Err(LtiError::Overflow { .. })
    ));
    let p = compleib::plant("NN1").unwrap();
    assert!(matches!(
        p.c2d(Method::Zoh, 1e308),
        Err(LtiError::Overflow { .. }) | Err(LtiError::NonFinite { .. })
    ));
}

#[test]
fn discrete_gain_errors() {
    let ad = mat![[0.5, 0.0], [0.0, 0.2]];
    let bd = mat![[1.0], [0.0]];
    // I − ½ K_c B_d = 1 − ½·2 = 0.
    let kc = mat![[2.0, 0.0]];
    assert!(matches!(
        discrete_gain(kc.as_ref(), bd.as_ref(), ad.as_ref()),
        Err(LtiError::Singular { .. })
    ));
    assert!(matches!(
        discrete_gain(mat![[1.0]].as_ref(), bd.as_ref(), ad.as_ref()),
        Err(LtiError::Dimension { matrix: "K_c", .. })
    ));
}

#[test]
fn logm_closed_forms() {
    // log([[l, 1], [0, l]]) = [[ln l, 1/l], [0, ln l]].
    for l in [0.01, 0.5, 1.0, 3.0, 1e4] {
        let x = logm(mat![[l, 1.0], [0.0, l]].as_ref()).unwrap();
        let exact = mat![[f64::ln(l), 1.0 / l], [0.0, f64::ln(l)]];
        assert!(
            rel(x.as_ref(), exact.as_ref()) <= 1e-13,
            "l = {l}: {}",
            rel(x.as_ref(), exact.as_ref())
        );
    }
    // log(exp(A)) = A for A with |Im λ| < π, using the reference expm inputs scaled down.
    let cases = data("expm.json");
    let mut checked = 0;
    for case in cases["cases"].as_array().unwrap() {
        let m = mat(&case["M"]);
        let e = s2c_lti::expm(m.as_ref()).unwrap();
        let wmax = eigenvalues(m.as_ref())
            .unwrap()
            .iter()
            .map(|l| l.im.abs())
            .fold(0.0, f64::max);
        if wmax >= 3.0 || m.norm_max() > 20.0 {
            continue; // not the principal logarithm, or exp too ill-conditioned to invert
        }
        let x = logm(e.as_ref()).unwrap();
        assert!(
            rel(x.as_ref(), m.as_ref()) <= 1e-11,
            "n = {}: {}",
            m.nrows(),
            rel(x.as_ref(), m.as_ref())
        );
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} cases qualified");
}
