//! Criterion benchmarks of H∞ state-feedback synthesis (build the LMI, solve it with
//! clarabel, recover K), end to end as a user calls it.
//!
//! Groups: `brl_auto` (default options: `auto`, the Riccati path where it applies and the
//! LMI otherwise), `brl` and `brl_alpha` (T_s = 10 s) on every bundled COMPleib problem, and
//! `brl_random` on random plants with nx = 4, 8, 16, 32 (nu = max(2, nx/4), nw = 2,
//! z = [x; u]). Two inputs for 32 states make a plant so nearly uncontrollable that the
//! solver fails (NumericalError; at nx = 16 it already needs γ ≈ 1.6e4), hence nu grows
//! with nx (see docs/benchmarks.md). `native_discrete`: the discrete bounded-real LMI
//! (docs/method.md §5b) on DIS5 (with its α_req disk) and on the random plants read as
//! discrete (T = 0.1 s, A scaled to spectral radius 1.2) with nx = 4, 8, 16.
//! `output_feedback`: full-order dynamic output-feedback synthesis (docs/method.md §5c:
//! both scalings, re-centring, the central solve and its closed-loop check, as
//! `hinf_output_feedback` runs them) on NN1, AC15 and the random plants with as many
//! sensors as actuators (ny = nu, D21 = 0), nx = 4, 8 and, with `S2C_BENCH_OF16=1`
//! (about 45 minutes), 16.
//!
//! The groups above except `brl_auto` force the LMI path (`SynthesisMethod::Lmi`), which is what they have
//! always measured. `riccati`: the Riccati path (docs/method.md §2a, forced) on the random
//! plants with nx = 4 … 128, X free (x_min = 1e-9); `scaling_lmi`: the LMI on the same
//! plants, nx = 4 … 32 (`SCALING_LMI_MAX`; nx = 64 takes minutes per solve), with the
//! default X ⪰ 0.1 I: with X free (x_min = 1e-9) clarabel ends in `NumericalError` on
//! random8 and random32, and a failing solve is no speed measurement. The one-shot lines
//! give the LMI with X free, where it solves, for the γ comparison.
//! Before timing (when the filter names `riccati` or `scaling`), each size prints one line to stderr with both paths' certified γ_c, the
//! relative difference and a single wall time, the data of docs/benchmarks.md's
//! "Synthesis at scale".

// criterion_group! generates undocumented functions.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c::lmi::{hinf_state_feedback, HinfConstraints, HinfOptions, SynthesisMethod};
use s2c::lti::{compleib, Plant, PlantMatrices, TimeDomain};

/// Default options with the LMI path forced (what the LMI groups measure).
fn lmi(mut o: HinfOptions) -> HinfOptions {
    o.settings.method = SynthesisMethod::Lmi;
    o
}

/// The options of the scaling groups: X free, the path forced.
fn scaling_options(method: SynthesisMethod) -> HinfOptions {
    let mut o = HinfOptions::from(HinfConstraints {
        x_min_eig: 1e-9,
        ..HinfConstraints::default()
    });
    o.settings.method = method;
    o
}

/// The largest nx of `scaling_lmi`.
const SCALING_LMI_MAX: usize = 32;
/// The sizes of the scaling groups.
const SCALING_SIZES: [usize; 6] = [4, 8, 16, 32, 64, 128];

/// One design's certified level (the LMI checks and the recomputed norm), and the wall time;
/// NaN and `false` without a design.
fn certified_run(p: &Plant, o: &HinfOptions) -> (f64, bool, f64) {
    let t = std::time::Instant::now();
    let out = hinf_state_feedback(p, o).unwrap();
    let secs = t.elapsed().as_secs_f64();
    let Some(d) = out.design() else {
        eprintln!("  {}: no design ({:?})", p.name(), out.info().status);
        return (f64::NAN, false, secs);
    };
    let cert = s2c::lmi::check_certificate(d).unwrap();
    let cl = d.synthesis_plant.closed_loop(d.k.as_ref()).unwrap();
    let norm = s2c::verify::hinf_norm(&cl, &Default::default())
        .unwrap()
        .value;
    let cert = cert.with_hinf_norm(norm, false);
    (
        cert.gamma_certified.unwrap_or(f64::NAN),
        cert.certified,
        secs,
    )
}

