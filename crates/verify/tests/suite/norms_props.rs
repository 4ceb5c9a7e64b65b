//! Property tests of the H∞ norm on random stable systems, continuous and discrete.

use crate::common::{from_flat, hurwitz, schur};
use faer::prelude::Solve;
use faer::Mat;
use proptest::prelude::*;
use s2c_lti::{Method, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, sigma_max_response, HinfMethod, HinfNormOptions};

/// A random model: sizes, entries in [−2, 2], a stability margin (continuous) or spectral
/// radius (discrete), random frequencies in (0, 1] scaled later, and a similarity transform.
#[derive(Debug, Clone)]
struct Case {
    n: usize,
    nu: usize,
    ny: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    with_d: bool,
    margin: f64,
    t: Vec<f64>,
    probes: Vec<f64>,
}

fn case() -> impl Strategy<Value = Case> {
    (1usize..=6, 1usize..=3, 1usize..=3).prop_flat_map(|(n, nu, ny)| {
        (
            prop::collection::vec(-2.0..2.0f64, n * n),
            prop::collection::vec(-2.0..2.0f64, n * nu),
            prop::collection::vec(-2.0..2.0f64, ny * n),
            prop::collection::vec(-1.0..1.0f64, ny * nu),
            any::<bool>(),
            // Margins down to 1e-2 give lightly damped, sharply peaked responses.
            -2.0..0.0f64,
            prop::collection::vec(-0.3..0.3f64, n * n),
            prop::collection::vec(0.0..1.0f64, 8),
        )
            .prop_map(move |(a, b, c, d, with_d, lm, t, probes)| Case {
                n,
                nu,
                ny,
                a,
                b,
                c,
                d,
                with_d,
                margin: 10f64.powf(lm),
                t,
                probes,
            })
    })
}

fn build(case: &Case, time: TimeDomain) -> StateSpace {
    let m = from_flat(case.n, case.n, &case.a);
    let a = match time {
        TimeDomain::Continuous => hurwitz(m, case.margin),
        // radius 1 − margin ∈ [0, 0.99]
        TimeDomain::Discrete { .. } => schur(m, 1.0 - case.margin),
    };
    let d = if case.with_d {
        from_flat(case.ny, case.nu, &case.d)
    } else {
        Mat::zeros(case.ny, case.nu)
    };
    StateSpace::new(
        a,
        from_flat(case.n, case.nu, &case.b),
        from_flat(case.ny, case.n, &case.c),
        d,
        time,
    )
    .unwrap()
}

/// (T⁻¹AT, T⁻¹B, CT, D) with T = I + E, ‖E‖ small enough to keep T well conditioned.
fn transformed(sys: &StateSpace, e: &[f64]) -> StateSpace {
    let n = sys.nx();
    let t = Mat::<f64>::identity(n, n) + from_flat(n, n, e);
    let lu = t.partial_piv_lu();
    let ti_a = lu.solve(sys.a() * &t);
    let ti_b = lu.solve(sys.b().to_owned());
    StateSpace::new(ti_a, ti_b, sys.c() * &t, sys.d().to_owned(), sys.time()).unwrap()
}

fn check(sys: &StateSpace, case: &Case, nyquist: f64) -> Result<(), TestCaseError> {
    let two = hinf_norm(sys, &HinfNormOptions::default()).unwrap();
    let bis = hinf_norm(
        sys,
        &HinfNormOptions {
            method: HinfMethod::Bisection,
            ..Default::default()
        },
    )
    .unwrap();
    prop_assert!(two.value.is_finite() && two.value > 0.0);
    // The two methods each satisfy value ≤ ‖G‖∞ ≤ value(1 + 1e-9): they agree to 2e-9.
    prop_assert!(
        (two.value - bis.value).abs() <= 1e-8 * two.value,
        "two-step {} vs bisection {}",
        two.value,
        bis.value
    );
    // σ_max at any frequency is below the norm: random probes (log-spread up to 1e3 in
    // continuous time, uniform on [0, π/T] in discrete time) and a dense grid.
    let mut probes: Vec<f64> = case
        .probes
        .iter()
        .map(|&p| {
            if nyquist.is_finite() {
                p * nyquist
            } else {
                10f64.powf(6.0 * p - 3.0)
            }
        })
        .collect();
    probes.extend((0..400).map(|k| {
        let p = k as f64 / 399.0;
        if nyquist.is_finite() {
            p * nyquist
        } else {
            10f64.powf(6.0 * p - 3.0)
        }
    }));
    for (w, s) in probes.iter().zip(sigma_max_response(sys, &probes).unwrap()) {
        prop_assert!(
            s <= two.value * (1.0 + 1e-9),
            "σ({w}) = {s} > {}",
            two.value
        );
        prop_assert!(
            s <= bis.value * (1.0 + 1e-9),
            "σ({w}) = {s} > {}",
            bis.value
        );
    }
    // σ_max at the returned peak frequency equals the norm.
    for h in [two, bis] {
        let s = sigma_max_response(sys, &[h.peak_frequency]).unwrap()[0];
        prop_assert!(
            (s - h.value).abs() <= 1e-8 * h.value,
            "σ(ω̂) = {s} vs {}",
            h.value
        );
    }
    // Invariance under a similarity transform.
    let other = hinf_norm(&transformed(sys, &case.t), &HinfNormOptions::default()).unwrap();
    prop_assert!(
        (other.value - two.value).abs() <= 1e-8 * two.value,
        "transformed {} vs {}",
        other.value,
        two.value
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn continuous_random_stable(case in case()) {
        let sys = build(&case, TimeDomain::Continuous);
        check(&sys, &case, f64::INFINITY)?;
        // The Tustin map preserves the H∞ norm exactly: the discrete image (s2c-lti's c2d,
        // T = 0.1) goes through the other code path (bilinear image, unit-circle sampling).
        let disc = sys.c2d(Method::TUSTIN, 0.1).unwrap();
        let hc = hinf_norm(&sys, &HinfNormOptions::default()).unwrap().value;
        let hd = hinf_norm(&disc, &HinfNormOptions::default()).unwrap().value;
        prop_assert!((hc - hd).abs() <= 1e-8 * hc, "continuous {hc} vs Tustin image {hd}");
    }

    #[test]
    fn discrete_random_stable(case in case()) {
        let ts = 0.05;
        let sys = build(&case, TimeDomain::discrete(ts).unwrap());
        check(&sys, &case, std::f64::consts::PI / ts)?;
    }
}
