//! Validation cases 11 and 12: determinism and golden swirling runs (insta). Run in release
//! (`cargo test --release`) and in debug (`cargo test --test acceptance validation_golden::`, in CI): the
//! same snapshots must pass in both.

use swirl::validation::cases;
use swirl::validation::cases::golden::{golden_runs, golden_summary};

fn golden(name: &str) {
    let run = golden_runs()
        .into_iter()
        .find(|r| r.name == name)
        .expect("a golden run of that name");
    insta::assert_json_snapshot!(
        format!("golden_{}", name.replace('-', "_")),
        golden_summary(&run, &run.config)
    );
}

#[test]
fn golden_dry_250() {
    golden("dry-250");
}

#[test]
fn golden_wet_250() {
    golden("wet-250");
}

#[test]
fn golden_small_wet_7() {
    golden("small-wet-7");
}

#[test]
fn golden_dry_cluster() {
    golden("dry-cluster");
}

#[test]
fn golden_wet_cluster() {
    golden("wet-cluster");
}

#[test]
fn golden_wet_cluster_shaken() {
    golden("wet-cluster-shaken");
}

#[test]
fn case_11_determinism() {
    cases::determinism().assert_passed();
}
