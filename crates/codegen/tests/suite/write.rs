//! `write_files` and `write_atomic` (issue 18, "lost or clobbered output"): a set of
//! files is written all-or-nothing through temporary files in the same directory, and a
//! failed write leaves neither a truncated file nor a temporary one behind.

use std::path::Path;

use s2c_codegen::*;

use crate::common::{artifact, TempDir};

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".s2c-tmp"))
        .collect()
}

#[test]
fn a_c_pair_that_cannot_be_written_whole_replaces_neither_file() {
    let files = emit(&artifact("NN1", vec![vec![-1.0, -2.0]]), Language::C).unwrap();
    assert_eq!(files.len(), 2);
    let dir = TempDir::new("pair");
    let h = dir.path().join(&files[0].name);
    std::fs::write(&h, "old header").unwrap();
    // The .c name is taken by a non-empty directory, so it cannot be replaced.
    let c = dir.path().join(&files[1].name);
    std::fs::create_dir_all(c.join("keep")).unwrap();
    let err = write_files(&files, dir.path()).unwrap_err();
    assert!(
        matches!(&err, CodegenError::Io { path, .. } if path == &c),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&h).unwrap(), "old header");
    assert!(
        leftovers(dir.path()).is_empty(),
        "{:?}",
        leftovers(dir.path())
    );
}

#[test]
fn a_written_pair_replaces_old_files_and_leaves_no_temporary_file() {
    let files = emit(&artifact("NN1", vec![vec![-1.0, -2.0]]), Language::C).unwrap();
    let dir = TempDir::new("replace");
    std::fs::write(dir.path().join(&files[0].name), "old").unwrap();
    write_files(&files, dir.path()).unwrap();
    for f in &files {
        let text = std::fs::read_to_string(dir.path().join(&f.name)).unwrap();
        assert_eq!(text, f.contents);
    }
    assert!(
        leftovers(dir.path()).is_empty(),
        "{:?}",
        leftovers(dir.path())
    );
}

#[test]
fn write_atomic_onto_a_directory_fails_and_leaves_nothing() {
    let dir = TempDir::new("atomic");
    let target = dir.path().join("report.md");
    std::fs::create_dir_all(target.join("x")).unwrap();
    assert!(write_atomic(&target, b"text").is_err());
    assert!(target.is_dir());
    assert!(
        leftovers(dir.path()).is_empty(),
        "{:?}",
        leftovers(dir.path())
    );
    let ok = dir.path().join("ok.md");
    std::fs::write(&ok, "old old old old").unwrap();
    write_atomic(&ok, b"new").unwrap();
    assert_eq!(std::fs::read_to_string(&ok).unwrap(), "new");
}
