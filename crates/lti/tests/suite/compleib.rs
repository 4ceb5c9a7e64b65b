//! The bundled catalogue against the table of data/compleib/README.md.
//!
//! The table was computed when the data were prepared, independently of this crate (see
//! that README). The test parses it from the README, so the documentation is checked too.

use s2c_lti::{compleib, LtiError, TimeDomain};

struct Row {
    name: String,
    dims: [usize; 5], // nx nu ny nw nz, the table's column order
    time: String,
    max_re: f64,
    max_abs: f64,
}

fn table() -> Vec<Row> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/compleib/README.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows = Vec::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | problem | nx | nu | ny | nw | nz | time | max Re | max abs | Hurwitz |
        if cells.len() < 11 || cells[2].parse::<usize>().is_err() {
            continue;
        }
        rows.push(Row {
            name: cells[1].to_string(),
            dims: std::array::from_fn(|k| cells[2 + k].parse().unwrap()),
            time: cells[7].to_string(),
            max_re: cells[8].parse().unwrap(),
            max_abs: cells[9].parse().unwrap(),
        });
    }
    rows
}

#[test]
fn all_plants_match_the_readme_table() {
    let rows = table();
    assert_eq!(rows.len(), 18);
    let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, compleib::names());
    for r in &rows {
        let p = compleib::plant(&r.name).unwrap();
        let d = p.dims();
        assert_eq!([d.nx, d.nu, d.ny, d.nw, d.nz], r.dims, "{}", r.name);
        assert_eq!(p.time().label(), r.time, "{}", r.name);
        // The table prints 4 decimals: agree to half a unit in the last place.
        let tol = 0.5e-4 + 1e-12;
        let re = p.spectral_abscissa().unwrap();
        let abs = p.spectral_radius().unwrap();
        assert!(
            (re - r.max_re).abs() <= tol,
            "{}: max Re {re} vs {}",
            r.name,
            r.max_re
        );
        assert!(
            (abs - r.max_abs).abs() <= tol,
            "{}: max |λ| {abs} vs {}",
            r.name,
            r.max_abs
        );
    }
}

#[test]
fn dis5_is_discrete_with_one_second() {
    let p = compleib::plant("DIS5").unwrap();
    assert_eq!(p.time(), TimeDomain::Discrete { ts: 1.0 });
    // Table: not Schur stable (max |λ| = 1.0192).
    assert!(!p.is_stable().unwrap());
    assert!(compleib::plant("NN4").unwrap().is_stable().unwrap());
}

#[test]
fn nn1_spectral_abscissa_is_sqrt13() {
    // NN1's A = [[0,1,0],[0,0,1],[0,13,0]]: eigenvalues 0, ±√13.
    let p = compleib::plant("NN1").unwrap();
    assert!((p.spectral_abscissa().unwrap() - 13f64.sqrt()).abs() < 1e-13);
}

#[test]
fn unknown_name_lists_the_valid_ones() {
    let err = compleib::plant("NN99").unwrap_err();
    match &err {
        LtiError::UnknownPlant { name, valid } => {
            assert_eq!(name, "NN99");
            assert_eq!(valid.len(), 18);
        }
        other => panic!("{other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("NN99") && msg.contains("HF2D18") && msg.contains("AC5"),
        "{msg}"
    );
}

#[test]
fn case_insensitive_and_all() {
    assert_eq!(compleib::plant("hf2d12").unwrap().name(), "HF2D12");
    assert_eq!(compleib::all().unwrap().len(), 18);
}
