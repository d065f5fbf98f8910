//! One impact run with the engine: two free disks head-on, or one disk against the wall,
//! measured step by step. `swirl collide` and the impact cases of the validation suite
//! call this code.

use crate::config::{Config, NormalLaw};
use crate::engine::contact::HertzScale;
use crate::engine::state::{Disks, World};
use crate::engine::step::Stepper;
use crate::Vec2;

/// Radius of the resting container used for impacts: so large that the wall is flat over a
/// contact (the normal turns by `v_t t_c / R ≈ 1e-6` rad while a disk slides on it).
pub const FLAT_WALL_RADIUS: f64 = 1e4;

/// What the moving disk hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// An identical free disk coming the other way (`m_eff = m/2`).
    Disk,
    /// The container's wall, resting (`m_eff = m`).
    Wall,
}

/// The initial state of one impact.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactSetup {
    /// Laws and parameters; the drive and the bottom drag are switched off.
    pub config: Config,
    pub target: Target,
    /// Normal approach speed (relative speed for a pair).
    pub speed: f64,
    /// Incidence angle from the normal, in degrees: the tangential velocity is
    /// `speed · tan(angle)`, so the normal speed stays `speed`.
    pub angle_deg: f64,
    /// Initial spin of the moving disk (for a pair, the first disk; the second has none).
    pub spin: f64,
    /// Where in a step the contact begins, in [0, 1): the initial gap is
    /// `speed · dt · (2 + phase)`.
    pub phase: f64,
    /// The partner disk's diameter as a multiple of the moving disk's (pairs only; 1 for
    /// identical disks). Its mass scales with its area, as for disks of one material.
    pub partner_size: f64,
}

impl ImpactSetup {
    pub fn new(config: &Config, target: Target, speed: f64) -> ImpactSetup {
        ImpactSetup {
            config: config.clone(),
            target,
            speed,
            angle_deg: 0.0,
            spin: 0.0,
            phase: 0.5,
            partner_size: 1.0,
        }
    }

    /// Diameters and masses of the moving disk and of its partner (pairs).
    pub fn disks(&self) -> ((f64, f64), (f64, f64)) {
        let (sigma, m) = (
            self.config.system.disk_diameter,
            self.config.system.disk_mass,
        );
        let k = self.partner_size;
        ((sigma, m), (k * sigma, k * k * m))
    }

    /// The moving disk's share `m_2/(m_1 + m_2)` of the relative velocity, with the centre of
    /// mass of a pair at rest (1 at the wall).
    pub fn share(&self) -> f64 {
        let ((_, m1), (_, m2)) = self.disks();
        match self.target {
            Target::Disk => m2 / (m1 + m2),
            Target::Wall => 1.0,
        }
    }

    /// The effective mass of the contact.
    pub fn effective_mass(&self) -> f64 {
        let ((_, m1), (_, m2)) = self.disks();
        match self.target {
            Target::Disk => m1 * m2 / (m1 + m2),
            Target::Wall => m1,
        }
    }

    /// Positions and velocities at the start, the first disk moving towards the wall, whose
    /// point of contact lies at `(0, −wall_offset)`, or towards its partner, the pair's
    /// centre of mass at rest at the origin: the gap `speed · dt · (2 + phase)` before the
    /// touch. `run_impact` and the LAMMPS cross-check start from this state.
    pub fn initial_state(&self, wall_offset: f64) -> (Vec<Vec2>, Vec<Vec2>) {
        let dt = self.config.time_step();
        let v_n = self.speed;
        let v_t = v_n * self.angle_deg.to_radians().tan();
        let gap = v_n * dt * (2.0 + self.phase);
        let radius = 0.5 * self.config.system.disk_diameter;
        let ((s1, _), (s2, _)) = self.disks();
        let share = self.share();
        match self.target {
            Target::Wall => {
                let y = -(wall_offset - radius) + gap;
                (vec![Vec2::new(0.0, y)], vec![Vec2::new(v_t, -v_n)])
            }
            Target::Disk => {
                // For equal disks: ±½ of the gap and of the velocities.
                let distance = 0.5 * (s1 + s2) + gap;
                (
                    vec![
                        Vec2::new(0.0, share * distance),
                        Vec2::new(0.0, -(1.0 - share) * distance),
                    ],
                    vec![
                        Vec2::new(share * v_t, -share * v_n),
                        Vec2::new(-(1.0 - share) * v_t, (1.0 - share) * v_n),
                    ],
                )
            }
        }
    }

