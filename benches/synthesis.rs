//! Criterion benchmarks of H∞ state-feedback synthesis (build the LMI, solve it with
//! clarabel, recover K), end to end as a user calls it.
//!
//! Groups: `brl` and `brl_alpha` (T_s = 10 s) on every bundled COMPleib problem, and
//! `brl_random` on random plants with nx = 4, 8, 16, 32 (nu = max(2, nx/4), nw = 2,
//! z = [x; u]). Two inputs for 32 states make a plant so nearly uncontrollable that the
//! solver fails (NumericalError; at nx = 16 it already needs γ ≈ 1.6e4), hence nu grows
//! with nx (see docs/benchmarks.md). `native_discrete`: the discrete bounded-real LMI
//! (docs/method.md §5b) on DIS5 (with its α_req disk) and on the random plants read as
//! discrete (T = 0.1 s, A scaled to spectral radius 1.2) with nx = 4, 8, 16.
//! `output_feedback`: full-order dynamic output-feedback synthesis (docs/method.md §5c:
//! both scalings, re-centring, the central solve and its closed-loop check, as
//! `hinf_output_feedback` runs them) on NN1, AC15 and the random plants (ny = 1) with
//! nx = 4, 8, 16.

// criterion_group! generates undocumented functions.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c::lmi::{hinf_state_feedback, HinfConstraints, HinfOptions};
use s2c::lti::{compleib, Plant, PlantMatrices, TimeDomain};

fn random_plant(nx: usize, seed: u64) -> Plant {
    random_plant_in(nx, seed, TimeDomain::Continuous)
}

fn random_plant_in(nx: usize, seed: u64, time: TimeDomain) -> Plant {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (nu, nw) = ((nx / 4).max(2), 2);
    let mut r =
        |rows: usize, cols: usize| Mat::from_fn(rows, cols, |_, _| rng.gen_range(-1.0..1.0));
    let a = r(nx, nx);
    let b = r(nx, nu);
    let b1 = r(nx, nw);
    let c = r(1, nx);
    let nz = nx + nu;
    let c1 = Mat::from_fn(nz, nx, |i, j| if i == j { 1.0 } else { 0.0 });
    let d12 = Mat::from_fn(nz, nu, |i, j| if i == nx + j { 1.0 } else { 0.0 });
    Plant::new(
        format!("random{nx}"),
        PlantMatrices {
            a,
            b1,
            b,
            c1,
            c,
            d11: Mat::zeros(nz, nw),
            d12,
            d21: Mat::zeros(1, nw),
            d22: Mat::zeros(1, nu),
        },
        time,
    )
    .expect("random plant is well formed")
}

fn bench_native_discrete(c: &mut Criterion) {
    let mut g = c.benchmark_group("native_discrete");
    g.sample_size(10);
    let dis5 = compleib::plant("DIS5").unwrap();
    let alpha = HinfOptions::from(HinfConstraints {
        decay_rate: Some(0.08478),
        ..HinfConstraints::default()
    });
    g.bench_with_input(BenchmarkId::from_parameter("DIS5"), &dis5, |bch, p| {
        bch.iter(|| hinf_state_feedback(black_box(p), black_box(&alpha)).unwrap())
    });
    let opts = HinfOptions::default();
    for nx in [4, 8, 16] {
        let p = random_plant_in(nx, 7, TimeDomain::discrete(0.1).unwrap());
        // An unstable open loop of moderate size: ρ(A) = 1.2.
        let rho = s2c::lti::spectral_radius(p.a()).unwrap();
        let mut m = p.matrices();
        m.a = &m.a * (1.2 / rho);
        let plant = Plant::new(p.name(), m, p.time()).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(nx), &plant, |bch, p| {
            bch.iter(|| hinf_state_feedback(black_box(p), black_box(&opts)).unwrap())
        });
    }
    g.finish();
}

fn bench_compleib(c: &mut Criterion) {
    for (group, opts) in [
        ("brl", HinfOptions::default()),
        ("brl_alpha", HinfOptions::from_settling_time(10.0).unwrap()),
    ] {
        let mut g = c.benchmark_group(group);
        g.sample_size(20);
        for name in compleib::names() {
            let plant = compleib::plant(name).unwrap();
            g.bench_with_input(BenchmarkId::from_parameter(name), &plant, |bch, p| {
                bch.iter(|| hinf_state_feedback(black_box(p), black_box(&opts)).unwrap())
            });
        }
        g.finish();
    }
}

fn bench_random(c: &mut Criterion) {
    let mut g = c.benchmark_group("brl_random");
    g.sample_size(10);
    let opts = HinfOptions::default();
    for nx in [4, 8, 16, 32] {
        let plant = random_plant(nx, 7);
        g.bench_with_input(BenchmarkId::from_parameter(nx), &plant, |bch, p| {
            bch.iter(|| hinf_state_feedback(black_box(p), black_box(&opts)).unwrap())
        });
    }
    g.finish();
}

fn bench_output_feedback(c: &mut Criterion) {
    let mut g = c.benchmark_group("output_feedback");
    g.sample_size(10);
    let opts = s2c::lmi::OutputFeedbackOptions::default();
    let mut plants: Vec<(String, Plant)> = ["NN1", "AC15"]
        .iter()
        .map(|n| (n.to_string(), compleib::plant(n).unwrap()))
        .collect();
    for nx in [4, 8, 16] {
        plants.push((format!("random{nx}"), random_plant(nx, 7)));
    }
    for (name, plant) in &plants {
        g.bench_with_input(BenchmarkId::from_parameter(name), plant, |bch, p| {
            bch.iter(|| s2c::lmi::hinf_output_feedback(black_box(p), black_box(&opts)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_compleib,
    bench_random,
    bench_native_discrete,
    bench_output_feedback
);
criterion_main!(benches);
