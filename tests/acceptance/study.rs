//! Studies end to end on tiny points: a sweep file, its shards and their merge, the Slurm
//! job-array script, the figures and the classification sensitivity.

use crate::common;

use common::{results_physics as rows, swirl};
use std::path::PathBuf;
use std::process::{Command, Output};
use swirl::study::parse_results;

const TINY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tiny-sweep.toml");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swirl-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A refused command: exit 1 for bad input, 2 for a command line clap cannot parse.
fn failed(o: &Output) -> String {
    assert!(matches!(o.status.code(), Some(1 | 2)), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A copy of a folder tree.
fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

fn local_sweep(name: &str) -> PathBuf {
    let dir = scratch(name);
    let d = dir.to_str().unwrap();
    ok(&swirl(&["sweep", TINY, "--fidelity", "quick", "--out", d]));
    dir
}

#[test]
fn shards_merged_equal_the_local_sweep() {
    let local = local_sweep("local");
    let local_rows = rows(&local);
    assert_eq!(local_rows.len(), 6);
    assert_eq!(local_rows[0].point, "A=2_seed=1");
    assert!(local_rows
        .iter()
        .all(|r| r.fidelity == "quick" && r.cycles == 2));

    let sharded = scratch("sharded");
    let d = sharded.to_str().unwrap();
    for k in ["1/3", "2/3", "3/3"] {
        ok(&swirl(&[
            "sweep",
            TINY,
            "--fidelity",
            "quick",
            "--shard",
            k,
            "--jobs",
            "1",
            "--out",
            d,
        ]));
    }
    assert!(!sharded.join("results.csv").exists());
    let shard_one = std::fs::read_to_string(sharded.join("results-shard-1-of-3.csv")).unwrap();
    // Shard 1 of 3 holds points 0 and 3.
    let indices: Vec<usize> = parse_results(&shard_one, "s")
        .unwrap()
        .iter()
        .map(|r| r.index)
        .collect();
    assert_eq!(indices, vec![0, 3]);
    let out = ok(&swirl(&["merge", d]));
    assert!(out.contains("merged 6 of 6 points"), "{out}");
    assert_eq!(rows(&sharded), local_rows);
}

#[test]
fn the_estimate_writes_nothing_and_takes_off_what_is_finished() {
    let dir = scratch("estimate");
    let d = dir.to_str().unwrap();
    let before = ok(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--estimate",
        "--out",
        d,
    ]));
    assert!(!dir.exists(), "an estimate creates no folder");
    let total = |text: &str, after: &str| -> f64 {
        let rest = &text[text.find(after).unwrap_or_else(|| panic!("{text}")) + after.len()..];
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    assert!(before.contains("6 of 6 points"), "{before}");
    let whole = total(&before, "fidelity, ");
    assert!(whole > 0.0);
    assert_eq!(total(&before, "wet), "), whole, "nothing has run yet");
    ok(&swirl(&["sweep", TINY, "--fidelity", "quick", "--out", d]));
    let after = ok(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--estimate",
        "--out",
        d,
    ]));
    assert_eq!(total(&after, "fidelity, "), whole);
    assert_eq!(total(&after, "wet), "), 0.0, "{after}");
}

#[test]
fn merge_names_missing_points_and_refuses_another_sweep() {
    let partial = scratch("partial");
    let d = partial.to_str().unwrap();
    ok(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--shard",
        "2/3",
        "--out",
        d,
    ]));
    let err = failed(&swirl(&["merge", d]));
    assert!(err.contains("4 point(s) have no results yet"), "{err}");
    assert!(err.contains("A=2_seed=1"), "{err}");
    // What there is was still merged.
    assert_eq!(rows(&partial).len(), 2);

    // The same folder cannot take the sweep at another fidelity.
    let err = failed(&swirl(&["sweep", TINY, "--fidelity", "paper", "--out", d]));
    assert!(err.contains("holds another sweep"), "{err}");

    let other = scratch("other");
    let o = other.to_str().unwrap();
    ok(&swirl(&[
        "sweep", "--set", "N=30", "--set", "P=5", "--cycles", "1", "--vary", "A=1", "--out", o,
    ]));
    let err = failed(&swirl(&["merge", d, o]));
    assert!(err.contains("hold different sweeps"), "{err}");
}

