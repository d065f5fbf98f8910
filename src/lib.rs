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
//! use swirl::protocol::init::random_positions;
//! use swirl::engine::state::{Disks, World};
//! use swirl::engine::step::Stepper;
//!
//! let config = Config::default(); // the paper's dry state point A = 7, P = 120
//! let disks = Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0);
//! let mut world = config.world(disks);
//! let mut stepper = config.stepper();
//! stepper.prepare(&mut world);
//! for _ in 0..1000 {
//!     stepper.step(&mut world);
//! }
//! assert_eq!(world.step, 1000);
//! // The wall has started to push the disks: someone moves.
//! assert!(world.disks.kinetic_energy() > 0.0);
//! ```

// Layers, lowest first: `engine` (state, contact laws, forces, neighbours, the step) knows
// nothing above it; `config` is the input format and builds the engine's types; `analysis`
// measures states; `io` reads and writes files; `protocol` runs one state point; `study`
// runs many; `validation` checks the engine against theory; `bench` measures its speed.
pub mod analysis;
pub mod bench;
pub mod config;
pub mod engine;
pub mod io;
pub mod protocol;
pub mod study;
pub mod validation;

/// A 2D vector of the plane of the disks.
pub type Vec2 = nalgebra::Vector2<f64>;
