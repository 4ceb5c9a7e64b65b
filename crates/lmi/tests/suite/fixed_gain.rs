//! Certificates for a fixed gain (`s2c_lmi::analysis`, docs/method.md §5a) against
//! independent references:
//!
//! - analytic loops: ẋ = −a x + w, z = x (‖T‖∞ = 1/a), its discrete twin
//!   (‖T‖∞ = 1/(1 − a)), a peak at ω = ∞ ((s + 1)/(s + 2), norm 1), κ = 1 for a normal
//!   A_cl, and the Jordan-type A = [[−1, c], [0, −1]] against a brute-force search over P
//!   and the true peak of ‖e^(At)‖;
//! - the synthesis design of each of the 18 bundled COMPleib plants (discrete DIS5
//!   through its discrete gain K_d): γ_a against the Hamiltonian ‖T_zw‖∞ of s2c-verify,
//!   and the envelope bounds against every trial of s2c-verify's Monte Carlo (default
//!   options, as the design loop's verification uses them);
//! - the same properties on random stable loops (proptest, fixed seed);
//! - misuse: typed errors for NaN, wrong shapes, bad α, bad options and hints.

use faer::{mat, Mat};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use s2c_lmi::{
    decay_certificate, envelope_curve, hinf_certificate, hinf_state_feedback, min_envelope,
    settling_envelope, AnalysisOptions, Envelope, HinfOptions, LmiError,
};
use s2c_lti::{StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, monte_carlo_trials, HinfNormOptions, MonteCarloOptions};

/// The accuracy the issue asks of γ_a where the LMI is well posed.
fn gamma_tight(gamma_a: f64, norm: f64) -> bool {
    gamma_a >= norm && gamma_a <= norm * (1.0 + 1e-5) + 1e-9
}

fn ss(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>, time: TimeDomain) -> StateSpace {
    StateSpace::new(a, b, c, d, time).unwrap()
}

fn norm_of(sys: &StateSpace) -> f64 {
    hinf_norm(sys, &HinfNormOptions::default()).unwrap().value
}

/// The synthesis design's closed loop T_zw on the plant as given (a discrete plant through
/// its discrete gain K_d, docs/method.md §3), by the given synthesis method.
fn design_loop(name: &str, method: s2c_lmi::SynthesisMethod) -> StateSpace {
    let plant = s2c_lti::compleib::plant(name).unwrap();
    let mut o = HinfOptions::default();
    o.settings.method = method;
    let d = hinf_state_feedback(&plant, &o)
        .unwrap()
        .into_design()
        .unwrap_or_else(|| panic!("{name}: no design"));
    let k: Mat<f64> = match &d.discrete {
        Some(dg) => dg.k_d.clone(),
        None => d.k.clone(),
    };
    plant.closed_loop(k.as_ref()).unwrap()
}

/// Worst ratios measured / bound over the Monte Carlo trials, after asserting that no
/// trial exceeds the envelopes' bounds: overshoot ≤ √κ − 1 (for both envelopes) and
/// settling ≤ the grid-rounded bound; a trial that never settles is allowed only when the
/// bound lies beyond the horizon.
fn check_monte_carlo(label: &str, cl: &StateSpace, e0: &Envelope, es: &Envelope) -> (f64, f64) {
    let mc = MonteCarloOptions::default();
    let dt = cl.time().sample_time().unwrap_or(mc.dt);
    let steps = (mc.horizon / dt).round();
    let trials = monte_carlo_trials(cl, &mc).unwrap();
    let os_bound = e0.overshoot_bound().unwrap();
    let os_bound_s = es.overshoot_bound().unwrap();
    let ts_bound = es.settling_bound(Some(dt)).unwrap();
    let (mut os_ratio, mut ts_ratio) = (0.0_f64, 0.0_f64);
    for (i, t) in trials.iter().enumerate() {
        assert!(
            t.overshoot <= os_bound && t.overshoot <= os_bound_s,
            "{label}: trial {i} overshoot {} above the bound {os_bound} (α = 0) / {os_bound_s}",
            t.overshoot
        );
        if os_bound > 0.0 {
            os_ratio = os_ratio.max(t.overshoot / os_bound);
        }
        match t.settling_time {
            Some(ts) => {
                assert!(
                    ts <= ts_bound,
                    "{label}: trial {i} settles at {ts} after its bound {ts_bound}"
                );
                ts_ratio = ts_ratio.max(ts / ts_bound);
            }
            None => assert!(
                ts_bound > steps * dt,
                "{label}: trial {i} never settles within {} s although the bound is {ts_bound}",
                steps * dt
            ),
        }
    }
    (os_ratio, ts_ratio)
}

