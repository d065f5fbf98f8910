//! One time step of velocity Verlet, as a short list of named stages.
//!
//! Velocity-dependent forces (dashpots, the slip that loads the tangential springs, the
//! bottom drag) use the half-step velocities available when forces are computed, as LAMMPS
//! does: this lags the damping by dt/2 and makes impacts first order in dt (VALIDATION.md
//! §7). Forces are accumulated in a fixed order (pairs by key, then the wall and the bottom
//! disk by disk), so the same state gives the same bits.

use crate::config::Config;
use crate::contact::{
    bottom_drag, pair_interaction, wall_contact, BridgeLaw, PairHistory, PairKinematics, PairLaws,
    SpringDashpot, WallKinematics,
};
use crate::history::PairEntry;
use crate::neighbors::{CellGrid, VerletList};
use crate::state::World;
use crate::Vec2;

/// Counters of the last force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceStats {
    /// Disk pairs in contact (`δ > 0`).
    pub contacts: usize,
    /// Disks touching the wall.
    pub wall_contacts: usize,
    /// Live capillary bridges.
    pub bridges: usize,
    /// Largest pair overlap, in units of the contact's diameter.
    pub max_pair_overlap: f64,
    /// Largest wall overlap, in units of the disk's diameter.
    pub max_wall_overlap: f64,
    /// Disks whose centre lies outside the container.
    pub outside: usize,
}

/// Whether a force evaluation advances the contact history. Forces computed to set up a
/// run (or for output) must not change contact state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HistoryMode {
    Advance,
    Keep,
}

/// The laws, the neighbour machinery and scratch buffers; everything that persists lives in
/// `World`.
#[derive(Debug, Clone)]
pub struct Stepper {
    pub pair_laws: PairLaws,
    pub wall_law: SpringDashpot,
    pub bottom_damping: f64,
    /// Uniform body acceleration `g` (zero in the paper's model).
    pub body_acceleration: Vec2,
    pub verlet: VerletList,
    grid: CellGrid,
    candidates: Vec<(u32, u32)>,
    scratch: Vec<PairEntry>,
    pub stats: ForceStats,
    /// Pairs with history that a rebuild failed to keep (must stay 0).
    pub lost_history: usize,
}

impl Stepper {
    pub fn new(config: &Config) -> Stepper {
        let bridge = config.capillary.wet.then_some(BridgeLaw {
            strength: config.capillary.strength,
            rupture_distance: config.capillary.rupture_distance,
        });
        let pair_laws = PairLaws {
            contact: SpringDashpot::new(&config.particle, &config.contact),
            bridge,
        };
        let range = config.system.disk_diameter + pair_laws.reach();
        Stepper {
            pair_laws,
            wall_law: SpringDashpot::new(&config.wall, &config.contact),
            bottom_damping: config.bottom.damping,
            body_acceleration: Vec2::from(config.external.acceleration),
            verlet: VerletList::new(range, config.numerics.skin),
            grid: CellGrid::default(),
            candidates: Vec::new(),
            scratch: Vec::new(),
            stats: ForceStats::default(),
            lost_history: 0,
        }
    }

    /// Build the neighbour list and compute the forces of the initial state, without
    /// advancing any history.
    pub fn prepare(&mut self, world: &mut World) {
        self.rebuild_neighbors(world);
        self.compute_forces(world, HistoryMode::Keep);
    }

    /// One step: half kick, drift, neighbours, forces at the new time, half kick.
    pub fn step(&mut self, world: &mut World) {
        half_kick(world);
        drift(world);
        world.step += 1;
        if self.verlet.needs_rebuild(&world.disks.position) {
            self.rebuild_neighbors(world);
        }
        self.compute_forces(world, HistoryMode::Advance);
        half_kick(world);
    }

    /// Rebuild the candidate pairs, keeping every pair's history.
    pub fn rebuild_neighbors(&mut self, world: &mut World) {
        let positions = &world.disks.position;
        self.grid
            .pairs_within(positions, self.verlet.list_cutoff(), &mut self.candidates);
        self.lost_history += world.pairs.rebuild(&self.candidates, &mut self.scratch);
        self.verlet.mark_built(positions);
    }