/// The job-array script run task by task, as Slurm would run it, gives the local results.
#[test]
fn the_slurm_script_runs_one_shard_per_array_task() {
    let local = local_sweep("slurm-local");
    let dir = scratch("slurm");
    let d = dir.to_str().unwrap();
    let out = ok(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--slurm",
        "2",
        "--slurm-cpus",
        "1",
        "--slurm-time",
        "00:10:00",
        "--out",
        d,
    ]));
    assert!(out.contains("sbatch"), "{out}");
    let script = std::fs::read_to_string(dir.join("sweep.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=1-2",
        "#SBATCH --cpus-per-task=1",
        "#SBATCH --time=00:10:00",
        "--shard \"${SLURM_ARRAY_TASK_ID}/2\"",
        "--fidelity=quick",
    ] {
        assert!(script.contains(line), "{line} missing from\n{script}");
    }
    assert!(!dir.join("points").exists(), "--slurm must not run points");
    for task in ["1", "2"] {
        let o = Command::new("bash")
            .arg(dir.join("sweep.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", task)
            .env("SLURM_CPUS_PER_TASK", "1")
            .output()
            .unwrap();
        ok(&o);
    }
    ok(&swirl(&["merge", d]));
    assert_eq!(rows(&dir), rows(&local));
}

#[test]
fn plot_draws_every_quantity_from_the_results_alone() {
    let dir = local_sweep("plot");
    let d = dir.to_str().unwrap();
    // The figures come from results.csv: the point folders are not needed.
    std::fs::remove_dir_all(dir.join("points")).unwrap();
    let out = ok(&swirl(&["plot", d]));
    for name in ["f_hex.svg", "f_sq.svg"] {
        assert!(out.contains(name), "{out}");
        let svg = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(svg.starts_with("<svg"), "{name}");
        assert!(
            svg.contains("quick fidelity: 2 cycles, mean over the last 1"),
            "{name}"
        );
        // Three amplitudes, each a mean of two seeds with an error bar.
        assert_eq!(svg.matches("<circle").count(), 3, "{name}");
        // The same figure as a picture, its curve in the SVG's colour.
        let png = std::fs::read(dir.join(name.replace(".svg", ".png"))).unwrap();
        let picture = tiny_skia::Pixmap::decode_png(&png).expect("a PNG");
        let colour = swirl::io::svg::colour(0);
        let ink = picture
            .pixels()
            .iter()
            .filter(|p| format!("#{:02x}{:02x}{:02x}", p.red(), p.green(), p.blue()) == colour)
            .count();
        assert!(ink > 50, "{name}: {ink} pixels of the curve's colour");
    }
    let empty = scratch("plot-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let err = failed(&swirl(&["plot", empty.to_str().unwrap()]));
    assert!(err.contains("sweep.toml"), "{err}");
}

#[test]
fn sensitivity_reclassifies_the_kept_frames() {
    let dir = local_sweep("sensitivity");
    let d = dir.to_str().unwrap();
    let report = scratch("sensitivity-report");
    let out = ok(&swirl(&[
        "sensitivity",
        d,
        "--cutoffs",
        "1.2,1.4",
        "--windows",
        "0.03,0.07",
        "--min-neighbors",
        "3",
        "--hexagonal-min-neighbors",
        "6",
        "--square-exactly-four",
        "true",
        "--out",
        report.to_str().unwrap(),
    ]));
    assert!(out.contains("# Classification sensitivity"), "{out}");
    let csv = std::fs::read_to_string(report.join("points.csv")).unwrap();
    // Six points under four classifiers, and a header.
    assert_eq!(csv.lines().count(), 1 + 6 * 4);
    // The default classifier on the kept frames gives the run's own f_hex (frames keep
    // positions to 1e-6 σ, far below any q6 window).
    let results = rows(&dir);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[9] == "1.2" && f[10] == "0.03" {
            let row = results.iter().find(|r| r.point == f[1]).unwrap();
            let f_hex: f64 = f[15].parse().unwrap();
            assert!((f_hex - row.f_hex).abs() < 1e-12, "{line} vs {}", row.f_hex);
            // So does the block error, the standard error of the per-cycle means.
            let se: Option<f64> = f[16].parse().ok();
            match (se, row.f_hex_se) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-12, "{line} vs {b}"),
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "{line}"),
            }
        }
    }
    // The seeds pooled: one row per state point and classifier.
    let states = std::fs::read_to_string(report.join("states.csv")).unwrap();
    let state_names: std::collections::BTreeSet<String> = results
        .iter()
        .map(swirl::study::plot::state_point)
        .collect();
    assert_eq!(
        states.lines().count(),
        1 + state_names.len() * 4,
        "{states}"
    );
    let err = failed(&swirl(&["sensitivity", d, "--windows", "0"]));
    assert!(err.contains("window 0"), "{err}");
}

