//! Decision variables and affine matrix expressions.
//!
//! An affine matrix expression is
//!
//! ```text
//! F(x) = F₀ + Σᵢ xᵢ Fᵢ,      F₀, Fᵢ ∈ ℝ^{r×c}
//! ```
//!
//! over the problem's scalar decision variables `x`. It is stored sparsely, as the
//! constant `F₀` and a sorted list of terms `(row, col, i, coefficient)`, so that
//! products with the (dense, small) plant matrices cost only what they touch. Matrix
//! variables are views onto consecutive scalars: a symmetric `n × n` variable owns
//! `n(n+1)/2` scalars (its upper triangle by columns), a full `r × c` variable `r·c`
//! scalars (column-major).
//!
//! # References
//! - S. Boyd, L. El Ghaoui, E. Feron, V. Balakrishnan, *Linear Matrix Inequalities in
//!   System and Control Theory*, SIAM, 1994 (§2.1, the affine form above).

use faer::{Mat, MatRef};

use crate::error::{LmiError, Result};

/// One scalar decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Scalar {
    pub(crate) index: usize,
}

/// A symmetric `n × n` matrix decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SymmetricVar {
    pub(crate) n: usize,
    pub(crate) offset: usize,
}

/// A full `rows × cols` matrix decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FullVar {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    pub(crate) offset: usize,
}

impl Scalar {
    /// Index of this variable in the solution vector.
    pub fn index(&self) -> usize {
        self.index
    }
    /// The 1 × 1 expression `x`.
    pub fn expr(&self) -> MatExpr {
        self.times_identity(1)
    }
    /// The expression `x · I_n`.
    pub fn times_identity(&self, n: usize) -> MatExpr {
        let terms = (0..n)
            .map(|i| Term {
                row: i,
                col: i,
                var: self.index,
                coef: 1.0,
            })
            .collect();
        MatExpr {
            constant: Mat::zeros(n, n),
            terms,
        }
    }
    /// The expression `x · M`.
    pub fn times(&self, m: MatRef<'_, f64>) -> MatExpr {
        let mut terms = Vec::new();
        for col in 0..m.ncols() {
            for row in 0..m.nrows() {
                let coef = m[(row, col)];
                if coef != 0.0 {
                    terms.push(Term {
                        row,
                        col,
                        var: self.index,
                        coef,
                    });
                }
            }
        }
        MatExpr {
            constant: Mat::zeros(m.nrows(), m.ncols()),
            terms,
        }
    }
}

impl SymmetricVar {
    /// Order `n`.
    pub fn dim(&self) -> usize {
        self.n
    }
    /// Index of entry `(i, j)` (either triangle) in the solution vector.
    pub fn index(&self, i: usize, j: usize) -> usize {
        let (r, c) = if i <= j { (i, j) } else { (j, i) };
        self.offset + c * (c + 1) / 2 + r
    }
    /// The expression `X`.
    pub fn expr(&self) -> MatExpr {
        let n = self.n;
        let mut terms = Vec::with_capacity(n * n);
        for col in 0..n {
            for row in 0..n {
                terms.push(Term {
                    row,
                    col,
                    var: self.index(row, col),
                    coef: 1.0,
                });
            }
        }
        MatExpr {
            constant: Mat::zeros(n, n),
            terms,
        }
    }
}

impl FullVar {
    /// Shape `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }
    /// Index of entry `(i, j)` in the solution vector.
    pub fn index(&self, i: usize, j: usize) -> usize {
        self.offset + j * self.rows + i
    }
    /// The expression `Y`.
    pub fn expr(&self) -> MatExpr {
        let mut terms = Vec::with_capacity(self.rows * self.cols);
        for col in 0..self.cols {
            for row in 0..self.rows {
                terms.push(Term {
                    row,
                    col,
                    var: self.index(row, col),
                    coef: 1.0,
                });
            }
        }
        MatExpr {
            constant: Mat::zeros(self.rows, self.cols),
            terms,
        }
    }
}

