//! Using s2c's libraries directly, as a downstream control project would: only
//! `s2c-lti` (the plant) and `s2c-lmi` (synthesis and its certificate), no agents.
//!
//! ```text
//! cargo run --release --example library_use
//! ```
//! A downstream `Cargo.toml` would list `s2c-lti` and `s2c-lmi`; here they are reached
//! through the facade's re-exports `s2c::lti` and `s2c::lmi`, which are the same crates.

use s2c::lmi::{check_certificate, hinf_state_feedback, HinfConstraints, HinfOptions, Synthesis};
use s2c::lti::compleib;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // AC4 has D11 ≠ 0: the LMI must include it (docs/method.md §2).
    let plant = compleib::plant("AC4")?;
    println!(
        "{}: {} states, open-loop spectral abscissa {:.4}",
        plant.name(),
        plant.dims().nx,
        plant.spectral_abscissa()?
    );
    // Minimise γ with a decay region for a 2 s settling time (α = 3.9 / 2).
    let options = HinfOptions::from(HinfConstraints {
        decay_rate: Some(3.9 / 2.0),
        ..HinfConstraints::default()
    });
    match hinf_state_feedback(&plant, &options)? {
        Synthesis::Design(d) => {
            let cert = check_certificate(&d)?;
            println!("K = {:?}", d.k);
            println!(
                "γ = {:.6}, certified level γ_c = {:?}, λ_max(Ψ) = {:.3e}, LMI checks passed: {}",
                d.gamma, cert.gamma_certified, cert.psi_max_eig, cert.lmi_checks_passed
            );
            let poles = d.synthesis_plant.closed_loop(d.k.as_ref())?.poles()?;
            println!("closed-loop poles: {poles:?}");
        }
        Synthesis::NoDesign(info) => println!("no design: solver status {:?}", info.status),
    }
    Ok(())
}