/// `--maxima A:N` places each curve's maximum from the seeds pooled per point: under the
/// default rule the same set as the library's rule applied to the sweep's own results.
#[test]
fn sensitivity_places_the_maximum_of_each_curve() {
    use swirl::study::maxima::{maximum_set, Level};
    let dir = local_sweep("maxima");
    let d = dir.to_str().unwrap();
    let out = ok(&swirl(&[
        "sensitivity",
        d,
        "--readings",
        "coordination",
        "--maxima",
        "A:N",
    ]));
    assert!(
        out.contains("## The maximum of f_hex against A, one curve per N"),
        "{out}"
    );
    let results = rows(&dir);
    let mut by_a: std::collections::BTreeMap<i64, Vec<f64>> = Default::default();
    for r in &results {
        by_a.entry((r.get("A").unwrap() * 1e6) as i64)
            .or_default()
            .push(r.f_hex);
    }
    let curve: Vec<Level> = by_a
        .iter()
        .map(|(a, v)| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            let sd = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
            Level {
                x: *a as f64 / 1e6,
                mean: m,
                error: sd / (v.len() as f64).sqrt(),
            }
        })
        .collect();
    let set: Vec<String> = maximum_set(&curve).iter().map(|a| a.to_string()).collect();
    let n = results[0].get("N").unwrap();
    assert!(
        out.contains(&format!("{n}: {{{}}};", set.join(", "))),
        "{set:?} in {out}"
    );
    let err = failed(&swirl(&[
        "sensitivity",
        d,
        "--readings",
        "all",
        "--maxima",
        "A",
    ]));
    assert!(err.contains("X:SERIES"), "{err}");
}

