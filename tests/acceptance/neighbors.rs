//! The neighbour search finds exactly the pairs an O(N²) search finds, and the Verlet list
//! never misses a contact or a live bridge during a run.

use crate::common;

use proptest::prelude::*;
use swirl::config::Config;
use swirl::engine::neighbors::{pairs_within_brute_force, CellGrid};
use swirl::Vec2;

proptest! {
    #[test]
    fn cell_grid_finds_the_same_pairs_as_brute_force(
        points in prop::collection::vec((-15.0f64..15.0, -15.0f64..15.0), 0..300),
        cutoff in 0.3f64..4.0,
    ) {
        let positions: Vec<Vec2> = points.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let mut grid = CellGrid::default();
        let mut pairs = Vec::new();
        grid.pairs_within(&positions, cutoff, &mut pairs);
        prop_assert_eq!(pairs, pairs_within_brute_force(&positions, cutoff));
    }

    #[test]
    fn cell_grid_handles_clustered_and_far_flung_disks(
        points in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 2..80),
        far in 1e3f64..1e6,
    ) {
        // A dense cluster plus one disk far away: the grid must cap its cell count and stay exact.
        let mut positions: Vec<Vec2> = points.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        positions.push(Vec2::new(far, -far));
        let mut grid = CellGrid::default();
        let mut pairs = Vec::new();
        grid.pairs_within(&positions, 0.5, &mut pairs);
        prop_assert_eq!(pairs, pairs_within_brute_force(&positions, 0.5));
    }
}

/// Every pair in contact, or within bridge range, must be in the candidate list at every step.
fn assert_list_covers_interactions(config: &Config, steps: u64) {
    let (mut world, mut stepper) = common::default_start(config);
    let reach = if config.capillary.wet {
        config.capillary.rupture_distance
    } else {
        0.0
    };
    let mut checked_contacts = 0;
    for _ in 0..steps {
        stepper.step(&mut world);
        let needed = pairs_within_brute_force(&world.disks.position, 1.0 + reach);
        let listed: Vec<(u32, u32)> = world.pairs.entries.iter().map(|e| (e.lo, e.hi)).collect();
        for pair in &needed {
            assert!(
                listed.binary_search(pair).is_ok(),
                "step {}: pair {pair:?} missing",
                world.step
            );
        }
        checked_contacts += needed.len();
    }
    assert_eq!(stepper.lost_history, 0);
    assert!(
        checked_contacts > 0,
        "the scenario must produce contacts to check"
    );
    assert!(
        stepper.verlet.rebuilds > 1,
        "the scenario must exercise rebuilds"
    );
}

#[test]
fn verlet_list_never_misses_a_contact_in_a_violently_driven_dry_run() {
    let mut config = Config::default();
    config.drive.period = 10.0; // fast drive: many contacts and rebuilds in few steps
    config.numerics.skin = 0.1;
    assert_list_covers_interactions(&config, 6_000);
}

#[test]
fn verlet_list_never_misses_a_live_bridge_in_a_wet_run() {
    let mut config = Config::default();
    config.capillary.wet = true;
    config.drive.period = 10.0;
    config.numerics.skin = 0.1;
    assert_list_covers_interactions(&config, 6_000);
}
