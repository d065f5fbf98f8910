//! Criterion benches of the engine on the five standard systems of `src/bench/scenario.rs`
//! (250 disks each): the default dry state point from its random start, the same after the
//! cluster has formed, a wet bridged cluster, a pile pressed against the wall, and the formed
//! wet cluster of the paper's wet maximum. For each: the pair-force pass, one full time step,
//! the neighbour rebuild and the q6 analysis. A state is prepared (or read from the cache)
//! only when a benchmark of it is to run, so a filter that picks one prepares one:
//! `cargo bench --bench engine -- 'wet-cluster/full step'`.
//!
//! `cargo bench --bench engine` runs them all; the prepared states are kept in
//! `target/bench-states` so that reruns start at once and a baseline and a change see the
//! same input. Compare a change against a baseline:
//!
//! ```text
//! cargo bench --bench engine -- --save-baseline before
//! # ... change the code ...
//! cargo bench --bench engine -- --baseline before
//! ```

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use std::path::Path;
use std::time::Duration;
use swirl::analysis::order::OrderAnalysis;
use swirl::bench::scenario::Scenario;
use swirl::engine::step::HistoryMode;

fn state_cache() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench-states")
}

/// The names of a system's benchmarks, as criterion's filter sees them.
const BENCHMARKS: [&str; 4] = [
    "pair forces",
    "full step",
    "neighbour rebuild",
    "q6 analysis",
];

/// Whether the command line's filter (its first argument that is not an option) can pick a
/// benchmark of `scenario`: a literal filter must be part of one of its ids, as criterion's
/// regular-expression match of a literal is; a filter with pattern characters is assumed to
/// pick any.
fn wanted(scenario: &str) -> bool {
    let mut args = std::env::args().skip(1);
    let mut filter = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--bench" | "--test" | "--exact" | "--list" | "--nocapture" | "--quiet"
            | "--verbose" | "--noplot" | "--discard-baseline" | "--ignored"
            | "--include-ignored" | "--quick" => {}
            _ if a.starts_with("--") => {
                // Options with a value: --save-baseline NAME, --baseline NAME, and the like.
                if !a.contains('=') {
                    args.next();
                }
            }
            _ => {
                filter = Some(a);
                break;
            }
        }
    }
    let Some(filter) = filter else { return true };
    if filter.chars().any(|c| ".*+?()[]{}|^$\\".contains(c)) {
        return true;
    }
    BENCHMARKS
        .iter()
        .any(|b| format!("{scenario}/{b}").contains(&filter))
}

fn engine(c: &mut Criterion) {
    for scenario in Scenario::ALL {
        if !wanted(scenario.name()) {
            continue;
        }
        eprintln!(
            "preparing {} (cached in {})",
            scenario.name(),
            state_cache().display()
        );
        let (config, world, stepper) = scenario.build_cached(&state_cache());
        let disks = world.disks.len() as u64;
        let candidates = world.pairs.entries.len() as u64;
        let mut group = c.benchmark_group(scenario.name());
        group.measurement_time(Duration::from_secs(5));
        group.warm_up_time(Duration::from_secs(1));

        // Pairs per second: every candidate of the Verlet list is examined.
        group.throughput(Throughput::Elements(candidates));
        {
            let (mut w, mut s) = (world.clone(), stepper.clone());
            group.bench_function(BENCHMARKS[0], |b| {
                b.iter(|| s.pair_forces(&mut w, HistoryMode::Keep))
            });
        }

        // Particle-steps per second.
        group.throughput(Throughput::Elements(disks));
        {
            let (mut w, mut s) = (world.clone(), stepper.clone());
            group.bench_function(BENCHMARKS[1], |b| b.iter(|| s.step(&mut w)));
        }
        group.bench_function(BENCHMARKS[2], |b| {
            b.iter_batched_ref(
                || (world.clone(), stepper.clone()),
                |(w, s)| s.rebuild_neighbors(w),
                BatchSize::SmallInput,
            )
        });
        {
            let mut analysis = OrderAnalysis::default();
            group.bench_function(BENCHMARKS[3], |b| {
                b.iter(|| analysis.analyze(&world.disks.position, &config.order))
            });
        }
        group.finish();
    }
}

// Noise on the 2-core development machine: two back-to-back runs of unchanged code differed
// by up to 6.2 % in criterion's median estimate, and 9 of 16 benchmarks read as "changed" at
// criterion's defaults (1 % noise threshold, p < 0.05); a run minutes later moved two of the
// pressed-pile benchmarks by 20-70 %. A change counts here only beyond 10 %
// and at p < 0.01 (reports/performance.md, "Criterion"); smaller regressions are the job
// of the instruction counts (scripts/instruction-counts.sh), which do not wander.
criterion_group! {
    name = benches;
    config = Criterion::default().noise_threshold(0.10).significance_level(0.01);
    targets = engine
}
criterion_main!(benches);