/// Every finished sweep point keeps an order record; without its frames the record gives
/// every named reading exactly as the frames did, and a fresh checkout (records, no frames)
/// can still be read under a new rule, by `swirl sensitivity` and by a sweep with a new
/// `[order]`.
#[test]
fn order_records_read_every_reading_like_the_frames() {
    let dir = local_sweep("records");
    let d = dir.to_str().unwrap();
    let points: Vec<PathBuf> = rows(&dir)
        .iter()
        .map(|r| dir.join("points").join(&r.point))
        .collect();
    for p in &points {
        let record = std::fs::metadata(p.join("order-record.bin")).unwrap();
        let frames = std::fs::metadata(p.join("frames.txt")).unwrap();
        assert!(record.len() * 4 < frames.len(), "{}", p.display());
    }
    let readings = |out: &str| {
        let report = scratch(out);
        ok(&swirl(&[
            "sensitivity",
            d,
            "--readings",
            "all",
            "--out",
            report.to_str().unwrap(),
        ]));
        std::fs::read_to_string(report.join("points.csv")).unwrap()
    };
    let from_frames = readings("records-frames");
    assert_eq!(from_frames.lines().count(), 1 + 6 * 5);
    for p in &points {
        std::fs::remove_file(p.join("frames.txt")).unwrap();
    }
    assert_eq!(readings("records-only"), from_frames, "bit for bit");
    // `swirl analyze` reads a record disk by disk: the disks' shares of the samples average to
    // the run's f_hex and f_sq, and their time averages give the time-averaged reading's
    // fractions, as `swirl sensitivity` gives them.
    let time_averaged = |point: &str, column: usize| -> f64 {
        from_frames
            .lines()
            .find(|l| l.contains(&format!(",{point},")) && l.contains(",time-averaged,"))
            .and_then(|l| l.split(',').nth(column))
            .and_then(|v| v.parse().ok())
            .unwrap()
    };
    for (p, r) in points.iter().zip(rows(&dir)) {
        let record = p.join("order-record.bin");
        let json = swirl(&["analyze", "--json", record.to_str().unwrap()]);
        assert!(
            json.status.success(),
            "{}",
            String::from_utf8_lossy(&json.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
        let per_disk = doc["per_disk"].as_array().unwrap();
        assert_eq!(per_disk.len(), r.disks);
        let share = |key: &str| {
            per_disk
                .iter()
                .map(|d| d[key].as_f64().unwrap())
                .sum::<f64>()
                / r.disks as f64
        };
        // The run averages per-cycle means, the shares all samples at once: the same sum
        // in another order, equal to rounding.
        assert!(
            (share("hexagonal_share") - r.f_hex).abs() < 1e-12,
            "{}",
            r.point
        );
        assert!(
            (share("square_share") - r.f_sq).abs() < 1e-12,
            "{}",
            r.point
        );
        let json = swirl(&[
            "analyze",
            "--json",
            "--reading",
            "time-averaged",
            record.to_str().unwrap(),
        ]);
        let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
        assert_eq!(
            doc["time_averaged_f_hex"].as_f64().unwrap(),
            time_averaged(&r.point, 15)
        );
        assert_eq!(
            doc["time_averaged_f_sq"].as_f64().unwrap(),
            time_averaged(&r.point, 17)
        );
    }
    let csv = swirl(&[
        "analyze",
        points[0].join("order-record.bin").to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.starts_with("# order record: "), "{text}");
    assert!(
        text.contains("\nid,samples_counted,mean_q6,mean_neighbors,hexagonal_share,square_share,time_averaged_class\n"),
        "{text}"
    );
    let err = failed(&swirl(&[
        "analyze",
        "--clusters",
        points[0].join("order-record.bin").to_str().unwrap(),
    ]));
    assert!(
        err.contains("order record") && err.contains("snapshot"),
        "{err}"
    );
    // Another cutoff needs the frames.
    let err = failed(&swirl(&["sensitivity", d, "--cutoffs", "1.3"]));
    assert!(err.contains("cutoff"), "{err}");
    // A point whose folder is not here (a committed sweep of which only some points are) is
    // skipped with its name, the others read.
    let gone = scratch("records-partial");
    copy_dir(&dir, &gone);
    std::fs::remove_dir_all(gone.join("points").join("A=2_seed=1")).unwrap();
    let out = swirl(&["sensitivity", gone.to_str().unwrap(), "--readings", "all"]);
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{log}");
    assert!(
        log.contains("skipping") && log.contains("A=2_seed=1"),
        "{log}"
    );
    // A sweep with another reading is reclassified from the records, not rerun; --reclassify
    // refuses what would have to run (another cutoff, which the records cannot give).
    let err = failed(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--reclassify",
        "--set",
        "order.cutoff=1.3",
        "--out",
        d,
    ]));
    assert!(
        err.contains("6 point(s)") && err.contains("A=2_seed=1"),
        "{err}"
    );
    let out = swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--reclassify",
        "--set",
        "order.scheme=nearest",
        "--out",
        d,
    ]);
    ok(&out);
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(log.matches("reclassified ").count(), 6, "{log}");
}

#[test]
fn bad_sweep_input_is_refused_before_anything_runs() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    for (text, expected) in [
        (
            "title = \"x\"\n[[vary]]\nkey = \"A\"\nvalue = [1]\n",
            "unknown field `value`",
        ),
        (
            "title = \"x\"\n[[vary]]\nkey = \"A\"\nvalues = []\n",
            "A: no values",
        ),
        (
            "title = \"x\"\n[set]\nA = 3\n[[vary]]\nkey = \"A\"\nvalues = [1]\n",
            "both in [set]",
        ),
        ("title = \"x\"\n[set]\nperiod = 3\n", "unknown key"),
        (
            "title = \"x\"\n[quick]\naverage_fraction = 2\n",
            "must lie in (0, 1]",
        ),
        ("[set]\nA = 3\n", "missing field `title`"),
    ] {
        std::fs::write(&file, text).unwrap();
        let err = failed(&swirl(&["sweep", file.to_str().unwrap(), "--out", o]));
        assert!(err.contains(expected), "{text}: {err}");
        assert!(!out.join("points").exists(), "{text}");
    }
    let err = failed(&swirl(&["sweep", TINY, "--set", "A=5", "--out", o]));
    assert!(err.contains("is varied by the sweep"), "{err}");
    let err = failed(&swirl(&["sweep", TINY, "--shard", "4/3", "--out", o]));
    assert!(err.contains("--shard 4/3"), "{err}");
    let err = failed(&swirl(&["sweep", TINY, "--fidelity", "fast", "--out", o]));
    assert!(err.contains("--fidelity fast"), "{err}");
}

