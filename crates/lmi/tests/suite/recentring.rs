//! Re-centring (`HinfOptions::recentrings`) and the rounding floor of the certificate
//! check.
//!
//! Re-centring re-solves the same LMI in the coordinates of the last point; it may only
//! lower the certified level, and where the optimum is not attained (NN3, AC4, HE1, NN1
//! with α) it must get below the single solve. The floor makes the check refuse a point
//! whose factorisation succeeds only by rounding.

use faer::mat;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfConstraints, HinfOptions, SolveInfo, SolveStatus,
    StateFeedbackDesign, SynthesisSettings,
};
use s2c_lti::{compleib, Plant, PlantMatrices, TimeDomain};

fn certified_level(d: &StateFeedbackDesign) -> f64 {
    let c = check_certificate(d).unwrap();
    assert!(
        c.lmi_checks_passed,
        "{}: {:?}",
        d.synthesis_plant.name(),
        c.reason
    );
    c.gamma_certified.unwrap()
}

#[test]
fn recentring_never_raises_the_certified_level() {
    let mut improved = Vec::new();
    for name in compleib::names() {
        let plant = compleib::plant(name).unwrap();
        for alpha in [None, Some(0.39)] {
            let on = HinfOptions::from(HinfConstraints {
                decay_rate: alpha,
                ..HinfConstraints::default()
            });
            let off = HinfOptions {
                settings: SynthesisSettings {
                    recentrings: 0,
                    ..on.settings.clone()
                },
                ..on.clone()
            };
            let d_on = hinf_state_feedback(&plant, &on)
                .unwrap()
                .into_design()
                .unwrap();
            let d_off = hinf_state_feedback(&plant, &off)
                .unwrap()
                .into_design()
                .unwrap();
            let (g_on, g_off) = (certified_level(&d_on), certified_level(&d_off));
            assert!(
                g_on <= g_off,
                "{name} α={alpha:?}: re-centred γ_c = {g_on} above single solve {g_off}"
            );
            assert_eq!(d_off.recentrings, 0);
            // Kept only when it certified lower.
            assert_eq!(d_on.recentrings > 0, g_on < g_off, "{name} α={alpha:?}");
            println!(
                "{name:>7} α={alpha:?}: {g_off:.10e} → {g_on:.10e} ({} re-centrings)",
                d_on.recentrings
            );
            if g_on < g_off * (1.0 - 1e-3) {
                improved.push(format!("{name} α={alpha:?}"));
            }
        }
    }
    // Where the optimum is not attained (the bundled reference marks both
    // `upper_bound`), re-centring gains more than 1e-3: seen NN3 5.69 → 5.06 and
    // 5.58 → 5.10, AC4 with α 0.6651 → 0.6618. Elsewhere (NN1, NN8, HE1, HF2D14) it
    // gains 1e-6 to 6e-4.
    for want in ["NN3 α=None", "NN3 α=Some(0.39)", "AC4 α=Some(0.39)"] {
        assert!(
            improved.iter().any(|s| s == want),
            "{want} not improved: {improved:?}"
        );
    }
}

/// One state, A = −1, B = 1, α = 0.5 and X = 1e9: He(AX + BY) + 2αX = 2Y − 1e9 is
/// −2e-7 in exact arithmetic for Y = 5e8 − 1e-7, far below the spacing of f64 at 1e9
/// (1.2e-7). A Cholesky of the computed value may well succeed; it proves nothing.
#[test]
fn the_check_refuses_a_point_below_the_rounding_floor() {
    let plant = Plant::new(
        "one state",
        PlantMatrices {
            a: mat![[-1.0]],
            b1: mat![[1.0]],
            b: mat![[1.0]],
            c1: mat![[1.0]],
            d11: mat![[0.0]],
            d12: mat![[0.0]],
            c: mat![[1.0]],
            d21: mat![[0.0]],
            d22: mat![[0.0]],
        },
        TimeDomain::Continuous,
    )
    .unwrap();
    let design = |x: f64, y: f64, gamma: f64| StateFeedbackDesign {
        k: mat![[y / x]],
        gamma,
        gamma_solver: gamma,
        x: mat![[x]],
        y: mat![[y]],
        decay_rate: Some(0.5),
        gain_max: None,
        include_d11: true,
        synthesis_plant: plant.clone(),
        discrete: None,
        solve: SolveInfo {
            status: SolveStatus::Optimal,
            iterations: 0,
            seconds: 0.0,
        },
        strict_margin_used: 1e-7,
        refinements: 0,
        recentrings: 0,
        method: s2c_lmi::SynthesisMethod::Lmi,
        method_note: None,
    };
    let near = check_certificate(&design(1e9, 5e8 - 1e-7, 1e12)).unwrap();
    assert!(!near.lmi_checks_passed);
    let reason = near.reason.unwrap();
    assert!(reason.contains("rounding floor"), "{reason}");
    assert!(near.rounding_floor > 1e-6, "{}", near.rounding_floor);

    // The same point at a sane scale passes: X = 1, Y = 0.25 gives 2Y − 1 = −0.5, and
    // with D12 = 0 the bounded-real block holds for a large enough γ.
    let sane = check_certificate(&design(1.0, 0.25, 10.0)).unwrap();
    assert!(sane.lmi_checks_passed, "{:?}", sane.reason);
    assert!(sane.rounding_floor < 1e-13, "{}", sane.rounding_floor);
}