    /// The normal law of the contact, as the reference solvers see it.
    pub fn normal_contact(&self) -> super::reference::NormalContact {
        let params = match self.target {
            Target::Disk => &self.config.particle,
            Target::Wall => &self.config.wall,
        };
        // The reference writes the Hertz factor as sqrt(δ/ℓ): ℓ = d for the paper's reading,
        // ℓ = 1/R_eff for sqrt(δ R_eff) (R_eff = σ/4 for equal disks, σ/2 at the wall).
        let ((s1, _), (s2, _)) = self.disks();
        let (contact, r_eff) = match self.target {
            Target::Disk => (0.5 * (s1 + s2), 0.25 * s1 * s2 / (0.5 * (s1 + s2))),
            Target::Wall => (s1, 0.5 * s1),
        };
        let diameter = match self.config.contact.hertz_scale {
            HertzScale::Diameter => contact,
            HertzScale::EffectiveRadius => 1.0 / r_eff,
        };
        super::reference::NormalContact {
            law: self.config.contact.normal_law,
            stiffness: params.normal_stiffness,
            damping: params.normal_damping,
            effective_mass: self.effective_mass(),
            diameter,
            clamped: self.config.contact.clamp_normal,
            attraction: 0.0,
        }
    }
}

/// What one impact did, measured from the engine's steps.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImpactOutcome {
    /// Time from first touch to the end of the force, both interpolated linearly between
    /// steps: the touch from the free flight before it (exact), the end from the last step
    /// with a force and the first without (the zero of `δ`, or of `k δ + γ m δ'` when the
    /// force is clamped).
    pub duration: f64,
    /// Steps with a nonzero contact force.
    pub contact_steps: u64,
    pub time_step: f64,
    /// `e_n = −u_n'/u_n`.
    pub normal_restitution: f64,
    /// `e_t = v_t'/v_t` of the moving disk's centre (`None` without tangential velocity).
    pub tangential_restitution: Option<f64>,
    /// Contact-point slip before and after, `u = v_t + ω r` (relative, for a pair).
    pub slip_before: f64,
    pub slip_after: f64,
    /// Spin of the moving disk after the impact.
    pub spin_after: f64,
    /// Tangential velocity of the moving disk after the impact.
    pub tangential_velocity_after: f64,
    /// Largest overlap over the steps.
    pub max_overlap: f64,
    /// Kinetic energy (translation and rotation, all disks) before and after.
    pub energy_before: f64,
    pub energy_after: f64,
    /// Some step truncated the tangential force at the Coulomb limit.
    pub slid: bool,
}