/// A change of classification needs no new run: finished points are reclassified from
/// their kept frames and agree with points run with that classification from the start.
#[test]
fn a_new_classification_reclassifies_finished_points_from_their_frames() {
    let dir = local_sweep("reclassify");
    let d = dir.to_str().unwrap();
    let before = rows(&dir);
    let narrow = "order.window=0.02";
    let out = swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--set",
        narrow,
        "--out",
        d,
    ]);
    ok(&out);
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(log.matches("reclassified ").count(), 6, "{log}");
    let direct = scratch("reclassify-direct");
    let dd = direct.to_str().unwrap();
    ok(&swirl(&[
        "sweep",
        TINY,
        "--fidelity",
        "quick",
        "--set",
        narrow,
        "--out",
        dd,
    ]));
    let (re, fresh) = (rows(&dir), rows(&direct));
    for ((r, f), b) in re.iter().zip(&fresh).zip(&before) {
        assert_eq!(
            (r.checksum.as_str(), r.steps),
            (f.checksum.as_str(), f.steps)
        );
        assert_eq!(r.checksum, b.checksum, "the dynamics did not change");
        // Frames keep positions to 1e-6 σ: at most a disk whose q6 lies that close to a
        // window edge could flip, which moves a fraction by 1/(N × frames) = 1/(60 × 20).
        let flip = 1.0 / (60.0 * 20.0);
        assert!(
            (r.f_hex - f.f_hex).abs() <= flip,
            "{} vs {}",
            r.f_hex,
            f.f_hex
        );
        assert!((r.f_sq - f.f_sq).abs() <= flip, "{} vs {}", r.f_sq, f.f_sq);
    }
    let summary = std::fs::read_to_string(dir.join("points/A=2_seed=1/summary.json")).unwrap();
    assert!(summary.contains("\"classified_from_frames\": true"));
    assert!(summary.contains("\"window\": 0.02"));
}

/// Every sweep file of the paper (`validation/paper/*.toml`) parses, and every one of its points
/// at both fidelities is a valid configuration: a broken preset is found here, not hours into
/// a study.
#[test]
fn every_paper_sweep_file_plans_valid_points_at_both_fidelities() {
    use swirl::config::Config;
    use swirl::study::sweep_file::{Fidelity, SweepFile};
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/validation/paper");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 16, "{} sweep files", files.len());
    for path in &files {
        let origin = path.display().to_string();
        let file = SweepFile::parse(&std::fs::read_to_string(path).unwrap(), &origin).unwrap();
        for fidelity in [Fidelity::Quick, Fidelity::Paper] {
            let plan = file.plan(fidelity);
            assert!(!plan.points.is_empty(), "{origin}: no points");
            for point in &plan.points {
                let config = Config::default()
                    .with_overrides(&point.sets)
                    .unwrap_or_else(|e| panic!("{origin}, {}: {e}", point.name));
                config
                    .validate()
                    .unwrap_or_else(|e| panic!("{origin}, {}: {e}", point.name));
            }
        }
    }
}

/// A snapshot panel draws a row per point and seed, each at the figure's cycles, and a state
/// point run with several seeds says which seed each row is.
#[test]
fn a_snapshot_panel_labels_the_seeds_of_one_state_point() {
    let dir = scratch("snapshot-panel");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("panel.toml");
    std::fs::write(
        &file,
        "title = \"Tiny snapshot panel\"\nseeds = [1, 2]\npoints = [{ A = 2 }]\n\
         [set]\nN = 60\nP = 8\n\"output.snapshot_cycles\" = [1, 2]\n\
         [quick]\ncycles = 2\naverage_fraction = 0.5\n\
         [plot]\nkind = \"snapshots\"\ncycles = [1, 2]\n",
    )
    .unwrap();
    let out = dir.join("sweep");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    ok(&swirl(&["sweep", f, "--fidelity", "quick", "--out", o]));
    ok(&swirl(&["plot", o]));
    let svg = std::fs::read_to_string(out.join("snapshots.svg")).unwrap();
    // Two rows of two snapshots each.
    assert_eq!(svg.matches("<image").count(), 4);
    assert!(svg.contains("A = 2, seed 1") && svg.contains("A = 2, seed 2"));
    // A committed folder keeps the panel but not the points it was drawn from: redrawing it
    // says so, and leaves the figure there as it was.
    std::fs::remove_dir_all(out.join("points")).unwrap();
    let err = failed(&swirl(&["plot", o]));
    assert!(
        err.contains("not here") && err.contains("rerun the sweep"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("snapshots.svg")).unwrap(),
        svg
    );
    let _ = std::fs::remove_dir_all(dir);
}
