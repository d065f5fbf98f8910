//! SVG plots for the validation report.
