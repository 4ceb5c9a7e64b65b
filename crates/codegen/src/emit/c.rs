//! C output: a header (include guard, `S2C_NX`, `S2C_NU`, the prototype of
//! `s2c_control`) and a C99 source with the gain table; no allocation, no libc call.
//!
//! # References
//! - ISO/IEC 9899:1999 §6.4.4.2 (floating constants), §6.10 (preprocessing directives).

use std::fmt::Write as _;

use super::{gain_literals, literal_lines, GeneratedFile};
use crate::artifact::{ControllerArtifact, SampleTime};
use crate::error::CodegenError;
use crate::text::float_literal;

pub(super) fn emit(
    a: &ControllerArtifact,
    stem: &str,
    doc: &[String],
) -> Result<Vec<GeneratedFile>, CodegenError> {
    let k = gain_literals(a)?;
    let header_name = format!("{stem}.h");
    let guard = format!("S2C_{}_H", stem.to_ascii_uppercase());

    let mut h = super::c_block_comment(doc);
    let _ = write!(
        h,
        "\n#ifndef {guard}\n#define {guard}\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Number of states (length of x). */\n#define S2C_NX {}\n\
         /* Number of control inputs (length of u). */\n#define S2C_NU {}\n\
         /* 1 when the design passed every certificate check, else 0 (see above). */\n#define S2C_CERTIFIED {}\n",
        a.nx,
        a.nu,
        u8::from(a.certificate.certified)
    );
    if let SampleTime::Discrete { ts } = a.time {
        let lit = float_literal(ts).ok_or_else(|| CodegenError::InvalidField {
            field: "time.ts",
            reason: "not finite".into(),
        })?;
        let _ = writeln!(h, "/* Sample time in seconds: call s2c_control once every S2C_TS. */\n#define S2C_TS {lit}");
    }
    let gain = if matches!(a.time, SampleTime::Discrete { .. }) {
        "discrete gain K_d"
    } else {
        "gain K"
    };
    let _ = write!(
        h,
        "\n/* The {gain}: row i gives input i, u = K x. */\n\
         extern const double s2c_K[S2C_NU][S2C_NX];\n\n\
         /* u = K x: u[i] = sum over j of s2c_K[i][j] * x[j], summed in index order. */\n\
         void s2c_control(const double x[S2C_NX], double u[S2C_NU]);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n"
    );

    let mut c = super::c_block_comment(doc);
    let _ = write!(
        c,
        "\n#include \"{header_name}\"\n\nconst double s2c_K[S2C_NU][S2C_NX] = {{\n"
    );
    for (i, row) in k.iter().enumerate() {
        c.push_str("    {\n");
        for line in literal_lines(row, 4, "        ") {
            let _ = writeln!(c, "{line}");
        }
        c.push_str(if i + 1 < k.len() {
            "    },\n"
        } else {
            "    }\n"
        });
    }
    c.push_str(
        "};\n\n\
         void s2c_control(const double x[S2C_NX], double u[S2C_NU])\n\
         {\n\
         \x20   int i;\n\
         \x20   int j;\n\
         \x20   for (i = 0; i < S2C_NU; ++i) {\n\
         \x20       double acc = 0.0;\n\
         \x20       for (j = 0; j < S2C_NX; ++j) {\n\
         \x20           acc += s2c_K[i][j] * x[j];\n\
         \x20       }\n\
         \x20       u[i] = acc;\n\
         \x20   }\n\
         }\n",
    );
    Ok(vec![
        GeneratedFile {
            name: header_name,
            contents: h,
        },
        GeneratedFile {
            name: format!("{stem}.c"),
            contents: c,
        },
    ])
}
