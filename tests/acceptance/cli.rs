//! The `swirl` command as a user runs it: outputs written, errors reported without panics.

use std::path::PathBuf;

use crate::common;
use common::swirl;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swirl-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_writes_summary_series_snapshots_and_config() {
    let out = scratch("run");
    let o = swirl(&[
        "run",
        "--set",
        "P=10",
        "--cycles",
        "2",
        "--set",
        "output.snapshot_cycles=[1]",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "summary.json",
        "timeseries.csv",
        "config.toml",
        "snapshot-cycle-0001.xyz",
        "snapshot-cycle-0001.png",
        "snapshot-cycle-0002.xyz",
        "snapshot-cycle-0002.png",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["cycles"], 2);
    assert_eq!(summary["checksum"].as_str().unwrap().len(), 64);
    // 20 samples per cycle plus the initial one, plus the header.
    let rows = std::fs::read_to_string(out.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 1 + 2 * 20);
    // The written configuration runs again, from the written snapshot.
    let again = scratch("again");
    let o = swirl(&[
        "run",
        "--config",
        out.join("config.toml").to_str().unwrap(),
        "--init",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
        "--cycles",
        "1",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let analyzed = swirl(&[
        "analyze",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
    ]);
    assert!(analyzed.status.success());
    assert_eq!(
        String::from_utf8_lossy(&analyzed.stdout).lines().count(),
        251
    );
    let _ = std::fs::remove_dir_all(out);
    let _ = std::fs::remove_dir_all(again);
}

#[test]
fn bad_input_is_a_clear_error_not_a_panic() {
    for (args, expect) in [
        (
            vec!["run", "--set", "drive.perod=3"],
            "did you mean `drive.period`",
        ),
        (vec!["run", "--set", "A=fast"], "drive.amplitude"),
        (
            vec!["run", "--init", "/no/such/file.xyz"],
            "/no/such/file.xyz",
        ),
        (vec!["analyze", "/no/such/file.xyz"], "/no/such/file.xyz"),
        (vec!["run", "--set", "N=600"], "above 0.547"),
    ] {
        let o = swirl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(expect) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn collide_prints_the_engine_next_to_the_reference_as_json() {
    let out = swirl(&[
        "collide", "--law", "hertz", "--wall", "--speed", "1", "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let measured = v["measured"]["normal_restitution"].as_f64().unwrap();
    let reference = v["reference_ode"]["normal_restitution"].as_f64().unwrap();
    // docs/VALIDATION.md §3: wall e(v = 1) = 0.9827956 unclamped; engine within 2e-4.
    assert!((reference - 0.9827956).abs() < 5e-8, "{reference}");
    assert!((measured - reference).abs() < 2e-4, "{measured}");
}

#[test]
fn collide_rejects_bad_input_with_a_message() {
    for args in [
        vec!["collide", "--speed", "0"],
        vec!["collide", "--speed", "1", "--angle", "95"],
        vec!["collide", "--speed", "1", "--set", "wall.frction=1"],
    ] {
        let out = swirl(&args);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("swirl: error:"), "{args:?}: {err}");
    }
}

#[test]
fn validate_writes_a_report_with_every_case() {
    let dir = scratch("validate");
    let out = swirl(&["validate", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for id in ["01-linear-pair", "05-oblique-wall", "12-golden"] {
        assert!(md.contains(id), "{id}");
    }
    assert!(!md.contains("FAIL"));
    assert!(dir.join("oblique-synchronized.svg").exists());
}

#[test]
fn bench_prints_speed_contacts_and_the_stage_split_as_json() {
    let data = scratch("bench").with_extension("data");
    let o = swirl(&[
        "bench",
        "--steps",
        "2000",
        "--json",
        "--lammps-data",
        data.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["disks"], 250);
    assert_eq!(v["steps"], 2000);
    for key in [
        "ns_per_particle_step",
        "steps_per_second",
        "mean_contacts_per_disk",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0),
            "{key}"
        );
    }
    let split = &v["split_ns_per_particle_step"];
    for key in [
        "neighbor_search",
        "pair_forces",
        "wall_and_drive",
        "integration",
    ] {
        assert!(split[key].as_f64().is_some_and(|x| x > 0.0), "{key}");
    }
    // The LAMMPS data file holds every disk and its velocity.
    let text = std::fs::read_to_string(&data).unwrap();
    assert!(text.contains("250 atoms") && text.contains("Velocities"));
    let _ = std::fs::remove_file(data);
}

#[test]
fn bench_sweep_gives_the_same_results_on_one_and_two_threads() {
    let o = swirl(&[
        "bench",
        "--sweep",
        "3",
        "--threads",
        "2",
        "--steps",
        "500",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["same_results"], true);
    assert_eq!(v["points"], 3);
}

#[test]
fn bench_rejects_bad_input_with_a_message() {
    for (args, expected) in [
        (
            vec!["bench", "--scenario", "sandpile"],
            "unknown scenario 'sandpile'",
        ),
        (
            vec!["bench", "--scenario", "clustered", "--set", "A=3"],
            "fixes its own configuration",
        ),
        (vec!["bench", "--sweep", "0"], "at least one state point"),
        (vec!["bench", "--set", "N=100000"], "initial state"),
    ] {
        let o = swirl(&args);
        assert!(!o.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn bench_starts_from_the_disks_of_a_snapshot() {
    let out = scratch("bench-init");
    let o = swirl(&[
        "run",
        "--set",
        "P=10",
        "--cycles",
        "1",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let snapshot = out.join("snapshot-cycle-0001.xyz");
    let o = swirl(&[
        "bench",
        "--init",
        snapshot.to_str().unwrap(),
        "--set",
        "P=10",
        "--steps",
        "200",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["disks"], 250);
    assert_eq!(v["system"], snapshot.to_str().unwrap());
    let _ = std::fs::remove_dir_all(out);
}
