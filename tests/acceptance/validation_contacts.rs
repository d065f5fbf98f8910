//! Validation cases 6–10: friction, capillary bridges, q6, the integrator, neighbour search.
//! Specifications and tolerances: `validation/cases/*.toml`.

use swirl::validation::cases;

#[test]
fn case_06_friction() {
    cases::friction().assert_passed();
}

#[test]
fn case_07_capillary() {
    cases::capillary().assert_passed();
}

#[test]
fn case_08_q6() {
    cases::q6().assert_passed();
}

#[test]
fn case_14_readings() {
    cases::readings().assert_passed();
}

#[test]
fn case_13_classifier() {
    cases::classifier().assert_passed();
}

#[test]
fn case_17_classification() {
    let report = cases::classification();
    for note in &report.notes {
        println!("{note}\n");
    }
    report.assert_passed();
}

#[test]
fn case_09_integrator() {
    cases::integrator().assert_passed();
}

#[test]
fn case_10_neighbours() {
    cases::neighbours().assert_passed();
}

#[test]
fn case_15_normal_modes() {
    cases::normal_modes().assert_passed();
}

/// Case 12's mutation table: a change of 1e-4 relative in k_n, μ, γ_n, C, r_crit or γ_b
/// moves at least one golden snapshot (here, not in `validation_golden`, which CI also runs
/// in a debug build: 42 golden runs are for the release build).
#[test]
fn case_12_golden_mutations() {
    let report = cases::golden_mutations();
    for note in &report.notes {
        println!("{note}");
    }
    report.assert_passed();
}
