//! One time step of velocity Verlet, as a short list of named stages.
//!
//! Velocity-dependent forces (dashpots, the slip that loads the tangential springs, the
//! bottom drag) use the half-step velocities available when forces are computed, as LAMMPS
//! does: this lags the damping by dt/2 and makes impacts first order in dt (VALIDATION.md
//! §7). Forces are accumulated in a fixed order (pairs by key, then the wall and the bottom
//! disk by disk), so the same state gives the same bits.

use crate::config::Config;
use crate::contact::{
    bottom_drag, wall_contact, BridgeLaw, PairLaws, SpringDashpot, WallKinematics,
};
use crate::history::PairEntry;
use crate::neighbors::{CellGrid, VerletList};
use crate::pair_pass::PairPass;
use crate::state::World;
use crate::Vec2;
use std::time::{Duration, Instant};

/// Counters of the last force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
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
    pair_pass: PairPass,
    disk_constants: DiskConstants,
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
            pair_pass: PairPass::default(),
            disk_constants: DiskConstants::default(),
            stats: ForceStats::default(),
            lost_history: 0,
        }
    }

    /// Build the neighbour list and compute the forces of the initial state, without
    /// advancing any history. Also recomputes the cached per-disk and per-pair constants:
    /// call it again after changing the disks' masses or diameters by hand.
    pub fn prepare(&mut self, world: &mut World) {
        self.disk_constants.rebuild(world);
        self.rebuild_neighbors(world);
        self.compute_forces(world, HistoryMode::Keep);
    }

    /// One step: half kick and drift, neighbours, forces at the new time, half kick.
    pub fn step(&mut self, world: &mut World) {
        self.kick_and_drift(world);
        self.update_neighbors(world);
        self.compute_forces(world, HistoryMode::Advance);
        self.half_kick(world);
    }

    /// [`Stepper::step`] with the time of each stage added to `times`. The same calls in the
    /// same order: the bits are those of `step`.
    pub fn step_timed(&mut self, world: &mut World, times: &mut StageTimes) {
        let start = Instant::now();
        self.kick_and_drift(world);
        let drifted = Instant::now();
        self.update_neighbors(world);
        let listed = Instant::now();
        self.pair_forces(world, HistoryMode::Advance);
        let paired = Instant::now();
        self.disk_forces(world, HistoryMode::Advance);
        let driven = Instant::now();
        self.half_kick(world);
        let end = Instant::now();
        times.integration += (drifted - start) + (end - driven);
        times.neighbors += listed - drifted;
        times.pairs += paired - listed;
        times.wall_and_drive += driven - paired;
        times.steps += 1;
    }

    /// Continue a run from a checkpoint without recomputing anything the world holds: the
    /// Verlet list's reference positions and counters are restored, so neighbour rebuilds
    /// happen at the same steps as in the uninterrupted run, and the forces of the last step
    /// (kept in the world) are used for the next half kick.
    pub fn resume(
        &mut self,
        world: &World,
        verlet_reference: Vec<Vec2>,
        rebuilds: u64,
        lost_history: usize,
        stats: ForceStats,
    ) {
        self.verlet.restore(verlet_reference, rebuilds);
        self.lost_history = lost_history;
        self.stats = stats;
        self.pair_pass
            .rebuild(&world.pairs.entries, &world.disks, self.pair_laws.reach());
        self.disk_constants.rebuild(world);
    }

    /// Rebuild the neighbour list if some disk has moved more than half the skin.
    pub fn update_neighbors(&mut self, world: &mut World) {
        if self.verlet.needs_rebuild(&world.disks.position) {
            self.rebuild_neighbors(world);
        }
    }

    /// Rebuild the candidate pairs, keeping every pair's history.
    pub fn rebuild_neighbors(&mut self, world: &mut World) {
        let positions = &world.disks.position;
        self.grid
            .pairs_within(positions, self.verlet.list_cutoff(), &mut self.candidates);
        self.lost_history += world.pairs.rebuild(&self.candidates, &mut self.scratch);
        self.verlet.mark_built(positions);
        self.pair_pass
            .rebuild(&world.pairs.entries, &world.disks, self.pair_laws.reach());
    }

    /// All forces and torques at the world's current time and positions.
    pub fn compute_forces(&mut self, world: &mut World, mode: HistoryMode) {
        self.pair_forces(world, mode);
        self.disk_forces(world, mode);
    }

    /// The pair pass: clears forces and torques, then adds every pair's contact and bridge
    /// forces, pairs in key order (`pair_pass.rs`). Resets the force counters.
    pub fn pair_forces(&mut self, world: &mut World, mode: HistoryMode) {
        let d = &mut world.disks;
        d.force.iter_mut().for_each(|f| *f = Vec2::zeros());
        d.torque.iter_mut().for_each(|t| *t = 0.0);
        if self.pair_pass.constants.len() != world.pairs.entries.len() {
            self.pair_pass
                .rebuild(&world.pairs.entries, d, self.pair_laws.reach());
        }
        let mut stats = ForceStats::default();
        self.pair_pass.run(
            &self.pair_laws,
            &mut world.pairs.entries,
            d,
            world.time_step,
            mode == HistoryMode::Advance,
            &mut stats,
        );
        self.stats = stats;
    }

    /// The per-disk pass after the pairs: the wall, the bottom drag and the body force,
    /// disk by disk. Completes the force counters.
    pub fn disk_forces(&mut self, world: &mut World, mode: HistoryMode) {
        let dt = world.time_step;
        let time = world.time();
        let centre = world.container.centre(time);
        let container_velocity = world.container.velocity(time);
        let radius = world.container.radius;
        let advance = mode == HistoryMode::Advance;
        let gravity = self.body_acceleration;
        let has_gravity = gravity != Vec2::zeros();
        if !self.disk_constants.is_current(world) {
            self.disk_constants.rebuild(world);
        }
        let wall_clear_sq = &self.disk_constants.wall_clear_sq;
        let d = &mut world.disks;
        let mut stats = self.stats;

        for (i, &clear_sq) in wall_clear_sq.iter().enumerate() {
            // The test `wall_contact` starts with, done here so that the law is called only
            // for disks near the wall.
            if (d.position[i] - centre).norm_squared() <= clear_sq {
                if advance {
                    d.wall_shear[i] = 0.0;
                }
                continue;
            }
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
        }
        for ((f, v), m) in d.force.iter_mut().zip(&d.velocity).zip(&d.mass) {
            *f += bottom_drag(self.bottom_damping, *m, *v, container_velocity);
        }
        if has_gravity {
            for (f, m) in d.force.iter_mut().zip(&d.mass) {
                *f += gravity * *m;
            }
        }
        self.stats = stats;
    }
}

