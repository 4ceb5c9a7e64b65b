//! Code for a dynamic output-feedback controller (docs/method.md §5c), in discrete time:
//!
//! ```text
//! u[k]      = C_d x_k[k] + D_d y[k]
//! x_k[k+1]  = A_d x_k[k] + B_d y[k],     x_k[0] = 0,   one step every T seconds
//! ```
//!
//! u_i and the next state are summed in index order from 0.0, C_d (or A_d) terms first,
//! with every matrix written as exact float literals, so the emitted Rust (`no_std`), C99
//! and Python compute what [`DynamicControllerArtifact::step`] computes here. The
//! comments state the plant, the certificate of the closed loop and how the discrete
//! matrices were obtained: natively (a discrete plant, the certificate covers this loop)
//! or by Tustin / ZOH from a continuous design (the certificate is of the continuous
//! loop; the sampled loop is not certified by it).
//!
//! The crate stays free of numerics: the caller discretises (s2c-lti) and fills the
//! artifact.
//!
//! # References
//! - docs/method.md §3 (discretisation) and §5c (output feedback) of this project.
//! - G. F. Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic Systems*,
//!   3rd ed., 1998, §6.3 (Tustin and ZOH equivalents of a controller).

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::emit::{GeneratedFile, Language};
use crate::error::CodegenError;
use crate::text::{clean_name, comment_text, doc_number, float_literal, ident_stem};

/// How the discrete controller matrices were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Discretisation {
    /// Designed in discrete time on the discrete plant: nothing was converted.
    Native,
    /// A continuous controller converted by the bilinear (Tustin) map at T.
    Tustin,
    /// A continuous controller converted by zero-order hold at T.
    Zoh,
}

impl Discretisation {
    fn describe(self, ts: f64) -> String {
        let t = doc_number(ts);
        match self {
            Discretisation::Native => format!(
                "The controller was designed natively in discrete time at the plant's sample time T = {t} s: the certificate below covers this discrete closed loop."
            ),
            Discretisation::Tustin => format!(
                "The controller was designed in continuous time and discretised by Tustin (bilinear) at T = {t} s: the certificate below is of the continuous closed loop; the sampled-data loop is not certified by it."
            ),
            Discretisation::Zoh => format!(
                "The controller was designed in continuous time and discretised by zero-order hold at T = {t} s: the certificate below is of the continuous closed loop; the sampled-data loop is not certified by it."
            ),
        }
    }
}

/// What the comments say about the closed loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicCertificate {
    /// The certified level γ_a of the closed loop (`None`: none).
    #[serde(with = "s2c_json::float_opt")]
    pub gamma_a: Option<f64>,
    /// ‖T_zw‖∞ of the closed loop, recomputed.
    #[serde(with = "s2c_json::float")]
    pub hinf_recomputed: f64,
    /// Stable ∧ γ_a ∧ ‖T_zw‖∞ ≤ γ_a (1 + 1e-6).
    pub certified: bool,
    /// The closed loop's decay rate.
    #[serde(with = "s2c_json::float")]
    pub decay_rate: f64,
}

/// A checked discrete-time dynamic controller ready for [`emit_dynamic`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicControllerArtifact {
    /// The plant's name.
    pub plant_name: String,
    /// SHA-256 of the plant file ([`crate::plant_hash`]).
    pub plant_hash: String,
    /// `A_d`, n_k × n_k.
    pub a: Vec<Vec<f64>>,
    /// `B_d`, n_k × n_y.
    pub b: Vec<Vec<f64>>,
    /// `C_d`, n_u × n_k.
    pub c: Vec<Vec<f64>>,
    /// `D_d`, n_u × n_y.
    pub d: Vec<Vec<f64>>,
    /// Sample time T in seconds.
    #[serde(with = "s2c_json::float")]
    pub ts: f64,
    /// How the matrices were obtained.
    pub discretisation: Discretisation,
    /// For a discretised continuous controller: its fastest pole |λ|max in rad/s. The
    /// comments then state ω T, since a Tustin or ZOH equivalent is faithful only for
    /// ω T ≪ 1 (near-optimal H∞ controllers are fast: NN2's has |λ| ≈ 790 rad/s).
    #[serde(default, with = "s2c_json::float_opt")]
    pub fastest_pole: Option<f64>,
    /// The closed loop's certificate.
    pub certificate: DynamicCertificate,
    /// Generator name and version.
    pub generator: String,
    /// Date of generation (given by the caller; nothing here reads a clock).
    pub date: String,
}

