//! Extended XYZ: our own frames read back; files other tools write are accepted; malformed
//! files are rejected with a line number.

use crate::common;

use swirl::analysis::order::OrderAnalysis;
use swirl::config::{Config, Frame};
use swirl::io::xyz::{read_frame, write_frame};

/// The default disks 2000 steps into a fast drive (P = 10), so that they move and spin, with
/// their order.
fn moving_state() -> (
    swirl::engine::state::World,
    Vec<swirl::analysis::order::DiskOrder>,
) {
    let mut config = Config::default();
    config.drive.period = 10.0;
    let (mut world, mut stepper) = common::default_start(&config);
    for _ in 0..2000 {
        stepper.step(&mut world);
    }
    let orders = OrderAnalysis::default().analyze(&world.disks.position, &config.order);
    (world, orders)
}

#[test]
fn container_frame_files_say_so_and_read_back_into_the_lab_frame() {
    let (world, orders) = moving_state();
    let lab = write_frame(&world, &orders, Frame::Lab);
    let relative = write_frame(&world, &orders, Frame::Container);
    assert!(lab.lines().nth(1).unwrap().contains(" frame=lab "));
    assert!(relative
        .lines()
        .nth(1)
        .unwrap()
        .contains(" frame=container "));
    assert!(lab.lines().nth(1).unwrap().contains("units=\""));
    // In the container's frame every disk lies inside the wall's radius about the origin.
    let (centre, v_c) = world.container.motion(world.time());
    let first: Vec<f64> = relative
        .lines()
        .nth(2)
        .unwrap()
        .split_whitespace()
        .skip(2)
        .take(2)
        .map(|t| t.parse().unwrap())
        .collect();
    let r0 = world.disks.position[0] - centre;
    assert!((first[0] - r0.x).abs() < 1e-11 && (first[1] - r0.y).abs() < 1e-11);
    let (a, b) = (read_frame(&lab).unwrap(), read_frame(&relative).unwrap());
    for i in 0..world.disks.len() {
        // Positions and the centre are written with 12 decimals (5e-13 of rounding each),
        // velocities with 13 significant digits: 2e-11 bounds the sum with room to spare.
        assert!((a.positions[i] - b.positions[i]).norm() < 2e-11, "disk {i}");
        let (va, vb) = (
            a.velocities.as_ref().unwrap()[i],
            b.velocities.as_ref().unwrap()[i],
        );
        let scale = world.disks.velocity[i].norm() + v_c.norm();
        assert!((va - vb).norm() <= 2e-11 * scale.max(1e-3), "disk {i}");
    }
    // A frame with an unknown frame name is refused on its comment line.
    let bad = relative.replacen("frame=container", "frame=rotating", 1);
    let e = read_frame(&bad).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(e.message.contains("rotating"), "{}", e.message);
}

