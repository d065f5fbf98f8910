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
