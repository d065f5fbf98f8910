//! One process per folder: the advisory lock a run folder (or a sweep point's folder) is
//! held by while something writes it.
//!
//! The lock is `DIR/.swirl-lock`, locked with the operating system's file lock (`flock` on
//! Linux, which NFS clients carry to the server), so a process that dies, even by SIGKILL,
//! releases it with its last file descriptor: there are no stale locks to break. The file
//! holds the holder's pid, host, start time and command, for the message a second process
//! gets. A holder that ends normally removes the file; one that was killed leaves it, and the
//! next process that takes the folder over says whose it was.
//!
//! Removing a lock file that another process may have open is safe because every acquisition
//! checks, after locking, that the path still names the file it locked; if not (the holder
//! removed it meanwhile), it starts again on the new file.

use std::fs;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The lock file of a folder.
pub const FILE_NAME: &str = ".swirl-lock";

/// A held folder lock; dropping it removes the lock file and releases the lock.
#[derive(Debug)]
pub struct FolderLock {
    file: fs::File,
    path: PathBuf,
    /// The holder before this one, when it ended without removing its lock file (killed).
    previous: Option<String>,
}

/// What a folder is held by, as its lock file says (pid, host, since when, doing what).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Holder(pub String);

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The result of one try: the lock, or who holds it.
#[derive(Debug)]
pub enum Attempt {
    Acquired(FolderLock),
    Busy(Holder),
}

impl FolderLock {
    /// Try once to lock `dir` (created if needed) for `what` (the command, for the next
    /// process's message). `Busy` names the holder; an error is an I/O failure.
    pub fn try_acquire(dir: &Path, what: &str) -> Result<Attempt, String> {
        let path = dir.join(FILE_NAME);
        let io_err = |e: std::io::Error| format!("{}: {e}", path.display());
        let mut tries = 0;
        loop {
            fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let opened = fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path);
            let mut file = match opened {
                Ok(file) => file,
                // A holder that left the folder empty removed it between the two calls.
                Err(e) if e.kind() == std::io::ErrorKind::NotFound && tries < 10 => {
                    tries += 1;
                    continue;
                }
                Err(e) => return Err(io_err(e)),
            };
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    let text = read_holder(&mut file);
                    return Ok(Attempt::Busy(Holder(if text.is_empty() {
                        "another process (it has not yet written its name)".into()
                    } else {
                        text
                    })));
                }
                Err(fs::TryLockError::Error(e)) => return Err(io_err(e)),
            }
            if !names_same_file(&path, &file) {
                // The holder removed the file between our open and our lock: start again.
                continue;
            }
            let previous = Some(read_holder(&mut file)).filter(|t| !t.is_empty());
            let text = describe_self(what);
            file.set_len(0)
                .and_then(|()| file.rewind())
                .and_then(|()| file.write_all(text.as_bytes()))
                .and_then(|()| file.flush())
                .map_err(io_err)?;
            return Ok(Attempt::Acquired(FolderLock {
                file,
                path,
                previous,
            }));
        }
    }

    /// Lock `dir` for `what`, refusing with a message that names the holder when another
    /// process has it.
    pub fn acquire(dir: &Path, what: &str) -> Result<FolderLock, String> {
        match Self::try_acquire(dir, what)? {
            Attempt::Acquired(lock) => Ok(lock),
            Attempt::Busy(holder) => Err(format!(
                "{} is in use by {holder}; wait for it to end, or stop it (a run stopped by \
                 Ctrl-C or SIGTERM keeps a checkpoint to resume from)",
                dir.display()
            )),
        }
    }

    /// Lock `dir` for `what`, waiting while another process holds it (polling, so that
    /// `stop` ends the wait); `waiting` hears once whom it waits for.
    pub fn acquire_waiting(
        dir: &Path,
        what: &str,
        stop: &AtomicBool,
        waiting: &dyn Fn(&Holder),
    ) -> Result<FolderLock, String> {
        let mut told = false;
        loop {
            match Self::try_acquire(dir, what)? {
                Attempt::Acquired(lock) => return Ok(lock),
                Attempt::Busy(holder) => {
                    if !told {
                        waiting(&holder);
                        told = true;
                    }
                    if stop.load(Ordering::Relaxed) {
                        return Err(format!(
                            "stopped while waiting for {} (in use by {holder})",
                            dir.display()
                        ));
                    }
                    std::thread::sleep(Duration::from_millis(200));
                }
            }
        }
    }

    /// The holder before this one when it ended without removing the lock file (a killed
    /// process), for a note to the user.
    pub fn previous_holder(&self) -> Option<&str> {
        self.previous.as_deref()
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // Removed while still locked; a process that opened it meanwhile finds, once it holds
        // the lock, that the path no longer names its file and opens the path afresh.
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

fn read_holder(file: &mut fs::File) -> String {
    let mut text = String::new();
    let _ = file.rewind().and_then(|()| file.read_to_string(&mut text));
    text.trim().replace('\n', ", ")
}

/// `swirl run --out R (pid 4242 on host h, since 2026-12-21 16:10:05 UTC)`, one item a line.
fn describe_self(what: &str) -> String {
    let host = fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_owned())
        .ok()
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "an unknown host".into());
    let since = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    format!(
        "{what}\npid {} on host {host}\nsince {} UTC\n",
        std::process::id(),
        utc(since)
    )
}

