//! Tangential force with a history spring and Coulomb truncation.

use super::SpringDashpot;

/// The tangential force of one step and the contact's new shear displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialOutcome {
    /// Force on i along the tangent `t`.
    pub force: f64,
    /// Shear displacement `ξ` after this step.
    pub shear_displacement: f64,
    /// The Coulomb limit is exceeded: the force is (or, untruncated, must be) truncated.
    pub sliding: bool,
}

/// A contact's first step: no stored shear and an overlap smaller than one step of normal
/// approach, `ξ = 0 and δ < |u_n| dt`. The touch then happened partway through the step.
#[inline(always)]
pub fn is_first_step(
    shear_before: f64,
    overlap: f64,
    normal_velocity: f64,
    time_step: f64,
) -> bool {
    shear_before == 0.0 && overlap < normal_velocity.abs() * time_step
}

/// How long the contact has slipped during the last step: `dt`, except on a contact's first
/// step ([`is_first_step`]), where the overlap measures the time since the touch,
/// `δ/|u_n|` (exact for the free flight before it), so the spring starts from the touch
/// like the overlap does.
///
/// Without this the first step loads the spring with a whole step of slip while the normal
/// spring holds only the part after the touch: a first-order error in the tangential
/// rebound of about 1e-3 in `e_t` at `dt = t_c/50` (validation case 05). A contact whose
/// stored shear happens to be exactly zero mid-contact is unaffected unless
/// `δ < |u_n| dt`, i.e. unless it is within one step of its surface.
#[inline(always)]
pub fn slip_interval(shear_before: f64, overlap: f64, normal_velocity: f64, time_step: f64) -> f64 {
    if is_first_step(shear_before, overlap, normal_velocity, time_step) {
        overlap / normal_velocity.abs()
    } else {
        time_step
    }
}

/// Tangential force on i along `t` for one step of a contact's life.
///
/// The shear displacement grows by the contact-point slip over the step's contact time
/// (`slip_time`, see [`slip_interval`]), `ξ ← ξ + u_t Δt`; the trial force
/// is `F_t = f (−k_t ξ − γ_t m_eff u_t)`. When `|F_t| > μ |F_n|` (the whole normal force,
/// spring plus dashpot), the force is set to `μ |F_n| sign(F_t)` and `ξ` rescaled so that
/// spring plus dashpot give exactly that force, `ξ = −(F_t/f + γ_t m_eff u_t)/k_t`. This
/// rescaling cannot create energy in oblique impacts (docs/VALIDATION.md §4.3), unlike
/// setting the spring alone to the limit whenever the dashpot causes the excess.
#[inline(always)]
pub fn tangential_force(
    law: &SpringDashpot,
    contact_factor: f64,
    shear_before: f64,
    tangential_velocity: f64,
    effective_mass: f64,
    normal_force: f64,
    slip_time: f64,
) -> TangentialOutcome {
    tangential::<true>(
        law,
        contact_factor,
        shear_before,
        tangential_velocity,
        effective_mass,
        normal_force,
        slip_time,
    )
}

/// The tangential law; with `TRUNCATE = false` a sliding contact keeps its trial force and
/// is only flagged (`sliding`), for the branch-free batch, which redoes such contacts with
/// `TRUNCATE = true`.
#[inline(always)]
pub(crate) fn tangential<const TRUNCATE: bool>(
    law: &SpringDashpot,
    contact_factor: f64,
    shear_before: f64,
    tangential_velocity: f64,
    effective_mass: f64,
    normal_force: f64,
    slip_time: f64,
) -> TangentialOutcome {
    let shear = shear_before + tangential_velocity * slip_time;
    let dashpot = law.tangential_damping * effective_mass * tangential_velocity;
    let trial = contact_factor * (-law.tangential_stiffness * shear - dashpot);
    let limit = law.friction * normal_force.abs();
    let sliding = trial.abs() > limit;
    if TRUNCATE && sliding {
        let force = limit.copysign(trial);
        let shear = if contact_factor > 0.0 {
            -(force / contact_factor + dashpot) / law.tangential_stiffness
        } else {
            0.0
        };
        TangentialOutcome {
            force,
            shear_displacement: shear,
            sliding,
        }
    } else {
        TangentialOutcome {
            force: trial,
            shear_displacement: shear,
            sliding,
        }
    }
}
