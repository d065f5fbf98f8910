//! Crash-safe file writes: a reader sees the old file or the new one, never half of one.

use std::fs;
use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically: into a temporary `path.PID-N.partial` in the same
/// folder, flushed to disk (`fsync`), then renamed over `path`, and the folder synced so the
/// rename survives a power cut. The temporary name is unique to the process and the call, so
/// processes writing the same file at once (shards of one sweep writing its plan) each
/// rename a whole file of their own.
///
/// A failed write (a full disk, a quota) removes its temporary file and leaves `path` as it
/// was (callers name `path` in their messages; [`naming`] does it for an `io::Error`).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    static CALLS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut partial = path.as_os_str().to_owned();
    partial.push(format!(".{}-{n}.partial", std::process::id()));
    let partial = std::path::PathBuf::from(partial);
    let written = fs::File::create(&partial).and_then(|mut file| {
        file.write_all(bytes)?;
        file.sync_all()
    });
    if let Err(e) = written.and_then(|()| fs::rename(&partial, path)) {
        let _ = fs::remove_file(&partial);
        return Err(e);
    }
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        // Directories cannot be opened for syncing everywhere; the rename stands anyway.
        if let Ok(d) = fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// `e` with `path` in front of its message (and its kind kept), for errors that would
/// otherwise not say which file failed.
pub fn naming(path: &Path, e: std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A write that fails (here: into a folder that does not exist, the nearest stand-in for a
    /// full disk that every machine has) leaves no temporary file behind, and `naming` puts
    /// the file in front of its message; the full-disk case itself is tried on a small tmpfs
    /// by the acceptance tests.
    #[test]
    fn a_failed_write_leaves_nothing_and_is_named() {
        let dir = std::env::temp_dir().join(format!("swirl-atomic-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("gone").join("summary.json");
        let err = naming(&path, write_atomic(&path, b"{}").unwrap_err());
        assert!(err.to_string().contains("gone/summary.json"), "{err}");
        assert_eq!(err.kind(), std::io::ErrorKind::NotFound);
        let ok = dir.join("summary.json");
        write_atomic(&ok, b"{}").unwrap();
        assert_eq!(fs::read(&ok).unwrap(), b"{}");
        let left: Vec<_> = fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "{left:?}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
