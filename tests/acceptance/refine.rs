//! `swirl sweep --refine`: the refinement places a known contour of a synthetic field to
//! its stated resolution in fewer points than the full grid, plans the same points whatever
//! order the results come in, and refuses what it cannot refine; on tiny runs, shards and a
//! restart plan and run the same points as one uninterrupted refinement.

use std::path::{Path, PathBuf};
use swirl::study::refine::{self, Lattice, RefineSpec, Sample};

/// The dry map's coarse grid and resolution: P = 10 … 140, A = 1 … 12 (the paper's grid),
/// every second value of each.
fn dry_map_lattice() -> (RefineSpec, Lattice) {
    let spec = RefineSpec {
        quantity: "f_ordered".into(),
        level: 0.25,
        resolution: [("A".to_string(), 1.0), ("P".to_string(), 10.0)].into(),
        error: [("A".to_string(), 0.5), ("P".to_string(), 5.0)].into(),
        max_seeds: 3,
    };
    let lattice = Lattice {
        keys: vec!["A".into(), "P".into()],
        coarse: vec![
            vec![1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 12.0],
            vec![10.0, 30.0, 50.0, 70.0, 90.0, 110.0, 130.0, 140.0],
        ],
    };
    (spec, lattice)
}

/// The synthetic contour: A*(P) = 2.13 + 0.0617 P (no grid value lies on it).
fn contour_a(p: f64) -> f64 {
    2.13 + 0.0617 * p
}

/// The field: 0.25 + 0.3 tanh((A*(P) − A)/2), rising in P and falling in A, so that every
/// line of the grid crosses 0.25 at most once; plus `noise` times a deterministic number in
/// [−1, 1] of the place and seed (a run's scatter).
fn field(a: f64, p: f64, seed: u64, noise: f64) -> f64 {
    let h = (seed as f64 * 12.9898 + p * 78.233 + a * 37.719).sin() * 43758.5453;
    0.25 + 0.3 * ((contour_a(p) - a) / 2.0).tanh() + noise * (2.0 * (h - h.floor()) - 1.0)
}

/// Run the refinement to its end on the field: every round's additions get their values;
/// `shuffle` hands the results to each round's planning in another order.
fn refine_field(noise: f64, shuffle: bool) -> (Vec<Sample>, usize) {
    let (spec, lattice) = dry_map_lattice();
    let mut samples: Vec<Sample> = Vec::new();
    for &a in &lattice.coarse[0] {
        for &p in &lattice.coarse[1] {
            samples.push(Sample {
                coords: vec![a, p],
                seed: 1,
                value: field(a, p, 1, noise),
            });
        }
    }
    for round in 1.. {
        assert!(round < 30, "the refinement did not converge in 30 rounds");
        let mut given = samples.clone();
        if shuffle {
            given.reverse();
            let n = given.len();
            given.rotate_left(round % n);
        }
        let additions = refine::next_round(&spec, &lattice, &[1], &given);
        if additions.is_empty() {
            return (samples, round);
        }
        for a in additions {
            assert!(
                !samples
                    .iter()
                    .any(|s| s.coords == a.coords && s.seed == a.seed),
                "round {round} adds a run that exists: {a:?}"
            );
            samples.push(Sample {
                value: field(a.coords[0], a.coords[1], a.seed, noise),
                coords: a.coords,
                seed: a.seed,
            });
        }
    }
    unreachable!()
}

#[test]
fn a_known_contour_is_placed_to_the_resolution_in_fewer_points_than_the_full_grid() {
    let (spec, lattice) = dry_map_lattice();
    let (samples, rounds) = refine_field(0.0, false);
    let crossings = refine::crossings(&spec, &lattice, &samples);
    // The lines the contour crosses inside the grid: rows A = 3, 5, 7, 9 (A = 1, 11 and 12
    // cross outside P = 10 … 140) and all eight columns.
    assert_eq!(crossings.len(), 4 + 8, "{crossings:#?}");
    for c in &crossings {
        let key = &lattice.keys[c.axis];
        assert!(c.width() <= spec.resolution[key], "{c:?}");
        // The field is monotonic along every line and exact (no noise), so the true crossing
        // lies between the bracket's ends: the resolution bounds the placement.
        let (lo, hi) = (c.lower.coords[c.axis], c.upper.coords[c.axis]);
        let truth = if c.axis == 0 {
            contour_a(c.lower.coords[1])
        } else {
            (c.lower.coords[0] - 2.13) / 0.0617
        };
        assert!(lo < truth && truth < hi, "{c:?}: the contour is at {truth}");
        assert!((c.position - truth).abs() < c.width(), "{c:?}");
        // Identical seeds scatter by nothing: resolved with two.
        assert_eq!(c.error, Some(0.0), "{c:?}");
    }
    let places = refine::sites(&samples).len();
    let full = refine::full_grid_places(&spec, &lattice).len();
    assert_eq!(full, 12 * 14);
    assert!(places < full, "{places} places against {full}");
    assert!(rounds <= 6, "{rounds} rounds");
}

