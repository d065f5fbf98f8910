//! The protocol of one state point: initial state, cycles of stepping, order sampling,
//! snapshots, and the averages over the final part of the run.

use crate::analysis::order::{fractions, DiskOrder, OrderAnalysis};
use crate::analysis::statistics;
use crate::config::Config;
use crate::engine::checksum::state_checksum;
use crate::engine::state::{Disks, World};
use crate::engine::stats::{StepEvents, StepStats};
use crate::engine::step::Stepper;
use crate::protocol::health::{HealthLimits, HealthProblem};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// One row of the time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub step: u64,
    pub time: f64,
    /// `t / P`
    pub cycle: f64,
    pub f_hex: f64,
    pub f_sq: f64,
    /// Translational kinetic energy in the lab frame.
    pub kinetic_energy: f64,
    pub rotational_energy: f64,
    /// Disk pairs in contact.
    pub contacts: usize,
    pub wall_contacts: usize,
    pub bridges: usize,
    /// Disk pairs at the Coulomb limit, at this step.
    #[serde(default)]
    pub sliding: usize,
    /// Wall contacts at the Coulomb limit, at this step.
    #[serde(default)]
    pub wall_sliding: usize,
    /// Events since the previous sample (this step included).
    #[serde(default)]
    pub events: StepEvents,
}

/// A mean over the averaging window with its standard error. Samples a few steps apart are
/// correlated, so the error is that of the per-cycle means (one block per cycle):
/// `sd(block means) / sqrt(blocks)`; it is absent with fewer than two blocks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    pub mean: f64,
    pub standard_error: Option<f64>,
    pub blocks: usize,
}

impl Estimate {
    pub fn from_blocks(block_means: &[f64]) -> Estimate {
        Estimate {
            mean: statistics::mean(block_means),
            standard_error: statistics::standard_error(block_means),
            blocks: block_means.len(),
        }
    }
}

/// Extremes over every step of a run: the numerical health of the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Extremes {
    /// Largest pair overlap seen, in units of σ.
    pub max_pair_overlap: f64,
    /// Largest wall overlap seen, in units of σ.
    pub max_wall_overlap: f64,
    /// Most disks outside the container at one step (must be 0).
    pub max_disks_outside: usize,
    /// Most pair contacts at one step.
    pub max_contacts: usize,
    /// Most bridges at one step.
    pub max_bridges: usize,
}

impl Extremes {
    fn absorb(&mut self, s: &StepStats) {
        self.max_pair_overlap = self.max_pair_overlap.max(s.max_pair_overlap);
        self.max_wall_overlap = self.max_wall_overlap.max(s.max_wall_overlap);
        self.max_disks_outside = self.max_disks_outside.max(s.outside);
        self.max_contacts = self.max_contacts.max(s.contacts);
        self.max_bridges = self.max_bridges.max(s.bridges);
    }
}

/// Everything `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    pub config: Config,
    /// Where the disks came from: `random (seed N)` or the snapshot's path.
    pub initial_state: String,
    pub time_step: f64,
    pub contact_time: f64,
    pub steps_per_cycle: u64,
    pub steps: u64,
    pub cycles: u64,
    /// Cycles in the averaging window (the last ones).
    pub averaged_cycles: u64,
    pub samples: usize,
    pub f_hex: Estimate,
    pub f_sq: Estimate,
    pub extremes: Extremes,
    pub neighbor_rebuilds: u64,
    /// Pairs with history that a neighbour rebuild lost (must be 0).
    pub lost_history: usize,
    pub wall_time_seconds: f64,
    pub ns_per_particle_step: f64,
    pub steps_per_second: f64,
    /// SHA-256 of the final state (layout in `checksum.rs` and ARCHITECTURE.md).
    pub checksum: String,
    /// `f_hex` and `f_sq` were computed afterwards from the kept frames with the
    /// configuration's `[order]` (`swirl sweep` after a change of classification); the time
    /// series and the snapshot files keep the classes of the run.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub classified_from_frames: bool,
}

