//! LQR–H2 gains against the reference values of `data/brl.json` (scipy's CARE with
//! Q = C1ᵀC1, R = I; closed-loop norms by SLICOT AB13DD), for every problem listed there.

use faer::Mat;
use s2c_baselines::lqr_h2;
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("../data/brl.json")).unwrap()
}

fn matrix(v: &Value) -> Mat<f64> {
    let rows = v.as_array().unwrap();
    let ncols = rows[0].as_array().unwrap().len();
    Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j].as_f64().unwrap())
}

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            best = best.max(m[(i, j)].abs());
        }
    }
    best
}

#[test]
fn lqr_gains_match_brl_json() {
    let data = reference();
    let problems = data["problems"].as_array().unwrap();
    assert_eq!(problems.len(), 18, "brl.json lists the 18 bundled problems");
    for p in problems {
        let name = p["name"].as_str().unwrap();
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let design = lqr_h2(&plant).unwrap();
        let k_ref = matrix(&p["lqr_h2"]["K"]);
        assert_eq!(
            (design.k.nrows(), design.k.ncols()),
            (k_ref.nrows(), k_ref.ncols())
        );
        // The tolerance: 1e-6 relative, norm-wise and entry-wise against the
        // largest reference entry (we see ≤ 3e-13 here, scipy vs. sign function).
        let err = &design.k - &k_ref;
        let rel = err.norm_l2() / k_ref.norm_l2();
        assert!(rel <= 1e-6, "{name}: ‖K − K_ref‖_F/‖K_ref‖_F = {rel:.3e}");
        assert!(
            max_abs(&err) <= 1e-6 * max_abs(&k_ref),
            "{name}: entry-wise error {:.3e}",
            max_abs(&err)
        );
        // Closed-loop abscissa (numpy eig) and ‖T_zw‖∞ (AB13DD, precise to ~1e-9): 1e-7
        // relative, as the reference README recommends for norms.
        let alpha_ref = p["lqr_h2"]["closed_loop_max_re_eig"].as_f64().unwrap();
        let hinf_ref = p["lqr_h2"]["closed_loop_hinf_tzw"].as_f64().unwrap();
        assert!(
            (design.closed_loop_max_re_eig - alpha_ref).abs() <= 1e-7 * alpha_ref.abs(),
            "{name}: abscissa {} vs {alpha_ref}",
            design.closed_loop_max_re_eig
        );
        assert!(
            (design.hinf_tzw - hinf_ref).abs() <= 1e-7 * hinf_ref,
            "{name}: ‖T_zw‖∞ {} vs {hinf_ref}",
            design.hinf_tzw
        );
        // The CARE solution behind it passes its own residual check with room to spare.
        let n = plant.dims().nx as f64;
        assert!(
            design.care.residual <= 1e-13 * n,
            "{name}: residual {:.3e}",
            design.care.residual
        );
        assert_eq!(design.discrete_k.is_some(), !plant.time().is_continuous());
    }
}

#[test]
fn dis5_discrete_gain_places_the_tustin_image_of_the_loop() {
    // docs/method.md §3: A_d + B_d K_d is the Tustin image of A_c + B_c K_c, so its eigenvalues
    // are μ = (1 + λ/2)/(1 − λ/2) for the continuous eigenvalues λ (T = 1 s).
    let plant = s2c_lti::compleib::plant("DIS5").unwrap();
    let d = lqr_h2(&plant).unwrap();
    let kd = d.discrete_k.as_ref().unwrap();
    let ad = plant.a() + plant.b() * kd;
    let ac = d.design_plant.a() + d.design_plant.b() * &d.k;
    let mut mu: Vec<_> = s2c_lti::eigenvalues(ad.as_ref()).unwrap();
    let one = s2c_lti::Complex64::new(1.0, 0.0);
    let mut mapped: Vec<_> = s2c_lti::eigenvalues(ac.as_ref())
        .unwrap()
        .into_iter()
        .map(|l| (one + l / 2.0) / (one - l / 2.0))
        .collect();
    let key = |z: &s2c_lti::Complex64| {
        (z.re * 1e6).round() as i64 * 1_000_000 + (z.im * 1e6).round() as i64
    };
    mu.sort_by_key(key);
    mapped.sort_by_key(key);
    for (a, b) in mu.iter().zip(&mapped) {
        // Eigenvalues of well-separated 4×4 matrices: 1e-9 absolute.
        assert!((a - b).norm() < 1e-9, "{a} vs {b}");
    }
    assert!(mu.iter().all(|z| z.norm() < 1.0));
    let rho = mu.iter().map(|z| z.norm()).fold(0.0, f64::max);
    approx::assert_relative_eq!(
        d.discrete_spectral_radius.unwrap(),
        rho,
        max_relative = 1e-12
    );
}
