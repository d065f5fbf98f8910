//! Case 10: the cell grid against an O(N²) search, and the Verlet list during a run.

use super::super::CaseReport;
use crate::config::Config;
use crate::engine::neighbors::{pairs_within_brute_force, CellGrid};
use crate::engine::state::Disks;
use crate::protocol::init::random_positions;
use crate::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub const CONFIGURATIONS: usize = 500;

pub fn run(report: &mut CaseReport) {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut grid = CellGrid::default();
    let mut pairs = Vec::new();
    let mut mismatches = 0;
    let mut total_pairs = 0;
    for k in 0..CONFIGURATIONS {
        let n = rng.gen_range(0..400);
        let half = rng.gen_range(1.0..30.0);
        let mut positions: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(rng.gen_range(-half..half), rng.gen_range(-half..half)))
            .collect();
        if k % 5 == 0 && n > 0 {
            positions.push(Vec2::new(1e5, -3e4)); // one far-flung disk
        }
        let cutoff = rng.gen_range(0.2..4.0);
        grid.pairs_within(&positions, cutoff, &mut pairs);
        let reference = pairs_within_brute_force(&positions, cutoff);
        total_pairs += reference.len();
        mismatches += usize::from(pairs != reference);
    }
    report.check(
        format!("configurations where the cell grid differs from O(N²), of {CONFIGURATIONS}"),
        0.0,
        mismatches as f64,
        "exact_count",
    );
    report.notes.push(format!(
        "{CONFIGURATIONS} random configurations of 0–400 disks, cutoffs 0.2–4, {total_pairs} pairs in all."
    ));

    // The Verlet list during a violent wet run: every interacting pair is a candidate.
    let mut config = Config::default();
    config.drive.period = 10.0;
    config.capillary.wet = true;
    let disks = Disks::at_rest(
        random_positions(&config).expect("default placement"),
        1.0,
        1.0,
    );
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    let reach = 1.0 + config.capillary.rupture_distance;
    let mut missed = 0;
    let steps = 20_000;
    for _ in 0..steps {
        stepper.step(&mut world);
        let needed = pairs_within_brute_force(&world.disks.position, reach);
        let listed = &world.pairs.entries;
        missed += needed
            .iter()
            .filter(|&&(i, j)| {
                listed
                    .binary_search_by(|e| (e.lo, e.hi).cmp(&(i, j)))
                    .is_err()
            })
            .count();
    }
    report.check(
        format!(
            "interacting pairs missing from the Verlet list, {steps} steps of a wet run at P = 10"
        ),
        0.0,
        missed as f64,
        "exact_count",
    );
    report.check(
        "pairs with history lost at rebuilds",
        0.0,
        stepper.lost_history as f64,
        "exact_count",
    );
}
