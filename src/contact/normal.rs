//! Normal force of a spring–dashpot contact.

use super::SpringDashpot;

/// Normal force on i along `n`, positive when repulsive:
/// `F_n = f (k_n δ − γ_n m_eff u_n)`, with `f = sqrt(δ/d)` (Hertz) or 1 (linear), the
/// overlap `δ > 0` and the normal relative velocity `u_n = (v_i − v_j)·n` (negative while
/// the disks approach). Unclamped, the damping term can make `F_n` attractive at the end of
/// a contact; with `clamp_normal` it is held at zero instead.
#[inline]
pub fn normal_force(
    law: &SpringDashpot,
    contact_factor: f64,
    overlap: f64,
    normal_velocity: f64,
    effective_mass: f64,
) -> f64 {
    let force = contact_factor
        * (law.normal_stiffness * overlap - law.normal_damping * effective_mass * normal_velocity);
    if law.clamp_normal {
        force.max(0.0)
    } else {
        force
    }
}