/// Run one impact with the engine's stepper and measure it.
pub fn run_impact(setup: &ImpactSetup) -> ImpactOutcome {
    let mut config = setup.config.clone();
    config.drive.amplitude = 0.0;
    config.bottom.damping = 0.0;
    config.external.acceleration = [0.0, 0.0];
    config.capillary.wet = false;
    config.system.container_radius = FLAT_WALL_RADIUS;
    let sigma = config.system.disk_diameter;
    let radius = 0.5 * sigma;
    let dt = config.time_step();
    let v_n = setup.speed;
    let v_t = v_n * setup.angle_deg.to_radians().tan();
    let gap = v_n * dt * (2.0 + setup.phase);
    let m_eff = setup.effective_mass();
    let contact = setup.normal_contact();

    // Normal along +y from the target to the moving disk; tangent along +x. The slip of the
    // moving disk's contact point (at −r ŷ) is u = v_x + ω r.
    let ((s1, _), (s2, m2)) = setup.disks();
    let contact_distance = 0.5 * (s1 + s2);
    let share = setup.share();
    let (positions, velocities) = setup.initial_state(FLAT_WALL_RADIUS);
    config.system.disks = positions.len();
    let mut disks = Disks::at_rest(positions, sigma, config.system.disk_mass);
    if setup.target == Target::Disk {
        disks.diameter[1] = s2;
        disks.mass[1] = m2;
    }
    disks.velocity = velocities;
    disks.spin[0] = setup.spin;
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);

    let overlap = |w: &World| -> (f64, f64) {
        let d = &w.disks;
        match setup.target {
            Target::Wall => {
                let rho = d.position[0].norm();
                let normal = -d.position[0] / rho;
                (rho + radius - FLAT_WALL_RADIUS, -d.velocity[0].dot(&normal))
            }
            Target::Disk => {
                let s = d.position[0] - d.position[1];
                let r = s.norm();
                (
                    contact_distance - r,
                    -(d.velocity[0] - d.velocity[1]).dot(&(s / r)),
                )
            }
        }
    };
    let slip = |w: &World| -> f64 {
        let d = &w.disks;
        match setup.target {
            Target::Wall => d.velocity[0].x + d.spin[0] * radius,
            Target::Disk => {
                (d.velocity[0].x - d.velocity[1].x) + 0.5 * (s1 * d.spin[0] + s2 * d.spin[1])
            }
        }
    };
    let end_function = |delta: f64, rate: f64| -> f64 {
        if contact.clamped {
            contact.stiffness * delta + contact.damping * m_eff * rate
        } else {
            delta
        }
    };
    let energy = |w: &World| w.disks.kinetic_energy() + w.disks.rotational_energy();

    let energy_before = energy(&world);
    let slip_before = slip(&world);
    // Free flight is exact: the touch time follows from the initial gap.
    let touch = gap / v_n;
    let mut last_force: Option<(f64, f64)> = None;
    let mut end = None;
    let mut contact_steps = 0;
    let mut max_overlap: f64 = 0.0;
    let mut slid = false;
    let max_steps = (100.0 / dt) as u64;
    while world.step < max_steps {
        stepper.step(&mut world);
        let (delta, rate) = overlap(&world);
        let t = world.time();
        max_overlap = max_overlap.max(delta);
        let force_on = delta > 0.0 && (!contact.clamped || end_function(delta, rate) > 0.0);
        slid |= delta > 0.0 && step_slid(&stepper, &setup.target);
        if force_on {
            contact_steps += 1;
            last_force = Some((t, end_function(delta, rate)));
        } else if let Some((t_prev, g_prev)) = last_force {
            let g = end_function(delta, rate);
            let g = if contact.clamped && delta <= 0.0 {
                g.min(0.0)
            } else {
                g
            };
            end = Some(t_prev + dt * g_prev / (g_prev - g));
            break;
        }
    }
    // A few steps of free flight after the contact (nothing changes, but a clamped contact
    // may still overlap slightly after its force ends).
    for _ in 0..3 {
        stepper.step(&mut world);
    }
    let end = end.unwrap_or(f64::NAN);
    let (_, rate_after) = overlap(&world);
    let d = &world.disks;
    let moving_v_t = d.velocity[0].x;
    let v_t_before = share * v_t;
    ImpactOutcome {
        duration: end - touch,
        contact_steps,
        time_step: dt,
        normal_restitution: -rate_after / v_n,
        tangential_restitution: (v_t != 0.0).then(|| moving_v_t / v_t_before),
        slip_before,
        slip_after: slip(&world),
        spin_after: d.spin[0],
        tangential_velocity_after: moving_v_t,
        max_overlap,
        energy_before,
        energy_after: energy(&world),
        slid,
    }
}

/// Whether the current step's tangential force sits at the Coulomb limit, as the step
/// statistics report it.
fn step_slid(stepper: &Stepper, target: &Target) -> bool {
    match target {
        Target::Wall => stepper.stats.wall_sliding > 0,
        Target::Disk => stepper.stats.sliding > 0,
    }
}

/// The normal law's name as `swirl collide` spells it.
pub fn law_name(law: NormalLaw) -> &'static str {
    match law {
        NormalLaw::Hertz => "hertz",
        NormalLaw::Linear => "linear",
    }
}
