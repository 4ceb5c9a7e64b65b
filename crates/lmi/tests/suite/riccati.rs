//! The Riccati path of state-feedback H∞ synthesis (issue 17 part 2, docs/method.md §2a):
//! γ against the LMI optimum where both run, an analytic scalar case, each reason it does
//! not apply, `auto`'s fallback, and the certificate of every returned point.
//!
//! Both paths solve the same problem only when `X ⪰ x_min I` is inactive, so the
//! comparisons set `x_min_eig = 1e-9`. The LMI's γ carries its margin ε (1 + γ) with
//! ε = 1e-7 and clarabel's tolerances, so agreement is asked to [`AGREE`] relative.

use faer::{mat, Mat};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, riccati::riccati_applies, HinfConstraints, HinfOptions,
    LmiError, RiccatiNotApplicable, StateFeedbackDesign, SynthesisMethod,
};
use s2c_lti::{compleib, Plant, PlantMatrices, TimeDomain};

/// Relative agreement of the two paths' certified γ.
const AGREE: f64 = 1e-6;

fn options(method: SynthesisMethod, x_min: f64) -> HinfOptions {
    let mut o = HinfOptions::from(HinfConstraints {
        x_min_eig: x_min,
        ..HinfConstraints::default()
    });
    o.settings.method = method;
    o
}

fn design(p: &Plant, o: &HinfOptions) -> StateFeedbackDesign {
    hinf_state_feedback(p, o)
        .unwrap_or_else(|e| panic!("{}: {e}", p.name()))
        .into_design()
        .unwrap_or_else(|| panic!("{}: no design", p.name()))
}

/// The certified level of a design, checked: the LMI checks pass and the recomputed norm
/// is below it.
fn certified(d: &StateFeedbackDesign) -> f64 {
    let cert = check_certificate(d).unwrap();
    assert!(cert.lmi_checks_passed, "{:?}", cert.reason);
    let p = &d.synthesis_plant;
    let acl = p.a() + p.b() * &d.k;
    let ccl = p.c1() + p.d12() * &d.k;
    let sys = s2c_lti::StateSpace::new(
        acl,
        p.b1().to_owned(),
        ccl,
        p.d11().to_owned(),
        TimeDomain::Continuous,
    )
    .unwrap();
    let norm = s2c_verify::hinf_norm(&sys, &s2c_verify::HinfNormOptions::default())
        .unwrap()
        .value;
    let gc = cert.gamma_certified.unwrap();
    assert!(
        norm <= gc * (1.0 + 1e-8),
        "‖T_zw‖∞ = {norm} above γ_c = {gc}"
    );
    gc
}

fn plant(name: &str, m: PlantMatrices) -> Plant {
    Plant::new(name, m, TimeDomain::Continuous).unwrap()
}

/// ẋ = a x + w + u, z = [x; u]: for a = −1 the optimum 1/√2 is attained at K = −1 (the
/// Hamiltonian has a double eigenvalue at 0 there); for a = 1 the infimum 1 is reached only
/// as K → −∞.
fn scalar(a: f64) -> Plant {
    plant(
        "scalar",
        PlantMatrices {
            a: mat![[a]],
            b1: mat![[1.0]],
            b: mat![[1.0]],
            c1: mat![[1.0], [0.0]],
            c: mat![[1.0]],
            d11: mat![[0.0], [0.0]],
            d12: mat![[0.0], [1.0]],
            d21: mat![[0.0]],
            d22: mat![[0.0]],
        },
    )
}