/// What a run reports as it goes. The engine calls these; they only read.
pub trait Observer {
    fn sample(&mut self, _sample: &Sample) -> std::io::Result<()> {
        Ok(())
    }
    /// A snapshot at a whole cycle, with the order of every disk.
    fn snapshot(
        &mut self,
        _cycle: u64,
        _world: &World,
        _orders: &[DiskOrder],
    ) -> std::io::Result<()> {
        Ok(())
    }
    /// The world and its order at every sample (after `sample`); `index` counts the samples
    /// of the run from 0.
    fn sampled_state(
        &mut self,
        _index: u64,
        _world: &World,
        _orders: &[DiskOrder],
    ) -> std::io::Result<()> {
        Ok(())
    }
    /// The world at every sample of the averaging window (after `sample`), for analyses
    /// that reclassify the same trajectory.
    fn frame(&mut self, _world: &World) -> std::io::Result<()> {
        Ok(())
    }
    /// The whole state of the run, to be kept as a checkpoint.
    fn checkpoint(&mut self, _progress: &RunProgress) -> std::io::Result<()> {
        Ok(())
    }
    fn progress(&mut self, _step: u64, _total: u64) {}
}

/// An observer that keeps nothing.
pub struct Silent;
impl Observer for Silent {}

/// Steps at which the order is sampled: `samples_per_cycle` evenly spaced steps in every
/// cycle, the last one at the cycle's end.
fn sample_step(config: &Config, index: u64) -> u64 {
    let spc = config.steps_per_cycle();
    let per = config.protocol.samples_per_cycle;
    let (cycle, j) = (index / per, index % per + 1);
    cycle * spc + j * spc / per
}

/// Everything a run in progress holds: a checkpoint is this, serialised. Resuming from it
/// continues bit for bit as if the run had never stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunProgress {
    pub config: Config,
    pub initial_state: String,
    pub world: World,
    /// Positions the Verlet list was last built from, so rebuilds happen at the same steps.
    pub verlet_reference: Vec<crate::Vec2>,
    pub neighbor_rebuilds: u64,
    pub lost_history: usize,
    /// Force counters of the last step.
    pub stats: StepStats,
    /// Events since the last sample.
    #[serde(default)]
    pub events: StepEvents,
    pub extremes: Extremes,
    /// The time series so far.
    pub samples: Vec<Sample>,
    /// Index of the next sample.
    pub sample_index: u64,
    pub block_hex: Vec<f64>,
    pub block_sq: Vec<f64>,
    /// Wall time spent so far, over every leg of the run (each start or continuation).
    pub elapsed_seconds: f64,
}

/// How a call to [`run`] ended.
#[derive(Debug)]
pub enum RunOutcome {
    Finished(Box<RunSummary>),
    /// Stopped on request at a step boundary; the progress is what a checkpoint holds.
    Interrupted(Box<RunProgress>),
    /// Stopped by a health check; `last_good` is the state at the last sample before it.
    Unhealthy {
        problem: HealthProblem,
        last_good: Box<World>,
    },
}

/// When to keep checkpoints and when to stop.
#[derive(Debug, Default, Clone, Copy)]
pub struct RunControl<'a> {
    /// Checkpoint at the end of every this many cycles.
    pub checkpoint_every: Option<u64>,
    /// Stop at the next step boundary once this is set (a signal handler sets it).
    pub stop: Option<&'a AtomicBool>,
}

impl RunProgress {
    /// A run about to start from `disks`.
    pub fn start(config: &Config, disks: Disks, initial_state: &str) -> RunProgress {
        let mut world = config.world(disks);
        let mut stepper = config.stepper();
        stepper.prepare(&mut world);
        let averaged = averaged_cycles(config) as usize;
        let mut extremes = Extremes::default();
        extremes.absorb(&stepper.stats);
        let mut progress = RunProgress {
            config: config.clone(),
            initial_state: initial_state.to_owned(),
            verlet_reference: stepper.verlet.reference().to_vec(),
            neighbor_rebuilds: stepper.verlet.rebuilds,
            lost_history: stepper.lost_history,
            stats: stepper.stats,
            events: StepEvents::default(),
            extremes,
            samples: Vec::new(),
            sample_index: 0,
            block_hex: vec![0.0; averaged],
            block_sq: vec![0.0; averaged],
            elapsed_seconds: 0.0,
            world,
        };
        let first = take_sample(
            config,
            &progress.world,
            &stepper.stats,
            StepEvents::default(),
            &mut OrderAnalysis::default(),
        )
        .0;
        progress.samples.push(first);
        progress
    }

