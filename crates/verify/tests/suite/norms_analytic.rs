//! H∞ and H2 norms on systems whose norms are known in closed form, plus bad and edge
//! input.

use std::f64::consts::PI;

use crate::common::ss;
use approx::assert_relative_eq;
use faer::Mat;
use s2c_lti::{StateSpace, TimeDomain};
use s2c_verify::{
    h2_norm, hinf_norm, sigma_max_at, HinfMethod, HinfNorm, HinfNormOptions, VerifyError,
};

const C: TimeDomain = TimeDomain::Continuous;

fn both(sys: &StateSpace) -> [HinfNorm; 2] {
    [HinfMethod::TwoStep, HinfMethod::Bisection].map(|method| {
        hinf_norm(
            sys,
            &HinfNormOptions {
                method,
                ..Default::default()
            },
        )
        .unwrap()
    })
}

#[test]
fn first_order_lowpass() {
    // 1/(s + a): ‖G‖∞ = 1/a at ω = 0 (|G(jω)| = 1/√(ω² + a²)).
    for a in [0.01, 0.7, 3.0, 250.0] {
        let sys = ss(&[&[-a]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
        for h in both(&sys) {
            // rel_tol 1e-9 is the method's guarantee; the peak is at a candidate, so exact.
            assert_relative_eq!(h.value, 1.0 / a, max_relative = 1e-12);
            assert!(h.peak_frequency == 0.0);
        }
    }
}

#[test]
fn lightly_damped_second_order() {
    // ω_n²/(s² + 2ζω_n s + ω_n²): peak 1/(2ζ√(1 − ζ²)) at ω_n√(1 − 2ζ²) for ζ < 1/√2.
    for (zeta, wn) in [(0.05, 3.0), (0.3, 0.2), (1e-3, 10.0), (0.6, 1.0)] {
        let sys = ss(
            &[&[0.0, 1.0], &[-wn * wn, -2.0 * zeta * wn]],
            &[&[0.0], &[wn * wn]],
            &[&[1.0, 0.0]],
            &[&[0.0]],
            C,
        );
        let exact = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
        let w_peak = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
        for h in both(&sys) {
            // Guarantee: value ≤ ‖G‖∞ ≤ value·(1 + 1e-9); plus rounding.
            assert_relative_eq!(h.value, exact, max_relative = 2e-9);
            assert!(h.value <= exact * (1.0 + 1e-12));
            // σ is quadratic at the peak, so ω̂ is only accurate to about √rel_tol.
            assert_relative_eq!(h.peak_frequency, w_peak, max_relative = 1e-3);
            let s = sigma_max_at(&sys, h.peak_frequency).unwrap();
            assert_relative_eq!(s, h.value, max_relative = 1e-14);
        }
    }
}

#[test]
fn pure_feedthrough() {
    // B = 0, C = 0: G ≡ D. D = u vᵀ has the single nonzero singular value ‖u‖‖v‖ = 5·√2.
    let u = [3.0, 4.0, 0.0];
    let v = [1.0, -1.0];
    let d = Mat::<f64>::from_fn(3, 2, |i, j| u[i] * v[j]);
    let sys = StateSpace::new(
        Mat::from_fn(2, 2, |i, j| if i == j { -1.0 - i as f64 } else { 0.0 }),
        Mat::zeros(2, 2),
        Mat::zeros(3, 2),
        d,
        C,
    )
    .unwrap();
    for h in both(&sys) {
        assert_relative_eq!(h.value, 5.0 * 2f64.sqrt(), max_relative = 1e-14);
    }
    // H2 of a continuous system with D ≠ 0 is infinite.
    assert!(h2_norm(&sys).unwrap().is_infinite());
}

#[test]
fn supremum_at_infinity() {
    // (s + 1)/(s + 2) = 1 − 1/(s + 2): |G(jω)|² = (ω² + 1)/(ω² + 4) < 1, → 1 as ω → ∞.
    let sys = ss(&[&[-2.0]], &[&[1.0]], &[&[-1.0]], &[&[1.0]], C);
    for h in both(&sys) {
        assert_relative_eq!(h.value, 1.0, max_relative = 1e-15);
        assert!(h.peak_frequency.is_infinite() && h.peak_frequency > 0.0);
    }
    // A 2×2 version with D = diag(1, 0.5): (s + 1)/(s + 2) ⊕ 0.5: sup 1 at ∞ again.
    let sys = ss(
        &[&[-2.0, 0.0], &[0.0, -3.0]],
        &[&[1.0, 0.0], &[0.0, 1.0]],
        &[&[-1.0, 0.0], &[0.0, 0.0]],
        &[&[1.0, 0.0], &[0.0, 0.5]],
        C,
    );
    for h in both(&sys) {
        assert_relative_eq!(h.value, 1.0, max_relative = 1e-15);
    }
}

#[test]
fn discrete_first_order() {
    // b/(z − a): |G(e^{jθ})| = |b|/|e^{jθ} − a|, largest at θ = 0 (a > 0) or θ = π (a < 0):
    // ‖G‖∞ = |b|/(1 − |a|). H2: h[k] = b a^{k−1}, k ≥ 1, so ‖G‖₂² = b²/(1 − a²).
    let ts = 0.1;
    for (a, b) in [
        (0.6, 0.8),
        (-0.6, 0.8),
        (0.95, -0.1),
        (-0.3, 2.0),
        (0.9999, 1.0),
        (-0.9999, 1.0),
    ] {
        let sys = ss(
            &[&[a]],
            &[&[b]],
            &[&[1.0]],
            &[&[0.0]],
            TimeDomain::discrete(ts).unwrap(),
        );
        let expected_peak = if a > 0.0 { 0.0 } else { PI / ts };
        for h in both(&sys) {
            assert_relative_eq!(h.value, b.abs() / (1.0 - a.abs()), max_relative = 1e-12);
            assert_relative_eq!(h.peak_frequency, expected_peak, epsilon = 1e-12);
        }
        assert_relative_eq!(
            h2_norm(&sys).unwrap(),
            (b * b / (1.0 - a * a)).sqrt(),
            max_relative = 1e-13
        );
    }
    // With D = 1: H2 includes tr(DᵀD): ‖G‖₂² = 1 + b²/(1 − a²).
    let sys = ss(
        &[&[0.5]],
        &[&[1.0]],
        &[&[1.0]],
        &[&[1.0]],
        TimeDomain::discrete(1.0).unwrap(),
    );
    assert_relative_eq!(
        h2_norm(&sys).unwrap(),
        (1.0 + 1.0 / 0.75f64).sqrt(),
        max_relative = 1e-13
    );
    // 1 + 1/(z − 0.5) = (z + 0.5)/(z − 0.5): |G| = 3 at θ = 0, 1/3 at θ = π.
    for h in both(&sys) {
        assert_relative_eq!(h.value, 3.0, max_relative = 1e-12);
    }
}

#[test]
fn discrete_resonance_matches_continuous_formula() {
    // A discrete rotation-damped pair z = r e^{±jφ}: G(z) = 1/((z − p)(z − p̄)) has its
    // peak near θ = φ; cross-check against a dense grid of the closed-form |G|.
    let (r, phi) = (0.98_f64, 0.7_f64);
    let (re, im) = (r * phi.cos(), r * phi.sin());
    let sys = ss(
        &[&[re, -im], &[im, re]],
        &[&[0.0], &[1.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        TimeDomain::discrete(1.0).unwrap(),
    );
    // Transfer function of this realisation: C(zI − A)⁻¹B = −im / ((z − re)² + im²).
    let g = |theta: f64| {
        let z = num_complex::Complex64::from_polar(1.0, theta);
        let den = (z - re) * (z - re) + im * im;
        (im / den).norm()
    };
    let grid_max = (0..=200_000)
        .map(|k| g(PI * k as f64 / 200_000.0))
        .fold(0.0, f64::max);
    for h in both(&sys) {
        // The grid max is below the supremum, and within the grid's quadratic error.
        assert!(grid_max <= h.value * (1.0 + 1e-12));
        assert_relative_eq!(h.value, grid_max, max_relative = 1e-6);
        assert_relative_eq!(g(h.peak_frequency), h.value, max_relative = 1e-12);
    }
}

#[test]
fn h2_first_order() {
    // 1/(s + a): ∫ e^{−2at} dt = 1/(2a).
    for a in [0.01, 1.0, 40.0] {
        let sys = ss(&[&[-a]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
        assert_relative_eq!(
            h2_norm(&sys).unwrap(),
            1.0 / (2.0 * a).sqrt(),
            max_relative = 1e-14
        );
    }
}

#[test]
fn h2_second_order() {
    // ω_n²/(s² + 2ζω_n s + ω_n²): ‖G‖₂² = ω_n/(4ζ).
    let (zeta, wn) = (0.1, 2.0);
    let sys = ss(
        &[&[0.0, 1.0], &[-wn * wn, -2.0 * zeta * wn]],
        &[&[0.0], &[wn * wn]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    assert_relative_eq!(
        h2_norm(&sys).unwrap(),
        (wn / (4.0 * zeta)).sqrt(),
        max_relative = 1e-13
    );
}

#[test]
fn unstable_gives_infinity() {
    let cases = [
        ss(&[&[0.5]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C),
        // marginal: a pole at 0
        ss(
            &[&[0.0, 1.0], &[0.0, -1.0]],
            &[&[0.0], &[1.0]],
            &[&[1.0, 0.0]],
            &[&[0.0]],
            C,
        ),
        // marginal oscillator ±j
        ss(
            &[&[0.0, 1.0], &[-1.0, 0.0]],
            &[&[0.0], &[1.0]],
            &[&[1.0, 0.0]],
            &[&[0.0]],
            C,
        ),
        // hidden unstable mode (uncontrollable): the realisation counts
        ss(
            &[&[-1.0, 0.0], &[0.0, 2.0]],
            &[&[1.0], &[0.0]],
            &[&[1.0, 1.0]],
            &[&[0.0]],
            C,
        ),
        // discrete: |λ| = 1 and |λ| > 1
        ss(
            &[&[1.0]],
            &[&[1.0]],
            &[&[1.0]],
            &[&[0.0]],
            TimeDomain::discrete(1.0).unwrap(),
        ),
        ss(
            &[&[-1.2]],
            &[&[1.0]],
            &[&[1.0]],
            &[&[0.0]],
            TimeDomain::discrete(0.5).unwrap(),
        ),
    ];
    for sys in &cases {
        for h in both(sys) {
            assert!(h.value.is_infinite() && h.value > 0.0);
            assert!(h.peak_frequency.is_nan());
        }
        assert!(h2_norm(sys).unwrap().is_infinite());
    }
}

#[test]
fn zero_inputs_or_outputs_give_zero() {
    let a = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.3 });
    let no_inputs = StateSpace::new(
        a.clone(),
        Mat::zeros(2, 0),
        Mat::from_fn(1, 2, |_, _| 1.0),
        Mat::zeros(1, 0),
        C,
    )
    .unwrap();
    let no_outputs = StateSpace::new(
        a.clone(),
        Mat::from_fn(2, 1, |_, _| 1.0),
        Mat::zeros(0, 2),
        Mat::zeros(0, 1),
        C,
    )
    .unwrap();
    // Unstable but without inputs: the transfer matrix is empty, norm 0.
    let unstable_no_outputs = StateSpace::new(
        -&a,
        Mat::from_fn(2, 1, |_, _| 1.0),
        Mat::zeros(0, 2),
        Mat::zeros(0, 1),
        TimeDomain::discrete(1.0).unwrap(),
    )
    .unwrap();
    for sys in [&no_inputs, &no_outputs, &unstable_no_outputs] {
        for h in both(sys) {
            assert!(h.value == 0.0);
            assert_eq!(h.iterations, 0);
        }
        assert!(h2_norm(sys).unwrap() == 0.0);
    }
    // B = 0 (inputs exist but do nothing) and D = 0: G ≡ 0.
    let dead = StateSpace::new(
        a,
        Mat::zeros(2, 2),
        Mat::from_fn(3, 2, |i, j| (i + j) as f64),
        Mat::zeros(3, 2),
        C,
    )
    .unwrap();
    for h in both(&dead) {
        assert!(h.value == 0.0);
    }
    assert!(h2_norm(&dead).unwrap() == 0.0);
}

#[test]
fn invalid_options_are_typed_errors() {
    let sys = ss(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let bad = [
        (
            "rel_tol",
            HinfNormOptions {
                rel_tol: 0.0,
                ..Default::default()
            },
        ),
        (
            "rel_tol",
            HinfNormOptions {
                rel_tol: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "rel_tol",
            HinfNormOptions {
                rel_tol: 1e-16,
                ..Default::default()
            },
        ),
        (
            "rel_tol",
            HinfNormOptions {
                rel_tol: f64::INFINITY,
                ..Default::default()
            },
        ),
        (
            "imag_tol",
            HinfNormOptions {
                imag_tol: -1e-6,
                ..Default::default()
            },
        ),
        (
            "imag_tol",
            HinfNormOptions {
                imag_tol: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "max_iterations",
            HinfNormOptions {
                max_iterations: 0,
                ..Default::default()
            },
        ),
    ];
    for (field, opts) in bad {
        match hinf_norm(&sys, &opts) {
            Err(VerifyError::InvalidOption { option, .. }) => assert_eq!(option, field),
            other => panic!("expected InvalidOption for {field}, got {other:?}"),
        }
    }
    // A NaN cannot reach a StateSpace: the constructor refuses it, naming the matrix.
    let err = StateSpace::new(
        Mat::from_fn(1, 1, |_, _| f64::NAN),
        Mat::zeros(1, 1),
        Mat::zeros(1, 1),
        Mat::zeros(1, 1),
        C,
    )
    .unwrap_err();
    assert!(err.to_string().contains("matrix A"));
    // A NaN frequency is refused by the frequency response.
    assert!(matches!(
        s2c_verify::sigma_max_response(&sys, &[1.0, f64::NAN]),
        Err(VerifyError::InvalidFrequency { index: 1, .. })
    ));
}

#[test]
fn too_few_iterations_is_a_typed_error() {
    // A sharp resonance needs several Hamiltonian solves; one is not enough for bisection.
    let (zeta, wn) = (1e-3, 10.0);
    let sys = ss(
        &[&[0.0, 1.0], &[-wn * wn, -2.0 * zeta * wn]],
        &[&[0.0], &[wn * wn]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    let opts = HinfNormOptions {
        method: HinfMethod::Bisection,
        max_iterations: 1,
        ..Default::default()
    };
    assert!(matches!(
        hinf_norm(&sys, &opts),
        Err(VerifyError::NoConvergence { .. })
    ));
}

/// Entries ≳ 1.4e154 overflowed the unscaled Householder norm √(Σh²): the poles came out
/// NaN and passed the stability test, G(jω) came out NaN, and the NaN was dropped by a
/// max-fold, so ‖G‖∞ and σ_max(G(j1)) were reported as 0. The values are representable
/// and now come out right.
#[test]
fn huge_but_representable_entries() {
    // A = [[−1, 0, 0], [0, −1, 0], [1e155, 0, −1]], B = e1, C = e3ᵀ: G(s) = 1e155/(s + 1)²,
    // |G(jω)| = 1e155/(1 + ω²), so ‖G‖∞ = 1e155 at ω = 0 and σ_max(G(j1)) = 5e154.
    let sys = ss(
        &[&[-1.0, 0.0, 0.0], &[0.0, -1.0, 0.0], &[1e155, 0.0, -1.0]],
        &[&[1.0], &[0.0], &[0.0]],
        &[&[0.0, 0.0, 1.0]],
        &[&[0.0]],
        C,
    );
    // Point values: closed form, a few rounding errors (1e-12).
    assert_relative_eq!(
        sigma_max_at(&sys, 1.0).unwrap(),
        5e154,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        sigma_max_at(&sys, 0.0).unwrap(),
        1e155,
        max_relative = 1e-12
    );
    for h in both(&sys) {
        // The brief's tolerance 1e-6 (the method guarantees rel_tol = 1e-9).
        assert_relative_eq!(h.value, 1e155, max_relative = 1e-6);
    }
    // A column with two huge entries, so that the reflector is a genuine rotation (its
    // √(Σh²) overflowed): A = −1e155·S with S = [[2, 1, 1], [1, 2, 1], [1, 1, 2]]
    // (symmetric, eigenvalues 4, 1, 1, so the poles are well conditioned), B = e1, C = e1ᵀ.
    // G(jω) = Σ w_i/(jω + a_i) with w_i ≥ 0, a_i > 0, so ‖G‖∞ = G(0) = e1ᵀ S⁻¹ e1 / 1e155
    // = 0.75e-155 (S⁻¹ = [[3, −1, −1], [−1, 3, −1], [−1, −1, 3]]/4).
    let s = [[2.0, 1.0, 1.0], [1.0, 2.0, 1.0], [1.0, 1.0, 2.0]];
    let rows: Vec<Vec<f64>> = s
        .iter()
        .map(|r| r.iter().map(|x| -1e155 * x).collect())
        .collect();
    let rows: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
    let sys = ss(
        &rows,
        &[&[1.0], &[0.0], &[0.0]],
        &[&[1.0, 0.0, 0.0]],
        &[&[0.0]],
        C,
    );
    assert_relative_eq!(
        sigma_max_at(&sys, 0.0).unwrap(),
        0.75e-155,
        max_relative = 1e-12
    );
    for h in both(&sys) {
        assert_relative_eq!(h.value, 0.75e-155, max_relative = 1e-6);
    }
}
