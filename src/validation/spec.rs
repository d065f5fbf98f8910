//! The reviewable case specifications of `validation/cases/*.toml`, compiled in, so that the
//! tolerances the code applies are the ones a reviewer reads next to their reasons.

use serde::Deserialize;
use std::collections::BTreeMap;

/// One case as written in `validation/cases/`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub id: String,
    pub title: String,
    pub setup: String,
    pub measured: String,
    pub reference: String,
    pub source: String,
    /// The test functions that run it under `cargo test`.
    pub tests: Vec<String>,
    #[serde(default)]
    pub tolerances: BTreeMap<String, ToleranceSpec>,
}

/// A tolerance with the reason it has that size.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceSpec {
    pub value: f64,
    pub kind: ToleranceKind,
    pub why: String,
}

/// How a measured value is compared with its reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ToleranceKind {
    /// `|measured − reference| ≤ value`
    Absolute,
    /// `|measured − reference| ≤ value · |reference|`
    Relative,
    /// `measured ≤ reference + value` (an upper bound, such as energy after ≤ before)
    Below,
    /// `measured ≥ reference − value`
    Above,
}

macro_rules! case_files {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!("../../validation/cases/", $name, ".toml")))),*]
    };
}

/// The case files, in the order of the report.
pub const CASE_FILES: &[(&str, &str)] = case_files!(
    "01-linear-pair",
    "02-hertz-elastic-pair",
    "03-hertz-damped-pair",
    "04-wall-normal",
    "05-oblique-wall",
    "06-friction",
    "07-capillary",
    "08-q6",
    "09-integrator",
    "10-neighbours",
    "11-determinism",
    "12-golden",
    "13-classifier",
    "14-readings",
    "15-normal-modes",
    "16-chung-ooi",
    "17-classification",
);

impl CaseSpec {
    /// The spec of case `id` (its file name without `.toml`).
    pub fn load(id: &str) -> CaseSpec {
        let (_, text) = CASE_FILES
            .iter()
            .find(|(name, _)| *name == id)
            .unwrap_or_else(|| panic!("no validation case `{id}`"));
        let spec: CaseSpec =
            toml::from_str(text).unwrap_or_else(|e| panic!("validation/cases/{id}.toml: {e}"));
        assert_eq!(
            spec.id, id,
            "validation/cases/{id}.toml: id must match the file name"
        );
        spec
    }

    /// The tolerance named `name`; every tolerance a case uses must be written in its file.
    pub fn tolerance(&self, name: &str) -> &ToleranceSpec {
        self.tolerances.get(name).unwrap_or_else(|| {
            panic!(
                "validation/cases/{}.toml has no tolerance `{name}`",
                self.id
            )
        })
    }
}