    /// Total steps of the protocol.
    pub fn total_steps(&self) -> u64 {
        self.config.protocol.cycles * self.config.steps_per_cycle()
    }

    pub fn is_finished(&self) -> bool {
        self.world.step >= self.total_steps()
    }
}

pub fn averaged_cycles(config: &Config) -> u64 {
    let cycles = config.protocol.cycles;
    ((config.protocol.average_fraction * cycles as f64).round() as u64).clamp(1, cycles)
}

fn take_sample(
    config: &Config,
    world: &World,
    stats: &StepStats,
    events: StepEvents,
    analysis: &mut OrderAnalysis,
) -> (Sample, Vec<DiskOrder>) {
    let orders = analysis.analyze(&world.disks.position, &config.order);
    let f = fractions(&orders);
    let time = world.time();
    (
        Sample {
            step: world.step,
            time,
            cycle: world.cycles(),
            f_hex: f.hexagonal,
            f_sq: f.square,
            kinetic_energy: world.disks.kinetic_energy(),
            rotational_energy: world.disks.rotational_energy(),
            contacts: stats.contacts,
            wall_contacts: stats.wall_contacts,
            bridges: stats.bridges,
            sliding: stats.sliding,
            wall_sliding: stats.wall_sliding,
            events,
        },
        orders,
    )
}

/// Run one state point from `disks` to the end of the protocol, without checkpoints. An
/// unhealthy run is an error naming the step, the disk and the likely cause.
pub fn run_state_point(
    config: &Config,
    disks: Disks,
    initial_state: &str,
    observer: &mut dyn Observer,
) -> std::io::Result<RunSummary> {
    let progress = RunProgress::start(config, disks, initial_state);
    for sample in &progress.samples {
        observer.sample(sample)?;
    }
    match run(progress, observer, RunControl::default())? {
        RunOutcome::Finished(summary) => Ok(*summary),
        RunOutcome::Interrupted(_) => Err(std::io::Error::other("run interrupted")),
        RunOutcome::Unhealthy { problem, .. } => Err(std::io::Error::other(problem.to_string())),
    }
}

