//! Outputs that appear whole or not at all.
//!
//! An output is written to a temporary file beside its target and renamed onto it once
//! complete, so that a full disk, a refused run or a killed process never leaves a
//! half-written file in place of a good one, and an existing file is replaced only by a
//! complete one.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary file beside `target` that an output is written to before the rename:
/// `NAME.partial` in the same folder (the same file system, so the rename is atomic).
pub fn partial_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    target.with_file_name(format!("{name}.partial"))
}

/// An I/O error that names the file and what was being done.
pub fn with_path(path: &Path, doing: &str, e: std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("{doing} {}: {e}", path.display()))
}

/// Write `contents` to `path` through a temporary file and a rename; on any error the
/// temporary file is removed and `path` is left as it was.
pub fn write_atomic(path: impl AsRef<Path>, contents: impl AsRef<[u8]>) -> std::io::Result<()> {
    let path = path.as_ref();
    let partial = partial_path(path);
    let result = std::fs::File::create(&partial)
        .and_then(|mut f| {
            f.write_all(contents.as_ref())?;
            f.flush()?;
            f.sync_data()
        })
        .and_then(|()| std::fs::rename(&partial, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&partial);
        return Err(with_path(path, "cannot write", e));
    }
    Ok(())
}

/// Canonical form of a path that may not exist yet (its folder canonicalised, its name
/// kept), for comparing an output with the inputs.
pub fn canonical(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let name = path.file_name().map(PathBuf::from).unwrap_or_default();
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    parent.canonicalize().unwrap_or(parent).join(name)
}

/// Whether two paths name the same file (existing or not).
pub fn same_file(a: &Path, b: &Path) -> bool {
    canonical(a) == canonical(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let dir = std::env::temp_dir().join(format!("tribodem-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.json");
        write_atomic(&target, b"old").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        write_atomic(&target, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert!(!partial_path(&target).exists());
        // a target in a folder that does not exist: an error naming it, nothing left behind
        let missing = dir.join("no-such-folder").join("x.json");
        let e = write_atomic(&missing, b"x").unwrap_err();
        assert!(e.to_string().contains("no-such-folder"), "{e}");
    }

    #[test]
    fn same_file_sees_through_relative_paths() {
        let dir = std::env::temp_dir().join(format!("tribodem-same-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let a = dir.join("a.mcap");
        std::fs::write(&a, b"x").unwrap();
        assert!(same_file(&a, &dir.join("sub").join("..").join("a.mcap")));
        assert!(same_file(
            &dir.join("new.mcap"),
            &dir.join("sub/../new.mcap")
        ));
        assert!(!same_file(&a, &dir.join("b.mcap")));
    }
}
