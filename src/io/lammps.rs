//! A LAMMPS data file of the disks (`atom_style sphere`, 2D), so the peer engine can start
//! from exactly the same state (`benches/lammps/`).

use crate::engine::state::World;
use std::f64::consts::PI;
use std::fmt::Write;

/// The half-width of a square box around the origin that holds the container wherever the
/// drive takes it, with a margin of one radius plus amplitude: `2 (R + A)`.
pub fn box_half_width(world: &World) -> f64 {
    2.0 * (world.container.radius + world.container.amplitude)
}

/// The disks of `world` as a LAMMPS data file: one atom type, diameter and density per
/// atom, positions at z = 0,
/// and a `Velocities` section with `v` and the spin `ω_z`. The box is a square of half-width
/// `half_width` around the origin.
pub fn write_data(world: &World, half_width: f64) -> String {
    let d = &world.disks;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "swirl state at step {} (t = {:.17e})\n",
        world.step,
        world.time()
    );
    let _ = writeln!(out, "{} atoms\n1 atom types\n", d.len());
    let _ = writeln!(out, "{:.17e} {:.17e} xlo xhi", -half_width, half_width);
    let _ = writeln!(out, "{:.17e} {:.17e} ylo yhi", -half_width, half_width);
    let _ = writeln!(out, "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n");
    for i in 0..d.len() {
        let r = 0.5 * d.diameter[i];
        // LAMMPS (atom_style sphere, read_data) takes the mass as the density times the
        // sphere's volume 4/3 π r³, in 2D too: written as m/(π r²), a disk of mass 1 was read
        // as 2/3 (tests/acceptance/lammps.rs checks the mass LAMMPS reads).
        let density = d.mass[i] / (4.0 / 3.0 * PI * r * r * r);
        let p = d.position[i];
        let _ = writeln!(
            out,
            "{} 1 {:.17e} {:.17e} {:.17e} {:.17e} 0",
            i + 1,
            d.diameter[i],
            density,
            p.x,
            p.y
        );
    }
    let _ = writeln!(out, "\nVelocities\n");
    for i in 0..d.len() {
        let v = d.velocity[i];
        let _ = writeln!(
            out,
            "{} {:.17e} {:.17e} 0 0 0 {:.17e}",
            i + 1,
            v.x,
            v.y,
            d.spin[i]
        );
    }
    out
}
