//! Extended XYZ: our own frames read back; files other tools write are accepted; malformed
//! files are rejected with a line number.

use crate::common;

use swirl::analysis::order::OrderAnalysis;
use swirl::config::Config;
use swirl::io::xyz::{read_frame, write_frame};

#[test]
fn written_frames_read_back_positions_velocities_and_spins() {
    let mut config = Config::default();
    config.drive.period = 10.0;
    let (mut world, mut stepper) = common::default_start(&config);
    for _ in 0..2000 {
        stepper.step(&mut world);
    }
    let orders = OrderAnalysis::default().analyze(&world.disks.position, &config.order);
    let text = write_frame(&world, &orders);
    let back = read_frame(&text).unwrap();
    assert_eq!(back.positions.len(), 250);
    for i in 0..250 {
        // Positions are written with 12 decimals, velocities with 13 significant digits.
        assert!((back.positions[i] - world.disks.position[i]).norm() < 1e-11);
        let v = back.velocities.as_ref().unwrap()[i];
        assert!(
            (v - world.disks.velocity[i]).norm()
                <= 1e-11 * world.disks.velocity[i].norm().max(1e-3)
        );
        let w = back.spins.as_ref().unwrap()[i];
        assert!((w - world.disks.spin[i]).abs() <= 1e-11 * world.disks.spin[i].abs().max(1e-3));
    }
}

#[test]
fn accepts_two_column_positions_lattice_and_columns_in_any_order() {
    let text = "2\nLattice=\"30 0 0 0 30 0 0 0 1\" Properties=omega:R:1:pos:R:2:species:S:1:velo:R:3 pbc=\"F F F\"\n\
                0.5 1.0 2.0 A 0.1 0.2 0.3\n-1 3.0 4.0 B 0 0 0\n";
    let f = read_frame(text).unwrap();
    assert_eq!(f.positions[1].x, 3.0);
    assert_eq!(f.velocities.unwrap()[0].y, 0.2);
    assert_eq!(f.spins.unwrap(), vec![0.5, -1.0]);
}

#[test]
fn accepts_plain_xyz_with_species_and_z() {
    let f = read_frame("2\nmade by hand\nC 1.0 2.0 0.0\nC 3.0 4.0 9.0\n").unwrap();
    assert_eq!(f.positions.len(), 2);
    assert_eq!(f.positions[1].y, 4.0);
    assert!(f.velocities.is_none() && f.spins.is_none());
}

#[test]
fn malformed_files_name_the_line() {
    let cases = [
        ("", 1),
        ("two\n\n", 1),
        ("2\ncomment\nC 1 2 0\n", 4),
        ("2\ncomment\nC 1 2 0\nC 1 x 0\n", 4),
        ("1\nProperties=pos:R:3\n1 2\n", 3),
        ("1\nProperties=pos:Q:3\n1 2 3\n", 2),
        ("1\nProperties=species:S:1\nC\n", 2),
        ("1\ncomment\nC nan 2\n", 3),
    ];
    for (text, line) in cases {
        let e = read_frame(text).unwrap_err();
        assert_eq!(e.line, line, "{text:?}: {e}");
    }
}