fn shape(name: &'static str, m: &[Vec<f64>], rows: usize, cols: usize) -> Result<(), CodegenError> {
    if m.len() != rows {
        return Err(CodegenError::InvalidField {
            field: name,
            reason: format!("has {} rows, expected {rows}", m.len()),
        });
    }
    for (i, r) in m.iter().enumerate() {
        if r.len() != cols {
            return Err(CodegenError::InvalidField {
                field: name,
                reason: format!("row {i} has {} entries, expected {cols}", r.len()),
            });
        }
        if let Some(j) = r.iter().position(|v| !v.is_finite()) {
            return Err(CodegenError::InvalidField {
                field: name,
                reason: format!("entry ({i}, {j}) = {} is not finite", r[j]),
            });
        }
    }
    Ok(())
}

impl DynamicControllerArtifact {
    /// (n_k, n_y, n_u) from A_d, B_d, C_d.
    pub fn dims(&self) -> (usize, usize, usize) {
        let nk = self.a.len();
        let ny = self.b.first().map_or(0, Vec::len);
        (nk, ny, self.c.len())
    }

    /// Checks shapes, finiteness, the sample time and the certificate's own consistency.
    pub fn validate(&self) -> Result<(), CodegenError> {
        let (nk, ny, nu) = self.dims();
        if nk == 0 || ny == 0 || nu == 0 {
            return Err(CodegenError::InvalidField {
                field: "A_d/B_d/C_d",
                reason: format!(
                    "a dynamic controller needs n_k, n_y, n_u ≥ 1, got {nk}, {ny}, {nu}"
                ),
            });
        }
        shape("A_d", &self.a, nk, nk)?;
        shape("B_d", &self.b, nk, ny)?;
        shape("C_d", &self.c, nu, nk)?;
        shape("D_d", &self.d, nu, ny)?;
        if !(self.ts.is_finite() && self.ts > 0.0) {
            return Err(CodegenError::InvalidField {
                field: "ts",
                reason: format!("must be positive and finite, got {}", self.ts),
            });
        }
        let c = &self.certificate;
        if c.certified
            && !c
                .gamma_a
                .is_some_and(|g| c.hinf_recomputed <= g * (1.0 + 1e-6))
        {
            return Err(CodegenError::InvalidField {
                field: "certificate.certified",
                reason: "claims certified without a γ_a at or above the recomputed ‖T_zw‖∞".into(),
            });
        }
        Ok(())
    }