#[test]
fn scattered_runs_get_seeds_until_the_crossing_is_known_to_the_error() {
    let (spec, lattice) = dry_map_lattice();
    let (samples, _) = refine_field(0.02, false);
    let sites = refine::sites(&samples);
    for c in refine::crossings(&spec, &lattice, &samples) {
        let key = &lattice.keys[c.axis];
        assert!(c.width() <= spec.resolution[key], "{c:?}");
        let at_most_seeds =
            c.lower.seeds.len() == spec.max_seeds && c.upper.seeds.len() == spec.max_seeds;
        assert!(
            c.error.is_some_and(|e| e <= spec.error[key]) || at_most_seeds,
            "{c:?}"
        );
    }
    assert!(sites.iter().all(|s| s.seeds.len() <= spec.max_seeds));
    assert!(
        sites.iter().any(|s| s.seeds.len() == 3),
        "a scatter of ±0.02 should call for a third seed somewhere"
    );
    let full = refine::full_grid_places(&spec, &lattice).len();
    assert!(
        samples.len() < full,
        "{} runs against {full} for the full grid with one seed",
        samples.len()
    );
}

#[test]
fn the_plan_does_not_depend_on_the_order_results_arrive_in() {
    for noise in [0.0, 0.02] {
        let (straight, rounds) = refine_field(noise, false);
        let (shuffled, shuffled_rounds) = refine_field(noise, true);
        assert_eq!(rounds, shuffled_rounds);
        assert_eq!(straight, shuffled, "noise {noise}");
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swirl-refine-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const TINY: &str = r#"
title = "Tiny refinement"
seeds = [1]
[set]
N = 200
P = 4
gamma_b = 0.1
[[vary]]
key = "A"
values = [2, 3, 4, 5, 6]
coarse = [2, 6]
[quick]
cycles = 2
average_fraction = 0.5
"#;

/// A tiny sweep file (200 disks, two cycles of P = 4: a second a point; not physics) whose
/// contour lies between A = 2 and A = 6, at the mean of the two
/// coarse points' f_ordered: its coarse round is run first (as a shard, which runs one round
/// and stops) under a placeholder level, so that the refinement has something to bisect.
fn tiny_refine_file(dir: &Path) -> PathBuf {
    let file = dir.join("tiny.toml");
    let section = |level: f64| {
        format!(
            "{TINY}[refine]\nquantity = \"f_ordered\"\nlevel = {level}\nresolution = {{ A = 1 }}\n\
             error = {{ A = 0.25 }}\nmax_seeds = 3\n"
        )
    };
    std::fs::write(&file, section(0.5)).unwrap();
    let probe = dir.join("probe");
    let o = crate::common::swirl(&refine_args(
        file.to_str().unwrap(),
        probe.to_str().unwrap(),
        &["--shard", "1/1"],
    ));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(probe.join("results-shard-1-of-1.csv")).unwrap();
    let rows = swirl::study::parse_results(&text, "probe").unwrap();
    let ordered: Vec<f64> = rows.iter().map(|r| r.f_hex + r.f_sq).collect();
    assert_eq!(ordered.len(), 2);
    assert!(
        ordered[0] != ordered[1],
        "the two coarse points read the same ordered fraction: nothing to straddle"
    );
    std::fs::write(&file, section(0.5 * (ordered[0] + ordered[1]))).unwrap();
    file
}

fn refine_args<'a>(file: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "sweep",
        file,
        "--refine",
        "--fidelity",
        "quick",
        "--jobs",
        "1",
        "--out",
        out,
    ];
    v.extend_from_slice(extra);
    v
}

