//! The physics cross-check against LAMMPS (`src/validation/lammps.rs`): two-body impacts,
//! pair and wall, normal and oblique, with spin, in both engines. Skipped with a message when
//! `lmp` is not installed (`scripts/install-bench-tools.sh lammps`; `.ci/run` installs it
//! when it can). The report with the tables: `swirl cross-check --out reports/lammps`.

use swirl::validation::lammps::{cross_check, failures, lammps_available, markdown_table};

#[test]
fn two_body_impacts_agree_with_lammps() {
    if !lammps_available() {
        eprintln!("skipped: LAMMPS (lmp) is not installed; scripts/install-bench-tools.sh lammps");
        return;
    }
    let work = std::env::temp_dir().join(format!("swirl-lammps-{}", std::process::id()));
    let checks = cross_check(&work).expect("both engines run every impact");
    println!("{}", markdown_table(&checks));
    let failed: Vec<String> = checks.iter().flat_map(failures).collect();
    let _ = std::fs::remove_dir_all(&work);
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
