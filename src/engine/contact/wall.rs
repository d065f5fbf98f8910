//! Disk–wall contacts: the container's side wall as a contact partner of infinite mass.

use super::{ContactGeometry, ContactMemory, ContactModel};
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
    /// `δ_w / σ_i`
    pub relative_overlap: f64,
    pub sliding: bool,
}

/// `(R − σ_i/2)²`: a disk whose centre is no further than this (squared) from the
/// container's centre cannot touch the wall.
#[inline(always)]
pub fn wall_clearance_sq(container_radius: f64, diameter: f64) -> f64 {
    let inner = container_radius - 0.5 * diameter;
    inner * inner
}

/// The wall test on squares: the centre distance² `ρ²` beyond the clearance² of
/// [`wall_clearance_sq`] (a NaN distance counts as touching, so that a blow-up is not
/// hidden). The disk pass applies it with a cached clearance before it
/// gathers a disk at all; `wall_geometry` applies it again, so that the law stands alone.
#[inline(always)]
pub fn can_touch_wall(rho_sq: f64, clearance_sq: f64) -> bool {
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN counts as touching
    let touching = !(rho_sq <= clearance_sq);
    touching
}

/// The contact geometry of a disk at the wall, or `None` when it cannot touch
/// (`ρ ≤ R − σ_i/2`, tested on squares before any root is taken).
///
/// With `s = r_i − r_c` and `ρ = |s|`: overlap `δ_w = ρ + σ_i/2 − R`, normal into the disk
/// `n_w = −s/ρ`, tangent `t_w = ẑ × n_w`, `u_n = (v_i − v_c)·n_w`,
/// `u_t = (v_i − v_c)·t_w − (σ_i/2) ω_i`, effective mass `m_i`, diameter `d = σ_i`, arm
/// `σ_i/2`.
#[inline(always)]
pub fn wall_geometry(disk: &WallKinematics) -> Option<ContactGeometry> {
    let offset = disk.position - disk.container_centre;
    let inner = disk.container_radius - 0.5 * disk.diameter;
    let rho_sq = offset.norm_squared();
    if !can_touch_wall(rho_sq, inner * inner) {
        return None;
    }
    let rho = rho_sq.sqrt();
    let normal = offset / (-rho);
    let tangent = Vec2::new(-normal.y, normal.x);
    let relative_velocity = disk.velocity - disk.container_velocity;
    Some(ContactGeometry {
        overlap: rho - inner,
        normal_x: normal.x,
        normal_y: normal.y,
        normal_velocity: relative_velocity.dot(&normal),
        tangential_velocity: relative_velocity.dot(&tangent) - 0.5 * disk.diameter * disk.spin,
        effective_mass: disk.mass,
        diameter: disk.diameter,
        effective_radius: 0.5 * disk.diameter,
        arm_i: 0.5 * disk.diameter,
        arm_j: 0.0,
    })
}

/// The wall force on a disk, or `None` (and a wall history of zero) when it does not touch:
/// the wall's contact model (no bridge) on the wall geometry, with the disk's wall shear.
#[inline(always)]
pub fn wall_contact(
    model: &ContactModel,
    disk: &WallKinematics,
    shear_before: f64,
    time_step: f64,
) -> Option<WallContact> {
    let g = wall_geometry(disk)?;
    let before = ContactMemory {
        shear_displacement: shear_before,
        bridge: false,
    };
    let out = model.evaluate(&g, before, time_step);
    Some(WallContact {
        force: Vec2::new(out.force_x, out.force_y),
        torque: out.torque_i,
        shear_displacement: out.shear_displacement,
        overlap: g.overlap,
        relative_overlap: out.relative_overlap,
        sliding: out.sliding,
    })
}
