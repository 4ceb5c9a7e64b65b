//! H∞ norm accuracy (issue 18, "numerical robustness"): the documented tolerance
//! `value ≤ ‖G‖∞ ≤ value·(1 + rel_tol)` is met against analytic values, including peaks
//! near ω = 0 (an open-loop norm of 3.2e10 peaking near ω = 5e-9 came back 1.2e-5 low),
//! and a pole within rounding of the axis is marginal: norm ∞.

use faer::mat;
use s2c_lti::{StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, HinfMethod, HinfNormOptions};

/// `g ω0² / (s² + 2 ζ ω0 s + ω0²)` in companion form, beside a fast mode `1/(s + fast)`
/// that sets the scale of A.
fn resonance(w0: f64, zeta: f64, g: f64, fast: f64) -> StateSpace {
    StateSpace::new(
        mat![
            [0.0, 1.0, 0.0],
            [-w0 * w0, -2.0 * zeta * w0, 0.0],
            [0.0, 0.0, -fast]
        ],
        mat![[0.0], [1.0], [1.0]],
        mat![[g * w0 * w0, 0.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap()
}

/// The peak of `g / |1 − (ω/ω0)² + 2jζ ω/ω0|` for ζ < 1/√2: `g / (2ζ√(1 − ζ²))` at
/// `ω0 √(1 − 2ζ²)`.
fn resonance_peak(zeta: f64, g: f64) -> f64 {
    g / (2.0 * zeta * (1.0 - zeta * zeta).sqrt())
}

#[test]
fn a_lightly_damped_very_slow_resonance_is_found_to_the_stated_tolerance() {
    for method in [HinfMethod::TwoStep, HinfMethod::Bisection] {
        let opts = HinfNormOptions {
            method,
            ..HinfNormOptions::default()
        };
        for &(w0, zeta, g, fast) in &[
            (5e-9, 1e-3, 1.0, 1.0),
            (5e-9, 1e-2, 6.4e8, 1e3),
            (1e-6, 1e-4, 1.0, 1e2),
            (2.0, 1e-6, 1.0, 1e4),
        ] {
            let sys = resonance(w0, zeta, g, fast);
            let h = hinf_norm(&sys, &opts).unwrap();
            // The fast mode adds 1/|jω + fast| ≤ 1/fast at the resonance: a bracket.
            let lo = resonance_peak(zeta, g) - 1.0 / fast;
            let hi = resonance_peak(zeta, g) + 1.0 / fast;
            let tol = opts.rel_tol * hi.max(1.0);
            assert!(
                h.value >= lo - tol && h.value <= hi * (1.0 + opts.rel_tol),
                "{method:?} w0 {w0} zeta {zeta}: {} not in [{lo}, {hi}]",
                h.value
            );
            // And against a dense sweep around the resonance: never below a sampled value.
            let mut best = 0.0_f64;
            for k in -2000..=2000 {
                let w = w0 * (1.0 + f64::from(k) * zeta / 500.0);
                if w > 0.0 {
                    best = best.max(s2c_verify::sigma_max_at(&sys, w).unwrap());
                }
            }
            assert!(
                h.value >= best * (1.0 - opts.rel_tol),
                "{method:?} w0 {w0} zeta {zeta}: {} below the sweep's {best}",
                h.value
            );
        }
    }
}

#[test]
fn a_first_order_pole_near_the_origin_peaks_at_zero() {
    // 3.2 / (s + 1e-10): ‖G‖∞ = 3.2e10 at ω = 0.
    let sys = StateSpace::new(
        mat![[-1e-10, 0.0], [0.0, -10.0]],
        mat![[1.0], [1.0]],
        mat![[3.2, 1e-3]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let h = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
    let exact = 3.2e10 + 1e-4;
    assert!(
        (h.value - exact).abs() <= 1e-9 * exact,
        "{} vs {exact}",
        h.value
    );
}

#[test]
fn a_pole_within_rounding_of_the_axis_gives_an_infinite_norm() {
    // Before: a mode at −3e-35 (unreachable from the input) gave a finite norm.
    let sys = StateSpace::new(
        mat![[-3e-35, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let h = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
    assert!(h.value.is_infinite(), "{}", h.value);
}

/// A 12-state loop whose A is graded from 8e-9 to 2.3e7 (tests/data/graded_loop.json, a
/// review's adversarial case) against its norm in 50-digit arithmetic: the Hessenberg
/// evaluations of the realisation as given were 62 % high (12.088 against 7.4810), AB13DD
/// as python-control calls it gave 4.32; the diagonally rescaled realisation
/// (`balanced_realisation` in crates/verify/src/hinf.rs) gives the norm to 1e-10.
#[test]
fn a_strongly_graded_loop_is_rescaled_to_its_true_norm() {
    let (sys, doc) = loop_from(include_str!("../data/graded_loop.json"));
    let exact: f64 = doc["reference_hinf"].as_str().unwrap().parse().unwrap();
    let peak: f64 = doc["reference_peak_frequency"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    for h in by_both_methods(&sys) {
        approx::assert_relative_eq!(h.value, exact, max_relative = 1e-10);
        approx::assert_relative_eq!(h.peak_frequency, peak, max_relative = 1e-6);
    }
}

/// The norm of `sys` by the two-step method and by bisection, default options otherwise.
fn by_both_methods(sys: &StateSpace) -> Vec<s2c_verify::HinfNorm> {
    [HinfMethod::TwoStep, HinfMethod::Bisection]
        .into_iter()
        .map(|method| {
            let opts = HinfNormOptions {
                method,
                ..Default::default()
            };
            hinf_norm(sys, &opts).unwrap()
        })
        .collect()
}

/// The continuous-time system and the whole document of a test-data loop file (keys
/// `A`, `B`, `C`, `D`).
fn loop_from(text: &str) -> (StateSpace, serde_json::Value) {
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    let mat = |key: &str| {
        let r: Vec<Vec<f64>> = doc[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect();
        faer::Mat::from_fn(r.len(), r[0].len(), |i, j| r[i][j])
    };
    let sys = StateSpace::new(
        mat("A"),
        mat("B"),
        mat("C"),
        mat("D"),
        TimeDomain::Continuous,
    )
    .unwrap();
    (sys, doc)
}

/// A graded loop (HF2D14's BRL loop: A_cl entries of 1e7, eigenvalues −2 to −29, peak at
/// ω = 0) against its H∞ norm in 60-digit arithmetic (tests/data/hf2d14_loop.json): the
/// Hessenberg evaluation alone was 2.1e-9 high there; the refined re-evaluation of the
/// reported peak brings both methods within 5e-10, and within 1e-9 of AB13DD.
#[test]
fn a_graded_loop_matches_its_high_precision_norm() {
    let (sys, doc) = loop_from(include_str!("../data/hf2d14_loop.json"));
    let exact: f64 = doc["reference_hinf"].as_str().unwrap().parse().unwrap();
    let ab13dd = doc["ab13dd_hinf"].as_f64().unwrap();
    for h in by_both_methods(&sys) {
        approx::assert_relative_eq!(h.value, exact, max_relative = 5e-10);
        approx::assert_relative_eq!(h.value, ab13dd, max_relative = 1e-9);
    }
}
