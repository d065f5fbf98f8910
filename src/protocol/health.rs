//! Numerical health of a run: what stops it, with a message a user can act on.

use crate::config::Config;
use crate::engine::contact::{normal_elastic_energy, normal_stiffness, NormalLaw, SpringDashpot};
use crate::engine::state::World;
use crate::engine::stats::StepStats;
use serde::{Deserialize, Serialize};

/// What went wrong, where and when.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HealthProblem {
    pub step: u64,
    pub time: f64,
    /// The disk at fault, 1-based as in the XYZ files.
    pub disk: usize,
    pub message: String,
}

impl std::fmt::Display for HealthProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {} (t = {:.6}): disk {}: {}",
            self.step, self.time, self.disk, self.message
        )
    }
}

pub use crate::engine::contact::PAIR_ADDITIVE_OVERLAP;

/// The largest `ω·dt` of one contact's stiffest mode that the health check lets pass:
/// `2/√6 ≈ 0.816`. Velocity Verlet is stable for `ω·dt < 2`; a disk pressed by six
/// neighbours at the same overlap has its highest frequency at most `√6` times the single
/// contact's (Gershgorin's bound on its row of the dynamical matrix), so below `2/√6` even
/// that disk stays stable.
pub const MAX_OMEGA_DT: f64 = 0.816_496_580_927_726;

/// What the health check compares each step with, worked out once per run from the laws,
/// the time step and the disks' largest diameter and smallest mass: the overlap limit and the overlap at which a contact
/// would stop being resolved. The common case is two comparisons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthLimits {
    /// `numerics.max_overlap`, a fraction of the contact's diameter.
    pub max_overlap: f64,
    /// Relative overlap of a pair and of a wall contact at which `ω·dt` reaches
    /// [`MAX_OMEGA_DT`] (0 when it is reached at any overlap, infinite when never).
    pub pair_resolution_overlap: f64,
    pub wall_resolution_overlap: f64,
    pair: SpringDashpot,
    wall: SpringDashpot,
    time_step: f64,
    /// The diameter and mass the limits are worked out for (the largest diameter and the
    /// smallest mass of the disks, [`HealthLimits::of_disks`]).
    diameter: f64,
    mass: f64,
}

impl HealthLimits {
    /// The limits of `config` for contacts of disks of `diameter` and `mass`.
    pub fn new(config: &Config, diameter: f64, mass: f64) -> HealthLimits {
        let pair = config.pair_model().spring_dashpot;
        let wall = config.wall_model().spring_dashpot;
        let time_step = config.time_step();
        let resolution = |law: &SpringDashpot, d: f64, r_eff: f64, m_eff: f64| {
            // ω² grows as the contact factor f, which is proportional to sqrt(δ) for the
            // Hertz law and 1 for the linear one: solve ω(δ)·dt = MAX_OMEGA_DT for δ/d.
            let limit = (MAX_OMEGA_DT / time_step).powi(2);
            let at_one = contact_omega_squared(law, d, d, r_eff, m_eff);
            match law.law {
                NormalLaw::Linear if at_one > limit => 0.0,
                NormalLaw::Linear => f64::INFINITY,
                NormalLaw::Hertz => (limit / at_one).powi(2),
            }
        };
        HealthLimits {
            max_overlap: config.numerics.max_overlap,
            pair_resolution_overlap: resolution(&pair, diameter, diameter / 4.0, mass / 2.0),
            wall_resolution_overlap: resolution(&wall, diameter, diameter / 2.0, mass),
            pair,
            wall,
            time_step,
            diameter,
            mass,
        }
    }

