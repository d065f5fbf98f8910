//! Scenario builders shared by the tests.
#![allow(dead_code)]

use swirl::config::Config;
use swirl::engine::state::{Disks, World};
use swirl::engine::step::Stepper;
use swirl::protocol::init::random_positions;
use swirl::Vec2;

/// A resting container (A = 0) without bottom drag, holding the given disks at rest.
pub fn still_container(config: &mut Config, positions: Vec<Vec2>) -> (World, Stepper) {
    config.drive.amplitude = 0.0;
    config.bottom.damping = 0.0;
    config.system.disks = positions.len();
    let disks = Disks::at_rest(positions, 1.0, 1.0);
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    (world, stepper)
}

/// The default state point from its random start, ready to step.
pub fn default_start(config: &Config) -> (World, Stepper) {
    let positions = random_positions(config).expect("the default state point can be placed");
    swirl::protocol::init::prepared_at_rest(config, positions)
}

/// Run the `swirl` binary of this build with `args`.
pub fn swirl(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(args)
        .output()
        .expect("the swirl binary runs")
}

/// The rows of a sweep folder's results.csv without the wall time: what must agree between
/// two sweeps of the same points, wherever they ran.
pub fn results_physics(dir: &std::path::Path) -> Vec<swirl::study::ResultRow> {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    swirl::study::parse_results(&text, "results.csv")
        .unwrap()
        .iter()
        .map(swirl::study::ResultRow::physics)
        .collect()
}

/// Say that a test skipped its check, and why, in the normal output of `cargo test` (written
/// to stderr directly: the test harness captures only the print macros, so an `eprintln!`
/// would show only for a failing test or with `--nocapture`).
pub fn skipped(what: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "\nnote: skipped {what}");
}
