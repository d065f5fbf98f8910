//! Validation cases 1–5: normal and oblique impacts against closed forms, ODE references and
//! impulse theory. Specifications and tolerances: `validation/cases/0[1-5]-*.toml`.

use swirl::validation::cases;

#[test]
fn case_01_linear_pair() {
    cases::linear_pair().assert_passed();
}

#[test]
fn case_02_hertz_elastic_pair() {
    cases::hertz_elastic_pair().assert_passed();
}

#[test]
fn case_03_hertz_damped_pair() {
    cases::hertz_damped_pair().assert_passed();
}

#[test]
fn case_04_wall_normal() {
    cases::wall_normal().assert_passed();
}

#[test]
fn case_05_oblique_wall() {
    cases::oblique_wall().assert_passed();
}

#[test]
fn case_16_chung_ooi() {
    cases::chung_ooi().assert_passed();
}
