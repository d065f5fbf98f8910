//! Disk–disk contacts: the geometry of a pair, and the pair law (the contact model on it).

use super::{ContactGeometry, ContactMemory, ContactModel};
use crate::engine::lanes::Real;
use crate::Vec2;
use serde::{Deserialize, Serialize};

/// What a pair remembers between steps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairHistory {
    /// Shear displacement `ξ` of the tangential spring (0 when not in contact).
    pub shear_displacement: f64,
    /// A capillary bridge joins the pair.
    pub bridge: bool,
    /// The disks touched at the last step (for the step statistics: contacts made and
    /// broken). It enters no force.
    #[serde(default)]
    pub contact: bool,
}

impl PairHistory {
    /// The pair carries no memory: a fresh pair would behave the same.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.shear_displacement == 0.0 && !self.bridge && !self.contact
    }

    /// What the law reads of it.
    #[inline(always)]
    pub fn memory(&self) -> ContactMemory {
        ContactMemory {
            shear_displacement: self.shear_displacement,
            bridge: self.bridge,
        }
    }
}

/// Geometry and motion of a pair (i, j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairKinematics {
    /// `r_i − r_j`
    pub separation: Vec2,
    /// `v_i − v_j`
    pub relative_velocity: Vec2,
    pub spin_i: f64,
    pub spin_j: f64,
    pub diameter_i: f64,
    pub diameter_j: f64,
    /// `m_i m_j / (m_i + m_j)`
    pub effective_mass: f64,
}

/// The sizes of a pair that its geometry needs: constant while the disks keep their
/// diameters, so that a pass over many pairs can compute them once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSizes<R: Real = f64> {
    pub diameter_i: R,
    pub diameter_j: R,
    /// `d = (σ_i + σ_j)/2`
    pub contact_distance: R,
    /// `R_eff = σ_i σ_j / (4 d)`
    pub effective_radius: R,
    /// `σ_i/2`, `σ_j/2`
    pub arm_i: R,
    pub arm_j: R,
}

/// The [`PairSizes`] of disks of diameters `σ_i`, `σ_j`.
#[inline(always)]
pub fn pair_sizes<R: Real>(diameter_i: R, diameter_j: R) -> PairSizes<R> {
    let half = R::splat(0.5);
    let contact_distance = half * (diameter_i + diameter_j);
    PairSizes {
        diameter_i,
        diameter_j,
        contact_distance,
        effective_radius: R::splat(0.25) * diameter_i * diameter_j / contact_distance,
        arm_i: half * diameter_i,
        arm_j: half * diameter_j,
    }
}

/// The contact geometry of a pair: `r = |r_i − r_j|`, overlap `δ = (σ_i + σ_j)/2 − r`,
/// `n = (r_i − r_j)/r`, `u_n = (v_i − v_j)·n`, `u_t = (v_i − v_j)·t − (σ_i ω_i + σ_j ω_j)/2`,
/// `d = (σ_i + σ_j)/2`, arms `σ_i/2` and `σ_j/2`. Plain numbers in and out, so that the
/// batched pass can call it on its lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn pair_geometry<R: Real>(
    separation_x: R,
    separation_y: R,
    velocity_x: R,
    velocity_y: R,
    spin_i: R,
    spin_j: R,
    diameter_i: R,
    diameter_j: R,
    effective_mass: R,
) -> ContactGeometry<R> {
    sized_pair_geometry(
        separation_x,
        separation_y,
        velocity_x,
        velocity_y,
        spin_i,
        spin_j,
        &pair_sizes(diameter_i, diameter_j),
        effective_mass,
    )
}

/// [`pair_geometry`] with the pair's sizes already computed.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn sized_pair_geometry<R: Real>(
    separation_x: R,
    separation_y: R,
    velocity_x: R,
    velocity_y: R,
    spin_i: R,
    spin_j: R,
    sizes: &PairSizes<R>,
    effective_mass: R,
) -> ContactGeometry<R> {
    let (sx, sy) = (separation_x, separation_y);
    let distance = (sx * sx + sy * sy).sqrt();
    let (nx, ny) = (sx / distance, sy / distance);
    let (tx, ty) = (-ny, nx);
    ContactGeometry {
        overlap: sizes.contact_distance - distance,
        normal_x: nx,
        normal_y: ny,
        normal_velocity: velocity_x * nx + velocity_y * ny,
        tangential_velocity: (velocity_x * tx + velocity_y * ty)
            - R::splat(0.5) * (sizes.diameter_i * spin_i + sizes.diameter_j * spin_j),
        effective_mass,
        diameter: sizes.contact_distance,
        effective_radius: sizes.effective_radius,
        arm_i: sizes.arm_i,
        arm_j: sizes.arm_j,
    }
}

/// Forces of one pair for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairOutcome {
    /// Force on i; j feels the opposite.
    pub force_on_i: Vec2,
    /// Torques `τ_i = −(σ_i/2) F_t`, `τ_j = −(σ_j/2) F_t` (the same sign for both).
    pub torque_i: f64,
    pub torque_j: f64,
    pub history: PairHistory,
    /// `δ = (σ_i + σ_j)/2 − r` (negative when apart).
    pub overlap: f64,
    pub in_contact: bool,
    pub sliding: bool,
}

/// All forces between two disks for one step, and their new history: the contact model's
/// exact law on the pair's geometry.
///
/// In contact (`δ > 0`): the normal force along `n`, the tangential force along `t`
/// driven by the contact-point slip, and for wet disks the bridge attraction. Apart: only a
/// live bridge acts; the shear displacement is reset to zero.
#[inline]
pub fn pair_interaction(
    model: &ContactModel,
    pair: &PairKinematics,
    history: PairHistory,
    time_step: f64,
) -> PairOutcome {
    let g = pair_geometry(
        pair.separation.x,
        pair.separation.y,
        pair.relative_velocity.x,
        pair.relative_velocity.y,
        pair.spin_i,
        pair.spin_j,
        pair.diameter_i,
        pair.diameter_j,
        pair.effective_mass,
    );
    let out = model.evaluate(&g, history.memory(), time_step);
    PairOutcome {
        force_on_i: Vec2::new(out.force_x, out.force_y),
        torque_i: out.torque_i,
        torque_j: out.torque_j,
        history: PairHistory {
            shear_displacement: out.shear_displacement,
            bridge: out.bridge,
            contact: out.touching,
        },
        overlap: g.overlap,
        in_contact: out.touching,
        sliding: out.sliding,
    }
}
