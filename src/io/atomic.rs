//! Crash-safe file writes: a reader sees the old file or the new one, never half of one.

use std::fs;
use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically: into a temporary `path.PID-N.partial` in the same
/// folder, flushed to disk (`fsync`), then renamed over `path`, and the folder synced so the
/// rename survives a power cut. The temporary name is unique to the process and the call, so
/// processes writing the same file at once (shards of one sweep writing its plan) each
/// rename a whole file of their own.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    static CALLS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut partial = path.as_os_str().to_owned();
    partial.push(format!(".{}-{n}.partial", std::process::id()));
    let partial = std::path::PathBuf::from(partial);
    {
        let mut file = fs::File::create(&partial)?;
        file.write_all(bytes)?;
        file.sync_all()?;
    }
    fs::rename(&partial, path)?;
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
