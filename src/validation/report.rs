//! The generated validation report.
