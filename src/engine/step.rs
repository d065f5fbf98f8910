//! One time step of velocity Verlet, as a short list of named stages.
//!
//! Velocity-dependent forces (dashpots, the slip that loads the tangential springs, the
//! bottom drag) use the half-step velocities available when forces are computed, as LAMMPS
//! does: this lags the damping by dt/2 and makes impacts first order in dt (docs/VALIDATION.md
//! §7). Forces are accumulated in a fixed order (pairs by key, then the wall and the bottom
//! disk by disk), so the same state gives the same bits.

use crate::engine::contact::{wall_clearance_sq, ContactModel};
use crate::engine::forces::disk_pass::disk_pass;
use crate::engine::forces::pair_pass::PairPass;
use crate::engine::history::PairEntry;
use crate::engine::neighbors::{CellGrid, VerletList};
use crate::engine::state::{components, components_mut, World};
use crate::engine::stats::StepStats;
use crate::Vec2;
use std::time::{Duration, Instant};

/// Every law of the model: between disks, at the wall, and per disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laws {
    /// Disk–disk contacts (with a bridge for wet disks).
    pub pair: ContactModel,
    /// Disk–wall contacts (no bridge).
    pub wall: ContactModel,
    /// Bottom drag rate `γ_b`.
    pub bottom_damping: f64,
    /// Uniform body acceleration `g` (zero in the paper's model).
    pub body_acceleration: Vec2,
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
    pub laws: Laws,
    pub verlet: VerletList,
    grid: CellGrid,
    candidates: Vec<(u32, u32)>,
    scratch: Vec<PairEntry>,
    pair_pass: PairPass,
    disk_constants: DiskConstants,
    pub stats: StepStats,
    /// Pairs with history that a rebuild failed to keep (must stay 0).
    pub lost_history: usize,
}

