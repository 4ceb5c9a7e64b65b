//! The random-plant soak (issue 18, "fuzzing and soak"; docs/reliability.md): every
//! synthesis that `verify_design` calls certified is re-checked independently, and there
//! must be no false certificate.
//!
//! A certificate claims ‖T_zw‖∞ ≤ γ_c for the closed loop `(A + BK, B1, C1 + D12 K, D11)`
//! of the plant asked for. The re-check computes, without the LMI: the closed-loop
//! eigenvalues (stable beyond the rounding tolerance), a dense frequency sweep (a lower
//! bound of ‖T_zw‖∞, on a log grid with the poles' frequencies, or the whole unit circle
//! for a discrete loop) and the Hamiltonian norm by bisection (the other level-set
//! method than the one the certificate used). Each must be ≤ γ_c · (1 + 1e-6).
//!
//! The plants are small (nx ≤ 4) and mix eight classes: stable, unstable, nearly
//! uncontrollable, D11 ≠ 0, badly scaled (entries over 1e-4…1e4 by a diagonal
//! similarity), repeated eigenvalues (a Jordan block), eigenvalues on the imaginary axis
//! (an undamped oscillator) and discrete plants. Each gets a random decay rate or none.
//!
//! `soak_ci` runs 1008 plants in the test profile; `soak_10k` (ignored) runs 10⁴:
//! `cargo test --release -p s2c-design --test suite soak_10k -- --ignored --nocapture`.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_design::{verify_design, VerifyOptions};
use s2c_lmi::{hinf_state_feedback, HinfConstraints, HinfOptions, SolveStatus, Synthesis};
use s2c_lti::{Plant, PlantMatrices, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, sigma_max_response, HinfMethod, HinfNormOptions, MonteCarloOptions};

/// The plant classes of the soak.
const CLASSES: [&str; 8] = [
    "stable",
    "unstable",
    "nearly uncontrollable",
    "D11 != 0",
    "badly scaled",
    "repeated eigenvalues",
    "imaginary-axis eigenvalues",
    "discrete",
];

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller; enough for test data.
    let u: f64 = rng.gen_range(1e-12..1.0);
    let v: f64 = rng.gen_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

fn random(rng: &mut ChaCha8Rng, r: usize, c: usize) -> Mat<f64> {
    Mat::from_fn(r, c, |_, _| gauss(rng))
}

/// One random plant of `class` (an index into [`CLASSES`]).
fn random_plant(rng: &mut ChaCha8Rng, class: usize) -> Plant {
    let nx = rng.gen_range(1..=4);
    let nw = rng.gen_range(1..=3);
    let nu = rng.gen_range(1..=2);
    let nz = rng.gen_range(1..=3);
    let mut a = random(rng, nx, nx);
    let mut b = random(rng, nx, nu);
    let b1 = random(rng, nx, nw);
    let mut c1 = random(rng, nz, nx);
    let mut d12 = random(rng, nz, nu);
    let mut d11 = Mat::<f64>::zeros(nz, nw);
    let eye = Mat::<f64>::identity(nx, nx);
    let mut time = TimeDomain::Continuous;
    match class {
        0 => a = &a - &eye * 3.0,
        1 => a = &a + &eye * rng.gen_range(0.5..3.0),
        2 => {
            // The first state is driven only through a tiny coupling.
            for j in 0..nu {
                b[(0, j)] *= 1e-7;
            }
            for j in 1..nx {
                a[(0, j)] *= 1e-7;
            }
        }
        3 => d11 = random(rng, nz, nw),
        4 => {
            // T A T⁻¹ with T = diag(10^k): the same modes, entries over 1e-4…1e4.
            let s: Vec<f64> = (0..nx)
                .map(|_| 10f64.powf(rng.gen_range(-2.0..2.0)))
                .collect();
            a = Mat::from_fn(nx, nx, |i, j| a[(i, j)] * s[i] / s[j]);
            b = Mat::from_fn(nx, nu, |i, j| b[(i, j)] * s[i]);
            c1 = Mat::from_fn(nz, nx, |i, j| c1[(i, j)] / s[j]);
        }
        5 => {
            // A Jordan block at a random λ (stable or not).
            let l = rng.gen_range(-2.0..1.0);
            a = Mat::from_fn(nx, nx, |i, j| {
                if i == j {
                    l
                } else if j == i + 1 {
                    1.0
                } else {
                    0.0
                }
            });
        }
        6 => {
            // Undamped oscillators ±jω (and a zero eigenvalue for odd nx).
            a = Mat::zeros(nx, nx);
            for k in 0..nx / 2 {
                let w = rng.gen_range(0.1..10.0);
                a[(2 * k, 2 * k + 1)] = w;
                a[(2 * k + 1, 2 * k)] = -w;
            }
        }
        _ => {
            let ts = rng.gen_range(0.05..1.0);
            time = TimeDomain::discrete(ts).unwrap();
            // Spectral radius around 0.3…1.3.
            let rho = s2c_lti::spectral_radius(a.as_ref()).unwrap().max(1e-3);
            a = &a * (rng.gen_range(0.3..1.3) / rho);
        }
    }
    if rng.gen_bool(0.15) {
        // Sometimes no control penalty in z: the singular problem.
        d12 = Mat::zeros(nz, nu);
    }
    let c = random(rng, 1, nx);
    Plant::new(
        format!("soak-{}", CLASSES[class]),
        PlantMatrices {
            a,
            b1,
            b,
            c1,
            c,
            d11,
            d12,
            d21: Mat::zeros(1, nw),
            d22: Mat::zeros(1, nu),
        },
        time,
    )
    .unwrap()
}

