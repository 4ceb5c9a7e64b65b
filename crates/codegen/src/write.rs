//! Writing files so that a failure never leaves a truncated file or half of a set.
//!
//! Every file is written to a temporary file in the same directory (named
//! `.<name>.s2c-tmp-<pid>-<n>`), flushed to disk and then renamed over the target, which is
//! atomic on POSIX file systems: a reader sees the old file or the new one, never a
//! fragment. A set of files ([`write_all_atomic`], used for a C `.h`/`.c` pair) is
//! all-or-nothing: every temporary file is written before the first rename, and if a
//! rename fails the targets already replaced get their old contents back.
//!
//! # References
//! - Issue 18 of this project, "Build" item 1 (atomic writes, all-or-nothing sets).

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh sibling of `target` with `tag` (`tmp` or `bak`) in its name.
fn sibling(target: &Path, tag: &str) -> PathBuf {
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.s2c-{tag}-{}-{n}", std::process::id()))
}

/// The file a write to `path` must replace: a symbolic link is followed, so the link
/// stays a link.
fn resolve(path: &Path) -> PathBuf {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(path).unwrap_or(path.into()),
        _ => path.to_path_buf(),
    }
}

/// Refuses a target that exists and is not a regular file: a directory cannot be
/// replaced, and renaming over a device (`/dev/full`) or a pipe would replace the node
/// itself instead of writing to it.
fn check_target(path: &Path) -> io::Result<Option<fs::Metadata>> {
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "is a directory",
        )),
        Ok(m) if !m.is_file() => Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is not a regular file",
        )),
        Ok(m) => Ok(Some(m)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e),
    }
}

fn write_temp(temp: &Path, contents: &[u8], like: Option<&fs::Metadata>) -> io::Result<()> {
    let mut f = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(temp)?;
    f.write_all(contents)?;
    if let Some(m) = like {
        // The replacement keeps the old file's permissions.
        f.set_permissions(m.permissions())?;
    }
    f.sync_all()
}

/// Writes `contents` to `path` atomically (temporary file in the same directory, then
/// rename). On failure the old file, if any, is unchanged and no temporary file is left.
///
/// ```
/// let path = std::env::temp_dir().join(format!("s2c-doc-{}.txt", std::process::id()));
/// s2c_codegen::write_atomic(&path, b"hello")?;
/// assert_eq!(std::fs::read_to_string(&path)?, "hello");
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    write_all_atomic(&[(path, contents)]).map_err(|(_, e)| e)
}

/// Writes every `(path, contents)` pair, all-or-nothing: either every target holds its
/// new contents, or every target is as it was and no temporary file is left. The error
/// names the path that failed.
pub fn write_all_atomic(items: &[(&Path, &[u8])]) -> Result<(), (PathBuf, io::Error)> {
    let targets: Vec<PathBuf> = items.iter().map(|(p, _)| resolve(p)).collect();
    let mut olds = Vec::with_capacity(items.len());
    for (t, (p, _)) in targets.iter().zip(items) {
        olds.push(check_target(t).map_err(|e| (p.to_path_buf(), e))?);
    }
    // Phase 1: every temporary file, before any target is touched.
    let mut temps: Vec<PathBuf> = Vec::with_capacity(items.len());
    let cleanup = |paths: &[PathBuf]| {
        for p in paths {
            let _ = fs::remove_file(p);
        }
    };
    for ((t, (p, contents)), old) in targets.iter().zip(items).zip(&olds) {
        let temp = sibling(t, "tmp");
        if let Err(e) = write_temp(&temp, contents, old.as_ref()) {
            let _ = fs::remove_file(&temp);
            cleanup(&temps);
            return Err((p.to_path_buf(), e));
        }
        temps.push(temp);
    }
    // Backups (hard links, or copies where links are not supported) let a failed rename
    // restore the targets already replaced.
    let mut backups: Vec<Option<PathBuf>> = Vec::with_capacity(items.len());
    if items.len() > 1 {
        for (t, old) in targets.iter().zip(&olds) {
            if old.is_none() {
                backups.push(None);
                continue;
            }
            let bak = sibling(t, "tmp-bak");
            let made = fs::hard_link(t, &bak).or_else(|_| fs::copy(t, &bak).map(|_| ()));
            if let Err(e) = made {
                cleanup(&temps);
                cleanup(&backups.iter().flatten().cloned().collect::<Vec<_>>());
                return Err((t.clone(), e));
            }
            backups.push(Some(bak));
        }
    } else {
        backups.push(None);
    }
    // Phase 2: the renames.
    for i in 0..items.len() {
        if let Err(e) = fs::rename(&temps[i], &targets[i]) {
            for j in 0..i {
                match &backups[j] {
                    Some(bak) => {
                        let _ = fs::rename(bak, &targets[j]);
                    }
                    None => {
                        let _ = fs::remove_file(&targets[j]);
                    }
                }
            }
            cleanup(&temps[i..]);
            cleanup(&backups[i..].iter().flatten().cloned().collect::<Vec<_>>());
            return Err((items[i].0.to_path_buf(), e));
        }
    }
    cleanup(&backups.iter().flatten().cloned().collect::<Vec<_>>());
    Ok(())
}
