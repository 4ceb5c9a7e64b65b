//! Loop margins on textbook loops computed by hand.

use approx::assert_relative_eq;
use faer::mat;
use s2c_baselines::{loop_margins, BaselineError};
use s2c_lti::{StateSpace, TimeDomain};

/// k/(s(s+1)(s+2)) in controllable canonical form.
fn triple(k: f64) -> StateSpace {
    StateSpace::new(
        mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]],
        mat![[0.0], [0.0], [1.0]],
        mat![[k, 0.0, 0.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap()
}

/// |L(jω)| for k/(s(s+1)(s+2)), by hand.
fn mag(k: f64, w: f64) -> f64 {
    k / (w * (w * w + 1.0).sqrt() * (w * w + 4.0).sqrt())
}

/// Bisection for |L(jω)| = 1 on (lo, hi), independent of the crate.
fn crossover(k: f64) -> f64 {
    let (mut lo, mut hi) = (1e-6, 1e3);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if mag(k, m) > 1.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn third_order_type_one_loop() {
    // L = k/(s(s+1)(s+2)): ∠L = −90° − atan ω − atan(ω/2) = −180° at ω = √2, where
    // |L| = k/6, so GM = 6/k (Ogata, Modern Control Engineering, §7-6). The phase margin
    // is 90° − atan ω_c − atan(ω_c/2) at the crossover found by bisection above.
    for k in [1.0, 2.0, 4.0] {
        let m = loop_margins(&triple(k)).unwrap();
        assert_relative_eq!(m.gain_margin, 6.0 / k, max_relative = 1e-9);
        assert_relative_eq!(
            m.phase_crossover_frequency.unwrap(),
            2f64.sqrt(),
            max_relative = 1e-9
        );
        let wc = crossover(k);
        assert_relative_eq!(m.crossover_frequency.unwrap(), wc, max_relative = 1e-9);
        let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
        assert_relative_eq!(m.phase_margin_deg, pm, max_relative = 1e-8);
        assert!(m.lower_gain_margin <= 0.0, "no crossing with k < 1");
        assert!(m.closed_loop_stable);
        // M_s = max 1/|1 + L(jω)| and M_t = max |L/(1 + L)|: compare with a dense grid by
        // hand (the grid gives a lower bound; the H∞ norm is exact to 1e-9).
        let mut ms: f64 = 0.0;
        let mut mt: f64 = 0.0;
        for i in 0..200_000 {
            let w = 1e-3 * 10f64.powf(6.0 * i as f64 / 200_000.0);
            let s = num_complex::Complex64::new(0.0, w);
            let l = k / (s * (s + 1.0) * (s + 2.0));
            ms = ms.max(1.0 / (1.0 + l).norm());
            mt = mt.max((l / (1.0 + l)).norm());
        }
        assert!(m.sensitivity_peak >= ms * (1.0 - 1e-9) && m.sensitivity_peak <= ms * (1.0 + 1e-6));
        assert!(
            m.complementary_peak >= mt * (1.0 - 1e-9) && m.complementary_peak <= mt * (1.0 + 1e-6)
        );
    }
}

#[test]
fn unstable_closed_loop_is_flagged() {
    // k = 7 > 6: the closed loop is unstable, the gain "margin" is below 1.
    let m = loop_margins(&triple(7.0)).unwrap();
    assert!(!m.closed_loop_stable);
    assert!(m.sensitivity_peak.is_infinite() && m.complementary_peak.is_infinite());
    assert!(m.gain_margin.is_infinite());
    assert_relative_eq!(m.lower_gain_margin, 6.0 / 7.0, max_relative = 1e-9);
    assert!(m.phase_margin_deg < 0.0);
}

#[test]
fn first_order_loop_has_infinite_gain_margin() {
    // L = 2/(s + 1): never real negative, so GM = ∞; |L| = 1 at ω = √3 where
    // ∠L = −60°, so PM = 120°. Re L(jω) = 2/(1 + ω²) > 0, so |1 + L| > 1 with limit 1 as
    // ω → ∞: M_s = 1 (a supremum at ∞). |T| = 2/|s + 3| peaks at ω = 0: M_t = 2/3.
    let l = StateSpace::new(
        mat![[-1.0]],
        mat![[1.0]],
        mat![[2.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let m = loop_margins(&l).unwrap();
    assert!(m.gain_margin.is_infinite() && m.phase_crossover_frequency.is_none());
    assert_relative_eq!(
        m.crossover_frequency.unwrap(),
        3f64.sqrt(),
        max_relative = 1e-9
    );
    assert_relative_eq!(m.phase_margin_deg, 120.0, max_relative = 1e-9);
    assert_relative_eq!(m.sensitivity_peak, 1.0, max_relative = 1e-8);
    assert_relative_eq!(m.complementary_peak, 2.0 / 3.0, max_relative = 1e-8);
}

#[test]
fn negative_dc_gain_crossing_at_zero_frequency() {
    // L = −0.5/(s + 1): L(0) = −0.5 is real negative, so the gain can grow by 2 before the
    // closed-loop pole −1 + 0.5 k reaches 0: GM = 2 at ω = 0.
    let l = StateSpace::new(
        mat![[-1.0]],
        mat![[1.0]],
        mat![[-0.5]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let m = loop_margins(&l).unwrap();
    assert_relative_eq!(m.gain_margin, 2.0, max_relative = 1e-12);
    assert_eq!(m.phase_crossover_frequency, Some(0.0));
    assert!(m.closed_loop_stable);
    assert!(m.phase_margin_deg.is_infinite());
}

#[test]
fn non_siso_and_ill_posed_loops_are_refused() {
    let mimo = StateSpace::new(
        mat![[-1.0]],
        mat![[1.0, 1.0]],
        mat![[1.0]],
        mat![[0.0, 0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    assert!(matches!(
        loop_margins(&mimo),
        Err(BaselineError::NotSiso {
            inputs: 2,
            outputs: 1,
            ..
        })
    ));
    let disc = StateSpace::new(
        mat![[0.5]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[0.0]],
        TimeDomain::discrete(1.0).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        loop_margins(&disc),
        Err(BaselineError::NotSiso { .. })
    ));
    let ill = StateSpace::new(
        mat![[-1.0]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[-1.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    assert!(matches!(
        loop_margins(&ill),
        Err(BaselineError::IllPosedLoop { .. })
    ));
}

/// `1/(s − a)` as a one-state model.
fn first_order(a: f64) -> StateSpace {
    StateSpace::new(
        mat![[a]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap()
}

#[test]
fn subnormal_pole_gives_integrator_margins() {
    // L = 1/(s + 1e-320): the pole modulus used to underflow the grid's lower end to 0 and
    // overflow the grid size (capacity-overflow panic). Analytically (the crossings are
    // roots of Im L(jω) = −ω/(ω² + 1e-640) and of |L(jω)|² − 1): L(jω) is real only at
    // ω = 0, where L(0) = 1e320 > 0, so GM = ∞ and there is no phase crossover; |L(jω)| = 1 at
    // ω² = 1 − 1e-640, i.e. ω_c = 1 in f64, where ∠L = −atan(1/1e-320) = −90° to 1e-318
    // rad, so PM = 90°. The closed loop 1/(s + 1) is stable, S = s/(s + 1) with ‖S‖∞ = 1
    // (at ω → ∞) and T = 1/(s + 1) with ‖T‖∞ = 1 (at ω = 0). Tolerances: 1e-9 relative
    // for the crossing (bisection width 1e-14), 1e-8 for the H∞ norms (as in
    // `first_order_loop_has_infinite_gain_margin`).
    let m = loop_margins(&first_order(-1e-320)).unwrap();
    assert!(m.gain_margin.is_infinite() && m.gain_margin > 0.0);
    assert!(m.phase_crossover_frequency.is_none());
    assert!(m.lower_gain_margin <= 0.0);
    assert_relative_eq!(m.crossover_frequency.unwrap(), 1.0, max_relative = 1e-9);
    assert_relative_eq!(m.phase_margin_deg, 90.0, max_relative = 1e-9);
    assert!(m.closed_loop_stable);
    assert_relative_eq!(m.sensitivity_peak, 1.0, max_relative = 1e-8);
    assert_relative_eq!(m.complementary_peak, 1.0, max_relative = 1e-8);
}

#[test]
fn huge_pole_gives_infinite_margins() {
    // L = 1/(s + 1e306): the grid's upper end 1e3·1e306 used to overflow to ∞ (same
    // panic). Analytically |L(jω)| ≤ 1e-306 < 1, so there is no gain crossover (PM = ∞),
    // and L(jω) is real only at ω = 0 where L(0) = 1e-306 > 0 (GM = ∞). The closed loop
    // 1/(s + 1e306 + 1) is stable; S = 1 − 1/(s + 1e306 + 1) has ‖S‖∞ = 1 (its supremum
    // at ω → ∞) and T = 1/(s + 1e306 + 1) has
    // ‖T‖∞ = 1/(1e306 + 1) at ω = 0. Tolerance: 1e-8 relative (the H∞ norm's accuracy).
    let m = loop_margins(&first_order(-1e306)).unwrap();
    assert!(m.gain_margin.is_infinite() && m.phase_crossover_frequency.is_none());
    assert!(m.phase_margin_deg.is_infinite() && m.crossover_frequency.is_none());
    assert!(m.lower_gain_margin <= 0.0);
    assert!(m.closed_loop_stable);
    assert_relative_eq!(m.sensitivity_peak, 1.0, max_relative = 1e-8);
    assert_relative_eq!(
        m.complementary_peak,
        1.0 / (1e306 + 1.0),
        max_relative = 1e-8
    );
}

#[test]
fn subnormal_and_huge_poles_together_are_refused_not_guessed() {
    // L = 1/(s + 1e-320) + 1/(s + 1e306): both grid ends hit their clamps, so the span
    // 1e300/1e-300 itself overflows (the grid must still be finite). Analytically PM = 90°
    // at ω_c = 1 (the first term; the second is below 1e-306 there), but jωI − A =
    // diag(jω + 1e-320, jω + 1e306) has rcond ≈ ω/1e306 < ε for ω below about 1e290, so
    // s2c-lti cannot evaluate L on nearly the whole grid. Reporting PM = ∞ would be a
    // wrong answer; the typed error says why instead.
    let l = StateSpace::new(
        mat![[-1e-320, 0.0], [0.0, -1e306]],
        mat![[1.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    match loop_margins(&l) {
        Err(BaselineError::LoopNotEvaluable {
            failed,
            points,
            lo,
            hi,
        }) => {
            assert!(2 * failed > points && points <= 60_001);
            // The grid ends are the clamps [1e-300, 1e300].
            assert_relative_eq!(lo, 1e-300, max_relative = 1e-12);
            assert_relative_eq!(hi, 1e300, max_relative = 1e-12);
        }
        other => panic!("expected LoopNotEvaluable, got {other:?}"),
    }
}
