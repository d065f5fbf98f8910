//! Contact laws, one per file, each a small pure function of one contact's geometry,
//! velocities and history that returns forces, torques and the new history.
//!
//! Sign conventions, written once: for a pair (i, j) the normal `n` points from j to i,
//! the tangent is `t = ẑ × n = (−n_y, n_x)`, the overlap `δ = (σ_i + σ_j)/2 − r` is positive
//! in contact, a positive normal force pushes i away from j, and all forces returned are the
//! force on i (j feels the opposite). The wall is a contact partner of infinite mass that
//! sits where j would be, so the same laws serve both.

pub mod bridge;
pub mod drag;
pub mod normal;
pub mod pair;
pub mod tangential;
pub mod wall;

pub use bridge::{bridge_force, BridgeLaw, BridgeOutcome};
pub use drag::bottom_drag;
pub use normal::normal_force;
pub use pair::{pair_interaction, PairHistory, PairKinematics, PairLaws, PairOutcome};
pub use tangential::{slip_interval, tangential_force, TangentialOutcome};
pub use wall::{wall_contact, WallContact, WallKinematics};

use crate::config::{ContactModel, ContactParams, NormalLaw};

/// The spring–dashpot parameters of one kind of contact, with derived constants computed
/// once. Shared by disk–disk and disk–wall contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDashpot {
    /// `k_n`
    pub normal_stiffness: f64,
    /// `k_t`
    pub tangential_stiffness: f64,
    /// `μ`
    pub friction: f64,
    /// `γ_n`
    pub normal_damping: f64,
    /// `γ_t`
    pub tangential_damping: f64,
    /// Hertz (`sqrt(δ/d)` factor) or linear (factor 1).
    pub law: NormalLaw,
    /// Clamp the normal force at zero.
    pub clamp_normal: bool,
}

impl SpringDashpot {
    pub fn new(params: &ContactParams, model: &ContactModel) -> Self {
        SpringDashpot {
            normal_stiffness: params.normal_stiffness,
            tangential_stiffness: params.tangential_stiffness(),
            friction: params.friction,
            normal_damping: params.normal_damping,
            tangential_damping: params.tangential_damping,
            law: model.normal_law,
            clamp_normal: model.clamp_normal,
        }
    }

    /// The factor that multiplies both springs and dashpots: `sqrt(δ/d)` for the Hertz law,
    /// 1 for the linear one. `d` is the contact's diameter (the disk diameter).
    #[inline]
    pub fn contact_factor(&self, overlap: f64, diameter: f64) -> f64 {
        match self.law {
            NormalLaw::Hertz => (overlap / diameter).sqrt(),
            NormalLaw::Linear => 1.0,
        }
    }
}