/// The random plants of `benches/synthesis.rs`: nu = max(2, nx/4), nw = 2, z = [x; u].
pub fn random_plant(nx: usize, seed: u64) -> Plant {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (nu, nw) = ((nx / 4).max(2), 2);
    let mut r =
        |rows: usize, cols: usize| Mat::from_fn(rows, cols, |_, _| rng.gen_range(-1.0..1.0));
    let a = r(nx, nx);
    let b = r(nx, nu);
    let b1 = r(nx, nw);
    let c = r(1, nx);
    let nz = nx + nu;
    plant(
        &format!("random{nx}"),
        PlantMatrices {
            a,
            b1,
            b,
            c1: Mat::from_fn(nz, nx, |i, j| if i == j { 1.0 } else { 0.0 }),
            c,
            d11: Mat::zeros(nz, nw),
            d12: Mat::from_fn(nz, nu, |i, j| if i == nx + j { 1.0 } else { 0.0 }),
            d21: Mat::zeros(1, nw),
            d22: Mat::zeros(1, nu),
        },
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

#[test]
fn the_scalar_optimum_is_found_and_certified() {
    let o = options(SynthesisMethod::Riccati, 1e-9);
    // Attained: γ* = 1/√2 at K = −1.
    let d = design(&scalar(-1.0), &o);
    assert_eq!(d.method, SynthesisMethod::Riccati);
    let g = certified(&d);
    let opt = 0.5f64.sqrt();
    assert!(rel(g, opt).abs() < 1e-6, "γ = {g}, γ* = {opt}");
    assert!((d.k[(0, 0)] + 1.0).abs() < 1e-2, "K = {:?}", d.k);
    // Not attained: the infimum 1 is approached from above.
    let d = design(&scalar(1.0), &o);
    let g = certified(&d);
    assert!((0.0..1e-6).contains(&rel(g, 1.0)), "γ = {g}");
}

/// The plants on which both paths run: continuous with D12 of full column rank.
fn riccati_plants() -> Vec<Plant> {
    let o = options(SynthesisMethod::Riccati, 1e-9);
    compleib::names()
        .iter()
        .map(|n| compleib::plant(n).unwrap())
        .filter(|p| riccati_applies(p, &o).is_none())
        .collect()
}

/// `rel(gr, gl)` for the LMI design `l`'s level γ_l, with a line for the report. γ_l is the
/// LMI point's own level by its Cholesky re-check alone: on HF2D14 that point's recomputed
/// norm is 7e-5 above it (the re-check's rounding floor exceeds the room there;
/// docs/method.md §5a's known limit), so it is not a certified design, but it is the LMI
/// optimum to compare with.
fn compare_with_lmi(p: &Plant, gr: f64, l: &StateFeedbackDesign, lines: &mut Vec<String>) -> f64 {
    let cert = check_certificate(l).unwrap();
    assert!(cert.lmi_checks_passed, "{}: {:?}", p.name(), cert.reason);
    let gl = cert.gamma_certified.unwrap();
    let r = rel(gr, gl);
    lines.push(format!(
        "{}: riccati {gr:.9e} lmi {gl:.9e} rel {r:+.2e}",
        p.name()
    ));
    r
}

/// On the 16 bundled problems where both run (all but NN3, D12 = 0, and DIS5, discrete),
/// the Riccati level is never above the LMI's by more than [`AGREE`], and every Riccati
/// point certifies. It is often below: the LMI carries its margin ε(1 + γ), and where the
/// optimum is approached only as X becomes singular (AC5: 2.1 % lower; HF2D14: 1.5e-3) the
/// LMI stops early. On AC4 the LMI with X free ends in a numerical failure; the Riccati
/// point (D11 ≠ 0 and a cross term) certifies at 0.55729.
#[test]
fn riccati_and_lmi_agree_on_compleib() {
    let mut worst = f64::NEG_INFINITY;
    let mut lines = Vec::new();
    let plants = riccati_plants();
    assert_eq!(plants.len(), 16);
    let mut compared = 0;
    for p in &plants {
        let gr = certified(&design(p, &options(SynthesisMethod::Riccati, 1e-9)));
        let lmi = hinf_state_feedback(p, &options(SynthesisMethod::Lmi, 1e-9)).unwrap();
        let Some(l) = lmi.design() else {
            lines.push(format!(
                "{}: riccati {gr:.9e}, lmi none ({:?})",
                p.name(),
                lmi.info().status
            ));
            continue;
        };
        worst = worst.max(compare_with_lmi(p, gr, l, &mut lines));
        compared += 1;
    }
    eprintln!("{}", lines.join("\n"));
    assert!(compared >= 15, "{}", lines.join("\n"));
    assert!(worst <= AGREE, "{}", lines.join("\n"));
}

/// With the paper's X ⪰ 0.1 I, which decides the level on most bundled problems: `auto`
/// takes the Riccati path on 15 of the 16 (HE1 goes to the LMI, docs/method.md §2a), and
/// there its certified level is never above the LMI's with the same bound by more than
/// [`AGREE`] (on AC4 it is 1.9e-7 above; elsewhere it is below, by the LMI's margin or,
/// on HE2, HF2D14 and AC5, by 1.2e-4, 1.4e-3 and 4.2e-2, where the LMI stops early).
#[test]
fn with_the_papers_x_bound_auto_takes_the_riccati_level() {
    let mut worst = f64::NEG_INFINITY;
    let mut lines = Vec::new();
    let mut riccati = 0;
    for p in &riccati_plants() {
        let d = design(p, &options(SynthesisMethod::Auto, 0.1));
        if d.method != SynthesisMethod::Riccati {
            lines.push(format!(
                "{}: auto chose the LMI: {:?}",
                p.name(),
                d.method_note
            ));
            continue;
        }
        riccati += 1;
        assert!(check_certificate(&d).unwrap().x_min_eig >= 0.1);
        let gr = certified(&d);
        let l = design(p, &options(SynthesisMethod::Lmi, 0.1));
        worst = worst.max(compare_with_lmi(p, gr, &l, &mut lines));
    }
    eprintln!("{}", lines.join("\n"));
    assert_eq!(riccati, 15, "{}", lines.join("\n"));
    assert!(worst <= AGREE, "{}", lines.join("\n"));
}

#[test]
fn riccati_and_lmi_agree_on_random_plants() {
    let mut lines = Vec::new();
    let mut worst = 0.0_f64;
    for (nx, seed) in [(4, 1), (8, 2), (12, 3), (16, 4)] {
        let p = random_plant(nx, seed);
        let ric = design(&p, &options(SynthesisMethod::Riccati, 1e-9));
        let lmi = design(&p, &options(SynthesisMethod::Lmi, 1e-9));
        let (gr, gl) = (certified(&ric), certified(&lmi));
        lines.push(format!(
            "nx = {nx}: riccati {gr:.9e} lmi {gl:.9e} rel {:+.2e}",
            rel(gr, gl)
        ));
        worst = worst.max(rel(gr, gl));
    }
    eprintln!("{}", lines.join("\n"));
    // As on COMPleib: not above the LMI's level by more than AGREE. (At nx = 8 the LMI
    // stops 1.1e-3 above the Riccati point, which certifies: its infimum is approached as
    // X becomes singular.)
    assert!(worst <= AGREE, "{}", lines.join("\n"));
}

fn not_applicable(p: &Plant, o: &HinfOptions) -> RiccatiNotApplicable {
    match hinf_state_feedback(p, o) {
        Err(LmiError::RiccatiNotApplicable(why)) => why,
        Err(e) => panic!(
            "{}: expected RiccatiNotApplicable, got the error {e}",
            p.name()
        ),
        Ok(s) => panic!(
            "{}: expected RiccatiNotApplicable, got {:?}",
            p.name(),
            s.info()
        ),
    }
}

/// ẋ = diag(1, −1) x + w + [0; 1] u: the unstable mode is not reachable from u.
fn unstabilisable() -> Plant {
    plant(
        "unstabilisable",
        PlantMatrices {
            a: mat![[1.0, 0.0], [0.0, -1.0]],
            b1: mat![[1.0], [1.0]],
            b: mat![[0.0], [1.0]],
            c1: mat![[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]],
            c: mat![[1.0, 0.0]],
            d11: mat![[0.0], [0.0], [0.0]],
            d12: mat![[0.0], [0.0], [1.0]],
            d21: mat![[0.0]],
            d22: mat![[0.0]],
        },
    )
}

#[test]
fn each_reason_the_path_does_not_apply_is_typed() {
    let forced = options(SynthesisMethod::Riccati, 1e-9);
    // D12 = 0 (NN3).
    let why = not_applicable(&compleib::plant("NN3").unwrap(), &forced);
    assert!(
        matches!(why, RiccatiNotApplicable::D12Singular { .. }),
        "{why}"
    );
    assert!(why.to_string().contains("D12ᵀD12 is singular"), "{why}");
    // A discrete plant synthesised natively.
    let why = not_applicable(&compleib::plant("DIS5").unwrap(), &forced);
    assert!(matches!(why, RiccatiNotApplicable::Discrete), "{why}");
    // A gain bound.
    let mut gain = forced.clone();
    gain.constraints.gain_max = Some(5.0);
    let why = not_applicable(&scalar(-1.0), &gain);
    assert!(matches!(why, RiccatiNotApplicable::GainBound), "{why}");
    // The paper's Ψ on AC4 (D11 ≠ 0).
    let mut paper = forced.clone();
    paper.constraints.include_d11 = false;
    let why = not_applicable(&compleib::plant("AC4").unwrap(), &paper);
    assert!(matches!(why, RiccatiNotApplicable::PaperPsi), "{why}");
    // No stabilising solution at any γ.
    let why = not_applicable(&unstabilisable(), &forced);
    assert!(
        matches!(why, RiccatiNotApplicable::NoStabilisingSolution { .. }),
        "{why}"
    );
    // An upper X bound below the Riccati point's X.
    let mut xmax = forced.clone();
    xmax.constraints.x_max_eig = Some(1e-6);
    let why = not_applicable(&scalar(-1.0), &xmax);
    assert!(matches!(why, RiccatiNotApplicable::XMaxEig { .. }), "{why}");
}

/// ẋ = x + w + u, z = [x; u] with X ⪰ 0.1 I: the ARE 2P + 1 − (1 − γ⁻²)P² = 0 has the
/// stabilising root P = (1 + √(2 − γ⁻²)) / (1 − γ⁻²), so X₊ = γ/P reaches 0.1 at the root
/// of (γ² − 1) = 0.1 γ (1 + √(2 − γ⁻²)): γ = 1.1099504938362078 (mpmath, 30 digits). The
/// bound decides the level (the unconstrained infimum is 1); the Riccati path finds it,
/// auto takes it, and the LMI with the same bound agrees.
#[test]
fn an_active_x_bound_is_met_exactly() {
    const GAMMA_X: f64 = 1.109_950_493_836_207_8;
    let p = scalar(1.0);
    for method in [SynthesisMethod::Auto, SynthesisMethod::Riccati] {
        let d = design(&p, &options(method, 0.1));
        assert_eq!(d.method, SynthesisMethod::Riccati);
        assert!(d.method_note.is_none(), "{:?}", d.method_note);
        let cert = check_certificate(&d).unwrap();
        assert!(cert.x_min_eig >= 0.1, "{cert:?}");
        let g = certified(&d);
        // The bisection's 1e-10, the ladder's step and the certificate's rounding floor.
        assert!(
            (0.0..1e-8).contains(&rel(g, GAMMA_X)),
            "γ = {g}, γ_x = {GAMMA_X}"
        );
    }
    let l = certified(&design(&p, &options(SynthesisMethod::Lmi, 0.1)));
    assert!(
        rel(l, GAMMA_X).abs() < AGREE,
        "lmi γ = {l}, γ_x = {GAMMA_X}"
    );
}

#[test]
fn auto_falls_back_to_the_lmi_and_says_why() {
    // A gain bound: the LMI, with the reason recorded.
    let mut o = options(SynthesisMethod::Auto, 1e-9);
    o.constraints.gain_max = Some(5.0);
    let d = design(&scalar(-1.0), &o);
    assert_eq!(d.method, SynthesisMethod::Lmi);
    let note = d.method_note.clone().unwrap();
    assert!(note.contains("gain bound"), "{note}");
    certified(&d);
    // Where the Riccati path applies and X is free, auto takes it.
    let d = design(&scalar(-1.0), &options(SynthesisMethod::Auto, 1e-9));
    assert_eq!(d.method, SynthesisMethod::Riccati);
    assert!(d.method_note.is_none());
    // HE1 with the paper's X ⪰ 0.1 I: the bound decides the level, and at that level every
    // regularised Riccati point either misses the bound or has too little room in Ψ for
    // the Cholesky check (cond(X) is large there), so auto solves the LMI with the bound.
    let he1 = compleib::plant("HE1").unwrap();
    let d = design(&he1, &options(SynthesisMethod::Auto, 0.1));
    assert_eq!(d.method, SynthesisMethod::Lmi);
    assert!(d.method_note.as_ref().unwrap().contains("x_min_eig"));
    let lmi = certified(&d);
    // A forced Riccati goes up its ladder to a point that meets the bound (conservative,
    // and said so), certified, at a level not below the LMI's with that bound.
    let r = design(&he1, &options(SynthesisMethod::Riccati, 0.1));
    assert_eq!(r.method, SynthesisMethod::Riccati);
    assert!(r.method_note.as_ref().unwrap().contains("conservative"));
    let cert = check_certificate(&r).unwrap();
    assert!(cert.x_min_eig >= 0.1, "{cert:?}");
    assert!(certified(&r) >= lmi * (1.0 - AGREE));
    // A decay region: auto keeps the (less conservative) LMI while it fits.
    let mut o = options(SynthesisMethod::Auto, 1e-9);
    o.constraints.decay_rate = Some(0.5);
    let d = design(&random_plant(6, 9), &o);
    assert_eq!(d.method, SynthesisMethod::Lmi);
    assert!(d.method_note.as_ref().unwrap().contains("decay region"));
}

#[test]
fn the_shifted_plant_certifies_a_decay_region() {
    let p = random_plant(6, 9);
    let alpha = 0.5;
    let mut o = options(SynthesisMethod::Riccati, 1e-9);
    o.constraints.decay_rate = Some(alpha);
    let d = design(&p, &o);
    let cert = check_certificate(&d).unwrap();
    assert!(cert.decay_max_eig.unwrap() < 0.0, "{cert:?}");
    let acl = p.a() + p.b() * &d.k;
    assert!(s2c_lti::spectral_abscissa(acl.as_ref()).unwrap() <= -alpha * (1.0 - 1e-6));
    let g = certified(&d);
    // Conservative: never below the LMI's level with the same α (to its tolerance).
    o.settings.method = SynthesisMethod::Lmi;
    let l = certified(&design(&p, &o));
    assert!(g >= l * (1.0 - AGREE), "riccati {g} below lmi {l}");
}

#[test]
fn gamma_bounds_are_kept() {
    let p = scalar(-1.0);
    let opt = 0.5f64.sqrt();
    let mut o = options(SynthesisMethod::Riccati, 1e-9);
    // Below the optimum: infeasible, as the LMI says.
    o.constraints.gamma_max = Some(0.99 * opt);
    let s = hinf_state_feedback(&p, &o).unwrap();
    assert_eq!(s.info().status, s2c_lmi::SolveStatus::PrimalInfeasible);
    assert!(s.design().is_none());
    // A floor above the optimum is the level of the point.
    o.constraints.gamma_max = None;
    o.constraints.gamma_min = Some(1.0);
    let d = design(&p, &o);
    let g = certified(&d);
    assert!((1.0..1.0 + 1e-9).contains(&g), "γ_c = {g}");
}

/// Prints both paths' certified γ per COMPleib problem (the table behind
/// docs/benchmarks.md): `cargo test --release -p s2c-lmi --test suite print_compleib -- --ignored --nocapture`.
#[test]
#[ignore = "prints a table; no assertion"]
fn print_compleib_table() {
    for p in riccati_plants() {
        let r = hinf_state_feedback(&p, &options(SynthesisMethod::Riccati, 1e-9));
        let l = hinf_state_feedback(&p, &options(SynthesisMethod::Lmi, 1e-9));
        let g = |s: &Result<s2c_lmi::Synthesis, LmiError>| match s {
            Ok(s) => match s.design() {
                Some(d) => format!(
                    "{:.9e}",
                    check_certificate(d)
                        .unwrap()
                        .gamma_certified
                        .unwrap_or(f64::NAN)
                ),
                None => format!("no design {:?}", s.info().status),
            },
            Err(e) => format!("error {e}"),
        };
        let s12 = (p.c1().transpose() * p.d12()).norm_l2();
        eprintln!(
            "{}: ric {} | lmi {} | C1'D12 {s12:.2e}",
            p.name(),
            g(&r),
            g(&l)
        );
    }
}
