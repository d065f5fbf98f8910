//! The validation cases, one function per case file in `validation/cases/`.

pub mod impacts;

use super::impact::Target;
use super::CaseReport;

/// Case 1: linear spring–dashpot, two disks head-on.
pub fn linear_pair() -> CaseReport {
    let mut r = CaseReport::new("01-linear-pair");
    impacts::linear(&mut r, Target::Disk, "linear-pair-phases.svg");
    r
}

/// Case 2: undamped Hertz, two disks, over the speed sweep.
pub fn hertz_elastic_pair() -> CaseReport {
    let mut r = CaseReport::new("02-hertz-elastic-pair");
    impacts::hertz_elastic_sweep(&mut r, Target::Disk, "hertz-elastic-pair");
    r
}

/// Case 3: the paper's damped Hertz law, two disks, over the speed sweep.
pub fn hertz_damped_pair() -> CaseReport {
    let mut r = CaseReport::new("03-hertz-damped-pair");
    impacts::hertz_damped_sweep(&mut r, Target::Disk, "hertz-damped-pair");
    r
}

/// Case 4: cases 1–3 for a disk on the wall.
pub fn wall_normal() -> CaseReport {
    let mut r = CaseReport::new("04-wall-normal");
    impacts::linear(&mut r, Target::Wall, "linear-wall-phases.svg");
    impacts::hertz_elastic_sweep(&mut r, Target::Wall, "hertz-elastic-wall");
    impacts::hertz_damped_sweep(&mut r, Target::Wall, "hertz-damped-wall");
    r
}

/// Case 5: oblique impacts on the wall.
pub fn oblique_wall() -> CaseReport {
    let mut r = CaseReport::new("05-oblique-wall");
    impacts::oblique_sweeps(&mut r);
    r
}

pub mod capillary;
pub mod classification;
pub mod classifier;
pub mod friction;
pub mod golden;
pub mod integrator;
pub mod modes;
pub mod neighbours;
pub mod q6;
pub mod readings;

/// Case 6: Coulomb friction.
pub fn friction() -> CaseReport {
    let mut r = CaseReport::new("06-friction");
    friction::run(&mut r);
    r
}

/// Case 7: capillary bridges.
pub fn capillary() -> CaseReport {
    let mut r = CaseReport::new("07-capillary");
    capillary::run(&mut r);
    r
}

/// Case 8: q6.
pub fn q6() -> CaseReport {
    let mut r = CaseReport::new("08-q6");
    q6::run(&mut r);
    r
}

/// Case 9: the integrator.
pub fn integrator() -> CaseReport {
    let mut r = CaseReport::new("09-integrator");
    integrator::run(&mut r);
    r
}

/// Case 10: neighbour search.
pub fn neighbours() -> CaseReport {
    let mut r = CaseReport::new("10-neighbours");
    neighbours::run(&mut r);
    r
}

/// Case 11: determinism.
pub fn determinism() -> CaseReport {
    let mut r = CaseReport::new("11-determinism");
    golden::determinism(&mut r);
    r
}

/// Case 12, its second half alone: every planted change of 1e-4 moves some golden.
pub fn golden_mutations() -> CaseReport {
    let mut r = CaseReport::new("12-golden");
    golden::golden_mutations(&mut r);
    r
}

/// Case 12: golden swirling runs against the committed snapshots.
pub fn golden() -> CaseReport {
    let mut r = CaseReport::new("12-golden");
    golden::golden(&mut r);
    r
}

/// Case 13: the classification rule, chosen on reference packings.
pub fn classifier() -> CaseReport {
    let mut r = CaseReport::new("13-classifier");
    classifier::run(&mut r);
    r
}

/// Case 14: the alternative reading of the Hertz factor.
pub fn readings() -> CaseReport {
    let mut r = CaseReport::new("14-readings");
    readings::run(&mut r);
    r
}

/// Case 15: normal modes of a prestressed frictional packing.
pub fn normal_modes() -> CaseReport {
    let mut r = CaseReport::new("15-normal-modes");
    modes::run(&mut r);
    r
}

/// Case 16: Chung & Ooi's tests 5 and 7 in 2D.
pub fn chung_ooi() -> CaseReport {
    let mut r = CaseReport::new("16-chung-ooi");
    impacts::chung_ooi(&mut r);
    r
}

/// Case 17: the default reading of the classification, among the named readings.
pub fn classification() -> CaseReport {
    let mut r = CaseReport::new("17-classification");
    classification::run(&mut r);
    r
}

/// Every case, in the order of the report.
pub fn all() -> Vec<fn() -> CaseReport> {
    vec![
        linear_pair,
        hertz_elastic_pair,
        hertz_damped_pair,
        wall_normal,
        oblique_wall,
        friction,
        capillary,
        q6,
        integrator,
        neighbours,
        determinism,
        golden,
        classifier,
        readings,
        normal_modes,
        chung_ooi,
        classification,
    ]
}
