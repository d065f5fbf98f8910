//! Disk–disk interaction: normal, tangential and capillary forces of one pair.

use super::{
    bridge_force, normal_force, slip_interval, tangential_force, BridgeLaw, SpringDashpot,
};
use crate::Vec2;
use serde::{Deserialize, Serialize};

/// What a pair remembers between steps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairHistory {
    /// Shear displacement `ξ` of the tangential spring (0 when not in contact).
    pub shear_displacement: f64,
    /// A capillary bridge joins the pair.
    pub bridge: bool,
}

impl PairHistory {
    /// The pair carries no memory: a fresh pair would behave the same.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.shear_displacement == 0.0 && !self.bridge
    }
}

/// Laws acting between two disks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairLaws {
    pub contact: SpringDashpot,
    /// `Some` for wet disks.
    pub bridge: Option<BridgeLaw>,
}

impl PairLaws {
    /// Largest surface gap at which the pair can still interact (0 for dry disks).
    pub fn reach(&self) -> f64 {
        self.bridge.map_or(0.0, |b| b.rupture_distance)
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

/// All forces between two disks for one step, and their new history.
///
/// In contact (`δ > 0`): the normal force of `normal.rs` along `n = r_ij/r`, the tangential
/// force of `tangential.rs` along `t = ẑ × n` driven by the contact-point slip
/// `u_t = (v_i − v_j)·t − (σ_i ω_i + σ_j ω_j)/2`, and for wet disks the bridge attraction.
/// Apart: only a live bridge acts; the shear displacement is reset to zero.
#[inline]
pub fn pair_interaction(
    laws: &PairLaws,
    pair: &PairKinematics,
    history: PairHistory,
    time_step: f64,
) -> PairOutcome {
    let distance = pair.separation.norm();
    let contact_distance = 0.5 * (pair.diameter_i + pair.diameter_j);
    let overlap = contact_distance - distance;
    let normal = pair.separation / distance;
    let bridge = laws
        .bridge
        .map(|law| bridge_force(&law, -overlap, history.bridge));
    let attraction = bridge.map_or(0.0, |b| b.attraction);
    let bridge_after = bridge.is_some_and(|b| b.bridge);

    if overlap <= 0.0 {
        return PairOutcome {
            force_on_i: normal * (-attraction),
            torque_i: 0.0,
            torque_j: 0.0,
            history: PairHistory {
                shear_displacement: 0.0,
                bridge: bridge_after,
            },
            overlap,
            in_contact: false,
            sliding: false,
        };
    }

    let law = &laws.contact;
    let diameter = contact_distance;
    let factor = law.contact_factor(overlap, diameter);
    let tangent = Vec2::new(-normal.y, normal.x);
    let normal_velocity = pair.relative_velocity.dot(&normal);
    let tangential_velocity = pair.relative_velocity.dot(&tangent)
        - 0.5 * (pair.diameter_i * pair.spin_i + pair.diameter_j * pair.spin_j);
    let f_n = normal_force(law, factor, overlap, normal_velocity, pair.effective_mass);
    let t = tangential_force(
        law,
        factor,
        history.shear_displacement,
        tangential_velocity,
        pair.effective_mass,
        f_n,
        slip_interval(
            history.shear_displacement,
            overlap,
            normal_velocity,
            time_step,
        ),
    );
    PairOutcome {
        force_on_i: normal * (f_n - attraction) + tangent * t.force,
        torque_i: -0.5 * pair.diameter_i * t.force,
        torque_j: -0.5 * pair.diameter_j * t.force,
        history: PairHistory {
            shear_displacement: t.shear_displacement,
            bridge: bridge_after,
        },
        overlap,
        in_contact: true,
        sliding: t.sliding,
    }
}