    /// The limits for a set of disks, bounds that hold for every pair of them and every disk
    /// at the wall: the largest diameter with the smallest mass. `ω²` of a contact grows with
    /// its contact factor and falls with its effective mass; under `sqrt(δ/d)` the factor at
    /// a given relative overlap does not depend on the size, but under `sqrt(δ R_eff)` it
    /// grows with it, so that the smallest disk (the bound once used) would let a larger,
    /// equally heavy pair pass unresolved.
    pub fn of_disks(config: &Config, diameters: &[f64], masses: &[f64]) -> HealthLimits {
        let largest = diameters.iter().copied().fold(0.0, f64::max);
        let lightest = masses.iter().copied().fold(f64::INFINITY, f64::min);
        HealthLimits::new(config, largest, lightest)
    }

    /// The limits for the disks of `config` itself (`system.disk_diameter`, `disk_mass`).
    pub fn of_config(config: &Config) -> HealthLimits {
        HealthLimits::new(config, config.system.disk_diameter, config.system.disk_mass)
    }

    /// Whether a run whose largest overlaps were `pair` and `wall` (fractions of the
    /// contact's diameter) passed these limits at every step.
    pub fn admit(&self, pair: f64, wall: f64) -> bool {
        pair <= self.max_overlap.min(self.pair_resolution_overlap)
            && wall <= self.max_overlap.min(self.wall_resolution_overlap)
    }

    /// Why an overlap of `relative` (a fraction of `d`) fails, for the message; `None` when
    /// it passes. `wall` picks the wall's law and geometry.
    fn judge(&self, relative: f64, wall: bool, container_speed: f64) -> Option<String> {
        let (law, d, r_eff, m_eff, resolution, stiffness) = if wall {
            let d = self.diameter;
            (
                &self.wall,
                d,
                d / 2.0,
                self.mass,
                self.wall_resolution_overlap,
                "wall",
            )
        } else {
            let d = self.diameter;
            (
                &self.pair,
                d,
                d / 4.0,
                self.mass / 2.0,
                self.pair_resolution_overlap,
                "particle",
            )
        };
        let overlap = relative * d;
        if relative > resolution {
            let omega_dt =
                contact_omega_squared(law, overlap, d, r_eff, m_eff).sqrt() * self.time_step;
            return Some(format!(
                "at that overlap the contact's stiffest mode has ω·dt = {omega_dt:.3} \
                 ({:.1} steps per half oscillation), beyond {MAX_OMEGA_DT:.3} = 2/√6, where \
                 velocity Verlet can go unstable for a disk pressed by six neighbours: the \
                 integration is blowing up. The time step is too large for the stiffness \
                 (numerics.time_step or numerics.steps_per_contact, {stiffness}.normal_stiffness)",
                std::f64::consts::PI / omega_dt
            ));
        }
        if relative > self.max_overlap {
            // The head-on approach speed whose kinetic energy the law stores in this overlap.
            let energy = elastic_energy(law, overlap, d, r_eff);
            let speed = (2.0 * energy / m_eff).sqrt();
            return Some(format!(
                "beyond numerics.max_overlap = {:.4}, where pair-additive contacts stop \
                 describing disks (the default (2 − √3)/2 is where the contact regions of six \
                 close-packed neighbours meet). The integration is resolved (ω·dt below \
                 {MAX_OMEGA_DT:.3}); the contact law itself stores this overlap for a head-on \
                 approach at {speed:.3} ({:.2} times the container's speed {container_speed:.3}): \
                 the contacts are too soft for this drive ({stiffness}.normal_stiffness)",
                self.max_overlap,
                speed / container_speed
            ));
        }
        None
    }
}

/// `ω²` of a contact's stiffest mode at overlap `δ`: `max(dF_n/dδ, 3 f k_t)/m_eff`. The
/// normal stiffness of `F_n = f k_n δ` with `f ∝ sqrt(δ)` (Hertz) is `3/2 f k_n`, `k_n` for the
/// linear law; the tangential spring `f k_t` acts on the contact-point slip, whose effective
/// mass is `m_eff/3` for uniform disks (`1/m + σ²/(4I) = 3/m` for each disk).
pub fn contact_omega_squared(
    law: &SpringDashpot,
    overlap: f64,
    diameter: f64,
    effective_radius: f64,
    effective_mass: f64,
) -> f64 {
    let f = law.contact_factor(overlap, diameter, effective_radius);
    normal_stiffness(law.law, law.normal_stiffness, f).max(3.0 * f * law.tangential_stiffness)
        / effective_mass
}

