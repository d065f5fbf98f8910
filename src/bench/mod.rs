//! `swirl bench`: the speed of the engine on one system, with the time split by stage; the
//! benchmark systems are in `scenario`.
//!
//! The system is stepped twice from the same state: once with the plain [`Stepper::step`]
//! for the headline figures (no timer inside the loop), and once with
//! [`Stepper::step_timed`] for the split between stages. The timed pass reads the clock six
//! times per step, so its total is a little larger; the split is reported as it was measured.

pub mod scenario;

use crate::engine::state::World;
use crate::engine::step::{StageTimes, Stepper};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What `swirl bench --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// What was stepped (a scenario name, `default`, or a snapshot path).
    pub system: String,
    pub disks: usize,
    pub steps: u64,
    pub wall_time_seconds: f64,
    pub ns_per_particle_step: f64,
    pub steps_per_second: f64,
    /// `(2 × pair contacts + wall contacts) / N`, averaged over the steps.
    pub mean_contacts_per_disk: f64,
    /// Pair contacts per step, averaged.
    pub mean_pair_contacts: f64,
    /// Candidate pairs in the Verlet list at the end.
    pub candidate_pairs: usize,
    pub neighbor_rebuilds: u64,
    /// Nanoseconds per particle-step of each stage, from the timed pass (`None` when the
    /// pass was left out, as for instruction counts).
    pub split_ns_per_particle_step: Option<StageSplit>,
    /// What the pair law's lanes hold, averaged over the steps of the plain pass.
    pub lanes: LaneMix,
}

/// The pair pass's work per step, averaged: candidates, the lanes within reach, and of
/// those the contacts, the sliding contacts and first touches (the lanes that need the
/// law's extra divisions) and the bridged pairs that do not touch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LaneMix {
    pub candidates: f64,
    pub within_reach: f64,
    pub contacts: f64,
    pub sliding: f64,
    pub first_touches: f64,
    pub bridged_apart: f64,
}

/// Per-stage cost in nanoseconds per particle-step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageSplit {
    pub neighbor_search: f64,
    pub pair_forces: f64,
    pub wall_and_drive: f64,
    pub integration: f64,
}

impl StageSplit {
    pub fn total(&self) -> f64 {
        self.neighbor_search + self.pair_forces + self.wall_and_drive + self.integration
    }
}

/// Step `world` for `steps` steps twice (plain, then, with `split`, timed by stage) from the
/// same state.
pub fn bench(
    system: &str,
    world: &World,
    stepper: &Stepper,
    steps: u64,
    split: bool,
) -> BenchReport {
    let n = world.disks.len();
    let particle_steps = (steps as f64 * n as f64).max(1.0);

    let mut plain_world = world.clone();
    let mut plain = stepper.clone();
    let rebuilds_before = plain.verlet.rebuilds;
    let mut contacts = 0u64;
    let mut touching = 0u64;
    let mut mix = [0u64; 5];
    let started = Instant::now();
    for _ in 0..steps {
        plain.step(&mut plain_world);
        let s = &plain.stats;
        contacts += s.contacts as u64;
        touching += (2 * s.contacts + s.wall_contacts) as u64;
        let lanes = plain.pair_lanes();
        let counts = [
            plain_world.pairs.entries.len(),
            lanes.within_reach,
            s.sliding,
            s.contacts_made,
            lanes.bridged_apart,
        ];
        for (m, c) in mix.iter_mut().zip(counts) {
            *m += c as u64;
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let steps_f = (steps as f64).max(1.0);
    let mean = |k: usize| mix[k] as f64 / steps_f;
    let lanes = LaneMix {
        candidates: mean(0),
        within_reach: mean(1),
        contacts: contacts as f64 / steps_f,
        sliding: mean(2),
        first_touches: mean(3),
        bridged_apart: mean(4),
    };

    let per = |d: std::time::Duration| d.as_secs_f64() * 1e9 / particle_steps;
    let split = split.then(|| {
        let mut timed_world = world.clone();
        let mut timed = stepper.clone();
        let mut times = StageTimes::default();
        for _ in 0..steps {
            timed.step_timed(&mut timed_world, &mut times);
        }
        StageSplit {
            neighbor_search: per(times.neighbors),
            pair_forces: per(times.pairs),
            wall_and_drive: per(times.wall_and_drive),
            integration: per(times.integration),
        }
    });
    BenchReport {
        system: system.to_owned(),
        disks: n,
        steps,
        wall_time_seconds: wall,
        ns_per_particle_step: wall * 1e9 / particle_steps,
        steps_per_second: steps as f64 / wall.max(1e-12),
        mean_contacts_per_disk: touching as f64 / steps_f / n.max(1) as f64,
        mean_pair_contacts: contacts as f64 / steps_f,
        candidate_pairs: plain_world.pairs.entries.len(),
        neighbor_rebuilds: plain.verlet.rebuilds - rebuilds_before,
        split_ns_per_particle_step: split,
        lanes,
    }
}

impl BenchReport {
    /// The human-readable form.
    pub fn table(&self) -> String {
        let line = |name: &str, v: f64, total: f64| {
            format!(
                "  {name:<16} {v:8.2} ns/particle-step  ({:4.1} %)\n",
                100.0 * v / total.max(1e-300)
            )
        };
        let split = match &self.split_ns_per_particle_step {
            Some(s) => format!(
                "time split (timed pass, {:.2} ns/particle-step in all):\n{}{}{}{}",
                s.total(),
                line("neighbour search", s.neighbor_search, s.total()),
                line("pair forces", s.pair_forces, s.total()),
                line("wall and drive", s.wall_and_drive, s.total()),
                line("integration", s.integration, s.total()),
            ),
            None => "time split: not measured (--no-split)\n".to_owned(),
        };
        let m = &self.lanes;
        let share = |x: f64| 100.0 * x / m.within_reach.max(1e-300);
        format!(
            "{}: {} disks, {} steps in {:.3} s\n\
             {:.2} ns per particle-step, {:.0} steps per second\n\
             mean contacts per disk {:.3} (pair contacts per step {:.1}), {} candidate pairs, \
             {} neighbour rebuilds\n\
             pair lanes per step: {:.1} candidates, {:.1} within reach; of those {:.1} % \
             touching, {:.1} % sliding, {:.2} % first touches, {:.1} % bridged apart\n{}",
            self.system,
            self.disks,
            self.steps,
            self.wall_time_seconds,
            self.ns_per_particle_step,
            self.steps_per_second,
            self.mean_contacts_per_disk,
            self.mean_pair_contacts,
            self.candidate_pairs,
            self.neighbor_rebuilds,
            m.candidates,
            m.within_reach,
            share(m.contacts),
            share(m.sliding),
            share(m.first_touches),
            share(m.bridged_apart),
            split,
        )
    }
}

/// What `swirl bench --sweep` prints: independent state points run on one thread and on
/// several, with the same results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepReport {
    pub points: usize,
    pub steps_per_point: u64,
    pub threads: usize,
    pub one_thread_seconds: f64,
    pub many_threads_seconds: f64,
    /// `one_thread_seconds / many_threads_seconds`
    pub speedup: f64,
    /// Every point's final checksum is the same on one thread and on many.
    pub same_results: bool,
}

/// Run `points` copies of the configured state point (seeds 1, 2, …, each from its random
/// start) for `steps` steps, first on one thread and then on `threads`.
pub fn sweep_bench(
    config: &crate::config::Config,
    points: usize,
    steps: u64,
    threads: usize,
) -> Result<SweepReport, String> {
    use crate::engine::checksum::state_checksum;
    use crate::protocol::init::random_positions;
    let configs: Vec<crate::config::Config> = (0..points)
        .map(|k| {
            let mut c = config.clone();
            c.seed = config.seed + k as u64;
            c
        })
        .collect();
    for c in &configs {
        random_positions(c).map_err(|e| format!("seed {}: {e}", c.seed))?;
    }
    let job = |c: &crate::config::Config| {
        let positions = random_positions(c).expect("checked above");
        let (mut world, mut stepper) = crate::protocol::init::prepared_at_rest(c, positions);
        for _ in 0..steps {
            stepper.step(&mut world);
        }
        state_checksum(&world)
    };
    let started = Instant::now();
    let serial = crate::study::runner::run_parallel(&configs, 1, job)?;
    let one = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let parallel = crate::study::runner::run_parallel(&configs, threads, job)?;
    let many = started.elapsed().as_secs_f64();
    Ok(SweepReport {
        points,
        steps_per_point: steps,
        threads,
        one_thread_seconds: one,
        many_threads_seconds: many,
        speedup: one / many.max(1e-12),
        same_results: serial == parallel,
    })
}

impl SweepReport {
    pub fn table(&self) -> String {
        format!(
            "sweep: {} state points × {} steps\n  1 thread:   {:.2} s\n  {} threads: {:.2} s\n  \
             speed-up {:.2}; results identical: {}\n",
            self.points,
            self.steps_per_point,
            self.one_thread_seconds,
            self.threads,
            self.many_threads_seconds,
            self.speedup,
            if self.same_results { "yes" } else { "NO" }
        )
    }
}
