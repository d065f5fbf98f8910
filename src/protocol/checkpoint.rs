//! Checkpoint files: the whole progress of a run, with a version and a checksum.
//!
//! Layout: one header line `swirl-checkpoint-v1 swirl=<version> sha256=<hex>` followed by
//! the progress as JSON (`serde_json` with exact float round trips). The SHA-256 covers the
//! JSON, so a truncated or altered file is refused, and a checkpoint from another version of
//! swirl is refused too (its bits could differ). Files are written with
//! [`crate::io::atomic::write_atomic`].

use crate::protocol::run::RunProgress;
use sha2::{Digest, Sha256};

/// The format tag of the header line.
pub const FORMAT: &str = "swirl-checkpoint-v1";
/// The checkpoint's file name inside a run's output folder.
pub const FILE_NAME: &str = "checkpoint.swirl";

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bytes of a checkpoint file.
pub fn encode(progress: &RunProgress) -> Vec<u8> {
    let json = serde_json::to_vec(progress).expect("a run's progress always serialises");
    let mut out = format!(
        "{FORMAT} swirl={} sha256={}\n",
        env!("CARGO_PKG_VERSION"),
        hex(&Sha256::digest(&json))
    )
    .into_bytes();
    out.extend_from_slice(&json);
    out
}

/// Read a checkpoint file's bytes back, refusing anything that is not an intact checkpoint
/// of this version of swirl with a runnable configuration.
pub fn decode(bytes: &[u8]) -> Result<RunProgress, String> {
    let newline = bytes
        .iter()
        .position(|&b| b == b'\n')
        .ok_or("not a swirl checkpoint (no header line)")?;
    let header = std::str::from_utf8(&bytes[..newline])
        .map_err(|_| "not a swirl checkpoint (header is not text)")?;
    let mut fields = header.split(' ');
    if fields.next() != Some(FORMAT) {
        return Err(format!(
            "not a swirl checkpoint, or an incompatible format (expected a header starting \
             with `{FORMAT}`)"
        ));
    }
    let version = fields.next().and_then(|f| f.strip_prefix("swirl="));
    let digest = fields.next().and_then(|f| f.strip_prefix("sha256="));
    let (Some(version), Some(digest)) = (version, digest) else {
        return Err("checkpoint header is damaged".into());
    };
    if version != env!("CARGO_PKG_VERSION") {
        return Err(format!(
            "checkpoint written by swirl {version}, this is swirl {}: its continuation would \
             not be bit for bit the same; rerun the state point",
            env!("CARGO_PKG_VERSION")
        ));
    }
    let json = &bytes[newline + 1..];
    if hex(&Sha256::digest(json)) != digest {
        return Err("checkpoint is corrupted (its checksum does not match its contents)".into());
    }
    let progress: RunProgress =
        serde_json::from_slice(json).map_err(|e| format!("checkpoint is unreadable: {e}"))?;
    progress
        .config
        .validate()
        .map_err(|e| format!("checkpoint holds an invalid configuration: {e}"))?;
    if progress.world.disks.len() != progress.config.system.disks {
        return Err(
            "checkpoint is inconsistent (disk count differs from its configuration)".into(),
        );
    }
    // Every per-disk array as long as the disk count, every pair of disks that exist in
    // key order, and the Verlet reference (when kept) one position per disk: otherwise the
    // continuation would index past an array.
    let d = &progress.world.disks;
    let n = d.len();
    let lengths = [
        d.velocity.len(),
        d.spin.len(),
        d.angle.len(),
        d.force.len(),
        d.torque.len(),
        d.diameter.len(),
        d.mass.len(),
        d.wall_shear.len(),
    ];
    if lengths.iter().any(|&l| l != n)
        || !(progress.verlet_reference.is_empty() || progress.verlet_reference.len() == n)
    {
        return Err("checkpoint is inconsistent (its per-disk arrays differ in length)".into());
    }
    let entries = &progress.world.pairs.entries;
    if entries.iter().any(|e| e.lo >= e.hi || e.hi as usize >= n)
        || entries
            .windows(2)
            .any(|w| (w[0].lo, w[0].hi) >= (w[1].lo, w[1].hi))
    {
        return Err(
            "checkpoint is inconsistent (its pair histories name disks that do not exist, or \
             are out of order)"
                .into(),
        );
    }
    // The configuration is the one source of truth: the world's container (radius,
    // amplitude, period) and time step must be what it builds.
    if progress.world.container != progress.config.container()
        || progress.world.time_step.to_bits() != progress.config.time_step().to_bits()
    {
        return Err(
            "checkpoint is inconsistent (its container or time step differs from what its \
             configuration gives)"
                .into(),
        );
    }
    Ok(progress)
}

/// The first field (dotted TOML path) in which two configurations differ.
pub fn first_difference(a: &crate::config::Config, b: &crate::config::Config) -> Option<String> {
    fn walk(prefix: &str, a: &toml::Value, b: &toml::Value) -> Option<String> {
        match (a, b) {
            (toml::Value::Table(ta), toml::Value::Table(tb)) => {
                let mut keys: Vec<&String> = ta.keys().chain(tb.keys()).collect();
                keys.sort();
                keys.dedup();
                keys.into_iter().find_map(|k| {
                    let path = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    match (ta.get(k), tb.get(k)) {
                        (Some(x), Some(y)) => walk(&path, x, y),
                        _ => Some(path),
                    }
                })
            }
            _ => (a != b).then(|| prefix.to_owned()),
        }
    }
    let a = toml::Value::try_from(a).ok()?;
    let b = toml::Value::try_from(b).ok()?;
    walk("", &a, &b)
}