impl Stepper {
    /// A stepper for `laws` with a Verlet skin of `skin` (in units of length). The list's
    /// range is set from the disks at every rebuild: the largest diameter plus the laws'
    /// reach.
    pub fn new(laws: Laws, skin: f64) -> Stepper {
        Stepper {
            laws,
            verlet: VerletList::new(0.0, skin),
            grid: CellGrid::default(),
            candidates: Vec::new(),
            scratch: Vec::new(),
            pair_pass: PairPass::default(),
            disk_constants: DiskConstants::default(),
            stats: StepStats::default(),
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
        stats: StepStats,
    ) {
        self.verlet.restore(verlet_reference, rebuilds);
        self.lost_history = lost_history;
        self.stats = stats;
        self.pair_pass
            .rebuild(&world.pairs.entries, &world.disks, self.laws.pair.reach());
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
        // Every pair that can interact is within the largest diameter plus the reach: the
        // largest contact distance `(σ_i + σ_j)/2` is at most the largest `σ`.
        let largest = world.disks.diameter.iter().copied().fold(0.0, f64::max);
        self.verlet.range = largest + self.laws.pair.reach();
        let positions = &world.disks.position;
        self.grid
            .pairs_within(positions, self.verlet.list_cutoff(), &mut self.candidates);
        self.lost_history += world.pairs.rebuild(&self.candidates, &mut self.scratch);
        self.verlet.mark_built(positions);
        self.pair_pass
            .rebuild(&world.pairs.entries, &world.disks, self.laws.pair.reach());
    }

    /// All forces and torques at the world's current time and positions.
    pub fn compute_forces(&mut self, world: &mut World, mode: HistoryMode) {
        self.pair_forces(world, mode);
        self.disk_forces(world, mode);
    }

    /// The pair pass: clears forces and torques, then adds every pair's contact and bridge
    /// forces, pairs in key order (`forces/pair_pass.rs`). Starts the step statistics.
    pub fn pair_forces(&mut self, world: &mut World, mode: HistoryMode) {
        let d = &mut world.disks;
        d.force.iter_mut().for_each(|f| *f = Vec2::zeros());
        d.torque.iter_mut().for_each(|t| *t = 0.0);
        if self.pair_pass.constants.len() != world.pairs.entries.len() {
            self.pair_pass
                .rebuild(&world.pairs.entries, d, self.laws.pair.reach());
        }
        let mut stats = StepStats::default();
        self.pair_pass.run(
            &self.laws.pair,
            &mut world.pairs.entries,
            d,
            world.time_step,
            mode == HistoryMode::Advance,
            &mut stats,
        );
        self.stats = stats;
    }

    /// What the last pair pass's lanes held (for `swirl bench`).
    pub fn pair_lanes(&self) -> crate::engine::forces::pair_pass::LaneCounts {
        self.pair_pass.lane_counts()
    }

    /// The per-disk pass after the pairs: the wall, the bottom drag and the body force,
    /// disk by disk (`forces/disk_pass.rs`). Completes the step statistics.
    pub fn disk_forces(&mut self, world: &mut World, mode: HistoryMode) {
        if !self.disk_constants.is_current(world) {
            self.disk_constants.rebuild(world);
        }
        let laws = &self.laws;
        disk_pass(
            &laws.wall,
            &self.disk_constants.wall_clearance_sq,
            laws.bottom_damping,
            laws.body_acceleration,
            world,
            mode == HistoryMode::Advance,
            &mut self.stats,
        );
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

/// Per-disk constants of the integrator, computed from the disks when they change: the same
/// expressions the plain loops would evaluate every step. The velocity factor is stored once
/// per component, so that the kick is one loop over plain numbers.
#[derive(Debug, Clone, Default)]
struct DiskConstants {
    time_step: f64,
    /// `(dt/2) (1/m)`, twice per disk (x and y)
    kick_velocity: Vec<f64>,
    /// `(dt/2) / I`, `I = m σ²/8`
    kick_spin: Vec<f64>,
    container_radius: f64,
    /// `(R − σ/2)²` of the wall test
    wall_clearance_sq: Vec<f64>,
}

impl DiskConstants {
    fn is_current(&self, world: &World) -> bool {
        self.kick_spin.len() == world.disks.len()
            && self.time_step == world.time_step
            && self.container_radius == world.container.radius
    }

    fn rebuild(&mut self, world: &World) {
        let d = &world.disks;
        let half_dt = 0.5 * world.time_step;
        self.time_step = world.time_step;
        self.kick_velocity = d
            .mass
            .iter()
            .flat_map(|m| [half_dt * (1.0 / m); 2])
            .collect();
        self.kick_spin = (0..d.len()).map(|i| half_dt / d.inertia(i)).collect();
        self.container_radius = world.container.radius;
        self.wall_clearance_sq = d
            .diameter
            .iter()
            .map(|&s| wall_clearance_sq(world.container.radius, s))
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
        per_disk::kick(
            components_mut(&mut d.velocity),
            components(&d.force),
            &c.kick_velocity,
        );
        per_disk::kick(&mut d.spin, &d.torque, &c.kick_spin);
    }
}

/// `x ← x + dt v`, `θ ← θ + dt ω`.
fn drift(world: &mut World) {
    let dt = world.time_step;
    let d = &mut world.disks;
    per_disk::drift(components_mut(&mut d.position), components(&d.velocity), dt);
    per_disk::drift(&mut d.angle, &d.spin, dt);
}

/// The integrator's loops over plain numbers, compiled for AVX2 when the CPU has it (chosen
/// at run time, as the pair pass does). Element by element the arithmetic is the scalar
/// one, so the bits do not depend on the width.
mod per_disk {
    /// `y[k] += x[k] · c[k]`
    pub fn kick(y: &mut [f64], x: &[f64], c: &[f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                unsafe { kick_avx2(y, x, c) };
                return;
            }
        }
        kick_lanes(y, x, c);
    }

    /// `y[k] += x[k] · dt`
    pub fn drift(y: &mut [f64], x: &[f64], dt: f64) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                unsafe { drift_avx2(y, x, dt) };
                return;
            }
        }
        drift_lanes(y, x, dt);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn kick_avx2(y: &mut [f64], x: &[f64], c: &[f64]) {
        kick_lanes(y, x, c);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn drift_avx2(y: &mut [f64], x: &[f64], dt: f64) {
        drift_lanes(y, x, dt);
    }

    #[inline(always)]
    fn kick_lanes(y: &mut [f64], x: &[f64], c: &[f64]) {
        for ((y, x), c) in y.iter_mut().zip(x).zip(c) {
            *y += x * c;
        }
    }

    #[inline(always)]
    fn drift_lanes(y: &mut [f64], x: &[f64], dt: f64) {
        for (y, x) in y.iter_mut().zip(x) {
            *y += x * dt;
        }
    }
}
