//! Determinism: same configuration and seed, same bits; and a golden run pinned by insta.

use swirl::config::Config;
use swirl::engine::state::Disks;
use swirl::protocol::init::random_positions;
use swirl::protocol::run::{run_state_point, Silent};

fn quick() -> Config {
    let mut c = Config::default();
    c.drive.period = 10.0;
    c.protocol.cycles = 1;
    c.protocol.samples_per_cycle = 10;
    c
}

fn run(config: &Config) -> swirl::protocol::run::RunSummary {
    let positions = random_positions(config).unwrap();
    let disks = Disks::at_rest(positions, 1.0, 1.0);
    run_state_point(config, disks, "random", &mut Silent).unwrap()
}

#[test]
fn the_same_configuration_gives_the_same_bits_run_after_run_and_in_parallel() {
    let config = quick();
    let first = run(&config);
    let again = run(&config);
    assert_eq!(first.checksum, again.checksum);
    // Two runs at once on two threads: no shared state, the same bits.
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let c = config.clone();
            std::thread::spawn(move || run(&c).checksum)
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), first.checksum);
    }
}

#[test]
fn the_bits_do_not_depend_on_the_verlet_skin() {
    // Pairs are visited in key order whatever the list holds, and pairs out of reach add
    // nothing: the skin changes only how often the list is rebuilt.
    let mut thin = quick();
    thin.numerics.skin = 0.05;
    let mut thick = quick();
    thick.numerics.skin = 0.6;
    let (a, b) = (run(&thin), run(&thick));
    assert!(a.neighbor_rebuilds > b.neighbor_rebuilds);
    assert_eq!(a.checksum, b.checksum);
}

#[test]
fn a_different_seed_gives_a_different_state() {
    let mut other = quick();
    other.seed = 2;
    assert_ne!(run(&quick()).checksum, run(&other).checksum);
}

#[test]
fn golden_short_run_of_violently_swirled_disks() {
    // One cycle at P = 10 (225 029 steps). The checksum pins every bit of the final state;
    // a change of it must be reviewed on purpose (`cargo insta review`).
    let s = run(&quick());
    assert_eq!(s.lost_history, 0);
    assert_eq!(s.extremes.max_disks_outside, 0);
    insta::assert_json_snapshot!(serde_json::json!({
        "steps": s.steps,
        "samples": s.samples,
        "neighbor_rebuilds": s.neighbor_rebuilds,
        "max_contacts": s.extremes.max_contacts,
        "max_pair_overlap": format!("{:.4e}", s.extremes.max_pair_overlap),
        "max_wall_overlap": format!("{:.4e}", s.extremes.max_wall_overlap),
        "f_hex": format!("{:.4}", s.f_hex.mean),
        "f_sq": format!("{:.4}", s.f_sq.mean),
        "checksum": s.checksum,
    }));
}