fn bench_scaling(c: &mut Criterion) {
    // The one-shot comparison only when these groups are asked for by name.
    let asked = std::env::args().any(|a| a.contains("riccati") || a.contains("scaling"));
    for nx in SCALING_SIZES.into_iter().filter(|_| asked) {
        let p = random_plant(nx, 7);
        let (gr, okr, tr) = certified_run(&p, &scaling_options(SynthesisMethod::Riccati));
        if nx <= SCALING_LMI_MAX {
            let (gl, okl, tl) = certified_run(&p, &scaling_options(SynthesisMethod::Lmi));
            let (gd, okd, td) = certified_run(&p, &lmi(HinfOptions::default()));
            eprintln!(
                "scaling nx={nx}: riccati γ_c={gr:.12e} certified={okr} {tr:.4}s | lmi free γ_c={gl:.12e} certified={okl} {tl:.4}s | rel={:+.3e} | lmi X⪰0.1I γ_c={gd:.9e} certified={okd} {td:.4}s",
                (gr - gl) / gl
            );
        } else {
            eprintln!("scaling nx={nx}: riccati γ_c={gr:.12e} certified={okr} {tr:.4}s");
        }
    }
    let mut g = c.benchmark_group("riccati");
    g.sample_size(10);
    let opts = scaling_options(SynthesisMethod::Riccati);
    for nx in SCALING_SIZES {
        let plant = random_plant(nx, 7);
        g.bench_with_input(BenchmarkId::from_parameter(nx), &plant, |bch, p| {
            bch.iter(|| hinf_state_feedback(black_box(p), black_box(&opts)).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("scaling_lmi");
    g.sample_size(10);
    let opts = lmi(HinfOptions::default());
    for nx in SCALING_SIZES.into_iter().filter(|&n| n <= SCALING_LMI_MAX) {
        let plant = random_plant(nx, 7);
        g.bench_with_input(BenchmarkId::from_parameter(nx), &plant, |bch, p| {
            bch.iter(|| hinf_state_feedback(black_box(p), black_box(&opts)).unwrap())
        });
    }
    g.finish();
}

fn random_plant(nx: usize, seed: u64) -> Plant {
    random_plant_in(nx, seed, TimeDomain::Continuous)
}

fn random_plant_in(nx: usize, seed: u64, time: TimeDomain) -> Plant {
    random_plant_with(nx, seed, time, 1)
}

/// The random plant with `ny` measured outputs (y = C x, D21 = 0; the state-feedback
/// groups ignore y, so their plants do not depend on it beyond the draw of C).
fn random_plant_with(nx: usize, seed: u64, time: TimeDomain, ny: usize) -> Plant {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (nu, nw) = ((nx / 4).max(2), 2);
    let mut r =
        |rows: usize, cols: usize| Mat::from_fn(rows, cols, |_, _| rng.gen_range(-1.0..1.0));
    let a = r(nx, nx);
    let b = r(nx, nu);
    let b1 = r(nx, nw);
    let c = r(ny, nx);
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
            d21: Mat::zeros(ny, nw),
            d22: Mat::zeros(ny, nu),
        },
        time,
    )
    .expect("random plant is well formed")
}

fn bench_native_discrete(c: &mut Criterion) {
    let mut g = c.benchmark_group("native_discrete");
    g.sample_size(10);
    let dis5 = compleib::plant("DIS5").unwrap();
    let alpha = lmi(HinfOptions::from(HinfConstraints {
        decay_rate: Some(0.08478),
        ..HinfConstraints::default()
    }));
    g.bench_with_input(BenchmarkId::from_parameter("DIS5"), &dis5, |bch, p| {
        bch.iter(|| hinf_state_feedback(black_box(p), black_box(&alpha)).unwrap())
    });
    let opts = lmi(HinfOptions::default());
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
        // As a user calls it (`auto`: the Riccati path where it applies, docs/method.md §2a).
        ("brl_auto", HinfOptions::default()),
        ("brl", lmi(HinfOptions::default())),
        (
            "brl_alpha",
            lmi(HinfOptions::from_settling_time(10.0).unwrap()),
        ),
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
    let opts = lmi(HinfOptions::default());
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
    // As many sensors as actuators (ny = nu = max(2, nx/4)): with one sensor, random16
    // drives γ past 1.2e4 and clarabel ends in NumericalError (docs/benchmarks.md).
    // random16 takes about 250 s per design, so it joins only when asked for.
    let sizes: &[usize] = if std::env::var_os("S2C_BENCH_OF16").is_some() {
        &[4, 8, 16]
    } else {
        &[4, 8]
    };
    for &nx in sizes {
        let ny = (nx / 4).max(2);
        plants.push((
            format!("random{nx}"),
            random_plant_with(nx, 7, TimeDomain::Continuous, ny),
        ));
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
    bench_output_feedback,
    bench_scaling
);
criterion_main!(benches);