    /// One step of the controller, as the emitted code computes it: returns u[k] from the
    /// state x_k[k] and y[k], and advances `x` to x_k[k+1]. `None` when a length is wrong.
    ///
    /// ```
    /// # use s2c_codegen::dynamic::*;
    /// let a = DynamicControllerArtifact {
    ///     plant_name: "demo".into(), plant_hash: "00".into(),
    ///     a: vec![vec![0.5]], b: vec![vec![1.0]], c: vec![vec![2.0]], d: vec![vec![0.25]],
    ///     ts: 0.1, discretisation: Discretisation::Tustin, fastest_pole: Some(0.5),
    ///     certificate: DynamicCertificate { gamma_a: Some(1.0), hinf_recomputed: 0.9,
    ///         certified: true, decay_rate: 0.3 },
    ///     generator: "s2c".into(), date: "2026-12-21".into(),
    /// };
    /// let mut x = vec![0.0];
    /// assert_eq!(a.step(&mut x, &[1.0]).unwrap(), vec![0.25]); // u = C·0 + D·1
    /// assert_eq!(x, vec![1.0]);                                // x = A·0 + B·1
    /// assert_eq!(a.step(&mut x, &[0.0]).unwrap(), vec![2.0]);
    /// ```
    pub fn step(&self, x: &mut [f64], y: &[f64]) -> Option<Vec<f64>> {
        let (nk, ny, _) = self.dims();
        if x.len() != nk || y.len() != ny {
            return None;
        }
        let affine = |m: &[Vec<f64>], n: &[Vec<f64>]| -> Vec<f64> {
            m.iter()
                .zip(n)
                .map(|(mr, nr)| {
                    let mut acc = 0.0_f64;
                    for (mij, xj) in mr.iter().zip(x.iter()) {
                        acc += mij * xj;
                    }
                    for (nij, yj) in nr.iter().zip(y) {
                        acc += nij * yj;
                    }
                    acc
                })
                .collect()
        };
        let u = affine(&self.c, &self.d);
        let next = affine(&self.a, &self.b);
        x.copy_from_slice(&next);
        Some(u)
    }

    /// The documentation lines every emitted file carries.
    fn doc_lines(&self) -> Vec<String> {
        let (nk, ny, nu) = self.dims();
        let c = &self.certificate;
        let mut l = vec![
            format!(
                "Dynamic H-infinity output-feedback controller for plant {} (plant file SHA-256 {}).",
                comment_text(&self.plant_name),
                comment_text(&self.plant_hash)
            ),
            format!(
                "Generated by {} on {}.",
                comment_text(&self.generator),
                comment_text(&self.date)
            ),
            String::new(),
            "u[k] = C_d x_k[k] + D_d y[k];  x_k[k+1] = A_d x_k[k] + B_d y[k]".into(),
            format!(
                "with {nk} controller states x_k (start at 0), {ny} measured outputs y and {nu} control inputs u; call step once every T = {} s.",
                doc_number(self.ts)
            ),
            comment_text(&self.discretisation.describe(self.ts)),
        ];
        if let Some(w) = self.fastest_pole {
            l.push(format!(
                "The continuous controller's fastest pole has |lambda| = {} rad/s: omega T = {}{}",
                doc_number(w),
                doc_number(w * self.ts),
                if w * self.ts > 0.1 {
                    " > 0.1, so this discrete equivalent may be far from the designed controller: choose a smaller T."
                } else {
                    "."
                }
            ));
        }
        l.push(String::new());
        l.push(format!(
            "Closed loop: gamma_a (certified level, Cholesky re-check) = {}; recomputed ||T_zw||_inf = {}; decay rate = {}.",
            c.gamma_a.map_or_else(|| "none".to_string(), doc_number),
            doc_number(c.hinf_recomputed),
            doc_number(c.decay_rate)
        ));
        l.push(if c.certified {
            "CERTIFIED: the closed loop is stable and its recomputed norm lies at or below gamma_a."
                .into()
        } else {
            "NOT CERTIFIED: do not deploy without an independent check.".into()
        });
        l
    }
}

fn literals(name: &'static str, m: &[Vec<f64>]) -> Result<Vec<Vec<String>>, CodegenError> {
    m.iter()
        .enumerate()
        .map(|(i, r)| {
            r.iter()
                .enumerate()
                .map(|(j, &v)| {
                    float_literal(v).ok_or_else(|| CodegenError::InvalidField {
                        field: name,
                        reason: format!("entry ({i}, {j}) = {v} is not finite"),
                    })
                })
                .collect()
        })
        .collect()
}