// ---------------------------------------------------------------------------------------
// Analytic loops.

/// ẋ = −a x + w, z = x: |T(jω)| = 1/|jω + a|, peak 1/a at ω = 0; with and without the hint.
#[test]
fn scalar_first_order_level_is_one_over_a() {
    let opts = AnalysisOptions::default();
    for a in [0.01, 0.5, 2.0, 100.0] {
        let sys = ss(
            mat![[-a]],
            mat![[1.0]],
            mat![[1.0]],
            mat![[0.0]],
            TimeDomain::Continuous,
        );
        let exact = 1.0 / a;
        for hint in [None, Some(exact)] {
            let c = hinf_certificate(&sys, hint, &opts).unwrap();
            let g = c
                .gamma_a
                .unwrap_or_else(|| panic!("a = {a}: {:?}", c.reason));
            assert!(gamma_tight(g, exact), "a = {a}, hint {hint:?}: γ_a = {g}");
            assert!(c.x_min_eig > 0.0 && c.lmi_max_eig < 0.0, "{c:?}");
        }
    }
}

/// x[k+1] = a x + w, z = x: |T(e^{jθ})| = 1/|e^{jθ} − a|, peak 1/(1 − a) at θ = 0 for
/// 0 < a < 1 (and 1/(1 + |a|)... at θ = π for a < 0: 1/(1 − |a|) again).
#[test]
fn scalar_discrete_level_is_one_over_one_minus_a() {
    let opts = AnalysisOptions::default();
    let time = TimeDomain::discrete(0.5).unwrap();
    for a in [0.5, -0.9, 0.0, 0.99] {
        let sys = ss(mat![[a]], mat![[1.0]], mat![[1.0]], mat![[0.0]], time);
        let exact = 1.0 / (1.0 - f64::abs(a));
        let c = hinf_certificate(&sys, Some(exact), &opts).unwrap();
        let g = c.gamma_a.unwrap();
        assert!(gamma_tight(g, exact), "a = {a}: γ_a = {g}, exact {exact}");
        // An unstable discrete loop: no certificate, a reason.
        let bad = ss(mat![[1.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], time);
        let c = hinf_certificate(&bad, None, &opts).unwrap();
        assert!(c.gamma_a.is_none() && c.reason.unwrap().contains("not stable"));
    }
}

/// (s + 1)/(s + 2) = 1 − 1/(s + 2): the supremum 1 is approached only as ω → ∞ (the D11
/// block decides), and the certificate must still be tight.
#[test]
fn peak_at_infinite_frequency() {
    let sys = ss(
        mat![[-2.0]],
        mat![[1.0]],
        mat![[-1.0]],
        mat![[1.0]],
        TimeDomain::Continuous,
    );
    let c = hinf_certificate(&sys, Some(1.0), &AnalysisOptions::default()).unwrap();
    assert!(gamma_tight(c.gamma_a.unwrap(), 1.0), "{c:?}");
}

/// An unstable continuous loop: no certificate, no envelope, no decay — reasons, not errors.
#[test]
fn an_unstable_loop_has_no_certificates() {
    let opts = AnalysisOptions::default();
    let a = mat![[0.1, 1.0], [0.0, -1.0]];
    let sys = ss(
        a.clone(),
        mat![[1.0], [1.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    );
    let c = hinf_certificate(&sys, Some(f64::INFINITY), &opts).unwrap();
    assert!(c.gamma_a.is_none() && c.reason.is_some());
    let e = min_envelope(a.as_ref(), TimeDomain::Continuous, 0.0, &opts).unwrap();
    assert!(e.kappa.is_none() && e.overshoot_bound().is_none() && e.reason.is_some());
    let e = settling_envelope(a.as_ref(), TimeDomain::Continuous, &opts).unwrap();
    assert!(e.settling_bound(Some(0.01)).is_none());
    assert!(envelope_curve(a.as_ref(), TimeDomain::Continuous, &opts)
        .unwrap()
        .is_empty());
    let d = decay_certificate(a.as_ref(), TimeDomain::Continuous, 0.0, &opts).unwrap();
    assert!(!d.certified && d.reason.is_some());
}

/// A normal (symmetric) A_cl: P = I satisfies the decay inequality for every α up to the
/// decay rate, so κ*(α) = 1; the settling bound is then ln 50 / α.
#[test]
fn normal_loop_has_unit_kappa() {
    let opts = AnalysisOptions::default();
    let a = mat![[-2.0, 1.0, 0.0], [1.0, -3.0, 0.5], [0.0, 0.5, -1.5]];
    let decay = s2c_lti::decay_rate(a.as_ref(), TimeDomain::Continuous).unwrap();
    for alpha in [0.0, 0.5 * decay, 0.9 * decay] {
        let e = min_envelope(a.as_ref(), TimeDomain::Continuous, alpha, &opts).unwrap();
        let k = e.kappa.unwrap();
        assert!((1.0..1.0 + 1e-6).contains(&k), "α = {alpha}: κ = {k}");
    }
    let e = min_envelope(a.as_ref(), TimeDomain::Continuous, 0.5 * decay, &opts).unwrap();
    let t = e.settling_bound(None).unwrap();
    assert!((t - 50f64.ln() / (0.5 * decay)).abs() <= 1e-5 * t, "{t}");
    // A discrete normal loop: the same with ρ.
    let ad = mat![[0.5, 0.1], [0.1, 0.3]];
    let time = TimeDomain::discrete(0.1).unwrap();
    let e = min_envelope(ad.as_ref(), time, 0.0, &opts).unwrap();
    assert!((1.0..1.0 + 1e-6).contains(&e.kappa.unwrap()), "{e:?}");
}

/// max_t ‖e^{At}‖₂ for A = [[−1, c], [0, −1]]: e^{At} = e^{−t} [[1, ct], [0, 1]], whose
/// largest singular value is (ct/2 + √(1 + (ct/2)²)) e^{−t}; maximised on a fine grid.
fn jordan_peak(c: f64) -> f64 {
    (0..=200_000)
        .map(|k| {
            let t = k as f64 * 1e-4;
            let h = 0.5 * c * t;
            (h + (1.0 + h * h).sqrt()) * (-t).exp()
        })
        .fold(0.0, f64::max)
}

/// min cond(P) over P = [[1, b], [b, d]] with AᵀP + PA ⪯ 0 for A = [[−1, c], [0, −1]]
/// (AᵀP + PA = [[−2, c − 2b], [c − 2b, 2bc − 2d]]; P may be normalised to p₁₁ = 1), by a
/// grid search refined three times around its best point.
fn jordan_brute_force(c: f64) -> f64 {
    let cond = |b: f64, d: f64| {
        // Feasible: d − bc ≥ 0 and 4(d − bc) ≥ (c − 2b)²; P ≻ 0: d > b².
        if d - b * c < 0.0 || 4.0 * (d - b * c) < (c - 2.0 * b).powi(2) || d <= b * b {
            return f64::INFINITY;
        }
        let (tr, det) = (1.0 + d, d - b * b);
        let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
        (0.5 * tr + disc) / (0.5 * tr - disc)
    };
    let (mut bc, mut dc) = (0.0, 1.0);
    let (mut bw, mut dw) = (2.0 * c, 2.0 * c * c);
    let mut best = f64::INFINITY;
    for _ in 0..4 {
        let n = 400;
        let (b0, d0) = (bc, dc);
        for i in 0..=n {
            for j in 0..=n {
                let b = b0 - bw + 2.0 * bw * i as f64 / n as f64;
                let d = (d0 - dw + 2.0 * dw * j as f64 / n as f64).max(1e-9);
                let k = cond(b, d);
                if k < best {
                    best = k;
                    (bc, dc) = (b, d);
                }
            }
        }
        bw *= 0.05;
        dw *= 0.05;
    }
    best
}

/// The non-normal A = [[−1, c], [0, −1]]: κ*(0) = 1 for c ≤ 2 (A + Aᵀ ⪯ 0), above it the
/// brute-force minimum over P; and √κ*(0) ≥ max_t ‖e^{At}‖ (the envelope is a bound).
#[test]
fn jordan_block_kappa_matches_brute_force() {
    let opts = AnalysisOptions::default();
    for c in [1.0, 2.0, 4.0, 10.0] {
        let a = mat![[-1.0, c], [0.0, -1.0]];
        let e = min_envelope(a.as_ref(), TimeDomain::Continuous, 0.0, &opts).unwrap();
        let k = e.kappa.unwrap();
        assert!(e.optimal, "{e:?}");
        let brute = jordan_brute_force(c);
        // The SDP's optimum is not above a feasible point (solver tolerance 1e-6), and the
        // refined grid is within 1e-4 of the optimum.
        assert!(
            k <= brute * (1.0 + 1e-6) && k >= brute * (1.0 - 1e-4),
            "c = {c}: κ = {k}, brute force {brute}"
        );
        let peak = jordan_peak(c);
        assert!(k.sqrt() >= peak, "c = {c}: √κ = {} < peak {peak}", k.sqrt());
        if c <= 2.0 {
            assert!(k <= 1.0 + 1e-6, "c = {c}: κ = {k}");
        }
    }
}

/// The trade-off curve starts at α = 0 with the overshoot-optimal κ, and κ*(α) grows.
#[test]
fn tradeoff_curve_is_monotone_and_starts_at_zero() {
    let opts = AnalysisOptions::default();
    let a = mat![[-1.0, 5.0], [0.0, -2.0]];
    let curve = envelope_curve(a.as_ref(), TimeDomain::Continuous, &opts).unwrap();
    assert_eq!(curve.len(), opts.curve_points);
    assert!(curve[0].alpha.abs() < f64::MIN_POSITIVE);
    let e0 = min_envelope(a.as_ref(), TimeDomain::Continuous, 0.0, &opts).unwrap();
    assert!((curve[0].kappa.unwrap() / e0.kappa.unwrap() - 1.0).abs() < 1e-9);
    for w in curve.windows(2) {
        assert!(w[1].alpha > w[0].alpha);
        assert!(
            w[1].kappa.unwrap() >= w[0].kappa.unwrap() * (1.0 - 1e-6),
            "{w:?}"
        );
    }
    // The settling-optimal envelope is no worse than any curve point.
    let es = settling_envelope(a.as_ref(), TimeDomain::Continuous, &opts).unwrap();
    let best_curve = curve
        .iter()
        .filter_map(|e| e.settling_bound(None))
        .fold(f64::INFINITY, f64::min);
    assert!(es.settling_bound(None).unwrap() <= best_curve * (1.0 + 1e-9));
}

/// Decay: certified just below the decay rate, refused at and above it, in both domains.
#[test]
fn decay_certificate_brackets_the_decay_rate() {
    let opts = AnalysisOptions::default();
    let a = mat![[-0.5, 20.0], [0.0, -0.7]];
    let d = s2c_lti::decay_rate(a.as_ref(), TimeDomain::Continuous).unwrap();
    let ok =
        decay_certificate(a.as_ref(), TimeDomain::Continuous, d * (1.0 - 1e-6), &opts).unwrap();
    assert!(ok.certified && ok.margin > 0.0, "{ok:?}");
    for alpha in [d, d * (1.0 + 1e-6)] {
        let no = decay_certificate(a.as_ref(), TimeDomain::Continuous, alpha, &opts).unwrap();
        assert!(!no.certified, "α = {alpha}: {no:?}");
    }
    let time = TimeDomain::discrete(0.2).unwrap();
    let ad = mat![[0.9, 3.0], [0.0, 0.5]];
    let d = s2c_lti::decay_rate(ad.as_ref(), time).unwrap();
    assert!(
        decay_certificate(ad.as_ref(), time, d * 0.999, &opts)
            .unwrap()
            .certified
    );
    assert!(
        !decay_certificate(ad.as_ref(), time, d * 1.001, &opts)
            .unwrap()
            .certified
    );
}

// ---------------------------------------------------------------------------------------
// The 18 bundled plants.

/// The synthesis design of every bundled plant: γ_a against the Hamiltonian norm, the
/// envelopes against every Monte Carlo trial, the decay certificate against the poles
/// (s2c-lti's eigenvalues).
///
/// The designs are the default ones (`auto`: the Riccati path on 15 of the 18), and
/// HF2D14's LMI design besides. HF2D14 is the exception, by either path: its A_cl has entries ≈ 1e7 against slow eigenvalues
/// of −2 to −29 (a near-cancelling gain, ‖K‖ ≈ 1e6). The Cholesky re-check's rounding
/// floor (≈ 1.1e-6 there, from 4(m + 1)u·‖A_cl‖‖X‖) exceeds the BRL's room below
/// ≈ 1.15 ‖T_zw‖∞, in every frame tried, so γ_a is a valid certificate (≥ the norm) only
/// within 25 % of it (seen 15 % on both loops); and on the LMI design's loop the envelope
/// SDP ends in a numerical error, so κ comes from the Lyapunov fallback (κ ≈ 3.3e7, valid
/// but loose), reported as not optimal. The bounds must still hold on every trial.
#[test]
fn bundled_plants_certificates_bound_their_measurements() {
    let opts = AnalysisOptions::default();
    let (mut worst_gamma, mut worst_os, mut worst_ts) = (0.0_f64, 0.0_f64, 0.0_f64);
    use s2c_lmi::SynthesisMethod::{Auto, Lmi};
    let cases = s2c_lti::compleib::names()
        .iter()
        .map(|n| (*n, Auto))
        .chain([("HF2D14", Lmi)]);
    for (name, method) in cases {
        let cl = design_loop(name, method);
        let norm = norm_of(&cl);
        let c = hinf_certificate(&cl, Some(norm), &opts).unwrap();
        let g = c
            .gamma_a
            .unwrap_or_else(|| panic!("{name}: no γ_a: {:?}", c.reason));
        assert!(g >= norm, "{name}: γ_a = {g} below ‖T_zw‖∞ = {norm}");
        let e0 = min_envelope(cl.a(), cl.time(), 0.0, &opts).unwrap();
        let es = settling_envelope(cl.a(), cl.time(), &opts).unwrap();
        let decay = cl.decay_rate().unwrap();
        // Certified 1e-5 below the poles' decay rate (NN3's ill-conditioned loop, κ ≈ 4e6,
        // not at 1e-6; every other design at 1e-6), never at or above it.
        let dc = decay_certificate(cl.a(), cl.time(), decay * (1.0 - 1e-5), &opts).unwrap();
        assert!(dc.certified, "{name}: decay {decay} not certified: {dc:?}");
        let above = decay_certificate(cl.a(), cl.time(), decay * (1.0 + 1e-9), &opts).unwrap();
        assert!(
            !above.certified,
            "{name}: decay above {decay} certified: {above:?}"
        );
        if name == "HF2D14" {
            assert!(g <= 1.25 * norm, "{name}: γ_a = {g}, norm {norm}");
            if method == Lmi {
                // The SDP fails; the Lyapunov fallback is a valid (loose) envelope, marked so.
                assert!(
                    e0.kappa.is_some() && !e0.optimal && e0.reason.is_some(),
                    "{e0:?}"
                );
            } else {
                assert!(e0.kappa.is_some(), "{e0:?}");
            }
            let (os, ts) = check_monte_carlo(name, &cl, &e0, &es);
            eprintln!(
                "{name}: γ_a/‖T_zw‖∞ − 1 = {:.3e}, κ = {:.3e}, overshoot/bound = {os:.4}, \
                 settling/bound = {ts:.3}",
                g / norm - 1.0,
                e0.kappa.unwrap()
            );
            continue;
        }
        assert!(gamma_tight(g, norm), "{name}: γ_a = {g}, ‖T_zw‖∞ = {norm}");
        worst_gamma = worst_gamma.max(g / norm - 1.0);
        // Without the hint the level is found from the SDP's own γ, just as tight.
        let g0 = hinf_certificate(&cl, None, &opts).unwrap().gamma_a.unwrap();
        assert!(
            gamma_tight(g0, norm),
            "{name}: no hint: γ_a = {g0}, norm {norm}"
        );
        assert!(
            e0.kappa.is_some() && e0.optimal,
            "{name}: no SDP envelope at α = 0: {e0:?}"
        );
        assert!(es.kappa.is_some(), "{name}: no settling envelope: {es:?}");
        let (os, ts) = check_monte_carlo(name, &cl, &e0, &es);
        worst_os = worst_os.max(os);
        worst_ts = worst_ts.max(ts);
    }
    eprintln!(
        "worst γ_a/‖T_zw‖∞ − 1 = {worst_gamma:.3e}; worst overshoot/bound = {worst_os:.3}; \
         worst settling/bound = {worst_ts:.3}"
    );
}

// ---------------------------------------------------------------------------------------
// Random stable loops.

/// A random loop of order n with nw inputs and nz outputs whose A is shifted so that its
/// spectral abscissa is −shift (continuous) or its spectral radius is 1/(1 + shift)
/// (discrete, ts = 0.1).
fn random_loop(
    n: usize,
    nw: usize,
    nz: usize,
    v: &[f64],
    shift: f64,
    discrete: bool,
) -> StateSpace {
    let mut it = v.iter().copied();
    let mut take = |r: usize, c: usize| Mat::<f64>::from_fn(r, c, |_, _| it.next().unwrap());
    let a0 = take(n, n);
    let b = take(n, nw);
    let c = take(nz, n);
    let d = take(nz, nw).as_ref() * 0.3;
    if discrete {
        let rho = s2c_lti::spectral_radius(a0.as_ref()).unwrap().max(1e-3);
        let a = a0.as_ref() * (1.0 / (rho * (1.0 + shift)));
        ss(a, b, c, d, TimeDomain::discrete(0.1).unwrap())
    } else {
        let sa = s2c_lti::spectral_abscissa(a0.as_ref()).unwrap();
        let a = Mat::from_fn(n, n, |i, j| {
            a0[(i, j)] - if i == j { sa + shift } else { 0.0 }
        });
        ss(a, b, c, d, TimeDomain::Continuous)
    }
}

fn loops() -> impl Strategy<Value = StateSpace> {
    (
        1usize..=4,
        1usize..=2,
        1usize..=2,
        0.05f64..1.0,
        any::<bool>(),
    )
        .prop_flat_map(|(n, nw, nz, shift, discrete)| {
            prop::collection::vec(-2.0f64..2.0, n * n + n * nw + nz * n + nz * nw)
                .prop_map(move |v| random_loop(n, nw, nz, &v, shift, discrete))
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: RngSeed::Fixed(20261218),
        ..ProptestConfig::default()
    })]

    /// On random stable loops: γ_a is within 1e-5 of the Hamiltonian norm and above it,
    /// and no Monte Carlo trial exceeds the overshoot or the settling bound.
    #[test]
    fn random_loops_certificates_are_tight_and_bound_the_trials(cl in loops()) {
        let opts = AnalysisOptions::default();
        let norm = norm_of(&cl);
        let c = hinf_certificate(&cl, Some(norm), &opts).unwrap();
        let g = c.gamma_a.unwrap();
        prop_assert!(gamma_tight(g, norm), "γ_a = {}, norm {}: {:?}", g, norm, c);
        let e0 = min_envelope(cl.a(), cl.time(), 0.0, &opts).unwrap();
        let es = settling_envelope(cl.a(), cl.time(), &opts).unwrap();
        prop_assert!(e0.kappa.is_some() && es.kappa.is_some(), "{:?} {:?}", e0, es);
        check_monte_carlo("random loop", &cl, &e0, &es);
    }
}

// ---------------------------------------------------------------------------------------
// Misuse and serde.

#[test]
fn bad_input_is_a_typed_error() {
    let opts = AnalysisOptions::default();
    let a = mat![[-1.0, 0.0], [0.0, -2.0]];
    let c = TimeDomain::Continuous;
    // α < 0 and NaN.
    for alpha in [-0.1, f64::NAN, f64::INFINITY] {
        let e = min_envelope(a.as_ref(), c, alpha, &opts).unwrap_err();
        assert!(
            matches!(
                e,
                LmiError::InvalidArgument {
                    argument: "alpha",
                    ..
                }
            ),
            "{e}"
        );
        assert!(decay_certificate(a.as_ref(), c, alpha, &opts).is_err());
    }
    // A NaN entry names the entry.
    let nan = mat![[-1.0, f64::NAN], [0.0, -2.0]];
    let e = min_envelope(nan.as_ref(), c, 0.0, &opts).unwrap_err();
    assert!(
        matches!(&e, LmiError::NonFinite { what, .. } if what.contains("(0, 1)")),
        "{e}"
    );
    assert!(settling_envelope(nan.as_ref(), c, &opts).is_err());
    assert!(envelope_curve(nan.as_ref(), c, &opts).is_err());
    assert!(decay_certificate(nan.as_ref(), c, 0.0, &opts).is_err());
    // Not square, empty.
    let rect = Mat::<f64>::zeros(2, 3);
    let e = min_envelope(rect.as_ref(), c, 0.0, &opts).unwrap_err();
    assert!(
        matches!(
            e,
            LmiError::NotSquare {
                matrix: "A_cl",
                rows: 2,
                cols: 3
            }
        ),
        "{e}"
    );
    assert!(settling_envelope(Mat::<f64>::zeros(0, 0).as_ref(), c, &opts).is_err());
    // Bad hints.
    let sys = ss(
        a.clone(),
        mat![[1.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        c,
    );
    for h in [f64::NAN, -1.0] {
        let e = hinf_certificate(&sys, Some(h), &opts).unwrap_err();
        assert!(
            matches!(
                e,
                LmiError::InvalidArgument {
                    argument: "hinf_norm",
                    ..
                }
            ),
            "{e}"
        );
    }
    // A wrong (too low) hint costs nothing but tightness: the certificate stays sound.
    let norm = norm_of(&sys);
    let g = hinf_certificate(&sys, Some(0.5 * norm), &opts)
        .unwrap()
        .gamma_a
        .unwrap();
    assert!(g >= norm, "{g} < {norm}");
    // Invalid options name the field.
    for (field, bad) in [
        (
            "strict_margin",
            AnalysisOptions {
                strict_margin: f64::NAN,
                ..AnalysisOptions::default()
            },
        ),
        (
            "centre_offset",
            AnalysisOptions {
                centre_offset: 0.0,
                ..AnalysisOptions::default()
            },
        ),
        (
            "settling_grid",
            AnalysisOptions {
                settling_grid: 1,
                ..AnalysisOptions::default()
            },
        ),
        (
            "curve_points",
            AnalysisOptions {
                curve_points: 0,
                ..AnalysisOptions::default()
            },
        ),
        (
            "max_iter",
            AnalysisOptions {
                solver: s2c_lmi::SolverSettings {
                    max_iter: 0,
                    ..Default::default()
                },
                ..AnalysisOptions::default()
            },
        ),
    ] {
        let e = hinf_certificate(&sys, None, &bad).unwrap_err();
        assert!(
            matches!(&e, LmiError::InvalidOption { option, .. } if *option == field),
            "{field}: {e}"
        );
        assert!(min_envelope(a.as_ref(), c, 0.0, &bad).is_err());
    }
}

#[test]
fn certificates_round_trip_through_json() {
    let opts = AnalysisOptions::default();
    let a = mat![[-1.0, 4.0], [0.0, -1.5]];
    let sys = ss(
        a.clone(),
        mat![[1.0], [0.5]],
        mat![[1.0, 0.0]],
        mat![[0.1]],
        TimeDomain::Continuous,
    );
    let c = hinf_certificate(&sys, None, &opts).unwrap();
    assert_eq!(s2c_json::round_trip(&c).unwrap().0, c);
    let e = settling_envelope(a.as_ref(), TimeDomain::Continuous, &opts).unwrap();
    assert_eq!(s2c_json::round_trip(&e).unwrap().0, e);
    let d = decay_certificate(a.as_ref(), TimeDomain::Continuous, 0.5, &opts).unwrap();
    assert_eq!(s2c_json::round_trip(&d).unwrap().0, d);
    assert_eq!(s2c_json::round_trip(&opts).unwrap().0, opts);
    // Absent certificates carry NaN margins, written as "nan" and read back as NaN.
    let unstable = ss(
        mat![[1.0]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    );
    let c = hinf_certificate(&unstable, None, &opts).unwrap();
    let (back, text) = s2c_json::round_trip(&c).unwrap();
    assert!(text.contains(r#""gamma_a":null"#) && text.contains(r#""x_min_eig":"nan""#));
    assert!(back.gamma_a.is_none() && back.x_min_eig.is_nan());
}