/// ‖T_zw‖∞ from below: σ_max on a dense grid.
fn sweep_lower_bound(cl: &StateSpace) -> f64 {
    let mut w: Vec<f64> = match cl.time() {
        TimeDomain::Continuous => {
            let mut w: Vec<f64> = (0..=1200)
                .map(|k| 10f64.powf(-6.0 + 12.0 * f64::from(k) / 1200.0))
                .collect();
            w.push(0.0);
            for p in cl.poles().unwrap() {
                w.push(p.im.abs());
            }
            w
        }
        TimeDomain::Discrete { ts } => (0..=1200)
            .map(|k| std::f64::consts::PI / ts * f64::from(k) / 1200.0)
            .collect(),
    };
    w.retain(|x| x.is_finite());
    sigma_max_response(cl, &w)
        .unwrap()
        .into_iter()
        .fold(0.0, f64::max)
}

/// What one soak run saw.
#[derive(Debug, Default)]
struct Tally {
    plants: usize,
    designs: usize,
    certified: usize,
    false_certificates: Vec<String>,
    numerical_errors: usize,
    infeasible: usize,
    other_no_design: usize,
    errors: usize,
    /// The first few error messages, for the report.
    error_messages: Vec<String>,
    /// With `measure`: numerical_error with `numerical_retries: false`.
    numerical_errors_without_retries: usize,
    /// With `measure`: certified plain designs re-solved with γ ≤ 1.5 γ_c.
    bounded: usize,
    /// Of those, how many gave no design, with and without the retries.
    bounded_failures: usize,
    bounded_failures_without_retries: usize,
}

fn no_retries(opts: &HinfOptions) -> HinfOptions {
    let mut o = opts.clone();
    o.settings.numerical_retries = false;
    o
}

fn is_numerical_error(s: &s2c_lmi::Result<Synthesis>) -> bool {
    matches!(s, Ok(Synthesis::NoDesign(info)) if info.status == SolveStatus::NumericalError)
}

