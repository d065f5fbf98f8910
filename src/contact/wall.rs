//! Disk–wall contact: the container's side wall as a contact partner of infinite mass.

use super::{normal_force, slip_interval, tangential_force, SpringDashpot};
use crate::Vec2;

/// A disk and the container it is in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallKinematics {
    pub position: Vec2,
    pub velocity: Vec2,
    pub spin: f64,
    pub diameter: f64,
    pub mass: f64,
    pub container_centre: Vec2,
    pub container_velocity: Vec2,
    pub container_radius: f64,
}

/// Forces of the wall on one disk for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    pub force: Vec2,
    /// `τ_i = −(σ_i/2) F_t`
    pub torque: f64,
    /// The disk's wall shear displacement after this step.
    pub shear_displacement: f64,
    /// `δ_w = ρ + σ_i/2 − R`
    pub overlap: f64,
    pub sliding: bool,
}

/// The wall force on a disk, or `None` (and a wall history of zero) when it does not touch.
///
/// With `s = r_i − r_c` and `ρ = |s|`: overlap `δ_w = ρ + σ_i/2 − R`, normal into the disk
/// `n_w = −s/ρ`, tangent `t_w = ẑ × n_w`, `u_n = (v_i − v_c)·n_w`,
/// `u_t = (v_i − v_c)·t_w − (σ_i/2) ω_i`, effective mass `m_i`, diameter `d = σ_i`; the
/// normal and tangential laws are those of a disk pair with the wall's parameters.
#[inline(always)]
pub fn wall_contact(
    law: &SpringDashpot,
    disk: &WallKinematics,
    shear_before: f64,
    time_step: f64,
) -> Option<WallContact> {
    let offset = disk.position - disk.container_centre;
    let inner = disk.container_radius - 0.5 * disk.diameter;
    let rho_sq = offset.norm_squared();
    if rho_sq <= inner * inner {
        return None;
    }
    let rho = rho_sq.sqrt();
    let overlap = rho - inner;
    let normal = offset / (-rho);
    let tangent = Vec2::new(-normal.y, normal.x);
    let relative_velocity = disk.velocity - disk.container_velocity;
    let normal_velocity = relative_velocity.dot(&normal);
    let tangential_velocity = relative_velocity.dot(&tangent) - 0.5 * disk.diameter * disk.spin;
    let factor = law.contact_factor(overlap, disk.diameter);
    let f_n = normal_force(law, factor, overlap, normal_velocity, disk.mass);
    let t = tangential_force(
        law,
        factor,
        shear_before,
        tangential_velocity,
        disk.mass,
        f_n,
        slip_interval(shear_before, overlap, normal_velocity, time_step),
    );
    Some(WallContact {
        force: normal * f_n + tangent * t.force,
        torque: -0.5 * disk.diameter * t.force,
        shear_displacement: t.shear_displacement,
        overlap,
        sliding: t.sliding,
    })
}
