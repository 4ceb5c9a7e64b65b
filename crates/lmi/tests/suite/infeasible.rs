//! Infeasible synthesis problems come back as statuses, within the iteration limit,
//! without panics.

use faer::{mat, Mat};
use s2c_lmi::{
    hinf_state_feedback, HinfConstraints, HinfOptions, SolveStatus, Synthesis, SynthesisSettings,
};
use s2c_lti::{Plant, PlantMatrices, TimeDomain};

fn plant(a: Mat<f64>, b: Mat<f64>) -> Plant {
    let n = a.nrows();
    let nu = b.ncols();
    Plant::new(
        "test",
        PlantMatrices {
            b1: Mat::identity(n, n),
            c1: Mat::identity(n, n),
            c: Mat::identity(n, n),
            d11: Mat::zeros(n, n),
            d12: Mat::zeros(n, nu),
            d21: Mat::zeros(n, n),
            d22: Mat::zeros(n, nu),
            a,
            b,
        },
        TimeDomain::Continuous,
    )
    .unwrap()
}

fn assert_infeasible(out: &Synthesis, opts: &HinfOptions) {
    let info = out.info();
    assert!(out.design().is_none(), "expected no design, got {info:?}");
    assert!(
        matches!(
            info.status,
            SolveStatus::PrimalInfeasible | SolveStatus::DualInfeasible
        ),
        "expected an infeasibility status, got {info:?}"
    );
    assert!(info.iterations <= opts.settings.solver.max_iter);
}

#[test]
fn zero_input_with_unstable_a_is_infeasible() {
    let p = plant(mat![[1.0, 0.0], [0.0, -1.0]], Mat::zeros(2, 1));
    let opts = HinfOptions::default();
    assert_infeasible(&hinf_state_feedback(&p, &opts).unwrap(), &opts);
}

/// A = diag(−0.5, 1), B = [0; 1]: the mode at −0.5 is uncontrollable, so no K moves it
/// left of −0.5, and α = 1 cannot be reached.
#[test]
fn decay_rate_beyond_uncontrollable_mode_is_infeasible() {
    let p = plant(mat![[-0.5, 0.0], [0.0, 1.0]], mat![[0.0], [1.0]]);
    let opts = HinfOptions::from(HinfConstraints {
        decay_rate: Some(1.0),
        ..HinfConstraints::default()
    });
    assert_infeasible(&hinf_state_feedback(&p, &opts).unwrap(), &opts);
    // α = 0.4 is reachable.
    let ok = HinfOptions::from(HinfConstraints {
        decay_rate: Some(0.4),
        ..HinfConstraints::default()
    });
    assert!(hinf_state_feedback(&p, &ok).unwrap().design().is_some());
}

#[test]
fn gamma_max_below_optimum_is_infeasible() {
    let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
    let free = hinf_state_feedback(&nn4, &HinfOptions::default()).unwrap();
    let gamma_star = free.design().unwrap().gamma;
    let opts = HinfOptions::from(HinfConstraints {
        gamma_max: Some(0.5 * gamma_star),
        ..HinfConstraints::default()
    });
    assert_infeasible(&hinf_state_feedback(&nn4, &opts).unwrap(), &opts);
}

#[test]
fn gamma_min_floor_is_respected() {
    let nn4 = s2c_lti::compleib::plant("NN4").unwrap();
    let opts = HinfOptions::from(HinfConstraints {
        gamma_min: Some(5.0),
        ..HinfConstraints::default()
    });
    let d = hinf_state_feedback(&nn4, &opts)
        .unwrap()
        .into_design()
        .unwrap();
    assert!(d.gamma >= 5.0 * (1.0 - 1e-7), "γ = {}", d.gamma);
}

#[test]
fn bad_options_are_errors_naming_the_option() {
    let nn1 = s2c_lti::compleib::plant("NN1").unwrap();
    for (opts, field) in [
        (
            HinfOptions::from(HinfConstraints {
                decay_rate: Some(f64::NAN),
                ..HinfConstraints::default()
            }),
            "decay_rate",
        ),
        (
            HinfOptions::from(HinfConstraints {
                gamma_min: Some(3.0),
                gamma_max: Some(2.0),
                ..HinfConstraints::default()
            }),
            "gamma_min",
        ),
        (
            HinfOptions::from(HinfConstraints {
                x_min_eig: 0.0,
                ..HinfConstraints::default()
            }),
            "x_min_eig",
        ),
        (
            HinfOptions {
                settings: SynthesisSettings {
                    strict_margin: -1.0,
                    ..SynthesisSettings::default()
                },
                ..HinfOptions::default()
            },
            "strict_margin",
        ),
    ] {
        let err = hinf_state_feedback(&nn1, &opts).unwrap_err();
        assert!(err.to_string().contains(field), "{err}");
    }
}
