//! Rust output: a `no_std`-compatible module (core only, no alloc) with `NX`, `NU`, `K`,
//! `control` and a `#[cfg(test)]` module.
//!
//! `control(x)` returns u with u_i = Σ_j K_ij x_j, summed in index order.
//!
//! # References
//! - The Rust Reference, "Literal expressions" (float literals) and "Conditional
//!   compilation" (`cfg(test)`).

use std::fmt::Write as _;

use super::{gain_literals, literal_lines, reference_states, GeneratedFile};
use crate::artifact::{ControllerArtifact, SampleTime};
use crate::error::CodegenError;
use crate::text::float_literal;

fn push_matrix(out: &mut String, rows: &[Vec<String>]) {
    for row in rows {
        out.push_str("    [\n");
        for line in literal_lines(row, 4, "        ") {
            let _ = writeln!(out, "{line}");
        }
        out.push_str("    ],\n");
    }
}

/// Literal rows of the reference states and inputs.
type Rows = Vec<Vec<String>>;

/// Reference pairs (x, K x) computed by the generator from its own K; `None` when a value
/// has no literal (an overflowing product).
fn reference_literals(a: &ControllerArtifact) -> Option<(Rows, Rows)> {
    let mut rx = Vec::new();
    let mut ru = Vec::new();
    for x in reference_states(a.nx) {
        let u = a.control(&x)?;
        rx.push(
            x.iter()
                .map(|&v| float_literal(v))
                .collect::<Option<Vec<_>>>()?,
        );
        ru.push(
            u.iter()
                .map(|&v| float_literal(v))
                .collect::<Option<Vec<_>>>()?,
        );
    }
    Some((rx, ru))
}

pub(super) fn emit(
    a: &ControllerArtifact,
    stem: &str,
    doc: &[String],
) -> Result<GeneratedFile, CodegenError> {
    let k = gain_literals(a)?;
    let mut s = super::rust_doc(doc);
    s.push_str(
        "//!\n//! This module uses only `core` (no `std`, no `alloc`), so it can be included in a\n\
         //! `#![no_std]` crate. Run its self-test with `rustc --edition 2021 --test <file>`.\n\n\
         // Generated literals are exact shortest round-trip decimals; separators would only add noise.\n\
         #![allow(clippy::unreadable_literal, clippy::doc_markdown)]\n\n",
    );
    let _ = writeln!(
        s,
        "/// Number of states (length of x).\npub const NX: usize = {};",
        a.nx
    );
    let _ = writeln!(
        s,
        "/// Number of control inputs (length of u).\npub const NU: usize = {};",
        a.nu
    );
    let _ = writeln!(
        s,
        "/// Whether the design passed every certificate check (see the module documentation).\npub const CERTIFIED: bool = {};",
        a.certificate.certified
    );
    if let SampleTime::Discrete { ts } = a.time {
        let lit = float_literal(ts).ok_or_else(|| CodegenError::InvalidField {
            field: "time.ts",
            reason: "not finite".into(),
        })?;
        let _ = writeln!(s, "/// Sample time in seconds: apply `control` once every `TS`.\npub const TS: f64 = {lit};");
    }
    let gain = if matches!(a.time, SampleTime::Discrete { .. }) {
        "The discrete gain K_d"
    } else {
        "The gain"
    };
    let _ = writeln!(
        s,
        "/// {gain}, row i for input i: u = K x.\npub const K: [[f64; NX]; NU] = ["
    );
    push_matrix(&mut s, &k);
    s.push_str("];\n\n");
    s.push_str(
        "/// The control law u = K x (u_i = sum over j of K[i][j] x[j], summed in index order).\n\
         #[inline]\n\
         #[must_use]\n\
         pub fn control(x: &[f64; NX]) -> [f64; NU] {\n\
         \x20   let mut u = [0.0_f64; NU];\n\
         \x20   for (ui, row) in u.iter_mut().zip(K.iter()) {\n\
         \x20       let mut acc = 0.0_f64;\n\
         \x20       for (kij, xj) in row.iter().zip(x.iter()) {\n\
         \x20           acc += kij * xj;\n\
         \x20       }\n\
         \x20       *ui = acc;\n\
         \x20   }\n\
         \x20   u\n\
         }\n\n",
    );

    // Reference pairs computed by the generator from its own K; only emitted when every
    // value is finite (an overflowing product has no literal).
    let refs = reference_literals(a);

    s.push_str(
        "#[cfg(test)]\n\
         mod tests {\n\
         \x20   use super::*;\n\n\
         \x20   // |a - b| <= 1e-12 max(1, |b|), written without f64::abs so that it needs only core.\n\
         \x20   fn close(a: f64, b: f64) -> bool {\n\
         \x20       let d = a - b;\n\
         \x20       let m = if b < 0.0 { -b } else { b };\n\
         \x20       let tol = 1e-12 * if m > 1.0 { m } else { 1.0 };\n\
         \x20       d <= tol && -d <= tol\n\
         \x20   }\n\n\
         \x20   // control(e_j) must be column j of K.\n\
         \x20   #[test]\n\
         \x20   fn unit_states_give_the_columns_of_k() {\n\
         \x20       for j in 0..NX {\n\
         \x20           let mut x = [0.0_f64; NX];\n\
         \x20           x[j] = 1.0;\n\
         \x20           let u = control(&x);\n\
         \x20           for (ui, row) in u.iter().zip(K.iter()) {\n\
         \x20               assert!(close(*ui, row[j]), \"column {j}: {ui} != {}\", row[j]);\n\
         \x20           }\n\
         \x20       }\n\
         \x20   }\n",
    );
    if let Some((rx, ru)) = refs {
        let n = rx.len();
        s.push_str(
            "\n    // States and inputs u = K x computed by the generator from its own copy of K.\n",
        );
        let _ = writeln!(s, "    const X_REF: [[f64; NX]; {n}] = [");
        for row in &rx {
            let _ = writeln!(s, "        [{}],", row.join(", "));
        }
        s.push_str("    ];\n");
        let _ = writeln!(s, "    const U_REF: [[f64; NU]; {n}] = [");
        for row in &ru {
            let _ = writeln!(s, "        [{}],", row.join(", "));
        }
        s.push_str("    ];\n\n");
        s.push_str(
            "    #[test]\n\
             \x20   fn reference_states_give_the_generator_inputs() {\n\
             \x20       for (x, u_ref) in X_REF.iter().zip(U_REF.iter()) {\n\
             \x20           let u = control(x);\n\
             \x20           for (ui, ri) in u.iter().zip(u_ref.iter()) {\n\
             \x20               assert!(close(*ui, *ri), \"{ui} != {ri}\");\n\
             \x20           }\n\
             \x20       }\n\
             \x20   }\n",
        );
    }
    s.push_str("}\n");
    Ok(GeneratedFile {
        name: format!("{stem}.rs"),
        contents: s,
    })
}
