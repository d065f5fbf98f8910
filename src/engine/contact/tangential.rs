//! Tangential force with a history spring and Coulomb truncation.

use super::SpringDashpot;
use crate::engine::lanes::Real;

/// The tangential force of one step and the contact's new shear displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialOutcome<R: Real = f64> {
    /// Force on i along the tangent `t`.
    pub force: R,
    /// Shear displacement `ξ` after this step.
    pub shear_displacement: R,
    /// The Coulomb limit is exceeded: the force is truncated.
    pub sliding: R::Mask,
}

/// A contact's first step: no stored shear and an overlap smaller than one step of normal
/// approach, `ξ = 0 and δ < |u_n| dt`. The touch then happened partway through the step.
#[inline(always)]
pub fn is_first_step<R: Real>(
    shear_before: R,
    overlap: R,
    normal_velocity: R,
    time_step: f64,
) -> R::Mask {
    shear_before.eq(R::splat(0.0)) & overlap.lt(normal_velocity.abs() * R::splat(time_step))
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
///
/// On lanes, the first step's interval is computed in every lane of a group that has a
/// first step and selected where it applies; a group without one skips the division.
#[inline(always)]
pub fn slip_interval<R: Real>(
    shear_before: R,
    overlap: R,
    normal_velocity: R,
    time_step: f64,
) -> R {
    let first = is_first_step(shear_before, overlap, normal_velocity, time_step);
    if R::any(first) {
        R::select(first, overlap / normal_velocity.abs(), R::splat(time_step))
    } else {
        R::splat(time_step)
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
///
/// On lanes, the truncated force and shear are computed in every lane of a group that has
/// a sliding contact and selected where it slides, so that sliding contacts stay in the
/// vector lanes; a group without one skips the two divisions.
#[inline(always)]
pub fn tangential_force<R: Real>(
    law: &SpringDashpot,
    contact_factor: R,
    shear_before: R,
    tangential_velocity: R,
    effective_mass: R,
    normal_force: R,
    slip_time: R,
) -> TangentialOutcome<R> {
    let zero = R::splat(0.0);
    let shear = shear_before + tangential_velocity * slip_time;
    let dashpot = R::splat(law.tangential_damping) * effective_mass * tangential_velocity;
    let trial = contact_factor * (R::splat(-law.tangential_stiffness) * shear - dashpot);
    let limit = R::splat(law.friction) * normal_force.abs();
    let sliding = trial.abs().gt(limit);
    if !R::any(sliding) {
        return TangentialOutcome {
            force: trial,
            shear_displacement: shear,
            sliding,
        };
    }
    let truncated = limit.copysign(trial);
    let rescaled = R::select(
        contact_factor.gt(zero),
        -(truncated / contact_factor + dashpot) / R::splat(law.tangential_stiffness),
        zero,
    );
    TangentialOutcome {
        force: R::select(sliding, truncated, trial),
        shear_displacement: R::select(sliding, rescaled, shear),
        sliding,
    }
}