/// Emits the controller of `a` in `language` (after [`DynamicControllerArtifact::validate`]).
///
/// Files: `<stem>_dynamic_controller.rs` / `.py` / `.h` + `.c`, `<stem>` the plant name
/// in lowercase with every character outside `[a-z0-9]` replaced by `_`.
pub fn emit_dynamic(
    a: &DynamicControllerArtifact,
    language: Language,
) -> Result<Vec<GeneratedFile>, CodegenError> {
    a.validate()?;
    let stem = format!(
        "{}_dynamic_controller",
        ident_stem(&clean_name(&a.plant_name))
    );
    let doc = a.doc_lines();
    let m = [
        ("A", literals("A_d", &a.a)?),
        ("B", literals("B_d", &a.b)?),
        ("C", literals("C_d", &a.c)?),
        ("D", literals("D_d", &a.d)?),
    ];
    let ts = float_literal(a.ts).unwrap_or_else(|| "0.0".into());
    let body = Body {
        stem: &stem,
        doc: &doc,
        m: &m,
        ts: &ts,
        dims: a.dims(),
        certified: a.certificate.certified,
    };
    Ok(match language {
        Language::Rust => vec![rust(&body)],
        Language::Python => vec![python(&body)],
        Language::C => c(&body),
        #[allow(unreachable_patterns)]
        other => {
            return Err(CodegenError::InvalidField {
                field: "language",
                reason: format!("{other} has no dynamic-controller emitter"),
            })
        }
    })
}