/// Seconds since 1970 as `YYYY-MM-DD HH:MM:SS` (UTC; the civil-from-days algorithm).
fn utc(seconds: u64) -> String {
    let days = (seconds / 86_400) as i64;
    let rest = seconds % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02}",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

#[cfg(unix)]
fn names_same_file(path: &Path, file: &fs::File) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (fs::metadata(path), file.metadata()) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn names_same_file(path: &Path, _file: &fs::File) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("swirl-lock-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    /// A second lock of a held folder (another open file, as another process would have) is
    /// refused and names the holder; once the holder drops it the folder is free and the lock
    /// file gone.
    #[test]
    fn a_held_folder_is_refused_naming_its_holder_and_freed_on_drop() {
        let dir = scratch("held");
        let first = FolderLock::acquire(&dir, "swirl run --out R").unwrap();
        assert!(first.previous_holder().is_none());
        let err = FolderLock::acquire(&dir, "swirl run --resume R").unwrap_err();
        assert!(err.contains("swirl run --out R"), "{err}");
        assert!(
            err.contains(&format!("pid {}", std::process::id())),
            "{err}"
        );
        drop(first);
        assert!(!dir.join(FILE_NAME).exists());
        let again = FolderLock::acquire(&dir, "swirl run --resume R").unwrap();
        assert!(again.previous_holder().is_none());
        drop(again);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A lock file left by a holder that was killed (its lock released by the system, its
    /// file still there) is taken over, and the new holder knows whose it was.
    #[test]
    fn a_killed_holders_file_is_taken_over_and_named() {
        let dir = scratch("killed");
        fs::create_dir_all(&dir).unwrap();
        fs::write(
            dir.join(FILE_NAME),
            "swirl sweep S\npid 1 on host h\nsince 2026-01-01 00:00:00 UTC\n",
        )
        .unwrap();
        let lock = FolderLock::acquire(&dir, "swirl sweep S").unwrap();
        assert_eq!(
            lock.previous_holder(),
            Some("swirl sweep S, pid 1 on host h, since 2026-01-01 00:00:00 UTC")
        );
        drop(lock);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// The wait ends when the holder lets go, and a stop request ends it with an error.
    #[test]
    fn waiting_ends_when_the_holder_lets_go_or_when_stopped() {
        let dir = scratch("wait");
        let held = FolderLock::acquire(&dir, "first").unwrap();
        let stop = AtomicBool::new(true);
        let err = FolderLock::acquire_waiting(&dir, "second", &stop, &|_| {}).unwrap_err();
        assert!(err.contains("stopped while waiting"), "{err}");
        let stop = AtomicBool::new(false);
        let heard = std::sync::Mutex::new(Vec::new());
        std::thread::scope(|s| {
            s.spawn(|| {
                std::thread::sleep(Duration::from_millis(300));
                drop(held);
            });
            let lock = FolderLock::acquire_waiting(&dir, "second", &stop, &|h| {
                heard.lock().unwrap().push(h.0.clone())
            })
            .unwrap();
            drop(lock);
        });
        let heard = heard.into_inner().unwrap();
        assert_eq!(heard.len(), 1);
        assert!(heard[0].starts_with("first"), "{heard:?}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn utc_dates_are_civil_dates() {
        assert_eq!(utc(0), "1970-01-01 00:00:00");
        // 2000-03-01 is day 11017; 2024-02-29 12:34:56 is 1709210096.
        assert_eq!(utc(11_017 * 86_400), "2000-03-01 00:00:00");
        assert_eq!(utc(1_709_210_096), "2024-02-29 12:34:56");
    }
}
