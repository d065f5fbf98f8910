//! The standard systems of the benchmarks, built by the same code that the tests check
//! (`tests/acceptance/scenario.rs`), so a bench measures the system its name promises.
//!
//! All five have the default 250 disks:
//! - [`Scenario::RandomStart`]: the default dry state point (A = 7, P = 120) from its random
//!   start (seed 1); the disks are still, contacts are rare.
//! - [`Scenario::Clustered`]: the same after [`CLUSTER_CYCLES`] drive cycles, when a dense
//!   hexagonal cluster has formed and rolls with the bottom; contacts are still rare (the
//!   drag carries the cluster along), but every disk has close neighbours.
//! - [`Scenario::WetCluster`]: the default point with wet disks after [`CLUSTER_CYCLES`]
//!   cycles: bridges hold most disks in a network and pull every bridged pair into
//!   contact, about 3 contacts per disk.
//! - [`Scenario::PressedPile`]: a resting container (A = 0) whose disks are pressed against
//!   the wall by an in-plane body acceleration of magnitude [`PILE_ACCELERATION`] along −x
//!   and settled for [`PILE_SETTLE_TIME`] time units with a bottom drag of
//!   [`PILE_BOTTOM_DAMPING`]: a contact-dense static pile, about 3 contacts per disk, where
//!   the pair law sets the cost.
//! - [`Scenario::WetMaximum`]: wet disks at the paper's wet maximum (A = 9.5, P = 55) after
//!   [`WET_MAXIMUM_CYCLES`] cycles, when the bridged cluster has formed: about 3.5 contacts
//!   and 2 bridges per disk, the state of the wet diagram's most ordered points.

use crate::config::Config;
use crate::engine::state::World;
use crate::engine::step::Stepper;
use crate::protocol::init::{prepared_at_rest, random_positions};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Drive cycles before the clustered and wet states are taken.
pub const CLUSTER_CYCLES: u64 = 2;
/// Drive cycles before the wet maximum's state is taken (its contacts and bridges have
/// levelled off by then: 434 contacts and 476 bridges at t/P = 3, 443 and 490 at t/P = 4).
pub const WET_MAXIMUM_CYCLES: u64 = 3;
/// The paper's wet maximum: amplitude and period.
pub const WET_MAXIMUM: (f64, f64) = (9.5, 55.0);
/// Body acceleration pressing the pile against the wall (along −x).
pub const PILE_ACCELERATION: f64 = 10.0;
/// Bottom drag while the pile settles and after (it only damps; the pile is at rest).
pub const PILE_BOTTOM_DAMPING: f64 = 5.0;
/// Settling time of the pile.
pub const PILE_SETTLE_TIME: f64 = 15.0;

/// One of the standard benchmark systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    RandomStart,
    Clustered,
    WetCluster,
    PressedPile,
    WetMaximum,
}

impl Scenario {
    pub const ALL: [Scenario; 5] = [
        Scenario::RandomStart,
        Scenario::Clustered,
        Scenario::WetCluster,
        Scenario::PressedPile,
        Scenario::WetMaximum,
    ];

    /// Short name used by benches, `swirl bench --scenario` and reports.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::RandomStart => "random-start",
            Scenario::Clustered => "clustered",
            Scenario::WetCluster => "wet-cluster",
            Scenario::PressedPile => "pressed-pile",
            Scenario::WetMaximum => "wet-maximum",
        }
    }

    pub fn from_name(name: &str) -> Option<Scenario> {
        Scenario::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The configuration the scenario runs with (after its preparation).
    pub fn config(self) -> Config {
        let mut config = Config::default();
        match self {
            Scenario::RandomStart | Scenario::Clustered => {}
            Scenario::WetCluster => config.capillary.wet = true,
            Scenario::PressedPile => {
                config.drive.amplitude = 0.0;
                config.bottom.damping = PILE_BOTTOM_DAMPING;
                config.external.acceleration = [-PILE_ACCELERATION, 0.0];
            }
            Scenario::WetMaximum => {
                config.capillary.wet = true;
                (config.drive.amplitude, config.drive.period) = WET_MAXIMUM;
            }
        }
        config
    }

    /// Steps of preparation before the measured state.
    pub fn preparation_steps(self) -> u64 {
        let config = self.config();
        match self {
            Scenario::RandomStart => 0,
            Scenario::Clustered | Scenario::WetCluster => CLUSTER_CYCLES * config.steps_per_cycle(),
            Scenario::PressedPile => (PILE_SETTLE_TIME / config.time_step()).round() as u64,
            Scenario::WetMaximum => WET_MAXIMUM_CYCLES * config.steps_per_cycle(),
        }
    }

    /// The prepared system, ready to step: its configuration, world and stepper.
    pub fn build(self) -> (Config, World, Stepper) {
        let config = self.config();
        let positions =
            random_positions(&config).expect("the default 250 disks can always be placed");
        let (mut world, mut stepper) = prepared_at_rest(&config, positions);
        for _ in 0..self.preparation_steps() {
            stepper.step(&mut world);
        }
        (config, world, stepper)
    }
}

/// A prepared state on disk: the scenario's world after its preparation steps.
#[derive(Serialize, Deserialize)]
struct CachedState {
    scenario: String,
    swirl_version: String,
    preparation_steps: u64,
    world: World,
}

impl Scenario {
    /// Like [`Scenario::build`], but the prepared world is kept as JSON in `dir` and read
    /// back on later calls (the clustered and wet states cost seconds to prepare). Old or
    /// foreign files are ignored and replaced; delete `dir` to force a fresh preparation.
    /// The benches use it so that a baseline and a change are measured on the same input.
    pub fn build_cached(self, dir: &Path) -> (Config, World, Stepper) {
        if let Some(world) = self.load_cached(dir) {
            let config = self.config();
            let mut stepper = config.stepper();
            let mut world = world;
            stepper.prepare(&mut world);
            return (config, world, stepper);
        }
        let built = self.build();
        let cached = CachedState {
            scenario: self.name().to_owned(),
            swirl_version: env!("CARGO_PKG_VERSION").to_owned(),
            preparation_steps: self.preparation_steps(),
            world: built.1.clone(),
        };
        // Best effort: a cache that cannot be written only costs time later.
        if std::fs::create_dir_all(dir).is_ok() {
            if let Ok(json) = serde_json::to_string(&cached) {
                let _ = crate::io::atomic::write_atomic(&self.cache_path(dir), json.as_bytes());
            }
        }
        built
    }

    /// The cached prepared world, if `dir` holds a current one.
    pub fn load_cached(self, dir: &Path) -> Option<World> {
        let text = std::fs::read_to_string(self.cache_path(dir)).ok()?;
        let cached: CachedState = serde_json::from_str(&text).ok()?;
        (cached.scenario == self.name()
            && cached.swirl_version == env!("CARGO_PKG_VERSION")
            && cached.preparation_steps == self.preparation_steps()
            && cached.world.disks.len() == self.config().system.disks)
            .then_some(cached.world)
    }

    fn cache_path(self, dir: &Path) -> std::path::PathBuf {
        dir.join(format!("{}.json", self.name()))
    }
}

/// Mean contacts per disk, `(2 × pair contacts + wall contacts) / N`, of the stepper's last
/// force evaluation: the coordination number, counting the wall as a partner.
pub fn contacts_per_disk(stepper: &Stepper, disks: usize) -> f64 {
    let s = &stepper.stats;
    (2 * s.contacts + s.wall_contacts) as f64 / disks.max(1) as f64
}