/// Elastic energy the normal spring holds at overlap `δ`: `∫ f k_n δ dδ`, that is
/// `2/5 f k_n δ²` (Hertz) or `k_n δ²/2` (linear).
pub fn elastic_energy(
    law: &SpringDashpot,
    overlap: f64,
    diameter: f64,
    effective_radius: f64,
) -> f64 {
    let f = law.contact_factor(overlap, diameter, effective_radius);
    normal_elastic_energy(law.law, law.normal_stiffness, f, overlap)
}

/// Check the state after a step: every position and velocity finite, no disk outside the
/// container, and no pair or wall overlap that fails [`HealthLimits`]: one the time step does
/// not resolve (a numerical blow-up) or one beyond `numerics.max_overlap` (contacts too soft
/// for the drive). A violent drive may press disks deeper than a few per cent of a diameter:
/// the Hertz law predicts it, and it passes. The common case costs one pass of additions over
/// the disks.
pub fn check(world: &World, stats: &StepStats, limits: &HealthLimits) -> Option<HealthProblem> {
    let d = &world.disks;
    let sum: f64 = d
        .position
        .iter()
        .zip(&d.velocity)
        .map(|(p, v)| p.x + p.y + v.x + v.y)
        .sum::<f64>()
        + d.spin.iter().sum::<f64>();
    let problem = |disk: usize, message: String| {
        Some(HealthProblem {
            step: world.step,
            time: world.time(),
            disk: disk + 1,
            message,
        })
    };
    if !sum.is_finite() {
        let i = (0..d.len())
            .find(|&i| {
                !(d.position[i].x.is_finite()
                    && d.position[i].y.is_finite()
                    && d.velocity[i].x.is_finite()
                    && d.velocity[i].y.is_finite()
                    && d.spin[i].is_finite())
            })
            .unwrap_or(0);
        return problem(
            i,
            format!(
                "position, velocity or spin is not finite (x = ({}, {}), v = ({}, {}), ω = {}); \
                 the integration blew up: the time step is probably too large for the \
                 stiffness (numerics.time_step, *.normal_stiffness), or a mass or diameter is \
                 tiny",
                d.position[i].x, d.position[i].y, d.velocity[i].x, d.velocity[i].y, d.spin[i]
            ),
        );
    }
    if stats.outside > 0 {
        let c = world.container.centre(world.time());
        let i = (0..d.len())
            .find(|&i| (d.position[i] - c).norm() > world.container.radius)
            .unwrap_or(0);
        return problem(
            i,
            format!(
                "its centre lies {:.4} from the container centre, outside the wall (R = {}); \
                 the wall is too soft for the impact speed (wall.normal_stiffness) or the time \
                 step too large",
                (d.position[i] - c).norm(),
                world.container.radius
            ),
        );
    }
    let container_speed =
        2.0 * std::f64::consts::PI * world.container.amplitude / world.container.period;
    if stats.max_pair_overlap > limits.max_overlap.min(limits.pair_resolution_overlap) {
        let (mut worst, mut at) = (0.0, (0, 0));
        for e in &world.pairs.entries {
            let (i, j) = (e.lo as usize, e.hi as usize);
            let contact = 0.5 * (d.diameter[i] + d.diameter[j]);
            let overlap = (contact - (d.position[i] - d.position[j]).norm()) / contact;
            if overlap > worst {
                worst = overlap;
                at = (i, j);
            }
        }
        let why = limits
            .judge(stats.max_pair_overlap, false, container_speed)
            .unwrap_or_default();
        return problem(
            at.0,
            format!(
                "overlaps disk {} by {:.4} of a diameter; {why}",
                at.1 + 1,
                worst.max(stats.max_pair_overlap)
            ),
        );
    }
    if stats.max_wall_overlap > limits.max_overlap.min(limits.wall_resolution_overlap) {
        let c = world.container.centre(world.time());
        let (i, overlap) = (0..d.len())
            .map(|i| {
                let o = ((d.position[i] - c).norm() + 0.5 * d.diameter[i] - world.container.radius)
                    / d.diameter[i];
                (i, o)
            })
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        let why = limits
            .judge(stats.max_wall_overlap, true, container_speed)
            .unwrap_or_default();
        return problem(
            i,
            format!("overlaps the wall by {overlap:.4} of its diameter; {why}"),
        );
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::contact::{normal_force, HertzScale};

    #[test]
    fn at_the_pair_additive_limit_the_lenses_of_six_neighbours_meet() {
        // Half-width of the overlap lens of two disks of radius R at overlap δ, against the
        // half-chord R sin 30° between the contact points of neighbours 60° apart.
        let r = 0.5;
        let delta = PAIR_ADDITIVE_OVERLAP * 2.0 * r;
        let half_width = (r * delta - delta * delta / 4.0).sqrt();
        approx::assert_relative_eq!(half_width, r * 0.5, max_relative = 1e-15);
        approx::assert_relative_eq!(PAIR_ADDITIVE_OVERLAP, (2.0 - 3f64.sqrt()) / 2.0);
        approx::assert_relative_eq!(MAX_OMEGA_DT, 2.0 / 6f64.sqrt());
    }

    #[test]
    fn the_contact_frequency_and_energy_are_those_of_the_normal_law() {
        // dF/dδ by a central difference (truncation ~h², h = 1e-5 δ: below 1e-9 relative)
        // and ∫F dδ by Simpson's rule on 2000 intervals (the integrand's δ^(3/2) makes the
        // error ~1e-10): both against the closed forms, for both readings and both laws.
        let config = Config::default();
        for scale in [HertzScale::Diameter, HertzScale::EffectiveRadius] {
            for law in [NormalLaw::Hertz, NormalLaw::Linear] {
                let mut k = config.pair_model().spring_dashpot;
                k.hertz_scale = scale;
                k.law = law;
                k.tangential_stiffness = 0.0;
                let (d, r_eff, m_eff, delta) = (1.0, 0.25, 0.5, 0.03);
                let force = |x: f64| normal_force(&k, k.contact_factor(x, d, r_eff), x, 0.0, m_eff);
                let h = 1e-5 * delta;
                let slope = (force(delta + h) - force(delta - h)) / (2.0 * h);
                approx::assert_relative_eq!(
                    contact_omega_squared(&k, delta, d, r_eff, m_eff),
                    slope / m_eff,
                    max_relative = 1e-8
                );
                let n = 2000;
                let w = delta / n as f64;
                let simpson: f64 = (0..=n)
                    .map(|i| {
                        let c = if i == 0 || i == n {
                            1.0
                        } else if i % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        };
                        c * force(i as f64 * w)
                    })
                    .sum::<f64>()
                    * w
                    / 3.0;
                approx::assert_relative_eq!(
                    elastic_energy(&k, delta, d, r_eff),
                    simpson,
                    max_relative = 1e-8
                );
            }
        }
    }

    #[test]
    fn the_resolution_overlap_is_where_omega_dt_reaches_the_limit() {
        let mut config = Config::default();
        config.numerics.time_step = Some(2e-3);
        config.numerics.allow_large_time_step = true;
        for scale in [HertzScale::Diameter, HertzScale::EffectiveRadius] {
            config.contact.hertz_scale = scale;
            let limits = HealthLimits::of_config(&config);
            let pair = config.pair_model().spring_dashpot;
            let wall = config.wall_model().spring_dashpot;
            let at = |k: &SpringDashpot, rel: f64, r_eff: f64, m_eff: f64| {
                contact_omega_squared(k, rel, 1.0, r_eff, m_eff).sqrt() * 2e-3
            };
            let p = limits.pair_resolution_overlap;
            let w = limits.wall_resolution_overlap;
            assert!(p > 0.0 && p < 1.0 && w > 0.0 && w < 1.0, "{p} {w}");
            approx::assert_relative_eq!(
                at(&pair, p, 0.25, 0.5),
                MAX_OMEGA_DT,
                max_relative = 1e-12
            );
            approx::assert_relative_eq!(at(&wall, w, 0.5, 1.0), MAX_OMEGA_DT, max_relative = 1e-12);
        }
        // The paper's time step resolves any overlap below the diameter itself.
        let paper = HealthLimits::of_config(&Config::default());
        assert!(paper.pair_resolution_overlap > 1.0 && paper.wall_resolution_overlap > 1.0);
        assert!(paper.admit(0.1, 0.1) && !paper.admit(0.14, 0.0) && !paper.admit(0.0, 0.14));
    }

    #[test]
    fn the_limits_of_unequal_disks_resolve_their_stiffest_pair() {
        // Bidisperse disks of equal mass under the effective-radius reading: the pair of the
        // two large disks is the stiffest at a given relative overlap. At the limits' pair
        // resolution overlap it must still be resolved (the smallest disk's limits let it
        // through at ω·dt = 0.816 · √1.4 ≈ 0.97: the factor sqrt(δ R_eff) at one relative
        // overlap grows as the size).
        let mut config = Config::default();
        config.numerics.time_step = Some(2e-3);
        config.numerics.allow_large_time_step = true;
        config.contact.hertz_scale = HertzScale::EffectiveRadius;
        let limits = HealthLimits::of_disks(&config, &[1.0, 1.4, 1.0], &[1.0, 1.0, 1.0]);
        let pair = config.pair_model().spring_dashpot;
        let wall = config.wall_model().spring_dashpot;
        for (d, r_eff, m_eff, rel, law) in [
            (1.4, 0.35, 0.5, limits.pair_resolution_overlap, &pair),
            (1.2, 1.4 / 4.8, 0.5, limits.pair_resolution_overlap, &pair),
            (1.0, 0.25, 0.5, limits.pair_resolution_overlap, &pair),
            (1.4, 0.7, 1.0, limits.wall_resolution_overlap, &wall),
            (1.0, 0.5, 1.0, limits.wall_resolution_overlap, &wall),
        ] {
            let omega_dt = contact_omega_squared(law, rel * d, d, r_eff, m_eff).sqrt() * 2e-3;
            assert!(
                omega_dt <= MAX_OMEGA_DT * (1.0 + 1e-12),
                "d = {d}: ω·dt = {omega_dt} at the limit {rel}"
            );
        }
        // Equal disks: the same limits as the configuration's own.
        assert_eq!(
            HealthLimits::of_disks(&config, &[1.0; 3], &[1.0; 3]),
            HealthLimits::of_config(&config)
        );
    }

    #[test]
    fn velocity_verlet_is_stable_below_omega_dt_2_and_not_above() {
        // The bound the resolution limit rests on, on the harmonic oscillator. Below 2 the
        // orbit stays on an ellipse whose excursion is 1/sqrt(1 − (ω·dt/2)²) ≈ 10 at 1.99;
        // above, it grows by a factor of about 1.2 per step.
        let amplitude_after = |omega_dt: f64| {
            let (mut x, mut v) = (1.0f64, 0.0f64);
            let (w2, dt) = (omega_dt * omega_dt, 1.0);
            for _ in 0..2000 {
                let a = -w2 * x;
                v += 0.5 * dt * a;
                x += dt * v;
                v += 0.5 * dt * (-w2 * x);
            }
            (x * x + v * v / w2).sqrt()
        };
        assert!(amplitude_after(1.99) < 20.0, "{}", amplitude_after(1.99));
        assert!(amplitude_after(2.01) > 1e10, "{}", amplitude_after(2.01));
    }
}
