//! The contact model: the geometry of one contact and the one function that turns it into
//! forces, torques and the new history. Every caller (the scalar pair law, the wall, the
//! batched pair pass) builds a [`ContactGeometry`] and calls [`ContactModel::evaluate`] or
//! [`ContactModel::evaluate_exact`]; no law is written twice.

use super::{
    bridge_force, contact_factor, hertz_argument, is_first_step, normal_force, slip_interval,
    tangential, BridgeLaw, FrictionLoad, HertzScale, NormalLaw,
};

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
    pub fn contact_factor(&self, overlap: f64, diameter: f64, effective_radius: f64) -> f64 {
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
pub struct ContactGeometry {
    /// `δ`, positive in contact.
    pub overlap: f64,
    /// Unit normal `n` from the partner to disk i; the tangent is `t = (−n_y, n_x)`.
    pub normal_x: f64,
    pub normal_y: f64,
    /// `u_n = (v_i − v_j)·n`
    pub normal_velocity: f64,
    /// Contact-point slip `u_t = (v_i − v_j)·t − (arm_i ω_i + arm_j ω_j)`.
    pub tangential_velocity: f64,
    /// `m_eff`
    pub effective_mass: f64,
    /// The contact's diameter `d` of the Hertz factor.
    pub diameter: f64,
    /// `R_eff = R_i R_j/(R_i + R_j)` for a pair, `R_i` at the wall (the Hertz factor's
    /// length under [`HertzScale::EffectiveRadius`]).
    pub effective_radius: f64,
    /// Torque arms `σ_i/2`, `σ_j/2` (the wall's is 0).
    pub arm_i: f64,
    pub arm_j: f64,
}

/// What a contact remembers between steps, as the law reads it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactMemory {
    /// Shear displacement `ξ` of the tangential spring.
    pub shear_displacement: f64,
    /// A capillary bridge joins the pair.
    pub bridge: bool,
}

/// The forces of one contact for one step and its new memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOutcome {
    /// Force on i; the partner feels the opposite.
    pub force_x: f64,
    pub force_y: f64,
    /// `τ_i = −arm_i F_t`, `τ_j = −arm_j F_t` (the same sign for both).
    pub torque_i: f64,
    pub torque_j: f64,
    /// Shear displacement after the step (0 when apart).
    pub shear_displacement: f64,
    /// The bridge exists after the step.
    pub bridge: bool,
    /// `δ > 0` (a NaN overlap counts as touching, so that a blow-up is not hidden).
    pub touching: bool,
    /// The Coulomb limit truncates the tangential force.
    pub sliding: bool,
    /// `δ/d`
    pub relative_overlap: f64,
    /// [`ContactModel::evaluate`] only: this contact needs [`ContactModel::evaluate_exact`]
    /// (a first step or a sliding contact; both need a division the common case does not).
    pub needs_exact: bool,
}

impl ContactModel {
    /// The law without branches on the data, so that a loop over many contacts vectorises:
    /// exact for the common case, a touching contact that slipped for the whole step and did
    /// not slide. For a first step or a sliding contact it sets `needs_exact` and its forces
    /// must be taken from [`ContactModel::evaluate_exact`] instead.
    #[inline(always)]
    pub fn evaluate(&self, g: &ContactGeometry, before: ContactMemory, dt: f64) -> ContactOutcome {
        self.law::<false>(g, before, dt)
    }

    /// The whole law, with the slip interval of a first step and the Coulomb truncation.
    #[inline(always)]
    pub fn evaluate_exact(
        &self,
        g: &ContactGeometry,
        before: ContactMemory,
        dt: f64,
    ) -> ContactOutcome {
        self.law::<true>(g, before, dt)
    }

    /// Bridge, Hertz factor, normal force, slip, tangential force, then force and torques;
    /// the branches of the contact are selects, so both variants give the same bits where
    /// `needs_exact` is false.
    #[inline(always)]
    fn law<const EXACT: bool>(
        &self,
        g: &ContactGeometry,
        before: ContactMemory,
        dt: f64,
    ) -> ContactOutcome {
        let law = &self.spring_dashpot;
        let (attraction, bridge, friction_load) = match &self.bridge {
            Some(b) => {
                let outcome = bridge_force(b, -g.overlap, before.bridge);
                (outcome.attraction, outcome.bridge, b.friction_load)
            }
            None => (0.0, false, FrictionLoad::Elastic),
        };

        // The touching branch, evaluated always and selected below.
        let relative_overlap = g.overlap / g.diameter;
        // One square root whichever the reading: the argument is selected, not the factor.
        let factor = contact_factor(
            law.law,
            hertz_argument(law.hertz_scale, g.overlap, g.diameter, g.effective_radius),
        );
        let f_n = normal_force(law, factor, g.overlap, g.normal_velocity, g.effective_mass);
        let first_step = is_first_step(before.shear_displacement, g.overlap, g.normal_velocity, dt);
        let slip_time = if EXACT {
            slip_interval(before.shear_displacement, g.overlap, g.normal_velocity, dt)
        } else {
            dt
        };
        let t = tangential::<EXACT>(
            law,
            factor,
            before.shear_displacement,
            g.tangential_velocity,
            g.effective_mass,
            friction_load.normal_load(f_n, attraction),
            slip_time,
        );

        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN counts as touching
        let touching = !(g.overlap <= 0.0);
        let (nx, ny) = (g.normal_x, g.normal_y);
        let (tx, ty) = (-ny, nx);
        let along_normal = if touching {
            f_n - attraction
        } else {
            -attraction
        };
        let along_tangent = if touching { t.force } else { 0.0 };
        ContactOutcome {
            force_x: if touching {
                nx * along_normal + tx * along_tangent
            } else {
                nx * along_normal
            },
            force_y: if touching {
                ny * along_normal + ty * along_tangent
            } else {
                ny * along_normal
            },
            torque_i: if touching { -g.arm_i * t.force } else { 0.0 },
            torque_j: if touching { -g.arm_j * t.force } else { 0.0 },
            shear_displacement: if touching { t.shear_displacement } else { 0.0 },
            bridge,
            touching,
            sliding: touching && t.sliding,
            relative_overlap,
            needs_exact: !EXACT && touching && (t.sliding || first_step),
        }
    }
}
