//! The acceptance suite, `cargo test --release`: one test binary with a module per subject,
//! so that the suite links once (each extra binary cost a whole link of the engine).
//!
//! Run one subject with a filter, e.g. `cargo test --release -- validation_golden::`; the
//! golden snapshots live in `snapshots/` beside these files.

mod common;

mod cli;
mod config;
mod contact_laws;
mod engine;
mod lammps;
mod neighbors;
mod order;
mod pair_pass;
mod refine;
mod reliability;
mod run;
mod scenario;
mod slurm;
mod study;
mod sweep;
mod validation_contacts;
mod validation_golden;
mod validation_impacts;
mod xyz;
