//! Python output: a pure-Python module (no numpy) with the class `HInfController` whose
//! `control(x)` checks `len(x) == NX` and returns u = K x as a list.
//!
//! # References
//! - S2C paper, §"CodeGen" (`HInfController` implementing u = Kx).
//! - Python Language Reference §2.4.6 (floating point literals).

use std::fmt::Write as _;

use super::{gain_literals, literal_lines, GeneratedFile};
use crate::artifact::{ControllerArtifact, SampleTime};
use crate::error::CodegenError;
use crate::text::{clean_name, float_literal};

/// A Python float expression: the exact literal, or `float("inf")` and friends.
fn py_float(v: f64) -> String {
    match float_literal(v) {
        Some(s) => s,
        None if v.is_nan() => "float(\"nan\")".to_string(),
        None if v > 0.0 => "float(\"inf\")".to_string(),
        None => "float(\"-inf\")".to_string(),
    }
}

fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

/// The certificate numbers as a class attribute, for programs that check them.
fn push_certificate(s: &mut String, a: &ControllerArtifact) {
    let c = &a.certificate;
    s.push_str("    # The certificate in numbers (see the module docstring for what they mean).\n");
    s.push_str("    CERTIFICATE = {\n");
    let _ = writeln!(s, "        \"plant\": \"{}\",", clean_name(&a.plant_name));
    let _ = writeln!(
        s,
        "        \"plant_hash\": \"{}\",",
        clean_name(&a.plant_hash)
    );
    let _ = writeln!(s, "        \"certified\": {},", py_bool(c.certified));
    let _ = writeln!(
        s,
        "        \"certified_image\": {},",
        py_bool(c.certified_image)
    );
    for (key, v) in [
        ("gamma", c.gamma),
        ("gamma_certified", c.gamma_certified),
        ("hinf_recomputed", c.hinf_recomputed),
        ("decay_rate", c.decay_rate),
        ("max_re_eig", c.max_re_eig),
        ("psi_max_eig", c.psi_max_eig),
        ("x_min_eig", c.x_min_eig),
    ] {
        let _ = writeln!(s, "        \"{key}\": {},", py_float(v));
    }
    if let Some(v) = c.discrete_spectral_radius {
        let _ = writeln!(
            s,
            "        \"discrete_spectral_radius\": {},  # verified, not certified",
            py_float(v)
        );
    }
    if let Some(v) = c.discrete_hinf {
        let _ = writeln!(
            s,
            "        \"discrete_hinf\": {},  # verified, not certified",
            py_float(v)
        );
    }
    s.push_str("    }\n");
}

pub(super) fn emit(
    a: &ControllerArtifact,
    stem: &str,
    doc: &[String],
) -> Result<GeneratedFile, CodegenError> {
    let k = gain_literals(a)?;
    let mut s = String::new();
    s.push_str("\"\"\"");
    for line in doc {
        let _ = writeln!(s, "{line}");
    }
    s.push_str("\nPure Python (no numpy needed): HInfController().control(x) returns u = K x as a list.\n\"\"\"\n\n");
    s.push_str("__all__ = [\"HInfController\"]\n\n\n");
    s.push_str("class HInfController:\n");
    s.push_str(
        "    \"\"\"State feedback u = K x; the certificate is in the module docstring.\n\n\
         \x20   control(x) takes a sequence of NX numbers and returns the list of NU inputs.\n\
         \x20   \"\"\"\n\n",
    );
    let _ = writeln!(s, "    NX = {}", a.nx);
    let _ = writeln!(s, "    NU = {}", a.nu);
    let _ = writeln!(
        s,
        "    CERTIFIED = {}",
        if a.certificate.certified {
            "True"
        } else {
            "False"
        }
    );
    if let SampleTime::Discrete { ts } = a.time {
        let lit = float_literal(ts).ok_or_else(|| CodegenError::InvalidField {
            field: "time.ts",
            reason: "not finite".into(),
        })?;
        let _ = writeln!(
            s,
            "    TS = {lit}  # sample time in seconds; K is the discrete gain K_d"
        );
    }
    push_certificate(&mut s, a);
    s.push_str("    # Row i gives input i: u[i] = sum over j of K[i][j] * x[j].\n");
    s.push_str("    K = (\n");
    for row in &k {
        s.push_str("        (\n");
        // The last item also ends with a comma, which a one-element tuple needs.
        for line in literal_lines(row, 4, "            ") {
            let sep = if line.ends_with(',') { "" } else { "," };
            let _ = writeln!(s, "{line}{sep}");
        }
        s.push_str("        ),\n");
    }
    s.push_str("    )\n\n");
    s.push_str(
        "    def control(self, x):\n\
         \x20       \"\"\"Return u = K x for a state x of length NX, as a list of NU floats.\"\"\"\n\
         \x20       if len(x) != self.NX:\n\
         \x20           raise ValueError(\n\
         \x20               \"HInfController.control: expected %d states, got %d\" % (self.NX, len(x))\n\
         \x20           )\n\
         \x20       xs = [float(v) for v in x]\n\
         \x20       u = []\n\
         \x20       for row in self.K:\n\
         \x20           acc = 0.0\n\
         \x20           for kij, xj in zip(row, xs):\n\
         \x20               acc += kij * xj\n\
         \x20           u.append(acc)\n\
         \x20       return u\n\n\
         \x20   __call__ = control\n",
    );
    Ok(GeneratedFile {
        name: format!("{stem}.py"),
        contents: s,
    })
}
