//! Nelder–Mead on functions with known minima.

use approx::assert_relative_eq;
use s2c_baselines::{nelder_mead, BaselineError, NelderMeadOptions};

fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

#[test]
fn rosenbrock_from_the_classic_start() {
    // Minimum at (1, 1) with value 0; the classic start (−1.2, 1) (Rosenbrock 1960).
    let opts = NelderMeadOptions {
        x_tol: 1e-10,
        f_tol: 1e-14,
        ..NelderMeadOptions::default()
    };
    let r = nelder_mead(rosenbrock, &[-1.2, 1.0], &opts).unwrap();
    assert!(r.converged, "{r:?}");
    // The simplex tolerances bound the error well below 1e-6 near this minimum.
    assert_relative_eq!(r.x[0], 1.0, epsilon = 1e-6);
    assert_relative_eq!(r.x[1], 1.0, epsilon = 1e-6);
    assert!(r.f < 1e-12);
    assert!(r.evaluations <= opts.max_evaluations + 3);
}

#[test]
fn rosenbrock_in_four_dimensions() {
    // The extended Rosenbrock function, minimum 0 at (1, 1, 1, 1).
    let f = |x: &[f64]| {
        (0..x.len() - 1)
            .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
            .sum::<f64>()
    };
    let opts = NelderMeadOptions {
        max_evaluations: 20_000,
        x_tol: 1e-10,
        f_tol: 1e-14,
        ..NelderMeadOptions::default()
    };
    let r = nelder_mead(f, &[-1.2, 1.0, -1.2, 1.0], &opts).unwrap();
    assert!(r.converged);
    for v in &r.x {
        assert_relative_eq!(*v, 1.0, epsilon = 1e-5);
    }
}

#[test]
fn deterministic_bit_for_bit() {
    let a = nelder_mead(rosenbrock, &[-1.2, 1.0], &NelderMeadOptions::default()).unwrap();
    let b = nelder_mead(rosenbrock, &[-1.2, 1.0], &NelderMeadOptions::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn evaluation_cap_is_respected() {
    let opts = NelderMeadOptions {
        max_evaluations: 50,
        ..NelderMeadOptions::default()
    };
    let mut count = 0;
    let r = nelder_mead(
        |x| {
            count += 1;
            rosenbrock(x)
        },
        &[-1.2, 1.0],
        &opts,
    )
    .unwrap();
    assert!(!r.converged);
    assert_eq!(r.evaluations, count);
    // One iteration may overrun by at most n + 1 evaluations (a shrink).
    assert!((50..=53).contains(&count), "{count}");
}

#[test]
fn nan_values_count_as_infinite() {
    // f is NaN outside x > 0; the minimiser must stay inside and find x = 2.
    let r = nelder_mead(
        |x| {
            if x[0] > 0.0 {
                (x[0] - 2.0).powi(2)
            } else {
                f64::NAN
            }
        },
        &[0.5],
        &NelderMeadOptions::default(),
    )
    .unwrap();
    assert!(r.converged && r.f.is_finite());
    assert_relative_eq!(r.x[0], 2.0, epsilon = 1e-4);
}

#[test]
fn bad_input_gets_typed_errors() {
    let o = NelderMeadOptions::default();
    assert!(matches!(
        nelder_mead(rosenbrock, &[], &o),
        Err(BaselineError::Dimension { matrix: "x0", .. })
    ));
    assert!(matches!(
        nelder_mead(rosenbrock, &[1.0, f64::NAN], &o),
        Err(BaselineError::NonFinite {
            matrix: "x0",
            row: 1,
            ..
        })
    ));
    let few = NelderMeadOptions {
        max_evaluations: 2,
        ..o
    };
    assert!(matches!(
        nelder_mead(rosenbrock, &[1.0, 1.0], &few),
        Err(BaselineError::InvalidOption {
            option: "max_evaluations",
            ..
        })
    ));
    let bad = NelderMeadOptions {
        x_tol: f64::NAN,
        ..o
    };
    assert!(matches!(
        nelder_mead(rosenbrock, &[1.0, 1.0], &bad),
        Err(BaselineError::InvalidOption {
            option: "x_tol",
            ..
        })
    ));
    let bad = NelderMeadOptions {
        relative_step: 0.0,
        ..o
    };
    assert!(matches!(
        nelder_mead(rosenbrock, &[1.0, 1.0], &bad),
        Err(BaselineError::InvalidOption {
            option: "relative_step",
            ..
        })
    ));
}
