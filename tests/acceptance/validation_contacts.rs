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