/// One entry `coef · x[var]` at `(row, col)` of an expression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Term {
    pub(crate) row: usize,
    pub(crate) col: usize,
    pub(crate) var: usize,
    pub(crate) coef: f64,
}

/// An affine matrix expression `F₀ + Σ xᵢ Fᵢ` (see the module docs).
///
/// ```
/// use faer::mat;
/// use s2c_lmi::LmiProblem;
/// let mut p = LmiProblem::new();
/// let x = p.symmetric(2);
/// let a = mat![[0.0, 1.0], [-2.0, -3.0]];
/// // He(A X) = A X + X Aᵀ, a symmetric expression.
/// let e = x.expr().left_mul(a.as_ref()).unwrap().he().unwrap();
/// assert_eq!(e.shape(), (2, 2));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MatExpr {
    pub(crate) constant: Mat<f64>,
    pub(crate) terms: Vec<Term>,
}

impl MatExpr {
    /// The zero expression of shape `rows × cols`.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            constant: Mat::zeros(rows, cols),
            terms: Vec::new(),
        }
    }

    /// A constant expression.
    pub fn constant(m: MatRef<'_, f64>) -> Self {
        Self {
            constant: m.to_owned(),
            terms: Vec::new(),
        }
    }

    /// The constant `c · I_n`.
    pub fn identity(n: usize, c: f64) -> Self {
        Self {
            constant: Mat::from_fn(n, n, |i, j| if i == j { c } else { 0.0 }),
            terms: Vec::new(),
        }
    }

    /// Shape `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.constant.nrows(), self.constant.ncols())
    }

    /// Number of variable terms after merging.
    pub fn num_terms(&self) -> usize {
        self.terms.len()
    }

    fn normalised(mut self) -> Self {
        self.terms.sort_unstable_by_key(|t| (t.col, t.row, t.var));
        let mut merged: Vec<Term> = Vec::with_capacity(self.terms.len());
        for t in self.terms {
            match merged.last_mut() {
                Some(last) if last.row == t.row && last.col == t.col && last.var == t.var => {
                    last.coef += t.coef;
                }
                _ => merged.push(t),
            }
        }
        merged.retain(|t| t.coef != 0.0);
        self.terms = merged;
        self
    }

    fn same_shape(&self, other: &Self, operation: &'static str) -> Result<()> {
        if self.shape() == other.shape() {
            Ok(())
        } else {
            Err(LmiError::Shape {
                operation,
                left: self.shape(),
                right: other.shape(),
            })
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Self) -> Result<Self> {
        self.same_shape(other, "add")?;
        let mut terms = self.terms.clone();
        terms.extend_from_slice(&other.terms);
        Ok(Self {
            constant: &self.constant + &other.constant,
            terms,
        }
        .normalised())
    }

    /// `self − other`.
    pub fn sub(&self, other: &Self) -> Result<Self> {
        self.add(&other.scale(-1.0))
    }

    /// `c · self`.
    pub fn scale(&self, c: f64) -> Self {
        let mut out = self.clone();
        out.constant = Mat::from_fn(out.constant.nrows(), out.constant.ncols(), |i, j| {
            c * self.constant[(i, j)]
        });
        for t in &mut out.terms {
            t.coef *= c;
        }
        if c == 0.0 {
            out.terms.clear();
        }
        out
    }

    /// `self + M` for a constant `M`.
    pub fn add_constant(&self, m: MatRef<'_, f64>) -> Result<Self> {
        self.add(&Self::constant(m))
    }

    /// `selfᵀ`.
    pub fn transpose(&self) -> Self {
        Self {
            constant: self.constant.transpose().to_owned(),
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    row: t.col,
                    col: t.row,
                    ..*t
                })
                .collect(),
        }
        .normalised()
    }

    /// `He(self) = self + selfᵀ` (square expressions only).
    pub fn he(&self) -> Result<Self> {
        self.add(&self.transpose())
    }

    /// `M · self`.
    pub fn left_mul(&self, m: MatRef<'_, f64>) -> Result<Self> {
        if m.ncols() != self.shape().0 {
            return Err(LmiError::Shape {
                operation: "left_mul",
                left: (m.nrows(), m.ncols()),
                right: self.shape(),
            });
        }
        let mut terms = Vec::with_capacity(self.terms.len() * m.nrows());
        for t in &self.terms {
            for p in 0..m.nrows() {
                let a = m[(p, t.row)];
                if a != 0.0 {
                    terms.push(Term {
                        row: p,
                        col: t.col,
                        var: t.var,
                        coef: a * t.coef,
                    });
                }
            }
        }
        Ok(Self {
            constant: m * &self.constant,
            terms,
        }
        .normalised())
    }

    /// `self · M`.
    pub fn right_mul(&self, m: MatRef<'_, f64>) -> Result<Self> {
        if m.nrows() != self.shape().1 {
            return Err(LmiError::Shape {
                operation: "right_mul",
                left: self.shape(),
                right: (m.nrows(), m.ncols()),
            });
        }
        let mut terms = Vec::with_capacity(self.terms.len() * m.ncols());
        for t in &self.terms {
            for q in 0..m.ncols() {
                let a = m[(t.col, q)];
                if a != 0.0 {
                    terms.push(Term {
                        row: t.row,
                        col: q,
                        var: t.var,
                        coef: t.coef * a,
                    });
                }
            }
        }
        Ok(Self {
            constant: &self.constant * m,
            terms,
        }
        .normalised())
    }

    /// A block matrix `[[E₁₁, E₁₂, …], [E₂₁, …], …]`; `None` is a zero block whose shape
    /// is implied by its row and column. Every block row needs at least one `Some` to fix
    /// its height, and every block column one to fix its width.
    pub fn block(blocks: &[Vec<Option<&MatExpr>>]) -> Result<Self> {
        let nbr = blocks.len();
        let nbc = blocks.first().map_or(0, |r| r.len());
        let mut heights = vec![None; nbr];
        let mut widths = vec![None; nbc];
        for (i, row) in blocks.iter().enumerate() {
            if row.len() != nbc {
                return Err(LmiError::Shape {
                    operation: "block (block-row length)",
                    left: (i, row.len()),
                    right: (i, nbc),
                });
            }
            for (j, e) in row.iter().enumerate() {
                if let Some(e) = e {
                    let (r, c) = e.shape();
                    for (slot, v, what) in [
                        (&mut heights[i], r, "block (row heights)"),
                        (&mut widths[j], c, "block (column widths)"),
                    ] {
                        match *slot {
                            None => *slot = Some(v),
                            Some(w) if w != v => {
                                return Err(LmiError::Shape {
                                    operation: what,
                                    left: (i, j),
                                    right: (w, v),
                                })
                            }
                            _ => {}
                        }
                    }
                }
            }
        }
        let heights: Vec<usize> = heights.into_iter().map(|h| h.unwrap_or(0)).collect();
        let widths: Vec<usize> = widths.into_iter().map(|w| w.unwrap_or(0)).collect();
        let row_off: Vec<usize> = heights
            .iter()
            .scan(0, |s, h| {
                let o = *s;
                *s += h;
                Some(o)
            })
            .collect();
        let col_off: Vec<usize> = widths
            .iter()
            .scan(0, |s, w| {
                let o = *s;
                *s += w;
                Some(o)
            })
            .collect();
        let (nr, nc) = (heights.iter().sum(), widths.iter().sum());
        let mut constant = Mat::zeros(nr, nc);
        let mut terms = Vec::new();
        for (i, row) in blocks.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let Some(e) = e else { continue };
                let (r0, c0) = (row_off[i], col_off[j]);
                let (h, w) = e.shape();
                for c in 0..w {
                    for r in 0..h {
                        constant[(r0 + r, c0 + c)] = e.constant[(r, c)];
                    }
                }
                terms.extend(e.terms.iter().map(|t| Term {
                    row: r0 + t.row,
                    col: c0 + t.col,
                    ..*t
                }));
            }
        }
        Ok(Self { constant, terms }.normalised())
    }

    /// A symmetric block matrix from its lower block triangle: `lower[i]` holds blocks
    /// `(i, 0..=i)`; the upper blocks are the transposes. Diagonal blocks must be given
    /// and square; `None` off the diagonal is a zero block.
    pub fn sym_block(lower: &[Vec<Option<&MatExpr>>]) -> Result<Self> {
        let nb = lower.len();
        let mut transposed: Vec<Vec<Option<MatExpr>>> = vec![vec![None; nb]; nb];
        for (i, row) in lower.iter().enumerate() {
            if row.len() != i + 1 {
                return Err(LmiError::Shape {
                    operation: "sym_block (lower block row length)",
                    left: (i, row.len()),
                    right: (i, i + 1),
                });
            }
            match row[i] {
                Some(d) if d.shape().0 == d.shape().1 => {}
                Some(d) => {
                    return Err(LmiError::Shape {
                        operation: "sym_block (diagonal block must be square)",
                        left: d.shape(),
                        right: (d.shape().0, d.shape().0),
                    })
                }
                None => {
                    return Err(LmiError::Shape {
                        operation: "sym_block (missing diagonal block)",
                        left: (i, i),
                        right: (i, i),
                    })
                }
            }
            for (j, e) in row.iter().enumerate().take(i) {
                transposed[j][i] = e.map(|e| e.transpose());
            }
        }
        let full: Vec<Vec<Option<&MatExpr>>> = (0..nb)
            .map(|i| {
                (0..nb)
                    .map(|j| {
                        if j <= i {
                            lower[i][j]
                        } else {
                            transposed[i][j].as_ref()
                        }
                    })
                    .collect()
            })
            .collect();
        Self::block(&full)
    }

    /// The value `F(x)` at a point.
    pub fn evaluate(&self, x: &[f64]) -> Result<Mat<f64>> {
        let mut m = self.constant.clone();
        for t in &self.terms {
            let v = *x.get(t.var).ok_or(LmiError::UnknownVariable {
                index: t.var,
                count: x.len(),
            })?;
            m[(t.row, t.col)] += t.coef * v;
        }
        Ok(m)
    }

    /// Largest variable index used, plus one.
    pub(crate) fn var_bound(&self) -> usize {
        self.terms.iter().map(|t| t.var + 1).max().unwrap_or(0)
    }

    /// Checks symmetry: the constant to a relative tolerance and the terms to the same.
    pub(crate) fn check_symmetric(&self, name: &str) -> Result<()> {
        let (r, c) = self.shape();
        if r != c {
            return Err(LmiError::Shape {
                operation: "LMI constraint (must be square)",
                left: (r, c),
                right: (r, r),
            });
        }
        let scale = |a: f64, b: f64| 1e-12 * (1.0 + a.abs().max(b.abs()));
        for j in 0..c {
            for i in 0..j {
                let (a, b) = (self.constant[(i, j)], self.constant[(j, i)]);
                if (a - b).abs() > scale(a, b) {
                    return Err(LmiError::NotSymmetric {
                        name: name.to_owned(),
                        row: i,
                        col: j,
                    });
                }
            }
        }
        let t = self.transpose();
        let mismatch = |k: usize| LmiError::NotSymmetric {
            name: name.to_owned(),
            row: self.terms.get(k).map_or(0, |t| t.row),
            col: self.terms.get(k).map_or(0, |t| t.col),
        };
        if t.terms.len() != self.terms.len() {
            return Err(mismatch(0));
        }
        for (k, (a, b)) in self.terms.iter().zip(&t.terms).enumerate() {
            if a.row != b.row
                || a.col != b.col
                || a.var != b.var
                || (a.coef - b.coef).abs() > scale(a.coef, b.coef)
            {
                return Err(mismatch(k));
            }
        }
        Ok(())
    }
}
