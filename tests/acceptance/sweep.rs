//! `swirl sweep`: every combination of the varied values, on all cores, and a killed sweep
//! keeps every finished point when it is run again.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swirl-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Six tiny points (100 disks, P = 10, 2 cycles), one at a time so that a kill lands
/// between points.
fn sweep_args(out: &Path) -> Vec<String> {
    [
        "sweep",
        "--set",
        "N=100",
        "--set",
        "P=10",
        "--cycles",
        "2",
        "--vary",
        "A=3,5,7",
        "--seeds",
        "1,2",
        "--threads",
        "1",
        "--checkpoint-every",
        "1",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

fn finished_points(dir: &Path) -> Vec<(PathBuf, std::time::SystemTime)> {
    let mut found = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir.join("points")) {
        for e in entries.flatten() {
            let summary = e.path().join("summary.json");
            if let Ok(meta) = std::fs::metadata(&summary) {
                found.push((summary, meta.modified().unwrap()));
            }
        }
    }
    found.sort();
    found
}

#[test]
fn a_killed_sweep_keeps_its_finished_points_and_ends_as_an_uninterrupted_one() {
    let straight = scratch("straight");
    let o = Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(sweep_args(&straight))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(finished_points(&straight).len(), 6);

    let dir = scratch("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(sweep_args(&dir))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill as soon as the first point has finished.
    let start = Instant::now();
    while finished_points(&dir).is_empty() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = finished_points(&dir);
    assert!(
        !kept.is_empty() && kept.len() < 6,
        "{} points finished before the kill",
        kept.len()
    );
    for (summary, _) in &kept {
        let text = std::fs::read_to_string(summary).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).expect("a complete summary");
    }

    let o = Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(sweep_args(&dir))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The points finished before the kill were kept, not run again.
    let after = finished_points(&dir);
    for (summary, modified) in &kept {
        let now = after
            .iter()
            .find(|(s, _)| s == summary)
            .expect("still there")
            .1;
        assert_eq!(now, *modified, "{} was rewritten", summary.display());
    }
    assert_eq!(after.len(), 6);
    assert_eq!(
        std::fs::read(dir.join("sweep.json")).unwrap(),
        std::fs::read(straight.join("sweep.json")).unwrap(),
        "the resumed sweep's results differ from the uninterrupted one's"
    );
    // results.csv equal too, but for the wall time; and every point's kept frames (which a
    // continued point appends to) read back as the uninterrupted point's.
    assert_eq!(
        common::results_physics(&dir),
        common::results_physics(&straight)
    );
    for (summary, _) in &after {
        let point = summary.parent().unwrap();
        let name = point.file_name().unwrap();
        let frames = |d: &Path| {
            swirl::io::frames::parse_frames(&std::fs::read_to_string(d.join("frames.txt")).unwrap())
        };
        let resumed = frames(point);
        assert!(!resumed.is_empty());
        assert_eq!(
            resumed,
            frames(&straight.join("points").join(name)),
            "{name:?}: frames differ"
        );
    }
}

#[test]
fn sweep_rejects_bad_points_before_running_any() {
    let out = scratch("bad");
    for (args, words) in [
        (vec!["sweep", "--vary", "A", "--out"], "expected KEY=V1,V2"),
        (vec!["sweep", "--vary", "A=3,-1", "--out"], "point A=-1"),
        (vec!["sweep", "--vary", "Q=1,2", "--out"], "unknown key"),
    ] {
        let mut args: Vec<&str> = args;
        args.push(out.to_str().unwrap());
        let o = Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(words),
            "{args:?}: {err}"
        );
        assert!(!out.join("points").exists(), "{args:?} ran points");
    }
}
