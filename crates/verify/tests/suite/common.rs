//! Helpers shared by the integration tests.
#![allow(dead_code)]

use faer::Mat;
use s2c_lti::{StateSpace, TimeDomain};

/// A model from row-major nested slices.
pub fn ss(a: &[&[f64]], b: &[&[f64]], c: &[&[f64]], d: &[&[f64]], time: TimeDomain) -> StateSpace {
    StateSpace::new(
        mat(a, a.len()),
        mat(b, a.len()),
        mat(c, c.len()),
        mat(d, c.len()),
        time,
    )
    .unwrap()
}

/// A matrix with `rows` rows from row-major slices (rows may be empty).
pub fn mat(rows: &[&[f64]], nrows: usize) -> Mat<f64> {
    let ncols = rows.first().map_or(0, |r| r.len());
    Mat::from_fn(nrows, ncols, |i, j| rows[i][j])
}

/// A matrix from a flat row-major vector.
pub fn from_flat(nrows: usize, ncols: usize, v: &[f64]) -> Mat<f64> {
    Mat::from_fn(nrows, ncols, |i, j| v[i * ncols + j])
}

/// Spectral abscissa max Re λ(A).
pub fn abscissa(a: &Mat<f64>) -> f64 {
    a.eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Spectral radius max |λ(A)|.
pub fn radius(a: &Mat<f64>) -> f64 {
    a.eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

/// A Hurwitz matrix M − (α(M) + margin) I, so its abscissa is exactly −margin.
pub fn hurwitz(m: Mat<f64>, margin: f64) -> Mat<f64> {
    let shift = abscissa(&m) + margin;
    let n = m.nrows();
    &m - Mat::<f64>::identity(n, n) * faer::Scale(shift)
}

/// A Schur matrix M·(r/ρ(M)) with spectral radius r.
pub fn schur(m: Mat<f64>, r: f64) -> Mat<f64> {
    let rho = radius(&m);
    if rho == 0.0 {
        return m;
    }
    m * faer::Scale(r / rho)
}

/// Reads a JSON matrix (array of rows) into a faer matrix with `nrows` rows.
pub fn json_mat(v: &serde_json::Value, nrows: usize) -> Mat<f64> {
    let rows = v.as_array().unwrap();
    let ncols = rows.first().map_or(0, |r| r.as_array().unwrap().len());
    Mat::from_fn(nrows, ncols, |i, j| {
        rows[i].as_array().unwrap()[j].as_f64().unwrap()
    })
}