type Named = [(&'static str, Vec<Vec<String>>); 4];

/// What every emitter writes: the file stem, the documentation, the four matrices as
/// literals, the sample time's literal, (n_k, n_y, n_u) and the certified flag.
struct Body<'a> {
    stem: &'a str,
    doc: &'a [String],
    m: &'a Named,
    ts: &'a str,
    dims: (usize, usize, usize),
    certified: bool,
}

fn rows_text(rows: &[Vec<String>], open: &str, close: &str, indent: &str) -> String {
    let mut s = String::new();
    for r in rows {
        let _ = writeln!(s, "{indent}{open}{}{close},", r.join(", "));
    }
    s
}

fn rust(b: &Body<'_>) -> GeneratedFile {
    let Body {
        stem,
        doc,
        m,
        ts,
        dims,
        certified,
    } = *b;
    let (nk, ny, nu) = dims;
    let mut s = crate::emit::rust_doc(doc);
    s.push_str(
        "//!\n//! This module uses only `core` (no `std`, no `alloc`), so it can be included in a\n\
         //! `#![no_std]` crate.\n\n\
         // Generated literals are exact shortest round-trip decimals; separators would only add noise.\n\
         #![allow(clippy::unreadable_literal, clippy::doc_markdown, clippy::needless_range_loop)]\n\n",
    );
    let _ = writeln!(
        s,
        "/// Controller states (length of x_k).\npub const NK: usize = {nk};"
    );
    let _ = writeln!(
        s,
        "/// Measured outputs (length of y).\npub const NY: usize = {ny};"
    );
    let _ = writeln!(
        s,
        "/// Control inputs (length of u).\npub const NU: usize = {nu};"
    );
    let _ = writeln!(
        s,
        "/// Sample time in seconds: call `step` once every `TS`.\npub const TS: f64 = {ts};"
    );
    let _ = writeln!(s, "/// Whether the closed loop passed every certificate check.\npub const CERTIFIED: bool = {certified};");
    for ((name, rows), (r, c)) in
        m.iter()
            .zip([("NK", "NK"), ("NK", "NY"), ("NU", "NK"), ("NU", "NY")])
    {
        let _ = writeln!(s, "/// {name}_d.\npub const {name}: [[f64; {c}]; {r}] = [");
        s.push_str(&rows_text(rows, "[", "]", "    "));
        s.push_str("];\n");
    }
    s.push_str(
        "\n/// The controller's state x_k; `new()` starts at rest (x_k = 0).\n\
         #[derive(Debug, Clone, Copy, PartialEq)]\n\
         pub struct Controller {\n    x: [f64; NK],\n}\n\n\
         impl Default for Controller {\n    fn default() -> Self {\n        Self::new()\n    }\n}\n\n\
         impl Controller {\n\
         \x20   /// A controller at rest.\n\
         \x20   pub const fn new() -> Self {\n        Self { x: [0.0; NK] }\n    }\n\n\
         \x20   /// Back to rest.\n\
         \x20   pub fn reset(&mut self) {\n        self.x = [0.0; NK];\n    }\n\n\
         \x20   /// The state x_k.\n\
         \x20   pub fn state(&self) -> &[f64; NK] {\n        &self.x\n    }\n\n\
         \x20   /// One sample: u[k] = C x_k[k] + D y[k], then x_k[k+1] = A x_k[k] + B y[k].\n\
         \x20   pub fn step(&mut self, y: &[f64; NY]) -> [f64; NU] {\n\
         \x20       let mut u = [0.0_f64; NU];\n\
         \x20       for i in 0..NU {\n\
         \x20           let mut acc = 0.0_f64;\n\
         \x20           for j in 0..NK {\n                acc += C[i][j] * self.x[j];\n            }\n\
         \x20           for j in 0..NY {\n                acc += D[i][j] * y[j];\n            }\n\
         \x20           u[i] = acc;\n\
         \x20       }\n\
         \x20       let mut next = [0.0_f64; NK];\n\
         \x20       for i in 0..NK {\n\
         \x20           let mut acc = 0.0_f64;\n\
         \x20           for j in 0..NK {\n                acc += A[i][j] * self.x[j];\n            }\n\
         \x20           for j in 0..NY {\n                acc += B[i][j] * y[j];\n            }\n\
         \x20           next[i] = acc;\n\
         \x20       }\n\
         \x20       self.x = next;\n\
         \x20       u\n\
         \x20   }\n\
         }\n",
    );
    GeneratedFile {
        name: format!("{stem}.rs"),
        contents: s,
    }
}

fn python(b: &Body<'_>) -> GeneratedFile {
    let Body {
        stem,
        doc,
        m,
        ts,
        dims,
        certified,
    } = *b;
    let (nk, ny, nu) = dims;
    let mut s = String::from("\"\"\"\n");
    for line in doc {
        let _ = writeln!(s, "{line}");
    }
    s.push_str("\"\"\"\n\n\nclass HInfDynamicController:\n    \"\"\"x_k starts at rest; step(y) returns u and advances x_k.\"\"\"\n\n");
    let _ = writeln!(
        s,
        "    NK = {nk}\n    NY = {ny}\n    NU = {nu}\n    TS = {ts}\n    CERTIFIED = {}",
        if certified { "True" } else { "False" }
    );
    for (name, rows) in m {
        let _ = writeln!(s, "    {name} = [");
        s.push_str(&rows_text(rows, "[", "]", "        "));
        s.push_str("    ]\n");
    }
    s.push_str(
        "\n    def __init__(self):\n        self.x = [0.0] * self.NK\n\n\
         \x20   def reset(self):\n        self.x = [0.0] * self.NK\n\n\
         \x20   def step(self, y):\n\
         \x20       if len(y) != self.NY:\n            raise ValueError(\"y must have length %d, got %d\" % (self.NY, len(y)))\n\
         \x20       u = []\n\
         \x20       for i in range(self.NU):\n\
         \x20           acc = 0.0\n\
         \x20           for j in range(self.NK):\n                acc += self.C[i][j] * self.x[j]\n\
         \x20           for j in range(self.NY):\n                acc += self.D[i][j] * y[j]\n\
         \x20           u.append(acc)\n\
         \x20       nxt = []\n\
         \x20       for i in range(self.NK):\n\
         \x20           acc = 0.0\n\
         \x20           for j in range(self.NK):\n                acc += self.A[i][j] * self.x[j]\n\
         \x20           for j in range(self.NY):\n                acc += self.B[i][j] * y[j]\n\
         \x20           nxt.append(acc)\n\
         \x20       self.x = nxt\n\
         \x20       return u\n",
    );
    GeneratedFile {
        name: format!("{stem}.py"),
        contents: s,
    }
}

fn c(b: &Body<'_>) -> Vec<GeneratedFile> {
    let Body {
        stem,
        doc,
        m,
        ts,
        dims,
        certified,
    } = *b;
    let (nk, ny, nu) = dims;
    let comment = crate::emit::c_block_comment(doc);
    let guard = format!("S2C_{}_H", stem.to_ascii_uppercase());
    let header = format!("{stem}.h");
    let mut h = comment.clone();
    let _ = write!(
        h,
        "\n#ifndef {guard}\n#define {guard}\n\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         #define S2C_NK {nk}\n#define S2C_NY {ny}\n#define S2C_NU {nu}\n\
         /* Sample time in seconds: call s2c_step once every S2C_TS. */\n#define S2C_TS {ts}\n\
         #define S2C_CERTIFIED {}\n\n\
         /* The controller's state x_k; s2c_reset puts it at rest. */\n\
         typedef struct {{\n    double x[S2C_NK];\n}} s2c_controller_state;\n\n\
         extern const double s2c_A[S2C_NK][S2C_NK];\n\
         extern const double s2c_B[S2C_NK][S2C_NY];\n\
         extern const double s2c_C[S2C_NU][S2C_NK];\n\
         extern const double s2c_D[S2C_NU][S2C_NY];\n\n\
         void s2c_reset(s2c_controller_state *s);\n\
         /* One sample: u = C x_k + D y, then x_k = A x_k + B y. */\n\
         void s2c_step(s2c_controller_state *s, const double y[S2C_NY], double u[S2C_NU]);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n",
        u8::from(certified)
    );
    let mut c = comment;
    let _ = writeln!(c, "\n#include \"{header}\"\n");
    for ((name, rows), (r, cc)) in m.iter().zip([
        ("S2C_NK", "S2C_NK"),
        ("S2C_NK", "S2C_NY"),
        ("S2C_NU", "S2C_NK"),
        ("S2C_NU", "S2C_NY"),
    ]) {
        let _ = writeln!(c, "const double s2c_{name}[{r}][{cc}] = {{");
        c.push_str(&rows_text(rows, "{", "}", "    "));
        c.push_str("};\n\n");
    }
    c.push_str(
        "void s2c_reset(s2c_controller_state *s)\n{\n    int i;\n    for (i = 0; i < S2C_NK; ++i) {\n        s->x[i] = 0.0;\n    }\n}\n\n\
         void s2c_step(s2c_controller_state *s, const double y[S2C_NY], double u[S2C_NU])\n{\n\
         \x20   double next[S2C_NK];\n    int i;\n    int j;\n\
         \x20   for (i = 0; i < S2C_NU; ++i) {\n\
         \x20       double acc = 0.0;\n\
         \x20       for (j = 0; j < S2C_NK; ++j) {\n            acc += s2c_C[i][j] * s->x[j];\n        }\n\
         \x20       for (j = 0; j < S2C_NY; ++j) {\n            acc += s2c_D[i][j] * y[j];\n        }\n\
         \x20       u[i] = acc;\n\
         \x20   }\n\
         \x20   for (i = 0; i < S2C_NK; ++i) {\n\
         \x20       double acc = 0.0;\n\
         \x20       for (j = 0; j < S2C_NK; ++j) {\n            acc += s2c_A[i][j] * s->x[j];\n        }\n\
         \x20       for (j = 0; j < S2C_NY; ++j) {\n            acc += s2c_B[i][j] * y[j];\n        }\n\
         \x20       next[i] = acc;\n\
         \x20   }\n\
         \x20   for (i = 0; i < S2C_NK; ++i) {\n        s->x[i] = next[i];\n    }\n}\n",
    );
    vec![
        GeneratedFile {
            name: header,
            contents: h,
        },
        GeneratedFile {
            name: format!("{stem}.c"),
            contents: c,
        },
    ]
}