/// Continue a run from `progress` (a fresh start or a checkpoint) until the protocol ends, a
/// stop is requested, or a health check fails. Samples already in `progress` are not
/// reported again.
pub fn run(
    mut p: RunProgress,
    observer: &mut dyn Observer,
    control: RunControl,
) -> std::io::Result<RunOutcome> {
    let config = p.config.clone();
    let spc = config.steps_per_cycle();
    let cycles = config.protocol.cycles;
    let total = cycles * spc;
    let first_averaged_cycle = cycles - averaged_cycles(&config);
    let mut snapshot_cycles: Vec<u64> = config
        .output
        .snapshot_cycles
        .iter()
        .copied()
        .filter(|&c| c >= 1 && c <= cycles)
        .chain([cycles])
        .collect();
    snapshot_cycles.sort_unstable();
    snapshot_cycles.dedup();

    let mut world = p.world.clone();
    let mut stepper = config.stepper();
    stepper.resume(
        &world,
        std::mem::take(&mut p.verlet_reference),
        p.neighbor_rebuilds,
        p.lost_history,
        p.stats,
    );
    let mut analysis = OrderAnalysis::default();
    let mut last_good = world.clone();
    let limits = HealthLimits::of_disks(&config, &world.disks.diameter, &world.disks.mass);

    let progress_every = (spc / 200).max(1);
    let start_step = world.step;
    let mut next_snapshot = snapshot_cycles
        .iter()
        .copied()
        .filter(|&c| c * spc > start_step)
        .peekable();
    let started = Instant::now();
    let elapsed_before = p.elapsed_seconds;
    // The progress as it stands, for a checkpoint or an interruption.
    let snapshot_progress =
        |p: &RunProgress, world: &World, stepper: &Stepper, started: Instant| {
            let mut q = p.clone();
            q.world = world.clone();
            q.verlet_reference = stepper.verlet.reference().to_vec();
            q.neighbor_rebuilds = stepper.verlet.rebuilds;
            q.lost_history = stepper.lost_history;
            q.stats = stepper.stats;
            q.elapsed_seconds = elapsed_before + started.elapsed().as_secs_f64();
            q
        };
    let stop_requested = || control.stop.is_some_and(|s| s.load(Ordering::Relaxed));

    while world.step < total {
        let next_sample = sample_step(&config, p.sample_index);
        let next_progress = (world.step / progress_every + 1) * progress_every;
        let target = next_sample.min(next_progress).min(total);
        while world.step < target {
            stepper.step(&mut world);
            if let Some(problem) = crate::protocol::health::check(&world, &stepper.stats, &limits) {
                return Ok(RunOutcome::Unhealthy {
                    problem,
                    last_good: Box::new(last_good),
                });
            }
            p.extremes.absorb(&stepper.stats);
            p.events.add(&stepper.stats);
            if stop_requested() {
                break;
            }
        }
        observer.progress(world.step, total);
        if world.step == next_sample {
            let events = std::mem::take(&mut p.events);
            let (sample, orders) =
                take_sample(&config, &world, &stepper.stats, events, &mut analysis);
            observer.sample(&sample)?;
            observer.sampled_state(p.sample_index, &world, &orders)?;
            p.samples.push(sample);
            let cycle = (p.sample_index / config.protocol.samples_per_cycle) as usize;
            if cycle as u64 >= first_averaged_cycle {
                let per = config.protocol.samples_per_cycle as f64;
                p.block_hex[cycle - first_averaged_cycle as usize] += sample.f_hex / per;
                p.block_sq[cycle - first_averaged_cycle as usize] += sample.f_sq / per;
                observer.frame(&world)?;
            }
            p.sample_index += 1;
            last_good = world.clone();
            if let Some(&c) = next_snapshot.peek() {
                if world.step == c * spc {
                    observer.snapshot(c, &world, &orders)?;
                    next_snapshot.next();
                }
            }
            let at_cycle_end = world.step.is_multiple_of(spc);
            if let (Some(every), true) = (control.checkpoint_every, at_cycle_end) {
                if (world.step / spc).is_multiple_of(every.max(1)) || world.step == total {
                    observer.checkpoint(&snapshot_progress(&p, &world, &stepper, started))?;
                }
            }
        }
        if stop_requested() && world.step < total {
            let q = snapshot_progress(&p, &world, &stepper, started);
            observer.checkpoint(&q)?;
            return Ok(RunOutcome::Interrupted(Box::new(q)));
        }
    }
    let wall = elapsed_before + started.elapsed().as_secs_f64();
    let particle_steps = total as f64 * world.disks.len() as f64;
    let p = snapshot_progress(&p, &world, &stepper, started);
    Ok(RunOutcome::Finished(Box::new(RunSummary {
        config: config.clone(),
        initial_state: p.initial_state.clone(),
        time_step: world.time_step,
        contact_time: config.contact_time().unwrap_or(f64::NAN),
        steps_per_cycle: spc,
        steps: world.step,
        cycles,
        averaged_cycles: averaged_cycles(&config),
        samples: p.samples.len(),
        f_hex: Estimate::from_blocks(&p.block_hex),
        f_sq: Estimate::from_blocks(&p.block_sq),
        extremes: p.extremes,
        neighbor_rebuilds: stepper.verlet.rebuilds,
        lost_history: stepper.lost_history,
        wall_time_seconds: wall,
        ns_per_particle_step: wall * 1e9 / particle_steps.max(1.0),
        steps_per_second: total as f64 / wall.max(1e-12),
        checksum: state_checksum(&world),
        classified_from_frames: false,
    })))
}