/// Wall-clock time spent in each stage of [`Stepper::step_timed`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Verlet-list check and rebuilds.
    pub neighbors: Duration,
    /// The pair pass (contacts and bridges).
    pub pairs: Duration,
    /// Wall contacts, bottom drag and body force.
    pub wall_and_drive: Duration,
    /// Both half kicks and the drift.
    pub integration: Duration,
    pub steps: u64,
}

impl StageTimes {
    pub fn total(&self) -> Duration {
        self.neighbors + self.pairs + self.wall_and_drive + self.integration
    }
}

/// Per-disk constants of the integrator and the wall test, computed from the disks when
/// they change: the same expressions the plain loops would evaluate every step.
#[derive(Debug, Clone, Default)]
struct DiskConstants {
    time_step: f64,
    container_radius: f64,
    /// `(dt/2) (1/m)`
    kick_velocity: Vec<f64>,
    /// `(dt/2) / I`, `I = m σ²/8`
    kick_spin: Vec<f64>,
    /// `(R − σ/2)²`: a disk closer than this to the centre cannot touch the wall.
    wall_clear_sq: Vec<f64>,
}

impl DiskConstants {
    fn is_current(&self, world: &World) -> bool {
        self.kick_velocity.len() == world.disks.len()
            && self.time_step == world.time_step
            && self.container_radius == world.container.radius
    }

    fn rebuild(&mut self, world: &World) {
        let d = &world.disks;
        let half_dt = 0.5 * world.time_step;
        self.time_step = world.time_step;
        self.container_radius = world.container.radius;
        self.kick_velocity = d.mass.iter().map(|m| half_dt * (1.0 / m)).collect();
        self.kick_spin = (0..d.len()).map(|i| half_dt / d.inertia(i)).collect();
        self.wall_clear_sq = d
            .diameter
            .iter()
            .map(|s| {
                let inner = world.container.radius - 0.5 * s;
                inner * inner
            })
            .collect();
    }
}

impl Stepper {
    /// The first half of velocity Verlet: half kick, drift, and the clock advances one step.
    fn kick_and_drift(&mut self, world: &mut World) {
        self.half_kick(world);
        drift(world);
        world.step += 1;
    }

    /// `v ← v + (dt/2) F/m`, `ω ← ω + (dt/2) τ/I` with `I = m σ²/8`.
    fn half_kick(&mut self, world: &mut World) {
        if !self.disk_constants.is_current(world) {
            self.disk_constants.rebuild(world);
        }
        let c = &self.disk_constants;
        let d = &mut world.disks;
        for ((v, f), k) in d.velocity.iter_mut().zip(&d.force).zip(&c.kick_velocity) {
            *v += f * *k;
        }
        for ((w, t), k) in d.spin.iter_mut().zip(&d.torque).zip(&c.kick_spin) {
            *w += t * k;
        }
    }
}

/// `x ← x + dt v`, `θ ← θ + dt ω`.
fn drift(world: &mut World) {
    let dt = world.time_step;
    let d = &mut world.disks;
    for (x, v) in d.position.iter_mut().zip(&d.velocity) {
        *x += v * dt;
    }
    for (a, w) in d.angle.iter_mut().zip(&d.spin) {
        *a += w * dt;
    }
}
