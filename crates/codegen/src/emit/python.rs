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
use crate::text::float_literal;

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
