//! The physics cross-check against LAMMPS (`src/validation/lammps/`): two-body impacts,
//! equal and unequal pairs and the wall, normal and oblique, with spin, in both engines. Skipped with a message when
//! `lmp` is not installed (`scripts/install-bench-tools.sh lammps`; `.ci/run` installs it
//! when it can). The report with the tables: `swirl cross-check --out reports/lammps`.

use swirl::validation::lammps::{
    cross_check, cross_check_of, failures, lammps_available, markdown_table,
};

/// Whether `lmp` runs here; where not, the test says it skipped.
fn lammps_here() -> bool {
    let here = lammps_available();
    if !here {
        crate::common::skipped(
            "the LAMMPS cross-check: lmp is not installed (scripts/install-bench-tools.sh lammps)",
        );
    }
    here
}

#[test]
fn two_body_impacts_agree_with_lammps() {
    if !lammps_here() {
        return;
    }
    let work = std::env::temp_dir().join(format!("swirl-lammps-{}", std::process::id()));
    let checks = cross_check(&work).expect("both engines run every impact");
    println!("{}", markdown_table(&checks));
    let failed: Vec<String> = checks.iter().flat_map(failures).collect();
    let _ = std::fs::remove_dir_all(&work);
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn lammps_reads_the_masses_and_diameters_swirl_writes() {
    if !lammps_here() {
        return;
    }
    use swirl::config::Config;
    let config = Config::default();
    let (world, _) = swirl::protocol::init::prepared_at_rest(
        &config,
        swirl::protocol::init::random_positions(&config).unwrap(),
    );
    let dir = std::env::temp_dir().join(format!("swirl-lammps-data-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = dir.join("start.data");
    std::fs::write(
        &data,
        swirl::io::lammps::write_data(&world, swirl::io::lammps::box_half_width(&world)),
    )
    .unwrap();
    let input = dir.join("read.in");
    std::fs::write(
        &input,
        format!(
            "units lj\ndimension 2\nboundary f f p\natom_style sphere\natom_modify map array\n\
             read_data {}\ncompute p all property/atom mass diameter\n\
             variable m equal c_p[1][1]\nvariable d equal c_p[1][2]\n\
             thermo_style custom step v_m v_d\nthermo_modify format float %.15g\nrun 0\n",
            data.display()
        ),
    )
    .unwrap();
    let out = std::process::Command::new("lmp")
        .args(["-in", input.to_str().unwrap(), "-log", "none"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let _ = std::fs::remove_dir_all(&dir);
    let row: Vec<f64> = text
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("Step"))
        .nth(1)
        .unwrap_or_else(|| panic!("{text}"))
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    approx::assert_relative_eq!(row[1], config.system.disk_mass, max_relative = 1e-12);
    approx::assert_relative_eq!(row[2], config.system.disk_diameter, max_relative = 1e-12);
}

/// The LAMMPS input takes every contact parameter from the configuration: with every one of
/// them changed from the paper's (stiffnesses, dampings, frictions, the tangential ratio, the
/// container), under both readings of the Hertz factor, the impacts agree within the same
/// bounds as at the paper's values. (A changed parameter used to read as a physics
/// disagreement, the input having the paper's numbers written in.)
#[test]
fn impacts_agree_with_lammps_when_the_contact_parameters_change() {
    if !lammps_here() {
        return;
    }
    for scale in ["diameter", "effective-radius"] {
        let config = swirl::config::Config::default()
            .with_overrides(&[
                "particle.normal_stiffness=4e5".into(),
                "particle.tangential_stiffness_ratio=0.4".into(),
                "particle.friction=0.3".into(),
                "particle.normal_damping=25".into(),
                "particle.tangential_damping=5".into(),
                "wall.normal_stiffness=7e5".into(),
                "wall.tangential_stiffness_ratio=0.25".into(),
                "wall.friction=0.2".into(),
                "wall.normal_damping=40".into(),
                "wall.tangential_damping=12".into(),
                "system.container_radius=9.5".into(),
                "system.disks=100".into(),
                format!("contact.hertz_scale={scale}"),
            ])
            .unwrap();
        let work = std::env::temp_dir().join(format!(
            "swirl-lammps-changed-{scale}-{}",
            std::process::id()
        ));
        let checks = cross_check_of(&config, &work).expect("both engines run every impact");
        let failed: Vec<String> = checks.iter().flat_map(failures).collect();
        let _ = std::fs::remove_dir_all(&work);
        assert!(failed.is_empty(), "{scale}:\n{}", failed.join("\n"));
    }
}
