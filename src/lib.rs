//! # swirl
//!
//! A deterministic discrete-element engine for dry and wet granular disks in a circular
//! container swirled on a circle (Krinninger, Fischer & Fortini, "Order-disorder transition
//! in swirled granular disks"). The model is specified in `docs/MODEL.md` of this
//! repository: Hertzian normal contacts with a `sqrt(δ/d)` factor, tangential springs with
//! history and Coulomb truncation, a viscous bottom, a frictional moving wall, hysteretic
//! capillary bridges for wet disks, velocity Verlet at `dt = t_c/50`, and a per-disk q6 bond
//! order that classifies disks as hexagonal, square or disordered.
//!
//! ## The determinism promise
//! The same configuration and seed give the same bits on every run, in debug and release
//! builds, whatever the thread count: a run is serial, forces are accumulated in a fixed
//! order (pairs by key, then wall and bottom disk by disk), the generator is ChaCha8, the
//! drive's sine and cosine come from the pure-Rust `libm`, and no fused multiply-add is
//! used. [`checksum::state_checksum`] hashes the state's bits to show it.
//!
//! ## Using the engine
//! ```
//! use swirl::config::Config;
//! use swirl::init::random_positions;
//! use swirl::state::{Disks, World};
//! use swirl::step::Stepper;
//!
//! let config = Config::default(); // the paper's dry state point A = 7, P = 120
//! let disks = Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0);
//! let mut world = World::new(&config, disks);
//! let mut stepper = Stepper::new(&config);
//! stepper.prepare(&mut world);
//! for _ in 0..1000 {
//!     stepper.step(&mut world);
//! }
//! assert_eq!(world.step, 1000);
//! // The wall has started to push the disks: someone moves.
//! assert!(world.disks.kinetic_energy() > 0.0);
//! ```

pub mod bench;
pub mod checkpoint;
pub mod checksum;
pub mod config;
pub mod contact;
pub mod health;
pub mod history;
pub mod init;
pub mod io;
pub mod neighbors;
pub mod order;
pub mod pair_pass;
pub mod run;
pub mod scenario;
pub mod sensitivity;
pub mod state;
pub mod step;
pub mod study;
pub mod study_plot;
pub mod sweep;
pub mod validation;

/// A 2D vector of the plane of the disks.
pub type Vec2 = nalgebra::Vector2<f64>;
