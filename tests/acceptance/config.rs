//! The configuration: paper defaults, TOML round trip, `--set` by path and by symbol, errors.

use swirl::config::{Config, NormalLaw};

fn set(items: &[&str]) -> Result<Config, String> {
    let items: Vec<String> = items.iter().map(|s| s.to_string()).collect();
    Config::default()
        .with_overrides(&items)
        .map_err(|e| e.to_string())
}

#[test]
fn defaults_are_table_one_of_the_paper() {
    let c = Config::default();
    assert_eq!(
        (c.system.disks, c.drive.amplitude, c.drive.period),
        (250, 7.0, 120.0)
    );
    assert_eq!(c.system.container_radius, 12.25);
    assert_eq!(c.particle.normal_stiffness, 1e6);
    assert_eq!(c.particle.tangential_stiffness(), 2.0 / 7.0 * 1e6);
    assert_eq!(
        (
            c.particle.friction,
            c.particle.normal_damping,
            c.particle.tangential_damping
        ),
        (0.9, 60.0, 0.0)
    );
    assert_eq!(
        (
            c.wall.friction,
            c.wall.normal_damping,
            c.wall.tangential_damping
        ),
        (0.5, 60.0, 30.0)
    );
    assert_eq!(
        (
            c.capillary.wet,
            c.capillary.strength,
            c.capillary.rupture_distance
        ),
        (false, 10.0, 0.1)
    );
    assert_eq!(c.bottom.damping, 0.1);
    assert_eq!(c.contact.normal_law, NormalLaw::Hertz);
    assert!(!c.contact.clamp_normal);
}

#[test]
fn printed_configuration_reads_back_to_the_same_value() {
    let c = set(&["wet=true", "A=9.5", "P=55", "numerics.time_step=2e-5"]).unwrap();
    let back = Config::from_toml(&c.to_toml(), "printed").unwrap();
    assert_eq!(back, c);
    assert_eq!(
        Config::from_toml(&Config::default().to_toml(), "d").unwrap(),
        Config::default()
    );
}

#[test]
fn set_accepts_the_papers_symbols_and_dotted_paths() {
    let c = set(&[
        "wet=true",
        "A=9.5",
        "P=55",
        "N=200",
        "gamma_b=0.2",
        "C=5",
        "r_crit=0.05",
        "seed=7",
        "cycles=3",
        "R=13",
    ])
    .unwrap();
    assert!(c.capillary.wet);
    assert_eq!(
        (c.drive.amplitude, c.drive.period, c.system.disks),
        (9.5, 55.0, 200)
    );
    assert_eq!(
        (
            c.bottom.damping,
            c.capillary.strength,
            c.capillary.rupture_distance
        ),
        (0.2, 5.0, 0.05)
    );
    assert_eq!(
        (c.seed, c.protocol.cycles, c.system.container_radius),
        (7, 3, 13.0)
    );
    let c = set(&[
        "drive.period=80",
        "contact.normal_law=linear",
        "output.snapshot_cycles=[2, 4]",
    ])
    .unwrap();
    assert_eq!(c.drive.period, 80.0);
    assert_eq!(c.contact.normal_law, NormalLaw::Linear);
    assert_eq!(c.output.snapshot_cycles, vec![2, 4]);
}

#[test]
fn unknown_keys_are_rejected_with_the_nearest_name() {
    let e = set(&["drive.perid=80"]).unwrap_err();
    assert!(e.contains("drive.period"), "{e}");
    let e = Config::from_toml("[drive]\nperiodd = 3\n", "my.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("my.toml") && e.contains("periodd"), "{e}");
}

#[test]
fn bad_values_name_the_key() {
    for (item, key) in [
        ("P=-1", "drive.period"),
        ("N=0", "system.disks"),
        ("R=0.4", "system.container_radius"),
        ("particle.friction=-0.1", "particle.friction"),
        ("numerics.time_step=1e-3", "numerics.time_step"),
        ("gamma_b=-1", "bottom.damping"),
        ("A=true", "amplitude"),
    ] {
        let e = set(&[item]).unwrap_err();
        assert!(e.contains(key), "{item}: {e}");
    }
}
