//! The validation suite: independent references, engine experiments, and the cases that
//! compare them.
//!
//! Each case is specified for review in `validation/cases/NN-name.toml` (set-up, what is
//! measured, the reference and its source, every tolerance with its reason), runs as a test
//! under `cargo test --release` (`tests/validation_*.rs`), and is written into
//! `reports/validation/README.md` by `swirl validate`. The tests and the report call the
//! same functions in [`cases`].

pub mod cases;
pub mod collide;
pub mod fit;
pub mod impact;
pub mod lammps;
pub mod modes;
pub mod packings;
pub mod plot;
pub mod reference;
pub mod report;
pub mod spec;

use spec::{CaseSpec, ToleranceKind};

/// One measured quantity against its reference.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Check {
    /// What is compared, e.g. "e, pair, v = 1".
    pub quantity: String,
    pub reference: f64,
    pub measured: f64,
    /// Name of the tolerance in the case file.
    pub tolerance_name: String,
    pub tolerance: f64,
    pub kind: ToleranceKind,
}

impl Check {
    /// `measured − reference`, or the relative error for a relative tolerance.
    pub fn error(&self) -> f64 {
        match self.kind {
            ToleranceKind::Relative => (self.measured - self.reference) / self.reference.abs(),
            _ => self.measured - self.reference,
        }
    }

    pub fn passed(&self) -> bool {
        let (m, r, tol) = (self.measured, self.reference, self.tolerance);
        if !m.is_finite() || !r.is_finite() {
            return false;
        }
        match self.kind {
            ToleranceKind::Absolute => approx::abs_diff_eq!(m, r, epsilon = tol),
            ToleranceKind::Relative => {
                approx::relative_eq!(m, r, epsilon = 0.0, max_relative = tol)
            }
            ToleranceKind::Below => m <= r + tol,
            ToleranceKind::Above => m >= r - tol,
        }
    }
}

impl Check {
    /// A yes/no property (`CaseReport::check_true`), not a measurement.
    pub fn is_property(&self) -> bool {
        self.tolerance_name == "exact" && self.reference == 1.0 && self.tolerance == 0.0
    }
}

impl std::fmt::Display for Check {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_property() {
            let holds = if self.passed() {
                "holds"
            } else {
                "does not hold"
            };
            return write!(
                f,
                "{}: {holds} — {}",
                self.quantity,
                if self.passed() { "pass" } else { "FAIL" }
            );
        }
        write!(
            f,
            "{}: measured {:.10e}, reference {:.10e}, error {:.3e}, tolerance {:.3e} ({:?}, `{}`) — {}",
            self.quantity,
            self.measured,
            self.reference,
            self.error(),
            self.tolerance,
            self.kind,
            self.tolerance_name,
            if self.passed() { "pass" } else { "FAIL" }
        )
    }
}

/// A line or a set of points in a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn as a line (references) or as markers (engine measurements).
    pub line: bool,
}

/// A figure of a swept case.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name inside the report folder, e.g. `hertz-damped-e.svg`.
    pub file: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// The result of one case.
#[derive(Debug, Clone)]
pub struct CaseReport {
    pub spec: CaseSpec,
    pub checks: Vec<Check>,
    pub figures: Vec<Figure>,
    /// Free-form lines for the report (counts of samples tried, …).
    pub notes: Vec<String>,
}

impl CaseReport {
    pub fn new(id: &str) -> CaseReport {
        CaseReport {
            spec: CaseSpec::load(id),
            checks: Vec::new(),
            figures: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Compare `measured` with `reference` under the case's tolerance `tolerance`.
    pub fn check(
        &mut self,
        quantity: impl Into<String>,
        reference: f64,
        measured: f64,
        tolerance: &str,
    ) {
        let t = self.spec.tolerance(tolerance);
        self.checks.push(Check {
            quantity: quantity.into(),
            reference,
            measured,
            tolerance_name: tolerance.to_string(),
            tolerance: t.value,
            kind: t.kind,
        });
    }

    /// A yes/no property, recorded as a check of 1 against 1 with no slack.
    pub fn check_true(&mut self, quantity: impl Into<String>, holds: bool) {
        self.checks.push(Check {
            quantity: quantity.into(),
            reference: 1.0,
            measured: f64::from(u8::from(holds)),
            tolerance_name: "exact".to_string(),
            tolerance: 0.0,
            kind: ToleranceKind::Absolute,
        });
    }

    pub fn passed(&self) -> bool {
        self.checks.iter().all(Check::passed)
    }

    /// Panic with every failed check listed; the tests call this.
    pub fn assert_passed(&self) {
        let failed: Vec<String> = self
            .checks
            .iter()
            .filter(|c| !c.passed())
            .map(|c| c.to_string())
            .collect();
        assert!(
            !self.checks.is_empty(),
            "case {} compared nothing",
            self.spec.id
        );
        assert!(
            failed.is_empty(),
            "case {} failed {} of {} checks:\n{}",
            self.spec.id,
            failed.len(),
            self.checks.len(),
            failed.join("\n")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A yes/no property reads as one, in the message and in the report's row, not as a
    /// measurement of 0 against 1.
    #[test]
    fn a_property_reads_as_holds_or_not() {
        let check = |holds: bool| Check {
            quantity: "the golden checksum is unchanged".into(),
            reference: 1.0,
            measured: f64::from(u8::from(holds)),
            tolerance_name: "exact".into(),
            tolerance: 0.0,
            kind: ToleranceKind::Absolute,
        };
        assert_eq!(
            check(false).to_string(),
            "the golden checksum is unchanged: does not hold — FAIL"
        );
        assert!(check(true).to_string().ends_with("holds — pass"));
        let row = report::row(&check(false));
        assert!(
            row.contains("does not hold") && !row.contains("e0"),
            "{row}"
        );
    }
}
