//! Instruction counts (valgrind/callgrind through iai-callgrind) of the pair-force pass and
//! one full step on the five standard systems: exact and free of machine noise, so a
//! regression of a few percent shows on a shared machine.
//!
//! Run with `scripts/instruction-counts.sh`: it installs valgrind and the matching
//! `iai-callgrind-runner`, prepares the states natively (preparing the clustered and wet
//! states under valgrind would take most of an hour) and runs `cargo bench --bench
//! instructions`. iai-callgrind compares each run with the previous one by itself.

use iai_callgrind::{library_benchmark, library_benchmark_group, main};
use std::hint::black_box;
use std::path::Path;
use swirl::bench::scenario::Scenario;
use swirl::engine::state::World;
use swirl::engine::step::{HistoryMode, Stepper};

fn prepared(scenario: Scenario) -> (World, Stepper) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench-states");
    let mut world = scenario.load_cached(&dir).unwrap_or_else(|| {
        panic!(
            "no prepared state for '{}' in {}: run scripts/instruction-counts.sh, which \
             prepares the states natively first",
            scenario.name(),
            dir.display()
        )
    });
    let mut stepper = scenario.config().stepper();
    stepper.prepare(&mut world);
    (world, stepper)
}

#[library_benchmark]
#[bench::random_start(args = (Scenario::RandomStart), setup = prepared)]
#[bench::clustered(args = (Scenario::Clustered), setup = prepared)]
#[bench::wet_cluster(args = (Scenario::WetCluster), setup = prepared)]
#[bench::pressed_pile(args = (Scenario::PressedPile), setup = prepared)]
#[bench::wet_maximum(args = (Scenario::WetMaximum), setup = prepared)]
fn pair_forces((mut world, mut stepper): (World, Stepper)) -> World {
    stepper.pair_forces(&mut world, HistoryMode::Advance);
    black_box(world)
}

#[library_benchmark]
#[bench::random_start(args = (Scenario::RandomStart), setup = prepared)]
#[bench::clustered(args = (Scenario::Clustered), setup = prepared)]
#[bench::wet_cluster(args = (Scenario::WetCluster), setup = prepared)]
#[bench::pressed_pile(args = (Scenario::PressedPile), setup = prepared)]
#[bench::wet_maximum(args = (Scenario::WetMaximum), setup = prepared)]
fn full_step((mut world, mut stepper): (World, Stepper)) -> World {
    stepper.step(&mut world);
    black_box(world)
}

library_benchmark_group!(name = engine; benchmarks = pair_forces, full_step);
main!(library_benchmark_groups = engine);
