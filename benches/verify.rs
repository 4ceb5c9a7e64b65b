//! Criterion benchmarks of the verification routines of `s2c-verify`, as a user calls them.
//!
//! Groups:
//! - `hinf_random/{two_step,bisection}/n`: ‖G‖∞ of random stable systems with n = 4, 16,
//!   64 states, 2 inputs, 2 outputs, D = 0 (seeded ChaCha8);
//! - `hinf_compleib/{two_step,bisection}/NAME`: ‖T_zw‖∞ of the BRL closed loop
//!   `(A + BK, B1, C1 + D12 K, D11)` of every bundled COMPleib problem (DIS5: on its
//!   Tustin image, as shared/reference/hinf.json; `DIS5-discrete`: the discrete loop of
//!   K_d, discrete-time norm);
//! - `h2_random/n`: ‖G‖₂ of the same random systems, and of one with n = 256;
//! - `monte_carlo/NN4`: the Monte Carlo protocol of docs/method.md §4 (default options: 50
//!   trials, 20 s, dt 0.01 s) on NN4's 4-state BRL loop.

// criterion_group! generates undocumented functions.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c::lmi::{hinf_state_feedback, HinfOptions};
use s2c::lti::{compleib, spectral_abscissa, StateSpace, TimeDomain};
use s2c::verify::{
    h2_norm, hinf_norm, monte_carlo, HinfMethod, HinfNormOptions, MonteCarloOptions,
};

const METHODS: [(&str, HinfMethod); 2] = [
    ("two_step", HinfMethod::TwoStep),
    ("bisection", HinfMethod::Bisection),
];

/// A random stable system: A with uniform entries scaled by 1/√n, shifted so that its
/// spectral abscissa is −0.1 (lightly damped modes, so the peak is a real resonance).
fn random_stable(n: usize, seed: u64) -> StateSpace {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let scale = 1.0 / (n as f64).sqrt();
    let mut r = |rows: usize, cols: usize, s: f64| {
        Mat::from_fn(rows, cols, |_, _| s * rng.gen_range(-1.0..1.0))
    };
    let mut a = r(n, n, 2.0 * scale);
    let shift = spectral_abscissa(a.as_ref()).unwrap() + 0.1;
    for i in 0..n {
        a[(i, i)] -= shift;
    }
    let b = r(n, 2, 1.0);
    let c = r(2, n, 1.0);
    StateSpace::new(a, b, c, Mat::zeros(2, 2), TimeDomain::Continuous).unwrap()
}

/// The BRL closed loops of the bundled problems, with DIS5's discrete loop added.
fn compleib_loops() -> Vec<(String, StateSpace)> {
    let mut out = Vec::new();
    for name in compleib::names() {
        let plant = compleib::plant(name).unwrap();
        let d = hinf_state_feedback(&plant, &HinfOptions::default())
            .unwrap()
            .into_design()
            .unwrap();
        out.push((
            name.to_string(),
            d.synthesis_plant.closed_loop(d.k.as_ref()).unwrap(),
        ));
        if let Some(g) = &d.discrete {
            out.push((
                format!("{name}-discrete"),
                plant.closed_loop(g.k_d.as_ref()).unwrap(),
            ));
        }
    }
    out
}

fn bench_hinf_random(c: &mut Criterion) {
    let mut g = c.benchmark_group("hinf_random");
    for n in [4, 16, 64] {
        let sys = random_stable(n, 11 + n as u64);
        for (label, method) in METHODS {
            let opts = HinfNormOptions {
                method,
                ..HinfNormOptions::default()
            };
            g.bench_with_input(BenchmarkId::new(label, n), &sys, |bch, s| {
                bch.iter(|| hinf_norm(black_box(s), black_box(&opts)).unwrap())
            });
        }
    }
    g.finish();
}

fn bench_hinf_compleib(c: &mut Criterion) {
    let loops = compleib_loops();
    let mut g = c.benchmark_group("hinf_compleib");
    for (label, method) in METHODS {
        let opts = HinfNormOptions {
            method,
            ..HinfNormOptions::default()
        };
        for (name, sys) in &loops {
            g.bench_with_input(BenchmarkId::new(label, name), sys, |bch, s| {
                bch.iter(|| hinf_norm(black_box(s), black_box(&opts)).unwrap())
            });
        }
    }
    g.finish();
}

fn bench_h2_random(c: &mut Criterion) {
    let mut g = c.benchmark_group("h2_random");
    for n in [4, 16, 64, 256] {
        let sys = random_stable(n, 11 + n as u64);
        g.bench_with_input(BenchmarkId::from_parameter(n), &sys, |bch, s| {
            bch.iter(|| h2_norm(black_box(s)).unwrap())
        });
    }
    g.finish();
}

fn bench_monte_carlo(c: &mut Criterion) {
    let plant = compleib::plant("NN4").unwrap();
    let d = hinf_state_feedback(&plant, &HinfOptions::default())
        .unwrap()
        .into_design()
        .unwrap();
    let cl = plant.closed_loop(d.k.as_ref()).unwrap();
    let opts = MonteCarloOptions::default();
    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(20);
    g.bench_function("NN4", |bch| {
        bch.iter(|| monte_carlo(black_box(&cl), black_box(&opts)).unwrap())
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_hinf_random,
    bench_hinf_compleib,
    bench_h2_random,
    bench_monte_carlo
);
criterion_main!(benches);
