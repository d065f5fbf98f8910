//! The physics cross-check against LAMMPS: the same two-body impacts in both engines, pair
//! and flat wall, normal and oblique, with and without spin. LAMMPS runs
//! `validation/lammps/impact.in` (`gran/hertz/history`, `wall/gran hertz/history`,
//! `nve/sphere disc`, the coefficients mapped as the file says); swirl runs
//! [`run_impact`]. Both are measured the same way from their step-by-step states.
//!
//! What differs between the two schemes, and so bounds their difference:
//! - normal force, damping, integrator: nothing but the order of floating-point operations;
//! - the tangential spring's first step: swirl loads it with the slip since the touch
//!   (`slip_interval`), LAMMPS with a whole step's. The shear then runs ahead by at most
//!   `|u_t| dt`, against a mean shear of about `|u_t| t_c/2` over the contact, so the
//!   tangential impulse, and with it `1 − e_t` and the rebound spin, differ by at most
//!   `2/N_c` of their value, `N_c` the contact's steps.
//!
//! `impacts.rs` holds the two-body cross-check and its table, `state_points.rs` the swirled
//! state points run in both engines and their report; this file runs LAMMPS.

mod impacts;
mod state_points;

pub use impacts::*;
pub use state_points::*;

use super::impact::{run_impact, ImpactOutcome, ImpactSetup, Target, FLAT_WALL_RADIUS};
use crate::analysis::order::{fractions, OrderAnalysis};
use crate::config::Config;
use crate::engine::contact::normal::{HertzScale, NormalLaw};
use crate::Vec2;
use std::path::Path;
use std::process::Command;

/// Whether `lmp` runs here.
pub fn lammps_available() -> bool {
    Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The LAMMPS version line, for the report.
pub fn lammps_version() -> String {
    Command::new("lmp")
        .arg("-h")
        .output()
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find(|l| l.starts_with("Large-scale Atomic"))
                .map(|l| l.trim().to_string())
        })
        .unwrap_or_else(|| "LAMMPS (version unknown)".into())
}

/// Run `lmp` with `args`; its last lines of output in the error when it fails.
fn run_lammps(args: &[String]) -> Result<(), String> {
    let run = Command::new("lmp")
        .args(args)
        .output()
        .map_err(|e| format!("lmp: {e}"))?;
    if run.status.success() {
        return Ok(());
    }
    Err(format!(
        "lmp failed: {}",
        String::from_utf8_lossy(&run.stdout)
            .lines()
            .rev()
            .take(5)
            .collect::<Vec<_>>()
            .join(" | ")
    ))
}

/// The `-var` arguments of the contact parameters both LAMMPS inputs read from the
/// configuration: the particles' and the wall's k_n, k_t, γ_n, γ_t and friction, and the
/// container's radius.
fn contact_variables(config: &Config) -> Vec<String> {
    let (p, w) = (&config.particle, &config.wall);
    [
        ("kn", p.normal_stiffness),
        ("kt", p.normal_stiffness * p.tangential_stiffness_ratio),
        ("gn", p.normal_damping),
        ("gt", p.tangential_damping),
        ("mu", p.friction),
        ("wkn", w.normal_stiffness),
        ("wkt", w.normal_stiffness * w.tangential_stiffness_ratio),
        ("wgn", w.normal_damping),
        ("wgt", w.tangential_damping),
        ("wmu", w.friction),
        ("R", config.system.container_radius),
    ]
    .into_iter()
    .flat_map(|(k, v)| ["-var".to_string(), k.to_string(), format!("{v:.17e}")])
    .collect()
}