    /// All forces and torques at the world's current time and positions.
    pub fn compute_forces(&mut self, world: &mut World, mode: HistoryMode) {
        let dt = world.time_step;
        let time = world.time();
        let centre = world.container.centre(time);
        let container_velocity = world.container.velocity(time);
        let radius = world.container.radius;
        let laws = self.pair_laws;
        let reach = laws.reach();
        let advance = mode == HistoryMode::Advance;
        let gravity = self.body_acceleration;
        let has_gravity = gravity != Vec2::zeros();
        let d = &mut world.disks;
        let mut stats = ForceStats::default();

        d.force.iter_mut().for_each(|f| *f = Vec2::zeros());
        d.torque.iter_mut().for_each(|t| *t = 0.0);

        for entry in world.pairs.entries.iter_mut() {
            let (i, j) = (entry.lo as usize, entry.hi as usize);
            let separation = d.position[i] - d.position[j];
            let contact_distance = 0.5 * (d.diameter[i] + d.diameter[j]);
            let limit = contact_distance + reach;
            if separation.norm_squared() > limit * limit {
                if advance && !entry.history.is_empty() {
                    entry.history = PairHistory::default();
                }
                continue;
            }
            let pair = PairKinematics {
                separation,
                relative_velocity: d.velocity[i] - d.velocity[j],
                spin_i: d.spin[i],
                spin_j: d.spin[j],
                diameter_i: d.diameter[i],
                diameter_j: d.diameter[j],
                effective_mass: d.mass[i] * d.mass[j] / (d.mass[i] + d.mass[j]),
            };
            let out = pair_interaction(&laws, &pair, entry.history, dt);
            d.force[i] += out.force_on_i;
            d.force[j] -= out.force_on_i;
            d.torque[i] += out.torque_i;
            d.torque[j] += out.torque_j;
            if out.in_contact {
                stats.contacts += 1;
                stats.max_pair_overlap = stats.max_pair_overlap.max(out.overlap / contact_distance);
            }
            stats.bridges += usize::from(out.history.bridge);
            if advance {
                entry.history = out.history;
            }
        }

        for i in 0..d.len() {
            let disk = WallKinematics {
                position: d.position[i],
                velocity: d.velocity[i],
                spin: d.spin[i],
                diameter: d.diameter[i],
                mass: d.mass[i],
                container_centre: centre,
                container_velocity,
                container_radius: radius,
            };
            let shear = match wall_contact(&self.wall_law, &disk, d.wall_shear[i], dt) {
                Some(wall) => {
                    d.force[i] += wall.force;
                    d.torque[i] += wall.torque;
                    stats.wall_contacts += 1;
                    let relative = wall.overlap / d.diameter[i];
                    stats.max_wall_overlap = stats.max_wall_overlap.max(relative);
                    stats.outside += usize::from(relative > 0.5);
                    wall.shear_displacement
                }
                None => 0.0,
            };
            if advance {
                d.wall_shear[i] = shear;
            }
            d.force[i] += bottom_drag(
                self.bottom_damping,
                d.mass[i],
                d.velocity[i],
                container_velocity,
            );
            if has_gravity {
                d.force[i] += gravity * d.mass[i];
            }
        }
        self.stats = stats;
    }
}

/// `v ← v + (dt/2) F/m`, `ω ← ω + (dt/2) τ/I` with `I = m σ²/8`.
fn half_kick(world: &mut World) {
    let half_dt = 0.5 * world.time_step;
    let d = &mut world.disks;
    for i in 0..d.len() {
        let inv_mass = 1.0 / d.mass[i];
        d.velocity[i] += d.force[i] * (half_dt * inv_mass);
        d.spin[i] += d.torque[i] * (half_dt / d.inertia(i));
    }
}

/// `x ← x + dt v`, `θ ← θ + dt ω`.
fn drift(world: &mut World) {
    let dt = world.time_step;
    let d = &mut world.disks;
    for i in 0..d.len() {
        d.position[i] += d.velocity[i] * dt;
        d.angle[i] += d.spin[i] * dt;
    }
}
