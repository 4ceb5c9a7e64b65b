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