/// `measure` also counts what the numerical retries change (each plant solved again
/// without them, and certified plain designs re-solved with a slack γ bound).
fn soak(n: usize, seed: u64, measure: bool) -> Tally {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Tally::default();
    let verify = VerifyOptions {
        monte_carlo: MonteCarloOptions {
            trials: 1,
            horizon: 1.0,
            ..MonteCarloOptions::default()
        },
        ..VerifyOptions::default()
    };
    let bisection = HinfNormOptions {
        method: HinfMethod::Bisection,
        ..HinfNormOptions::default()
    };
    for i in 0..n {
        let class = i % CLASSES.len();
        let plant = random_plant(&mut rng, class);
        t.plants += 1;
        let opts = HinfOptions {
            constraints: HinfConstraints {
                decay_rate: rng.gen_bool(0.3).then(|| rng.gen_range(0.01..0.5)),
                ..HinfConstraints::default()
            },
            ..HinfOptions::default()
        };
        // S2C_SOAK_PRINT_PLANT=i prints plant i and its options, to turn a finding into a
        // test of its own.
        if std::env::var("S2C_SOAK_PRINT_PLANT").is_ok_and(|v| v == i.to_string()) {
            eprintln!("PLANT {i} {opts:?}\n{}", plant.to_json_string());
        }
        if measure && is_numerical_error(&hinf_state_feedback(&plant, &no_retries(&opts))) {
            t.numerical_errors_without_retries += 1;
            if std::env::var_os("S2C_SOAK_PRINT_RESCUED").is_some()
                && !is_numerical_error(&hinf_state_feedback(&plant, &opts))
            {
                eprintln!("RESCUED plant {i} {opts:?}\n{}", plant.to_json_string());
            }
        }
        let design = match hinf_state_feedback(&plant, &opts) {
            Ok(Synthesis::Design(d)) => d,
            Ok(Synthesis::NoDesign(info)) => {
                match info.status {
                    SolveStatus::NumericalError => t.numerical_errors += 1,
                    SolveStatus::PrimalInfeasible | SolveStatus::DualInfeasible => {
                        t.infeasible += 1
                    }
                    _ => t.other_no_design += 1,
                }
                continue;
            }
            Err(e) => {
                t.errors += 1;
                if t.error_messages.len() < 5 {
                    t.error_messages
                        .push(format!("plant {i} ({}): synthesis: {e}", CLASSES[class]));
                }
                continue;
            }
        };
        t.designs += 1;
        let report = match verify_design(&plant, &design, &verify) {
            Ok(r) => r,
            Err(e) => {
                t.errors += 1;
                if t.error_messages.len() < 5 {
                    t.error_messages
                        .push(format!("plant {i} ({}): verification: {e}", CLASSES[class]));
                }
                continue;
            }
        };
        if !report.certified {
            continue;
        }
        t.certified += 1;
        let gamma_c = report.gamma_certified.expect("a certified design has γ_c");
        if measure && opts.constraints.decay_rate.is_none() {
            let mut bounded = opts.clone();
            bounded.constraints.gamma_max = Some(1.5 * gamma_c);
            t.bounded += 1;
            let fails = |s: s2c_lmi::Result<Synthesis>| !matches!(s, Ok(Synthesis::Design(_)));
            if fails(hinf_state_feedback(&plant, &bounded)) {
                t.bounded_failures += 1;
            }
            if fails(hinf_state_feedback(&plant, &no_retries(&bounded))) {
                t.bounded_failures_without_retries += 1;
            }
        }
        let bound = gamma_c * (1.0 + 1e-6);
        // The loop of the plant asked for (for a native discrete design, K is the
        // discrete gain).
        let cl = plant.closed_loop(design.k.as_ref()).unwrap();
        let stable = cl.is_stable().unwrap();
        let swept = sweep_lower_bound(&cl);
        let ham = hinf_norm(&cl, &bisection).unwrap().value;
        if !(stable && swept <= bound && ham <= bound) {
            t.false_certificates.push(format!(
                "plant {i} ({}): γ_c {gamma_c:e}, stable {stable}, sweep {swept:e}, Hamiltonian {ham:e}\n{}",
                CLASSES[class],
                plant.to_json_string()
            ));
        }
    }
    t
}

fn report(t: &Tally) {
    eprintln!(
        "soak: {} plants, {} designs, {} certified, {} false certificates; no design: {} numerical_error, {} infeasible, {} other; {} errors",
        t.plants,
        t.designs,
        t.certified,
        t.false_certificates.len(),
        t.numerical_errors,
        t.infeasible,
        t.other_no_design,
        t.errors
    );
    if t.bounded > 0 || t.numerical_errors_without_retries > 0 {
        eprintln!(
            "soak retries: numerical_error {} without the retries, {} with; γ ≤ 1.5 γ_c re-solves of {} certified designs: {} without a design without the retries, {} with",
            t.numerical_errors_without_retries,
            t.numerical_errors,
            t.bounded,
            t.bounded_failures_without_retries,
            t.bounded_failures
        );
    }
    for e in &t.error_messages {
        eprintln!("soak error: {e}");
    }
    for f in &t.false_certificates {
        eprintln!("FALSE CERTIFICATE: {f}");
    }
}

#[test]
fn soak_ci() {
    let t = soak(1008, 18, true);
    report(&t);
    assert!(
        t.false_certificates.is_empty(),
        "{:?}",
        t.false_certificates
    );
    // The retries only act after a numerical_error, so they can only lower the counts.
    assert!(
        t.numerical_errors <= t.numerical_errors_without_retries,
        "{t:?}"
    );
    assert!(
        t.bounded_failures <= t.bounded_failures_without_retries,
        "{t:?}"
    );
    // The soak must exercise certification, not only fail to design.
    assert!(t.certified * 2 > t.plants, "{t:?}");
}

#[test]
#[ignore = "10⁴ plants: run in release, see the module docs"]
fn soak_10k() {
    let t = soak(10_000, 1018, true);
    report(&t);
    assert!(
        t.false_certificates.is_empty(),
        "{:?}",
        t.false_certificates
    );
    assert!(
        t.numerical_errors <= t.numerical_errors_without_retries,
        "{t:?}"
    );
    assert!(
        t.bounded_failures <= t.bounded_failures_without_retries,
        "{t:?}"
    );
}
