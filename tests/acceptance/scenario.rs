//! The benchmark systems are what their names say (the benches and `swirl bench` build them
//! with this same code, `src/bench/scenario.rs`).

use swirl::analysis::order::{fractions, OrderAnalysis};
use swirl::bench::scenario::{contacts_per_disk, Scenario};

#[test]
fn random_start_is_a_still_gas_of_250_disks() {
    let (config, world, stepper) = Scenario::RandomStart.build();
    assert_eq!(world.disks.len(), 250);
    assert_eq!(world.step, 0);
    assert_eq!(stepper.stats.contacts, 0, "random insertion never overlaps");
    let f = fractions(&OrderAnalysis::default().analyze(&world.disks.position, &config.order));
    // Validation case 08: a random gas stays below the Poisson bound 0.045.
    assert!(f.hexagonal < 0.045, "f_hex = {}", f.hexagonal);
}

#[test]
fn clustered_state_has_formed_a_hexagonal_cluster() {
    let (config, world, stepper) = Scenario::Clustered.build();
    assert_eq!(world.step, Scenario::Clustered.preparation_steps());
    let orders = OrderAnalysis::default().analyze(&world.disks.position, &config.order);
    let f = fractions(&orders);
    // Ten times the random gas, whose ordered fraction under the default rule is below 0.005
    // (validation case 13): the cluster is there.
    assert!(f.hexagonal > 0.05, "f_hex = {}", f.hexagonal);
    // Dense: most disks have at least four neighbours within the q6 cutoff.
    let dense = orders.iter().filter(|o| o.neighbors >= 4).count();
    assert!(
        dense > 125,
        "{dense} of 250 disks have four or more neighbours"
    );
    // Contacts stay rare: the drag carries the cluster with the bottom.
    assert!(contacts_per_disk(&stepper, 250) < 0.2);
}

#[test]
fn wet_cluster_is_held_by_bridges() {
    let (_, world, stepper) = Scenario::WetCluster.build();
    let mut bridged = vec![false; world.disks.len()];
    for e in world.pairs.entries.iter().filter(|e| e.history.bridge) {
        bridged[e.lo as usize] = true;
        bridged[e.hi as usize] = true;
    }
    let held = bridged.iter().filter(|&&b| b).count();
    assert!(held > 225, "only {held} of 250 disks hold a bridge");
    assert!(
        stepper.stats.bridges > 250,
        "{} bridges",
        stepper.stats.bridges
    );
}

#[test]
fn pressed_pile_is_a_static_contact_dense_packing() {
    let (config, world, stepper) = Scenario::PressedPile.build();
    let z = contacts_per_disk(&stepper, world.disks.len());
    // A frictional jammed packing of disks has 3 ≤ z ≤ 4 (isostatic with and without
    // friction); a crystal would have up to 6.
    assert!((3.0..=4.0).contains(&z), "contacts per disk {z}");
    // At rest: the kinetic energy per disk is far below the work g σ of lifting it one diameter.
    let g = -config.external.acceleration[0];
    let ke = world.disks.kinetic_energy() / world.disks.len() as f64;
    assert!(ke < 1e-4 * g, "kinetic energy per disk {ke}");
    // Pressed against the wall on the −x side of the resting container (centre x = 0).
    let left = world.disks.position.iter().filter(|p| p.x < 0.0).count();
    assert!(left > 200, "{left} of 250 disks on the −x side");
    assert_eq!(stepper.stats.outside, 0);
}

#[test]
fn wet_maximum_is_the_papers_wet_maximum() {
    // Building it takes three drive cycles at P = 55 (about half a minute), so this checks
    // what it is made of; `swirl bench --scenario wet-maximum` prints its contacts.
    let config = Scenario::WetMaximum.config();
    assert!(config.capillary.wet);
    assert_eq!((config.drive.amplitude, config.drive.period), (9.5, 55.0));
    assert_eq!(
        Scenario::WetMaximum.preparation_steps(),
        3 * config.steps_per_cycle()
    );
}