#[test]
fn shards_and_a_restart_refine_like_one_uninterrupted_run() {
    let dir = scratch("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let file = tiny_refine_file(&dir);
    let file = file.to_str().unwrap();
    let whole = dir.join("whole");
    let o = crate::common::swirl(&refine_args(file, whole.to_str().unwrap(), &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("converged"), "{stdout}");
    let plan = std::fs::read_to_string(whole.join("plan.json")).unwrap();
    let md = std::fs::read_to_string(whole.join("refinement.md")).unwrap();
    assert!(md.contains("## Round 1"), "{md}");
    assert!(md.contains("bisect"), "{md}");
    let rows = crate::common::results_physics(&whole);
    assert!(rows.len() > 2, "the refinement added no point");
    // A restart plans the same rounds and runs nothing.
    let o = crate::common::swirl(&refine_args(file, whole.to_str().unwrap(), &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("finished "),
        "a restart ran a point again: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(whole.join("plan.json")).unwrap(),
        plan
    );
    assert_eq!(crate::common::results_physics(&whole), rows);

    // Two shards, each command one round's slice, until both report the refinement done.
    let sharded = dir.join("sharded");
    let out = sharded.to_str().unwrap();
    for round in 0..20 {
        for k in ["1/2", "2/2"] {
            let o = crate::common::swirl(&refine_args(file, out, &["--shard", k]));
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            // refinement.md says whether the round's points have all finished: the coarse
            // round (two points, one a shard) not after its first shard, and after its second.
            if round == 0 {
                let md = std::fs::read_to_string(sharded.join("refinement.md")).unwrap();
                let status = if k == "1/2" {
                    "Round 0 is planned and not yet finished"
                } else {
                    "Round 0 is finished; the next round is planned"
                };
                assert!(md.contains(status), "{md}");
            }
        }
        let o = crate::common::swirl(&refine_args(file, out, &["--estimate"]));
        if String::from_utf8_lossy(&o.stdout).contains("converged") {
            break;
        }
    }
    assert_eq!(
        std::fs::read_to_string(sharded.join("plan.json")).unwrap(),
        plan
    );
    let o = crate::common::swirl(&["merge", out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(crate::common::results_physics(&sharded), rows);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn refused_refinements_name_what_is_wrong() {
    let dir = scratch("refused");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "[refine]\nquantity = \"f_tri\"\nlevel = 0.25\nresolution = { A = 1 }\nerror = { A = 0.5 }\n",
            "f_tri",
        ),
        (
            "[refine]\nquantity = \"f_hex\"\nlevel = 1.5\nresolution = { A = 1 }\nerror = { A = 0.5 }\n",
            "level = 1.5",
        ),
        (
            "[refine]\nquantity = \"f_hex\"\nlevel = 0.6\nresolution = { P = 1 }\nerror = { A = 0.5 }\n",
            "resolution",
        ),
        ("", "[refine]"),
    ];
    for (i, (section, expected)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad-{i}.toml"));
        std::fs::write(&file, format!("{TINY}{section}")).unwrap();
        let out = dir.join(format!("out-{i}"));
        let o = crate::common::swirl(&refine_args(
            file.to_str().unwrap(),
            out.to_str().unwrap(),
            &[],
        ));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(expected),
            "{section}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.join("points").exists(), "{section}: a point ran");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `swirl sensitivity --regions` on a tiny map (200 disks, two cycles; not physics): while
/// its coarse round is half run, the table judges nothing and says how far it has come; once
/// its refinement has converged, it gives the library's verdicts on the points' own results;
/// a folder that is not a refined map, or two maps of one kind, are refused by name.
#[test]
fn regions_read_a_refined_map_under_every_rule() {
    use swirl::study::regions::{hexagonal_region, places, Run};
    let dir = scratch("regions");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("map.toml");
    std::fs::write(
        &file,
        "title = \"Tiny map\"\nseeds = [1]\n[set]\nN = 200\ngamma_b = 0.1\n\
         [[vary]]\nkey = \"A\"\nvalues = [2, 4, 6]\ncoarse = [2, 6]\n\
         [[vary]]\nkey = \"P\"\nvalues = [4, 6, 8]\ncoarse = [4, 8]\n\
         [quick]\ncycles = 2\naverage_fraction = 0.5\n\
         [refine]\nquantity = \"f_ordered\"\nlevel = 0.25\nresolution = { A = 2, P = 2 }\n\
         error = { A = 1, P = 1 }\nmax_seeds = 2\n\
         [plot]\nkind = \"diagram\"\nx = \"P\"\ny = \"A\"\nquantities = [\"f_hex\"]\n\
         ordered_contour = 0.25\n",
    )
    .unwrap();
    let map = dir.join("tiny-map");
    // Whether the map's figure says that it is unfinished.
    let drawn_unfinished = || {
        let o = crate::common::swirl(&["plot", map.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let svg = std::fs::read_to_string(map.join("f_hex.svg")).unwrap();
        svg.contains("Unfinished map: its refinement's round 0 (the coarse grid) has 2 of")
    };
    let out = map.to_str().unwrap();
    let regions = || {
        let o = crate::common::swirl(&[
            "sensitivity",
            out,
            "--readings",
            "coordination",
            "--regions",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    // Half the coarse round (shard 1 of 2: two of its four runs), merged as far as it goes.
    let o = crate::common::swirl(&refine_args(
        file.to_str().unwrap(),
        out,
        &["--shard", "1/2"],
    ));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = crate::common::swirl(&["merge", out]);
    let table = regions();
    assert!(
        table.contains(
            "**Pending**: the dry map (tiny-map) is unfinished: its refinement's round 0 (the \
             coarse grid) has 2 of its 4 runs."
        ),
        "{table}"
    );
    let row = table
        .lines()
        .find(|l| l.starts_with("| coordination"))
        .unwrap_or_else(|| panic!("no verdict row in {table}"));
    assert_eq!(row.matches("| pending").count(), 5, "{row}");
    assert!(
        table.contains("### The places of the dry map (tiny-map) so far under coordination"),
        "{table}"
    );
    assert!(drawn_unfinished());
    // The whole refinement, to its end.
    let o = crate::common::swirl(&refine_args(file.to_str().unwrap(), out, &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("the refinement converged"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let table = regions();
    assert!(table.contains("## The regions of the maps"), "{table}");
    assert!(
        !table.contains("Pending") && !table.contains("| pending"),
        "{table}"
    );
    assert!(
        table.contains("### Extents of the dry map (tiny-map)"),
        "{table}"
    );
    assert!(table.contains("no wet map"), "{table}");
    assert!(!drawn_unfinished());
    // The grid of places, one row per A the map has.
    let text = std::fs::read_to_string(map.join("results.csv")).unwrap();
    let rows = swirl::study::parse_results(&text, "tiny-map").unwrap();
    let grid = table
        .split("### The places of the dry map (tiny-map) under coordination")
        .nth(1)
        .unwrap_or_else(|| panic!("no grid of places in {table}"));
    let mut amplitudes: Vec<String> = rows
        .iter()
        .map(|r| format!("| {} |", r.amplitude))
        .collect();
    amplitudes.sort();
    amplitudes.dedup();
    for a in &amplitudes {
        assert_eq!(
            grid.lines().filter(|l| l.starts_with(a.as_str())).count(),
            1,
            "{a}: {grid}"
        );
    }
    // Claim 7's counts and largest f_hex, from the results under the default (coordination)
    // reading, which is the reading results.csv holds.
    // Two cycles order none of the runs, so no neighbours straddle the level: the coarse
    // round was the whole refinement.
    assert_eq!(rows.len(), 4, "{text}");
    let runs: Vec<Run> = rows
        .iter()
        .map(|r| Run {
            period: r.period,
            amplitude: r.amplitude,
            seed: r.seed,
            f_hex: r.f_hex,
            f_sq: r.f_sq,
        })
        .collect();
    let h = hexagonal_region(&places(&runs), 0.25);
    let top = h.largest.unwrap();
    let cell = format!(
        "{}: {}/{}/{}; {:.3} at P = {}, A = {}",
        h.verdict.words(),
        h.counts[0],
        h.counts[1],
        h.counts[2],
        top.f_hex,
        top.period,
        top.amplitude
    );
    assert!(table.contains(&cell), "{cell} in {table}");

    // Two dry maps, and a folder without a [refine] section, are refused by name.
    let refused = |dirs: &[&str], why: &str| {
        let mut args = vec!["sensitivity"];
        args.extend_from_slice(dirs);
        args.extend_from_slice(&["--readings", "coordination", "--regions"]);
        let o = crate::common::swirl(&args);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(why), "{err}");
    };
    refused(&[out, out], "one dry map and one wet map");
    let toml = std::fs::read_to_string(map.join("sweep.toml")).unwrap();
    let cut = toml
        .find("[refine]")
        .expect("the folder keeps its sweep file");
    std::fs::write(map.join("sweep.toml"), &toml[..cut]).unwrap();
    refused(&[out], "no [refine] section");
    let _ = std::fs::remove_dir_all(&dir);
}
