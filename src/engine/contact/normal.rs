//! Normal force of a spring–dashpot contact, and the factor that makes it Hertzian.

use super::SpringDashpot;
use crate::engine::lanes::Real;
use serde::{Deserialize, Serialize};

/// Which normal force law. The paper's model is `hertz`, unclamped; `linear` is kept for
/// validation against closed forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalLaw {
    /// `F = sqrt(δ/d) (k δ − γ m_eff u)` — the paper's law.
    Hertz,
    /// `F = k δ − γ m_eff u` — the linear spring–dashpot, for validation.
    Linear,
}

/// Which length makes the Hertz factor dimensionless: the paper writes `sqrt(δ/d)` with the
/// contact's diameter `d`; LAMMPS's `hertz/history` (the model the paper cites) writes
/// `sqrt(δ R_eff)` with `R_eff = R_i R_j/(R_i + R_j)` (`R_i` at the wall), lengths in the
/// configuration's unit. With `σ = 1` the second is `1/2` of the first for a pair and
/// `1/sqrt(2)` at the wall, so the same `k_n` and `γ_n` make softer, less damped contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HertzScale {
    /// `sqrt(δ/d)`: the paper's text and the default.
    Diameter,
    /// `sqrt(δ R_eff)`: LAMMPS's Hertz prefactor, as an alternative reading.
    EffectiveRadius,
}

/// The argument of [`contact_factor`]'s square root under a reading of the Hertz factor:
/// `δ/d` or `δ R_eff`.
#[inline(always)]
pub fn hertz_argument<R: Real>(
    scale: HertzScale,
    overlap: R,
    diameter: R,
    effective_radius: R,
) -> R {
    match scale {
        HertzScale::Diameter => overlap / diameter,
        HertzScale::EffectiveRadius => overlap * effective_radius,
    }
}

/// The factor that multiplies both springs and both dashpots, given the Hertz argument of
/// [`hertz_argument`] (`δ/d` under the paper's reading, `δ R_eff` under the effective-radius
/// one): its square root for the Hertz law, 1 for the linear one. `d` is the contact's
/// diameter (`(σ_i + σ_j)/2` for a pair, `σ_i` at the wall).
#[inline(always)]
pub fn contact_factor<R: Real>(law: NormalLaw, hertz_argument: R) -> R {
    match law {
        NormalLaw::Hertz => hertz_argument.sqrt(),
        NormalLaw::Linear => R::splat(1.0),
    }
}

/// Normal force on i along `n`, positive when repulsive:
/// `F_n = f (k_n δ − γ_n m_eff u_n)`, with the factor `f` of [`contact_factor`], the
/// overlap `δ > 0` and the normal relative velocity `u_n = (v_i − v_j)·n` (negative while
/// the disks approach). Unclamped, the damping term can make `F_n` attractive at the end of
/// a contact; with `clamp_normal` it is held at zero instead (`+0` for a force that is not
/// positive, NaN included).
#[inline(always)]
pub fn normal_force<R: Real>(
    law: &SpringDashpot,
    contact_factor: R,
    overlap: R,
    normal_velocity: R,
    effective_mass: R,
) -> R {
    let force = contact_factor
        * (R::splat(law.normal_stiffness) * overlap
            - R::splat(law.normal_damping) * effective_mass * normal_velocity);
    if law.clamp_normal {
        force.positive_part()
    } else {
        force
    }
}

/// `dF_n/dδ` of the elastic part at overlap `δ`, given the contact factor `f` there: the
/// factor grows as `sqrt(δ)` under both Hertz readings, so `3/2 f k_n`; `k_n` for the linear
/// law. The linear theory of a packing (validation case 15) and the health check's
/// resolution limit read it.
#[inline]
pub fn normal_stiffness(law: NormalLaw, stiffness: f64, contact_factor: f64) -> f64 {
    match law {
        NormalLaw::Hertz => 1.5 * contact_factor * stiffness,
        NormalLaw::Linear => stiffness,
    }
}

/// The elastic energy `∫ f k_n δ dδ` the normal spring holds at overlap `δ`: `2/5 f k_n δ²`
/// (Hertz) or `k_n δ²/2` (linear).
#[inline]
pub fn normal_elastic_energy(
    law: NormalLaw,
    stiffness: f64,
    contact_factor: f64,
    overlap: f64,
) -> f64 {
    let share = match law {
        NormalLaw::Hertz => 0.4,
        NormalLaw::Linear => 0.5,
    };
    share * contact_factor * stiffness * overlap * overlap
}