#[test]
fn written_frames_read_back_positions_velocities_and_spins() {
    let (world, orders) = moving_state();
    let text = write_frame(&world, &orders, Frame::Lab);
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

#[test]
fn a_file_as_ase_writes_it_gives_velocities_from_momenta_and_masses() {
    // ASE writes `masses` and `momenta` (this is the layout of `ase.io.write(..., "extxyz")`).
    let text = "2\nProperties=species:S:1:pos:R:3:masses:R:1:momenta:R:3 pbc=\"F F F\"\n\
                X 0 0 0 2 0.2 0.4 0\nX 1 0 0 2 0.6 0.8 0\n";
    let f = read_frame(text).unwrap();
    let v = f.velocities.unwrap();
    assert_eq!((v[0].x, v[0].y, v[1].x, v[1].y), (0.1, 0.2, 0.3, 0.4));
}

/// Where python3 with ASE is found, read one of our snapshots with ASE and return what it
/// printed; `None` (and a message) where ASE is not installed.
fn read_with_ase(path: &std::path::Path) -> Option<String> {
    let script = "import sys\n\
        from ase.io import read\n\
        a = read(sys.argv[1])\n\
        v = a.get_velocities(); r = a.arrays['radius']; w = a.arrays['omega']\n\
        for i in range(len(a)):\n\
        \x20   p = a.positions[i]\n\
        \x20   print(*(repr(float(x)) for x in (p[0], p[1], v[i][0], v[i][1], w[i][2], r[i])))\n";
    let out = std::process::Command::new("python3")
        .args(["-c", script])
        .arg(path)
        .output();
    match out {
        Ok(o) if o.status.success() => Some(String::from_utf8_lossy(&o.stdout).into_owned()),
        Ok(o)
            if ["ModuleNotFoundError", "ImportError"]
                .iter()
                .any(|e| String::from_utf8_lossy(&o.stderr).contains(e)) =>
        {
            crate::common::skipped(&format!(
                "the ASE reading test: ASE cannot be imported (pip install ase): {}",
                String::from_utf8_lossy(&o.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            ));
            None
        }
        Err(e) => {
            crate::common::skipped(&format!("the ASE reading test: no python3 ({e})"));
            None
        }
        Ok(o) => panic!(
            "ASE could not read {}: {}",
            path.display(),
            String::from_utf8_lossy(&o.stderr)
        ),
    }
}

#[test]
fn ase_reads_positions_velocities_spins_and_radii_of_a_snapshot() {
    let (world, orders) = moving_state();
    let dir = std::env::temp_dir().join(format!("swirl-ase-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("snapshot.xyz");
    std::fs::write(&path, write_frame(&world, &orders, Frame::Lab)).unwrap();
    let Some(printed) = read_with_ase(&path) else {
        return;
    };
    let rows: Vec<Vec<f64>> = printed
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 250);
    let d = &world.disks;
    let moving = (0..250).filter(|&i| d.velocity[i].norm() > 1e-6).count();
    assert!(
        moving > 100,
        "the state must move for the velocity check to mean anything"
    );
    for (i, r) in rows.iter().enumerate() {
        // Written with 12 decimals (positions) and 13 significant digits (velocities, spins).
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-11 * scale.max(1e-3);
        assert!(close(r[0], d.position[i].x, 1.0) && close(r[1], d.position[i].y, 1.0));
        assert!(
            close(r[2], d.velocity[i].x, d.velocity[i].x.abs()),
            "disk {i} velocity"
        );
        assert!(
            close(r[3], d.velocity[i].y, d.velocity[i].y.abs()),
            "disk {i} velocity"
        );
        assert!(close(r[4], d.spin[i], d.spin[i].abs()), "disk {i} spin");
        assert_eq!(r[5], 0.5 * d.diameter[i]);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_trajectory_holds_the_asked_frames_and_a_resume_keeps_whole_frames_up_to_its_checkpoint() {
    let dir = std::env::temp_dir().join(format!("swirl-trajectory-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_str().unwrap();
    let short = ["--set", "P=20", "--set", "N=40", "--cycles", "3", "--quiet"];
    let mut args = vec!["run", "--out", out, "--trajectory", "4"];
    args.extend(short);
    let o = common::swirl(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let whole = std::fs::read_to_string(dir.join("trajectory.xyz")).unwrap();
    // 3 cycles × 4 frames, each `N`, the comment and 40 disks.
    assert_eq!(whole.lines().count(), 12 * 42);
    let steps: Vec<u64> = whole
        .lines()
        .filter_map(|l| l.split_whitespace().find_map(|kv| kv.strip_prefix("step=")))
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(
        steps.windows(2).all(|w| w[0] < w[1]),
        "frames in time order: {steps:?}"
    );
    // A kill after a checkpoint leaves frames past it and half a frame: a resumed run drops
    // them and ends with the same file.
    let cut = swirl::protocol::run_folder::trajectory_up_to(&whole, steps[5]);
    assert_eq!(cut.lines().count(), 6 * 42);
    let half = format!("{cut}{}", &whole[cut.len()..cut.len() + 300]);
    assert_eq!(
        swirl::protocol::run_folder::trajectory_up_to(&half, steps[5]),
        cut
    );
    assert!(!o.stdout.is_empty());
    let listing = String::from_utf8_lossy(&o.stdout);
    assert!(listing.contains("trajectory.xyz") && listing.contains("summary.json"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_trajectory_rate_that_misses_the_samples_is_refused() {
    let o = common::swirl(&[
        "run",
        "--trajectory",
        "3",
        "--cycles",
        "1",
        "--out",
        "/nonexistent/x",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("output.trajectory_per_cycle") && e.contains("samples_per_cycle = 20"),
        "{e}"
    );
}
