//! The conditioning bound X ⪯ x_max I (with X ⪰ x_min I, cond(X) ≤ κ = x_max / x_min):
//! it holds at the returned point, it costs γ monotonically, it is refused when
//! inconsistent, and it can make the LMI infeasible (a result, not an error).

use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfConstraints, HinfOptions, LmiError, Synthesis,
};

fn design(name: &str, kappa: Option<f64>) -> Synthesis {
    let plant = s2c_lti::compleib::plant(name).unwrap();
    let o = HinfOptions::from(HinfConstraints {
        decay_rate: Some(0.25),
        x_max_eig: kappa.map(|k| 0.1 * k),
        ..HinfConstraints::default()
    });
    hinf_state_feedback(&plant, &o).unwrap()
}

#[test]
fn the_bound_holds_and_costs_gamma_monotonically() {
    for name in ["NN4", "AC15", "REA2"] {
        let mut last = 0.0;
        for kappa in [None, Some(100.0), Some(10.0)] {
            let d = design(name, kappa).into_design().unwrap();
            let c = check_certificate(&d).unwrap();
            assert!(c.lmi_checks_passed, "{name} κ={kappa:?}: {:?}", c.reason);
            if let Some(k) = kappa {
                // Interior-point tolerance: the bound may be exceeded by ~1e-7 relative.
                assert!(
                    c.x_max_eig / c.x_min_eig <= k * (1.0 + 1e-6),
                    "{name}: cond(X) = {} > κ = {k}",
                    c.x_max_eig / c.x_min_eig
                );
                let b = c.overshoot_bound().unwrap();
                assert!(b <= k.sqrt() - 1.0 + 1e-6);
            }
            // A tighter feasible set can only raise the optimal γ.
            assert!(d.gamma >= last * (1.0 - 1e-6), "{name} κ={kappa:?}");
            last = d.gamma;
        }
    }
}

#[test]
fn a_tight_bound_can_be_infeasible_and_a_bad_one_is_refused() {
    // NN1 with α = 0.25: κ = 3 has no solution (found by this project's scan of κ).
    assert!(matches!(design("NN1", Some(3.0)), Synthesis::NoDesign(_)));
    let plant = s2c_lti::compleib::plant("NN1").unwrap();
    for bad in [0.05, 0.1, f64::NAN, f64::INFINITY] {
        let o = HinfOptions::from(HinfConstraints {
            x_max_eig: Some(bad),
            ..HinfConstraints::default()
        });
        let e = hinf_state_feedback(&plant, &o).unwrap_err();
        assert!(
            matches!(
                &e,
                LmiError::InvalidOption {
                    option: "x_max_eig",
                    ..
                }
            ),
            "{bad}: {e}"
        );
    }
}
