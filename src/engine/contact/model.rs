//! The contact model: the geometry of one contact and the one function that turns it into
//! forces, torques and the new history. Every caller (the scalar pair law, the wall, the
//! batched pair pass) builds a [`ContactGeometry`] and calls [`ContactModel::evaluate`].
//! The geometry and the law are generic over [`Real`]: one number for the scalar callers,
//! four lanes for the pair pass, the same operations in the same order in both; no law is
//! written twice.

use super::{
    bridge_force, contact_factor, hertz_argument, normal_force, slip_interval, tangential_force,
    BridgeLaw, FrictionLoad, HertzScale, NormalLaw,
};
use crate::engine::lanes::Real;

/// The spring–dashpot parameters of one kind of contact. Shared by disk–disk and disk–wall
/// contacts; the configuration builds it.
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
    /// The length of the Hertz factor: `sqrt(δ/d)` (the paper) or `sqrt(δ R_eff)`.
    pub hertz_scale: HertzScale,
    /// Clamp the normal force at zero.
    pub clamp_normal: bool,
}

impl SpringDashpot {
    /// The factor that multiplies both springs and dashpots, `sqrt(δ/d)` or `sqrt(δ R_eff)`
    /// (Hertz, by [`HertzScale`]) or 1 (linear).
    #[inline(always)]
    pub fn contact_factor<R: Real>(&self, overlap: R, diameter: R, effective_radius: R) -> R {
        contact_factor(
            self.law,
            hertz_argument(self.hertz_scale, overlap, diameter, effective_radius),
        )
    }
}

/// Every law acting at one kind of contact: the spring–dashpot (normal and tangential) and,
/// for wet disk pairs, the capillary bridge. The wall has no bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    pub spring_dashpot: SpringDashpot,
    /// `Some` for wet disk pairs.
    pub bridge: Option<BridgeLaw>,
}

impl ContactModel {
    /// Largest surface gap at which the contact can still act (0 without a bridge).
    pub fn reach(&self) -> f64 {
        self.bridge.map_or(0.0, |b| b.rupture_distance)
    }
}

/// One contact's geometry and relative motion, built by the pair (`pair.rs`) or the wall
/// (`wall.rs`). Conventions in the module doc of `contact`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry<R: Real = f64> {
    /// `δ`, positive in contact.
    pub overlap: R,
    /// Unit normal `n` from the partner to disk i; the tangent is `t = (−n_y, n_x)`.
    pub normal_x: R,
    pub normal_y: R,
    /// `u_n = (v_i − v_j)·n`
    pub normal_velocity: R,
    /// Contact-point slip `u_t = (v_i − v_j)·t − (arm_i ω_i + arm_j ω_j)`.
    pub tangential_velocity: R,
    /// `m_eff`
    pub effective_mass: R,
    /// The contact's diameter `d` of the Hertz factor.
    pub diameter: R,
    /// `R_eff = R_i R_j/(R_i + R_j)` for a pair, `R_i` at the wall (the Hertz factor's
    /// length under [`HertzScale::EffectiveRadius`]).
    pub effective_radius: R,
    /// Torque arms `σ_i/2`, `σ_j/2` (the wall's is 0).
    pub arm_i: R,
    pub arm_j: R,
}

/// What a contact remembers between steps, as the law reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMemory<R: Real = f64> {
    /// Shear displacement `ξ` of the tangential spring.
    pub shear_displacement: R,
    /// A capillary bridge joins the pair.
    pub bridge: R::Mask,
}

impl Default for ContactMemory {
    /// A fresh contact: no shear, no bridge.
    fn default() -> ContactMemory {
        ContactMemory {
            shear_displacement: 0.0,
            bridge: false,
        }
    }
}

/// The forces of one contact for one step and its new memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOutcome<R: Real = f64> {
    /// Force on i; the partner feels the opposite.
    pub force_x: R,
    pub force_y: R,
    /// `τ_i = −arm_i F_t`, `τ_j = −arm_j F_t` (the same sign for both).
    pub torque_i: R,
    pub torque_j: R,
    /// Shear displacement after the step (0 when apart).
    pub shear_displacement: R,
    /// The bridge exists after the step.
    pub bridge: R::Mask,
    /// `δ > 0` (a NaN overlap counts as touching, so that a blow-up is not hidden).
    pub touching: R::Mask,
    /// The Coulomb limit truncates the tangential force.
    pub sliding: R::Mask,
    /// `δ/d`
    pub relative_overlap: R,
}

impl ContactModel {
    /// The whole law: bridge, Hertz factor, normal force, the slip interval (of a first step
    /// too), the tangential force with its Coulomb truncation, then force and torques.
    ///
    /// Every alternative of the contact (touching or apart, a first step or not, sliding or
    /// not) is computed and one is selected lane by lane, so that four contacts run in the
    /// lanes of one vector as one runs in a scalar register, with the same bits. The only
    /// branches are on the model (Hertz or linear, wet or dry, the readings), the same for
    /// every contact, and the skips of [`Real::any`]: a group with no first step or no
    /// sliding contact leaves out the division only those need.
    #[inline(always)]
    pub fn evaluate<R: Real>(
        &self,
        g: &ContactGeometry<R>,
        before: ContactMemory<R>,
        dt: f64,
    ) -> ContactOutcome<R> {
        let law = &self.spring_dashpot;
        let zero = R::splat(0.0);
        let (attraction, bridge, friction_load) = match &self.bridge {
            Some(b) => {
                let outcome = bridge_force(b, -g.overlap, before.bridge);
                (outcome.attraction, outcome.bridge, b.friction_load)
            }
            None => (zero, R::mask(false), FrictionLoad::Elastic),
        };

        // The touching branch, evaluated always and selected below.
        let relative_overlap = g.overlap / g.diameter;
        // One square root whichever the reading: the argument is selected, not the factor.
        let factor = contact_factor(
            law.law,
            hertz_argument(law.hertz_scale, g.overlap, g.diameter, g.effective_radius),
        );
        let f_n = normal_force(law, factor, g.overlap, g.normal_velocity, g.effective_mass);
        let slip_time = slip_interval(before.shear_displacement, g.overlap, g.normal_velocity, dt);
        let t = tangential_force(
            law,
            factor,
            before.shear_displacement,
            g.tangential_velocity,
            g.effective_mass,
            friction_load.normal_load(f_n, attraction),
            slip_time,
        );

        // NaN counts as touching
        let touching = !g.overlap.le(zero);
        let (nx, ny) = (g.normal_x, g.normal_y);
        let (tx, ty) = (-ny, nx);
        let along_normal = R::select(touching, f_n - attraction, -attraction);
        let along_tangent = R::select(touching, t.force, zero);
        ContactOutcome {
            force_x: R::select(
                touching,
                nx * along_normal + tx * along_tangent,
                nx * along_normal,
            ),
            force_y: R::select(
                touching,
                ny * along_normal + ty * along_tangent,
                ny * along_normal,
            ),
            torque_i: R::select(touching, -g.arm_i * t.force, zero),
            torque_j: R::select(touching, -g.arm_j * t.force, zero),
            shear_displacement: R::select(touching, t.shear_displacement, zero),
            bridge,
            touching,
            sliding: touching & t.sliding,
            relative_overlap,
        }
    }
}
