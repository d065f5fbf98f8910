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
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains("without its bridges"),
        "a dry start warns of nothing: {err}"
    );
    // A wet start from a snapshot says what it loses and how to continue exactly.
    let wet = swirl(&[
        "run",
        "--config",
        out.join("config.toml").to_str().unwrap(),
        "--set",
        "wet=true",
        "--init",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
        "--cycles",
        "1",
        "--out",
        scratch("again-wet").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&wet.stderr);
    assert!(wet.status.success(), "{err}");
    assert!(
        err.contains("without its bridges") && err.contains("--resume"),
        "{err}"
    );
    // The clusters of the snapshot: one line per class after the header.
    let clusters = swirl(&[
        "analyze",
        "--clusters",
        "--reading",
        "q6-value",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
    ]);
    assert!(clusters.status.success());
    let text = String::from_utf8_lossy(&clusters.stdout);
    assert!(
        text.contains("class,disks,clusters,largest,sizes"),
        "{text}"
    );
    assert!(
        text.contains("\nhexagonal,") && text.contains("\nsquare,"),
        "{text}"
    );
    let analyzed = swirl(&[
        "analyze",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
    ]);
    assert!(analyzed.status.success());
    let table = String::from_utf8_lossy(&analyzed.stdout);
    // The fractions first (two comment lines), then the header and one row per disk.
    assert_eq!(table.lines().count(), 253);
    assert!(table.starts_with("# 250 disks: f_hex = "), "{table}");
    let json = swirl(&[
        "analyze",
        "--json",
        out.join("snapshot-cycle-0002.xyz").to_str().unwrap(),
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let rows = doc["per_disk"].as_array().unwrap();
    assert_eq!(rows.len(), 250);
    let hex = rows.iter().filter(|r| r["class"] == "hexagonal").count();
    assert_eq!(doc["f_hex"].as_f64().unwrap(), hex as f64 / 250.0);
    // The radial profile: every disk in one of the rings, the order fractions per ring
    // adding up to the whole snapshot's.
    let snapshot = out.join("snapshot-cycle-0002.xyz");
    let rings = radial_rings(&["--radial", "5", snapshot.to_str().unwrap()]);
    assert_eq!(rings.len(), 5);
    let disks: u64 = rings.iter().map(|r| r["disks"].as_u64().unwrap()).sum();
    assert_eq!(disks, 250);
    let hex_in_rings: f64 = rings
        .iter()
        .map(|r| r["f_hex"].as_f64().unwrap() * r["disks"].as_f64().unwrap())
        .sum();
    assert!((hex_in_rings - hex as f64).abs() < 1e-9);
    assert!(rings.iter().all(
        |r| r["mean_speed"].is_number() && r["non_rigid_speed"].is_number() || r["disks"] == 0
    ));
    let text = swirl(&["analyze", "--radial", "5", snapshot.to_str().unwrap()]);
    // Two comment lines, the header and one row per ring.
    assert_eq!(
        String::from_utf8_lossy(&text.stdout).lines().count(),
        2 + 1 + 5
    );
    // A plain XYZ file has no container: a clear error.
    let plain = out.join("plain.xyz");
    std::fs::write(&plain, "2\nplain\nX 0 0\nX 1 0\n").unwrap();
    let refused = swirl(&["analyze", "--radial", "3", plain.to_str().unwrap()]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("container"));
    // About the cluster it needs no container: both disks fall in the rings.
    let about = radial_rings(&[
        "--radial",
        "3",
        "--about",
        "cluster",
        plain.to_str().unwrap(),
    ]);
    let disks: u64 = about.iter().map(|r| r["disks"].as_u64().unwrap()).sum();
    assert_eq!(disks, 2);
    let _ = std::fs::remove_dir_all(out);
    let _ = std::fs::remove_dir_all(again);
}

/// The rings of `swirl analyze --json ARGS`, which must succeed.
fn radial_rings(args: &[&str]) -> Vec<serde_json::Value> {
    let o = swirl(&[&["analyze", "--json"], args].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    doc["radial"].as_array().unwrap().clone()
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
fn each_message_a_newcomer_met_says_what_is_wrong_and_how_to_say_it() {
    for (args, code, expect) in [
        // A misspelt leaf finds its dotted key and symbol, not the nearest short key.
        (
            vec!["run", "--set", "amplitud=7"],
            1,
            "did you mean `drive.amplitude` (symbol `A`)",
        ),
        (
            vec!["run", "--set", "gama_b=0.2"],
            1,
            "did you mean `gamma_b` (`bottom.damping`)",
        ),
        // A word for a number names the key and what it takes.
        (
            vec!["run", "--set", "A=abc"],
            1,
            "`drive.amplitude` takes a number (e.g. 9.5); `abc` is not one",
        ),
        (
            vec!["run", "--set", "wet=maybe"],
            1,
            "`capillary.wet` takes true or false",
        ),
        // --cycles 0 blames --cycles.
        (
            vec!["run", "--cycles", "0"],
            2,
            "'--cycles <CYCLES>': a run needs at least one drive cycle",
        ),
        (
            vec!["sweep", "--vary", "A=1", "--cycles", "0"],
            2,
            "a run needs at least one drive cycle",
        ),
        // Two arguments for --set.
        (
            vec!["run", "--set", "A", "9.5"],
            2,
            "--set takes KEY=VALUE as one argument, e.g. `--set A=9.5`",
        ),
        // Overlapping classification windows.
        (
            vec!["run", "--set", "order.window=2"],
            1,
            "order.window: is 2, so the hexagonal window around 0.7408 and the square window",
        ),
        // swirl plot on a path that does not exist, and on a folder that holds neither a
        // sweep made from a file nor a run.
        (
            vec!["plot", "/no/such/folder"],
            1,
            "/no/such/folder: no such folder",
        ),
        (
            vec!["plot", env!("CARGO_MANIFEST_DIR")],
            1,
            "neither a sweep folder (sweep.toml) nor a run folder (timeseries.csv)",
        ),
    ] {
        let o = swirl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
        assert!(
            err.contains(expect) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn plot_draws_a_run_folder_and_a_vary_sweep() {
    let dir = std::env::temp_dir().join(format!("swirl-plot-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = dir.join("run");
    let o = swirl(&[
        "run",
        "--set",
        "N=40",
        "--set",
        "P=20",
        "--cycles",
        "2",
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = swirl(&["plot", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in [
        "timeseries-order.svg",
        "timeseries-energy.svg",
        "timeseries-contacts.svg",
    ] {
        let svg = std::fs::read_to_string(run.join(name)).unwrap();
        assert!(
            svg.contains("<polyline") && svg.contains("N = 40, A = 7, P = 20"),
            "{name}"
        );
        let png = std::fs::read(run.join(name.replace(".svg", ".png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{name} as a picture");
    }
    let sweep = dir.join("vary");
    let o = swirl(&[
        "sweep",
        "--vary",
        "P=20",
        "--set",
        "N=40",
        "--cycles",
        "1",
        "--out",
        sweep.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Drawn by its varied key: f_hex and f_sq against P.
    let o = swirl(&["plot", sweep.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["f_hex.svg", "f_sq.svg"] {
        let svg = std::fs::read_to_string(sweep.join(name)).unwrap();
        assert!(svg.contains("P / t0"), "{name}: no P axis");
    }
    // The averaging window is shaded on the run's time series, and says where it is.
    let svg = std::fs::read_to_string(run.join("timeseries-order.svg")).unwrap();
    assert!(svg.contains("fill-opacity=\"0.15\""), "no shaded window");
    assert!(svg.contains("averaging window, t/P from "), "{svg}");
    std::fs::remove_dir_all(&dir).ok();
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
    let png = std::fs::read(dir.join("oblique-synchronized.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG", "the validation figure as a picture");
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
    assert!(
        v["lanes"]["within_reach"]
            .as_f64()
            .is_some_and(|x| x >= 0.0),
        "lanes: {}",
        v["lanes"]
    );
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
