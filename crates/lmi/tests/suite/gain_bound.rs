//! The gain bound `‖K‖₂ ≤ gain_max` (`HinfOptions::gain_max`): it holds at the returned
//! gain (checked here by faer's SVD, independently of the certificate code), it costs γ
//! monotonically, it makes an unstabilisable bound infeasible, and bad values are refused.

use faer::mat;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfConstraints, HinfOptions, LmiError, SolveStatus,
    Synthesis,
};
use s2c_lti::{compleib, Plant, PlantMatrices, TimeDomain};

fn spectral_norm(k: faer::MatRef<'_, f64>) -> f64 {
    k.singular_values()
        .unwrap()
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

#[test]
fn the_bound_holds_and_costs_gamma_monotonically() {
    // NN4 (attained optimum, ‖K‖ ≈ 1.6 free) and NN3 (not attained, ‖K‖ ≈ 1e5 free).
    for (name, bounds) in [("NN4", [1.0, 0.5, 0.2]), ("NN3", [1000.0, 300.0, 100.0])] {
        let plant = compleib::plant(name).unwrap();
        let free = hinf_state_feedback(&plant, &HinfOptions::default())
            .unwrap()
            .into_design()
            .unwrap();
        let mut last = check_certificate(&free).unwrap().gamma_certified.unwrap();
        let free_norm = spectral_norm(free.k.as_ref());
        assert!(
            free_norm > bounds[0],
            "{name}: the bounds should bind ({free_norm})"
        );
        for k_max in bounds {
            let opts = HinfOptions::from(HinfConstraints {
                gain_max: Some(k_max),
                ..HinfConstraints::default()
            });
            let d = hinf_state_feedback(&plant, &opts)
                .unwrap()
                .into_design()
                .unwrap_or_else(|| panic!("{name} ‖K‖ ≤ {k_max}: no design"));
            let c = check_certificate(&d).unwrap();
            assert!(c.lmi_checks_passed, "{name} ‖K‖ ≤ {k_max}: {:?}", c.reason);
            let norm = spectral_norm(d.k.as_ref());
            assert!(
                norm <= k_max * (1.0 + 1e-6),
                "{name}: ‖K‖ = {norm} > {k_max}"
            );
            approx::assert_relative_eq!(c.gain_norm, norm, max_relative = 1e-12);
            // A smaller feasible set can only raise the certified level (1e-6: solver
            // tolerance between nearby problems).
            let gc = c.gamma_certified.unwrap();
            assert!(
                gc >= last * (1.0 - 1e-6),
                "{name} ‖K‖ ≤ {k_max}: {gc} < {last}"
            );
            last = gc;
        }
    }
}

#[test]
fn a_bound_below_the_stabilising_gain_is_infeasible() {
    // ẋ = x + u: u = k x is stable only for k < −1, so ‖K‖ ≤ 0.5 admits no design.
    let plant = Plant::new(
        "unstable scalar",
        PlantMatrices {
            a: mat![[1.0]],
            b1: mat![[1.0]],
            b: mat![[1.0]],
            c1: mat![[1.0], [0.0]],
            d11: mat![[0.0], [0.0]],
            d12: mat![[0.0], [1.0]],
            c: mat![[1.0]],
            d21: mat![[0.0]],
            d22: mat![[0.0]],
        },
        TimeDomain::Continuous,
    )
    .unwrap();
    let opts = HinfOptions::from(HinfConstraints {
        gain_max: Some(0.5),
        ..HinfConstraints::default()
    });
    match hinf_state_feedback(&plant, &opts).unwrap() {
        Synthesis::NoDesign(info) => assert!(
            matches!(
                info.status,
                SolveStatus::PrimalInfeasible | SolveStatus::DualInfeasible
            ),
            "{info:?}"
        ),
        Synthesis::Design(d) => panic!("designed K = {:?} under ‖K‖ ≤ 0.5", d.k),
    }
    // A bound above the stabilising gains is feasible and holds.
    let opts = HinfOptions::from(HinfConstraints {
        gain_max: Some(5.0),
        ..HinfConstraints::default()
    });
    let d = hinf_state_feedback(&plant, &opts)
        .unwrap()
        .into_design()
        .unwrap();
    assert!(
        d.k[(0, 0)] < -1.0 && d.k[(0, 0)] >= -5.0 * (1.0 + 1e-6),
        "{:?}",
        d.k
    );
}

#[test]
fn bad_bounds_are_refused_naming_the_option() {
    let plant = compleib::plant("NN4").unwrap();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = HinfOptions::from(HinfConstraints {
            gain_max: Some(bad),
            ..HinfConstraints::default()
        });
        let e = hinf_state_feedback(&plant, &opts).unwrap_err();
        assert!(
            matches!(
                e,
                LmiError::InvalidOption {
                    option: "gain_max",
                    ..
                }
            ),
            "{bad}: {e}"
        );
    }
}
